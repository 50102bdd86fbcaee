//! Rendering on a cluster: a sequence split into N contiguous blocks of frames (`--shard I/N`),
//! each written by its own process into a shared folder with its own manifest part, and
//! `rotviz assemble`, which checks the parts and writes the whole manifest. No scheduler of
//! our own: the index comes from the engine that runs the shards (a Kubernetes Indexed Job,
//! a Slurm array, a CI matrix).

use std::collections::BTreeMap;
use std::ops::Range;
use std::path::{Path, PathBuf};

use crate::output::sequence::{FrameRecord, Manifest, sha256_hex};

/// Shard `index` (1-based, as cargo-nextest and Playwright count) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Shard {
    pub index: u64,
    pub count: u64,
}

/// Most shards a run may be split into.
pub const MAX_SHARDS: u64 = 100_000;

impl Shard {
    /// `I/N` with 1 ≤ I ≤ N.
    pub fn parse(text: &str) -> Result<Shard, String> {
        let bad = || format!("--shard {text:?}: expected I/N with 1 ≤ I ≤ N, e.g. 2/8, or auto");
        let (i, n) = text.trim().split_once('/').ok_or_else(bad)?;
        let index: u64 = i.trim().parse().map_err(|_| bad())?;
        let count: u64 = n.trim().parse().map_err(|_| bad())?;
        Shard::new(index, count).ok_or_else(bad)
    }

    fn new(index: u64, count: u64) -> Option<Shard> {
        (index >= 1 && index <= count && count <= MAX_SHARDS).then_some(Shard { index, count })
    }

