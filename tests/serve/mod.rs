//! `rotviz serve`, for real: the binary on an ephemeral port, spoken to by a plain HTTP client
//! (and, in `hostile`, by raw sockets that misbehave as a client library never would).
#![cfg(feature = "serve")]

use crate::common;
mod fronts;
mod hostile;

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use sha2::Digest;

/// A running `rotviz serve` and what it has logged.
struct Server {
    child: Child,
    base: String,
    log: Arc<Mutex<Vec<String>>>,
}

impl Server {
    fn start(flags: &[&str]) -> Self {
        let mut child = Command::new(env!("CARGO_BIN_EXE_rotviz"))
            .args(["serve", "--listen", "127.0.0.1:0"])
            .args(flags)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("rotviz serve starts");
        let mut lines = BufReader::new(child.stderr.take().unwrap()).lines();
        let mut base = None;
        for line in lines.by_ref() {
            let line = line.unwrap();
            if let Some(rest) = line.strip_prefix("rotviz: listening on ") {
                base = Some(rest.split_whitespace().next().unwrap().to_string());
                break;
            }
        }
        let base = base.expect("the server says where it listens");
        let log = Arc::new(Mutex::new(Vec::new()));
        let sink = log.clone();
        std::thread::spawn(move || {
            for line in lines.map_while(Result::ok) {
                sink.lock().unwrap().push(line);
            }
        });
        Self { child, base, log }
    }

    fn url(&self, path: &str) -> String {
        format!("{}{path}", self.base)
    }

    fn log(&self) -> Vec<String> {
        self.log.lock().unwrap().clone()
    }

    /// SIGTERM, as Kubernetes sends it.
    fn terminate(&self) {
        let status = Command::new("kill")
            .args(["-TERM", &self.child.id().to_string()])
            .status()
            .unwrap();
        assert!(status.success());
    }

    fn wait_exit(&mut self, within: Duration) -> Option<i32> {
        let until = Instant::now() + within;
        while Instant::now() < until {
            if let Some(status) = self.child.try_wait().unwrap() {
                return status.code();
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        None
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn agent() -> ureq::Agent {
    ureq::Agent::config_builder()
        .http_status_as_error(false)
        .timeout_global(Some(Duration::from_secs(120)))
        .build()
        .into()
}

struct Answer {
    status: u16,
    headers: Vec<(String, String)>,
    body: Vec<u8>,
}

impl Answer {
    fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(name))
            .map(|(_, v)| v.as_str())
    }

    fn json(&self) -> serde_json::Value {
        serde_json::from_slice(&self.body)
            .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&self.body)))
    }
}

fn read(mut response: ureq::http::Response<ureq::Body>) -> Answer {
    let headers = response
        .headers()
        .iter()
        .map(|(n, v)| (n.to_string(), v.to_str().unwrap_or("").to_string()))
        .collect();
    let status = response.status().as_u16();
    let body = response
        .body_mut()
        .with_config()
        .limit(64 << 20)
        .read_to_vec()
        .unwrap();
    Answer {
        status,
        headers,
        body,
    }
}

fn post(agent: &ureq::Agent, url: &str, scene: &[u8]) -> Answer {
    read(
        agent
            .post(url)
            .header("Content-Type", "application/toml")
            .send(scene)
            .unwrap(),
    )
}

fn get(agent: &ureq::Agent, url: &str) -> Answer {
    read(agent.get(url).call().unwrap())
}

fn scene(name: &str) -> Vec<u8> {
    std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenes")
            .join(name),
    )
    .unwrap()
}

fn sha256(bytes: &[u8]) -> String {
    rotviz_output::sequence::hex(&sha2::Sha256::digest(bytes))
}

