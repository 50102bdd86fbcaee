//! `rotviz inertia`: the body's mass properties.

use clap::Args;

use super::SceneSource;

#[derive(Args)]
#[command(group(clap::ArgGroup::new("scene_source").required(true).args(["scene", "preset"])))]
#[command(
    after_help = "Model axes throughout. The tensor is about the fixed point (the centre of mass, or the \
motion's pivot) with the chapter's signs: off the diagonal I_xy = −Σ m x y, so that L = I ω. Principal \
moments ascend; their axes are unit rows, right-handed. The body axes x′ y′ z′ (what `omega`, `torque` \
and the figure's axes mean) are the principal axes nearest the model axes.\n\n\
JSON keys: mass, center_of_mass, fixed_point, inertia_at_fixed_point, principal_moments, principal_axes, \
body_axes, body_moments.\n\n\
Examples:\n  rotviz inertia --preset dzhanibekov\n  rotviz inertia scenes/ex14-symmetric-box.toml --json"
)]
pub struct InertiaArgs {
    #[command(flatten)]
    pub source: SceneSource,
    /// Print one JSON object instead of a table
    #[arg(long)]
    pub json: bool,
}

/// Prints the scene's body's mass properties.
pub fn run(args: InertiaArgs) -> Result<(), String> {
    let scene = args.source.load(false)?;
    let text = if args.json {
        format!("{:#}\n", rotviz_core::simulate::inertia_json(&scene))
    } else {
        rotviz_core::simulate::inertia_text(&scene)
    };
    use std::io::Write;
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => other.map_err(|e| format!("cannot write the output: {e}")),
    }
}
