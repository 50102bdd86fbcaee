//! Video: MP4 (H.264 by OpenH264, muxed fast-start by muxide, no ffmpeg needed), and WebM or
//! MOV by piping raw frames to an `ffmpeg` on PATH (as matplotlib's FFMpegWriter does).

use std::io::{self, Read, Write};
use std::process::{Child, Command, Stdio};

use super::{AnimationWriter, Format, Playback, find_ffmpeg};
use rotviz_core::image::Image;

/// RGBA over white (video has no alpha), as RGB, padded to even sides by repeating the last
/// column and row (4:2:0 chroma needs even sides).
#[cfg(feature = "mp4")]
fn rgb_even(image: &Image, width: usize, height: usize) -> Vec<u8> {
    let (w, h) = (image.width as usize, image.height as usize);
    let mut out = Vec::with_capacity(width * height * 3);
    for y in 0..height {
        let row = &image.pixels[y.min(h - 1) * w * 4..][..w * 4];
        for x in 0..width {
            let p = &row[x.min(w - 1) * 4..][..4];
            let a = p[3] as u32;
            for c in &p[..3] {
                out.push(((*c as u32 * a + 255 * (255 - a) + 127) / 255) as u8);
            }
        }
    }
    out
}

/// H.264 (Constrained Baseline, yuv420p, BT.601 limited range as OpenH264 converts) in an MP4
/// with the moov box first, so browsers, PowerPoint and Keynote play it as it loads. One
/// encoder thread and no frame skipping: the same frames give the same bytes.
#[cfg(feature = "mp4")]
pub(crate) struct Mp4Writer<'a> {
    encoder: openh264::encoder::Encoder,
    muxer: muxide::api::Muxer<Box<dyn Write + 'a>>,
    playback: Playback,
    size: (usize, usize),
    written: u64,
    /// The frame last converted, kept for the next (no allocation a frame) and encoded again
    /// for the hold.
    yuv: openh264::formats::YUVBuffer,
}

#[cfg(feature = "mp4")]
impl<'a> Mp4Writer<'a> {
    pub(crate) fn new(out: Box<dyn Write + 'a>, playback: Playback) -> io::Result<Self> {
        use openh264::encoder::{
            EncoderConfig, FrameRate, IntraFramePeriod, QpRange, RateControlMode, VuiConfig,
        };
        let even = |v: u32| (v as usize).div_ceil(2) * 2;
        let size = (even(playback.width), even(playback.height));
        if size.0 > 4096 || size.1 > 4096 {
            return Err(io::Error::other(format!(
                "{}×{} is beyond H.264's baseline levels (4096 pixels a side); use a smaller size, .apng, or .webm",
                playback.width, playback.height
            )));
        }
        let keyframes = (2.0 * playback.fps).round().clamp(1.0, 600.0) as u32;
        let config = EncoderConfig::new()
            .max_frame_rate(FrameRate::from_hz(playback.fps as f32))
            .rate_control_mode(RateControlMode::Off)
            .qp(QpRange::new(playback.quantizer(), playback.quantizer()))
            .skip_frames(false)
            .num_threads(1)
            .intra_frame_period(IntraFramePeriod::from_num_frames(keyframes))
            .vui(VuiConfig::bt601());
        let encoder = openh264::encoder::Encoder::with_api_config(
            openh264::OpenH264API::from_source(),
            config,
        )
        .map_err(|e| io::Error::other(format!("cannot start the H.264 encoder: {e}")))?;
        let muxer = muxide::api::MuxerBuilder::new(out)
            .video(
                muxide::api::VideoCodec::H264,
                size.0 as u32,
                size.1 as u32,
                playback.fps,
            )
            .with_fast_start(true)
            .build()
            .map_err(|e| io::Error::other(format!("cannot start the MP4 muxer: {e}")))?;
        Ok(Self {
            encoder,
            muxer,
            playback,
            size,
            written: 0,
            yuv: openh264::formats::YUVBuffer::new(size.0, size.1),
        })
    }

