//! What every animation writer shares: how the animation plays, the writer's interface, and
//! where ffmpeg is (for the formats written through it).

use std::io;
use std::path::PathBuf;

use rotviz_core::image::Image;

/// How an animation plays.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Playback {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// Frames per second: each frame shows for 1/fps.
    pub fps: f64,
    /// Frames the animation will be given.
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
/// writer that keeps or sends one on (the GIF encoder's threads, the frame before for the next GIF frame) need
/// not copy it.
pub trait AnimationWriter {
    /// Encodes the next frame.
    fn push(&mut self, image: Image) -> io::Result<()>;
    /// Writes what is left (the trailer, the held last frame) and closes the stream.
    fn finish(self: Box<Self>) -> io::Result<()>;
}

/// Where ffmpeg is: the program `ROTVIZ_FFMPEG` names (a path, or a name looked up on PATH),
/// else `ffmpeg` on PATH; if nowhere, why, in a sentence that says what to do.
pub fn find_ffmpeg() -> Result<PathBuf, String> {
    let named = std::env::var_os("ROTVIZ_FFMPEG");
    let name = named.clone().unwrap_or_else(|| "ffmpeg".into());
    let candidate = PathBuf::from(&name);
    let found = if candidate.components().count() > 1 {
        candidate.is_file().then_some(candidate)
    } else {
        std::env::var_os("PATH").and_then(|path| {
            std::env::split_paths(&path)
                .map(|dir| dir.join(&name))
                .find(|p| p.is_file())
        })
    };
    found.ok_or_else(|| match named {
        Some(named) => format!(
            "ROTVIZ_FFMPEG names {:?}, which is not a program here: point it at ffmpeg, or unset it to use ffmpeg from PATH",
            named.to_string_lossy()
        ),
        None => "ffmpeg is not on PATH: install it (`apt-get install -y ffmpeg`)".to_string(),
    })
}
