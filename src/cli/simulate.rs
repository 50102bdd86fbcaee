//! `rotviz simulate`: the motion, frame by frame, as CSV or JSON.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;

use super::SceneSource;

#[derive(Args)]
#[command(group(clap::ArgGroup::new("scene_source").required(true).args(["scene", "preset"])))]
#[command(
    after_help = "CSV columns: t,phi,theta,psi,omega_x,omega_y,omega_z,L_x,L_y,L_z,energy,a11..a33 \
(Euler angles z-x-z with θ in [0, π] and φ, ψ continuous in time; ω in body axes; L in space axes; \
energy = kinetic + potential; aij the passive A(t)). Frame k is at t = k / fps.\n\n\
Examples:\n  rotviz simulate scenes/ex14-symmetric-box.toml\n  rotviz simulate --preset heavy-top --format json --out top.json"
)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub source: SceneSource,
    /// Output format
    #[arg(long, value_enum, default_value_t = Table::Csv)]
    pub format: Table,
    /// Write to FILE (atomically) instead of standard output
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// `rotviz simulate --format`.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum Table {
    // One row per frame time.
    Csv,
    // A header with the invariants, then each frame.
    Json,
}

/// Simulates the scene and writes its state at every frame time.
pub fn run(args: SimulateArgs) -> Result<(), String> {
    let scene = args.source.load(false)?;
    scene.check_frames()?;
    let motion = scene.build_motion().map_err(|e| e.to_string())?;
    let write = |out: &mut dyn Write| match args.format {
        Table::Csv => rotviz_core::simulate::write_csv(&scene, &motion, out),
        Table::Json => rotviz_core::simulate::write_json(&scene, &motion, out),
    };
    if let Some(out) = &args.out {
        args.source.refuse_overwriting(out)?;
    }
    match &args.out {
        Some(path) => rotviz_output::write_atomically(path, |file| write(file))
            .map_err(|e| format!("cannot write {}: {e}", path.display())),
        None => {
            let stdout = std::io::stdout();
            let mut out = std::io::BufWriter::new(stdout.lock());
            match write(&mut out).and_then(|()| out.flush()) {
                // A closed pipe (`| head`) is the reader's choice, not an error.
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
                other => other.map_err(|e| format!("cannot write the output: {e}")),
            }
        }
    }
}
