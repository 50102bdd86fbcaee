//! A render job: a scene's frames through the figure, the renderer and the PNG writer.

use std::collections::BTreeMap;
use std::io;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use crate::dynamics::Motion;
use crate::figure::Figure;
use crate::output::sequence::{
    FrameRecord, Manifest, SequenceWriter, frame_file_name, frame_index, reusable_frames,
    sha256_hex,
};
use crate::output::{DirLock, LockError, remove_stale_temporaries};
use crate::render::{Image, PendingImage, RenderError, Renderer};
use crate::scene::{FrameTimes, Scene};

#[derive(Debug, thiserror::Error)]
pub enum JobError {
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error("{}: {source}", path.display())]
    Io { path: PathBuf, source: io::Error },
    #[error(transparent)]
    Locked(#[from] LockError),
    /// The camera would show an empty frame.
    #[error("{0}")]
    EmptyView(String),
}

/// Which frames to make and where.
#[derive(Debug, Clone)]
pub struct SequenceOptions {
    pub out_dir: PathBuf,
    /// Which frames: t_k for k = 0 … count − 1.
    pub times: FrameTimes,
    pub size: [u32; 2],
    /// Keep intact frames of an earlier run with the same settings.
    pub resume: bool,
    /// PNG encoding threads.
    pub workers: usize,
}

/// Renders one instant to memory.
pub fn render_image(
    scene: &Scene,
    motion: &Motion,
    renderer: &mut Renderer,
    t: f64,
    size: [u32; 2],
) -> Result<Image, JobError> {
    let figure = sized_figure(scene, motion, size)?;
    Ok(renderer.render(&figure.frame(motion, t), size[0], size[1])?)
}

/// Checks that the scene's camera shows something at `size`, before any adapter is opened.
pub fn check_view(scene: &Scene, motion: &Motion, size: [u32; 2]) -> Result<(), JobError> {
    sized_figure(scene, motion, size).map(|_| ())
}

/// The figure of a scene drawn at `size`, unless its camera would show nothing.
fn sized_figure(scene: &Scene, motion: &Motion, size: [u32; 2]) -> Result<Figure, JobError> {
    let mut sized = scene.clone();
    sized.output.size = size;
    let figure = Figure::new(&sized, motion);
    let first = figure.frame(motion, 0.0);
    let problem = if first.meshes.is_empty() && first.lines.is_empty() && first.labels.is_empty() {
        Some(
            "nothing to draw: the box, the axes and every overlay are turned off in [figure]"
                .into(),
        )
    } else {
        figure.empty_view()
    };
    match problem {
        Some(problem) => Err(JobError::EmptyView(format!("{}: {problem}", scene.origin))),
        None => Ok(figure),
    }
}

/// Renders a PNG sequence with its manifest. `progress(done, total)` is called as frames finish.
pub fn render_sequence(
    scene: &Scene,
    motion: &Motion,
    renderer: &mut Renderer,
    options: &SequenceOptions,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<Manifest, JobError> {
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
    let figure = sized_figure(scene, motion, options.size)?;
    std::fs::create_dir_all(dir).map_err(io_error(dir))?;
    // One run at a time per folder; the lock lives until this function returns.
    let _lock = DirLock::try_acquire(dir)?;
    remove_stale_temporaries(dir);
    let manifest_path = dir.join("manifest.json");
    let mut manifest = Manifest {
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
        complete: false,
        frames: Vec::new(),
    };
    let previous = Manifest::read(&manifest_path);
    let resumable = options.resume
        && previous
            .as_ref()
            .is_some_and(|previous| previous.same_render(&manifest));
    let reused: BTreeMap<String, FrameRecord> = match &previous {
        Some(previous) if resumable => {
            let reused = reusable_frames(dir, previous, &options.times);
            // A resumed run that finds everything in place changes nothing (so an intact run
            // in a read-only folder can be checked).
            let count = options.times.count;
            if previous.complete && reused.len() as u64 == count {
                progress(count, count);
                return Ok(previous.clone());
            }
            reused
        }
        _ => BTreeMap::new(),
    };
    // The folder holds the frames of one run: those of earlier, different runs go (a shorter
    // re-render would otherwise leave frames beyond its end that a later diff trips over).
    remove_other_frames(dir, &reused).map_err(io_error(dir))?;
    // Written before the first frame, so a run killed at once can still be resumed.
    manifest.frames = reused.values().cloned().collect();
    manifest
        .write(&manifest_path)
        .map_err(io_error(&manifest_path))?;
    let mut records: BTreeMap<u64, FrameRecord> = BTreeMap::new();
    let total = options.times.count;
    let mut writer = SequenceWriter::new(dir, options.workers);
    let mut last_flush = Instant::now();
    let mut done = 0u64;
    let mut in_flight: Option<(u64, f64, String, PendingImage)> = None;
    for k in 0..total {
        let t = options.times.time(k);
        let file = frame_file_name(k, total);
        if let Some(record) = reused.get(&file).filter(|r| r.t == t) {
            records.insert(k, record.clone());
            done += 1;
            progress(done, total);
            continue;
        }
        // Submit this frame before reading the previous one back, so the device draws while
        // the CPU reads back, queues and prepares.
        let submitted =
            renderer.submit(&figure.frame(motion, t), options.size[0], options.size[1])?;
        if let Some((pk, pt, pfile, pending)) = in_flight.replace((k, t, file, submitted)) {
            let image = renderer.collect(pending)?;
            writer.push(pk, pt, pfile, image).map_err(io_error(dir))?;
        }
        for (index, record) in writer.finished().map_err(io_error(dir))? {
            records.insert(index, record);
            done += 1;
            progress(done, total);
        }
        // The manifest is refreshed now and then, so an interrupted run can resume.
        if last_flush.elapsed() > Duration::from_secs(2) {
            manifest.frames = records.values().cloned().collect();
            manifest
                .write(&manifest_path)
                .map_err(io_error(&manifest_path))?;
            last_flush = Instant::now();
        }
    }
    if let Some((k, t, file, pending)) = in_flight.take() {
        let image = renderer.collect(pending)?;
        writer.push(k, t, file, image).map_err(io_error(dir))?;
    }
    for (index, record) in writer.finish().map_err(io_error(dir))? {
        records.insert(index, record);
        done += 1;
        progress(done, total);
    }
    manifest.frames = records.into_values().collect();
    manifest.complete = true;
    manifest
        .write(&manifest_path)
        .map_err(io_error(&manifest_path))?;
    Ok(manifest)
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
