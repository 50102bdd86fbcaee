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

/// Scene text (TOML) → the checked scene → its motion and a still's display list.
pub fn scene(data: &[u8]) -> bool {
    let Ok(text) = std::str::from_utf8(data) else {
        return false;
    };
    Scene::parse(text, "fuzz.toml", "fuzz").is_ok_and(|scene| draw(&scene))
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
