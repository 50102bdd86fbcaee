//! `rotviz render`: a scene's frames, a still, a sheet or an animation, into a folder or a file.

use std::path::PathBuf;

use clap::Args;

use super::request::{RequestFlags, worded};
use super::{SceneSource, backend, note, progress_bar};
use crate::{Adapter, Pipeline, Sink};
use rotviz_core::timings;

#[derive(Args)]
#[command(group(clap::ArgGroup::new("scene_source").required(true).args(["scene", "preset"])))]
#[command(
    after_help = "Writes DIR/frame_00000.png, frame_00001.png, ... and DIR/manifest.json (scene hash, \
adapter, each frame's time and SHA-256), or one file chosen by --out's extension: .apng .gif .mp4 \
(no ffmpeg needed) .webm .mov (through ffmpeg on PATH), .tex (an animation for LaTeX's animate \
package: NAME.tex, NAME-frames.pdf, NAME.timeline), with FILE.json beside it; --out - writes \
to standard output. Frames run from t = 0 to the end of the motion at the scene's fps. Each PNG is written atomically; --resume renders only what is \
missing or damaged. No GPU is needed: Mesa's llvmpipe (GL) or lavapipe (Vulkan) render on the CPU. \
ROTVIZ_BACKEND=auto|vulkan|gl picks the API (auto tries Vulkan, then GL).\n\n\
Examples:\n  rotviz render --preset euler-sweep\n  rotviz render scenes/heavy-top.toml --frames 60 --size 640x360\n  \
rotviz render --preset euler-sweep --still 4 --out figure.png\n  \
rotviz render --preset euler-sweep --still 4 --out figure.pdf   (vector, for print and LaTeX)\n  \
rotviz render --preset euler-sweep --out sweep.mp4\n  \
rotviz render --preset euler-sweep --out sweep.tex --width 10cm --controls   (animate, Beamer)\n  rotviz render --preset heavy-top --out top.gif --size 480x270\n  \
rotviz render --preset euler-sweep --out sweep.html   (one interactive page: orbit, scrub, play)"
)]
pub struct RenderArgs {
    #[command(flatten)]
    pub source: SceneSource,
    /// Where to write: a folder (PNG frames and manifest; default out/<scene name>/), or a
    /// file whose extension picks the format (.apng .gif .mp4 .webm .mov .tex .html; .png,
    /// .svg or .pdf with --still or --sheet), or - for standard output. Missing parent folders are
    /// made, as `mkdir -p` would
    #[arg(long, value_name = "PATH")]
    pub out: Option<PathBuf>,
    /// The format, whatever the extension: png, svg, pdf, apng, gif, mp4, webm, mov, tex, or html
    /// (one self-contained page: drag to orbit, scrub, play; see README "In the browser")
    #[arg(long, value_name = "FORMAT")]
    pub format: Option<String>,
    #[command(flatten)]
    pub request: RequestFlags,
    /// Keep frames of an earlier run with the same settings that are intact
    #[arg(long)]
    pub resume: bool,
    /// Render shard I of N (1-based) of a PNG sequence: a contiguous block of the frames, into
    /// a folder the shards share, with its own manifest part; `auto` reads the scheduler's
    /// variables (ROTVIZ_SHARD, Kubernetes' JOB_COMPLETION_INDEX with ROTVIZ_SHARD_COUNT,
    /// Slurm's SLURM_ARRAY_TASK_*). Then `rotviz assemble DIR`. See docs/cluster.md
    #[arg(long, value_name = "I/N|auto")]
    pub shard: Option<String>,
    /// Print nothing but errors
    #[arg(long)]
    pub quiet: bool,
    /// At the end, print where the time went on stderr: adapter init, figure build, GPU
    /// submit, readback, PNG encode, file write (also ROTVIZ_TIMINGS=1)
    #[arg(long)]
    pub timings: bool,
    /// Choose the azimuth and elevation that keep every labelled direction and angle arc
    /// readable over the motion (as `figure.view = "auto"`)
    #[arg(long)]
    pub auto_view: bool,
    /// With an HTML page: load the viewer from FILE (a path relative to the page's folder,
    /// written there if missing or out of date) instead of carrying it, so that many pages of a
    /// site share one cached viewer of about a megabyte and each page is a few kilobytes
    #[arg(long, value_name = "FILE")]
    pub viewer: Option<PathBuf>,
    /// What draws raster frames: auto (Vulkan, then GL, then the CPU), vulkan, gl, or cpu (the
    /// figure's vector drawing filled on the CPU by tiny-skia, no graphics adapter);
    /// overrides ROTVIZ_BACKEND (SVG and PDF need no graphics adapter)
    #[arg(long)]
    pub backend: Option<String>,
}

