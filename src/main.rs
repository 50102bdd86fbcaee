//! The `rotviz` command: a thin layer over the library that parses arguments and maps errors
//! to exit codes (0 ok, 1 "differs", 2 bad input or usage).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use rotviz::convert::{RotationInput, summarize};
use rotviz::rotation::{Convention, EulerAngles};
use rotviz::scene::{Scene, preset, presets};

#[derive(Parser)]
#[command(name = "rotviz", version, about = "Headless renderer of rigid-body rotation", long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Convert one rotation between Euler angles, the matrix A, Euler parameters,
    /// Cayley–Klein parameters and Euler's axis and angle.
    Convert(ConvertArgs),
    /// Simulate a scene and print its state at every frame time (CSV or JSON).
    Simulate(SimulateArgs),
    /// List the built-in scenes.
    Presets,
}

#[derive(Args)]
#[command(group(clap::ArgGroup::new("scene_source").required(true).args(["scene", "preset"])))]
#[command(
    after_help = "CSV columns: t,phi,theta,psi,omega_x,omega_y,omega_z,L_x,L_y,L_z,energy,a11..a33 \
(Euler angles z-x-z with θ in [0, π] and φ, ψ continuous in time; ω in body axes; L in space axes; \
energy = kinetic + potential; aij the passive A(t)). Frame k is at t = k / fps.\n\n\
Examples:\n  rotviz simulate scenes/ex14-symmetric-box.toml\n  rotviz simulate --preset heavy-top --format json --out top.json"
)]
struct SimulateArgs {
    /// The scene file (TOML; see docs/scene-format.md)
    scene: Option<PathBuf>,
    /// A built-in scene instead of a file (see `rotviz presets`)
    #[arg(long)]
    preset: Option<String>,
    /// Output format
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    format: Format,
    /// Write to FILE (atomically) instead of standard output
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum Format {
    Csv,
    Json,
}

#[derive(Args)]
#[command(group(clap::ArgGroup::new("input").required(true).args(["euler", "matrix", "quaternion"])))]
#[command(
    after_help = "Conventions: the book's default zxz-passive (A = B(ψ)C(θ)D(φ), x_body = A·x_space); \
any of the 12 sequences (zxz, zyz, xyx, zyx, xyz, ...), optionally -intrinsic (default) or -extrinsic, \
then -passive (default) or -active, e.g. zyx-active or xyz-extrinsic-passive.\n\n\
Examples:\n  rotviz convert --euler 60 40 75 --degrees\n  rotviz convert --euler -0.5 1 -2 --json\n  \
rotviz convert --matrix 1 0 0 0 0.5 0.8660254037844386 0 -0.8660254037844386 0.5\n  rotviz convert --quaternion 1 0 0 0"
)]
struct ConvertArgs {
    /// Euler angles φ θ ψ (radians unless --degrees)
    #[arg(long, num_args = 3, value_names = ["PHI", "THETA", "PSI"], allow_negative_numbers = true)]
    euler: Option<Vec<f64>>,
    /// The passive matrix A, row by row (orthogonal within 1e-9, det +1)
    #[arg(long, num_args = 9, value_names = ["A11", "A12", "A13", "A21", "A22", "A23", "A31", "A32", "A33"], allow_negative_numbers = true)]
    matrix: Option<Vec<f64>>,
    /// Euler parameters e0 e1 e2 e3 (unit norm within 1e-9)
    #[arg(long, num_args = 4, value_names = ["E0", "E1", "E2", "E3"], allow_negative_numbers = true)]
    quaternion: Option<Vec<f64>>,
    /// Read --euler in degrees
    #[arg(long)]
    degrees: bool,
    /// Euler-angle convention for input and output angles
    #[arg(long, default_value = "zxz-passive", value_parser = parse_convention)]
    convention: Convention,
    /// Print one JSON object instead of a table (radians, space coordinates)
    #[arg(long)]
    json: bool,
}

fn parse_convention(s: &str) -> Result<Convention, String> {
    s.parse()
        .map_err(|e: rotviz::rotation::RotationError| e.to_string())
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version.
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            // One line that says what is wrong; --help has the rest.
            let rendered = e.render().to_string();
            let first = rendered.lines().next().unwrap_or("invalid arguments");
            let first = first.strip_prefix("error: ").unwrap_or(first);
            eprintln!("rotviz: {first} (see --help)");
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Convert(args) => convert(args),
        Command::Simulate(args) => simulate(args),
        Command::Presets => {
            for p in presets() {
                println!("{:<20} {}", p.name, p.summary);
            }
            Ok(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("rotviz: {message}");
            ExitCode::from(2)
        }
    }
}

fn convert(args: ConvertArgs) -> Result<(), String> {
    let input = if let Some(v) = args.euler {
        let unit = |x: f64| if args.degrees { x.to_radians() } else { x };
        RotationInput::Euler(EulerAngles::new(unit(v[0]), unit(v[1]), unit(v[2])))
    } else if let Some(v) = args.matrix {
        RotationInput::Matrix([[v[0], v[1], v[2]], [v[3], v[4], v[5]], [v[6], v[7], v[8]]])
    } else if let Some(v) = args.quaternion {
        RotationInput::EulerParameters([v[0], v[1], v[2], v[3]])
    } else {
        unreachable!("clap requires one input")
    };
    if args.degrees && !matches!(input, RotationInput::Euler(_)) {
        return Err("--degrees applies to --euler only".into());
    }
    let summary = summarize(input, args.convention).map_err(|e| e.to_string())?;
    if args.json {
        println!("{}", summary.to_json());
    } else {
        print!("{}", summary.table());
    }
    Ok(())
}

fn load_scene(file: Option<&Path>, preset_name: Option<&str>) -> Result<Scene, String> {
    match (file, preset_name) {
        (Some(path), _) => Scene::from_path(path).map_err(|e| e.to_string()),
        (None, Some(name)) => preset(name).map_err(|e| e.to_string()),
        (None, None) => Err("give a scene file or --preset NAME".into()),
    }
}

fn simulate(args: SimulateArgs) -> Result<(), String> {
    let scene = load_scene(args.scene.as_deref(), args.preset.as_deref())?;
    let motion = scene.build_motion().map_err(|e| e.to_string())?;
    let write = |out: &mut dyn Write| match args.format {
        Format::Csv => rotviz::simulate::write_csv(&scene, &motion, out),
        Format::Json => rotviz::simulate::write_json(&scene, &motion, out),
    };
    match &args.out {
        Some(path) => rotviz::output::write_atomically(path, |file| write(file))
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
