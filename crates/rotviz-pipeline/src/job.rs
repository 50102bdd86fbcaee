//! A render job: a scene's frames through the figure and the renderer into an output: a PNG
//! sequence, a still, a contact sheet or an animation file.

use std::collections::BTreeMap;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use rotviz_core::dynamics::Motion;
use rotviz_core::figure::{Figure, Frame};
use rotviz_core::scene::{FrameTimes, Scene};
use rotviz_output::HashingWriter;
use rotviz_output::animation::animation_writer;
use rotviz_output::sequence::{
    FrameRecord, Manifest, SequenceWriter, encode_png, frame_file_name, frame_index,
    reusable_frames, sha256_hex,
};
use rotviz_output::{AtomicFile, DirLock, LockError, remove_stale_temporaries};
use rotviz_output::{Destination, FileManifest, Format, Playback, sidecar_path};
use rotviz_raster::{DrawnImage, Image, PendingImage, RenderError, Renderer};

#[derive(Debug, thiserror::Error)]
pub enum JobError {
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error("{}: {source}", path.display())]
    Io { path: PathBuf, source: io::Error },
    #[error(transparent)]
    Locked(#[from] LockError),
    #[error("writing the {format}: {source}")]
    Encode {
        format: &'static str,
        source: io::Error,
    },
    /// The camera would show an empty frame.
    #[error("{0}")]
    EmptyView(String),
    #[error(transparent)]
    Vector(#[from] rotviz_vector::VectorError),
    /// A raster output was asked for without opening a renderer (a caller's mistake).
    #[error("this output is drawn by the graphics adapter, and none was opened")]
    NoRenderer,
    /// The deadline passed between two frames; the frames drawn so far are dropped.
    #[error("stopped after {frames} of {total} frames: the time allowed ({seconds:.1} s) ran out")]
    TimedOut {
        frames: u64,
        total: u64,
        seconds: f64,
    },
}

/// When a job must stop: checked between frames, so one frame is the most it overruns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Deadline {
    pub at: Instant,
    /// The time allowed, for the message.
    pub seconds: f64,
}

impl Deadline {
    /// `seconds` from now.
    pub fn after(seconds: f64) -> Self {
        Self {
            at: Instant::now() + Duration::from_secs_f64(seconds.clamp(0.0, 1e9)),
            seconds,
        }
    }

    fn check(deadline: Option<Deadline>, frames: u64, total: u64) -> Result<(), JobError> {
        match deadline {
            Some(d) if Instant::now() >= d.at => Err(JobError::TimedOut {
                frames,
                total,
                seconds: d.seconds,
            }),
            _ => Ok(()),
        }
    }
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
    /// Only this shard's block of frames, beside other shards in the same folder.
    pub shard: Option<rotviz_output::Shard>,
}

/// Renders one instant to memory.
pub fn render_image(
    scene: &Scene,
    motion: &Motion,
    renderer: &mut Renderer,
    t: f64,
    size: [u32; 2],
) -> Result<Image, JobError> {
    use rotviz_core::timings::{Stage, time};
    let figure = sized_figure(scene, motion, size)?;
    let frame = time(Stage::FigureBuild, || figure.frame(motion, t));
    let pending = time(Stage::Submit, || renderer.submit(&frame, size[0], size[1]))?;
    Ok(time(Stage::Readback, || renderer.collect(pending))?)
}

/// What one render makes.
#[derive(Debug, Clone)]
pub enum Product {
    /// One frame at time t.
    Still(f64),
    /// A contact sheet of COLS×ROWS tiles.
    Sheet([u32; 2]),
    /// Every frame: a PNG sequence (resumable) or an animation file, as the destination says.
    Frames {
        resume: bool,
        animation: AnimationOptions,
        /// For a PNG sequence: only this shard's block of frames.
        shard: Option<rotviz_output::Shard>,
    },
}

