//! The fuzz targets' bodies: each takes arbitrary bytes to a parser's real entry point, the
//! one the command line calls, and on to what is built from what it accepts (a motion, a
//! frame, its display list). Any panic is a bug; an `Err` is the parser doing its job.
//!
//! `fuzz/` (cargo-fuzz, nightly) calls these under libFuzzer; `tests/replay.rs` calls them on
//! every committed corpus input and past crash on stable, in `cargo test`. Files a parser
//! reads by path (meshes, logs, manifests, diff configurations) are written to a scratch folder
//! of this process first, so the path the user takes is the path fuzzed.

use std::path::{Path, PathBuf};

use rotviz_core::figure::Figure;
use rotviz_core::scene::Scene;

/// A target's body: arbitrary bytes in, whether the parser accepted them out.
pub type Target = fn(&[u8]) -> bool;

/// The targets by name (`fuzz/fuzz_targets/NAME.rs`, `fuzz/corpus/NAME/`), with their bodies;
/// a body says whether the parser accepted the input.
pub const TARGETS: &[(&str, Target)] = &[
    ("scene", scene),
    ("mesh", mesh),
    ("log", log),
    ("manifest", manifest),
    ("diff_config", diff_config),
    ("http", http),
];

/// This process's scratch folder (created once; one per process, so parallel fuzz jobs and
/// test threads of other processes do not share files).
fn scratch() -> &'static Path {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("rotviz-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a scratch folder");
        dir
    })
}

