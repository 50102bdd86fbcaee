//! The `rotviz` command: a thin layer over the library that parses arguments and maps errors
//! to exit codes (0 ok, 1 "differs", 2 bad input or usage).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, CommandFactory, Parser, Subcommand};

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
    /// Render a scene (or a preset): a PNG sequence with a manifest, a still, a contact sheet,
    /// or an animation (APNG, GIF, MP4, WebM, MOV).
    Render(RenderArgs),
    /// Plot a scene's time series (ω in body axes, energy and |L|, Euler angles, Euler
    /// parameters) as a figure of its own: PNG, SVG or PDF.
    Plot(PlotArgs),
    /// Compare two PNG files, or two directories of frames; exit 1 when they differ.
    Diff(DiffArgs),
    /// Check the frames that `render --shard I/N` runs wrote into one folder and write its
    /// whole manifest.json; optionally encode them into an animation file.
    Assemble(AssembleArgs),
    /// Serve renders over HTTP: POST a scene to /v1/render, get the file back.
    #[cfg(feature = "serve")]
    Serve(ServeArgs),
    /// List the built-in scenes.
    Presets,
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

#[derive(Args)]
#[command(
    after_help = "Series: omega (ω₁ ω₂ ω₃ in body axes), energy (the energy and |L| over \
their values at t = 0, with the largest relative drift in the legend: flat where conserved), euler \
(φ θ ψ in degrees, unwrapped), euler_parameters (e₀ … e₃, continuous along the motion, so that a \
turn of 2π shows their change of sign), cayley_klein (Re and Im of α = e₀ + i e₃ and β = e₂ + \
i e₁). Default: the scene's [figure.panels] series, else \
omega,energy. The same panels drawn beside the view by [figure.panels].\n\n\
Examples:\n  rotviz plot --preset tennis-racket --out racket.png\n  \
rotviz plot --preset ex14-symmetric-box --series omega,energy --out ex14.pdf\n  \
rotviz plot scenes/heavy-top.toml --series euler --size 1000x400 --out top.svg"
)]
struct PlotArgs {
    /// The scene file (TOML; see docs/scene-format.md)
    scene: Option<PathBuf>,
    /// A built-in scene instead of a file (see `rotviz presets`)
    #[arg(long)]
    preset: Option<String>,
    /// The file to write; .png, .svg or .pdf picks the format (or --format); - for standard
    /// output
    #[arg(long, value_name = "PATH")]
    out: PathBuf,
    /// png, svg or pdf, whatever the extension
    #[arg(long, value_name = "FORMAT")]
    format: Option<String>,
    /// Comma-separated: omega, energy, euler, euler_parameters, cayley_klein
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    series: Option<Vec<String>>,
    /// Image size (default 1280 wide, 250 high per series)
    #[arg(long, value_name = "WxH", value_parser = rotviz::request::parse_size)]
    size: Option<[u32; 2]>,
    /// Text as glyph outlines in SVG or PDF, for tools without DejaVu Sans
    #[arg(long)]
    text_as_paths: bool,
    /// Say nothing on success
    #[arg(long, short)]
    quiet: bool,
}

