//! A PNG sequence: frames written atomically into a folder, with a manifest that a resumed run
//! (or a shard's retry) checks by SHA-256.

use std::collections::BTreeMap;
use std::io;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use crate::drawer::Renderer;
use rotviz_core::dynamics::Motion;
use rotviz_core::scene::{FrameTimes, Scene};
use rotviz_output::sequence::{
    FrameRecord, Manifest, SequenceWriter, frame_file_name, frame_index, remove_other_manifests,
    reusable_frames, sha256_hex,
};
use rotviz_output::{DirLock, Shard, remove_stale_temporaries};
use rotviz_raster::DrawnImage;

use crate::JobError;
use crate::draw::draw_frames_on_two_devices;
use crate::draw::sized_figure;

/// Which frames to make and where.
#[derive(Debug, Clone)]
pub(crate) struct SequenceOptions {
    pub out_dir: PathBuf,
    /// Which frames: t_k for k = 0 … count − 1.
    pub times: FrameTimes,
    pub size: [u32; 2],
    /// Keep intact frames of an earlier run with the same settings.
    pub resume: bool,
    /// PNG encoding threads.
    pub workers: usize,
    /// Only this shard's block of frames, beside other shards in the same folder.
    pub shard: Option<Shard>,
}

/// What a sequence run did: its manifest, and how many frames it drew (the rest were kept from
/// an earlier run by `--resume`).
#[derive(Debug, Clone)]
pub(crate) struct SequenceOutcome {
    pub manifest: Manifest,
    pub drawn: u64,
}