#[test]
fn every_format_comes_back_decodable_with_its_type_etag_and_facts() {
    let server = Server::start(&["--workers", "2"]);
    let agent = agent();
    let top = scene("heavy-top.toml");
    let render = |query: &str| post(&agent, &server.url(&format!("/v1/render?{query}")), &top);

    // A still: the same bytes as the command line draws on this adapter.
    let still = render("still=1&size=320x180");
    assert_eq!(still.status, 200);
    assert_eq!(still.header("content-type"), Some("image/png"));
    assert_eq!(
        still.header("etag").unwrap(),
        format!("\"{}\"", sha256(&still.body))
    );
    assert_eq!(still.header("x-rotviz-cache"), Some("miss"));
    assert_eq!(still.header("x-rotviz-size"), Some("320x180"));
    let dir = common::scratch("serve-formats");
    let cli_png = dir.join("still.png");
    let (code, _, err) = common::rotviz(&[
        "render",
        "scenes/heavy-top.toml",
        "--still",
        "1",
        "--size",
        "320x180",
        "--out",
        cli_png.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        std::fs::read(&cli_png).unwrap() == still.body,
        "the service's still differs from the CLI's"
    );

    // Asked again: from the cache, the same bytes; revalidated by ETag: 304.
    let again = render("still=1&size=320x180");
    assert_eq!(again.header("x-rotviz-cache"), Some("hit"));
    assert!(again.body == still.body);
    let revalidated = read(
        agent
            .post(server.url("/v1/render?still=1&size=320x180"))
            .header("If-None-Match", still.header("etag").unwrap())
            .send(&top[..])
            .unwrap(),
    );
    assert_eq!(revalidated.status, 304);
    assert!(revalidated.body.is_empty());

    // The facts as JSON.
    let facts = render("still=1&size=320x180&manifest=1");
    assert_eq!(facts.status, 200);
    let facts = facts.json();
    assert_eq!(facts["sha256"], sha256(&still.body));
    assert_eq!(facts["frame_count"], 1);
    assert_eq!(facts["size"], serde_json::json!([320, 180]));

    // APNG: 30 frames.
    let apng = render("format=apng&frames=30&size=320x180");
    assert_eq!(apng.status, 200, "{}", String::from_utf8_lossy(&apng.body));
    assert_eq!(apng.header("content-type"), Some("image/apng"));
    assert_eq!(apng.header("x-rotviz-frames"), Some("30"));
    let decoder = png::Decoder::new(std::io::Cursor::new(&apng.body));
    let reader = decoder.read_info().unwrap();
    let control = reader.info().animation_control.expect("an animated PNG");
    assert_eq!(control.num_frames, 30);

    // GIF: 12 frames.
    let gif_bytes = render("format=gif&frames=12&size=160x90");
    assert_eq!(gif_bytes.status, 200);
    assert_eq!(gif_bytes.header("content-type"), Some("image/gif"));
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options
        .read_info(std::io::Cursor::new(&gif_bytes.body))
        .unwrap();
    let mut frames = 0;
    while decoder.read_next_frame().unwrap().is_some() {
        frames += 1;
    }
    assert_eq!(frames, 12);

    // MP4: 10 samples of H.264.
    #[cfg(feature = "mp4")]
    {
        let mp4_bytes = render("format=mp4&frames=10&size=160x96");
        assert_eq!(mp4_bytes.status, 200);
        assert_eq!(mp4_bytes.header("content-type"), Some("video/mp4"));
        let size = mp4_bytes.body.len() as u64;
        let reader = mp4::Mp4Reader::read_header(std::io::Cursor::new(&mp4_bytes.body), size)
            .expect("an MP4 file");
        let track = reader.tracks().values().next().expect("a track");
        assert_eq!(track.sample_count(), 10);
    }

    // SVG: well-formed, with the figure's text.
    let svg = render("format=svg&still=1&size=320x180");
    assert_eq!(svg.status, 200);
    assert_eq!(svg.header("content-type"), Some("image/svg+xml"));
    let text = String::from_utf8(svg.body.clone()).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    assert_eq!(doc.root_element().tag_name().name(), "svg");

    // PDF: one page.
    #[cfg(feature = "pdf")]
    {
        let pdf = render("format=pdf&sheet=2x1&size=320x180");
        assert_eq!(pdf.status, 200);
        assert_eq!(pdf.header("content-type"), Some("application/pdf"));
        let doc = lopdf::Document::load_mem(&pdf.body).unwrap();
        assert_eq!(doc.get_pages().len(), 1);
    }

    // WebM goes through ffmpeg: rendered where it is on PATH, else refused with the reason.
    let webm = render("format=webm&frames=5&size=160x96");
    if rotviz_output::find_ffmpeg().is_ok() {
        assert_eq!(webm.status, 200);
        assert_eq!(webm.header("content-type"), Some("video/webm"));
        assert_eq!(&webm.body[..4], &[0x1a, 0x45, 0xdf, 0xa3], "an EBML header");
    } else {
        assert_eq!(webm.status, 422);
        assert!(webm.json()["error"].as_str().unwrap().contains("ffmpeg"));
    }

    // One log line per request, with its status and frames.
    let log = server.log();
    let line = log
        .iter()
        .find(|l| l.contains("status=200") && l.contains("frames=30"))
        .unwrap_or_else(|| panic!("no log line for the APNG in {log:#?}"));
    assert!(line.contains("method=POST path=/v1/render") && line.contains("ms="));
}

#[test]
fn bad_input_is_a_4xx_with_a_json_reason_and_never_a_500() {
    let server = Server::start(&[
        "--max-pixels",
        "1000000",
        "--max-frames",
        "50",
        "--max-body",
        "65536",
    ]);
    let agent = agent();
    let top = scene("heavy-top.toml");
    let url = |q: &str| server.url(&format!("/v1/render?{q}"));
    let refused = |answer: Answer, status: u16, text: &str| {
        assert_eq!(
            answer.status,
            status,
            "{}",
            String::from_utf8_lossy(&answer.body)
        );
        assert_eq!(answer.header("content-type"), Some("application/json"));
        let json = answer.json();
        let message = json["error"].as_str().unwrap().to_string();
        assert!(message.contains(text), "{message:?} lacks {text:?}");
        json
    };

    // A bad scene: the CLI's message, with its line and column.
    let broken = b"[body]\nhalf_extents = [1, 2]\n";
    let json = refused(
        post(&agent, &url("still=0"), broken),
        400,
        "expected an array of 3 numbers",
    );
    assert_eq!(
        (json["line"].as_u64(), json["column"].as_u64()),
        (Some(2), Some(16))
    );
    refused(post(&agent, &url("still=0"), b"[body\n"), 400, "");
    // A mesh by path is never read from the server's files, even one that exists there.
    let mesh = format!(
        "[body]\nmesh = \"{}/examples/l-bracket/l-bracket.obj\"\nmass = 1.0\n[motion]\ntype = \"torque_free\"\nomega = [0.1, 0.2, 1.0]\nduration = 1.0\n",
        env!("CARGO_MANIFEST_DIR")
    );
    let json = refused(
        post(&agent, &url("still=0"), mesh.as_bytes()),
        400,
        "reads no files of its own",
    );
    assert_eq!(json["line"].as_u64(), Some(2));
    // A body of parts is fine.
    let parts = post(&agent, &url("still=0"), &scene("dzhanibekov.toml"));
    assert_eq!(parts.status, 200);
    refused(
        post(&agent, &url("still=0"), &[0xff, 0xfe, 0x00]),
        400,
        "UTF-8",
    );
    // The query.
    refused(
        post(&agent, &url("format=tiff&still=0"), &top),
        400,
        "unknown format",
    );
    refused(
        post(&agent, &url("stil=0"), &top),
        400,
        "did you mean still",
    );
    refused(post(&agent, &url("still=0&still=1"), &top), 400, "twice");
    refused(post(&agent, &url("still=abc"), &top), 400, "still must be");
    refused(
        post(&agent, &url("still=99"), &top),
        400,
        "within the scene's duration",
    );
    refused(
        post(&agent, &url("size=0x10&still=0"), &top),
        400,
        "must be WxH",
    );
    refused(
        post(&agent, &url("format=png"), &top),
        400,
        "holds one frame",
    );
    refused(
        post(&agent, &url("format=gif&still=1"), &top),
        400,
        "is an animation",
    );
    refused(
        post(&agent, &url("still=1&quality=3"), &top),
        400,
        "quality is for",
    );
    // Over the service's limits.
    refused(
        post(&agent, &url("size=2000x1000&still=0"), &top),
        422,
        "--max-pixels",
    );
    refused(post(&agent, &url("frames=51"), &top), 422, "--max-frames");
    let big = vec![b'#'; 100_000];
    refused(
        post(&agent, &url("still=0"), &big),
        413,
        "over the limit of 65536 bytes",
    );
    // A scene that asks for more than the defaults of its own accord stays capped.
    let greedy = String::from_utf8(top.clone())
        .unwrap()
        .replace("duration = 8.0", "duration = 100000.0")
        .replace("fps = 30.0", "fps = 1.0\nmax_steps = 1000000000000");
    refused(
        post(&agent, &url("still=0"), greedy.as_bytes()),
        422,
        "max_steps",
    );
    // The wrong media type, method or route.
    let json_body = read(
        agent
            .post(url("still=0"))
            .header("Content-Type", "application/json")
            .send(&top[..])
            .unwrap(),
    );
    refused(json_body, 415, "application/toml");
    refused(get(&agent, &url("still=0")), 405, "method");
    refused(get(&agent, &server.url("/nowhere")), 404, "no such route");
    refused(
        get(&agent, &server.url("/v1/presets/spinning-top")),
        404,
        "there are",
    );

    // Every hostile scene of the CLI's tests: an answer below 500, or a render.
    let hostile = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/hostile");
    for entry in std::fs::read_dir(hostile).unwrap() {
        let path = entry.unwrap().path();
        let body = std::fs::read(&path).unwrap();
        let answer = post(&agent, &url("still=0&size=160x90"), &body);
        assert!(
            answer.status == 200 || (400..500).contains(&answer.status),
            "{}: {} {}",
            path.display(),
            answer.status,
            String::from_utf8_lossy(&answer.body)
        );
    }
    // Still serving.
    assert_eq!(get(&agent, &server.url("/healthz")).status, 200);
}

#[test]
fn presets_health_and_metrics_answer() {
    let server = Server::start(&[]);
    let agent = agent();
    let list = get(&agent, &server.url("/v1/presets"));
    assert_eq!(list.status, 200);
    let names: Vec<String> = list
        .json()
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap().to_string())
        .collect();
    let expected: Vec<&str> = rotviz_core::scene::presets()
        .iter()
        .map(|p| p.name)
        .collect();
    assert_eq!(names, expected);
    let toml = get(&agent, &server.url("/v1/presets/heavy-top"));
    assert_eq!(toml.status, 200);
    assert_eq!(toml.header("content-type"), Some("application/toml"));
    // The preset's TOML renders when posted back.
    let posted = post(
        &agent,
        &server.url("/v1/render?still=1&size=160x90"),
        &toml.body,
    );
    assert_eq!(posted.status, 200);
    let _ = post(
        &agent,
        &server.url("/v1/render?still=1&size=160x90"),
        &toml.body,
    );
    let _ = post(&agent, &server.url("/v1/render?still=oops"), &toml.body);

    let health = get(&agent, &server.url("/healthz"));
    assert_eq!(health.status, 200);
    assert_eq!(health.json()["status"], "ok");

    let metrics = get(&agent, &server.url("/metrics"));
    assert_eq!(metrics.status, 200);
    let text = String::from_utf8(metrics.body).unwrap();
    for needle in [
        r#"rotviz_http_requests_total{method="POST",route="/v1/render",status="200"} 2"#,
        r#"rotviz_http_requests_total{method="POST",route="/v1/render",status="400"} 1"#,
        r#"rotviz_http_requests_total{method="GET",route="/v1/presets/{name}",status="200"} 1"#,
        "rotviz_render_seconds_count 1",
        "rotviz_frames_rendered_total 1",
        "rotviz_cache_hits_total 1",
        "rotviz_cache_misses_total 1",
        "rotviz_queue_depth 0",
        "# EOF",
    ] {
        assert!(text.contains(needle), "{needle} not in\n{text}");
    }
}

