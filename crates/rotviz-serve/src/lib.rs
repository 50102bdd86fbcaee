//! `rotviz serve`: the pipeline as an HTTP service. Around the pipeline, not inside it: a
//! request becomes the same [`RenderRequest`](rotviz_pipeline::RenderRequest) and
//! [`Plan`](rotviz_pipeline::Plan) as a command line, rendered to memory by
//! [`Pipeline::render`](rotviz_pipeline::Pipeline::render) into memory on a worker that shares the one device.
//!
//! Routes: `POST /v1/render`, `GET /v1/presets`, `GET /v1/presets/{name}`, `GET /healthz`,
//! `GET /metrics`. See the README's "rotviz as a service".

#![deny(missing_docs)]

mod admission;
mod cache;
mod http;
mod metrics;
mod workers;

use std::net::SocketAddr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use rotviz_pipeline::{
    Adapter, Backend, Deadline, FileManifest, JobError, RenderError, SceneError,
};

/// How the service runs; each limit is a `rotviz serve` flag.
#[derive(Debug, Clone)]
pub struct ServeOptions {
    /// The address to listen on, `HOST:PORT` (port 0 picks a free one).
    pub listen: String,
    /// Renders drawn at once.
    pub workers: usize,
    /// Renders waiting for a worker before new ones are refused with 503.
    pub queue: usize,
    /// Pixel-frames (width × height × frames, a sheet whole) of the renders admitted at once:
    /// bounds the wait in the queue by work, not only by count. A render alone is always
    /// admitted.
    pub queue_work: u64,
    /// Request bodies received at once; one more is refused with 503 before it is read.
    pub uploads: usize,
    /// Largest request body, bytes (413 above; a larger Content-Length is refused at once).
    pub max_body: usize,
    /// Seconds a client has to send its body (408 after).
    pub body_seconds: f64,
    /// Seconds a connection has to send a whole request head (request line and headers)
    /// from the moment the server waits for one; then it is closed. Idle keep-alive
    /// connections are closed after this time too.
    pub header_seconds: f64,
    /// Largest image, pixels (a sheet counts whole).
    pub max_pixels: u64,
    /// Most frames one request may draw.
    pub max_frames: u64,
    /// Seconds a render may take, checked between frames (504 after).
    pub max_seconds: f64,
    /// Most integration steps of one scene's motion (heavy-top steps; a rigid body's weigh
    /// more): the work done before the first frame, where `max_seconds` is not yet checked.
    /// A scene's own `output.max_steps` may lower it, not raise it.
    pub max_steps: u64,
    /// Bytes of finished renders kept to answer repeated requests.
    pub cache_bytes: u64,
    /// Seconds in-flight requests get to finish after SIGTERM or SIGINT.
    pub shutdown_grace: f64,
    /// The graphics API the workers draw with.
    pub backend: Backend,
    /// How messages name an option, from its field's name (the command line spells
    /// `max_body` as `--max-body`); by default the field's name itself.
    pub option_name: fn(&str) -> String,
}

impl ServeOptions {
    /// An option as messages name it ([`option_name`](Self::option_name)).
    pub fn named(&self, option: &str) -> String {
        (self.option_name)(option)
    }

