//! Rendering in shards and assembling: the union of N shards is one run, byte for byte.

use std::path::Path;
use std::process::Command;

use crate::common::{rotviz, scratch};

/// An 8-frame sweep at 160×90: small, and a sweep holds its last frame in animations.
const SMALL_SWEEP: [&str; 6] = [
    "--preset",
    "euler-sweep",
    "--frames",
    "8",
    "--size",
    "160x90",
];

fn render_shard(scene: &[&str], shard: &str, out: &Path) -> (i32, String) {
    let mut args = vec!["render"];
    args.extend_from_slice(scene);
    args.extend(["--shard", shard, "--out", out.to_str().unwrap()]);
    let (code, _, err) = rotviz(&args);
    (code, err)
}

/// Six 160×90 frames of the Euler sweep.
const SIX_FRAMES: [&str; 6] = [
    "--preset",
    "euler-sweep",
    "--frames",
    "6",
    "--size",
    "160x90",
];

/// Renders `scene` in `n` shards into `dir`, then assembles them into the animation `out`.
fn render_in_shards_and_assemble(scene: &[&str], n: u32, dir: &Path, out: &Path) {
    for i in 1..=n {
        assert_eq!(render_shard(scene, &format!("{i}/{n}"), dir).0, 0);
    }
    let (code, _, err) = rotviz(&[
        "assemble",
        dir.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
}

fn frames_of(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(&p).unwrap(),
            )
        })
        .collect();
    out.sort();
    out
}

fn manifest_frames(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("manifest.json")).unwrap();
    let manifest: serde_json::Value = serde_json::from_str(&text).unwrap();
    manifest["frames"].clone()
}

#[test]
fn the_union_of_shards_is_one_run_byte_for_byte() {
    let sweep = [
        "--preset",
        "euler-sweep",
        "--frames",
        "30",
        "--size",
        "160x90",
    ];
    // The heavy top is integrated on a fixed grid from t = 0 whatever frames a shard draws.
    let top = [
        "--preset",
        "heavy-top",
        "--frames",
        "30",
        "--size",
        "160x90",
    ];
    for (name, scene, counts) in [
        ("sweep", &sweep[..], &[1u64, 2, 3, 7][..]),
        ("top", &top[..], &[3][..]),
    ] {
        let whole = scratch(&format!("shards-{name}-whole"));
        let mut args = vec!["render"];
        args.extend_from_slice(scene);
        args.extend(["--out", whole.to_str().unwrap(), "--quiet"]);
        let (code, _, err) = rotviz(&args);
        assert_eq!(code, 0, "{err}");
        let expected = frames_of(&whole);
        assert_eq!(expected.len(), 30);
        for &n in counts {
            let dir = scratch(&format!("shards-{name}-{n}"));
            // Shards in reverse order: none depends on another having run.
            for i in (1..=n).rev() {
                let (code, err) = render_shard(scene, &format!("{i}/{n}"), &dir);
                assert_eq!(code, 0, "{name} shard {i}/{n}: {err}");
                assert!(err.contains(&format!("shard {i}/{n}")), "{err}");
            }
            let (code, _, err) = rotviz(&["assemble", dir.to_str().unwrap()]);
            assert_eq!(code, 0, "{name} {n}: {err}");
            assert!(
                frames_of(&dir) == expected,
                "{name}: {n} shards differ from one run"
            );
            assert_eq!(manifest_frames(&dir), manifest_frames(&whole), "{name} {n}");
        }
    }
}

