//! Output formats, and where a render goes: chosen by the extension of `--out` (matplotlib's
//! habit) or `--format`, and what an animation file's sidecar records.

use std::path::{Path, PathBuf};
use std::str::FromStr;

use rotviz_core::scene::Scene;

use super::find_ffmpeg;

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
        // No extension: a folder. Something else already there (a device such as
        // /dev/full, a file) cannot be one.
        None if out.exists() && !out.is_dir() => Err(format!(
            "--out {} exists and is not a folder: without an extension --out names a folder ({}); name a file with its extension ({}), or use --out - for standard output",
            out.display(),
            if one_image {
                "the still goes to FOLDER/still.png"
            } else {
                "the PNG sequence goes into it"
            },
            if one_image {
                ".png, .svg or .pdf"
            } else {
                ".apng, .gif, .mp4, .webm or .mov"
            }
        )),
        None if one_image => Ok(Destination::File {
            path: out.join("still.png"),
            format: Format::Png,
        }),
        None => Ok(Destination::Sequence(out.to_path_buf())),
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

#[cfg(test)]
mod tests {
    use super::*;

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