    // The defaults, also the `rotviz serve` flags' (one place for both).
    /// The largest scene body, bytes.
    pub const DEFAULT_MAX_BODY: usize = 1 << 20;
    /// Seconds a client has to send its body.
    pub const DEFAULT_BODY_SECONDS: f64 = 10.0;
    /// Seconds a client has to send its request's headers.
    pub const DEFAULT_HEADER_SECONDS: f64 = 10.0;
    /// The largest image, pixels (a 4K frame).
    pub const DEFAULT_MAX_PIXELS: u64 = 3840 * 2160;
    /// The most frames of one render.
    pub const DEFAULT_MAX_FRAMES: u64 = 1000;
    /// Seconds one render may take.
    pub const DEFAULT_MAX_SECONDS: f64 = 60.0;
    /// The most integration steps of a scene: a scene's own default (about 1.6 s of work).
    pub const DEFAULT_MAX_STEPS: u64 = rotviz_core::scene::DEFAULT_MAX_STEPS;
    /// The cache of finished renders, MiB.
    pub const DEFAULT_CACHE_MIB: u64 = 256;
    /// Seconds in-flight requests get at shutdown.
    pub const DEFAULT_SHUTDOWN_GRACE: f64 = 30.0;
    /// Renders that may wait: a burst of a few dozen small renders is absorbed. A waiting
    /// render holds its scene (at most `--max-body`), so 64 of them hold at most 64 MiB.
    pub const DEFAULT_QUEUE: usize = 64;
    /// One largest render's work (3840 × 2160 × 1000 frames): about 25 s of drawing on a
    /// 2-core software adapter, so no render waits much longer than that behind the others.
    pub const DEFAULT_QUEUE_WORK: u64 = Self::DEFAULT_MAX_PIXELS * Self::DEFAULT_MAX_FRAMES;
    /// Bodies in flight at once: 64 × `--max-body` (1 MiB) = 64 MiB at most.
    pub const DEFAULT_UPLOADS: usize = 64;

    /// The defaults of `rotviz serve`, listening on `listen`: a worker per core.
    pub fn new(listen: &str) -> Self {
        let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
        Self {
            listen: listen.to_string(),
            workers: cores,
            queue: Self::DEFAULT_QUEUE,
            queue_work: Self::DEFAULT_QUEUE_WORK,
            uploads: Self::DEFAULT_UPLOADS,
            max_body: Self::DEFAULT_MAX_BODY,
            body_seconds: Self::DEFAULT_BODY_SECONDS,
            header_seconds: Self::DEFAULT_HEADER_SECONDS,
            max_pixels: Self::DEFAULT_MAX_PIXELS,
            max_frames: Self::DEFAULT_MAX_FRAMES,
            max_seconds: Self::DEFAULT_MAX_SECONDS,
            max_steps: Self::DEFAULT_MAX_STEPS,
            cache_bytes: Self::DEFAULT_CACHE_MIB << 20,
            shutdown_grace: Self::DEFAULT_SHUTDOWN_GRACE,
            backend: Backend::Auto,
            option_name: str::to_string,
        }
    }
}

/// How serving ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stopped {
    /// Every request in flight finished.
    Drained,
    /// The shutdown grace passed with `requests` still open: they were answered 503 and their
    /// renders (and any ffmpeg they ran) stopped.
    CutOff {
        /// Requests open when the grace ran out.
        requests: usize,
    },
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
            JobError::Stopped { .. } => 503,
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
    /// Render requests admitted at once, by count and work: one more is refused with 503
    /// after its body is read (so the connection stays usable), before it takes a worker.
    pub admission: admission::Admission,
    /// Request bodies being received: a slow or idle upload holds one of these, not a render.
    pub uploads: tokio::sync::Semaphore,
    /// Requests being answered (handler running or response being sent).
    pub requests: Arc<admission::InFlight>,
    /// Set when the shutdown grace has passed: handlers answer 503, renders stop.
    pub cut_off: tokio::sync::watch::Sender<bool>,
    /// The same, for the render workers (checked between frames).
    pub stop_renders: &'static AtomicBool,
}

impl Service {
    /// Opens the adapter and starts the workers (the options are the caller's to check).
    fn start(options: ServeOptions) -> Result<Self, String> {
        let opened = Adapter::open(options.backend, None).map_err(|e| e.to_string())?;
        let adapter = opened.description();
        let metrics = Arc::new(metrics::ServiceMetrics::new());
        // One flag per service, for the renders' deadlines (which are Copy and 'static).
        let stop_renders: &'static AtomicBool = Box::leak(Box::new(AtomicBool::new(false)));
        let pool = workers::Pool::start(
            &opened,
            options.workers,
            options.queue,
            Deadline::after(options.max_seconds).or_when(stop_renders),
            metrics.clone(),
        );
        Ok(Service {
            admission: admission::Admission::new(
                options.workers + options.queue,
                options.queue_work,
            ),
            uploads: tokio::sync::Semaphore::new(options.uploads),
            requests: Arc::default(),
            cut_off: tokio::sync::watch::Sender::new(false),
            stop_renders,
            cache: Mutex::new(cache::Cache::new(options.cache_bytes)),
            options,
            pool,
            metrics,
            adapter,
        })
    }

