//! The Slurm recipe of `docs/cluster.md`, for real: a one-node Slurm (munge, slurmctld,
//! slurmd; `tests/slurm/cluster.sh`) runs the document's own batch script as a 4-task array;
//! its frames, manifest and assembled MP4 equal one render's; a failed task is redone with
//! `scontrol requeue`, and the tempting `sbatch --array=2` is refused with the fix.
//!
//! Needs root and Debian's `slurm-wlm` and `munge`: `.ci/run` installs them and runs
//! `cargo test --test tests -- --ignored slurm::`.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use crate::common::scratch;

/// The one-node cluster, stopped when dropped.
struct Cluster {
    dir: PathBuf,
}

impl Cluster {
    fn start(dir: &Path) -> Self {
        let status = Command::new(script())
            .args(["start", dir.to_str().unwrap()])
            .status()
            .unwrap();
        assert!(status.success(), "the one-node Slurm did not start");
        Self {
            dir: dir.to_path_buf(),
        }
    }

    /// A Slurm command against this cluster, in `cwd`, with rotviz first on PATH.
    fn command(&self, program: &str, cwd: &Path) -> Command {
        let bin = Path::new(env!("CARGO_BIN_EXE_rotviz")).parent().unwrap();
        let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap());
        let mut command = Command::new(program);
        command
            .current_dir(cwd)
            .env("SLURM_CONF", self.dir.join("slurm.conf"))
            .env("PATH", path);
        command
    }

    fn output(&self, program: &str, args: &[&str], cwd: &Path) -> String {
        let out = self.command(program, cwd).args(args).output().unwrap();
        assert!(
            out.status.success(),
            "{program} {args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    }

    /// Waits until job `id` (all its tasks) has left the queue.
    fn wait(&self, id: &str, cwd: &Path) {
        let until = Instant::now() + Duration::from_secs(300);
        loop {
            let queued = self.output("squeue", &["-h", "-j", id], cwd);
            if queued.trim().is_empty() {
                return;
            }
            assert!(Instant::now() < until, "job {id} never finished: {queued}");
            std::thread::sleep(Duration::from_millis(200));
        }
    }

    /// The state Slurm's controller remembers for `job` (`JobState=…`).
    fn state(&self, job: &str, cwd: &Path) -> String {
        let text = self.output("scontrol", &["show", "job", job], cwd);
        text.split_whitespace()
            .find_map(|w| w.strip_prefix("JobState="))
            .unwrap_or("?")
            .to_string()
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let _ = Command::new(script())
            .args(["stop", self.dir.to_str().unwrap()])
            .status();
    }
}

fn script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/slurm/cluster.sh")
}

/// The batch script of docs/cluster.md's Slurm section, made small: 4 tasks, 24 frames.
fn batch_script(scene: &Path) -> String {
    let doc =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/cluster.md"))
            .unwrap();
    let section = &doc[doc.find("## Slurm: an array").expect("the Slurm section")..];
    let block = section
        .split("```sh\n")
        .nth(1)
        .and_then(|rest| rest.split("```").next())
        .expect("the batch script");
    assert!(block.contains("--array=1-16") && block.contains("scenes/tennis-racket.toml"));
    block.replace("--array=1-16", "--array=1-4").replace(
        "scenes/tennis-racket.toml",
        &format!("{} --frames 24 --size 160x90", scene.display()),
    )
}

fn frames_and_manifest(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            let name = p.file_name().unwrap().to_string_lossy();
            name.starts_with("frame_") || name == "manifest.json"
        })
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(&p).unwrap(),
            )
        })
        .collect();
    files.sort();
    files
}

