//! Load benchmark of `rotviz serve`: the release binary on an ephemeral port, several clients at
//! once, each request a different scene text (so the cache answers none), then the same
//! request again and again (the cache answers all). Prints requests/s and p50/p99 latency per
//! job, and the server's memory after all of them.
//!
//! `cargo bench --bench serve` (ROTVIZ_BENCH_CLIENTS, ROTVIZ_BENCH_REQUESTS to change the load,
//! ROTVIZ_BENCH_CACHE_MIB the server's --cache-mib;
//! ROTVIZ_BENCH_TRACE=1 prints every request: index, per-client count, ms, cache).

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn env_number(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Kilobytes of a /proc/PID/status field (VmRSS, VmHWM).
fn memory_kib(pid: u32, field: &str) -> Option<u64> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let line = status.lines().find(|l| l.starts_with(field))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let i = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[i]
}

struct Outcome {
    seconds: f64,
    latencies_ms: Vec<f64>,
    statuses: Vec<u16>,
}

/// `requests` POSTs of `scene_of(n)` to `url` from `clients` threads, on `agent`'s kept-alive
/// connections (a new connection costs ureq 15–35 ms here, curl under 1 ms, so the benchmark
/// measures the server on warm connections, as a client that keeps them would see it).
fn load(
    agent: &ureq::Agent,
    url: &str,
    clients: usize,
    requests: usize,
    scene_of: &(dyn Fn(usize) -> String + Sync),
) -> Outcome {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let started = Instant::now();
    let results: Vec<(f64, u16)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..clients)
            .map(|_| {
                let (agent, next) = (agent.clone(), &next);
                scope.spawn(move || {
                    let mut mine = Vec::new();
                    loop {
                        let n = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        if n >= requests {
                            return mine;
                        }
                        let body = scene_of(n);
                        let sent = Instant::now();
                        let mut response = agent
                            .post(url)
                            .header("Content-Type", "application/toml")
                            .send(body.as_bytes())
                            .expect("the server answers");
                        let status = response.status().as_u16();
                        let cache = response
                            .headers()
                            .get("x-rotviz-cache")
                            .and_then(|v| v.to_str().ok())
                            .unwrap_or("-")
                            .to_string();
                        let _ = response
                            .body_mut()
                            .with_config()
                            .limit(256 << 20)
                            .read_to_vec();
                        mine.push((sent.elapsed().as_secs_f64() * 1e3, status));
                        if std::env::var_os("ROTVIZ_BENCH_TRACE").is_some() {
                            eprintln!(
                                "{n} {} {:.2} {cache}",
                                mine.len(),
                                sent.elapsed().as_secs_f64() * 1e3
                            );
                        }
                    }
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    let seconds = started.elapsed().as_secs_f64();
    let mut latencies_ms: Vec<f64> = results.iter().map(|r| r.0).collect();
    latencies_ms.sort_by(f64::total_cmp);
    Outcome {
        seconds,
        latencies_ms,
        statuses: results.iter().map(|r| r.1).collect(),
    }
}

fn report(name: &str, o: &Outcome) {
    let ok = o.statuses.iter().filter(|&&s| s == 200).count();
    let l = &o.latencies_ms;
    println!(
        "{name:<44} {:>4} requests  {:>7.1} req/s  p50 {:>7.1} ms  p99 {:>7.1} ms  ({ok} ok, {} other)",
        l.len(),
        l.len() as f64 / o.seconds,
        percentile(l, 0.5),
        percentile(l, 0.99),
        o.statuses.len() - ok,
    );
}

fn main() {
    // `cargo bench` passes --bench; nothing else is read from the arguments.
    let clients = env_number("ROTVIZ_BENCH_CLIENTS", 4);
    let requests = env_number("ROTVIZ_BENCH_REQUESTS", 200);
    let cache_mib = env_number("ROTVIZ_BENCH_CACHE_MIB", 256).to_string();
    let mut server = Command::new(env!("CARGO_BIN_EXE_rotviz"))
        .args(["serve", "--listen", "127.0.0.1:0", "--queue", "64"])
        .args(["--cache-mib", &cache_mib])
        .stderr(Stdio::piped())
        .spawn()
        .expect("rotviz serve starts");
    let mut lines = BufReader::new(server.stderr.take().unwrap()).lines();
    let mut base = String::new();
    for line in lines.by_ref() {
        let line = line.unwrap();
        if let Some(rest) = line.strip_prefix("rotviz: listening on ") {
            println!("{line}");
            base = rest.split_whitespace().next().unwrap().to_string();
            break;
        }
    }
    // The request log goes on; keep reading it so the server never blocks on a full pipe.
    std::thread::spawn(move || for _ in lines {});
    let pid = server.id();
    println!(
        "{clients} clients; server memory at start: RSS {} MiB",
        memory_kib(pid, "VmRSS").unwrap_or(0) / 1024
    );
    let top = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/heavy-top.toml"
    ))
    .unwrap();
    let agent: ureq::Agent = ureq::Agent::config_builder()
        .http_status_as_error(false)
        .timeout_global(Some(Duration::from_secs(300)))
        .max_idle_connections_per_host(64)
        .max_idle_connections(64)
        .build()
        .into();
    // A scene text never sent before, so the cache cannot answer it.
    let sent = std::sync::atomic::AtomicUsize::new(0);
    let distinct = |_: usize| {
        let n = sent.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        format!("{top}\n# request {n}\n")
    };
    let same = |_: usize| top.clone();
    let still = format!("{base}/v1/render?still=1&size=320x180");
    let apng = format!("{base}/v1/render?format=apng&frames=30&size=320x180");
    // Warm-up: each client's connection, the first use of each path (pipelines, glyph atlas).
    let _ = load(&agent, &still, clients, 2 * clients, &distinct);
    let _ = load(&agent, &apng, 1, 1, &distinct);
    report(
        "320x180 still PNG, cache misses",
        &load(&agent, &still, clients, requests, &distinct),
    );
    let _ = load(&agent, &still, 1, 1, &same); // now in the cache
    report(
        "320x180 still PNG, cache hits",
        &load(&agent, &still, clients, requests, &same),
    );
    let apngs = (requests / 5).max(10);
    report(
        "30-frame 320x180 APNG, cache misses",
        &load(&agent, &apng, clients, apngs, &distinct),
    );
    let _ = load(&agent, &apng, 1, 1, &same);
    report(
        "30-frame 320x180 APNG, cache hits",
        &load(&agent, &apng, clients, apngs, &same),
    );
    println!(
        "server memory after {} requests: RSS {} MiB, peak {} MiB",
        2 * requests + 2 * apngs + 3 + 2 * clients,
        memory_kib(pid, "VmRSS").unwrap_or(0) / 1024,
        memory_kib(pid, "VmHWM").unwrap_or(0) / 1024
    );
    let _ = Command::new("kill")
        .args(["-TERM", &pid.to_string()])
        .status();
    let _ = server.wait();
}
