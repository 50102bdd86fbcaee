//! Every committed fuzz input — each target's seeds (`fuzz/seeds/TARGET/`, named for where
//! they came from), its corpus (`fuzz/corpus/TARGET/`, what the campaigns found, minimised)
//! and the inputs that once crashed it (`fuzz/regressions/TARGET/`) — through the target's
//! body on stable, in `cargo test`: a fixed bug stays fixed without nightly or libFuzzer.

use std::path::{Path, PathBuf};

fn inputs(folder: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(folder)
        .map(|entries| entries.flatten().map(|e| e.path()).collect())
        .unwrap_or_default();
    files.retain(|p| p.is_file() && p.file_name().is_some_and(|n| n != "README.md"));
    files.sort();
    files
}

/// Every committed input of `name` through its body; one test per target, so they run in
/// parallel.
fn replay(name: &str) {
    let fuzz = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz");
    let (_, body) = rotviz_fuzz::TARGETS
        .iter()
        .find(|(n, _)| *n == name)
        .expect("a target of that name");
    let seeds = inputs(&fuzz.join("seeds").join(name));
    let corpus = inputs(&fuzz.join("corpus").join(name));
    // Seeds or a corpus that vanished would make this test pass vacuously.
    assert!(seeds.len() >= 5, "{name}: {} seeds", seeds.len());
    assert!(corpus.len() >= 5, "{name}: {} corpus inputs", corpus.len());
    let regressions = inputs(&fuzz.join("regressions").join(name));
    let clock = std::time::Instant::now();
    for path in seeds.iter().chain(&corpus).chain(&regressions) {
        let data = std::fs::read(path).unwrap();
        let run = std::panic::catch_unwind(|| body(&data));
        assert!(run.is_ok(), "{name}: {} panicked", path.display());
    }
    eprintln!(
        "{name}: {} seeds, {} corpus inputs, {} past crashes in {:.1} s",
        seeds.len(),
        corpus.len(),
        regressions.len(),
        clock.elapsed().as_secs_f64()
    );
}

#[test]
fn scene_inputs_replay() {
    replay("scene");
}

#[test]
fn mesh_inputs_replay() {
    replay("mesh");
}

#[test]
fn log_inputs_replay() {
    replay("log");
}

#[test]
fn manifest_inputs_replay() {
    replay("manifest");
}

#[test]
fn diff_config_inputs_replay() {
    replay("diff_config");
}

#[test]
fn http_inputs_replay() {
    replay("http");
}

#[test]
fn every_target_has_a_replay_test() {
    let names: Vec<&str> = rotviz_fuzz::TARGETS.iter().map(|(n, _)| *n).collect();
    assert_eq!(
        names,
        ["scene", "mesh", "log", "manifest", "diff_config", "http"]
    );
}

/// Each target reaches past its parser on a good input (else a corpus of rejected inputs
/// would replay "fine" while testing nothing): a preset draws, a mesh loads, a log of each
/// format plays, a manifest reads, the README's diff.toml applies.
#[test]
fn the_seeds_are_accepted_where_they_should_be() {
    use rotviz_core::scene::Scene;
    let fuzz = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/seeds");
    let sweep = std::fs::read_to_string(fuzz.join("scene/euler-sweep.toml")).unwrap();
    assert!(Scene::parse(&sweep, "s.toml", "s").is_ok());
    let accepted = |target: &str, file: &str| {
        let data = std::fs::read(fuzz.join(target).join(file)).unwrap();
        rotviz_fuzz::accepts(target, &data)
    };
    assert!(accepted("mesh", "l-bracket-stl"), "the STL seed loads");
    assert!(accepted("log", "flip-csv"), "the CSV seed plays");
    assert!(accepted("log", "flip-ulg"), "the ULog seed plays");
    for log in [
        "camera-tum",
        "euroc-csv",
        "slew-aem",
        "pose-mcap",
        "pose-zstd-mcap",
    ] {
        assert!(accepted("log", log), "the {log} seed plays");
    }
    assert!(
        accepted("manifest", "partial.json"),
        "the manifest seed reads"
    );
    assert!(
        accepted("diff_config", "readme.toml"),
        "the README's diff.toml applies"
    );
    // Renders and the other routes answer 2xx through the harness's connection; refusals
    // answer only 4xx (a 500 would have panicked).
    for (request, answered) in [
        ("still-png", true),
        ("still-svg", true),
        ("sheet", true),
        ("apng-frames", true),
        ("gif-manifest", true),
        ("chunked", true),
        ("presets", true),
        ("preset", true),
        ("health-and-metrics", true),
        ("bad-scene", false),
        ("over-the-cap", false),
        ("tex-format", false),
        ("json-body", false),
        ("head-unknown", false),
    ] {
        assert_eq!(accepted("http", request), answered, "the {request} seed");
    }
}