#[test]
#[ignore = "needs root, slurm-wlm and munge: .ci/run installs them and runs it with --ignored"]
fn the_documented_slurm_array_renders_what_one_process_renders() {
    let started = Instant::now();
    let phase = |what: &str| {
        eprintln!(
            "slurm test: {what} after {:.1} s",
            started.elapsed().as_secs_f64()
        )
    };
    let root = scratch("slurm");
    let cluster = Cluster::start(&root.join("cluster"));
    phase("cluster up");
    let work = root.join("submit");
    let scratch_dir = root.join("scratch");
    std::fs::create_dir_all(&work).unwrap();
    std::fs::create_dir_all(&scratch_dir).unwrap();
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/tennis-racket.toml");
    std::fs::write(work.join("rotviz.sbatch"), batch_script(&scene)).unwrap();

    // As the document says: keep the array's id, assemble after it.
    let sbatch = |args: &[&str]| -> String {
        let mut command = cluster.command("sbatch", &work);
        command.env("SCRATCH", &scratch_dir).args(args);
        let out = command.output().unwrap();
        assert!(
            out.status.success(),
            "sbatch {args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout)
            .unwrap()
            .trim()
            .split(';')
            .next()
            .unwrap()
            .to_string()
    };
    let array = sbatch(&["--parsable", "rotviz.sbatch"]);
    let frames = scratch_dir.join("racket");
    let assemble = sbatch(&[
        "--parsable",
        &format!("--dependency=afterok:{array}"),
        "--wrap",
        &format!(
            "rotviz assemble {} --out {}",
            frames.display(),
            work.join("racket.mp4").display()
        ),
    ]);
    phase("submitted");
    cluster.wait(&array, &work);
    phase("array done");
    cluster.wait(&assemble, &work);
    phase("assembled");
    assert_eq!(cluster.state(&assemble, &work), "COMPLETED");

    // One process, the same frames, manifest and MP4.
    let one = root.join("one");
    let rotviz = |args: &[&str]| {
        let (code, _, err) = common::rotviz(args);
        assert_eq!(code, 0, "{args:?}: {err}");
    };
    let small = ["--frames", "24", "--size", "160x90"];
    let scene_arg = scene.to_str().unwrap();
    rotviz(
        &[
            &["render", scene_arg][..],
            &small,
            &["--out", one.to_str().unwrap()],
        ]
        .concat(),
    );
    assert_eq!(frames_and_manifest(&frames), frames_and_manifest(&one));
    let one_mp4 = root.join("one.mp4");
    rotviz(
        &[
            &["render", scene_arg][..],
            &small,
            &["--out", one_mp4.to_str().unwrap()],
        ]
        .concat(),
    );
    assert!(std::fs::read(work.join("racket.mp4")).unwrap() == std::fs::read(&one_mp4).unwrap());

    // Task 2 lost its work: a new one-task array is refused with the fix, naming requeue …
    for k in 6..12 {
        std::fs::remove_file(frames.join(format!("frame_{k:05}.png"))).unwrap();
    }
    std::fs::remove_file(frames.join("manifest.shard-2-of-4.json")).unwrap();
    let wrong = sbatch(&["--parsable", "--array=2", "rotviz.sbatch"]);
    cluster.wait(&wrong, &work);
    phase("one-task array done");
    let log = std::fs::read_to_string(work.join(format!("slurm-{wrong}_2.out"))).unwrap();
    assert!(
        log.contains("4-way split") && log.contains("scontrol requeue"),
        "{log}"
    );
    assert!(!frames.join("manifest.shard-1-of-1.json").exists());
    // … and the requeue of the original task redoes just that part.
    let task = format!("{array}_2");
    cluster.output("scontrol", &["requeue", &task], &work);
    // Slurm holds a requeued job back (its begin time two minutes on); the docs say how to
    // start it at once.
    cluster.output(
        "scontrol",
        &["update", &format!("JobId={task}"), "StartTime=now"],
        &work,
    );
    let until = Instant::now() + Duration::from_secs(300);
    while !frames.join("manifest.shard-2-of-4.json").exists()
        || cluster.state(&task, &work) != "COMPLETED"
    {
        assert!(Instant::now() < until, "the requeued task never finished");
        std::thread::sleep(Duration::from_millis(200));
    }
    phase("requeued task done");
    let (code, _, err) = common::rotviz(&["assemble", frames.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(frames_and_manifest(&frames), frames_and_manifest(&one));
}
