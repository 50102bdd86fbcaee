//! An animation file, streamed: each frame is encoded as it is read back.

use std::io::{self, Write};

use rotviz_core::dynamics::Motion;
use rotviz_core::scene::{FrameTimes, Scene};
use rotviz_output::animation::animation_writer;
use rotviz_output::sequence::sha256_hex;
use rotviz_output::{FileManifest, Format, HashingWriter, Playback};
use rotviz_raster::{DrawnImage, Renderer};

use crate::JobError;
use crate::draw::{Deadline, draw_frames};
use crate::picture::sized_figure;

/// What an animation is made of.
#[derive(Debug, Clone)]
pub struct AnimationOptions {
    /// Which frames: t_k for k = 0 … count − 1.
    pub times: FrameTimes,
    /// The image size.
    pub size: [u32; 2],
    /// The file's format (`Png` for a folder of frames).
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
pub(crate) fn render_animation(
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
pub(crate) fn file_manifest_of(scene: &Scene, format: Format) -> FileManifest {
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
