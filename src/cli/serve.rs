//! `rotviz serve`: the pipeline as an HTTP service.

use std::process::ExitCode;

use clap::Args;

use super::backend;

use rotviz_serve::{ServeOptions, Stopped};

#[derive(Args)]
#[command(
    after_help = "Routes:\n  POST /v1/render?format=png&still=2&size=640x360   body: a scene (TOML); answers the file\n  \
GET  /v1/presets, /v1/presets/NAME   the built-in scenes (NAME's TOML)\n  GET  /healthz, /metrics (Prometheus)\n\n\
Query: format (png svg pdf with still or sheet; apng gif mp4 webm mov), still, sheet, frames, size, fps, scale, hold, loop, quality, \
text_as_paths, msaa, manifest=1 (the facts as JSON instead of the file). Answers carry an ETag (SHA-256 of the bytes) and \
X-Rotviz-* headers. A bad scene is 400 with {\"error\", \"line\", \"column\"}; work over a limit 422; a body over --max-body 413; \
a full queue 503 with Retry-After; a render past --max-seconds 504. SIGTERM or SIGINT: stop accepting, finish what is in flight \
(up to --shutdown-grace), exit 0; when the grace runs out, what is left is answered 503, its renders and ffmpeg stopped, exit 3.\n\n\
Examples:\n  rotviz serve --listen 127.0.0.1:8080\n  \
curl --data-binary @scenes/heavy-top.toml -H 'Content-Type: application/toml' 'http://127.0.0.1:8080/v1/render?format=apng&frames=30&size=320x180' -o top.apng"
)]
pub struct ServeArgs {
    /// Address and port to listen on (port 0 picks a free one, printed on stderr)
    #[arg(long, value_name = "ADDR:PORT", default_value = "127.0.0.1:8080")]
    pub listen: String,
    /// Renders drawn at once (default: the number of cores)
    #[arg(long, value_name = "N")]
    pub workers: Option<usize>,
    /// Renders that may wait for a worker; beyond it, 503 with Retry-After
    #[arg(long, value_name = "N", default_value_t = ServeOptions::DEFAULT_QUEUE)]
    pub queue: usize,
    /// Work the renders drawn and waiting may add up to, in megapixel-frames (width × height ×
    /// frames / 10^6); beyond it, 503 with Retry-After. A render alone is always taken
    #[arg(long, value_name = "MPF", default_value_t = ServeOptions::DEFAULT_QUEUE_WORK / 1_000_000)]
    pub queue_work: u64,
    /// Request bodies received at once (a slow or idle upload holds one, not a render); beyond it, 503
    #[arg(long, value_name = "N", default_value_t = ServeOptions::DEFAULT_UPLOADS)]
    pub uploads: usize,
    /// Largest scene body, bytes
    #[arg(long, value_name = "BYTES", default_value_t = ServeOptions::DEFAULT_MAX_BODY)]
    pub max_body: usize,
    /// Seconds a client has to send its scene, then 408
    #[arg(long, value_name = "S", default_value_t = ServeOptions::DEFAULT_BODY_SECONDS)]
    pub body_seconds: f64,
    /// Seconds a connection has to send a whole request line and headers (idle keep-alive
    /// connections too), then it is closed
    #[arg(long, value_name = "S", default_value_t = ServeOptions::DEFAULT_HEADER_SECONDS)]
    pub header_seconds: f64,
    /// Largest image, pixels (a contact sheet counts whole)
    #[arg(long, value_name = "N", default_value_t = ServeOptions::DEFAULT_MAX_PIXELS)]
    pub max_pixels: u64,
    /// Most frames one request may draw
    #[arg(long, value_name = "N", default_value_t = ServeOptions::DEFAULT_MAX_FRAMES)]
    pub max_frames: u64,
    /// Seconds one render may take (checked between frames), then 504
    #[arg(long, value_name = "S", default_value_t = ServeOptions::DEFAULT_MAX_SECONDS)]
    pub max_seconds: f64,
    /// Most integration steps of a scene's motion (heavy-top steps; a rigid body's count 16
    /// each), the work before the first frame; a scene may ask for fewer, not more
    #[arg(long, value_name = "N", default_value_t = ServeOptions::DEFAULT_MAX_STEPS)]
    pub max_steps: u64,
    /// Memory for finished renders answered again from the cache, MiB (0: no cache)
    #[arg(long, value_name = "MIB", default_value_t = ServeOptions::DEFAULT_CACHE_MIB)]
    pub cache_mib: u64,
    /// Seconds in-flight requests get to finish after SIGTERM or SIGINT
    #[arg(long, value_name = "S", default_value_t = ServeOptions::DEFAULT_SHUTDOWN_GRACE)]
    pub shutdown_grace: f64,
    /// What draws raster frames: auto (Vulkan, then GL, then the CPU), vulkan, gl, or cpu
    /// (tiny-skia, no graphics adapter); overrides ROTVIZ_BACKEND
    #[arg(long)]
    pub backend: Option<String>,
}

