//! Routes and handlers. Every answer that is not a render is JSON (`{"error": …}` for
//! failures); bad input is a 4xx, never a 500.

use std::sync::Arc;
use std::time::{Duration, Instant};

use axum::Router;
use axum::body::{Body, Bytes};
use axum::extract::rejection::PathRejection;
use axum::extract::{Path, Query, Request, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, Uri, header};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use http_body_util::BodyExt;
use tokio::sync::oneshot;

use super::workers::Job;
use super::{Failure, Rendered, Service, log_line};
use rotviz_core::scene::Limits;
use rotviz_core::text::clip;
use rotviz_pipeline::{
    Caps, Format, Knob, Pipeline, Plan, Product, RenderRequest, RequestError, Scene, parse_format,
    presets,
};

pub(crate) fn router(service: Arc<Service>) -> Router {
    Router::new()
        .route("/v1/render", post(render))
        .route("/v1/presets", get(list_presets))
        .route("/v1/presets/{name}", get(show_preset))
        .route("/", get(playground))
        .route("/assets/viewer.js", get(viewer_script))
        .route("/assets/rotviz-viewer.wasm", get(viewer_module))
        .route("/assets/fonts/{face}", get(viewer_font))
        .route("/healthz", get(health))
        .route("/metrics", get(metrics))
        .fallback(|| async {
            failure(&Failure::new(
                404,
                "no such route; see / (the playground), /v1/presets, POST /v1/render, /healthz, /metrics",
            ))
        })
        .method_not_allowed_fallback(|| async {
            failure(&Failure::new(405, "method not allowed on this route"))
        })
        .layer(middleware::from_fn_with_state(
            service.clone(),
            log_and_count,
        ))
        .with_state(service)
}

/// The routes as metric labels: a fixed set, so unknown paths cannot grow the metrics.
fn route_label(path: &str) -> &'static str {
    match path {
        "/v1/render" => "/v1/render",
        "/v1/presets" => "/v1/presets",
        "/healthz" => "/healthz",
        "/metrics" => "/metrics",
        "/" => "/",
        p if p.starts_with("/assets/") => "/assets",
        p if p.starts_with("/v1/presets/") => "/v1/presets/{name}",
        _ => "other",
    }
}

/// Methods as metric labels: a closed set, so invented methods cannot grow the metrics.
fn method_label(method: &axum::http::Method) -> &'static str {
    use axum::http::Method;
    match *method {
        Method::GET => "GET",
        Method::POST => "POST",
        Method::HEAD => "HEAD",
        Method::PUT => "PUT",
        Method::DELETE => "DELETE",
        Method::OPTIONS => "OPTIONS",
        Method::PATCH => "PATCH",
        _ => "other",
    }
}

/// One log line per request (logfmt), the request counter, and the request counted as being
/// answered until its response's body is dropped (sent, or the client gone).
async fn log_and_count(
    State(service): State<Arc<Service>>,
    request: Request,
    next: Next,
) -> Response {
    let answering = service.requests.enter();
    let started = Instant::now();
    let method = request.method().clone();
    let path = clip(request.uri().path(), 200);
    let response = next.run(request).await;
    let status = response.status().as_u16();
    service
        .metrics
        .count_request(method_label(&method), route_label(&path), status);
    let header = |name: &str| {
        response
            .headers()
            .get(name)
            .and_then(|v| v.to_str().ok())
            .unwrap_or("-")
            .to_string()
    };
    log_line(&format!(
        "rotviz: method={} path={path} status={status} ms={:.1} frames={} cache={}",
        clip(method.as_str(), 20),
        started.elapsed().as_secs_f64() * 1e3,
        header("x-rotviz-frames"),
        header("x-rotviz-cache"),
    ));
    response.map(|body| {
        Body::new(body.map_frame(move |frame| {
            let _held = &answering;
            frame
        }))
    })
}

fn json_response(status: u16, value: &serde_json::Value) -> Response {
    let status = StatusCode::from_u16(status).unwrap_or(StatusCode::INTERNAL_SERVER_ERROR);
    let mut body = serde_json::to_vec_pretty(value).unwrap_or_default();
    body.push(b'\n');
    (status, [(header::CONTENT_TYPE, "application/json")], body).into_response()
}