    /// HTTP/1 connections as this service answers them: hyper's own connection, not
    /// axum::serve, because axum sets no timer, so a client that sends half a request head
    /// would hold its connection (and a shutdown) forever. The end of a client's input ends
    /// its connection, answered or not (hyper's default), so that a client that gave up frees
    /// its place in the queue; `half_close` answers it first instead.
    fn connections(&self, half_close: bool) -> hyper::server::conn::http1::Builder {
        let mut builder = hyper::server::conn::http1::Builder::new();
        builder
            .half_close(half_close)
            .timer(hyper_util::rt::TokioTimer::new())
            .header_read_timeout(Duration::from_secs_f64(self.options.header_seconds));
        builder
    }
}

/// The router as hyper's service: each request to a clone of it.
#[derive(Clone)]
struct RouterService(axum::Router);

impl hyper::service::Service<axum::http::Request<hyper::body::Incoming>> for RouterService {
    type Response = axum::response::Response;
    type Error = std::convert::Infallible;
    type Future = std::pin::Pin<
        Box<dyn std::future::Future<Output = Result<Self::Response, Self::Error>> + Send>,
    >;

    fn call(&self, request: axum::http::Request<hyper::body::Incoming>) -> Self::Future {
        let mut app = self.0.clone();
        Box::pin(async move {
            tower_service::Service::call(&mut app, request.map(axum::body::Body::new)).await
        })
    }
}

type Connection<I> =
    hyper::server::conn::http1::Connection<hyper_util::rt::TokioIo<I>, RouterService>;

/// One connection's requests, read from `io` and answered by `app`.
fn connection<I>(
    builder: &hyper::server::conn::http1::Builder,
    app: axum::Router,
    io: I,
) -> Connection<I>
where
    I: tokio::io::AsyncRead + tokio::io::AsyncWrite + Unpin + Send + 'static,
{
    builder.serve_connection(hyper_util::rt::TokioIo::new(io), RouterService(app))
}

/// Opens the adapter, starts the workers and serves until SIGTERM or SIGINT (the options are
/// the caller's to check: counts at least 1, times finite and positive); then stops
/// accepting, gives in-flight requests `shutdown_grace` seconds, cuts off what is left
/// (503, renders stopped, ffmpeg killed and reaped), and says which. `on_listening` is told
/// the bound address (port 0 picks a free one).
pub fn run(
    options: ServeOptions,
    on_listening: &dyn Fn(SocketAddr, &str),
) -> Result<Stopped, String> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .thread_name("rotviz-http")
        .enable_all()
        .build()
        .map_err(|e| format!("cannot start the HTTP runtime: {e}"))?;
    let service = Arc::new(Service::start(options)?);
    let served = runtime.block_on(serve(service.clone(), on_listening));
    // Every task (and its hold on the service) ends with the runtime.
    drop(runtime);
    let service = Arc::try_unwrap(service)
        .map_err(|_| "the service is still in use after its runtime stopped (a bug)".to_string())?;
    // The workers finish the frame they are on (after a cut-off their renders stop there,
    // and an ffmpeg they ran is killed and reaped), then are joined.
    service.pool.stop();
    served
}

/// The service in this process, without a socket: raw HTTP/1.1 bytes in, as one
/// connection's client sends them, and the bytes it answers out. The same router, limits,
/// workers and connection handling as [`run`]; for fuzzing and tests.
pub struct InProcess {
    runtime: tokio::runtime::Runtime,
    service: Option<Arc<Service>>,
    app: axum::Router,
}

