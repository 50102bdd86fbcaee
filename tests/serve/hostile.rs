//! Clients that misbehave, over raw sockets (a client library would hide what they do): idle
//! uploads, huge declared bodies, reuse after a refusal, invented methods, half-sent heads, a
//! shutdown whose grace runs out.

use std::io::{Read, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

use super::{Server, agent, get, post, scene};

fn connect(server: &Server) -> TcpStream {
    let address = server.base.strip_prefix("http://").unwrap();
    let stream = TcpStream::connect(address).unwrap();
    stream
        .set_read_timeout(Some(Duration::from_secs(30)))
        .unwrap();
    stream
}

/// One HTTP/1.1 response read off `stream`: status, head (lower-cased) and body; `None` when
/// the server closed the connection first.
fn response(stream: &mut TcpStream) -> Option<(u16, String, Vec<u8>)> {
    let mut bytes = Vec::new();
    let mut buffer = [0u8; 4096];
    let head_end = loop {
        if let Some(i) = bytes.windows(4).position(|w| w == b"\r\n\r\n") {
            break i + 4;
        }
        match stream.read(&mut buffer) {
            Ok(0) | Err(_) => return None,
            Ok(n) => bytes.extend_from_slice(&buffer[..n]),
        }
    };
    let head = String::from_utf8_lossy(&bytes[..head_end]).to_ascii_lowercase();
    let status = head.split_whitespace().nth(1)?.parse().ok()?;
    let length: usize = head
        .lines()
        .find_map(|l| l.strip_prefix("content-length:"))
        .map_or(0, |v| v.trim().parse().unwrap());
    let mut body = bytes[head_end..].to_vec();
    while body.len() < length {
        match stream.read(&mut buffer) {
            Ok(0) | Err(_) => return None,
            Ok(n) => body.extend_from_slice(&buffer[..n]),
        }
    }
    Some((status, head, body))
}

fn wait_for(server: &Server, what: &str, ready: impl Fn(&serde_json::Value) -> bool) {
    let agent = agent();
    let until = Instant::now() + Duration::from_secs(60);
    while !ready(&get(&agent, &server.url("/healthz")).json()) {
        assert!(Instant::now() < until, "never: {what}");
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// Ten connections that promise a body and send none hold upload places, not renders: a real
/// request among them is drawn in its normal time.
#[test]
fn idle_uploads_do_not_block_a_real_request() {
    let server = Server::start(&["--workers", "1", "--queue", "2", "--body-seconds", "20"]);
    let agent = agent();
    let top = scene("heavy-top.toml");
    let url = server.url("/v1/render?still=1&size=160x90");
    let timed = |body: &[u8]| {
        let started = Instant::now();
        let answer = post(&agent, &url, body);
        (answer, started.elapsed())
    };
    let (first, alone) = timed(&top);
    assert_eq!(first.status, 200);
    let idle: Vec<TcpStream> = (0..10)
        .map(|_| {
            let mut s = connect(&server);
            s.write_all(b"POST /v1/render?still=0 HTTP/1.1\r\nHost: x\r\nContent-Type: application/toml\r\nContent-Length: 500\r\n\r\n")
                .unwrap();
            s
        })
        .collect();
    std::thread::sleep(Duration::from_millis(300));
    // Another scene text, so the cache does not answer it.
    let other = [top.as_slice(), b"\n# another\n"].concat();
    let (answer, among) = timed(&other);
    assert_eq!(
        answer.status,
        200,
        "{}",
        String::from_utf8_lossy(&answer.body)
    );
    assert!(
        among < alone * 3 + Duration::from_secs(2),
        "{among:?} among idle uploads against {alone:?} alone"
    );
    drop(idle);
}

/// A declared body over --max-body is refused at once, before a byte of it is waited for, and
/// the server says it closes the connection.
#[test]
fn a_declared_oversize_body_is_413_at_once() {
    let server = Server::start(&["--body-seconds", "20"]);
    let mut s = connect(&server);
    let started = Instant::now();
    s.write_all(
        b"POST /v1/render?still=0 HTTP/1.1\r\nHost: x\r\nContent-Length: 99999999999\r\n\r\n",
    )
    .unwrap();
    let (status, head, body) = response(&mut s).expect("an answer");
    assert_eq!(status, 413, "{head}");
    assert!(started.elapsed() < Duration::from_secs(3));
    assert!(head.contains("connection: close"), "{head}");
    let body = String::from_utf8_lossy(&body);
    assert!(
        body.contains("99999999999 bytes") && body.contains("--max-body"),
        "{body}"
    );
}

/// A request refused with 503 for a full queue has had its body read: the connection stays
/// usable, and the next request on it is answered.
#[test]
fn a_503_leaves_the_keep_alive_connection_usable() {
    let server = Server::start(&["--workers", "1", "--queue", "1", "--max-frames", "5000"]);
    let top = String::from_utf8(scene("heavy-top.toml")).unwrap();
    let slow = server.url("/v1/render?format=apng&frames=400&size=320x180");
    let busy: Vec<_> = (0..2)
        .map(|n| {
            let url = slow.clone();
            let body = format!("{top}\n# slow {n}\n");
            std::thread::spawn(move || post(&agent(), &url, body.as_bytes()).status)
        })
        .collect();
    wait_for(&server, "one drawn, one waiting", |h| {
        h["in_flight"] == 1 && h["queued"] == 1
    });
    let mut s = connect(&server);
    let body = format!("{top}\n# refused\n");
    let request = format!(
        "POST /v1/render?still=1&size=160x90 HTTP/1.1\r\nHost: x\r\nContent-Type: application/toml\r\nContent-Length: {}\r\n\r\n{body}",
        body.len()
    );
    s.write_all(request.as_bytes()).unwrap();
    let (status, head, _) = response(&mut s).expect("an answer");
    assert_eq!(status, 503, "{head}");
    assert!(head.contains("retry-after:"), "{head}");
    assert!(!head.contains("connection: close"), "{head}");
    s.write_all(b"GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n")
        .unwrap();
    let (status, _, body) = response(&mut s).expect("the same connection answers again");
    assert_eq!(status, 200, "{}", String::from_utf8_lossy(&body));
    for t in busy {
        assert_eq!(t.join().unwrap(), 200);
    }
}

/// Invented methods fold into one label: /metrics stays small whatever clients send.
#[test]
fn metric_labels_come_from_a_closed_set() {
    let server = Server::start(&[]);
    for n in 0..200 {
        let mut s = connect(&server);
        let method: String = format!("X{n}{}", "Q".repeat(2000));
        s.write_all(format!("{method} /v1/render HTTP/1.1\r\nHost: x\r\n\r\n").as_bytes())
            .unwrap();
        let _ = response(&mut s);
    }
    let metrics = String::from_utf8(get(&agent(), &server.url("/metrics")).body).unwrap();
    assert!(metrics.len() < 20_000, "{} bytes", metrics.len());
    assert!(metrics.contains("method=\"other\""), "{metrics}");
    for line in metrics
        .lines()
        .filter(|l| l.starts_with("rotviz_http_requests"))
    {
        let method = line.split("method=\"").nth(1).unwrap().split('"').next();
        assert!(
            matches!(
                method,
                Some("GET" | "POST" | "HEAD" | "PUT" | "DELETE" | "OPTIONS" | "PATCH" | "other")
            ),
            "{line}"
        );
    }
    assert!(server.log().iter().all(|l| l.len() < 1000));
}

/// Connections that send half a request head are closed after --header-seconds, and one left
/// open does not hold up a shutdown.
#[test]
fn half_sent_heads_are_closed_and_do_not_delay_shutdown() {
    let mut server = Server::start(&["--header-seconds", "1", "--shutdown-grace", "30"]);
    let mut halves: Vec<TcpStream> = (0..20)
        .map(|_| {
            let mut s = connect(&server);
            s.write_all(b"GET /healthz HTTP/1.1\r\nHo").unwrap();
            s
        })
        .collect();
    let started = Instant::now();
    for s in &mut halves {
        let mut buffer = [0u8; 256];
        // Closed: end of stream (or a reset), not a timeout.
        match s.read(&mut buffer) {
            Ok(0) => {}
            Err(e) => assert!(
                !matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                ),
                "{e}"
            ),
            Ok(n) => assert!(
                String::from_utf8_lossy(&buffer[..n]).starts_with("HTTP/1.1 4"),
                "{}",
                String::from_utf8_lossy(&buffer[..n])
            ),
        }
    }
    assert!(started.elapsed() < Duration::from_secs(10));
    // One more, half sent, then SIGTERM: the server does not wait 30 s for it.
    let mut late = connect(&server);
    late.write_all(b"GET /healthz HTTP/1.1\r\nHo").unwrap();
    let stopping = Instant::now();
    server.terminate();
    assert_eq!(server.wait_exit(Duration::from_secs(10)), Some(0));
    assert!(stopping.elapsed() < Duration::from_secs(5));
}

/// The children of the process `pid` (every thread's).
fn children(pid: u32) -> Vec<u32> {
    let mut found = Vec::new();
    let Ok(tasks) = std::fs::read_dir(format!("/proc/{pid}/task")) else {
        return found;
    };
    for task in tasks.flatten() {
        if let Ok(text) = std::fs::read_to_string(task.path().join("children")) {
            found.extend(
                text.split_whitespace()
                    .filter_map(|p| p.parse::<u32>().ok()),
            );
        }
    }
    found
}

/// When the shutdown grace runs out, the request in flight gets a clear 503, its render stops,
/// the ffmpeg it ran is killed and reaped, and the exit status (3) says the stop was cut short.
#[test]
fn the_grace_cut_off_answers_503_kills_ffmpeg_and_exits_3() {
    let ffmpeg_installed = rotviz_output::find_ffmpeg().is_ok();
    if !ffmpeg_installed {
        // CI installs ffmpeg; without it the cut-off is still checked, on an APNG.
        println!("ffmpeg is not installed: checking the cut-off with an APNG only");
    }
    let format = if ffmpeg_installed { "webm" } else { "apng" };
    let mut server = Server::start(&[
        "--workers",
        "1",
        "--shutdown-grace",
        "1",
        "--max-frames",
        "20000",
        "--max-seconds",
        "600",
    ]);
    let url = server.url(&format!(
        "/v1/render?format={format}&frames=20000&size=320x180"
    ));
    let top = scene("heavy-top.toml");
    let in_flight = std::thread::spawn(move || post(&agent(), &url, &top));
    wait_for(&server, "the render started", |h| h["in_flight"] == 1);
    let ffmpeg: Vec<u32> = if format == "webm" {
        let until = Instant::now() + Duration::from_secs(20);
        loop {
            let found = children(server.child.id());
            if !found.is_empty() {
                break found;
            }
            assert!(Instant::now() < until, "no ffmpeg child appeared");
            std::thread::sleep(Duration::from_millis(20));
        }
    } else {
        Vec::new()
    };
    let stopping = Instant::now();
    server.terminate();
    let answer = in_flight.join().unwrap();
    assert_eq!(answer.status, 503);
    let message = answer.json()["error"].as_str().unwrap().to_string();
    assert!(
        message.contains("shutting down") && message.contains("--shutdown-grace"),
        "{message}"
    );
    assert_eq!(answer.header("connection"), Some("close"));
    assert_eq!(server.wait_exit(Duration::from_secs(20)), Some(3));
    assert!(stopping.elapsed() < Duration::from_secs(15));
    for pid in ffmpeg {
        assert!(
            !std::path::Path::new(&format!("/proc/{pid}")).exists(),
            "ffmpeg {pid} outlived the server"
        );
    }
    let log = server.log().join("\n");
    assert!(log.contains("grace of 1 s passed"), "{log}");
    assert!(log.contains("cut short"), "{log}");
}

/// Errors are JSON and echo at most a clipped piece of what the client sent.
#[test]
fn odd_requests_get_short_json_reasons() {
    let server = Server::start(&[]);
    let agent = agent();
    let top = scene("heavy-top.toml");
    let json = |a: &super::Answer| {
        assert_eq!(
            a.header("content-type"),
            Some("application/json"),
            "{}",
            String::from_utf8_lossy(&a.body)
        );
        a.json()["error"].as_str().unwrap().to_string()
    };
    let answer = get(&agent, &server.url("/v1/presets/%FF"));
    assert_eq!(answer.status / 100, 4);
    json(&answer);
    let long = "9".repeat(5000);
    let answer = post(
        &agent,
        &server.url(&format!("/v1/render?still={long}")),
        &top,
    );
    assert_eq!(answer.status, 400);
    let message = json(&answer);
    assert!(message.len() < 300, "{message}");
    assert!(message.contains("5000 characters"), "{message}");
    let answer = post(&agent, &server.url("/v1/render?still=1e308"), &top);
    assert_eq!(answer.status, 400);
    let message = json(&answer);
    assert!(
        message.contains("1e308") && message.len() < 200,
        "{message}"
    );
    // A scene whose whole run is over its frame limit: a still of it is one frame (drawn), the
    // run is work over a limit (422, at the duration's line), not a bad scene (400).
    let long = String::from_utf8(scene("ex14-symmetric-box.toml"))
        .unwrap()
        .replace("duration = 10.0", "duration = 40000.0");
    let answer = post(
        &agent,
        &server.url("/v1/render?still=1&size=160x90"),
        long.as_bytes(),
    );
    assert_eq!(
        answer.status,
        200,
        "{}",
        String::from_utf8_lossy(&answer.body)
    );
    let answer = post(
        &agent,
        &server.url("/v1/render?format=apng&size=160x90"),
        long.as_bytes(),
    );
    assert_eq!(answer.status, 422);
    let message = json(&answer);
    assert!(
        message.contains("max_frames") && message.contains("scene:13:"),
        "{message}"
    );
    // A compressed body is refused, not read as a scene.
    let mut s = connect(&server);
    s.write_all(b"POST /v1/render?still=0 HTTP/1.1\r\nHost: x\r\nContent-Encoding: gzip\r\nContent-Length: 4\r\n\r\n\x1f\x8b\x08\x00")
        .unwrap();
    let (status, _, body) = response(&mut s).expect("an answer");
    assert_eq!(status, 415);
    assert!(String::from_utf8_lossy(&body).contains("Content-Encoding gzip"));
}

/// A scene over the service's `--max-steps` is refused before its motion is integrated,
/// however high it raises its own `output.max_steps`.
#[test]
fn max_steps_caps_a_scene_motion() {
    let server = Server::start(&["--max-steps", "150000"]);
    let agent = agent();
    let url = server.url("/v1/render?still=1&size=160x90");
    let top = scene("heavy-top.toml");
    assert_eq!(post(&agent, &url, &top).status, 200);
    // The preset's 8 s are 100 001 steps of its top; 16 s are 200 001, over 150 000, whatever
    // the scene says.
    let greedy = String::from_utf8(top)
        .unwrap()
        .replace("duration = 8.0", "duration = 16.0")
        .replace("fps = 30.0", "fps = 30.0\nmax_steps = 1000000000");
    let answer = post(&agent, &url, greedy.as_bytes());
    let body = String::from_utf8_lossy(&answer.body);
    assert_eq!(answer.status, 422, "{body}");
    assert!(body.contains("200001") && body.contains("150000"), "{body}");
}