/// Serves until SIGTERM or SIGINT: exit 0 when every request finished, 3 when the shutdown
/// grace cut some off, 2 when the service cannot start.
pub fn run(args: ServeArgs) -> ExitCode {
    match serve(args) {
        Ok(Stopped::Drained) => {
            note!("rotviz: stopped");
            ExitCode::SUCCESS
        }
        Ok(Stopped::CutOff { requests }) => {
            note!(
                "rotviz: stopped, cut short: {requests} requests were still open when the shutdown grace ran out (answered 503)"
            );
            ExitCode::from(3)
        }
        Err(message) => {
            note!("rotviz: {message}");
            ExitCode::from(2)
        }
    }
}

fn serve(args: ServeArgs) -> Result<Stopped, String> {
    let mut options = ServeOptions::new(&args.listen);
    if let Some(n) = args.workers {
        options.workers = n;
    }
    options.queue = args.queue;
    options.queue_work = args.queue_work.saturating_mul(1_000_000);
    options.uploads = args.uploads;
    options.max_body = args.max_body;
    options.body_seconds = args.body_seconds;
    options.header_seconds = args.header_seconds;
    options.max_pixels = args.max_pixels;
    options.max_frames = args.max_frames;
    options.max_seconds = args.max_seconds;
    options.max_steps = args.max_steps;
    options.cache_bytes = args.cache_mib.saturating_mul(1 << 20);
    options.shutdown_grace = args.shutdown_grace;
    options.backend = backend(args.backend.as_deref())?;
    // The service's messages name its options as these flags.
    options.option_name = |name| format!("--{}", name.replace('_', "-"));
    check(&options)?;
    let (workers, queue) = (options.workers, options.queue);
    rotviz_serve::run(options, &|address, adapter| {
        note!(
            "rotviz: listening on http://{address} (adapter {adapter}; {workers} workers, queue {queue})"
        );
    })
}

/// The flags' values within their ranges, before anything is opened.
fn check(options: &ServeOptions) -> Result<(), String> {
    if options.workers == 0 || options.queue == 0 || options.uploads == 0 {
        return Err("--workers, --queue and --uploads must be at least 1".into());
    }
    if options.max_steps == 0 {
        return Err("--max-steps must be at least 1".into());
    }
    if options.queue_work == 0 {
        return Err("--queue-work must be at least 1 (megapixel-frames)".into());
    }
    for (flag, value) in [
        ("--max-seconds", options.max_seconds),
        ("--body-seconds", options.body_seconds),
        ("--header-seconds", options.header_seconds),
    ] {
        if !(value.is_finite() && value > 0.0 && value <= 1e6) {
            return Err(format!(
                "{flag} must be a number of seconds above 0 (at most 1e6), got {value}"
            ));
        }
    }
    if !(options.shutdown_grace.is_finite()
        && options.shutdown_grace >= 0.0
        && options.shutdown_grace <= 1e6)
    {
        return Err(format!(
            "--shutdown-grace must be 0 to 1e6 seconds, got {}",
            options.shutdown_grace
        ));
    }
    Ok(())
}
