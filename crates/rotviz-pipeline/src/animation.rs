//! An animation file, streamed: each frame is encoded as it is read back.

use std::io::{self, Write};

use crate::drawer::Renderer;
use rotviz_core::dynamics::Motion;
use rotviz_core::scene::Scene;
use rotviz_output::animation::animation_writer;
use rotviz_output::{FileManifest, HashingWriter, Playback};
use rotviz_raster::DrawnImage;

use crate::JobError;
use crate::draw::Deadline;
use crate::draw::draw_frames;
use crate::draw::sized_figure;
use crate::plan::AnimationOptions;

/// One animation file to make: the plan's frames, in its format and size, by a deadline.
pub(crate) struct Animation<'a> {
    pub options: &'a AnimationOptions,
    pub format: rotviz_output::Format,
    pub size: [u32; 2],
    pub deadline: Option<Deadline>,
}

/// Renders an animation into `out` (a file being written atomically, or standard output),
/// streaming: each frame is encoded as it is read back. Returns what the sidecar records.
pub(crate) fn render_animation(
    scene: &Scene,
    motion: &Motion,
    renderer: &mut Renderer,
    animation: Animation<'_>,
    out: &mut dyn Write,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<FileManifest, JobError> {
    let Animation {
        options,
        format,
        size,
        deadline,
    } = animation;
    let figure = sized_figure(scene, motion, size)?;
    let first = figure.frame(motion, 0.0);
    let playback = Playback {
        width: size[0],
        height: size[1],
        fps: options.times.fps,
        frame_count: options.times.count,
        hold: options.hold,
        loops: options.loops,
        quality: options.quality,
        transparent: first.background.0[3] < 1.0,
    };
    let mut counted = HashingWriter::new(out);
    let encode_error = |source: io::Error| JobError::Encode {
        format: format.name(),
        source,
    };
    {
        let mut writer =
            animation_writer(format, playback, Box::new(&mut counted)).map_err(encode_error)?;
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
            size,
            0..total,
            deadline,
            &mut each,
        )?;
        rotviz_core::timings::time(rotviz_core::timings::Stage::Animation, || writer.finish())
            .map_err(encode_error)?;
    }
    let (bytes, sha256) = counted.finish();
    Ok(FileManifest {
        adapter: renderer.adapter_description(),
        backend: renderer.backend_name(),
        size,
        fps: options.times.fps,
        frame_count: options.times.count,
        hold: options.hold,
        frame_times: (0..options.times.count)
            .map(|k| options.times.time(k))
            .collect(),
        bytes,
        sha256,
        ..FileManifest::of_scene(scene, format)
    })
}