/// A scratch sub-folder of its own for `what` on this thread, emptied.
fn fresh(what: &str) -> PathBuf {
    let dir = scratch().join(format!("{what}-{:?}", std::thread::current().id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

/// A scene the parser accepted, taken as far as a still takes it without an adapter: its
/// motion, and the figure halfway through with its display list. (One still, not several: a
/// Poinsot construction's trail under AddressSanitizer took most of the 1 s an input has.)
fn draw(scene: &Scene) -> bool {
    let Ok(motion) = scene.build_motion() else {
        return false;
    };
    let figure = Figure::new(scene, &motion);
    let [w, h] = scene.output.size;
    // The display list at a small size: the geometry is the same, the work less.
    let (w, h) = (w.clamp(1, 320), h.clamp(1, 180));
    let frame = figure.frame(&motion, scene.duration / 2.0);
    std::hint::black_box(rotviz_vector::Drawing::of_frame(&frame, w, h));
    true
}

/// Scene text (TOML) → the checked scene → its motion and a still's display list. Within
/// caps a tenth of the default step budget: a motion at the full budget takes about 1.6 s by
/// design (`DEFAULT_MAX_STEPS`), past libFuzzer's second an input; what is fuzzed is that the
/// budget is checked and bounds the work, at any size.
pub fn scene(data: &[u8]) -> bool {
    let Ok(text) = std::str::from_utf8(data) else {
        return false;
    };
    let caps = rotviz_core::scene::Limits {
        max_steps: rotviz_core::scene::DEFAULT_MAX_STEPS / 10,
        ..Default::default()
    };
    Scene::parse_within(text, "fuzz.toml", "fuzz", &caps).is_ok_and(|scene| draw(&scene))
}

/// A mesh file as a scene's `[body] mesh` loads it: the first byte picks binary or ASCII STL
/// or OBJ, the rest is the file; then its mass properties and the figure.
pub fn mesh(data: &[u8]) -> bool {
    let Some((&pick, file)) = data.split_first() else {
        return false;
    };
    let name = ["part.stl", "part.obj"][usize::from(pick & 1)];
    let dir = fresh("mesh");
    std::fs::write(dir.join(name), file).expect("scratch write");
    let text = format!(
        "name = \"mesh\"\n[body]\nmesh = \"{name}\"\ndensity = 1000.0\n\
         [motion]\ntype = \"torque_free\"\nomega = [0.1, 2.0, 0.3]\nduration = 1.0\n"
    );
    Scene::parse_in(&text, "fuzz.toml", "mesh", &dir).is_ok_and(|scene| {
        std::hint::black_box(rotviz_core::simulate::inertia_text(&scene));
        draw(&scene)
    })
}

/// A log file given in place of a scene (`rotviz render flight.csv`): the first byte picks
/// the format by its file name, the rest is the file.
pub fn log(data: &[u8]) -> bool {
    let Some((&pick, file)) = data.split_first() else {
        return false;
    };
    const NAMES: [&str; 6] = [
        "log.csv", "log.tum", "log.txt", "log.ulg", "log.mcap", "log.aem",
    ];
    let name = NAMES[usize::from(pick) % NAMES.len()];
    let dir = fresh("log");
    let path = dir.join(name);
    std::fs::write(&path, file).expect("scratch write");
    matches!(Scene::for_log(&path), Some(Ok(log)) if draw(&log.scene))
}

/// A frame folder's `manifest.json` as `--resume` reads it: parsed, compared with itself, and
/// the frames it lists checked against the folder (one frame file is there to be found).
pub fn manifest(data: &[u8]) -> bool {
    use rotviz_output::sequence::{Manifest, reusable_frames};
    let dir = fresh("manifest");
    std::fs::write(dir.join("manifest.json"), data).expect("scratch write");
    std::fs::write(dir.join("frame_00000.png"), PIXEL_PNG).expect("scratch write");
    let Some(manifest) = Manifest::read(&dir.join("manifest.json")) else {
        return false;
    };
    std::hint::black_box(manifest.same_render(&manifest));
    std::hint::black_box(manifest.setting_differing_from(&manifest));
    let times = rotviz_core::scene::FrameTimes {
        count: manifest.frame_count.min(100_000),
        fps: manifest.fps,
        duration: manifest.frame_count as f64 / manifest.fps,
    };
    std::hint::black_box(reusable_frames(&dir, &manifest, &times));
    true
}

/// A `diff.toml` in the expected folder, as `rotviz diff EXPECTED ACTUAL` reads it: masks and
/// tolerances by file name, applied to a pair of frames.
pub fn diff_config(data: &[u8]) -> bool {
    let dir = fresh("diff");
    let (expected, actual) = (dir.join("expected"), dir.join("actual"));
    for side in [&expected, &actual] {
        std::fs::create_dir_all(side).expect("scratch folder");
        std::fs::write(side.join("frame_00000.png"), PIXEL_PNG).expect("scratch write");
    }
    std::fs::write(expected.join("diff.toml"), data).expect("scratch write");
    let request = rotviz_diff::DiffRequest {
        expected,
        actual,
        max_pixels: 40_000_000,
        ..Default::default()
    };
    rotviz_diff::run(&request).is_ok()
}

/// The service as the harness runs it: the real router, connection handling and workers, on
/// the CPU backend, with limits smaller than the defaults so that every render it admits
/// finishes well inside libFuzzer's second an input (each limit's check is the real one).
fn service() -> &'static rotviz_serve::InProcess {
    static SERVICE: std::sync::OnceLock<rotviz_serve::InProcess> = std::sync::OnceLock::new();
    SERVICE.get_or_init(|| {
        let mut o = rotviz_serve::ServeOptions::new("in-process");
        o.workers = 1;
        o.queue = 2;
        o.backend = rotviz_pipeline::Backend::Cpu;
        o.max_pixels = 320 * 180;
        o.max_frames = 6;
        o.max_seconds = 0.3;
        o.max_steps = 1_000_000;
        o.body_seconds = 0.2;
        o.header_seconds = 0.2;
        o.cache_bytes = 4 << 20;
        rotviz_serve::InProcess::start(o).expect("the CPU backend opens anywhere")
    })
}

/// Seconds an exchange may take before the harness calls it a hang: every render is bounded
/// by the limits above, every body by `body_seconds`.
const EXCHANGE_SECONDS: f64 = 3.0;

/// Raw bytes as one connection's client sends them (request line, headers, body, perhaps
/// several requests), to the service; its answers must parse as HTTP/1.1 responses and none
/// may be a 500 (bad input is a 4xx). Accepted: some answer is a 2xx.
pub fn http(data: &[u8]) -> bool {
    let within = std::time::Duration::from_secs_f64(EXCHANGE_SECONDS);
    let started = std::time::Instant::now();
    let answer = service().exchange(data, within);
    assert!(
        started.elapsed() < within,
        "the service did not close the connection within {EXCHANGE_SECONDS} s"
    );
    let statuses = responses(&answer);
    assert!(
        !statuses.contains(&500),
        "a 500 answer: {}",
        String::from_utf8_lossy(&answer[..answer.len().min(600)])
    );
    statuses.iter().any(|s| (200..300).contains(s))
}

/// The status of each response in `bytes`, which must be whole HTTP/1.1 responses one after
/// another (a body by its Content-Length, chunked, or to the end where the connection closed).
fn responses(mut bytes: &[u8]) -> Vec<u16> {
    let mut statuses = Vec::new();
    while !bytes.is_empty() {
        let mut headers = [httparse::EMPTY_HEADER; 32];
        let mut response = httparse::Response::new(&mut headers);
        let head = match response.parse(bytes) {
            Ok(httparse::Status::Complete(n)) => n,
            other => panic!(
                "the service wrote what is not an HTTP response ({other:?}): {}",
                String::from_utf8_lossy(&bytes[..bytes.len().min(300)])
            ),
        };
        statuses.push(response.code.expect("a complete head has a status"));
        let header = |name: &str| {
            response
                .headers
                .iter()
                .find(|h| h.name.eq_ignore_ascii_case(name))
                .map(|h| String::from_utf8_lossy(h.value).trim().to_ascii_lowercase())
        };
        let rest = &bytes[head..];
        let status = statuses[statuses.len() - 1];
        // No body: an informational answer (100 Continue), 204, 304, or one to a HEAD request
        // (whose Content-Length is the GET's), which the next answer follows at once.
        let bodiless =
            status < 200 || status == 204 || status == 304 || rest.starts_with(b"HTTP/1.");
        let body = if bodiless {
            0
        } else if header("transfer-encoding").as_deref() == Some("chunked") {
            chunked_length(rest)
        } else if let Some(length) = header("content-length") {
            let length: usize = length.parse().expect("a Content-Length is a number");
            assert!(
                length <= rest.len(),
                "a response cut short: {} of {length} body bytes",
                rest.len()
            );
            length
        } else {
            rest.len()
        };
        bytes = &rest[body..];
    }
    statuses
}

/// The length of a whole chunked body at the start of `bytes`, its last chunk and trailer
/// included.
fn chunked_length(bytes: &[u8]) -> usize {
    let mut at = 0;
    loop {
        let (line, size) = match httparse::parse_chunk_size(&bytes[at..]) {
            Ok(httparse::Status::Complete((line, size))) => (line, size as usize),
            other => panic!("a chunked body cut short or malformed ({other:?})"),
        };
        at += line;
        if size == 0 {
            // No trailers are sent: the empty line ends the body.
            assert!(
                bytes[at..].starts_with(b"\r\n"),
                "a chunked body without its final empty line"
            );
            return at + 2;
        }
        assert!(
            bytes.len() >= at + size + 2 && &bytes[at + size..at + size + 2] == b"\r\n",
            "a chunk cut short"
        );
        at += size + 2;
    }
}

/// Whether target `name` accepts `data` (the replay test's check that seeds are seeds).
pub fn accepts(name: &str, data: &[u8]) -> bool {
    let (_, body) = TARGETS
        .iter()
        .find(|(n, _)| *n == name)
        .expect("a target of that name");
    body(data)
}

/// A 2×2 PNG (opaque white), the frame the folder targets find.
const PIXEL_PNG: &[u8] = include_bytes!("white-2x2.png");

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn answers_are_split_by_their_framing() {
        let head = b"HTTP/1.1 404 Not Found\r\ncontent-length: 5\r\n\r\n";
        let chunked =
            b"HTTP/1.1 400 Bad Request\r\ntransfer-encoding: chunked\r\n\r\n3\r\nabc\r\n0\r\n\r\n";
        let sized = b"HTTP/1.1 200 OK\r\ncontent-length: 5\r\n\r\nHTTP/";
        let answer = [&b"HTTP/1.1 100 Continue\r\n\r\n"[..], head, chunked, sized].concat();
        assert_eq!(responses(&answer), [100, 404, 400, 200]);
        let cut = &answer[..answer.len() - 1];
        assert!(std::panic::catch_unwind(|| responses(cut)).is_err());
        let garbage = b"HTTP/1.1 200 OK\r\ncontent-length: 0\r\n\r\nnot an answer";
        assert!(std::panic::catch_unwind(|| responses(garbage)).is_err());
    }
}