/// 24 different requests at once on one worker with two places in the queue: each is answered,
/// each with its render or a 503 that says when to retry; then, with room, all render.
#[test]
fn concurrent_requests_are_all_answered_and_a_full_queue_says_retry() {
    let requests = 24;
    let fire = |server: &Server| -> Vec<Answer> {
        let agent = agent();
        let url = server.url("/v1/render?format=apng&frames=20&size=160x90");
        let top = String::from_utf8(scene("heavy-top.toml")).unwrap();
        let threads: Vec<_> = (0..requests)
            .map(|n| {
                let (agent, url) = (agent.clone(), url.clone());
                // A different scene text each, so the cache answers none of them.
                let body = format!("{top}\n# request {n}\n");
                std::thread::spawn(move || post(&agent, &url, body.as_bytes()))
            })
            .collect();
        threads.into_iter().map(|t| t.join().unwrap()).collect()
    };

    let tight = Server::start(&["--workers", "1", "--queue", "2"]);
    let answers = fire(&tight);
    assert_eq!(answers.len(), requests);
    let ok = answers.iter().filter(|a| a.status == 200).count();
    let busy: Vec<&Answer> = answers.iter().filter(|a| a.status == 503).collect();
    assert_eq!(ok + busy.len(), requests, "only 200 or 503");
    assert!(
        ok >= 1 && !busy.is_empty(),
        "{ok} rendered, {} refused",
        busy.len()
    );
    for a in &busy {
        let wait: u64 = a.header("retry-after").unwrap().parse().unwrap();
        assert!((1..=60).contains(&wait));
    }
    for a in answers.iter().filter(|a| a.status == 200) {
        assert_eq!(a.header("x-rotviz-frames"), Some("20"));
        assert_eq!(&a.body[1..4], b"PNG");
    }

    let roomy = Server::start(&["--workers", "2", "--queue", "32"]);
    let answers = fire(&roomy);
    assert!(answers.iter().all(|a| a.status == 200));
    let log = roomy.log();
    let lines = log.iter().filter(|l| l.contains("path=/v1/render")).count();
    assert_eq!(lines, requests, "one log line per request");
}