#[derive(Args)]
#[command(
    after_help = "Exit status: 0 within tolerance, 1 different (a size mismatch or a frame missing on \
either side counts as different), 2 bad input (unreadable, not a PNG).\n\n\
Default tolerance: fail when more than max(8, 0.02% of the pixels) exceed FLIP 0.2, or the FLIP mean \
exceeds 0.02. EXPECTED/diff.toml (or --config) can mask regions and set tolerances per file name.\n\n\
Examples:\n  rotviz diff expected.png actual.png --out diff.png\n  \
rotviz diff tests/golden out/run --report diff-report --junit diff-report/junit.xml\n  \
rotviz diff tests/reference-frames out/ci --accept"
)]
struct DiffArgs {
    /// Expected: a PNG file or a directory of PNG frames
    expected: PathBuf,
    /// Actual: a PNG file or a directory (frames are paired by file name)
    actual: PathBuf,
    /// Fail when the mean FLIP error exceeds this
    #[arg(long, default_value_t = 0.02, value_name = "X")]
    flip_mean: f64,
    /// The FLIP error above which a pixel counts as visibly different
    #[arg(long, default_value_t = 0.2, value_name = "L")]
    flip_level: f64,
    /// Fail when more pixels than this exceed --flip-level (default max(8, 0.02% of pixels))
    #[arg(long, value_name = "N")]
    flip_pixels: Option<u64>,
    /// Per-channel difference (0–255) above which a pixel counts in the channel metrics
    #[arg(long, default_value_t = 16, value_name = "T")]
    threshold: u8,
    /// Fail on any difference at all
    #[arg(long)]
    exact: bool,
    /// Print the metrics as JSON
    #[arg(long)]
    json: bool,
    /// Write a diff image (expected | FLIP heatmap | actual); for files only
    #[arg(long, value_name = "PATH")]
    out: Option<PathBuf>,
    /// Write DIR/index.html (directories): failures first with a slider, blink, heatmap and
    /// zoom; passing pairs one line each; images in DIR/img/
    #[arg(long, value_name = "DIR")]
    report: Option<PathBuf>,
    /// With --report: thumbnails of the passing pairs too
    #[arg(long, requires = "report")]
    report_all: bool,
    /// With --report: embed the images in index.html (one file to pass around)
    #[arg(long, requires = "report")]
    self_contained: bool,
    /// Write JUnit XML: one test case per frame pair (GitLab, Jenkins, GitHub reporters)
    #[arg(long, value_name = "FILE")]
    junit: Option<PathBuf>,
    /// Write a Markdown summary (e.g. to $GITHUB_STEP_SUMMARY): the worst ten, linked into
    /// the report
    #[arg(long, value_name = "FILE")]
    summary: Option<PathBuf>,
    /// Masks and per-file tolerances (default: EXPECTED/diff.toml when it exists)
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Copy the differing (and new) actual frames over the expected ones, saying each;
    /// refused under CI=true without --force
    #[arg(long)]
    accept: bool,
    /// Let --accept run under CI=true
    #[arg(long, requires = "accept")]
    force: bool,
    /// Refuse images of more pixels than this (checked from the PNG header, before decoding)
    #[arg(long, value_name = "N", default_value_t = rotviz::diff::report::DEFAULT_MAX_PIXELS)]
    max_pixels: u64,
}

