//! One-file outputs, chosen by the extension of `--out` (matplotlib's habit): a still PNG, an
//! animated PNG, a GIF, an MP4 (H.264 by OpenH264, no ffmpeg needed), and WebM or MOV through
//! an `ffmpeg` on PATH. Frames stream in one at a time; no PNG is written on the way.

use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::str::FromStr;

use crate::render::Image;

/// An output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// One frame (`--still T`), or a contact sheet.
    Png,
    Apng,
    Gif,
    Mp4,
    Webm,
    Mov,
    /// One frame or a sheet as vectors: paths and text, hidden lines clipped exactly.
    Svg,
    /// The SVG as a one-page PDF, its font embedded.
    Pdf,
}

/// Every format, in the order they are listed to users.
pub const FORMATS: [Format; 8] = [
    Format::Png,
    Format::Svg,
    Format::Pdf,
    Format::Apng,
    Format::Gif,
    Format::Mp4,
    Format::Webm,
    Format::Mov,
];

impl Format {
    pub fn name(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Apng => "apng",
            Format::Gif => "gif",
            Format::Mp4 => "mp4",
            Format::Webm => "webm",
            Format::Mov => "mov",
            Format::Svg => "svg",
            Format::Pdf => "pdf",
        }
    }

    /// The media type, for services and sidecars.
    pub fn content_type(self) -> &'static str {
        match self {
            Format::Png => "image/png",
            Format::Apng => "image/apng",
            Format::Gif => "image/gif",
            Format::Mp4 => "video/mp4",
            Format::Webm => "video/webm",
            Format::Mov => "video/quicktime",
            Format::Svg => "image/svg+xml",
            Format::Pdf => "application/pdf",
        }
    }

    /// Whether the format holds a sequence of frames (rather than one image).
    pub fn is_animation(self) -> bool {
        !matches!(self, Format::Png | Format::Svg | Format::Pdf)
    }

    /// Whether the format is drawn by the vector backend (no graphics adapter needed).
    pub fn is_vector(self) -> bool {
        matches!(self, Format::Svg | Format::Pdf)
    }

    /// Whether this build and machine can write the format.
    pub fn availability(self) -> Result<(), String> {
        match self {
            Format::Mp4 if !cfg!(feature = "mp4") => Err(
                "this rotviz was built without MP4 support (the `mp4` cargo feature); rebuild with default features, or use .apng or .gif".into(),
            ),
            Format::Pdf if !cfg!(feature = "pdf") => Err(
                "this rotviz was built without PDF support (the `pdf` cargo feature); rebuild with default features, or use .svg".into(),
            ),
            Format::Webm | Format::Mov if find_ffmpeg().is_none() => Err(format!(
                ".{} is written through ffmpeg, which is not on PATH: install it (`apt-get install -y ffmpeg`), or use .mp4, .apng or .gif, which need nothing else",
                self.name()
            )),
            _ => Ok(()),
        }
    }
}

impl FromStr for Format {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let lower = s.to_ascii_lowercase();
        FORMATS
            .into_iter()
            .find(|f| f.name() == lower)
            .ok_or_else(|| format!("unknown format {s:?}; {}", format_list()))
    }
}

/// "formats: png (with --still), apng, gif, mp4, webm, mov, or a folder for a PNG sequence".
pub fn format_list() -> String {
    "formats: .png, .svg or .pdf (one frame with --still, or a sheet with --sheet), .apng, .gif, .mp4, .webm, .mov, or a folder (no extension) for a PNG sequence and manifest".into()
}

/// Where a render goes.
#[derive(Debug, Clone, PartialEq)]
pub enum Destination {
    /// A folder of PNG frames with a manifest.
    Sequence(PathBuf),
    /// One file, written atomically, with a sidecar `FILE.json` for animations.
    File { path: PathBuf, format: Format },
    /// Standard output (`--out -`).
    Stdout(Format),
}

/// Chooses the destination from `--out`, `--format` and whether one frame (`--still`, a
/// sheet) or a sequence is asked for. `default_dir` is used when there is no `--out`.
pub fn destination(
    out: Option<&Path>,
    format: Option<Format>,
    one_image: bool,
    default_dir: PathBuf,
) -> Result<Destination, String> {
    let check = |f: Format| -> Result<Format, String> {
        if one_image && f.is_animation() {
            return Err(format!(
                "--still and --sheet make one image: write it as .png, .svg or .pdf, not .{}",
                f.name()
            ));
        }
        if !one_image && f.is_vector() {
            return Err(format!(
                "a .{} file holds one figure: add --still T (or --sheet CxR)",
                f.name()
            ));
        }
        if !one_image && !f.is_animation() {
            return Err(
                "a .png file holds one frame: add --still T (or --sheet CxR), use .apng for an animated PNG, or give a folder for the PNG sequence".into(),
            );
        }
        f.availability()?;
        Ok(f)
    };
    let Some(out) = out else {
        return match format {
            Some(f) => Err(format!(
                "--format {} needs --out FILE (or --out - for standard output)",
                f.name()
            )),
            None if one_image => Ok(Destination::File {
                path: default_dir.join("still.png"),
                format: Format::Png,
            }),
            None => Ok(Destination::Sequence(default_dir)),
        };
    };
    if out == Path::new("-") {
        let f = match format {
            Some(f) => f,
            None if one_image => Format::Png,
            None => {
                return Err(
                    "--out - writes one file to standard output: say which with --format (apng, gif, mp4, webm, mov), or add --still T for a PNG".into(),
                );
            }
        };
        return Ok(Destination::Stdout(check(f)?));
    }
    let extension = out
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    let by_extension = match extension.as_deref() {
        None => None,
        Some(e) => match e.parse::<Format>() {
            Ok(f) => Some(f),
            // An existing folder keeps its name, dots and all.
            Err(_) if out.is_dir() && format.is_none() => None,
            Err(_) if format.is_none() => {
                return Err(format!(
                    "--out {}: unknown extension .{e}; {}",
                    out.display(),
                    format_list()
                ));
            }
            Err(_) => None,
        },
    };
    match format.or(by_extension) {
        Some(f) => Ok(Destination::File {
            path: out.to_path_buf(),
            format: check(f)?,
        }),
        None if one_image => Ok(Destination::File {
            path: out.join("still.png"),
            format: Format::Png,
        }),
        None => Ok(Destination::Sequence(out.to_path_buf())),
    }
}

