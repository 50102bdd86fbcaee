//! Output formats, and what an animation file's sidecar records.

use std::path::{Path, PathBuf};
use std::str::FromStr;

use rotviz_core::scene::Scene;

use super::find_ffmpeg;

/// An output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// One frame, or a contact sheet.
    Png,
    /// An animated PNG.
    Apng,
    /// A GIF: 256 colours a frame, from the frame's own.
    Gif,
    /// H.264 in MP4, encoded in-process (OpenH264).
    Mp4,
    /// VP9 in WebM, through ffmpeg.
    Webm,
    /// H.264 or ProRes 4444 in QuickTime, through ffmpeg.
    Mov,
    /// One frame or a sheet as vectors: paths and text, hidden lines clipped exactly.
    Svg,
    /// The SVG as a one-page PDF, its font embedded.
    Pdf,
    /// An animation for LaTeX's `animate` package (or Beamer steps): a `.tex` snippet, a
    /// multipage PDF of vector frames beside it, and its timeline.
    Tex,
}

/// Every format, in the order they are listed to users.
pub const FORMATS: [Format; 9] = [
    Format::Png,
    Format::Svg,
    Format::Pdf,
    Format::Tex,
    Format::Apng,
    Format::Gif,
    Format::Mp4,
    Format::Webm,
    Format::Mov,
];

impl Format {
    /// The format's name and extension: `png`, `mp4`, …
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
            Format::Tex => "tex",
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
            Format::Tex => "application/x-tex",
        }
    }

    /// Whether the format holds a sequence of frames (rather than one image).
    pub fn is_animation(self) -> bool {
        !matches!(self, Format::Png | Format::Svg | Format::Pdf)
    }

    /// Whether the format is drawn by the vector backend (no graphics adapter needed).
    pub fn is_vector(self) -> bool {
        matches!(self, Format::Svg | Format::Pdf | Format::Tex)
    }

    /// Whether this build and machine can write the format.
    pub fn availability(self) -> Result<(), String> {
        match self {
            Format::Mp4 if !cfg!(feature = "mp4") => Err(
                "this rotviz was built without MP4 support (the `mp4` cargo feature); rebuild with default features, or use .apng or .gif".into(),
            ),
            Format::Pdf | Format::Tex if !cfg!(feature = "pdf") => Err(
                "this rotviz was built without PDF support (the `pdf` cargo feature); rebuild with default features, or use .svg".into(),
            ),
            Format::Webm | Format::Mov => find_ffmpeg().map(|_| ()).map_err(|why| {
                format!(
                    ".{} is written through ffmpeg, and {why}; or use .mp4, .apng or .gif, which need nothing else",
                    self.name()
                )
            }),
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

/// The formats, as a message lists them.
pub fn format_list() -> String {
    "formats: .png, .svg or .pdf (one frame, or a contact sheet), .apng, .gif, .mp4, .webm, .mov, .tex (an animation for LaTeX's animate package, or Beamer steps), or a folder (no extension) for a PNG sequence and manifest".into()
}

/// The sidecar of an animation file: what was made, for CI and caches.
#[derive(Debug, Clone, serde::Serialize)]
pub struct FileManifest {
    /// The rotviz that wrote the file.
    pub rotviz_version: String,
    /// The format's name (`mp4`).
    pub format: String,
    /// The media type (`video/mp4`).
    pub content_type: String,
    /// The scene's name.
    pub scene: String,
    /// Where the scene came from: a path or `preset:NAME`.
    pub scene_origin: String,
    /// The SHA-256 of the scene's text.
    pub scene_sha256: String,
    /// The adapter that drew it, in words (empty for vector output).
    pub adapter: String,
    /// The graphics API: `vulkan` or `gl` (empty for vector output).
    pub backend: String,
    /// Width and height, pixels.
    pub size: [u32; 2],
    /// Frames per second.
    pub fps: f64,
    /// Frames in the file.
    pub frame_count: u64,
    /// Seconds the last frame is held before the loop restarts.
    pub hold: f64,
    /// Each frame's time, seconds.
    pub frame_times: Vec<f64>,
    /// The file's length in bytes.
    pub bytes: u64,
    /// The file's SHA-256, in hex.
    pub sha256: String,
}

impl FileManifest {
    /// What every file's facts share: rotviz, the format, the scene. The rest is the caller's.
    pub fn of_scene(scene: &Scene, format: Format) -> FileManifest {
        FileManifest {
            rotviz_version: env!("CARGO_PKG_VERSION").into(),
            format: format.name().into(),
            content_type: format.content_type().into(),
            scene: scene.name.clone(),
            scene_origin: scene.origin.clone(),
            scene_sha256: crate::sequence::sha256_hex(scene.source.as_bytes()),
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
}

/// `FILE.json` beside `FILE`.
pub fn sidecar_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".json");
    path.with_file_name(name)
}