/// How vector output (SVG, PDF) is written.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct VectorOptions {
    /// Glyph outlines instead of text, for tools that lack the font.
    pub text_as_paths: bool,
}

/// Whether writing to `target` needs a graphics adapter (everything but SVG and PDF does).
pub fn needs_renderer(target: &Destination) -> bool {
    match target {
        Destination::File { format, .. } | Destination::Stdout(format) => !format.is_vector(),
        Destination::Sequence(_) => true,
    }
}

/// Renders `product` at `size` to `target` (a folder, a file written atomically with its
/// sidecar, or standard output) and says what was written. `renderer` may be `None` only where
/// [`needs_renderer`] says so.
#[allow(clippy::too_many_arguments)]
pub fn render_to(
    scene: &Scene,
    motion: &Motion,
    mut renderer: Option<&mut Renderer>,
    product: &Product,
    size: [u32; 2],
    target: &Destination,
    vector: VectorOptions,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<String, JobError> {
    let io_error = |path: &Path| {
        let path = path.to_path_buf();
        move |source| JobError::Io { path, source }
    };
    let picture = |renderer: Option<&mut Renderer>,
                   format: Format|
     -> Result<Option<Vec<u8>>, JobError> {
        if format.is_vector() {
            return match product {
                Product::Frames { .. } => Ok(None),
                _ => render_vector(scene, motion, product, size, format, vector).map(Some),
            };
        }
        let renderer = renderer.ok_or(JobError::NoRenderer)?;
        let image = match product {
            Product::Still(t) => render_image(scene, motion, renderer, *t, size)?,
            Product::Sheet(grid) => render_sheet(scene, motion, renderer, *grid, size, None)?,
            Product::Frames { .. } => return Ok(None),
        };
        let png =
            rotviz_core::timings::time(rotviz_core::timings::Stage::Encode, || encode_png(&image));
        let png = png.map_err(|source| JobError::Encode {
            format: "png",
            source,
        })?;
        Ok(Some(png))
    };
    let animation = |format: Format| match product {
        Product::Frames { animation, .. } => AnimationOptions {
            format,
            ..animation.clone()
        },
        _ => unreachable!("pictures are handled first"),
    };
    match target {
        Destination::Sequence(dir) => {
            let Product::Frames {
                resume,
                animation,
                shard,
            } = product
            else {
                unreachable!("a destination for one image is a file")
            };
            let options = SequenceOptions {
                out_dir: dir.clone(),
                times: animation.times,
                size,
                resume: *resume,
                workers: std::thread::available_parallelism()
                    .map_or(2, |n| n.get())
                    .clamp(1, 8),
                shard: *shard,
            };
            let renderer = renderer.ok_or(JobError::NoRenderer)?;
            let SequenceOutcome { manifest, drawn } =
                render_sequence(scene, motion, renderer, &options, progress)?;
            let count = manifest.frames.len() as u64;
            if let Some(s) = shard {
                let range = s.frames(animation.times.count);
                return Ok(format!(
                    "frames {}–{} of {} (shard {}/{}; drew {drawn}) to {}",
                    range.start,
                    range.end.saturating_sub(1),
                    animation.times.count,
                    s.index,
                    s.count,
                    dir.display()
                ));
            }
            let kept = if *resume {
                format!(
                    " (drew {drawn}, kept {} from the earlier run)",
                    count - drawn
                )
            } else {
                String::new()
            };
            Ok(format!("{count} frames{kept} to {}", dir.display()))
        }
        Destination::File { path, format } => {
            if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
                std::fs::create_dir_all(parent).map_err(io_error(parent))?;
            }
            let mut file = AtomicFile::create(path).map_err(io_error(path))?;
            if let Some(bytes) = picture(renderer.as_deref_mut(), *format)? {
                file.write_all(&bytes).map_err(io_error(path))?;
                file.commit().map_err(io_error(path))?;
            } else {
                let renderer = renderer.ok_or(JobError::NoRenderer)?;
                let options = animation(*format);
                let manifest =
                    render_animation(scene, motion, renderer, &options, &mut file, progress)?;
                file.commit().map_err(io_error(path))?;
                let sidecar = sidecar_path(path);
                let text = serde_json::to_string_pretty(&manifest).map_err(io::Error::other);
                text.and_then(|text| {
                    rotviz_output::write_atomically(&sidecar, |f| f.write_all(text.as_bytes()))
                })
                .map_err(io_error(&sidecar))?;
            }
            Ok(path.display().to_string())
        }
        Destination::Stdout(format) => {
            let stdout = std::io::stdout();
            let mut out = io::BufWriter::new(stdout.lock());
            let stdout_error = |source| JobError::Io {
                path: PathBuf::from("standard output"),
                source,
            };
            if let Some(bytes) = picture(renderer.as_deref_mut(), *format)? {
                out.write_all(&bytes).map_err(stdout_error)?;
            } else {
                let renderer = renderer.ok_or(JobError::NoRenderer)?;
                render_animation(
                    scene,
                    motion,
                    renderer,
                    &animation(*format),
                    &mut out,
                    progress,
                )?;
            }
            out.flush().map_err(stdout_error)?;
            Ok("standard output".into())
        }
    }
}