    /// The shard the scheduler says this process is (`--shard auto`), from its variables:
    /// `ROTVIZ_SHARD=I/N`; Kubernetes' `JOB_COMPLETION_INDEX` (0-based) with the count in
    /// `ROTVIZ_SHARD_COUNT` (Kubernetes does not expose it); Slurm's `SLURM_ARRAY_TASK_ID`
    /// with `_MIN`, `_MAX`, `_STEP` and `_COUNT`. Where several are set they must agree.
    pub fn from_env(var: &dyn Fn(&str) -> Option<String>) -> Result<Shard, String> {
        let number = |name: &str| -> Result<Option<u64>, String> {
            match var(name) {
                None => Ok(None),
                Some(v) => v
                    .trim()
                    .parse::<u64>()
                    .map(Some)
                    .map_err(|_| format!("{name}={v:?} is not a whole number")),
            }
        };
        let mut found: Vec<(String, Shard)> = Vec::new();
        if let Some(text) = var("ROTVIZ_SHARD") {
            let shard = Shard::parse(&text).map_err(|e| format!("ROTVIZ_SHARD: {e}"))?;
            found.push(("ROTVIZ_SHARD".into(), shard));
        }
        if let Some(index) = number("JOB_COMPLETION_INDEX")? {
            let count = number("ROTVIZ_SHARD_COUNT")?.ok_or(
                "JOB_COMPLETION_INDEX is set but ROTVIZ_SHARD_COUNT is not: Kubernetes does not expose the number of completions, so set ROTVIZ_SHARD_COUNT to the Job's `completions`",
            )?;
            let shard = Shard::new(index + 1, count).ok_or_else(|| {
                format!("JOB_COMPLETION_INDEX={index} is not below ROTVIZ_SHARD_COUNT={count}")
            })?;
            found.push(("JOB_COMPLETION_INDEX".into(), shard));
        }
        if let Some(id) = number("SLURM_ARRAY_TASK_ID")? {
            let min = number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
            let step = number("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1).max(1);
            let max = number("SLURM_ARRAY_TASK_MAX")?;
            let given_count = number("SLURM_ARRAY_TASK_COUNT")?;
            let count = match (max, given_count) {
                (Some(max), Some(count)) => {
                    let from_range = max.checked_sub(min).map(|d| d / step + 1);
                    if from_range != Some(count) {
                        return Err(format!(
                            "SLURM_ARRAY_TASK_COUNT={count} disagrees with MIN={min}, MAX={max}, STEP={step}"
                        ));
                    }
                    count
                }
                (Some(max), None) => max
                    .checked_sub(min)
                    .map(|d| d / step + 1)
                    .ok_or("SLURM_ARRAY_TASK_MAX is below SLURM_ARRAY_TASK_MIN")?,
                (None, Some(count)) => count,
                (None, None) => {
                    return Err(
                        "SLURM_ARRAY_TASK_ID is set without SLURM_ARRAY_TASK_COUNT or _MAX".into(),
                    );
                }
            };
            let offset = id
                .checked_sub(min)
                .filter(|d| d % step == 0)
                .ok_or_else(|| {
                    format!(
                        "SLURM_ARRAY_TASK_ID={id} is not MIN={min} plus a multiple of STEP={step}"
                    )
                })?;
            let shard = Shard::new(offset / step + 1, count).ok_or_else(|| {
                format!(
                    "SLURM_ARRAY_TASK_ID={id} is task {} of {count}",
                    offset / step + 1
                )
            })?;
            found.push(("SLURM_ARRAY_TASK_ID".into(), shard));
        }
        let Some((first_name, first)) = found.first().cloned() else {
            return Err("--shard auto found no scheduler variables: set ROTVIZ_SHARD=I/N, JOB_COMPLETION_INDEX with ROTVIZ_SHARD_COUNT (Kubernetes), or run in a Slurm array".into());
        };
        for (name, shard) in &found[1..] {
            if *shard != first {
                return Err(format!(
                    "{first_name} says shard {}/{} but {name} says {}/{}",
                    first.index, first.count, shard.index, shard.count
                ));
            }
        }
        Ok(first)
    }

    /// The frames of `total` this shard renders: a contiguous block, the blocks of 1…N in
    /// order covering every frame once.
    pub fn frames(&self, total: u64) -> Range<u64> {
        let at = |i: u64| (i as u128 * total as u128 / self.count as u128) as u64;
        at(self.index - 1)..at(self.index)
    }

    /// The file of this shard's manifest part.
    pub fn manifest_name(&self) -> String {
        format!("manifest.shard-{}-of-{}.json", self.index, self.count)
    }

    /// A lock file of this shard's own, so that shards share a folder but a shard never runs
    /// twice at once.
    pub fn lock_name(&self) -> String {
        format!(".rotviz-shard-{}-of-{}.lock", self.index, self.count)
    }
}

/// Why a folder of shards cannot be assembled.
#[derive(Debug, thiserror::Error)]
pub enum AssembleError {
    /// Bad input (no parts, parts of different runs): exit 2.
    #[error("{0}")]
    Input(String),
    /// A frame missing or not what its shard recorded: exit 1.
    #[error("{0}")]
    Incomplete(String),
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
}

/// The manifest parts in `dir`, checked to be the N parts of one run: (shard, part) by index.
fn read_parts(dir: &Path) -> Result<Vec<(Shard, Manifest)>, AssembleError> {
    let entries = std::fs::read_dir(dir).map_err(|source| AssembleError::Io {
        path: dir.into(),
        source,
    })?;
    let mut parts: BTreeMap<u64, (Shard, Manifest)> = BTreeMap::new();
    let mut counts = std::collections::BTreeSet::new();
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(spec) = name
            .strip_prefix("manifest.shard-")
            .and_then(|rest| rest.strip_suffix(".json"))
        else {
            continue;
        };
        let Some(shard) = spec
            .split_once("-of-")
            .and_then(|(i, n)| Shard::new(i.parse().ok()?, n.parse().ok()?))
        else {
            continue;
        };
        let manifest = Manifest::read(&entry.path()).ok_or_else(|| {
            AssembleError::Input(format!("{name}: not a readable rotviz manifest"))
        })?;
        counts.insert(shard.count);
        parts.insert(shard.index, (shard, manifest));
    }
    if parts.is_empty() {
        return Err(AssembleError::Input(format!(
            "{}: no shard manifests (manifest.shard-I-of-N.json); render with --shard I/N into this folder first",
            dir.display()
        )));
    }
    if counts.len() > 1 {
        return Err(AssembleError::Input(format!(
            "{}: parts of runs split different ways ({:?} shards); remove the stale ones",
            dir.display(),
            counts
        )));
    }
    let count = *counts.iter().next().expect("one count");
    let missing: Vec<String> = (1..=count)
        .filter(|i| !parts.contains_key(i))
        .map(|i| format!("{i}/{count}"))
        .collect();
    if !missing.is_empty() {
        return Err(AssembleError::Incomplete(format!(
            "{}: shard {} has not written its manifest (not run, or not finished)",
            dir.display(),
            missing.join(", ")
        )));
    }
    let parts: Vec<(Shard, Manifest)> = parts.into_values().collect();
    let first = &parts[0].1;
    for (shard, part) in &parts[1..] {
        if !part.same_render(first) || part.rotviz_version != first.rotviz_version {
            return Err(AssembleError::Input(format!(
                "{}: shard {}/{} was rendered with other settings (scene, size, fps, frames, adapter or version) than shard 1",
                dir.display(),
                shard.index,
                shard.count
            )));
        }
    }
    Ok(parts)
}

