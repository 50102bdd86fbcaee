//! A trustworthy output folder: runs never destroy what is not theirs, never interleave, never
//! replace devices or their own input, leave no stale frames, and fail cleanly when the output
//! cannot be written.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::common::{rotviz, scratch};

fn sweep(out: &Path, frames: &str) -> Vec<String> {
    [
        "render",
        "--preset",
        "euler-sweep",
        "--frames",
        frames,
        "--size",
        "160x90",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]
    .map(String::from)
    .to_vec()
}

fn run(args: &[String]) -> (i32, String, String) {
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    rotviz(&args)
}

fn png_names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".png"))
        .collect();
    names.sort();
    names
}

fn manifest(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap()
}

#[cfg(unix)]
fn inode(path: &Path) -> u64 {
    use std::os::unix::fs::MetadataExt;
    std::fs::metadata(path).unwrap().ino()
}

#[test]
fn a_render_removes_only_its_own_dead_temporaries() {
    let dir = scratch("temporaries");
    let users = dir.join(".notes.partial");
    // PID 1 is alive; a PID beyond any pid_max is not.
    let live = dir.join(".rotviz-1-abcdef.partial");
    let dead = dir.join(".rotviz-4294967295-abcdef.partial");
    let old_style = dir.join(".frame_00001.png.12345.partial");
    for p in [&users, &live, &dead, &old_style] {
        std::fs::write(p, b"keep me").unwrap();
    }
    let (code, _, stderr) = run(&sweep(&dir, "3"));
    assert_eq!(code, 0, "{stderr}");
    assert!(users.exists(), "a user's .partial file was deleted");
    assert!(live.exists(), "a live process's temporary was deleted");
    assert!(
        old_style.exists(),
        "a file without rotviz's prefix was deleted"
    );
    assert!(!dead.exists(), "a dead run's temporary was left");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn two_renders_into_one_folder_do_not_interleave() {
    let dir = scratch("two-runs");
    let mut long = sweep(&dir, "1500");
    long[6] = "320x180".into();
    let mut first = Command::new(env!("CARGO_BIN_EXE_rotviz"))
        .args(&long)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for the first run to be under way (its manifest is written before its first frame).
    let start = Instant::now();
    while !dir.join("manifest.json").exists() && start.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(10));
    }
    let (code, _, stderr) = run(&sweep(&dir, "5"));
    let first_still_running = first.try_wait().unwrap().is_none();
    let status = first.wait().unwrap();
    assert!(status.success());
    assert!(
        first_still_running,
        "the first run ended before the second started; the test proves nothing"
    );
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("another rotviz run"), "{stderr}");
    // The first run's manifest is whole and true.
    let m = manifest(&dir);
    assert_eq!(m["complete"], true);
    let frames = m["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 1500);
    for f in frames {
        let bytes = std::fs::read(dir.join(f["file"].as_str().unwrap())).unwrap();
        assert_eq!(
            rotviz_output::sequence::sha256_hex(&bytes),
            f["sha256"].as_str().unwrap()
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_shorter_rerender_leaves_no_stale_frames() {
    let dir = scratch("shorter");
    assert_eq!(run(&sweep(&dir, "6")).0, 0);
    assert_eq!(png_names(&dir).len(), 6);
    assert_eq!(run(&sweep(&dir, "3")).0, 0);
    assert_eq!(
        png_names(&dir),
        ["frame_00000.png", "frame_00001.png", "frame_00002.png"]
    );
    // And so it diffs clean against a fresh run of 3.
    let fresh = scratch("shorter-fresh");
    assert_eq!(run(&sweep(&fresh, "3")).0, 0);
    let (code, stdout, stderr) = rotviz(&["diff", dir.to_str().unwrap(), fresh.to_str().unwrap()]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
    std::fs::remove_dir_all(&fresh).unwrap();
}

#[cfg(unix)]
#[test]
fn resuming_an_intact_run_writes_nothing() {
    let dir = scratch("resume-intact");
    let args = sweep(&dir, "4");
    assert_eq!(run(&args).0, 0);
    let before: Vec<u64> = ["manifest.json", "frame_00000.png", "frame_00003.png"]
        .iter()
        .map(|n| inode(&dir.join(n)))
        .collect();
    let resume = [&args[..], &["--resume".to_string()]].concat();
    let (code, _, stderr) = run(&resume);
    assert_eq!(code, 0, "{stderr}");
    let after: Vec<u64> = ["manifest.json", "frame_00000.png", "frame_00003.png"]
        .iter()
        .map(|n| inode(&dir.join(n)))
        .collect();
    // Atomic writes replace a file's inode: the same inodes mean nothing was rewritten, which
    // is what lets a read-only folder be resumed.
    assert_eq!(before, after);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[cfg(unix)]
#[test]
fn frames_written_after_the_last_manifest_update_are_kept_on_resume() {
    let dir = scratch("resume-early");
    let args = sweep(&dir, "8");
    assert_eq!(run(&args).0, 0);
    let full = manifest(&dir);
    // What a run killed before its first manifest refresh leaves: the early manifest (no
    // frames, not complete) and whole frames.
    let mut early = full.clone();
    early["frames"] = serde_json::json!([]);
    early["complete"] = serde_json::json!(false);
    std::fs::write(dir.join("manifest.json"), early.to_string()).unwrap();
    std::fs::remove_file(dir.join("frame_00005.png")).unwrap();
    let kept = inode(&dir.join("frame_00002.png"));
    let resume = [&args[..], &["--resume".to_string()]].concat();
    assert_eq!(run(&resume).0, 0);
    assert_eq!(
        inode(&dir.join("frame_00002.png")),
        kept,
        "frame 2 was redrawn"
    );
    let resumed = manifest(&dir);
    assert_eq!(resumed["frames"], full["frames"]);
    assert_eq!(resumed["complete"], true);
    // Resuming says what it did.
    std::fs::remove_file(dir.join("frame_00003.png")).unwrap();
    let loud: Vec<String> = resume.iter().filter(|a| *a != "--quiet").cloned().collect();
    let (code, _, stderr) = run(&loud);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stderr.contains("8 frames (drew 1, kept 7 from the earlier run)"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[cfg(unix)]
#[test]
fn special_files_and_the_input_are_never_replaced() {
    let dir = scratch("special");
    let fifo = dir.join("fifo.png");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let (code, _, stderr) = rotviz(&[
        "render",
        "--preset",
        "euler-sweep",
        "--still",
        "1",
        "--size",
        "160x90",
        "--quiet",
        "--out",
        fifo.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("not a regular file"), "{stderr}");
    use std::os::unix::fs::FileTypeExt;
    assert!(
        std::fs::symlink_metadata(&fifo)
            .unwrap()
            .file_type()
            .is_fifo()
    );
    // A copy of /dev/full made with mknod (root only, as in CI).
    let full = dir.join("full");
    let made = Command::new("mknod")
        .arg(&full)
        .args(["c", "1", "7"])
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if made {
        let (code, _, stderr) = rotviz(&[
            "simulate",
            "--preset",
            "euler-sweep",
            "--out",
            full.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{stderr}");
        assert!(
            std::fs::symlink_metadata(&full)
                .unwrap()
                .file_type()
                .is_char_device()
        );
    }
    // simulate x.toml --out x.toml
    let scene = dir.join("x.toml");
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/euler-sweep.toml"),
    )
    .unwrap();
    std::fs::write(&scene, &text).unwrap();
    let s = scene.to_str().unwrap();
    let (code, _, stderr) = rotviz(&["simulate", s, "--out", s]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("scene file itself"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&scene).unwrap(), text);
    // A sequence folder that is a file.
    let (code, _, stderr) = rotviz(&["render", s, "--frames", "2", "--quiet", "--out", s]);
    assert_eq!(code, 2, "{stderr}");
    assert_eq!(std::fs::read_to_string(&scene).unwrap(), text);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[cfg(target_os = "linux")]
#[test]
fn a_full_stdout_is_exit_2_and_a_closed_pipe_is_quiet() {
    let dir = scratch("stdout");
    let png = dir.join("a.png");
    let (code, _, stderr) = rotviz(&[
        "render",
        "--preset",
        "euler-sweep",
        "--still",
        "1",
        "--size",
        "64x36",
        "--quiet",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let p = png.to_str().unwrap();
    let cases: [&[&str]; 4] = [
        &["convert", "--euler", "1", "2", "3"],
        &["convert", "--euler", "1", "2", "3", "--json"],
        &["presets"],
        &["diff", p, p, "--json"],
    ];
    for args in cases {
        let full = std::fs::File::create("/dev/full").unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_rotviz"))
            .args(args)
            .stdout(full)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains("No space left"), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
    // A reader that goes away at once: no panic, no message.
    let mut child = Command::new(env!("CARGO_BIN_EXE_rotviz"))
        .args(["simulate", "--preset", "heavy-top"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(String::from_utf8_lossy(&out.stderr), "");
    std::fs::remove_dir_all(&dir).unwrap();
}