/// Renders a PNG sequence with its manifest. `progress(done, total)` is called as frames finish.
pub(crate) fn render_sequence(
    scene: &Scene,
    motion: &Motion,
    renderer: &mut Renderer,
    options: &SequenceOptions,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<SequenceOutcome, JobError> {
    let dir = &options.out_dir;
    let io_error = |path: &Path| {
        let path = path.to_path_buf();
        move |source| JobError::Io { path, source }
    };
    let figure = sized_figure(scene, motion, options.size)?;
    // One run at a time per folder (per shard, for shards sharing a folder); the lock lives
    // until this function returns.
    let _lock = open_folder(options)?;
    let manifest_path = dir.join(
        options
            .shard
            .map_or_else(|| "manifest.json".to_string(), |s| s.manifest_name()),
    );
    let range = options
        .shard
        .map_or(0..options.times.count, |s| s.frames(options.times.count));
    let mut manifest = new_manifest(scene, renderer, options);
    let previous = Manifest::read(&manifest_path);
    // A shard run again (a retried pod) keeps what it already wrote: always resumable.
    let resumable = (options.resume || options.shard.is_some())
        && previous
            .as_ref()
            .is_some_and(|previous| previous.same_render(&manifest));
    let reused: BTreeMap<String, FrameRecord> = match &previous {
        Some(previous) if resumable => {
            let mut reused = reusable_frames(dir, previous, &options.times);
            reused.retain(|name, _| frame_index(name).is_some_and(|k| range.contains(&k)));
            // A resumed run that finds everything in place changes nothing (so an intact run
            // in a read-only folder can be checked).
            let count = range.end - range.start;
            if previous.complete && reused.len() as u64 == count {
                progress(count, count);
                return Ok(SequenceOutcome {
                    manifest: previous.clone(),
                    drawn: 0,
                });
            }
            reused
        }
        _ => BTreeMap::new(),
    };
    clear_other_runs(dir, options, &reused, &manifest_path, &manifest).map_err(io_error(dir))?;
    // Written before the first frame, so a run killed at once can still be resumed.
    manifest.frames = reused.values().cloned().collect();
    manifest
        .write(&manifest_path)
        .map_err(io_error(&manifest_path))?;
    let mut records: BTreeMap<u64, FrameRecord> = BTreeMap::new();
    let total = options.times.count;
    let shard_total = range.end - range.start;
    let mut writer = SequenceWriter::new(dir, options.workers);
    let mut last_flush = Instant::now();
    let mut done = 0u64;
    let mut to_draw = Vec::new();
    for k in range.clone() {
        let t = options.times.time(k);
        match reused.get(&frame_file_name(k, total)).filter(|r| r.t == t) {
            Some(record) => {
                records.insert(k, record.clone());
                done += 1;
                progress(done, shard_total);
            }
            None => to_draw.push(k),
        }
    }
    let drawn = to_draw.len() as u64;
    let mut each = |k: u64, t: f64, image: DrawnImage| -> Result<(), JobError> {
        writer
            .push(k, t, frame_file_name(k, total), image)
            .map_err(io_error(dir))?;
        for (index, record) in writer.finished().map_err(io_error(dir))? {
            records.insert(index, record);
            done += 1;
            progress(done, shard_total);
        }
        // The manifest is refreshed now and then, so an interrupted run can resume.
        if last_flush.elapsed() > Duration::from_secs(2) {
            manifest.frames = records.values().cloned().collect();
            manifest
                .write(&manifest_path)
                .map_err(io_error(&manifest_path))?;
            last_flush = Instant::now();
        }
        Ok(())
    };
    let mut sequence = rotviz_core::figure::FrameSequence::new(&figure, motion, options.times);
    draw_frames_on_two_devices(
        renderer,
        &mut |k, _| sequence.frame(k),
        &options.times,
        options.size,
        to_draw,
        &mut each,
    )?;
    for (index, record) in writer.finish().map_err(io_error(dir))? {
        records.insert(index, record);
        done += 1;
        progress(done, shard_total);
    }
    // The frames went to disk unsynced; one sync for all of them before the manifest that
    // calls the run complete.
    rotviz_core::timings::time(rotviz_core::timings::Stage::Write, || {
        rotviz_output::sync_filesystem(dir)
    });
    manifest.frames = records.into_values().collect();
    manifest.complete = true;
    manifest
        .write(&manifest_path)
        .map_err(io_error(&manifest_path))?;
    Ok(SequenceOutcome { manifest, drawn })
}

/// What earlier, different runs left in the folder: their frames and their manifests.
fn clear_other_runs(
    dir: &Path,
    options: &SequenceOptions,
    reused: &BTreeMap<String, FrameRecord>,
    manifest_path: &Path,
    manifest: &Manifest,
) -> io::Result<()> {
    // The folder holds the frames of one run: those of earlier, different runs go (a shorter
    // re-render would otherwise leave frames beyond its end that a later diff trips over).
    // A shard leaves the folder's other frames to their shards.
    if options.shard.is_none() {
        remove_other_frames(dir, reused)?;
    }
    // A manifest of another render, left here by an earlier run (a whole run of 240 frames
    // before this 120-frame shard), would claim frames this run rewrites: it goes.
    let own = manifest_path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    remove_other_manifests(dir, &own, manifest)
}

/// The sequence's folder, made if need be and locked for this run (or this shard), with the
/// temporaries of dead runs cleared.
fn open_folder(options: &SequenceOptions) -> Result<DirLock, JobError> {
    let dir = &options.out_dir;
    let io_error = |path: &Path| {
        let path = path.to_path_buf();
        move |source| JobError::Io { path, source }
    };
    if dir.exists() && !dir.is_dir() {
        let message = "exists and is not a folder; a PNG sequence is written into a folder";
        return Err(io_error(dir)(io::Error::new(
            io::ErrorKind::AlreadyExists,
            message,
        )));
    }
    std::fs::create_dir_all(dir).map_err(io_error(dir))?;
    let lock = match options.shard {
        None => DirLock::try_acquire(dir)?,
        Some(shard) => DirLock::try_acquire_file(dir, &shard.lock_name())?,
    };
    // Shards may run on other machines, whose process ids mean nothing here: their
    // temporaries are left for the run that assembles.
    if options.shard.is_none() {
        remove_stale_temporaries(dir);
    }
    Ok(lock)
}

/// The manifest of this run, before any frame: what a resumed run must match.
fn new_manifest(scene: &Scene, renderer: &Renderer, options: &SequenceOptions) -> Manifest {
    Manifest {
        rotviz_version: env!("CARGO_PKG_VERSION").into(),
        scene: scene.name.clone(),
        scene_origin: scene.origin.clone(),
        scene_sha256: sha256_hex(scene.source.as_bytes()),
        frame_count: options.times.count,
        fps: options.times.fps,
        size: options.size,
        msaa: renderer.samples(),
        adapter: renderer.adapter_description(),
        backend: renderer.backend_name(),
        hold: Some(crate::request::default_hold(scene)),
        complete: false,
        frames: Vec::new(),
        shard: options.shard,
    }
}

/// Removes sequence frames (`frame_<digits>.png`) other than those this run keeps: frames of
/// earlier, different runs, frames beyond this run's count, damaged ones about to be redrawn.
fn remove_other_frames(dir: &Path, keep: &BTreeMap<String, FrameRecord>) -> io::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let entry = entry?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if frame_index(&name).is_some() && !keep.contains_key(&name) {
            std::fs::remove_file(entry.path())?;
        }
    }
    Ok(())
}