    /// Encodes the frame held in `yuv`.
    fn encode(&mut self) -> io::Result<()> {
        use openh264::encoder::FrameType;
        let stream = self
            .encoder
            .encode(&self.yuv)
            .map_err(|e| io::Error::other(format!("H.264 encoding failed: {e}")))?;
        let keyframe = matches!(stream.frame_type(), FrameType::IDR | FrameType::I);
        let data = stream.to_vec();
        let pts = self.written as f64 / self.playback.fps;
        self.muxer
            .write_video(pts, &data, keyframe)
            .map_err(|e| io::Error::other(format!("MP4 muxing failed: {e}")))?;
        self.written += 1;
        Ok(())
    }
}

#[cfg(feature = "mp4")]
impl AnimationWriter for Mp4Writer<'_> {
    fn push(&mut self, image: Image) -> io::Result<()> {
        use openh264::formats::{RgbSliceU8, RgbaSliceU8};
        let even = (image.width as usize, image.height as usize) == self.size;
        if even && image.pixels.chunks_exact(4).all(|p| p[3] == 255) {
            // An opaque frame of even sides goes to the converter as it is (no copy).
            self.yuv
                .read_rgba8(RgbaSliceU8::new(&image.pixels, self.size));
        } else {
            let rgb = rgb_even(&image, self.size.0, self.size.1);
            self.yuv.read_rgb8(RgbSliceU8::new(&rgb, self.size));
        }
        self.encode()
    }

    fn finish(mut self: Box<Self>) -> io::Result<()> {
        // The hold: the last frame again for `hold` seconds (cheap: nothing changes).
        let extra = (self.playback.hold * self.playback.fps).round() as u64;
        if self.written > 0 {
            for _ in 0..extra {
                self.encode()?;
            }
        }
        let mut muxer = self.muxer;
        muxer
            .finish_in_place()
            .map_err(|e| io::Error::other(format!("MP4 muxing failed: {e}")))?;
        muxer.into_writer().flush()
    }
}

/// WebM (VP9, alpha kept on transparent backgrounds) or MOV (H.264, or ProRes 4444 with alpha)
/// by ffmpeg: raw RGBA frames on its standard input, the file on its standard output.
pub(crate) struct FfmpegWriter<'a> {
    child: Child,
    out: Box<dyn Write + 'a>,
    /// ffmpeg's output as it comes, read on a thread (so that neither side blocks on a full
    /// pipe) and written to `out` between frames: memory stays flat.
    chunks: std::sync::mpsc::Receiver<io::Result<Vec<u8>>>,
    playback: Playback,
    last: Option<Vec<u8>>,
    /// ffmpeg has been waited for (by `finish`).
    reaped: bool,
}