#[derive(Args)]
#[command(group(clap::ArgGroup::new("scene_source").required(true).args(["scene", "preset"])))]
#[command(
    after_help = "Writes DIR/frame_00000.png, frame_00001.png, ... and DIR/manifest.json (scene hash, \
adapter, each frame's time and SHA-256), or one file chosen by --out's extension: .apng .gif .mp4 \
(no ffmpeg needed) .webm .mov (through ffmpeg on PATH), with FILE.json beside it; --out - writes \
to standard output. Frames run from t = 0 to the end of the motion at the scene's fps. Each PNG is written atomically; --resume renders only what is \
missing or damaged. No GPU is needed: Mesa's llvmpipe (GL) or lavapipe (Vulkan) render on the CPU. \
ROTVIZ_BACKEND=auto|vulkan|gl picks the API (auto tries Vulkan, then GL).\n\n\
Examples:\n  rotviz render --preset euler-sweep\n  rotviz render scenes/heavy-top.toml --frames 60 --size 640x360\n  \
rotviz render --preset euler-sweep --still 4 --out figure.png\n  \
rotviz render --preset euler-sweep --still 4 --out figure.pdf   (vector, for print and LaTeX)\n  \
rotviz render --preset euler-sweep --out sweep.mp4\n  rotviz render --preset heavy-top --out top.gif --size 480x270"
)]
struct RenderArgs {
    /// The scene file (TOML; see docs/scene-format.md)
    scene: Option<PathBuf>,
    /// A built-in scene instead of a file (see `rotviz presets`)
    #[arg(long)]
    preset: Option<String>,
    /// Where to write: a folder (PNG frames and manifest; default out/<scene name>/), or a
    /// file whose extension picks the format (.apng .gif .mp4 .webm .mov; .png, .svg or .pdf
    /// with --still or --sheet), or - for standard output
    #[arg(long, value_name = "PATH")]
    out: Option<PathBuf>,
    /// The format, whatever the extension: png, svg, pdf, apng, gif, mp4, webm, mov
    #[arg(long, value_name = "FORMAT")]
    format: Option<String>,
    /// Seconds the last frame of an animation is held before it loops (default 1 for sweeps,
    /// 0 otherwise)
    #[arg(long, value_name = "S")]
    hold: Option<f64>,
    /// Plays of an APNG or GIF before it stops (default 0: forever)
    #[arg(long = "loop", value_name = "N")]
    r#loop: Option<u16>,
    /// Video quality for .mp4/.webm/.mov, 0 (smallest) to 100 (near lossless); default 65
    #[arg(long, value_name = "Q", value_parser = clap::value_parser!(u8).range(0..=100))]
    quality: Option<u8>,
    /// Render N frames spanning the scene's duration, first and last frame included
    #[arg(long, value_name = "N")]
    frames: Option<u64>,
    /// Image size, e.g. 1280x720
    #[arg(long, value_name = "WxH", value_parser = rotviz::request::parse_size)]
    size: Option<[u32; 2]>,
    /// Frames per second (frame k at t = k / fps)
    #[arg(long, value_name = "F")]
    fps: Option<f64>,
    /// Render one frame at time T (seconds) instead of the sequence
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    still: Option<f64>,
    /// A contact sheet instead: COLSxROWS frames evenly spanning the motion in one PNG, each
    /// tile --size (default 640 pixels wide) and captioned with its time (and φ θ ψ)
    #[arg(long, value_name = "CxR", value_parser = rotviz::request::parse_grid, conflicts_with = "still")]
    sheet: Option<[u32; 2]>,
    /// Multiply the image size, keeping the figure: line widths and text scale with it (a
    /// device-pixel ratio; --size 1920x1080 --scale 2 is the 1080p figure at 4K)
    #[arg(long, value_name = "S")]
    scale: Option<f64>,
    /// Keep frames of an earlier run with the same settings that are intact
    #[arg(long)]
    resume: bool,
    /// Render shard I of N (1-based) of a PNG sequence: a contiguous block of the frames, into
    /// a folder the shards share, with its own manifest part; `auto` reads the scheduler's
    /// variables (ROTVIZ_SHARD, Kubernetes' JOB_COMPLETION_INDEX with ROTVIZ_SHARD_COUNT,
    /// Slurm's SLURM_ARRAY_TASK_*). Then `rotviz assemble DIR`. See docs/cluster.md
    #[arg(long, value_name = "I/N|auto")]
    shard: Option<String>,
    /// Print nothing but errors
    #[arg(long)]
    quiet: bool,
    /// At the end, print where the time went on stderr: adapter init, figure build, GPU
    /// submit, readback, PNG encode, file write (also ROTVIZ_TIMINGS=1)
    #[arg(long)]
    timings: bool,
    /// Choose the azimuth and elevation that keep every labelled direction and angle arc
    /// readable over the motion (as `figure.view = "auto"`)
    #[arg(long)]
    auto_view: bool,
    /// For .svg and .pdf: glyph outlines instead of text (for tools that lack DejaVu Sans;
    /// the text is then no longer searchable)
    #[arg(long)]
    text_as_paths: bool,
    /// Graphics API: auto (Vulkan, then GL), vulkan or gl; overrides ROTVIZ_BACKEND (SVG and
    /// PDF need no graphics adapter)
    #[arg(long)]
    backend: Option<String>,
    /// Samples per pixel, 1 or 4 (default: the scene's, else 4 on a GPU and 1 on a software
    /// adapter, where lines and text are anti-aliased without it)
    #[arg(long, value_name = "N")]
    msaa: Option<u32>,
}

