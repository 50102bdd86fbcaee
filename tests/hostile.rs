//! Hostile and careless input: every scene under `tests/hostile/` once crashed rotviz, made it
//! allocate gigabytes or drew a blank frame with exit 0. Each file's first line says what must
//! happen now: `# expect: ok` (it renders), or `# expect: TEXT` (exit 2 with TEXT in the one-line
//! message). Rejected scenes run under a 200 MiB address-space limit, so a rejection that
//! allocates first fails here.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::{rotviz, scratch};

/// Address space for runs that must be rejected (KiB): the bar for rejected input.
const REJECTED_MEMORY_KIB: u64 = 200 * 1024;

fn hostile_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/hostile")
}

/// Runs `rotviz ARGS` under `ulimit -v`: (exit code, stderr).
fn rotviz_limited(args: &[&str], kib: u64) -> (i32, String) {
    let mut command = String::from("ulimit -v ");
    command += &kib.to_string();
    command += "; exec \"$0\" \"$@\"";
    let out = Command::new("sh")
        .arg("-c")
        .arg(command)
        .arg(env!("CARGO_BIN_EXE_rotviz"))
        .args(args)
        .output()
        .expect("sh runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn expectation(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .next()
        .and_then(|l| l.strip_prefix("# expect: "))
        .unwrap_or_else(|| panic!("{} has no `# expect:` line", path.display()))
        .to_string()
}

#[test]
fn hostile_scenes_are_rejected_cheaply_or_render() {
    let mut files: Vec<PathBuf> = std::fs::read_dir(hostile_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 15, "the hostile scenes are missing");
    let out = scratch("hostile");
    let mut rendered = 0;
    for file in &files {
        let expect = expectation(file);
        let stem = file.file_stem().unwrap().to_str().unwrap();
        let mut source = std::fs::read_to_string(file).unwrap();
        let scene = if source.contains("\"LONG\"") {
            // Made here rather than stored: 900 KB of one string value.
            source = source.replace("LONG", &"x".repeat(900_000));
            let path = out.join(format!("{stem}.toml"));
            std::fs::write(&path, &source).unwrap();
            path
        } else {
            file.clone()
        };
        let target = out.join(stem);
        let args = [
            "render",
            scene.to_str().unwrap(),
            "--quiet",
            "--out",
            target.to_str().unwrap(),
        ];
        if expect == "ok" {
            let (code, _, stderr) = rotviz(&args);
            assert_eq!(code, 0, "{stem}: {stderr}");
            let frames = std::fs::read_dir(&target)
                .unwrap()
                .filter(|e| {
                    let name = e.as_ref().unwrap().file_name();
                    name.to_string_lossy().ends_with(".png")
                })
                .count();
            assert!(frames > 0, "{stem}: no frames");
            // Not a blank frame: the box, axes and labels make many pixels differ from the
            // background.
            let first = image::open(target.join("frame_00000.png"))
                .unwrap()
                .to_rgba8();
            let background = *first.get_pixel(0, 0);
            let drawn = first.pixels().filter(|p| **p != background).count();
            assert!(drawn > 500, "{stem}: only {drawn} pixels drawn");
            rendered += 1;
            continue;
        }
        let (code, stderr) = rotviz_limited(&args, REJECTED_MEMORY_KIB);
        assert_eq!(code, 2, "{stem}: expected exit 2: {stderr}");
        assert!(
            stderr.contains(&expect),
            "{stem}: expected {expect:?} in {stderr:?}"
        );
        assert_eq!(stderr.trim_end().lines().count(), 1, "{stem}: {stderr}");
        assert!(
            stderr.len() < 3000,
            "{stem}: the message is {} bytes",
            stderr.len()
        );
        assert!(!target.exists(), "{stem}: a rejected scene made {target:?}");
    }
    assert!(rendered >= 3);
    std::fs::remove_dir_all(&out).unwrap();
}

/// An absurd sweep angle once panicked in the φ arc; it now draws the arc's last turn, which
/// ends where φ ends.
#[test]
fn huge_sweep_angles_draw_one_turn_of_arc() {
    use rotviz_core::figure::Figure;
    let scene = rotviz_core::scene::Scene::from_path(&hostile_dir().join("sweep-target-1e20.toml"))
        .expect("the scene is valid");
    let motion = scene.build_motion().unwrap();
    let frame = Figure::new(&scene, &motion).frame(&motion, scene.duration);
    let longest = frame.lines.iter().map(|l| l.points.len()).max().unwrap();
    assert!(
        (2..=200).contains(&longest),
        "longest polyline {longest} points"
    );
}

#[test]
fn unbounded_reads_stop_at_the_limit() {
    let (code, stderr) = rotviz_limited(&["render", "/dev/zero"], REJECTED_MEMORY_KIB);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("larger than 1024 KiB"), "{stderr}");
    let (code, stderr) = rotviz_limited(&["simulate", "/dev/zero"], REJECTED_MEMORY_KIB);
    assert_eq!(code, 2, "{stderr}");
}