/// Draws frames `ks` in order and hands each image to `each`. Frame k + 1 is submitted before
/// frame k is read back, so the device draws while the CPU reads back and encodes. Stops with
/// [`JobError::TimedOut`] when `deadline` passes before a frame.
fn draw_frames(
    renderer: &mut Renderer,
    frame_at: &mut dyn FnMut(u64, f64) -> Frame,
    times: &FrameTimes,
    size: [u32; 2],
    ks: impl Iterator<Item = u64>,
    deadline: Option<Deadline>,
    each: &mut dyn FnMut(u64, f64, DrawnImage) -> Result<(), JobError>,
) -> Result<(), JobError> {
    use rotviz_core::timings::{Stage, time};
    // Exact for ranges and vectors, the only callers; it only goes into a message.
    let total = ks.size_hint().0 as u64;
    let mut in_flight: Option<(u64, f64, PendingImage)> = None;
    for (done, k) in ks.enumerate() {
        Deadline::check(deadline, done as u64, total)?;
        let t = times.time(k);
        let frame = time(Stage::FigureBuild, || frame_at(k, t));
        let submitted = time(Stage::Submit, || renderer.submit(&frame, size[0], size[1]))?;
        if let Some((pk, pt, pending)) = in_flight.replace((k, t, submitted)) {
            let image = time(Stage::Readback, || renderer.collect_drawn(pending))?;
            each(pk, pt, image)?;
        }
    }
    if let Some((k, t, pending)) = in_flight.take() {
        let image = time(Stage::Readback, || renderer.collect_drawn(pending))?;
        each(k, t, image)?;
    }
    Ok(())
}