#[derive(Args)]
#[command(
    after_help = "Exit status: 0 assembled, 1 a frame or a shard is missing, unfinished or does not match its shard's manifest (named), 2 bad input.\n\n\
Examples:\n  rotviz render --preset heavy-top --shard 2/4 --out frames/   (on each of 4 machines)\n  \
rotviz assemble frames/\n  rotviz assemble frames/ --out top.mp4"
)]
struct AssembleArgs {
    /// The folder the shards wrote into
    dir: PathBuf,
    /// Also encode the frames into this animation file (.apng .gif .mp4 .webm .mov)
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// The animation format, whatever the extension: apng, gif, mp4, webm, mov
    #[arg(long, value_name = "FORMAT")]
    format: Option<String>,
    /// Seconds the last frame is held before the loop restarts (default 0)
    #[arg(long, value_name = "S")]
    hold: Option<f64>,
    /// Plays of an APNG or GIF before it stops (default 0: forever)
    #[arg(long = "loop", value_name = "N")]
    r#loop: Option<u16>,
    /// Video quality for .mp4/.webm/.mov, 0 to 100; default 65
    #[arg(long, value_name = "Q", value_parser = clap::value_parser!(u8).range(0..=100))]
    quality: Option<u8>,
    /// Print nothing but errors
    #[arg(long)]
    quiet: bool,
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
    #[arg(long, num_args = 3, value_names = ["PHI", "THETA", "PSI"], allow_hyphen_values = true)]
    euler: Option<Vec<f64>>,
    /// The passive matrix A, row by row (orthogonal within 1e-9, det +1)
    #[arg(long, num_args = 9, value_names = ["A11", "A12", "A13", "A21", "A22", "A23", "A31", "A32", "A33"], allow_hyphen_values = true)]
    matrix: Option<Vec<f64>>,
    /// Euler parameters e0 e1 e2 e3 (unit norm within 1e-9)
    #[arg(long, num_args = 4, value_names = ["E0", "E1", "E2", "E3"], allow_hyphen_values = true)]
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

#[cfg(feature = "serve")]
use rotviz::serve::ServeOptions;

#[cfg(feature = "serve")]
#[derive(Args)]
#[command(
    after_help = "Routes:\n  POST /v1/render?format=png&still=2&size=640x360   body: a scene (TOML); answers the file\n  \
GET  /v1/presets, /v1/presets/NAME   the built-in scenes (NAME's TOML)\n  GET  /healthz, /metrics (Prometheus)\n\n\
Query: format (png svg pdf with still or sheet; apng gif mp4 webm mov), still, sheet, frames, size, fps, scale, hold, loop, quality, \
text_as_paths, msaa, manifest=1 (the facts as JSON instead of the file). Answers carry an ETag (SHA-256 of the bytes) and \
X-Rotviz-* headers. A bad scene is 400 with {\"error\", \"line\", \"column\"}; work over a limit 422; a body over --max-body 413; \
a full queue 503 with Retry-After; a render past --max-seconds 504. SIGTERM or SIGINT: stop accepting, finish what is in flight \
(up to --shutdown-grace), exit 0.\n\n\
Examples:\n  rotviz serve --listen 127.0.0.1:8080\n  \
curl --data-binary @scenes/heavy-top.toml -H 'Content-Type: application/toml' 'http://127.0.0.1:8080/v1/render?format=apng&frames=30&size=320x180' -o top.apng"
)]
struct ServeArgs {
    /// Address and port to listen on (port 0 picks a free one, printed on stderr)
    #[arg(long, value_name = "ADDR:PORT", default_value = "127.0.0.1:8080")]
    listen: String,
    /// Renders drawn at once (default: the number of cores)
    #[arg(long, value_name = "N")]
    workers: Option<usize>,
    /// Renders that may wait for a worker; beyond it, 503 with Retry-After (default: 4 per worker)
    #[arg(long, value_name = "N")]
    queue: Option<usize>,
    /// Largest scene body, bytes
    #[arg(long, value_name = "BYTES", default_value_t = ServeOptions::DEFAULT_MAX_BODY)]
    max_body: usize,
    /// Seconds a client has to send its scene, then 408
    #[arg(long, value_name = "S", default_value_t = ServeOptions::DEFAULT_BODY_SECONDS)]
    body_seconds: f64,
    /// Largest image, pixels (a contact sheet counts whole)
    #[arg(long, value_name = "N", default_value_t = ServeOptions::DEFAULT_MAX_PIXELS)]
    max_pixels: u64,
    /// Most frames one request may draw
    #[arg(long, value_name = "N", default_value_t = ServeOptions::DEFAULT_MAX_FRAMES)]
    max_frames: u64,
    /// Seconds one render may take (checked between frames), then 504
    #[arg(long, value_name = "S", default_value_t = ServeOptions::DEFAULT_MAX_SECONDS)]
    max_seconds: f64,
    /// Memory for finished renders answered again from the cache, MiB (0: no cache)
    #[arg(long, value_name = "MIB", default_value_t = ServeOptions::DEFAULT_CACHE_MIB)]
    cache_mib: u64,
    /// Seconds in-flight requests get to finish after SIGTERM or SIGINT
    #[arg(long, value_name = "S", default_value_t = ServeOptions::DEFAULT_SHUTDOWN_GRACE)]
    shutdown_grace: f64,
    /// Graphics API: auto (Vulkan, then GL), vulkan or gl; overrides ROTVIZ_BACKEND
    #[arg(long)]
    backend: Option<String>,
}

