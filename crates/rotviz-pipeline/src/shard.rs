//! Rendering on a cluster: a sequence split into N contiguous blocks of frames (`--shard I/N`),
//! each written by its own process into a shared folder with its own manifest part, and
//! `rotviz assemble`, which checks the parts and writes the whole manifest. No scheduler of
//! our own: the index comes from the engine that runs the shards (a Kubernetes Indexed Job,
//! a Slurm array, a CI matrix).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use rotviz_output::Format;
use rotviz_output::sequence::{FrameRecord, Manifest, sha256_hex};
pub use rotviz_output::{MAX_SHARDS, Shard};

use crate::knob::{Knob, RequestError, shown};
use crate::request::{check_available, check_hold, check_loops, check_quality};

/// The shard `text` names: `I/N`, or `auto` for the scheduler's variables (read by `var`);
/// with `auto`, checked against the split the parts already in `dir` were made by.
pub fn parse_shard(
    text: &str,
    var: &dyn Fn(&str) -> Option<String>,
    dir: Option<&Path>,
) -> Result<Shard, RequestError> {
    let wrong = |m: String| {
        RequestError::invalid(
            Knob::Shard,
            Some(shown(text)),
            format!("{{0}} {}: {m}", shown(text)),
        )
    };
    let shard = Shard::from_flag(text, var).map_err(wrong)?;
    if let (Some(dir), "auto") = (dir, text)
        && let Some(other) = shard.other_split(dir)
    {
        let redo = redo_index(var, dir, other);
        let task = var("SLURM_ARRAY_TASK_ID")
            .map(|id| id.trim().to_string())
            .unwrap_or_else(|| redo.to_string());
        return Err(RequestError::invalid(
            Knob::Shard,
            Some(text.into()),
            format!(
                "{{0}} auto: the scheduler says this is shard {} of {}, but {} holds the parts of a {other}-way split; \
                 to redo that part give it explicitly ({{0}} {redo}/{other}), or with Slurm requeue the failed task of the \
                 original array (scontrol requeue JOBID_{task}) instead of submitting a new one-task array",
                shard.index,
                shard.count,
                dir.display()
            ),
        ));
    }
    Ok(shard)
}