#[test]
fn a_render_past_its_time_is_a_504_and_frees_its_worker() {
    let server = Server::start(&[
        "--workers",
        "1",
        "--max-seconds",
        "0.5",
        "--max-frames",
        "5000",
    ]);
    let agent = agent();
    let top = scene("heavy-top.toml");
    let started = Instant::now();
    let slow = post(
        &agent,
        &server.url("/v1/render?format=apng&frames=5000&size=640x360"),
        &top,
    );
    assert_eq!(slow.status, 504, "{}", String::from_utf8_lossy(&slow.body));
    assert!(slow.json()["error"].as_str().unwrap().contains("ran out"));
    assert!(started.elapsed() < Duration::from_secs(20));
    let next = post(&agent, &server.url("/v1/render?still=1&size=160x90"), &top);
    assert_eq!(next.status, 200);
    let metrics = String::from_utf8(get(&agent, &server.url("/metrics")).body).unwrap();
    assert!(metrics.contains("rotviz_timeouts_total 1"), "{metrics}");
}

#[test]
fn sigterm_finishes_the_render_in_flight_then_exits_zero() {
    let mut server = Server::start(&["--workers", "1"]);
    let url = server.url("/v1/render?format=apng&frames=90&size=640x360");
    let top = scene("heavy-top.toml");
    let in_flight = std::thread::spawn(move || post(&agent(), &url, &top));
    // Wait until the worker has it.
    let agent = agent();
    let until = Instant::now() + Duration::from_secs(30);
    loop {
        let health = get(&agent, &server.url("/healthz")).json();
        if health["in_flight"] == 1 {
            break;
        }
        assert!(Instant::now() < until, "the render never started");
        std::thread::sleep(Duration::from_millis(10));
    }
    server.terminate();
    let answer = in_flight.join().unwrap();
    assert_eq!(answer.status, 200, "the request in flight is finished");
    assert_eq!(answer.header("x-rotviz-frames"), Some("90"));
    assert_eq!(server.wait_exit(Duration::from_secs(30)), Some(0));
    // Nothing listens any more.
    assert!(agent.get(server.url("/healthz")).call().is_err());
    assert!(server.log().iter().any(|l| l.contains("stopping")));
}