fn failure(f: &Failure) -> Response {
    let mut value = serde_json::json!({ "error": f.message });
    if let Some((line, column)) = f.position {
        value["line"] = line.into();
        value["column"] = column.into();
    }
    json_response(f.status, &value)
}

/// What the query asks: a render's knobs, its format, and whether the answer is the manifest.
struct Asked {
    request: RenderRequest,
    format: Option<Format>,
    manifest: bool,
}

/// The query's parameters: the render request's knobs by their plain names, and `manifest`.
fn parameters() -> Vec<&'static str> {
    Knob::RENDER
        .iter()
        .map(|k| k.name())
        .chain(["manifest"])
        .collect()
}

/// The pipeline's refusal as an answer: 400 for a value that makes no sense, 422 for one that
/// is well formed but over a limit or not available here.
fn refused(e: RequestError, options: &super::ServeOptions) -> Failure {
    use rotviz_pipeline::Refusal as Why;
    let status = match e.refusal() {
        Why::Invalid => 400,
        Why::OverBudget | Why::OverCap | Why::Unavailable => 422,
    };
    let mut message = e.to_string();
    // The caps are this service's options: say which to raise.
    if e.refusal() == Why::OverCap {
        let option = match e.knobs() {
            [Knob::Frames, ..] => "max_frames",
            _ => "max_pixels",
        };
        message.push_str(&format!(" ({})", options.named(option)));
    }
    Failure::new(status, message)
}

/// Maps the query onto the pipeline's request: each knob's text is read by the pipeline, as
/// the command line's flags are; only the names and the repeats are the query's own.
fn parse_query(uri: &Uri, options: &super::ServeOptions) -> Result<Asked, Failure> {
    let refused = |e| refused(e, options);
    let bad = |m: String| Failure::new(400, m);
    let Query(pairs) = Query::<Vec<(String, String)>>::try_from_uri(uri)
        .map_err(|e| bad(format!("the query cannot be read: {e}")))?;
    let known = parameters();
    let mut seen = std::collections::HashSet::new();
    let mut q = Asked {
        request: RenderRequest::default(),
        format: None,
        manifest: false,
    };
    for (key, value) in &pairs {
        if !known.contains(&key.as_str()) {
            let near = known
                .iter()
                .find(|k| strsim::jaro_winkler(k, key) > 0.85)
                .map(|k| format!(" (did you mean {k}?)"))
                .unwrap_or_default();
            return Err(bad(format!(
                "unknown query parameter {:?}{near}; known: {}",
                clip(key, 40),
                known.join(", ")
            )));
        }
        if !seen.insert(key.as_str()) {
            return Err(bad(format!("{key} is given twice")));
        }
        match Knob::from_name(key) {
            Some(Knob::Format) => q.format = Some(parse_format(value).map_err(refused)?),
            Some(knob) => q.request.set(knob, value).map_err(refused)?,
            None => {
                q.manifest = match value.as_str() {
                    "" | "1" | "true" | "yes" => true,
                    "0" | "false" | "no" => false,
                    _ => {
                        return Err(bad(format!(
                            "manifest must be 1 or 0, got {:?}",
                            clip(value, 40)
                        )));
                    }
                }
            }
        }
    }
    Ok(q)
}

/// Reads the body up to `limit` bytes. Past the limit it reads on (discarding, up to 8×) so
/// the client, which sends its whole body before it reads, gets the 413 and not a reset.
async fn read_body(body: Body, limit: usize, limit_name: &str) -> Result<Vec<u8>, Failure> {
    let mut body = body;
    let mut bytes = Vec::new();
    let mut seen = 0usize;
    while let Some(frame) = body.frame().await {
        let frame = frame
            .map_err(|e| Failure::new(400, format!("the request body cannot be read: {e}")))?;
        if let Ok(data) = frame.into_data() {
            seen += data.len();
            if seen <= limit {
                bytes.extend_from_slice(&data);
            } else if seen > limit.saturating_mul(8) {
                break;
            }
        }
    }
    if seen > limit {
        return Err(Failure::new(
            413,
            format!("the scene is more than {limit} bytes, the limit ({limit_name})"),
        ));
    }
    Ok(bytes)
}