/// Draws frames `ks` as [`draw_frames`] does, and where a software adapter has a second core,
/// on a second device too, opened meanwhile on its own thread: a software adapter draws on one
/// CPU thread per device, so two devices draw two frames at once. Frames are still built here
/// in order (labels remember the frame before), and each device's thread takes the next one
/// built; `each` sees them as they finish, not in order. They are the same bytes whichever
/// device draws them (the same adapter and driver, checked when the second opens). Returns how
/// many the second device drew.
fn draw_frames_on_two_devices(
    renderer: &mut Renderer,
    frame_at: &mut dyn FnMut(u64, f64) -> Frame,
    times: &FrameTimes,
    size: [u32; 2],
    ks: Vec<u64>,
    each: &mut dyn FnMut(u64, f64, DrawnImage) -> Result<(), JobError>,
) -> Result<u64, JobError> {
    use rotviz_core::timings::{Stage, time};
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let another = renderer.another_device();
    // Opening a device takes about as long as drawing a dozen 720p frames, and the run waits
    // for it to open: short runs keep one.
    const FRAMES_FOR_TWO: usize = 30;
    let Some(another) = another.filter(|_| cores >= 2 && ks.len() >= FRAMES_FOR_TWO) else {
        return draw_frames(renderer, frame_at, times, size, ks.into_iter(), None, each)
            .map(|()| 0);
    };
    type Done = (u64, f64, Result<DrawnImage, RenderError>);
    // A short queue: frames are built just ahead of the devices, no further.
    let (jobs, queue) = std::sync::mpsc::sync_channel::<(u64, f64, Frame)>(2);
    let queue = std::sync::Mutex::new(queue);
    let (finished, results) = std::sync::mpsc::channel::<Done>();
    // One device's loop: submit the next frame, then read back the one before. After a
    // failure it goes on taking frames, unseen, so that the builder never waits on it.
    // Returns how many frames it drew.
    let draw = |renderer: &mut Renderer, finished: std::sync::mpsc::Sender<Done>| {
        // Should the drawing panic, the queue is still emptied as it unwinds, so that the
        // builder does not wait for ever; the panic then reaches the caller with the scope's.
        struct Drain<'q, T>(&'q std::sync::Mutex<std::sync::mpsc::Receiver<T>>);
        impl<T> Drop for Drain<'_, T> {
            fn drop(&mut self) {
                if std::thread::panicking() {
                    let queue = self.0.lock().unwrap_or_else(|p| p.into_inner());
                    while queue.recv().is_ok() {}
                }
            }
        }
        let _drain = Drain(&queue);
        let mut drew = 0u64;
        let mut in_flight: Option<(u64, f64, PendingImage)> = None;
        let mut failed = false;
        loop {
            let job = queue.lock().unwrap_or_else(|p| p.into_inner()).recv();
            let Ok((k, t, frame)) = job else { break };
            if failed {
                continue;
            }
            match time(Stage::Submit, || renderer.submit(&frame, size[0], size[1])) {
                Ok(pending) => {
                    if let Some((k, t, pending)) = in_flight.replace((k, t, pending)) {
                        let image = time(Stage::Readback, || renderer.collect_drawn(pending));
                        failed = image.is_err();
                        drew += 1;
                        let _ = finished.send((k, t, image));
                    }
                }
                Err(e) => {
                    failed = true;
                    let _ = finished.send((k, t, Err(e)));
                }
            }
        }
        if let Some((k, t, pending)) = in_flight.take().filter(|_| !failed) {
            let image = time(Stage::Readback, || renderer.collect_drawn(pending));
            drew += 1;
            let _ = finished.send((k, t, image));
        }
        drew
    };
    std::thread::scope(|scope| {
        let draw = &draw;
        let to_first = finished.clone();
        scope.spawn(move || draw(renderer, to_first));
        let second = scope.spawn(move || match time(Stage::AdapterInit, || another.open()) {
            Some(mut second) => draw(&mut second, finished),
            None => 0,
        });
        let mut outcome = Ok(());
        let total = ks.len();
        let mut handed = 0usize;
        let mut hand_on = |(k, t, image): Done, outcome: &mut Result<(), JobError>| {
            handed += 1;
            if outcome.is_ok() {
                *outcome = image
                    .map_err(JobError::from)
                    .and_then(|image| each(k, t, image));
            }
        };
        for k in ks {
            let t = times.time(k);
            let frame = time(Stage::FigureBuild, || frame_at(k, t));
            if jobs.send((k, t, frame)).is_err() {
                break;
            }
            while let Ok(done) = results.try_recv() {
                hand_on(done, &mut outcome);
            }
            if outcome.is_err() {
                break;
            }
        }
        drop(jobs);
        for done in results.iter() {
            hand_on(done, &mut outcome);
        }
        // A device thread that panicked lost its frames: its panic is the run's.
        let second = second
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        outcome?;
        if handed != total {
            return Err(JobError::Render(RenderError::Device(format!(
                "{} of {total} frames came back from the devices",
                handed
            ))));
        }
        Ok(second)
    })
}

