//! `rotviz serve`: the pipeline as an HTTP service. Around the pipeline, not inside it: a
//! request becomes the same [`RenderRequest`](rotviz_pipeline::request::RenderRequest) and
//! [`Plan`](rotviz_pipeline::request::Plan) as a command line, rendered to memory by
//! [`Pipeline::render`](rotviz_pipeline::Pipeline::render) into memory on a worker that shares the one device.
//!
//! Routes: `POST /v1/render`, `GET /v1/presets`, `GET /v1/presets/{name}`, `GET /healthz`,
//! `GET /metrics`. See the README's "rotviz as a service".

mod cache;
mod http;
mod metrics;
mod workers;

use std::net::SocketAddr;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use rotviz_pipeline::{Adapter, Backend, FileManifest, JobError, RenderError, SceneError};

/// How the service runs; each limit is a `rotviz serve` flag.
#[derive(Debug, Clone)]
pub struct ServeOptions {
    pub listen: String,
    /// Renders drawn at once.
    pub workers: usize,
    /// Renders waiting for a worker before new ones are refused with 503.
    pub queue: usize,
    /// Largest request body, bytes (413 above).
    pub max_body: usize,
    /// Seconds a client has to send its body (408 after).
    pub body_seconds: f64,
    /// Largest image, pixels (a sheet counts whole).
    pub max_pixels: u64,
    /// Most frames one request may draw.
    pub max_frames: u64,
    /// Seconds a render may take, checked between frames (504 after).
    pub max_seconds: f64,
    /// Bytes of finished renders kept to answer repeated requests.
    pub cache_bytes: u64,
    /// Seconds in-flight requests get to finish after SIGTERM or SIGINT.
    pub shutdown_grace: f64,
    pub backend: Backend,
}

impl ServeOptions {
    // The defaults, also the `rotviz serve` flags' (one place for both).
    pub const DEFAULT_MAX_BODY: usize = 1 << 20;
    pub const DEFAULT_BODY_SECONDS: f64 = 10.0;
    pub const DEFAULT_MAX_PIXELS: u64 = 3840 * 2160;
    pub const DEFAULT_MAX_FRAMES: u64 = 1000;
    pub const DEFAULT_MAX_SECONDS: f64 = 60.0;
    pub const DEFAULT_CACHE_MIB: u64 = 256;
    pub const DEFAULT_SHUTDOWN_GRACE: f64 = 30.0;
    /// Places in the queue per worker.
    pub const QUEUE_PER_WORKER: usize = 4;

    /// The defaults of `rotviz serve`, listening on `listen`: a worker per core.
    pub fn new(listen: &str) -> Self {
        let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
        Self {
            listen: listen.to_string(),
            workers: cores,
            queue: Self::QUEUE_PER_WORKER * cores,
            max_body: Self::DEFAULT_MAX_BODY,
            body_seconds: Self::DEFAULT_BODY_SECONDS,
            max_pixels: Self::DEFAULT_MAX_PIXELS,
            max_frames: Self::DEFAULT_MAX_FRAMES,
            max_seconds: Self::DEFAULT_MAX_SECONDS,
            cache_bytes: Self::DEFAULT_CACHE_MIB << 20,
            shutdown_grace: Self::DEFAULT_SHUTDOWN_GRACE,
            backend: Backend::Auto,
        }
    }
}

/// A finished render, shared by the cache and the responses that send it.
pub(crate) struct Rendered {
    pub bytes: axum::body::Bytes,
    pub manifest: FileManifest,
    /// The quoted SHA-256 of the bytes.
    pub etag: String,
    /// Seconds the worker spent.
    pub seconds: f64,
}

impl Rendered {
    fn new(bytes: Vec<u8>, manifest: FileManifest) -> Self {
        let etag = format!("\"{}\"", manifest.sha256);
        Self {
            bytes: bytes.into(),
            manifest,
            etag,
            seconds: 0.0,
        }
    }

    fn with_seconds(mut self, seconds: f64) -> Self {
        self.seconds = seconds;
        self
    }

    #[cfg(test)]
    fn for_test(bytes: Vec<u8>) -> Self {
        Self {
            bytes: bytes.into(),
            manifest: FileManifest {
                rotviz_version: String::new(),
                format: "png".into(),
                content_type: "image/png".into(),
                scene: String::new(),
                scene_origin: String::new(),
                scene_sha256: String::new(),
                adapter: String::new(),
                backend: String::new(),
                size: [1, 1],
                fps: 1.0,
                frame_count: 1,
                hold: 0.0,
                frame_times: vec![0.0],
                bytes: 0,
                sha256: String::new(),
            },
            etag: String::new(),
            seconds: 0.0,
        }
    }
}

/// A request that cannot be answered with a render: its status and what to tell the caller.
#[derive(Debug, Clone)]
pub(crate) struct Failure {
    pub status: u16,
    pub message: String,
    /// Line and column in the scene, for a bad scene.
    pub position: Option<(usize, usize)>,
    pub timed_out: bool,
}

impl Failure {
    pub(crate) fn new(status: u16, message: impl Into<String>) -> Self {
        Self {
            status,
            message: message.into(),
            position: None,
            timed_out: false,
        }
    }

    pub(crate) fn internal(message: &str) -> Self {
        Self::new(500, message)
    }

    /// A scene that cannot be used: 400, with the CLI's message and its line and column.
    pub(crate) fn bad_scene(e: &SceneError) -> Self {
        Self {
            position: e.position,
            ..Self::new(400, e.message.clone())
        }
    }

