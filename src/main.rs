//! The `rotviz` command: parses the arguments and hands each subcommand to the library's
//! `cli` (ripgrep's `main → run(flags::parse())`); maps the outcome to an exit status: 0 ok,
//! 1 "differs" (diff, assemble), 2 bad input or usage, 3 `serve` cut short at its shutdown
//! grace.

use std::process::ExitCode;

use clap::{CommandFactory, Parser, Subcommand};

use rotviz::cli::{self, note};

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
    Convert(cli::ConvertArgs),
    /// Simulate a scene and print its state at every frame time (CSV or JSON).
    Simulate(cli::SimulateArgs),
    /// Print the body's mass, centre of mass, inertia tensor and principal axes.
    Inertia(cli::InertiaArgs),
    /// Render a scene (or a preset): a PNG sequence with a manifest, a still, a contact sheet,
    /// or an animation (APNG, GIF, MP4, WebM, MOV).
    Render(Box<cli::RenderArgs>),
    /// Plot a scene's time series (ω in body axes, energy and |L|, Euler angles, Euler
    /// parameters) as a figure of its own: PNG, SVG or PDF.
    Plot(cli::PlotArgs),
    /// Compare two PNG files, or two directories of frames; exit 1 when they differ.
    Diff(cli::DiffArgs),
    /// Check the frames that `render --shard I/N` runs wrote into one folder and write its
    /// whole manifest.json; optionally encode them into an animation file.
    Assemble(cli::AssembleArgs),
    /// Serve renders over HTTP: POST a scene to /v1/render, get the file back.
    #[cfg(feature = "serve")]
    Serve(cli::ServeArgs),
    /// Print the scene that draws a log file (CSV, TUM, EuRoC, PX4 ULog, ROS 2 MCAP, CCSDS AEM), to edit and render: what
    /// `rotviz render LOG` uses when given a log in place of a scene.
    #[command(
        after_help = "Examples:\n  rotviz scene flight.csv > flight.toml\n  rotviz render traj.tum --still 3 --out t.png   (the same scene, unedited)"
    )]
    Scene {
        /// The log file
        log: std::path::PathBuf,
    },
    /// List the built-in scenes.
    Presets,
    /// Print the JSON Schema of scene files, for editors that complete and check keys.
    #[command(
        after_help = "Save it and name it on a scene file's first line, which taplo and VS Code's \
Even Better TOML read:\n  rotviz schema > rotviz-scene.schema.json\n  \
#:schema ./rotviz-scene.schema.json\nThe schema gives keys and their types; ranges and rules between \
keys are checked when the scene is read (docs/scene-format.md)."
    )]
    Schema,
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell).
    #[command(
        after_help = "Examples:\n  rotviz completions bash > /etc/bash_completion.d/rotviz\n  \
rotviz completions zsh > \"${fpath[1]}/_rotviz\"\n  rotviz completions fish > ~/.config/fish/completions/rotviz.fish"
    )]
    Completions {
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
    /// Print the manual page (roff), e.g. `rotviz man > rotviz.1 && man ./rotviz.1`.
    Man,
}

fn main() -> ExitCode {
    quiet_software_adapters();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version.
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            note(&format!("rotviz: {} (see --help)", usage_error(&e)));
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Convert(args) => cli::convert::run(args),
        Command::Simulate(args) => cli::simulate::run(args),
        Command::Inertia(args) => cli::inertia::run(args),
        Command::Render(args) => cli::render::run(*args),
        Command::Plot(args) => cli::plot::run(args),
        Command::Diff(args) => return cli::diff::run(args),
        Command::Assemble(args) => return cli::assemble::run(args),
        #[cfg(feature = "serve")]
        Command::Serve(args) => return cli::serve::run(args),
        Command::Scene { log } => cli::log_scene(&log),
        Command::Presets => cli::list_presets(),
        Command::Schema => cli::emit(&rotviz_core::scene::schema()),
        Command::Completions { shell } => {
            let mut script = Vec::new();
            clap_complete::generate(shell, &mut Cli::command(), "rotviz", &mut script);
            cli::emit(&String::from_utf8_lossy(&script))
        }
        Command::Man => {
            let mut page = Vec::new();
            clap_mangen::Man::new(Cli::command())
                .render(&mut page)
                .map_err(|e| e.to_string())
                .and_then(|()| cli::emit(&String::from_utf8_lossy(&page)))
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            note(&format!("rotviz: {message}"));
            ExitCode::from(2)
        }
    }
}

/// One line that says what is wrong with the arguments (--help has the rest): what is missing
/// by name, and a subcommand's flag given before the subcommand said to belong after it.
fn usage_error(e: &clap::Error) -> String {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    let rendered = e.render().to_string();
    let first = rendered.lines().next().unwrap_or("invalid arguments");
    let first = first.strip_prefix("error: ").unwrap_or(first).to_string();
    match e.kind() {
        ErrorKind::MissingRequiredArgument => {
            // clap lists what is missing on the lines below its first.
            let missing: Vec<&str> = rendered
                .lines()
                .skip(1)
                .take_while(|l| !l.trim().is_empty())
                .map(str::trim)
                .collect();
            if missing.iter().any(|m| m.contains("--preset")) {
                "give a scene file (SCENE.toml) or --preset NAME (`rotviz presets` lists them)"
                    .into()
            } else {
                format!("{first} {}", missing.join(", "))
            }
        }
        ErrorKind::UnknownArgument => {
            let given = match e.get(ContextKind::InvalidArg) {
                Some(ContextValue::String(arg)) => arg.split('=').next().unwrap_or(arg).to_string(),
                _ => return first,
            };
            // A flag of a subcommand given before it (`rotviz --quiet render …`).
            let top = Cli::command();
            let before_subcommand = std::env::args()
                .skip(1)
                .take_while(|a| top.find_subcommand(a).is_none())
                .any(|a| a.split('=').next() == Some(given.as_str()));
            let owners: Vec<String> = top
                .get_subcommands()
                .filter(|sub| {
                    sub.get_arguments().any(|arg| {
                        arg.get_long()
                            .is_some_and(|long| format!("--{long}") == given)
                    })
                })
                .map(|sub| sub.get_name().to_string())
                .collect();
            match owners.first() {
                Some(owner) if before_subcommand => format!(
                    "{given} belongs after the subcommand: rotviz {owner} … {given}{}",
                    if owners.len() > 1 {
                        format!(" (a flag of {})", owners.join(", "))
                    } else {
                        String::new()
                    }
                ),
                _ => first,
            }
        }
        _ => first,
    }
}

/// Settles Mesa's software adapters before any thread starts.
fn quiet_software_adapters() {
    // Mesa's Vulkan drivers probe for a Wayland display and complain on stderr when
    // XDG_RUNTIME_DIR is unset (as in CI); a headless renderer has no use for the message.
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        // SAFETY: at the very start of main, before any thread is spawned.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir()) };
    }
    // Mesa's software rasterisers (llvmpipe, lavapipe) start a thread per core by default. On
    // two cores those threads only contend with the PNG encoders: drawing on the submitting
    // thread instead measured 13 % less wall time for a 720p sequence (README, Speed). More
    // cores keep Mesa's default; an explicit LP_NUM_THREADS always wins.
    if std::env::var_os("LP_NUM_THREADS").is_none()
        && std::thread::available_parallelism().is_ok_and(|n| n.get() <= 2)
    {
        // SAFETY: as above, before any thread is spawned.
        unsafe { std::env::set_var("LP_NUM_THREADS", "0") };
    }
}