/// What an animation is made of.
#[derive(Debug, Clone)]
pub struct AnimationOptions {
    pub times: FrameTimes,
    pub size: [u32; 2],
    pub format: Format,
    /// Seconds the last frame is held before the loop restarts.
    pub hold: f64,
    /// Plays before stopping; `None` loops forever.
    pub loops: Option<u16>,
    /// Video quality 0–100 (MP4, WebM, MOV).
    pub quality: u8,
    /// Stop between frames once this passes.
    pub deadline: Option<Deadline>,
}

/// The hold a motion's animations get by default: a second on the final frame of a sweep (it
/// ends somewhere worth seeing); none for motions that go on.
pub fn default_hold(scene: &Scene) -> f64 {
    use rotviz_core::scene::MotionSpec;
    match scene.motion {
        MotionSpec::EulerSweep { .. } | MotionSpec::EulerTheorem { .. } => 1.0,
        _ => 0.0,
    }
}

/// Renders an animation into `out` (a file being written atomically, or standard output),
/// streaming: each frame is encoded as it is read back. Returns what the sidecar records.
pub fn render_animation(
    scene: &Scene,
    motion: &Motion,
    renderer: &mut Renderer,
    options: &AnimationOptions,
    out: &mut dyn Write,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<FileManifest, JobError> {
    let figure = sized_figure(scene, motion, options.size)?;
    let first = figure.frame(motion, 0.0);
    let playback = Playback {
        width: options.size[0],
        height: options.size[1],
        fps: options.times.fps,
        frame_count: options.times.count,
        hold: options.hold,
        loops: options.loops,
        quality: options.quality,
        transparent: first.background.0[3] < 1.0,
    };
    let mut counted = HashingWriter::new(out);
    let encode_error = |source: io::Error| JobError::Encode {
        format: options.format.name(),
        source,
    };
    {
        let mut writer = animation_writer(options.format, playback, Box::new(&mut counted))
            .map_err(encode_error)?;
        let total = options.times.count;
        let mut done = 0;
        let mut each = |_k: u64, _t: f64, image: DrawnImage| -> Result<(), JobError> {
            rotviz_core::timings::time(rotviz_core::timings::Stage::Animation, || {
                writer.push(image.into_image())
            })
            .map_err(encode_error)?;
            done += 1;
            progress(done, total);
            Ok(())
        };
        let mut sequence = rotviz_core::figure::FrameSequence::new(&figure, motion, options.times);
        draw_frames(
            renderer,
            &mut |k, _| sequence.frame(k),
            &options.times,
            options.size,
            0..total,
            options.deadline,
            &mut each,
        )?;
        rotviz_core::timings::time(rotviz_core::timings::Stage::Animation, || writer.finish())
            .map_err(encode_error)?;
    }
    let (bytes, sha256) = counted.finish();
    Ok(FileManifest {
        adapter: renderer.adapter_description(),
        backend: renderer.backend_name(),
        size: options.size,
        fps: options.times.fps,
        frame_count: options.times.count,
        hold: options.hold,
        frame_times: (0..options.times.count)
            .map(|k| options.times.time(k))
            .collect(),
        bytes,
        sha256,
        ..file_manifest_of(scene, options.format)
    })
}

/// What every file's facts share: rotviz, the format, the scene. The rest is the caller's.
fn file_manifest_of(scene: &Scene, format: Format) -> FileManifest {
    FileManifest {
        rotviz_version: env!("CARGO_PKG_VERSION").into(),
        format: format.name().into(),
        content_type: format.content_type().into(),
        scene: scene.name.clone(),
        scene_origin: scene.origin.clone(),
        scene_sha256: sha256_hex(scene.source.as_bytes()),
        adapter: String::new(),
        backend: String::new(),
        size: [0, 0],
        fps: 0.0,
        frame_count: 0,
        hold: 0.0,
        frame_times: Vec::new(),
        bytes: 0,
        sha256: String::new(),
    }
}

/// A contact sheet: `cols`×`rows` frames evenly spanning the motion (first and last
/// included), each `tile` pixels, row by row, each captioned with its time (and, for motions
/// given by Euler angles, φ θ ψ), with a thin gutter between tiles.
pub fn render_sheet(
    scene: &Scene,
    motion: &Motion,
    renderer: &mut Renderer,
    grid: [u32; 2],
    tile: [u32; 2],
    deadline: Option<Deadline>,
) -> Result<Image, JobError> {
    let [cols, rows] = grid;
    let figure = sized_figure(scene, motion, tile)?;
    let count = cols as u64 * rows as u64;
    let times = FrameTimes::spanning(scene.duration, count, scene.output.fps);
    let gutter = SHEET_GUTTER;
    let width = cols * tile[0] + (cols - 1) * gutter;
    let height = rows * tile[1] + (rows - 1) * gutter;
    let mut sheet = Image {
        width,
        height,
        pixels: [0xd0, 0xd0, 0xd0, 0xff].repeat(width as usize * height as usize),
    };
    let mut each = |k: u64, _t: f64, image: DrawnImage| -> Result<(), JobError> {
        let image = image.into_image();
        let (col, row) = ((k % cols as u64) as u32, (k / cols as u64) as u32);
        let (x0, y0) = (col * (tile[0] + gutter), row * (tile[1] + gutter));
        let row_bytes = tile[0] as usize * 4;
        for y in 0..tile[1] as usize {
            let from = &image.pixels[y * row_bytes..][..row_bytes];
            let at = ((y0 as usize + y) * width as usize + x0 as usize) * 4;
            sheet.pixels[at..at + row_bytes].copy_from_slice(from);
        }
        Ok(())
    };
    let mut frame_at = |_: u64, t: f64| sheet_tile(&figure, motion, t);
    draw_frames(
        renderer,
        &mut frame_at,
        &times,
        tile,
        0..count,
        deadline,
        &mut each,
    )?;
    Ok(sheet)
}

/// A contact sheet's tile at t: its own frame with its caption, drawn like any other.
fn sheet_tile(figure: &Figure, motion: &Motion, t: f64) -> Frame {
    use rotviz_core::figure::Caption;
    let mut frame = figure.frame(motion, t);
    frame.captions.push(Caption {
        text: figure.instant_caption(motion, t),
        position: [14.0, 10.0],
        color: figure.ink(),
        size: 26.0,
    });
    frame
}

/// The time series of a run as a figure of their own (`rotviz plot`), as PNG (drawn by
/// `renderer`), SVG or PDF bytes.
pub fn render_plot(
    scene: &Scene,
    motion: &Motion,
    renderer: Option<&mut Renderer>,
    series: &[rotviz_core::scene::Series],
    size: [u32; 2],
    format: Format,
    options: VectorOptions,
) -> Result<Vec<u8>, JobError> {
    let mut sized = scene.clone();
    sized.output.size = size;
    let frame = Figure::new(&sized, motion).plot_frame(motion, series, scene.duration);
    match format {
        Format::Svg | Format::Pdf => vector_bytes(
            rotviz_vector::frame_svg(&frame, size[0], size[1]),
            format,
            options,
        ),
        _ => {
            let renderer = renderer.ok_or(JobError::NoRenderer)?;
            let image = renderer.render(&frame, size[0], size[1])?;
            rotviz_output::sequence::encode_png(&image).map_err(|source| JobError::Encode {
                format: "PNG",
                source,
            })
        }
    }
}

/// A still or a contact sheet drawn by the vector backend, as SVG or PDF bytes.
pub fn render_vector(
    scene: &Scene,
    motion: &Motion,
    product: &Product,
    size: [u32; 2],
    format: Format,
    options: VectorOptions,
) -> Result<Vec<u8>, JobError> {
    let started = std::time::Instant::now();
    let figure = sized_figure(scene, motion, size)?;
    let svg = match product {
        Product::Still(t) => rotviz_vector::frame_svg(&figure.frame(motion, *t), size[0], size[1]),
        Product::Sheet([cols, rows]) => {
            let count = *cols as u64 * *rows as u64;
            let times = FrameTimes::spanning(scene.duration, count, scene.output.fps);
            let tiles: Vec<Frame> = (0..count)
                .map(|k| sheet_tile(&figure, motion, times.time(k)))
                .collect();
            rotviz_vector::sheet_svg(&tiles, *cols, size, SHEET_GUTTER)
        }
        Product::Frames { .. } => {
            unreachable!("vector output is one figure; destination() refuses a sequence")
        }
    };
    let bytes = vector_bytes(svg, format, options)?;
    rotviz_core::timings::record(rotviz_core::timings::Stage::Vector, started.elapsed());
    Ok(bytes)
}

/// An SVG document as the bytes of `format`: the SVG itself (its text as outlines if asked), or
/// a PDF made from it.
fn vector_bytes(svg: String, format: Format, options: VectorOptions) -> Result<Vec<u8>, JobError> {
    Ok(match format {
        Format::Pdf => rotviz_vector::svg_to_pdf(&svg, options.text_as_paths)?,
        _ if options.text_as_paths => rotviz_vector::svg_text_to_paths(&svg)?.into_bytes(),
        _ => svg.into_bytes(),
    })
}

/// Renders `product` in `format` to memory, with the facts an animation's sidecar records (for
/// a still or a sheet, those of its frames). `renderer` may be `None` for SVG and PDF. For
/// callers that hand the bytes on: the service, bindings.
#[allow(clippy::too_many_arguments)]
pub fn render_bytes(
    scene: &Scene,
    motion: &Motion,
    renderer: Option<&mut Renderer>,
    product: &Product,
    size: [u32; 2],
    format: Format,
    vector: VectorOptions,
    deadline: Option<Deadline>,
) -> Result<(Vec<u8>, FileManifest), JobError> {
    if let Product::Frames { animation, .. } = product {
        let renderer = renderer.ok_or(JobError::NoRenderer)?;
        let options = AnimationOptions {
            format,
            deadline,
            ..animation.clone()
        };
        let mut out = Vec::new();
        let manifest =
            render_animation(scene, motion, renderer, &options, &mut out, &mut |_, _| {})?;
        return Ok((out, manifest));
    }
    let times = match product {
        Product::Sheet([cols, rows]) => FrameTimes::spanning(
            scene.duration,
            *cols as u64 * *rows as u64,
            scene.output.fps,
        ),
        _ => FrameTimes::spanning(scene.duration, 1, scene.output.fps),
    };
    let frame_times = match product {
        Product::Still(t) => vec![*t],
        _ => (0..times.count).map(|k| times.time(k)).collect(),
    };
    let (bytes, adapter, backend) = if format.is_vector() {
        let bytes = render_vector(scene, motion, product, size, format, vector)?;
        (bytes, "none (vector)".to_string(), "none".to_string())
    } else {
        let renderer = renderer.ok_or(JobError::NoRenderer)?;
        let image = match product {
            Product::Sheet(grid) => render_sheet(scene, motion, renderer, *grid, size, deadline)?,
            Product::Still(t) => render_image(scene, motion, renderer, *t, size)?,
            Product::Frames { .. } => unreachable!("handled above"),
        };
        let png = encode_png(&image).map_err(|source| JobError::Encode {
            format: "png",
            source,
        })?;
        (png, renderer.adapter_description(), renderer.backend_name())
    };
    let manifest = FileManifest {
        adapter,
        backend,
        size,
        fps: times.fps,
        frame_count: frame_times.len() as u64,
        frame_times,
        bytes: bytes.len() as u64,
        sha256: sha256_hex(&bytes),
        ..file_manifest_of(scene, format)
    };
    Ok((bytes, manifest))
}

/// Pixels between the tiles of a contact sheet.
pub const SHEET_GUTTER: u32 = 4;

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

/// What a sequence run did: its manifest, and how many frames it drew (the rest were kept from
/// an earlier run by `--resume`).
#[derive(Debug, Clone)]
pub struct SequenceOutcome {
    pub manifest: Manifest,
    pub drawn: u64,
}

/// Renders a PNG sequence with its manifest. `progress(done, total)` is called as frames finish.
pub fn render_sequence(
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
    if dir.exists() && !dir.is_dir() {
        let message = "exists and is not a folder; a PNG sequence is written into a folder";
        return Err(io_error(dir)(io::Error::new(
            io::ErrorKind::AlreadyExists,
            message,
        )));
    }
    let figure = sized_figure(scene, motion, options.size)?;
    std::fs::create_dir_all(dir).map_err(io_error(dir))?;
    // One run at a time per folder (per shard, for shards sharing a folder); the lock lives
    // until this function returns.
    let _lock = match options.shard {
        None => DirLock::try_acquire(dir)?,
        Some(shard) => DirLock::try_acquire_file(dir, &shard.lock_name())?,
    };
    // Shards may run on other machines, whose process ids mean nothing here: their
    // temporaries are left for the run that assembles.
    if options.shard.is_none() {
        remove_stale_temporaries(dir);
    }
    let manifest_path = dir.join(
        options
            .shard
            .map_or_else(|| "manifest.json".to_string(), |s| s.manifest_name()),
    );
    let range = options
        .shard
        .map_or(0..options.times.count, |s| s.frames(options.times.count));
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
        shard: options.shard,
    };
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
    // The folder holds the frames of one run: those of earlier, different runs go (a shorter
    // re-render would otherwise leave frames beyond its end that a later diff trips over).
    // A shard leaves the folder's other frames to their shards.
    if options.shard.is_none() {
        remove_other_frames(dir, &reused).map_err(io_error(dir))?;
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A sequence drawn on two devices is the sequence drawn on one: every frame, whichever
    /// device drew it, byte for byte; and on lavapipe the second device draws some of them.
    #[test]
    fn two_devices_draw_the_frames_one_device_draws() {
        let mut renderer =
            Renderer::new(rotviz_raster::Backend::from_env().unwrap(), None).unwrap();
        let lavapipe = renderer.another_device().is_some();
        let scene = rotviz_core::scene::preset("tennis-racket").unwrap();
        let motion = scene.build_motion().unwrap();
        let figure = rotviz_core::figure::Figure::new(&scene, &motion);
        let times = FrameTimes::spanning(scene.frame_times().duration, 90, 30.0);
        let size = [960, 540];
        let mut draw = |two: bool| {
            let mut sequence = rotviz_core::figure::FrameSequence::new(&figure, &motion, times);
            let mut frames = BTreeMap::new();
            let mut each = |k: u64, _t: f64, image: DrawnImage| {
                assert!(
                    frames.insert(k, image.into_image()).is_none(),
                    "frame {k} twice"
                );
                Ok(())
            };
            let mut frame_at = |k: u64, _t: f64| sequence.frame(k);
            let ks: Vec<u64> = (0..times.count).collect();
            let r = &mut renderer;
            let second = if two {
                draw_frames_on_two_devices(r, &mut frame_at, &times, size, ks, &mut each)
            } else {
                let ks = ks.into_iter();
                draw_frames(r, &mut frame_at, &times, size, ks, None, &mut each).map(|()| 0)
            }
            .unwrap();
            (frames, second)
        };
        let ((one, _), (two, second)) = (draw(false), draw(true));
        assert_eq!(one.len(), 90);
        assert!(one == two);
        assert_eq!(
            second > 0,
            lavapipe,
            "the second device drew {second} frames"
        );
    }
}