fn parse_convention(s: &str) -> Result<Convention, String> {
    s.parse()
        .map_err(|e: rotviz::rotation::RotationError| e.to_string())
}

/// A line on standard error. Where even that cannot be written there is no one left to tell,
/// so a failure is ignored rather than turned into a panic (as `eprintln!` would).
macro_rules! note {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr().lock(), $($arg)*);
    }};
}

fn main() -> ExitCode {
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
            note!("rotviz: {first} (see --help)");
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Convert(args) => convert(args),
        Command::Simulate(args) => simulate(args),
        Command::Render(args) => render(args),
        Command::Plot(args) => plot(args),
        Command::Diff(args) => return diff(args),
        Command::Assemble(args) => return assemble(args),
        #[cfg(feature = "serve")]
        Command::Serve(args) => serve(args),
        Command::Completions { shell } => {
            let mut script = Vec::new();
            clap_complete::generate(shell, &mut Cli::command(), "rotviz", &mut script);
            emit(&String::from_utf8_lossy(&script))
        }
        Command::Man => {
            let mut page = Vec::new();
            clap_mangen::Man::new(Cli::command())
                .render(&mut page)
                .map_err(|e| e.to_string())
                .and_then(|()| emit(&String::from_utf8_lossy(&page)))
        }
        Command::Presets => {
            let width = presets().iter().map(|p| p.name.len()).max().unwrap_or(0);
            let list: String = presets()
                .iter()
                .map(|p| format!("{:<width$}  {}\n", p.name, p.summary))
                .collect();
            emit(&list)
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            note!("rotviz: {message}");
            ExitCode::from(2)
        }
    }
}

/// Writes to standard output. A closed pipe (`| head`) is the reader's choice and ends the
/// output quietly; any other failure (a full disk, /dev/full) is an error, never a panic.
fn emit(text: &str) -> Result<(), String> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => other.map_err(|e| format!("cannot write to standard output: {e}")),
    }
}

/// `emit` with a newline.
fn emit_line(text: &str) -> Result<(), String> {
    emit(&format!("{text}\n"))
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
        emit_line(&summary.to_json())
    } else {
        emit(&summary.table())
    }
}

fn load_scene(file: Option<&Path>, preset_name: Option<&str>) -> Result<Scene, String> {
    match (file, preset_name) {
        (Some(path), _) => Scene::from_path(path).map_err(|e| e.to_string()),
        (None, Some(name)) => preset(name).map_err(|e| e.to_string()),
        (None, None) => Err("give a scene file or --preset NAME".into()),
    }
}

/// An output that would replace the scene it is made from is a typo, not a request.
fn refuse_overwriting_input(out: &Path, input: &Path) -> Result<(), String> {
    if rotviz::output::same_file(out, input) {
        return Err(format!(
            "--out {} is the scene file itself; refusing to overwrite the input",
            out.display()
        ));
    }
    Ok(())
}