    pub(crate) fn from_job(e: JobError) -> Self {
        let status = match &e {
            JobError::TimedOut { .. } => 504,
            // The camera shows nothing, or the image is over the adapter's limit: the request.
            JobError::EmptyView(_) | JobError::Render(RenderError::TooLarge { .. }) => 422,
            _ => 500,
        };
        Self {
            timed_out: matches!(e, JobError::TimedOut { .. }),
            ..Self::new(status, e.to_string())
        }
    }
}

/// What the handlers share.
pub(crate) struct Service {
    pub options: ServeOptions,
    pub pool: workers::Pool,
    pub cache: Mutex<cache::Cache>,
    pub metrics: Arc<metrics::ServiceMetrics>,
    /// The adapter in words, for the cache key and /healthz.
    pub adapter: String,
    /// Render requests admitted at once (workers + queue): one more is refused before its
    /// body is read, so bodies and results in memory are bounded by this count.
    pub admission: tokio::sync::Semaphore,
}

/// Opens the adapter, starts the workers and serves until SIGTERM or SIGINT; then stops
/// accepting, gives in-flight requests `shutdown_grace` seconds, and returns. `on_listening`
/// is told the bound address (port 0 picks a free one).
pub fn run(options: ServeOptions, on_listening: &dyn Fn(SocketAddr, &str)) -> Result<(), String> {
    if options.workers == 0 || options.queue == 0 {
        return Err("--workers and --queue must be at least 1".into());
    }
    if !(options.max_seconds.is_finite() && options.max_seconds > 0.0) {
        return Err(format!(
            "--max-seconds must be a positive number, got {}",
            options.max_seconds
        ));
    }
    if !(options.body_seconds.is_finite() && options.body_seconds > 0.0) {
        return Err(format!(
            "--body-seconds must be a positive number, got {}",
            options.body_seconds
        ));
    }
    if !(options.shutdown_grace.is_finite() && options.shutdown_grace >= 0.0) {
        return Err(format!(
            "--shutdown-grace must be 0 or more seconds, got {}",
            options.shutdown_grace
        ));
    }
    let opened = Adapter::open(options.backend, None).map_err(|e| e.to_string())?;
    let adapter = opened.description();
    let metrics = Arc::new(metrics::ServiceMetrics::new());
    let pool = workers::Pool::start(
        &opened,
        options.workers,
        options.queue,
        options.max_seconds,
        metrics.clone(),
    );
    drop(opened);
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .thread_name("rotviz-http")
        .enable_all()
        .build()
        .map_err(|e| format!("cannot start the HTTP runtime: {e}"))?;
    let service = Arc::new(Service {
        admission: tokio::sync::Semaphore::new(options.workers + options.queue),
        cache: Mutex::new(cache::Cache::new(options.cache_bytes)),
        options,
        pool,
        metrics,
        adapter,
    });
    let served = runtime.block_on(serve(service.clone(), on_listening));
    drop(runtime);
    // After a clean stop the workers have nothing left and are joined; after the grace
    // period cut requests off, a worker may still be drawing, and ends with the process.
    if let (Ok(Finish::Drained), Ok(service)) = (&served, Arc::try_unwrap(service)) {
        service.pool.stop();
    }
    served.map(|_| ())
}

/// How serving ended.
enum Finish {
    /// Every request finished.
    Drained,
    /// The grace period passed with requests still open.
    CutOff,
}

async fn serve(
    service: Arc<Service>,
    on_listening: &dyn Fn(SocketAddr, &str),
) -> Result<Finish, String> {
    let listen = service.options.listen.clone();
    let listener = tokio::net::TcpListener::bind(&listen)
        .await
        .map_err(|e| format!("cannot listen on {listen}: {e}"))?;
    let address = listener
        .local_addr()
        .map_err(|e| format!("cannot listen on {listen}: {e}"))?;
    on_listening(address, &service.adapter);
    let (stop, stopped) = tokio::sync::watch::channel(false);
    tokio::spawn(async move {
        shutdown_signal().await;
        let _ = stop.send(true);
    });
    let grace = Duration::from_secs_f64(service.options.shutdown_grace);
    let app = http::router(service);
    let mut on_stop = stopped.clone();
    let server = axum::serve(listener, app).with_graceful_shutdown(async move {
        let _ = on_stop.wait_for(|&s| s).await;
    });
    let mut on_stop = stopped;
    let cut_off = async move {
        let _ = on_stop.wait_for(|&s| s).await;
        tokio::time::sleep(grace).await;
    };
    tokio::select! {
        result = server => result
            .map(|()| Finish::Drained)
            .map_err(|e| format!("the server failed: {e}")),
        () = cut_off => {
            log_line(&format!(
                "rotviz: shutdown grace of {} s passed; cutting off the requests still open",
                grace.as_secs_f64()
            ));
            Ok(Finish::CutOff)
        }
    }
}

/// SIGTERM (Kubernetes, systemd) or SIGINT (Ctrl-C).
async fn shutdown_signal() {
    let interrupt = tokio::signal::ctrl_c();
    #[cfg(unix)]
    {
        use tokio::signal::unix::{SignalKind, signal};
        let mut terminate = match signal(SignalKind::terminate()) {
            Ok(s) => s,
            Err(_) => {
                let _ = interrupt.await;
                return;
            }
        };
        tokio::select! {
            _ = interrupt => {},
            _ = terminate.recv() => {},
        }
    }
    #[cfg(not(unix))]
    let _ = interrupt.await;
    log_line("rotviz: stopping: no new connections; finishing the requests in flight");
}

/// One line on stderr; a closed stderr is ignored (nobody is left to tell).
pub(crate) fn log_line(line: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr().lock(), "{line}");
}