/// The part of the `count`-way split in `dir` that a misnumbered rerun most likely meant: the
/// scheduler's own task number where it is one of the split's (docs/cluster.md numbers a
/// Slurm array from 1, so `sbatch --array=2` meant part 2; a Kubernetes index counts from 0),
/// else the first part whose manifest is missing, else the first.
fn redo_index(var: &dyn Fn(&str) -> Option<String>, dir: &Path, count: u64) -> u64 {
    let number = |name: &str| var(name).and_then(|v| v.trim().parse::<u64>().ok());
    let of_split = |i: u64| (1..=count).contains(&i).then_some(i);
    number("SLURM_ARRAY_TASK_ID")
        .and_then(of_split)
        .or_else(|| number("JOB_COMPLETION_INDEX").and_then(|i| of_split(i + 1)))
        .or_else(|| {
            (1..=count).find(|&i| {
                Shard::new(i, count).is_some_and(|s| !dir.join(s.manifest_name()).exists())
            })
        })
        .unwrap_or(1)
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
    /// A file of the folder could not be read or written: exit 2.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What went wrong.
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
        let Some(shard) = Shard::of_manifest_name(&name) else {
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
            "{}: no shard manifests (manifest.shard-I-of-N.json); render the shards (I of N) into this folder first",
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
        if let Some((setting, theirs, first_value)) = part.setting_differing_from(first) {
            return Err(AssembleError::Input(format!(
                "{}: shard {}/{} was rendered with another {setting} than shard 1: {theirs}, not {first_value} (parts of two runs; render the odd one again)",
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
        let name = rotviz_output::sequence::frame_file_name(k, total);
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
    // A frame file that is not one of this run's (left by a longer run) would be taken for
    // one by whoever reads the folder next: say so rather than bless the folder.
    let expected: std::collections::BTreeSet<&str> =
        records.iter().map(|r| r.file.as_str()).collect();
    let mut strays: Vec<String> = std::fs::read_dir(dir)
        .map_err(|source| AssembleError::Io {
            path: dir.to_path_buf(),
            source,
        })?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|name| {
            rotviz_output::sequence::frame_index(name).is_some()
                && !expected.contains(name.as_str())
        })
        .collect();
    strays.sort();
    if let Some(first) = strays.first() {
        return Err(AssembleError::Incomplete(format!(
            "{}: {first}{} not a frame of this {total}-frame run (left by another run?); remove {}",
            dir.display(),
            match strays.len() {
                1 => " is".to_string(),
                n => format!(" and {} more are", n - 1),
            },
            if strays.len() == 1 { "it" } else { "them" }
        )));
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
    /// An animation format: APNG, GIF, MP4, WebM, MOV.
    pub format: rotviz_output::Format,
    /// Seconds the last frame is held before the loop restarts.
    pub hold: f64,
    /// Plays of an APNG or GIF before it stops; `None` loops forever.
    pub loops: Option<u16>,
    /// Video quality 0–100.
    pub quality: u8,
}

impl Encoding {
    /// The encoding asked for: `format` must hold an animation, and the hold, loops and
    /// quality keep the rules a render's do. A hold not given is `default_hold`.
    pub fn new(
        format: Format,
        hold: Option<f64>,
        loops: Option<u64>,
        quality: Option<u64>,
        default_hold: f64,
    ) -> Result<Encoding, RequestError> {
        if !format.is_animation() {
            return Err(RequestError::invalid(
                Knob::Out,
                Some(format.name().into()),
                "{0} is one animation file (.apng .gif .mp4 .webm .mov): the frames are already in the folder",
            ));
        }
        check_available(format)?;
        hold.map(check_hold).transpose()?;
        loops.map(check_loops).transpose()?;
        quality.map(check_quality).transpose()?;
        if loops.is_some() && !matches!(format, Format::Apng | Format::Gif) {
            return Err(RequestError::invalid(
                Knob::Loop,
                None,
                "{0} is for .apng and .gif (video players loop on their own); here it would change nothing",
            ));
        }
        Ok(Encoding {
            format,
            hold: hold.unwrap_or(default_hold),
            loops: loops.filter(|&n| n > 0).map(|n| n as u16),
            quality: quality.map_or(rotviz_output::DEFAULT_QUALITY, |q| q as u8),
        })
    }
}

/// Encodes the assembled frames of `dir`, in order, into `out` (written atomically, with its
/// `FILE.json` sidecar), as a one-process render to that file would.
pub fn encode_frames(
    dir: &Path,
    manifest: &Manifest,
    out: &Path,
    encoding: Encoding,
) -> Result<(), AssembleError> {
    use rotviz_output::{FileManifest, Playback, animation::animation_writer, sidecar_path};
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| AssembleError::Io { path, source }
    };
    let decode = |record: &FrameRecord| -> Result<rotviz_raster::Image, AssembleError> {
        let path = dir.join(&record.file);
        let bytes = std::fs::read(&path).map_err(io(&path))?;
        let image = image::load_from_memory_with_format(&bytes, image::ImageFormat::Png)
            .map_err(|e| AssembleError::Incomplete(format!("{}: {e}", path.display())))?
            .to_rgba8();
        Ok(rotviz_raster::Image {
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
    let mut file = rotviz_output::AtomicFile::create(out).map_err(io(out))?;
    let (bytes, sha256) = {
        let mut counted = rotviz_output::HashingWriter::new(&mut file);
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
    text.and_then(|text| rotviz_output::write_atomically(&path, |f| f.write_all(text.as_bytes())))
        .map_err(io(&path))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A rerun told "shard 1 of 1" in a folder split four ways is pointed at the part it
    /// meant: the Slurm task's own number, else a Kubernetes index's, else the missing part.
    #[test]
    fn a_misnumbered_rerun_is_pointed_at_the_part_it_meant() {
        let dir = std::env::temp_dir().join(format!("rotviz-redo-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for i in [1, 2, 4] {
            let part = Shard::new(i, 4).unwrap().manifest_name();
            std::fs::write(dir.join(part), "{}").unwrap();
        }
        let vars = |pairs: &'static [(&'static str, &'static str)]| {
            move |name: &str| {
                pairs
                    .iter()
                    .find(|(k, _)| *k == name)
                    .map(|(_, v)| v.to_string())
            }
        };
        let slurm = vars(&[
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_MIN", "2"),
            ("SLURM_ARRAY_TASK_MAX", "2"),
        ]);
        assert_eq!(redo_index(&slurm, &dir, 4), 2);
        let e = parse_shard("auto", &slurm, Some(&dir)).unwrap_err();
        let worded = e.worded(&|_| "--shard".into());
        assert!(
            worded.contains("(--shard 2/4)") && worded.contains("JOBID_2"),
            "{worded}"
        );
        let kubernetes = vars(&[("JOB_COMPLETION_INDEX", "0"), ("ROTVIZ_SHARD_COUNT", "1")]);
        assert_eq!(redo_index(&kubernetes, &dir, 4), 1);
        // A task number outside the split: the part whose manifest is missing.
        let outside = vars(&[
            ("SLURM_ARRAY_TASK_ID", "9"),
            ("SLURM_ARRAY_TASK_COUNT", "1"),
        ]);
        assert_eq!(redo_index(&outside, &dir, 4), 3);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