/// How an animation plays.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Playback {
    pub width: u32,
    pub height: u32,
    /// Frames per second: each frame shows for 1/fps.
    pub fps: f64,
    pub frame_count: u64,
    /// Extra seconds the last frame stays before the loop restarts.
    pub hold: f64,
    /// Plays before stopping; `None` loops forever (APNG and GIF).
    pub loops: Option<u16>,
    /// Video quality, 0–100 (MP4, WebM, MOV); see [`Playback::quantizer`].
    pub quality: u8,
    /// Whether the figure's background is transparent (kept by APNG, GIF, WebM, MOV).
    pub transparent: bool,
}

/// The default `--quality`: H.264 QP 24, where thin lines and small text stay clean.
pub const DEFAULT_QUALITY: u8 = 65;

impl Playback {
    /// The H.264 quantizer for the quality: 100 → 10 (near lossless), 0 → 51 (coarsest), a
    /// fixed QP for every frame (constant quality; figures need few bits where nothing moves).
    pub fn quantizer(&self) -> u8 {
        (51.0 - 0.41 * self.quality.min(100) as f64).round() as u8
    }
}

/// A writer of one animation: frames in order, then `finish`. Frames are handed over, so a
/// writer that keeps or sends one on (the GIF quantisers, the last frame for the hold) need
/// not copy it.
pub trait AnimationWriter {
    fn push(&mut self, image: Image) -> io::Result<()>;
    fn finish(self: Box<Self>) -> io::Result<()>;
}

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
pub fn delay_fraction(seconds: f64) -> (u16, u16) {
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

/// The sidecar of an animation file: what was made, for CI and caches.
#[derive(Debug, Clone, serde::Serialize)]
pub struct FileManifest {
    pub rotviz_version: String,
    pub format: String,
    pub content_type: String,
    pub scene: String,
    pub scene_origin: String,
    pub scene_sha256: String,
    pub adapter: String,
    pub backend: String,
    pub size: [u32; 2],
    pub fps: f64,
    pub frame_count: u64,
    pub hold: f64,
    /// Each frame's time, seconds.
    pub frame_times: Vec<f64>,
    pub bytes: u64,
    pub sha256: String,
}

/// `FILE.json` beside `FILE`.
pub fn sidecar_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".json");
    path.with_file_name(name)
}

/// Where ffmpeg is, if on PATH.
pub fn find_ffmpeg() -> Option<PathBuf> {
    let name = std::env::var_os("ROTVIZ_FFMPEG").unwrap_or_else(|| "ffmpeg".into());
    let candidate = PathBuf::from(&name);
    if candidate.components().count() > 1 {
        return candidate.is_file().then_some(candidate);
    }
    std::env::split_paths(&std::env::var_os("PATH")?)
        .map(|dir| dir.join(&name))
        .find(|p| p.is_file())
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

    #[test]
    fn destinations_follow_the_extension() {
        let dir = PathBuf::from("out/x");
        let d = |out: &str, format: Option<Format>, one: bool| {
            destination(Some(Path::new(out)), format, one, dir.clone())
        };
        assert_eq!(
            d("a.apng", None, false).unwrap(),
            Destination::File {
                path: "a.apng".into(),
                format: Format::Apng
            }
        );
        assert_eq!(
            d("A.GIF", None, false).unwrap(),
            Destination::File {
                path: "A.GIF".into(),
                format: Format::Gif
            }
        );
        assert_eq!(
            d("frames", None, false).unwrap(),
            Destination::Sequence("frames".into())
        );
        assert!(d("a.xyz", None, false).unwrap_err().contains(".apng"));
        assert_eq!(
            d("a.svg", None, true).unwrap(),
            Destination::File {
                path: "a.svg".into(),
                format: Format::Svg
            }
        );
        assert!(d("a.pdf", None, false).unwrap_err().contains("--still"));
        assert!(d("a.png", None, false).unwrap_err().contains("--still"));
        assert!(d("a.gif", None, true).unwrap_err().contains(".png"));
        assert_eq!(
            d("-", Some(Format::Gif), false).unwrap(),
            Destination::Stdout(Format::Gif)
        );
        assert!(d("-", None, false).unwrap_err().contains("--format"));
        // --format overrides the extension.
        assert_eq!(
            d("clip.bin", Some(Format::Apng), false).unwrap(),
            Destination::File {
                path: "clip.bin".into(),
                format: Format::Apng
            }
        );
        assert_eq!(
            destination(None, None, false, dir.clone()).unwrap(),
            Destination::Sequence(dir.clone())
        );
    }
}