/// Checks that every frame of the run is in `dir` and matches its shard's manifest (SHA-256),
/// then writes the whole `manifest.json`. Returns it.
pub fn assemble(dir: &Path) -> Result<Manifest, AssembleError> {
    let parts = read_parts(dir)?;
    let total = parts[0].1.frame_count;
    let mut frames: BTreeMap<String, (Shard, FrameRecord)> = BTreeMap::new();
    for (shard, part) in &parts {
        if !part.complete {
            return Err(AssembleError::Incomplete(format!(
                "{}: shard {}/{} did not finish (its manifest is not complete); run it again",
                dir.display(),
                shard.index,
                shard.count
            )));
        }
        for record in &part.frames {
            frames.insert(record.file.clone(), (*shard, record.clone()));
        }
    }
    let mut records = Vec::with_capacity(total as usize);
    // The parts are in shard order, and their blocks cover the frames in order.
    for (k, owner) in parts
        .iter()
        .flat_map(|(s, _)| s.frames(total).map(move |k| (k, *s)))
    {
        let name = crate::output::sequence::frame_file_name(k, total);
        let Some((_, record)) = frames.get(&name) else {
            return Err(AssembleError::Incomplete(format!(
                "{}: {name} (shard {}/{}) is not in its shard's manifest",
                dir.display(),
                owner.index,
                owner.count
            )));
        };
        let path = dir.join(&name);
        let bytes = std::fs::read(&path).map_err(|_| {
            AssembleError::Incomplete(format!(
                "{}: {name} (shard {}/{}) is missing",
                dir.display(),
                owner.index,
                owner.count
            ))
        })?;
        if sha256_hex(&bytes) != record.sha256 {
            return Err(AssembleError::Incomplete(format!(
                "{}: {name} (shard {}/{}) does not match its shard's manifest (SHA-256); render that shard again",
                dir.display(),
                owner.index,
                owner.count
            )));
        }
        records.push(record.clone());
    }
    let mut manifest = parts[0].1.clone();
    manifest.frames = records;
    manifest.complete = true;
    manifest.shard = None;
    let path = dir.join("manifest.json");
    manifest
        .write(&path)
        .map_err(|source| AssembleError::Io { path, source })?;
    Ok(manifest)
}

/// How `assemble` encodes the frames into one animation file.
#[derive(Debug, Clone, Copy)]
pub struct Encoding {
    pub format: crate::output::animation::Format,
    pub hold: f64,
    pub loops: Option<u16>,
    pub quality: u8,
}