#[test]
fn a_huge_string_through_the_library_is_not_echoed_whole() {
    let source = format!(
        "[body]\nhalf_extents = [1, 1, 1]\nmass = 1\n[motion]\ntype = \"torque_free\"\nduration = 1\n[figure]\nbackground = \"{}\"\n",
        "y".repeat(52_000_000)
    );
    let e = rotviz_core::scene::Scene::parse(&source, "big.toml", "big")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("big.toml:8:") && e.contains("bytes in all"),
        "{}",
        &e[..200]
    );
    assert!(e.len() < 3000, "{} bytes", e.len());
}

/// Limits are keys: a scene that raises one gets what it asked for.
#[test]
fn raising_a_limit_admits_the_scene() {
    let path = hostile_dir().join("top-long.toml");
    let source = std::fs::read_to_string(&path).unwrap();
    let e = rotviz_core::scene::Scene::parse(&source, "top.toml", "top")
        .unwrap_err()
        .to_string();
    assert!(e.contains("output.max_steps"), "{e}");
    let raised = source.replace("fps = 1.0", "fps = 1.0\nmax_steps = 500000000");
    let scene = rotviz_core::scene::Scene::parse(&raised, "top.toml", "top").unwrap();
    assert_eq!(scene.limits.max_steps, 500_000_000);
}

/// A rigid body's step weighs 16 heavy-top steps against `output.max_steps`, so the default
/// budget bounds its time and memory as it does the heavy top's: a gyroscope of 1200 s (720 000
/// steps at least; 2.6 s and 68 MB when it was let through) is refused before it integrates,
/// and runs when the scene raises the limit.
#[test]
fn a_rigid_body_step_weighs_more_against_the_step_budget() {
    let source = std::fs::read_to_string(hostile_dir().join("gyroscope-long.toml")).unwrap();
    let started = std::time::Instant::now();
    let e = rotviz_core::scene::Scene::parse(&source, "g.toml", "g")
        .unwrap_err()
        .to_string();
    assert!(
        started.elapsed().as_secs_f64() < 0.5,
        "{:?}",
        started.elapsed()
    );
    assert!(
        e.contains("at least 720000 integration steps")
            && e.contains("over its limit of 625000")
            && e.contains("counts 16"),
        "{e}"
    );
    let raised = source.replace("fps = 30.0", "fps = 30.0\nmax_steps = 30000000");
    let scene = rotviz_core::scene::Scene::parse(&raised, "g.toml", "g").unwrap();
    assert_eq!(scene.limits.max_steps, 30_000_000);
}

