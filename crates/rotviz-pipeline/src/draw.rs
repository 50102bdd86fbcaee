//! The render loop: frames built in order, drawn by the device, read back and handed on, with
//! the next frame submitted before the last is read back; on a software adapter with cores to
//! spare, on two devices at once.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use crate::drawer::{PendingImage, Renderer};
use rotviz_core::dynamics::Motion;
use rotviz_core::figure::{Figure, Frame};
use rotviz_core::scene::{FrameTimes, Scene};
use rotviz_raster::{DrawnImage, RenderError};

use crate::JobError;

/// When a job must stop: checked between frames, so one frame is the most it overruns.
#[derive(Debug, Clone, Copy)]
pub struct Deadline {
    /// The instant.
    pub at: Instant,
    /// The time allowed, for the message.
    pub seconds: f64,
    /// Set by whoever runs the job to stop it early (a service cut off at shutdown).
    pub stop: Option<&'static AtomicBool>,
}

impl Deadline {
    /// `seconds` from now.
    pub fn after(seconds: f64) -> Self {
        Self {
            at: Instant::now() + Duration::from_secs_f64(seconds.clamp(0.0, 1e9)),
            seconds,
            stop: None,
        }
    }

    /// The same time allowed (and stop flag), counted from now: one limit for many jobs.
    pub fn restarted(self) -> Self {
        Self {
            stop: self.stop,
            ..Self::after(self.seconds)
        }
    }

    /// The same deadline, and also stop as soon as `flag` is set
    /// ([`JobError::Stopped`]).
    pub fn or_when(self, flag: &'static AtomicBool) -> Self {
        Self {
            stop: Some(flag),
            ..self
        }
    }

    /// `Err` when the job must stop before its next frame.
    pub fn check(deadline: Option<Deadline>, frames: u64, total: u64) -> Result<(), JobError> {
        let Some(d) = deadline else { return Ok(()) };
        if d.stop.is_some_and(|flag| flag.load(Ordering::Relaxed)) {
            return Err(JobError::Stopped { frames, total });
        }
        if Instant::now() >= d.at {
            return Err(JobError::TimedOut {
                frames,
                total,
                seconds: d.seconds,
            });
        }
        Ok(())
    }
}

/// Draws frames `ks` in order and hands each image to `each`. Frame k + 1 is submitted before
/// frame k is read back, so the device draws while the CPU reads back and encodes. Stops with
/// [`JobError::TimedOut`] when `deadline` passes before a frame.
pub(crate) fn draw_frames(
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
pub(crate) fn draw_frames_on_two_devices(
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

/// The figure of a scene drawn at `size`, unless its camera would show nothing.
pub(crate) fn sized_figure(
    scene: &Scene,
    motion: &Motion,
    size: [u32; 2],
) -> Result<Figure, JobError> {
    let figure = Figure::sized(scene, motion, size);
    let first = figure.frame(motion, 0.0);
    let (problem, keys): (String, &[&str]) =
        if first.meshes.is_empty() && first.lines.is_empty() && first.labels.is_empty() {
            (
                "nothing to draw: the box, the axes and every overlay are turned off in [figure]"
                    .into(),
                &[],
            )
        } else {
            match figure.empty_view() {
                Some(found) => found,
                None => return Ok(figure),
            }
        };
    // At the line of the key most likely to blame, where the scene sets one of them.
    let at = match scene.locate_figure_key(keys) {
        Some((key, place)) => format!("{place}: `figure.{key}`: "),
        None => format!("{}: ", scene.origin),
    };
    Err(JobError::EmptyView(format!("{at}{problem}")))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    /// A sequence drawn on two devices is the sequence drawn on one: every frame, whichever
    /// device drew it, byte for byte; and on lavapipe the second device draws some of them.
    #[test]
    fn two_devices_draw_the_frames_one_device_draws() {
        let mut renderer = Renderer::new(crate::Backend::from_env().unwrap(), None).unwrap();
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