/// Encodes the assembled frames of `dir`, in order, into `out` (written atomically, with its
/// `FILE.json` sidecar), as a one-process render to that file would.
pub fn encode_frames(
    dir: &Path,
    manifest: &Manifest,
    out: &Path,
    encoding: Encoding,
) -> Result<(), AssembleError> {
    use crate::output::animation::{FileManifest, Playback, animation_writer, sidecar_path};
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| AssembleError::Io { path, source }
    };
    let decode = |record: &FrameRecord| -> Result<crate::render::Image, AssembleError> {
        let path = dir.join(&record.file);
        let bytes = std::fs::read(&path).map_err(io(&path))?;
        let image = image::load_from_memory_with_format(&bytes, image::ImageFormat::Png)
            .map_err(|e| AssembleError::Incomplete(format!("{}: {e}", path.display())))?
            .to_rgba8();
        Ok(crate::render::Image {
            width: image.width(),
            height: image.height(),
            pixels: image.into_raw(),
        })
    };
    let first = match manifest.frames.first() {
        Some(record) => decode(record)?,
        None => {
            return Err(AssembleError::Input(
                "the run has no frames to encode".into(),
            ));
        }
    };
    let playback = Playback {
        width: manifest.size[0],
        height: manifest.size[1],
        fps: manifest.fps,
        frame_count: manifest.frame_count,
        hold: encoding.hold,
        loops: encoding.loops,
        quality: encoding.quality,
        transparent: first.pixels.chunks_exact(4).any(|p| p[3] < 255),
    };
    if let Some(parent) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(io(parent))?;
    }
    let mut file = crate::output::AtomicFile::create(out).map_err(io(out))?;
    let (bytes, sha256) = {
        let mut counted = crate::job::HashingWriter::new(&mut file);
        {
            let mut writer = animation_writer(encoding.format, playback, Box::new(&mut counted))
                .map_err(io(out))?;
            writer.push(first).map_err(io(out))?;
            for record in &manifest.frames[1..] {
                writer.push(decode(record)?).map_err(io(out))?;
            }
            writer.finish().map_err(io(out))?;
        }
        counted.finish()
    };
    file.commit().map_err(io(out))?;
    let sidecar = FileManifest {
        rotviz_version: env!("CARGO_PKG_VERSION").into(),
        format: encoding.format.name().into(),
        content_type: encoding.format.content_type().into(),
        scene: manifest.scene.clone(),
        scene_origin: manifest.scene_origin.clone(),
        scene_sha256: manifest.scene_sha256.clone(),
        adapter: manifest.adapter.clone(),
        backend: manifest.backend.clone(),
        size: manifest.size,
        fps: manifest.fps,
        frame_count: manifest.frame_count,
        hold: encoding.hold,
        frame_times: manifest.frames.iter().map(|r| r.t).collect(),
        bytes,
        sha256,
    };
    let path = sidecar_path(out);
    let text = serde_json::to_string_pretty(&sidecar).map_err(std::io::Error::other);
    text.and_then(|text| crate::output::write_atomically(&path, |f| f.write_all(text.as_bytes())))
        .map_err(io(&path))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env<'a>(pairs: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |name| {
            pairs
                .iter()
                .find(|(k, _)| *k == name)
                .map(|(_, v)| v.to_string())
        }
    }

    #[test]
    fn flags_parse_and_refuse_nonsense() {
        assert_eq!(Shard::parse("2/8"), Ok(Shard { index: 2, count: 8 }));
        assert_eq!(Shard::parse(" 1 / 1 "), Ok(Shard { index: 1, count: 1 }));
        for bad in ["0/3", "4/3", "3", "a/b", "1/0", "-1/3", "1/1000000"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn blocks_cover_every_frame_once_in_order() {
        for total in [0u64, 1, 2, 29, 30, 31, 1000] {
            for count in [1u64, 2, 3, 7, 30, 64] {
                let mut next = 0;
                for index in 1..=count {
                    let r = Shard { index, count }.frames(total);
                    assert_eq!(r.start, next);
                    next = r.end;
                }
                assert_eq!(next, total);
            }
        }
        assert_eq!(Shard { index: 3, count: 7 }.frames(30), 8..12);
    }

    #[test]
    fn scheduler_variables() {
        let kubernetes = [("JOB_COMPLETION_INDEX", "0"), ("ROTVIZ_SHARD_COUNT", "4")];
        assert_eq!(
            Shard::from_env(&env(&kubernetes)),
            Ok(Shard { index: 1, count: 4 })
        );
        assert!(
            Shard::from_env(&env(&[("JOB_COMPLETION_INDEX", "2")]))
                .unwrap_err()
                .contains("ROTVIZ_SHARD_COUNT")
        );
        assert!(
            Shard::from_env(&env(&[
                ("JOB_COMPLETION_INDEX", "4"),
                ("ROTVIZ_SHARD_COUNT", "4")
            ]))
            .is_err()
        );
        // Slurm: --array=10-30:10 is tasks 10, 20, 30.
        let slurm = [
            ("SLURM_ARRAY_TASK_ID", "20"),
            ("SLURM_ARRAY_TASK_MIN", "10"),
            ("SLURM_ARRAY_TASK_MAX", "30"),
            ("SLURM_ARRAY_TASK_STEP", "10"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ];
        assert_eq!(
            Shard::from_env(&env(&slurm)),
            Ok(Shard { index: 2, count: 3 })
        );
        let off_grid = [
            ("SLURM_ARRAY_TASK_ID", "15"),
            ("SLURM_ARRAY_TASK_MIN", "10"),
            ("SLURM_ARRAY_TASK_MAX", "30"),
            ("SLURM_ARRAY_TASK_STEP", "10"),
        ];
        assert!(Shard::from_env(&env(&off_grid)).is_err());
        let disagreeing_count = [
            ("SLURM_ARRAY_TASK_ID", "1"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", "4"),
            ("SLURM_ARRAY_TASK_COUNT", "5"),
        ];
        assert!(Shard::from_env(&env(&disagreeing_count)).is_err());
        assert_eq!(
            Shard::from_env(&env(&[("ROTVIZ_SHARD", "3/5")])),
            Ok(Shard { index: 3, count: 5 })
        );
        // Two sources that disagree are an error; that agree, fine.
        let both = [
            ("ROTVIZ_SHARD", "2/4"),
            ("JOB_COMPLETION_INDEX", "0"),
            ("ROTVIZ_SHARD_COUNT", "4"),
        ];
        assert!(Shard::from_env(&env(&both)).unwrap_err().contains("says"));
        let agreeing = [
            ("ROTVIZ_SHARD", "1/4"),
            ("JOB_COMPLETION_INDEX", "0"),
            ("ROTVIZ_SHARD_COUNT", "4"),
        ];
        assert_eq!(
            Shard::from_env(&env(&agreeing)),
            Ok(Shard { index: 1, count: 4 })
        );
        assert!(
            Shard::from_env(&env(&[]))
                .unwrap_err()
                .contains("no scheduler")
        );
    }
}