#[test]
fn a_scene_named_dot_dot_stays_in_its_folder() {
    let dir = scratch("dotdot");
    let good = std::fs::read_to_string(hostile_dir().join("up-parallel.toml")).unwrap();
    std::fs::write(dir.join("...toml"), good).unwrap();
    let work = dir.join("work");
    std::fs::create_dir(&work).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_rotviz"))
        .args(["render", "../...toml", "--quiet"])
        .current_dir(&work)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(work.join("out/scene/manifest.json").is_file());
    assert!(!work.join("out/manifest.json").exists());
    assert!(!work.join("manifest.json").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Each careless command line gets one short line that names the right thing.
#[test]
fn messages_name_the_right_thing_briefly() {
    let out = scratch("hostile-messages");
    let still = |extra: &[&str]| {
        let mut args = vec!["render", "--preset", "euler-sweep", "--size", "160x90"];
        args.extend_from_slice(extra);
        let (code, _, err) = rotviz(&args);
        (code, err.lines().last().unwrap_or("").to_string())
    };
    let (code, err) = still(&["--still", "1e308", "--out", "x.png"]);
    assert_eq!(code, 2);
    assert!(err.contains("--still 1e308:") && err.len() < 200, "{err}");
    let (code, err) = still(&["--still", "1", "--out", "/dev/full"]);
    assert_eq!(code, 2);
    assert!(err.contains("exists and is not a folder"), "{err}");
    let (code, err) = still(&["--still", "1", "--format", "png", "--out", "/proc/version"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("cannot create a file in /proc") && !err.contains(".partial"),
        "{err}"
    );
    // Standard output closed by the caller: an error, not exit 0 with the PNG lost.
    let closed = Command::new("sh")
        .arg("-c")
        .arg("exec \"$0\" render --preset euler-sweep --size 160x90 --still 1 --out - >&-")
        .arg(env!("CARGO_BIN_EXE_rotviz"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&closed.stderr);
    assert_eq!(closed.status.code(), Some(2), "{err}");
    assert!(
        err.contains("standard output") && err.contains("closed"),
        "{err}"
    );
    // A name the file system cannot take is refused at its line, clipped in the message.
    for length in [300, 500_000] {
        let scene = out.join(format!("name-{length}.toml"));
        let preset = rotviz_core::scene::presets()
            .iter()
            .find(|p| p.name == "euler-sweep")
            .unwrap()
            .source;
        let text = format!("name = \"{}\"\n{}", "a".repeat(length), strip_name(preset));
        std::fs::write(&scene, text).unwrap();
        let (code, _, err) = rotviz(&["render", scene.to_str().unwrap(), "--still", "1"]);
        assert_eq!(code, 2, "{err}");
        let line = err.lines().last().unwrap();
        assert!(
            line.contains(":1:8:") && line.contains("at most 100"),
            "{line}"
        );
        assert!(line.len() < 400, "{} bytes", line.len());
    }
    // Figure keys in [[figure.vector]] tables are reported at their line, not at 1:1.
    let vector = |body: &str| {
        let scene = out.join("vector.toml");
        let text = format!(
            "[body]\nhalf_extents = [1.0, 0.6, 0.3]\nmass = 1.0\n[motion]\ntype = \"torque_free\"\neuler = [0.0, 0.3, 0.0]\nomega = [0.6, -0.2, 2.0]\nduration = 2.0\n{body}"
        );
        std::fs::write(&scene, text).unwrap();
        let (code, _, err) = rotviz(&["render", scene.to_str().unwrap(), "--still", "1"]);
        assert_eq!(code, 2, "{err}");
        err.lines().last().unwrap().to_string()
    };
    let err = vector(
        "[[figure.vector]]\ndirection = [1.0, 0.0, 0.0]\n[[figure.vector]]\ndirection = [0.0, 0.0, 0.0]\n",
    );
    assert!(
        err.contains("vector.toml:12:1:") && err.contains("non-zero"),
        "{err}"
    );
    let err = vector(&"[[figure.vector]]\ndirection = [1.0, 0.0, 0.0]\n".repeat(65));
    assert!(
        err.contains("vector.toml:9:1:") && err.contains("at most 64"),
        "{err}"
    );
    let err = vector(&format!(
        "[[figure.text]]\nposition = [1.0, 1.0]\ntext = \"{}\"\n",
        "t".repeat(300)
    ));
    assert!(
        err.contains("vector.toml:11:1:") && err.contains("at most 200 characters"),
        "{err}"
    );
}

/// A preset's text without its `name` line.
fn strip_name(source: &str) -> String {
    source
        .lines()
        .filter(|l| !l.starts_with("name ="))
        .map(|l| format!("{l}\n"))
        .collect()
}