#[test]
fn a_shard_run_again_keeps_its_frames_and_assemble_names_what_is_wrong() {
    let scene = [
        "--preset",
        "euler-sweep",
        "--frames",
        "12",
        "--size",
        "160x90",
    ];
    let dir = scratch("shards-rerun");
    for i in 1..=3 {
        assert_eq!(render_shard(&scene, &format!("{i}/3"), &dir).0, 0);
    }
    // A retried pod: nothing redrawn, nothing rewritten.
    let inode = |name: &str| {
        use std::os::unix::fs::MetadataExt;
        std::fs::metadata(dir.join(name)).unwrap().ino()
    };
    let before = inode("frame_00005.png");
    let (code, err) = render_shard(&scene, "2/3", &dir);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("drew 0"), "{err}");
    assert_eq!(inode("frame_00005.png"), before);
    let (code, _, err) = rotviz(&["assemble", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");

    // A damaged frame, a missing frame, a missing shard: exit 1, named.
    let png = dir.join("frame_00005.png");
    let mut bytes = std::fs::read(&png).unwrap();
    let last = bytes.len() - 20;
    bytes[last] ^= 0xff;
    std::fs::write(&png, &bytes).unwrap();
    let (code, _, err) = rotviz(&["assemble", dir.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("frame_00005.png (shard 2/3) does not match"),
        "{err}"
    );
    std::fs::remove_file(&png).unwrap();
    let (code, _, err) = rotviz(&["assemble", dir.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("frame_00005.png (shard 2/3) is missing"),
        "{err}"
    );
    // Running the shard again repairs it.
    assert_eq!(render_shard(&scene, "2/3", &dir).0, 0);
    assert_eq!(rotviz(&["assemble", dir.to_str().unwrap()]).0, 0);
    std::fs::remove_file(dir.join("manifest.shard-3-of-3.json")).unwrap();
    let (code, _, err) = rotviz(&["assemble", dir.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("shard 3/3 has not written its manifest"),
        "{err}"
    );
    // An empty folder is a usage error.
    let empty = scratch("shards-empty");
    let (code, _, err) = rotviz(&["assemble", empty.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
}

#[test]
fn assemble_encodes_the_animation() {
    let scene = [
        "--preset",
        "tennis-racket",
        "--frames",
        "10",
        "--size",
        "160x90",
    ];
    let dir = scratch("shards-encode");
    let apng = dir.join("racket.apng");
    render_in_shards_and_assemble(&scene, 2, &dir, &apng);
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&apng).unwrap()));
    let reader = decoder.read_info().unwrap();
    assert_eq!(reader.info().animation_control().unwrap().num_frames, 10);
    let sidecar: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("racket.apng.json")).unwrap())
            .unwrap();
    assert_eq!(sidecar["frame_count"], 10);
    // A folder or a still format is not an animation.
    let (code, _, err) = rotviz(&["assemble", dir.to_str().unwrap(), "--out", "x.png"]);
    assert_eq!(code, 2, "{err}");
}

#[test]
fn shard_auto_reads_the_schedulers_variables_and_refuses_disagreement() {
    let run = |vars: &[(&str, &str)], out: &Path| {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_rotviz"));
        cmd.arg("render").args(SIX_FRAMES);
        cmd.args(["--shard", "auto", "--out", out.to_str().unwrap()]);
        for name in [
            "ROTVIZ_SHARD",
            "JOB_COMPLETION_INDEX",
            "ROTVIZ_SHARD_COUNT",
            "SLURM_ARRAY_TASK_ID",
        ] {
            cmd.env_remove(name);
        }
        cmd.envs(vars.iter().copied());
        let out = cmd.output().unwrap();
        (
            out.status.code().unwrap(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let dir = scratch("shards-auto");
    let (code, err) = run(
        &[("JOB_COMPLETION_INDEX", "1"), ("ROTVIZ_SHARD_COUNT", "3")],
        &dir,
    );
    assert_eq!(code, 0, "{err}");
    assert!(dir.join("manifest.shard-2-of-3.json").exists());
    assert!(err.contains("frames 2–3 of 6"), "{err}");
    let (code, err) = run(&[("JOB_COMPLETION_INDEX", "1")], &dir);
    assert_eq!(code, 2);
    assert!(err.contains("ROTVIZ_SHARD_COUNT"), "{err}");
    let (code, err) = run(
        &[
            ("ROTVIZ_SHARD", "1/3"),
            ("JOB_COMPLETION_INDEX", "1"),
            ("ROTVIZ_SHARD_COUNT", "3"),
        ],
        &dir,
    );
    assert_eq!(code, 2);
    assert!(err.contains("says"), "{err}");
    let (code, err) = run(&[], &dir);
    assert_eq!(code, 2);
    assert!(err.contains("no scheduler variables"), "{err}");
    // An explicit flag wins over the variables.
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_rotviz"));
    cmd.arg("render").args(SIX_FRAMES);
    cmd.args(["--shard", "3/3", "--out", dir.to_str().unwrap()]);
    cmd.env("ROTVIZ_SHARD", "1/3");
    assert!(cmd.status().unwrap().success());
    assert!(dir.join("manifest.shard-3-of-3.json").exists());
    // Shards are for PNG sequences.
    let file = dir.join("a.gif");
    let (code, _, err) = rotviz(&[
        "render",
        "--preset",
        "euler-sweep",
        "--shard",
        "1/2",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--shard is for PNG sequences"), "{err}");
}

/// A whole run of 24 frames, then a 12-frame shard into the same folder: the old manifest no
/// longer says "24 frames, complete" over frames the shard rewrote, and assemble names the
/// frames the shorter run does not have.
#[test]
fn a_shard_over_another_run_leaves_no_stale_manifest_and_assemble_names_strays() {
    let scene = ["--preset", "heavy-top", "--size", "160x90"];
    let dir = scratch("shards-stale");
    let mut whole = vec!["render"];
    whole.extend_from_slice(&scene);
    whole.extend(["--frames", "24", "--out", dir.to_str().unwrap()]);
    let (code, _, err) = rotviz(&whole);
    assert_eq!(code, 0, "{err}");
    assert!(dir.join("manifest.json").exists());
    let twelve = [&scene[..], &["--frames", "12"]].concat();
    assert_eq!(render_shard(&twelve, "1/4", &dir).0, 0);
    if let Ok(text) = std::fs::read_to_string(dir.join("manifest.json")) {
        let manifest: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(manifest["frame_count"], 12, "a stale manifest: {text}");
    }
    for i in 2..=4 {
        assert_eq!(render_shard(&twelve, &format!("{i}/4"), &dir).0, 0);
    }
    let (code, _, err) = rotviz(&["assemble", dir.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("frame_00012.png and 11 more are not a frame of this 12-frame run"),
        "{err}"
    );
    for k in 12..24 {
        std::fs::remove_file(dir.join(format!("frame_{k:05}.png"))).unwrap();
    }
    let (code, _, err) = rotviz(&["assemble", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let manifest = manifest_frames(&dir);
    assert_eq!(manifest.as_array().unwrap().len(), 12);
}

/// `assemble --out x.mp4` writes the file `render --out x.mp4` writes: a sweep holds its last
/// frame a second in both.
#[test]
fn assemble_writes_the_mp4_render_writes() {
    let scene = SMALL_SWEEP;
    let dir = scratch("shards-mp4");
    let assembled = dir.join("assembled.mp4");
    render_in_shards_and_assemble(&scene, 2, &dir.join("frames"), &assembled);
    let rendered = dir.join("rendered.mp4");
    let mut args = vec!["render"];
    args.extend_from_slice(&scene);
    args.extend(["--out", rendered.to_str().unwrap()]);
    let (code, _, err) = rotviz(&args);
    assert_eq!(code, 0, "{err}");
    let (a, r) = (
        std::fs::read(&assembled).unwrap(),
        std::fs::read(&rendered).unwrap(),
    );
    assert!(a == r, "{} bytes assembled, {} rendered", a.len(), r.len());
    let sidecar = |p: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p.with_extension("mp4.json")).unwrap())
            .unwrap()
    };
    assert_eq!(sidecar(&assembled)["hold"], 1.0);
    assert_eq!(sidecar(&assembled)["hold"], sidecar(&rendered)["hold"]);
}

/// Rerunning task 2 of a 4-task Slurm array as a new one-task array (`sbatch --array=2`) makes
/// Slurm say "task 1 of 1": `--shard auto` refuses it in a folder split four ways, naming the
/// fix, instead of re-rendering every frame.
#[test]
fn shard_auto_refuses_a_one_task_array_in_a_folder_split_four_ways() {
    let scene = SMALL_SWEEP;
    let dir = scratch("shards-slurm-rerun");
    for i in 1..=4 {
        assert_eq!(render_shard(&scene, &format!("{i}/4"), &dir).0, 0);
    }
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_rotviz"));
    cmd.arg("render")
        .args(scene)
        .args(["--shard", "auto", "--out", dir.to_str().unwrap()]);
    for name in ["ROTVIZ_SHARD", "JOB_COMPLETION_INDEX", "ROTVIZ_SHARD_COUNT"] {
        cmd.env_remove(name);
    }
    cmd.envs([
        ("SLURM_ARRAY_TASK_ID", "2"),
        ("SLURM_ARRAY_TASK_MIN", "2"),
        ("SLURM_ARRAY_TASK_MAX", "2"),
        ("SLURM_ARRAY_TASK_COUNT", "1"),
    ]);
    let out = cmd.output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("4-way split")
            && err.contains("(--shard 2/4)")
            && err.contains("(scontrol requeue JOBID_2)"),
        "{err}"
    );
    assert!(!dir.join("manifest.shard-1-of-1.json").exists());
    assert_eq!(rotviz(&["assemble", dir.to_str().unwrap()]).0, 0);
}

/// Parts of two runs: assemble names the setting that differs and both values (issue 40,
/// message 9).
#[test]
fn assemble_names_the_setting_two_runs_differ_in() {
    let small = SIX_FRAMES;
    let large = [
        "--preset",
        "euler-sweep",
        "--frames",
        "6",
        "--size",
        "320x180",
    ];
    let (dir, other) = (scratch("shards-two-runs"), scratch("shards-two-runs-other"));
    for i in 1..=2 {
        assert_eq!(render_shard(&small, &format!("{i}/2"), &dir).0, 0);
    }
    assert_eq!(render_shard(&large, "2/2", &other).0, 0);
    let name = "manifest.shard-2-of-2.json";
    std::fs::copy(other.join(name), dir.join(name)).unwrap();
    let (code, _, err) = rotviz(&["assemble", dir.to_str().unwrap()]);
    assert_ne!(code, 0, "{err}");
    assert!(
        err.contains("shard 2/2 was rendered with another size than shard 1: 320×180, not 160×90"),
        "{err}"
    );
}