#[test]
fn a_client_that_never_sends_its_scene_gets_a_408() {
    use std::io::{Read, Write};
    let server = Server::start(&["--body-seconds", "0.5"]);
    let address = server.base.strip_prefix("http://").unwrap();
    let mut stream = std::net::TcpStream::connect(address).unwrap();
    stream
        .set_read_timeout(Some(Duration::from_secs(20)))
        .unwrap();
    // Promises 100 bytes, sends 10.
    stream
        .write_all(
            b"POST /v1/render?still=0 HTTP/1.1\r\nHost: x\r\nContent-Length: 100\r\n\r\nname = \"x\"",
        )
        .unwrap();
    let started = Instant::now();
    let mut answer = String::new();
    let _ = stream.read_to_string(&mut answer);
    assert!(answer.starts_with("HTTP/1.1 408"), "{answer}");
    assert!(answer.contains("--body-seconds"), "{answer}");
    assert!(started.elapsed() < Duration::from_secs(10));
    assert_eq!(get(&agent(), &server.url("/healthz")).status, 200);
}

/// The playground and the viewer it runs: their types, and caching (the page never, the assets
/// a day, revalidated by ETag).
#[test]
fn the_playground_and_its_assets_come_with_their_types_and_caching() {
    let server = Server::start(&[]);
    let agent = agent();
    let page = get(&agent, &server.url("/"));
    assert_eq!(page.status, 200);
    assert_eq!(
        page.header("content-type"),
        Some("text/html; charset=utf-8")
    );
    assert_eq!(page.header("cache-control"), Some("no-cache"));
    let html = String::from_utf8(page.body).unwrap();
    assert!(html.contains("<textarea id=\"editor\"") && html.contains("src=\"/assets/viewer.js\""));
    // Nothing from outside the binary.
    assert!(
        !html.contains("http://") && !html.contains("https://"),
        "an outside link"
    );
    for (path, kind, bytes) in [
        (
            "/assets/rotviz-viewer.wasm",
            "application/wasm",
            std::fs::read(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/crates/rotviz-web/dist/rotviz-viewer.wasm"
            ))
            .unwrap(),
        ),
        (
            "/assets/viewer.js",
            "text/javascript; charset=utf-8",
            std::fs::read(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/crates/rotviz-web/assets/viewer.js"
            ))
            .unwrap(),
        ),
        // The viewer's module carries no fonts: the playground fetches each face.
        (
            "/assets/fonts/0",
            "font/otf",
            rotviz_core::figure::Typeface::Sans.data().to_vec(),
        ),
        (
            "/assets/fonts/2",
            "font/otf",
            rotviz_core::figure::Typeface::Tex.data().to_vec(),
        ),
    ] {
        let asset = get(&agent, &server.url(path));
        assert_eq!(asset.status, 200, "{path}");
        assert_eq!(asset.header("content-type"), Some(kind), "{path}");
        assert_eq!(asset.header("cache-control"), Some("public, max-age=86400"));
        assert!(asset.body == bytes, "{path}: not the binary's file");
        let etag = asset.header("etag").unwrap().to_string();
        assert!(etag.starts_with('"') && etag.len() == 34, "{etag}");
        let again = read(
            agent
                .get(&server.url(path))
                .header("If-None-Match", &etag)
                .call()
                .unwrap(),
        );
        assert_eq!(again.status, 304, "{path}");
        assert!(again.body.is_empty());
    }
    assert_eq!(get(&agent, &server.url("/assets/nothing.js")).status, 404);
    for face in ["3", "x", "-1"] {
        let path = format!("/assets/fonts/{face}");
        assert_eq!(get(&agent, &server.url(&path)).status, 404, "{path}");
    }
}