impl InProcess {
    /// Opens the adapter and starts the workers, as [`run`] does.
    pub fn start(options: ServeOptions) -> Result<Self, String> {
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .map_err(|e| format!("cannot start the HTTP runtime: {e}"))?;
        let service = Arc::new(Service::start(options)?);
        Ok(Self {
            app: http::router(service.clone()),
            service: Some(service),
            runtime,
        })
    }

    /// `request` sent on a new connection, which the client then shuts for writing; what the
    /// service wrote back until it closed the connection, or until `within` passed. The one
    /// difference from [`run`]'s connections: the end of the input is a half-close, after
    /// which the answers are still written (a served connection would be dropped there).
    pub fn exchange(&self, request: &[u8], within: Duration) -> Vec<u8> {
        use tokio::io::{AsyncReadExt, AsyncWriteExt};
        let service = self.service.as_ref().expect("running");
        let (mut client, server) = tokio::io::duplex(64 << 10);
        let serving = connection(&service.connections(true), self.app.clone(), server);
        let request = request.to_vec();
        self.runtime.block_on(async move {
            let server = tokio::spawn(serving);
            let (mut reader, mut writer) = tokio::io::split(&mut client);
            // Written while the answer is read: a service that answers before it has read a
            // body must not leave the client blocked on a full pipe.
            let write = async {
                let _ = writer.write_all(&request).await;
                let _ = writer.shutdown().await;
            };
            let mut answer = Vec::new();
            let read = tokio::time::timeout(within, reader.read_to_end(&mut answer));
            let _ = tokio::join!(write, read);
            server.abort();
            answer
        })
    }
}

impl Drop for InProcess {
    fn drop(&mut self) {
        // The router holds the service too; the pool is stopped by its last holder.
        let app = std::mem::replace(&mut self.app, axum::Router::new());
        drop(app);
        if let Some(service) = self.service.take().and_then(|s| Arc::try_unwrap(s).ok()) {
            service.pool.stop();
        }
    }
}

async fn serve(
    service: Arc<Service>,
    on_listening: &dyn Fn(SocketAddr, &str),
) -> Result<Stopped, String> {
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
    let app = http::router(service.clone());
    let builder = service.connections(false);
    let mut on_stop = stopped.clone();
    loop {
        let (stream, _) = tokio::select! {
            accepted = listener.accept() => match accepted {
                Ok(accepted) => accepted,
                Err(e) => {
                    // Out of file descriptors, or a connection reset before it was taken:
                    // wait a moment rather than spin.
                    log_line(&format!("rotviz: cannot accept a connection: {e}"));
                    tokio::time::sleep(Duration::from_millis(50)).await;
                    continue;
                }
            },
            _ = on_stop.wait_for(|&s| s) => break,
        };
        let _ = stream.set_nodelay(true);
        let connection = connection(&builder, app.clone(), stream);
        let mut on_stop = stopped.clone();
        tokio::spawn(async move {
            let mut connection = std::pin::pin!(connection);
            tokio::select! {
                _ = connection.as_mut() => return,
                _ = on_stop.wait_for(|&s| s) => connection.as_mut().graceful_shutdown(),
            }
            let _ = connection.await;
        });
    }
    drop(listener);
    // Requests, not connections, are waited for: an idle or half-sent one holds nothing.
    if tokio::time::timeout(grace, service.requests.idle())
        .await
        .is_ok()
    {
        return Ok(Stopped::Drained);
    }
    let requests = service.requests.count();
    log_line(&format!(
        "rotviz: shutdown grace of {} s passed with {requests} requests open; answering them 503 and stopping their renders",
        grace.as_secs_f64()
    ));
    service.stop_renders.store(true, Ordering::Relaxed);
    let _ = service.cut_off.send(true);
    // Time for the 503s to be written.
    let _ = tokio::time::timeout(Duration::from_secs(2), service.requests.idle()).await;
    Ok(Stopped::CutOff { requests })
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