/// Renders what the flags ask into `--out`, saying what it wrote (and, with `--timings`,
/// where the time went).
pub fn run(args: RenderArgs) -> Result<(), String> {
    let started = std::time::Instant::now();
    if args.timings || timings::requested_by_env() {
        timings::enable();
    }
    let result = render(&args);
    if timings::enabled() {
        note(&timings::report(started.elapsed().as_secs_f64()));
    }
    result
}

fn render(args: &RenderArgs) -> Result<(), String> {
    let mut scene = args.source.load(args.quiet)?;
    let request = args.request.request()?;
    let html = match (&args.format, &args.out) {
        (Some(f), _) => f.eq_ignore_ascii_case("html"),
        (None, Some(out)) => out
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("html") || e.eq_ignore_ascii_case("htm")),
        _ => false,
    };
    if html {
        let refused: Vec<&str> = [
            (args.shard.is_some(), "--shard"),
            (args.resume, "--resume"),
            (
                args.auto_view,
                "--auto-view (give the scene `figure.view = \"auto\"`)",
            ),
        ]
        .into_iter()
        .filter_map(|(given, flag)| given.then_some(flag))
        .collect();
        return super::html::write(
            &args.source,
            &scene,
            super::html::Where {
                out: args.out.as_deref(),
                viewer: args.viewer.as_deref(),
            },
            &request,
            &refused,
            args.quiet,
        );
    }
    if args.viewer.is_some() {
        return Err("--viewer applies to an HTML page (--out NAME.html)".into());
    }
    if args.auto_view {
        scene
            .use_auto_view_at(request.still)
            .map_err(|m| format!("--auto-view: {m}"))?;
    }
    let format = args
        .format
        .as_deref()
        .map(crate::parse_format)
        .transpose()
        .map_err(|e| worded(&e))?;
    let one_image = request.still.is_some() || request.sheet.is_some();
    let default_dir = PathBuf::from("out").join(&scene.name);
    let shard = args
        .shard
        .as_deref()
        .map(|text| {
            let dir = args.out.as_deref().unwrap_or(&default_dir);
            crate::shard::parse_shard(text, &|name| std::env::var(name).ok(), Some(dir))
        })
        .transpose()
        .map_err(|e| worded(&e))?;
    let (sink, format) = Sink::route(
        args.out.as_deref(),
        format,
        one_image,
        default_dir,
        args.resume,
        shard,
    )
    .map_err(|e| worded(&e))?;
    let pipeline = Pipeline::new(scene);
    let plan = pipeline.plan(&request, format).map_err(|e| worded(&e))?;
    if let Some(path) = sink.path() {
        args.source.refuse_overwriting(path)?;
    }
    let backend = backend(args.backend.as_deref())?;
    pipeline.check_view(&plan).map_err(|e| e.to_string())?;
    if !args.quiet
        && let Some(warning) = pipeline.view_warning(&plan).map_err(|e| e.to_string())?
    {
        note(&format!(
            "rotviz: warning: {}",
            warning.worded("--auto-view")
        ));
    }
    let mut adapter = if plan.needs_adapter() {
        let adapter = timings::time(timings::Stage::AdapterInit, || {
            Adapter::open(backend, plan.samples())
        })
        .map_err(|e| e.to_string())?;
        if !args.quiet {
            note(&format!("rotviz: adapter {}", adapter.description()));
        }
        Some(adapter)
    } else {
        None
    };
    let bar = progress_bar(plan.frames(), args.quiet);
    let mut progress = |done: u64, _total: u64| {
        if let Some(bar) = &bar {
            bar.set_position(done);
        }
    };
    let rendered = pipeline
        .render_with(&plan, &sink, adapter.as_mut(), &mut progress, None)
        .map_err(|e| e.to_string())?;
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    if !args.quiet {
        note(&format!("rotviz: wrote {}", rendered.summary));
    }
    Ok(())
}