/// A recorded motion reaches the service inline (`samples`): the CLI's still, byte for byte;
/// one naming a log file is a 400 that says to write the samples inline (it reads no files).
#[test]
fn a_recorded_motion_is_served_inline_and_a_file_refused() {
    let server = Server::start(&[]);
    let agent = agent();
    let inline = b"[body]\nhalf_extents = [0.6, 0.4, 0.15]\nmass = 1.0\n[motion]\ntype = \"recorded\"\nsamples = [[0.0, 1.0, 0.0, 0.0, 0.0], [1.0, 0.92388, 0.0, 0.0, 0.38268], [2.0, 0.70711, 0.0, 0.0, 0.70711]]\n";
    let url = server.url("/v1/render?still=1.5&size=320x180");
    let answer = post(&agent, &url, inline);
    assert_eq!(
        answer.status,
        200,
        "{}",
        String::from_utf8_lossy(&answer.body)
    );
    assert_eq!(answer.header("content-type"), Some("image/png"));
    let dir = common::scratch("serve-recorded");
    let scene = dir.join("inline.toml");
    std::fs::write(&scene, inline).unwrap();
    let png = dir.join("still.png");
    let (code, _, err) = common::rotviz(&[
        "render",
        scene.to_str().unwrap(),
        "--still",
        "1.5",
        "--size",
        "320x180",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        std::fs::read(&png).unwrap() == answer.body,
        "the service's still differs from the CLI's"
    );
    let from_file = b"[body]\nhalf_extents = [0.6, 0.4, 0.15]\nmass = 1.0\n[motion]\ntype = \"recorded\"\nfile = \"/etc/passwd\"\n";
    let answer = post(&agent, &url, from_file);
    assert_eq!(answer.status, 400);
    let message = answer.json()["error"].as_str().unwrap().to_string();
    assert!(
        message.contains("reads no files") && message.contains("samples = [[t, w, x, y, z]"),
        "{message}"
    );
}