fn simulate(args: SimulateArgs) -> Result<(), String> {
    let scene = load_scene(args.scene.as_deref(), args.preset.as_deref())?;
    let motion = scene.build_motion().map_err(|e| e.to_string())?;
    let write = |out: &mut dyn Write| match args.format {
        Format::Csv => rotviz::simulate::write_csv(&scene, &motion, out),
        Format::Json => rotviz::simulate::write_json(&scene, &motion, out),
    };
    if let (Some(out), Some(input)) = (&args.out, &args.scene) {
        refuse_overwriting_input(out, input)?;
    }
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

fn plot(args: PlotArgs) -> Result<(), String> {
    use rotviz::output::Format;
    use rotviz::render::{Backend, Renderer};
    use rotviz::scene::Series;

    let scene = load_scene(args.scene.as_deref(), args.preset.as_deref())?;
    let to_stdout = args.out.as_os_str() == "-";
    let format = match (&args.format, to_stdout) {
        (Some(f), _) => f.parse::<Format>()?,
        (None, true) => return Err("--out - needs --format png, svg or pdf".into()),
        (None, false) => {
            let ext = args
                .out
                .extension()
                .map(|e| e.to_string_lossy().to_ascii_lowercase());
            match ext.as_deref() {
                Some(ext) => ext.parse::<Format>()?,
                None => {
                    return Err(format!(
                        "--out {}: give the file an extension (.png, .svg, .pdf) or --format",
                        args.out.display()
                    ));
                }
            }
        }
    };
    if !matches!(format, Format::Png | Format::Svg | Format::Pdf) {
        return Err(format!(
            "a plot is one figure: png, svg or pdf, not {format:?}"
        ));
    }
    let series = match &args.series {
        Some(names) => Series::parse_list(names).map_err(|e| format!("--series: {e}"))?,
        None => scene
            .figure
            .panels
            .as_ref()
            .map_or(vec![Series::Omega, Series::Energy], |p| p.series.clone()),
    };
    let size = args
        .size
        .unwrap_or([1280, (250 * series.len() as u32).clamp(300, 1400)]);
    if let Some(input) = &args.scene
        && !to_stdout
    {
        refuse_overwriting_input(&args.out, input)?;
    }
    let motion = scene.build_motion().map_err(|e| e.to_string())?;
    let mut renderer = if format == Format::Png {
        let backend = Backend::from_env().map_err(|e| e.to_string())?;
        let renderer = Renderer::new(backend, None).map_err(|e| e.to_string())?;
        if !args.quiet {
            note!("rotviz: adapter {}", renderer.adapter_description());
        }
        Some(renderer)
    } else {
        None
    };
    let bytes = rotviz::job::render_plot(
        &scene,
        &motion,
        renderer.as_mut(),
        &series,
        size,
        format,
        rotviz::job::VectorOptions {
            text_as_paths: args.text_as_paths,
        },
    )
    .map_err(|e| e.to_string())?;
    if to_stdout {
        let mut out = std::io::stdout().lock();
        return out
            .write_all(&bytes)
            .and_then(|()| out.flush())
            .map_err(|e| format!("cannot write to standard output: {e}"));
    }
    rotviz::output::write_atomically(&args.out, |w| w.write_all(&bytes))
        .map_err(|e| format!("{}: {e}", args.out.display()))?;
    if !args.quiet {
        note!("rotviz: wrote {}", args.out.display());
    }
    Ok(())
}

fn render(args: RenderArgs) -> Result<(), String> {
    let started = std::time::Instant::now();
    if args.timings || rotviz::timings::requested_by_env() {
        rotviz::timings::enable();
    }
    let result = render_job(&args);
    if rotviz::timings::enabled() {
        note!(
            "{}",
            rotviz::timings::report(started.elapsed().as_secs_f64())
        );
    }
    result
}

fn render_job(args: &RenderArgs) -> Result<(), String> {
    use rotviz::job::{Product, check_view, needs_renderer, render_to};
    use rotviz::output::{Destination, Format, destination};
    use rotviz::render::{Backend, Renderer};
    use rotviz::request::RenderRequest;

    let mut scene = load_scene(args.scene.as_deref(), args.preset.as_deref())?;
    if args.auto_view {
        if scene.figure.eye.is_some() {
            return Err(format!(
                "--auto-view chooses the azimuth and elevation; {} places the eye with `figure.eye`",
                scene.origin
            ));
        }
        scene.figure.auto_view = true;
    }
    let format = args
        .format
        .as_deref()
        .map(str::parse::<Format>)
        .transpose()?;
    let default_dir = PathBuf::from("out").join(&scene.name);
    let one_image = args.still.is_some() || args.sheet.is_some();
    let target = destination(args.out.as_deref(), format, one_image, default_dir)?;
    let target_format = match &target {
        Destination::File { format, .. } | Destination::Stdout(format) => Some(*format),
        Destination::Sequence(_) => None,
    };
    // Sharding and resuming are about a folder of frames; the rest the service shares.
    for (given, flag) in [(args.shard.is_some(), "--shard"), (args.resume, "--resume")] {
        if given && target_format.is_some() {
            return Err(format!(
                "{flag} is for PNG sequences (a folder); here it would change nothing"
            ));
        }
    }
    let request = RenderRequest {
        still: args.still,
        sheet: args.sheet,
        frames: args.frames,
        fps: args.fps,
        size: args.size,
        scale: args.scale,
        hold: args.hold,
        loops: args.r#loop,
        quality: args.quality,
        text_as_paths: args.text_as_paths,
        msaa: args.msaa,
        spelling: rotviz::request::Spelling::Flags,
    };
    let mut plan = request
        .plan(&scene, target_format)
        .map_err(|e| e.to_string())?;
    let shard = match args.shard.as_deref() {
        None => None,
        Some("auto") => Some(rotviz::shard::Shard::from_env(&|name| {
            std::env::var(name).ok()
        })?),
        Some(text) => Some(rotviz::shard::Shard::parse(text)?),
    };
    if let Product::Frames {
        resume, shard: s, ..
    } = &mut plan.product
    {
        *resume = args.resume;
        *s = shard;
    }
    if let (Some(input), Destination::File { path, .. } | Destination::Sequence(path)) =
        (&args.scene, &target)
    {
        refuse_overwriting_input(path, input)?;
    }
    let backend = match &args.backend {
        Some(b) => b
            .parse()
            .map_err(|e: rotviz::render::RenderError| e.to_string())?,
        None => Backend::from_env().map_err(|e| e.to_string())?,
    };
    let motion = scene.build_motion().map_err(|e| e.to_string())?;
    check_view(&scene, &motion, plan.size).map_err(|e| e.to_string())?;
    // An automatic view is the most readable one found; judging it again would repeat the
    // search for nothing.
    if !args.quiet && !scene.figure.auto_view {
        warn_about_view(&scene, &motion, &plan);
    }
    let mut renderer = if needs_renderer(&target) {
        let renderer = rotviz::timings::time(rotviz::timings::Stage::AdapterInit, || {
            Renderer::new(backend, plan.samples)
        })
        .map_err(|e| e.to_string())?;
        if !args.quiet {
            note!("rotviz: adapter {}", renderer.adapter_description());
        }
        Some(renderer)
    } else {
        None
    };
    let bar = progress_bar(plan.frames, args.quiet);
    let mut progress = |done: u64, _total: u64| {
        if let Some(bar) = &bar {
            bar.set_position(done);
        }
    };
    let wrote = render_to(
        &scene,
        &motion,
        renderer.as_mut(),
        &plan.product,
        plan.size,
        &target,
        plan.vector,
        &mut progress,
    )
    .map_err(|e| e.to_string())?;
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    if !args.quiet {
        note!("rotviz: wrote {wrote}");
    }
    Ok(())
}

/// One line on stderr when the view makes labels pile up or an arc edge-on, with a better one.
fn warn_about_view(scene: &Scene, motion: &rotviz::dynamics::Motion, plan: &rotviz::request::Plan) {
    use rotviz::job::Product;
    let mut sized = scene.clone();
    sized.output.size = plan.size;
    let figure = rotviz::figure::Figure::new(&sized, motion);
    let span = match plan.product {
        Product::Still(t) => (t, t),
        _ => (0.0, scene.duration),
    };
    let report = figure.view_report(motion, span);
    if report.problems.is_empty() {
        return;
    }
    let (az, el) = figure.view_angles();
    let advice = match report.suggestion {
        Some((saz, sel)) => {
            format!("; try azimuth_deg = {saz:.0}, elevation_deg = {sel:.0} (or --auto-view)")
        }
        None => String::new(),
    };
    note!(
        "rotviz: warning: from azimuth {az:.0}°, elevation {el:.0}°, {}{advice}",
        report.problems.join(", and ")
    );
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

fn diff(args: DiffArgs) -> ExitCode {
    let request = rotviz::diff::run::DiffRequest {
        expected: args.expected,
        actual: args.actual,
        tolerance: rotviz::diff::Tolerance {
            flip_mean: args.flip_mean,
            flip_level: args.flip_level,
            flip_pixels: args.flip_pixels,
            channel_threshold: args.threshold,
            exact: args.exact,
        },
        max_pixels: args.max_pixels,
        json: args.json,
        out: args.out,
        report: args.report,
        report_all: args.report_all,
        self_contained: args.self_contained,
        junit: args.junit,
        summary: args.summary,
        config: args.config,
        accept: args.accept,
        force: args.force,
        in_ci: std::env::var("CI").is_ok_and(|v| v == "true" || v == "1"),
    };
    let outcome = rotviz::diff::run::run(&request).and_then(|outcome| {
        for line in &outcome.notes {
            note!("rotviz: {line}");
        }
        emit(&outcome.stdout).map(|()| outcome.passed)
    });
    match outcome {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(message) => {
            note!("rotviz: {message}");
            ExitCode::from(2)
        }
    }
}

#[cfg(feature = "serve")]
fn serve(args: ServeArgs) -> Result<(), String> {
    let mut options = ServeOptions::new(&args.listen);
    if let Some(n) = args.workers {
        options.workers = n;
        options.queue = ServeOptions::QUEUE_PER_WORKER * n;
    }
    if let Some(n) = args.queue {
        options.queue = n;
    }
    options.max_body = args.max_body;
    options.body_seconds = args.body_seconds;
    options.max_pixels = args.max_pixels;
    options.max_frames = args.max_frames;
    options.max_seconds = args.max_seconds;
    options.cache_bytes = args.cache_mib.saturating_mul(1 << 20);
    options.shutdown_grace = args.shutdown_grace;
    options.backend = match &args.backend {
        Some(b) => b
            .parse()
            .map_err(|e: rotviz::render::RenderError| e.to_string())?,
        None => rotviz::render::Backend::from_env().map_err(|e| e.to_string())?,
    };
    let (workers, queue) = (options.workers, options.queue);
    rotviz::serve::run(options, &|address, adapter| {
        note!(
            "rotviz: listening on http://{address} (adapter {adapter}; {workers} workers, queue {queue})"
        );
    })?;
    note!("rotviz: stopped");
    Ok(())
}

fn assemble(args: AssembleArgs) -> ExitCode {
    use rotviz::output::{Destination, Format, destination};
    use rotviz::shard::{AssembleError, Encoding};
    let fail = |code: u8, message: String| {
        note!("rotviz: {message}");
        ExitCode::from(code)
    };
    let format = match args.format.as_deref().map(str::parse::<Format>).transpose() {
        Ok(f) => f,
        Err(e) => return fail(2, e),
    };
    // Checked before any frame is read: a wrong --out is a usage error.
    let target = match &args.out {
        None => None,
        Some(out) => match destination(Some(out), format, false, PathBuf::new()) {
            Ok(Destination::File { path, format }) => Some((path, format)),
            Ok(_) => {
                return fail(
                    2,
                    "--out for assemble is one animation file (.apng .gif .mp4 .webm .mov); the frames are already in the folder".into(),
                );
            }
            Err(e) => return fail(2, e),
        },
    };
    if let Some(Err(e)) = args.hold.map(|h| rotviz::request::check_hold(h, "--hold")) {
        return fail(2, e);
    }
    let exit = |e: AssembleError| match e {
        AssembleError::Incomplete(m) => fail(1, m),
        other => fail(2, other.to_string()),
    };
    let manifest = match rotviz::shard::assemble(&args.dir) {
        Ok(m) => m,
        Err(e) => return exit(e),
    };
    if !args.quiet {
        note!(
            "rotviz: {} frames of {} checked; wrote {}",
            manifest.frames.len(),
            manifest.scene,
            args.dir.join("manifest.json").display()
        );
    }
    if let Some((path, format)) = target {
        let encoding = Encoding {
            format,
            hold: args.hold.unwrap_or(0.0),
            loops: args.r#loop.filter(|&n| n > 0),
            quality: args.quality.unwrap_or(rotviz::output::DEFAULT_QUALITY),
        };
        if let Err(e) = rotviz::shard::encode_frames(&args.dir, &manifest, &path, encoding) {
            return exit(e);
        }
        if !args.quiet {
            note!("rotviz: wrote {}", path.display());
        }
    }
    ExitCode::SUCCESS
}
