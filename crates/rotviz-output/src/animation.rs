//! The animation writers: an animated PNG, a GIF (these two here), an MP4 (H.264 by OpenH264, no
//! ffmpeg needed) and WebM or MOV through an `ffmpeg` on PATH (in `video`). Frames stream in one
//! at a time; no PNG is written on the way.

use std::io::{self, Write};

use super::{AnimationWriter, Format, Playback};
use rotviz_core::image::Image;

/// The animation writer for `format`, writing to `out`.
pub fn animation_writer<'a>(
    format: Format,
    playback: Playback,
    out: Box<dyn Write + 'a>,
) -> io::Result<Box<dyn AnimationWriter + 'a>> {
    match format {
        Format::Apng => Ok(Box::new(ApngWriter::new(out, playback)?)),
        Format::Gif => Ok(Box::new(GifWriter::new(out, playback)?)),
        #[cfg(feature = "mp4")]
        Format::Mp4 => Ok(Box::new(super::video::Mp4Writer::new(out, playback)?)),
        Format::Webm | Format::Mov => Ok(Box::new(super::video::FfmpegWriter::new(
            out, format, playback,
        )?)),
        other => Err(io::Error::other(format!(
            "{} is not an animation format here",
            other.name()
        ))),
    }
}

/// The best fraction `num/den` (both u16) of `seconds`, for APNG frame delays: exact for
/// 1/fps at any integer fps, and within a microsecond otherwise.
pub(crate) fn delay_fraction(seconds: f64) -> (u16, u16) {
    if !(seconds.is_finite() && seconds > 0.0) {
        return (0, 1);
    }
    // Stern–Brocot / continued fractions, keeping both terms within u16.
    let (mut h0, mut h1, mut k0, mut k1) = (0u64, 1u64, 1u64, 0u64);
    let mut x = seconds;
    let mut best = (0u16, 1u16);
    for _ in 0..64 {
        let a = x.floor();
        if a > u16::MAX as f64 {
            break;
        }
        let a = a as u64;
        let (h2, k2) = (a * h1 + h0, a * k1 + k0);
        if h2 > u16::MAX as u64 || k2 > u16::MAX as u64 {
            break;
        }
        best = (h2 as u16, k2 as u16);
        (h0, h1, k0, k1) = (h1, h2, k1, k2);
        let fraction = x - a as f64;
        if fraction < 1e-12 {
            break;
        }
        x = 1.0 / fraction;
    }
    if best.0 == 0 && seconds > 0.0 {
        // Shorter than 1/65535 s: the shortest delay there is.
        best = (1, u16::MAX);
    }
    best
}

/// Animated PNG: lossless, frame delay 1/fps (the last frame 1/fps + hold), loops forever by
/// default.
struct ApngWriter<'a> {
    writer: png::Writer<Box<dyn Write + 'a>>,
    playback: Playback,
    written: u64,
}

fn png_error(e: png::EncodingError) -> io::Error {
    match e {
        png::EncodingError::IoError(e) => e,
        other => io::Error::other(other),
    }
}

impl<'a> ApngWriter<'a> {
    fn new(out: Box<dyn Write + 'a>, playback: Playback) -> io::Result<Self> {
        let frames = u32::try_from(playback.frame_count)
            .map_err(|_| io::Error::other("too many frames for an APNG"))?;
        let mut encoder = png::Encoder::new(out, playback.width, playback.height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::Fast);
        encoder
            .set_animated(frames, playback.loops.map_or(0, u32::from))
            .map_err(png_error)?;
        let (num, den) = delay_fraction(1.0 / playback.fps);
        encoder.set_frame_delay(num, den).map_err(png_error)?;
        let writer = encoder.write_header().map_err(png_error)?;
        Ok(Self {
            writer,
            playback,
            written: 0,
        })
    }
}

impl AnimationWriter for ApngWriter<'_> {
    fn push(&mut self, image: Image) -> io::Result<()> {
        let p = &self.playback;
        let frame = 1.0 / p.fps;
        let last = self.written + 1 == p.frame_count;
        let (num, den) = delay_fraction(if last { frame + p.hold } else { frame });
        self.writer.set_frame_delay(num, den).map_err(png_error)?;
        self.writer
            .write_image_data(&image.pixels)
            .map_err(png_error)?;
        self.written += 1;
        Ok(())
    }

    fn finish(self: Box<Self>) -> io::Result<()> {
        if self.written != self.playback.frame_count {
            return Err(io::Error::other(format!(
                "an APNG of {} frames got {}",
                self.playback.frame_count, self.written
            )));
        }
        self.writer.finish().map_err(png_error)
    }
}

/// GIF: a palette per frame by NeuQuant (the `gif` crate's quantiser), transparency kept as
/// GIF transparency, delays in GIF's hundredths of a second, accumulated so that they do not
/// drift from the frame times. Quantising is most of the work, so frames are quantised on
/// worker threads and written in order.
struct GifWriter<'a> {
    encoder: gif::Encoder<Box<dyn Write + 'a>>,
    playback: Playback,
    /// Frames handed to the workers, and quantised frames waiting for their turn.
    sent: u64,
    written: u64,
    waiting: std::collections::BTreeMap<u64, gif::Frame<'static>>,
    jobs: Option<std::sync::mpsc::SyncSender<(u64, Image)>>,
    done: std::sync::mpsc::Receiver<(u64, gif::Frame<'static>)>,
    workers: Vec<std::thread::JoinHandle<()>>,
    /// Hundredths of a second already given out.
    elapsed_cs: u64,
}