/// A render stopped part-way (an error, a deadline, a service shutting down) drops its writer
/// unfinished: ffmpeg is killed and reaped, not left running on its own.
impl Drop for FfmpegWriter<'_> {
    fn drop(&mut self) {
        if !self.reaped {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

/// ffmpeg's arguments: raw RGBA frames on standard input, bit-exact (no metadata, no
/// timestamps of the day), the format's codec at the playback's quality, the container on
/// standard output.
fn ffmpeg_args(format: Format, playback: Playback) -> Vec<String> {
    let size = format!("{}x{}", playback.width, playback.height);
    let rate = format!("{}", playback.fps);
    let qp = playback.quantizer();
    // VP9's CRF scale runs to 63: about QP + 8 looks alike.
    let crf = if format == Format::Webm { qp + 8 } else { qp }.to_string();
    let mut args: Vec<String> = [
        "-hide_banner",
        "-loglevel",
        "error",
        "-f",
        "rawvideo",
        "-pix_fmt",
        "rgba",
        "-s",
        &size,
        "-r",
        &rate,
        "-i",
        "-",
        "-an",
        "-map_metadata",
        "-1",
        "-fflags",
        "+bitexact",
        "-flags:v",
        "+bitexact",
    ]
    .map(String::from)
    .to_vec();
    let codec: &[&str] = match (format, playback.transparent) {
        (Format::Webm, true) => &[
            "-c:v",
            "libvpx-vp9",
            "-pix_fmt",
            "yuva420p",
            "-b:v",
            "0",
            "-crf",
        ],
        (Format::Webm, false) => &[
            "-c:v",
            "libvpx-vp9",
            "-pix_fmt",
            "yuv420p",
            "-b:v",
            "0",
            "-crf",
        ],
        (_, true) => &[
            "-c:v",
            "prores_ks",
            "-profile:v",
            "4444",
            "-pix_fmt",
            "yuva444p10le",
            // ProRes has no quality scale of this kind; its quantizer floor instead.
            "-qscale:v",
        ],
        // Even sides for 4:2:0.
        (_, false) => &[
            "-c:v",
            "libx264",
            "-pix_fmt",
            "yuv420p",
            "-vf",
            "pad=ceil(iw/2)*2:ceil(ih/2)*2",
            "-crf",
        ],
    };
    args.extend(codec.iter().map(|s| s.to_string()));
    args.push(crf);
    let container = if format == Format::Webm {
        "webm"
    } else {
        "mov"
    };
    // MOV's index goes at the end unless the output can seek; ffmpeg writes to a pipe
    // here, so fragment it (every player rotviz's users name reads fragmented MOV/MP4).
    if format == Format::Mov {
        args.extend(["-movflags", "frag_keyframe+empty_moov"].map(String::from));
    }
    args.extend(["-f", container, "-"].map(String::from));
    args
}

impl<'a> FfmpegWriter<'a> {
    pub(crate) fn new(
        out: Box<dyn Write + 'a>,
        format: Format,
        playback: Playback,
    ) -> io::Result<Self> {
        let ffmpeg = find_ffmpeg()
            .map_err(|why| io::Error::other(format!("{why}; or write .mp4, .apng or .gif")))?;
        let args = ffmpeg_args(format, playback);
        let mut child = Command::new(&ffmpeg)
            .args(&args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| io::Error::other(format!("cannot run {}: {e}", ffmpeg.display())))?;
        // Read ffmpeg's output as it comes, so that neither side blocks on a full pipe.
        let mut stdout = child.stdout.take().expect("piped stdout");
        let (send, chunks) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let mut buffer = vec![0; 1 << 16];
            loop {
                let chunk = match stdout.read(&mut buffer) {
                    Ok(0) => break,
                    Ok(n) => Ok(buffer[..n].to_vec()),
                    Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                    Err(e) => Err(e),
                };
                let failed = chunk.is_err();
                if send.send(chunk).is_err() || failed {
                    break;
                }
            }
        });
        Ok(Self {
            child,
            out,
            chunks,
            playback,
            last: None,
            reaped: false,
        })
    }

    /// Writes what ffmpeg has produced so far, or (with `all`) everything until it is done.
    fn pass_on(&mut self, all: bool) -> io::Result<()> {
        loop {
            let chunk = if all {
                match self.chunks.recv() {
                    Ok(chunk) => chunk,
                    Err(_) => return Ok(()),
                }
            } else {
                match self.chunks.try_recv() {
                    Ok(chunk) => chunk,
                    Err(_) => return Ok(()),
                }
            };
            self.out.write_all(&chunk?)?;
        }
    }

    fn write_raw(&mut self, pixels: &[u8]) -> io::Result<()> {
        let stdin = self.child.stdin.as_mut().expect("piped stdin");
        stdin.write_all(pixels).map_err(|e| {
            io::Error::other(format!(
                "ffmpeg stopped taking frames ({e}); see its message"
            ))
        })
    }
}

impl AnimationWriter for FfmpegWriter<'_> {
    fn push(&mut self, image: Image) -> io::Result<()> {
        self.write_raw(&image.pixels)?;
        self.last = Some(image.pixels);
        self.pass_on(false)
    }

    fn finish(mut self: Box<Self>) -> io::Result<()> {
        let extra = (self.playback.hold * self.playback.fps).round() as u64;
        if let Some(last) = self.last.take() {
            for _ in 0..extra {
                self.write_raw(&last)?;
            }
        }
        drop(self.child.stdin.take());
        self.pass_on(true)?;
        let mut stderr = String::new();
        if let Some(mut e) = self.child.stderr.take() {
            let _ = e.read_to_string(&mut stderr);
        }
        let status = self.child.wait()?;
        self.reaped = true;
        if !status.success() {
            return Err(io::Error::other(format!(
                "ffmpeg failed ({status}): {}",
                stderr.lines().next().unwrap_or("no message")
            )));
        }
        self.out.flush()
    }
}
