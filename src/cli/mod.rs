//! The command line's subcommands, ripgrep's way: each has its flags (clap, with the groups
//! the library shares flattened in) and a `run` that goes through the front door. `main.rs`
//! parses and dispatches; what a subcommand decides about its flags is here, and what a render
//! decides is in the pipeline.

/// `note!(...)`: [`note`] of a formatted line.
macro_rules! note {
    ($($arg:tt)*) => {
        $crate::cli::note(&format!($($arg)*))
    };
}

pub mod assemble;
pub mod convert;
pub mod diff;
mod html;
pub mod inertia;
pub mod plot;
pub mod render;
mod request;
#[cfg(feature = "serve")]
pub mod serve;
pub mod simulate;

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::{Scene, preset, presets};

pub use assemble::AssembleArgs;
pub use convert::ConvertArgs;
pub use diff::DiffArgs;
pub use inertia::InertiaArgs;
pub use plot::PlotArgs;
pub use render::RenderArgs;
pub use request::{PlotFlags, RequestFlags, flag, worded};
#[cfg(feature = "serve")]
pub use serve::ServeArgs;
pub use simulate::SimulateArgs;

/// Where a subcommand's scene comes from: a file, or one of the built-in scenes.
#[derive(Debug, Clone, clap::Args)]
pub struct SceneSource {
    /// The scene file (TOML; see docs/scene-format.md)
    pub scene: Option<PathBuf>,
    /// A built-in scene instead of a file (see `rotviz presets`)
    #[arg(long)]
    pub preset: Option<String>,
}

impl SceneSource {
    /// The scene, read and checked; what it reads oddly is said on standard error unless
    /// `quiet`.
    pub fn load(&self, quiet: bool) -> Result<Scene, String> {
        let scene = match (&self.scene, &self.preset) {
            // A log where a scene is expected is drawn with the scene `rotviz scene` prints
            // (read once: for_log reads and checks the whole log).
            (Some(path), _) => match Scene::for_log(path) {
                Some(log) => {
                    let log = log.map_err(|e| e.to_string())?;
                    if !quiet {
                        note(&format!(
                            "rotviz: drawing {} with a default scene (a box body; {:.3} s of data{}); `rotviz scene {}` prints it to edit",
                            path.display(),
                            log.data_seconds,
                            if log.speed > 1.0 {
                                format!(
                                    " at speed {:.3}, {} s",
                                    log.speed,
                                    rotviz_core::scene::LOG_FILM_SECONDS
                                )
                            } else {
                                String::new()
                            },
                            path.display()
                        ));
                    }
                    Ok(log.scene)
                }
                None => Scene::from_path(path).map_err(|e| e.to_string()),
            },
            (None, Some(name)) => preset(name).map_err(|e| e.to_string()),
            (None, None) => Err("give a scene file or --preset NAME".into()),
        }?;
        if !quiet {
            for warning in &scene.warnings {
                note(&format!("rotviz: warning: {warning}"));
            }
        }
        Ok(scene)
    }

    /// Refuses an output that is the scene file itself.
    pub(crate) fn refuse_overwriting(&self, out: &Path) -> Result<(), String> {
        match &self.scene {
            Some(input) if rotviz_output::same_file(out, input) => Err(format!(
                "--out {} is the scene file itself; refusing to overwrite the input",
                out.display()
            )),
            _ => Ok(()),
        }
    }
}

/// `rotviz scene LOG`: the scene that draws a log, on standard output.
pub fn log_scene(path: &Path) -> Result<(), String> {
    match Scene::for_log(path) {
        None => Err(format!(
            "{} is not a log by its name: rotviz reads .csv (CSV, or EuRoC), .tum and .txt (TUM), .ulg (PX4 ULog), .mcap (ROS 2) and .aem (CCSDS) logs",
            path.display()
        )),
        Some(log) => emit(&log.map_err(|e| e.to_string())?.text),
    }
}

/// A line on standard error. Where even that cannot be written there is no one left to tell,
/// so a failure is ignored rather than turned into a panic (as `eprintln!` would).
pub fn note(line: &str) {
    let _ = writeln!(std::io::stderr().lock(), "{line}");
}

/// Writes to standard output. A closed pipe (`| head`) is the reader's choice and ends the
/// output quietly; any other failure (a full disk, /dev/full) is an error, never a panic.
pub fn emit(text: &str) -> Result<(), String> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => other.map_err(|e| format!("cannot write to standard output: {e}")),
    }
}

/// `rotviz presets`: the built-in scenes, names padded so that the summaries line up.
pub fn list_presets() -> Result<(), String> {
    let width = presets().iter().map(|p| p.name.len()).max().unwrap_or(0);
    let list: String = presets()
        .iter()
        .map(|p| format!("{:<width$}  {}\n", p.name, p.summary))
        .collect();
    emit(&list)
}

/// A progress bar on a terminal (not in CI logs, nor with --quiet).
fn progress_bar(total: u64, quiet: bool) -> Option<indicatif::ProgressBar> {
    use std::io::IsTerminal;
    (!quiet && std::io::stderr().is_terminal()).then(|| {
        let bar = indicatif::ProgressBar::new(total);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} frames  {per_sec}  ETA {eta}",
            )
            .expect("a valid template"),
        );
        bar
    })
}

/// `--backend`, else `ROTVIZ_BACKEND`.
fn backend(flag: Option<&str>) -> Result<crate::Backend, String> {
    match flag {
        Some(b) => b.parse().map_err(|e: crate::RenderError| e.to_string()),
        None => crate::Backend::from_env().map_err(|e| e.to_string()),
    }
}