/// NeuQuant's sampling: 20 looks like the usual 10 on these figures (flat colours, thin
/// anti-aliased lines) in half the time.
const GIF_QUANTISER_SPEED: i32 = 20;

fn gif_error(e: gif::EncodingError) -> io::Error {
    match e {
        gif::EncodingError::Io(e) => e,
        other => io::Error::other(other),
    }
}

impl<'a> GifWriter<'a> {
    fn new(out: Box<dyn Write + 'a>, playback: Playback) -> io::Result<Self> {
        let side = |v: u32| {
            u16::try_from(v).map_err(|_| io::Error::other("a GIF is at most 65535 pixels a side"))
        };
        let (w, h) = (side(playback.width)?, side(playback.height)?);
        let mut encoder = gif::Encoder::new(out, w, h, &[]).map_err(gif_error)?;
        let repeat = match playback.loops {
            None => gif::Repeat::Infinite,
            Some(n) => gif::Repeat::Finite(n.saturating_sub(1)),
        };
        encoder.set_repeat(repeat).map_err(gif_error)?;
        let threads = std::thread::available_parallelism().map_or(2, |n| n.get().min(8));
        // A short queue: memory stays flat in the frame count.
        let (jobs, queue) = std::sync::mpsc::sync_channel::<(u64, Image)>(threads);
        let queue = std::sync::Arc::new(std::sync::Mutex::new(queue));
        let (finished, done) = std::sync::mpsc::channel();
        let workers = (0..threads)
            .map(|_| {
                let queue = queue.clone();
                let finished = finished.clone();
                std::thread::spawn(move || {
                    loop {
                        let job = queue.lock().expect("queue lock").recv();
                        let Ok((k, mut image)) = job else { break };
                        let frame = gif::Frame::from_rgba_speed(
                            image.width as u16,
                            image.height as u16,
                            &mut image.pixels,
                            GIF_QUANTISER_SPEED,
                        );
                        if finished.send((k, frame)).is_err() {
                            break;
                        }
                    }
                })
            })
            .collect();
        Ok(Self {
            encoder,
            playback,
            sent: 0,
            written: 0,
            waiting: Default::default(),
            jobs: Some(jobs),
            done,
            workers,
            elapsed_cs: 0,
        })
    }

    /// Writes the quantised frames that are next in order.
    fn write_ready(&mut self) -> io::Result<()> {
        while let Some(mut frame) = self.waiting.remove(&self.written) {
            let p = self.playback;
            self.written += 1;
            let mut end = self.written as f64 / p.fps;
            if self.written == p.frame_count {
                end += p.hold;
            }
            let end_cs = (end * 100.0).round() as u64;
            // At least 2 cs: browsers show shorter delays as 10 cs.
            let delay = end_cs.saturating_sub(self.elapsed_cs).max(2);
            self.elapsed_cs += delay;
            frame.delay = delay.min(u16::MAX as u64) as u16;
            frame.dispose = gif::DisposalMethod::Background;
            self.encoder.write_frame(&frame).map_err(gif_error)?;
        }
        Ok(())
    }

    fn receive(&mut self, wait: bool) -> io::Result<()> {
        let stopped = || io::Error::other("the GIF quantiser threads stopped");
        if wait {
            let (k, frame) = self.done.recv().map_err(|_| stopped())?;
            self.waiting.insert(k, frame);
        }
        while let Ok((k, frame)) = self.done.try_recv() {
            self.waiting.insert(k, frame);
        }
        self.write_ready()
    }
}

impl AnimationWriter for GifWriter<'_> {
    fn push(&mut self, image: Image) -> io::Result<()> {
        self.jobs
            .as_ref()
            .expect("writer is open")
            .send((self.sent, image))
            .map_err(|_| io::Error::other("the GIF quantiser threads stopped"))?;
        self.sent += 1;
        self.receive(false)
    }

    fn finish(mut self: Box<Self>) -> io::Result<()> {
        self.jobs = None;
        while self.written < self.sent {
            self.receive(true)?;
        }
        for worker in self.workers.drain(..) {
            let _ = worker.join();
        }
        let mut out = self.encoder.into_inner().map_err(gif_error)?;
        out.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delays_are_exact_for_integer_rates() {
        assert_eq!(delay_fraction(1.0 / 30.0), (1, 30));
        assert_eq!(delay_fraction(1.0 / 24.0), (1, 24));
        assert_eq!(delay_fraction(1.0 / 30.0 + 1.0), (31, 30));
        let (n, d) = delay_fraction(1.0 / 29.97);
        assert!((n as f64 / d as f64 - 1.0 / 29.97).abs() < 1e-6, "{n}/{d}");
        assert_eq!(delay_fraction(0.0), (0, 1));
    }
}