/// A content-addressed key: the same scene text, the same plan, the same rotviz and adapter.
fn cache_key(service: &Service, scene: &Scene, plan: &Plan, format: Format) -> String {
    use sha2::Digest;
    let mut hash = sha2::Sha256::new();
    for part in [
        env!("CARGO_PKG_VERSION"),
        &service.adapter,
        format.name(),
        &format!("{plan:?}"),
        &scene.source,
    ] {
        hash.update((part.len() as u64).to_le_bytes());
        hash.update(part.as_bytes());
    }
    format!("{:x}", hash.finalize())
}

/// A render request checked and planned.
struct Prepared {
    pipeline: Pipeline,
    plan: Plan,
    format: Format,
    manifest: bool,
    /// Pixel-frames: what admission weighs.
    work: u64,
}

/// Everything a render request is checked for before it takes a worker: the scene within the
/// service's work caps, and the request planned by the pipeline within its image and frame
/// caps.
fn prepare(service: &Service, uri: &Uri, body: Vec<u8>) -> Result<Prepared, Failure> {
    let source = String::from_utf8(body).map_err(|e| {
        Failure::new(
            400,
            format!(
                "the scene is not UTF-8 text (byte {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })?;
    let query = parse_query(uri, &service.options)?;
    if query.format == Some(Format::Tex) {
        return Err(Failure::new(
            400,
            "format=tex is several files side by side (a snippet, its frames' PDF, its timeline), which one answer cannot carry; render it to a .tex file with `rotviz render`, or ask for format=pdf with still",
        ));
    }
    // A scene may raise its own work limits on the command line; a service keeps its own.
    let caps = Limits {
        max_frames: u64::MAX,
        max_pixels: u64::MAX,
        max_steps: service.options.max_steps,
        ..Limits::default()
    };
    let scene = Scene::parse_within(&source, "scene", "scene", &caps).map_err(|e| {
        let failure = Failure::bad_scene(&e);
        if e.over_budget {
            Failure {
                status: 422,
                ..failure
            }
        } else {
            failure
        }
    })?;
    let one_image = query.request.still.is_some() || query.request.sheet.is_some();
    let format = query
        .format
        .unwrap_or(if one_image { Format::Png } else { Format::Apng });
    let o = &service.options;
    let caps = Caps {
        max_frames: Some(o.max_frames),
        max_pixels: Some(o.max_pixels),
        owner: "this service",
    };
    let pipeline = Pipeline::new(scene);
    let plan = pipeline
        .plan_within(&query.request, Some(format), &caps)
        .map_err(|e| refused(e, o))?;
    let [w, h] = plan.size();
    let tiles = match plan.product() {
        Product::Sheet([c, r]) => *c as u64 * *r as u64,
        _ => 1,
    };
    let work = (w as u64 * h as u64 * tiles).saturating_mul(plan.frames().max(1));
    Ok(Prepared {
        pipeline,
        plan,
        format,
        manifest: query.manifest,
        work,
    })
}

async fn render(
    State(service): State<Arc<Service>>,
    headers: HeaderMap,
    uri: Uri,
    body: Body,
) -> Response {
    let mut cut_off = service.cut_off.subscribe();
    tokio::select! {
        answered = render_inner(&service, &headers, &uri, body) => match answered {
            Ok(response) => response,
            Err(Refusal { failure: f, close }) => {
                let response = failure(&f);
                if close { closing(response) } else { response }
            }
        },
        _ = cut_off.wait_for(|&c| c) => closing(failure(&Failure::new(
            503,
            format!(
                "the service is shutting down and its grace period ({} s, {}) ran out before this request finished; send it again to another instance",
                service.options.shutdown_grace,
                service.options.named("shutdown_grace")
            ),
        ))),
    }
}

/// A failure, and whether the connection must close after it: when the request's body was
/// not (or not wholly) read, the client is told so instead of finding a dead connection.
struct Refusal {
    failure: Failure,
    close: bool,
}

impl From<Failure> for Refusal {
    fn from(failure: Failure) -> Self {
        Self {
            failure,
            close: false,
        }
    }
}

impl Failure {
    /// This failure, answered before the body was read: the connection closes after it.
    fn closing(self) -> Refusal {
        Refusal {
            failure: self,
            close: true,
        }
    }
}

fn closing(mut response: Response) -> Response {
    response
        .headers_mut()
        .insert(header::CONNECTION, HeaderValue::from_static("close"));
    response
}

async fn render_inner(
    service: &Arc<Service>,
    headers: &HeaderMap,
    uri: &Uri,
    body: Body,
) -> Result<Response, Refusal> {
    check_headers(service, headers)?;
    let limit = service.options.max_body;
    // A body being received holds an upload place, not a render: idle or slow uploads can
    // delay only each other.
    let Ok(upload) = service.uploads.try_acquire() else {
        service.metrics.rejected.inc();
        return Err(Failure::new(
            503,
            format!(
                "busy: {} request bodies are being received ({}); try again shortly",
                service.options.uploads,
                service.options.named("uploads")
            ),
        )
        .closing());
    };
    // A slow sender gets `body_seconds`.
    let seconds = service.options.body_seconds;
    let body = tokio::time::timeout(
        Duration::from_secs_f64(seconds),
        read_body(body, limit, &service.options.named("max_body")),
    )
    .await
    .map_err(|_| {
        Failure::new(
            408,
            format!(
                "the scene did not arrive within {seconds} s ({})",
                service.options.named("body_seconds")
            ),
        )
        .closing()
    })?
    .map_err(Failure::closing)?;
    drop(upload);
    let prepared = prepare(service, uri, body)?;
    let key = cache_key(
        service,
        prepared.pipeline.scene(),
        &prepared.plan,
        prepared.format,
    );
    let cached = service
        .cache
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .get(&key);
    if let Some(rendered) = cached {
        service.metrics.cache_hits.inc();
        return Ok(answer(&rendered, headers, prepared.manifest, "hit"));
    }
    let Some(_admitted) = service.admission.try_admit(prepared.work) else {
        return Ok(busy(service));
    };
    service.metrics.cache_misses.inc();
    let (reply, answer_rx) = oneshot::channel();
    let job = Job {
        pipeline: prepared.pipeline,
        plan: prepared.plan,
        reply,
    };
    if service.pool.try_submit(job, &service.metrics).is_err() {
        return Ok(busy(service));
    }
    let rendered = answer_rx
        .await
        .map_err(|_| Failure::new(503, "the service is stopping"))??;
    let rendered = Arc::new(rendered);
    {
        let mut cache = service.cache.lock().unwrap_or_else(|p| p.into_inner());
        cache.insert(key, rendered.clone());
        service.metrics.cache_bytes.set(cache.used() as i64);
    }
    Ok(answer(&rendered, headers, prepared.manifest, "miss"))
}

/// What the headers say of the body, before it is read: a scene's content type, no
/// compression, a length within `max_body`.
fn check_headers(service: &Service, headers: &HeaderMap) -> Result<(), Refusal> {
    if let Some(kind) = headers.get(header::CONTENT_TYPE) {
        let kind = kind
            .to_str()
            .unwrap_or("")
            .split(';')
            .next()
            .unwrap_or("")
            .trim()
            .to_ascii_lowercase();
        // curl's --data-binary says x-www-form-urlencoded unless told; the body is read as is.
        let plain = matches!(
            kind.as_str(),
            "application/toml"
                | "application/octet-stream"
                | "application/x-www-form-urlencoded"
                | ""
        ) || kind.starts_with("text/");
        if !plain {
            return Err(Failure::new(
                415,
                format!(
                    "the body is a scene, Content-Type application/toml, not {}",
                    clip(&kind, 60)
                ),
            )
            .closing());
        }
    }
    if let Some(coding) = headers.get(header::CONTENT_ENCODING) {
        let coding = coding.to_str().unwrap_or("?").trim().to_ascii_lowercase();
        if coding != "identity" {
            return Err(Failure::new(
                415,
                format!(
                    "Content-Encoding {} is not accepted: send the scene uncompressed (scenes are small; the limit is {} bytes)",
                    clip(&coding, 40),
                    service.options.max_body
                ),
            )
            .closing());
        }
    }
    let limit = service.options.max_body;
    if let Some(length) = headers.get(header::CONTENT_LENGTH) {
        // hyper has already refused a Content-Length that is not a number.
        let length: u64 = length.to_str().unwrap_or("").trim().parse().unwrap_or(0);
        if length > limit as u64 {
            return Err(Failure::new(
                413,
                format!(
                    "the scene is {length} bytes, over the limit of {limit} bytes ({})",
                    service.options.named("max_body")
                ),
            )
            .closing());
        }
    }
    Ok(())
}

/// 503: every worker busy and the queue full (by count or by work).
fn busy(service: &Service) -> Response {
    let o = &service.options;
    service.metrics.rejected.inc();
    let mut response = failure(&Failure::new(
        503,
        format!(
            "busy: the renders being drawn or waiting fill this service ({} {}, {} {}, {} {} megapixel-frames); try again shortly",
            o.named("workers"),
            o.workers,
            o.named("queue"),
            o.queue,
            o.named("queue_work"),
            o.queue_work / 1_000_000,
        ),
    ));
    response
        .headers_mut()
        .insert(header::RETRY_AFTER, HeaderValue::from(retry_after(service)));
    response
}

/// Seconds until a worker is likely free: the renders admitted at the mean render time.
fn retry_after(service: &Service) -> u64 {
    let mean = service.metrics.mean_render_seconds().unwrap_or(1.0);
    let (admitted, _) = service.admission.held();
    let waiting = admitted as f64 / service.pool.workers as f64;
    (mean * waiting).ceil().clamp(1.0, 60.0) as u64
}

/// Header text: visible ASCII only.
fn header_text(s: &str) -> HeaderValue {
    let clean: String = s
        .chars()
        .map(|c| {
            if c.is_ascii_graphic() || c == ' ' {
                c
            } else {
                '?'
            }
        })
        .collect();
    HeaderValue::from_str(&clean).unwrap_or(HeaderValue::from_static("-"))
}

fn answer(
    rendered: &Rendered,
    request: &HeaderMap,
    manifest: bool,
    cache: &'static str,
) -> Response {
    let m = &rendered.manifest;
    let mut headers = HeaderMap::new();
    headers.insert(header::ETAG, header_text(&rendered.etag));
    headers.insert("x-rotviz-cache", HeaderValue::from_static(cache));
    headers.insert("x-rotviz-frames", HeaderValue::from(m.frame_count));
    headers.insert(
        "x-rotviz-size",
        header_text(&format!("{}x{}", m.size[0], m.size[1])),
    );
    headers.insert("x-rotviz-fps", header_text(&format!("{}", m.fps)));
    headers.insert("x-rotviz-adapter", header_text(&m.adapter));
    headers.insert("x-rotviz-backend", header_text(&m.backend));
    headers.insert("x-rotviz-scene-sha256", header_text(&m.scene_sha256));
    headers.insert("x-rotviz-version", header_text(&m.rotviz_version));
    headers.insert(
        "x-rotviz-render-seconds",
        header_text(&format!("{:.3}", rendered.seconds)),
    );
    if manifest {
        let mut value = serde_json::to_value(m).unwrap_or_default();
        value["etag"] = rendered.etag.clone().into();
        let mut response = json_response(200, &value);
        response.headers_mut().extend(headers);
        return response;
    }
    let matches = request
        .get(header::IF_NONE_MATCH)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|tags| {
            tags.split(',')
                .any(|t| t.trim() == rendered.etag || t.trim() == "*")
        });
    if matches {
        return (StatusCode::NOT_MODIFIED, headers).into_response();
    }
    headers.insert(header::CONTENT_TYPE, header_text(&m.content_type));
    (
        StatusCode::OK,
        headers,
        Body::from(Bytes::clone(&rendered.bytes)),
    )
        .into_response()
}

/// The playground: the page itself is never cached (it names the assets, which may change with
/// the binary); the assets are cached a day and revalidated by their ETag.
async fn playground() -> Response {
    (
        StatusCode::OK,
        [
            (header::CONTENT_TYPE, "text/html; charset=utf-8"),
            (header::CACHE_CONTROL, "no-cache"),
        ],
        rotviz_web::playground_html(),
    )
        .into_response()
}

async fn viewer_script(headers: HeaderMap) -> Response {
    static ETAG: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    let bytes = rotviz_web::VIEWER_JS.as_bytes();
    asset(&headers, "text/javascript; charset=utf-8", bytes, &ETAG)
}

async fn viewer_module(headers: HeaderMap) -> Response {
    static ETAG: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    asset(&headers, "application/wasm", rotviz_web::VIEWER_WASM, &ETAG)
}

/// Typeface `face` (0, 1, 2: sans, serif, the math face) for the playground's viewer, whose
/// module carries no fonts.
async fn viewer_font(
    headers: HeaderMap,
    axum::extract::Path(face): axum::extract::Path<String>,
) -> Response {
    static ETAGS: [std::sync::OnceLock<String>; 3] = [const { std::sync::OnceLock::new() }; 3];
    let faces = rotviz_core::figure::Typeface::ALL;
    match face.parse::<usize>().ok().filter(|&i| i < faces.len()) {
        Some(i) => asset(&headers, "font/otf", faces[i].data(), &ETAGS[i]),
        None => (StatusCode::NOT_FOUND, "no such typeface: 0, 1 or 2\n").into_response(),
    }
}

/// A file of the binary's with its type, a day's caching and an ETag of its bytes (worked out
/// once; 304 when the client has them).
fn asset(
    request: &HeaderMap,
    content_type: &'static str,
    bytes: &'static [u8],
    etag: &'static std::sync::OnceLock<String>,
) -> Response {
    let etag = etag
        .get_or_init(|| {
            use sha2::Digest;
            let hash = format!("{:x}", sha2::Sha256::digest(bytes));
            format!("\"{}\"", &hash[..32])
        })
        .clone();
    let fresh = request
        .get(header::IF_NONE_MATCH)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|tags| tags.split(',').any(|t| t.trim() == etag || t.trim() == "*"));
    let headers = [
        (header::CACHE_CONTROL, "public, max-age=86400".to_string()),
        (header::ETAG, etag),
    ];
    if fresh {
        return (StatusCode::NOT_MODIFIED, headers).into_response();
    }
    (
        StatusCode::OK,
        headers,
        [(header::CONTENT_TYPE, content_type)],
        bytes,
    )
        .into_response()
}

async fn list_presets() -> Response {
    let list: Vec<serde_json::Value> = presets()
        .iter()
        .map(|p| {
            serde_json::json!({
                "name": p.name,
                "summary": p.summary,
                "scene": format!("/v1/presets/{}", p.name),
            })
        })
        .collect();
    json_response(200, &serde_json::Value::Array(list))
}

async fn show_preset(name: Result<Path<String>, PathRejection>) -> Response {
    let name = match name {
        Ok(Path(name)) => name,
        Err(e) => {
            return failure(&Failure::new(
                400,
                format!(
                    "the preset name cannot be read: {}",
                    clip(&e.body_text(), 100)
                ),
            ));
        }
    };
    match presets().iter().find(|p| p.name == name) {
        Some(p) => (
            StatusCode::OK,
            [(header::CONTENT_TYPE, "application/toml")],
            p.source,
        )
            .into_response(),
        None => {
            let names: Vec<&str> = presets().iter().map(|p| p.name).collect();
            failure(&Failure::new(
                404,
                format!(
                    "no preset {:?}; there are: {}",
                    clip(&name, 40),
                    names.join(", ")
                ),
            ))
        }
    }
}

async fn health(State(service): State<Arc<Service>>) -> Response {
    let m = &service.metrics;
    json_response(
        200,
        &serde_json::json!({
            "status": "ok",
            "version": env!("CARGO_PKG_VERSION"),
            "adapter": service.adapter,
            "workers": service.pool.workers,
            "queue": service.options.queue,
            "queued": m.queue_depth.get(),
            "in_flight": m.in_flight.get(),
            "cache_entries": service.cache.lock().unwrap_or_else(|p| p.into_inner()).len(),
        }),
    )
}

async fn metrics(State(service): State<Arc<Service>>) -> Response {
    (
        StatusCode::OK,
        [(
            header::CONTENT_TYPE,
            "application/openmetrics-text; version=1.0.0; charset=utf-8",
        )],
        service.metrics.text(),
    )
        .into_response()
}
