//! The animation writers: an animated PNG, a GIF (these two here), an MP4 (H.264 by OpenH264, no
//! ffmpeg needed) and WebM or MOV through an `ffmpeg` on PATH (in `video`). Frames stream in one
//! at a time; no PNG is written on the way.

use std::io::{self, Write};
use std::sync::Arc;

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

/// GIF: a palette per frame from the frame's own colours (`palette`), transparency kept as GIF
/// transparency, delays in GIF's hundredths of a second, accumulated so that they do not drift
/// from the frame times. Frames are indexed and LZW-compressed on worker threads (each frame on
/// its own, so the bytes do not depend on the threads) and written in order.
struct GifWriter<'a> {
    encoder: gif::Encoder<Box<dyn Write + 'a>>,
    playback: Playback,
    /// Frames handed to the workers, and compressed frames waiting for their turn.
    sent: u64,
    written: u64,
    waiting: std::collections::BTreeMap<u64, GifFrame>,
    jobs: Option<std::sync::mpsc::SyncSender<GifJob>>,
    done: std::sync::mpsc::Receiver<(u64, GifFrame)>,
    /// The frame pushed last, which the next frame is drawn over.
    previous: Option<Arc<Image>>,
    workers: Vec<std::thread::JoinHandle<()>>,
    /// Hundredths of a second already given out.
    elapsed_cs: u64,
}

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
        let (jobs, queue) = std::sync::mpsc::sync_channel::<GifJob>(threads);
        let queue = Arc::new(std::sync::Mutex::new(queue));
        let (finished, done) = std::sync::mpsc::channel();
        let workers = (0..threads)
            .map(|_| {
                let queue = queue.clone();
                let finished = finished.clone();
                std::thread::spawn(move || {
                    loop {
                        let job = queue.lock().expect("queue lock").recv();
                        let Ok((k, image, previous)) = job else { break };
                        let frame = gif_frame(&image, previous.as_deref());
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
            previous: None,
            workers,
            elapsed_cs: 0,
        })
    }

    /// Writes the compressed frames that are next in order. A frame waits for the one after it
    /// (or the end), which says whether it is to be kept under the next: a frame drawn over
    /// a transparent one would show it through its own transparent pixels.
    fn write_ready(&mut self, finishing: bool) -> io::Result<()> {
        while self.waiting.contains_key(&self.written) {
            let keep = match self.waiting.get(&(self.written + 1)) {
                Some(next) => next.over_previous,
                None if finishing => false,
                None => break,
            };
            let mut frame = self.waiting.remove(&self.written).expect("present").frame;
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
            frame.dispose = if keep {
                gif::DisposalMethod::Keep
            } else {
                gif::DisposalMethod::Background
            };
            self.encoder
                .write_lzw_pre_encoded_frame(&frame)
                .map_err(gif_error)?;
        }
        Ok(())
    }

    fn receive(&mut self, wait: bool) -> io::Result<()> {
        let stopped = || io::Error::other("the GIF encoder threads stopped");
        if wait {
            let (k, frame) = self.done.recv().map_err(|_| stopped())?;
            self.waiting.insert(k, frame);
        }
        while let Ok((k, frame)) = self.done.try_recv() {
            self.waiting.insert(k, frame);
        }
        self.write_ready(false)
    }
}

/// A frame for the workers: its number, its pixels and the frame before it.
type GifJob = (u64, Arc<Image>, Option<Arc<Image>>);

/// A compressed frame, and whether it is drawn over the frame before (which must then be kept).
struct GifFrame {
    frame: gif::Frame<'static>,
    over_previous: bool,
}

/// One frame, indexed and LZW-compressed. Where it and the frame before are both opaque, only
/// the rectangle that changed, its unchanged pixels transparent, drawn over the frame before:
/// a turning body leaves most of a figure as it was, and what is not encoded costs no time.
fn gif_frame(image: &Image, previous: Option<&Image>) -> GifFrame {
    let opaque = |i: &Image| i.pixels.chunks_exact(4).all(|p| p[3] == 255);
    let previous = previous.filter(|p| opaque(image) && opaque(p));
    let mut frame = match previous {
        None => {
            let indexed = super::palette::index_frame(&image.pixels);
            gif::Frame::from_palette_pixels(
                image.width as u16,
                image.height as u16,
                indexed.indices,
                indexed.palette,
                indexed.transparent,
            )
        }
        Some(previous) => {
            let (left, top, width, height) = changed_rect(image, previous);
            let mut crop = Vec::with_capacity(width * height * 4);
            for y in top..top + height {
                let start = (y * image.width as usize + left) * 4;
                let span = start..start + width * 4;
                let (now, before) = (&image.pixels[span.clone()], &previous.pixels[span]);
                for (now, before) in now.chunks_exact(4).zip(before.chunks_exact(4)) {
                    crop.extend_from_slice(if now == before { &[0; 4] } else { now });
                }
            }
            let indexed = super::palette::index_frame(&crop);
            let mut frame = gif::Frame::from_palette_pixels(
                width as u16,
                height as u16,
                indexed.indices,
                indexed.palette,
                indexed.transparent,
            );
            (frame.left, frame.top) = (left as u16, top as u16);
            frame
        }
    };
    frame.make_lzw_pre_encoded();
    GifFrame {
        frame,
        over_previous: previous.is_some(),
    }
}

/// The smallest rectangle (left, top, width, height) holding every pixel in which `image`
/// differs from `previous` (same size); one pixel where they are equal.
fn changed_rect(image: &Image, previous: &Image) -> (usize, usize, usize, usize) {
    let stride = image.width as usize * 4;
    let rows = || {
        image
            .pixels
            .chunks_exact(stride)
            .zip(previous.pixels.chunks_exact(stride))
    };
    let Some(top) = rows().position(|(a, b)| a != b) else {
        return (0, 0, 1, 1);
    };
    let bottom = image.height as usize
        - 1
        - rows()
            .rev()
            .position(|(a, b)| a != b)
            .expect("a row differs");
    let (mut left, mut right) = (usize::MAX, 0);
    for (a, b) in rows().skip(top).take(bottom + 1 - top) {
        let pixels = || a.chunks_exact(4).zip(b.chunks_exact(4));
        if let Some(x) = pixels().position(|(p, q)| p != q) {
            left = left.min(x);
            right = right.max(
                image.width as usize
                    - 1
                    - pixels().rev().position(|(p, q)| p != q).expect("differs"),
            );
        }
    }
    (left, top, right + 1 - left, bottom + 1 - top)
}

impl AnimationWriter for GifWriter<'_> {
    fn push(&mut self, image: Image) -> io::Result<()> {
        let image = Arc::new(image);
        let previous = self.previous.replace(image.clone());
        self.jobs
            .as_ref()
            .expect("writer is open")
            .send((self.sent, image, previous))
            .map_err(|_| io::Error::other("the GIF encoder threads stopped"))?;
        self.sent += 1;
        self.receive(false)
    }

    fn finish(mut self: Box<Self>) -> io::Result<()> {
        self.jobs = None;
        while self.waiting.len() < (self.sent - self.written) as usize {
            self.receive(true)?;
        }
        self.write_ready(true)?;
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
