//! Where a render goes, and the one way there: every product, drawn by whichever backend its
//! format needs, into a folder, a file, standard output or memory.

use std::io::{self, Write};
use std::path::{Path, PathBuf};

use crate::drawer::Renderer;
use rotviz_core::dynamics::Motion;
use rotviz_core::scene::Scene;
use rotviz_output::{AtomicFile, FileManifest, Format, Shard, format_list, sidecar_path};

use crate::JobError;
use crate::animation::{Animation, render_animation};
use crate::draw::Deadline;
use crate::knob::{Knob, Refusal, RequestError, shown};
use crate::picture::picture_bytes;
use crate::plan::{Plan, Product};
use crate::sequence::{SequenceOptions, SequenceOutcome, render_sequence};

/// Where a render goes.
#[derive(Debug, Clone, PartialEq)]
pub enum Sink {
    /// A folder of PNG frames (`frame_00000.png`, …) and `manifest.json`: a plan of every
    /// frame with no format.
    Folder {
        /// The folder (made if missing).
        dir: PathBuf,
        /// Keep the intact frames of an earlier run with the same settings.
        resume: bool,
        /// Only this shard's block of frames, beside other shards in the same folder.
        shard: Option<Shard>,
    },
    /// One file, written atomically; an animation gets a `FILE.json` sidecar of its facts.
    File(PathBuf),
    /// Standard output.
    Stdout,
    /// Bytes in memory, in [`Rendered::bytes`].
    Memory,
}

impl Sink {
    /// A folder of PNG frames, neither resumed nor sharded.
    pub fn folder(dir: impl Into<PathBuf>) -> Sink {
        Sink::Folder {
            dir: dir.into(),
            resume: false,
            shard: None,
        }
    }

    /// The sink that `out` and `format` name, and the format of its file (`None` for a
    /// folder): a folder where `out` has no extension (default `default_dir`), a file of the
    /// extension's format (or `format`'s), `-` for standard output. Resuming and sharding are
    /// about a folder of frames: asked of a file, they are refused, since they would change
    /// nothing. Whether the format holds what the request makes is the plan's rule.
    pub fn route(
        out: Option<&Path>,
        format: Option<Format>,
        one_image: bool,
        default_dir: PathBuf,
        resume: bool,
        shard: Option<Shard>,
    ) -> Result<(Sink, Option<Format>), RequestError> {
        let (sink, format) = match route(out, format, one_image, default_dir)? {
            (dir, None) => return Ok((Sink::Folder { dir, resume, shard }, None)),
            (path, Some(f)) if path.as_os_str() == "-" => (Sink::Stdout, f),
            (path, Some(f)) => (Sink::File(path), f),
        };
        for (given, knob) in [(shard.is_some(), Knob::Shard), (resume, Knob::Resume)] {
            if given {
                return Err(RequestError::invalid(
                    knob,
                    None,
                    "{0} is for PNG sequences (a folder); here it would change nothing",
                ));
            }
        }
        Ok((sink, Some(format)))
    }

    /// The path written, for a file or a folder.
    pub fn path(&self) -> Option<&Path> {
        match self {
            Sink::Folder { dir, .. } => Some(dir),
            Sink::File(path) => Some(path),
            Sink::Stdout | Sink::Memory => None,
        }
    }
}

/// What a render made.
#[derive(Debug, Clone, Default)]
pub struct Rendered {
    /// What was written, for a message: "120 frames to out/x", a path, "standard output".
    pub summary: String,
    /// The file's bytes, for [`Sink::Memory`] (empty otherwise).
    pub bytes: Vec<u8>,
    /// The file's facts (what an animation's sidecar records); `None` for a folder, whose
    /// manifest is in the folder.
    pub manifest: Option<FileManifest>,
    /// Frames drawn; the rest of a folder's were kept from an earlier run.
    pub drawn: u64,
}

/// Renders `plan` into `sink`. `renderer` may be `None` where the plan needs none (SVG, PDF).
pub(crate) fn run(
    scene: &Scene,
    motion: &Motion,
    renderer: Option<&mut Renderer>,
    plan: &Plan,
    sink: &Sink,
    deadline: Option<Deadline>,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<Rendered, JobError> {
    let io_error = |path: &Path| {
        let path = path.to_path_buf();
        move |source| JobError::Io { path, source }
    };
    let Some(format) = plan.format else {
        let Sink::Folder { dir, resume, shard } = sink else {
            return Err(JobError::Sink(
                "a plan without a format is a PNG sequence, written into a folder".into(),
            ));
        };
        return sequence(
            scene, motion, renderer, plan, dir, *resume, *shard, progress,
        );
    };
    if let Sink::File(path) = sink
        && let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty())
    {
        std::fs::create_dir_all(parent).map_err(io_error(parent))?;
    }
    if format == Format::Tex {
        let Sink::File(path) = sink else {
            return Err(JobError::Sink(
                "a .tex animation is several files side by side (the snippet, its frames' PDF, its timeline): write it to a file, FILE.tex".into(),
            ));
        };
        let manifest = crate::latex::write(scene, motion, plan, path, deadline, progress)?;
        write_sidecar(path, &manifest)?;
        return Ok(Rendered {
            summary: path.display().to_string(),
            drawn: manifest.frame_count,
            manifest: Some(manifest),
            bytes: Vec::new(),
        });
    }
    let file = |out: &mut dyn Write, path: &Path| {
        one_file(
            scene, motion, renderer, plan, format, out, path, deadline, progress,
        )
    };
    match sink {
        Sink::Folder { .. } => Err(JobError::Sink(format!(
            "a .{} is one file, not a folder of frames",
            format.name()
        ))),
        Sink::File(path) => {
            // Made before anything is drawn, so that a path that cannot be written fails first.
            let mut out = AtomicFile::create(path).map_err(io_error(path))?;
            let manifest = file(&mut out, path)?;
            out.commit().map_err(io_error(path))?;
            if format.is_animation() {
                write_sidecar(path, &manifest)?;
            }
            Ok(Rendered {
                summary: path.display().to_string(),
                drawn: manifest.frame_count,
                manifest: Some(manifest),
                bytes: Vec::new(),
            })
        }
        Sink::Stdout => {
            let name = Path::new("standard output");
            if !rotviz_output::stdout_is_open() {
                return Err(io_error(name)(io::Error::new(
                    io::ErrorKind::BrokenPipe,
                    "it is closed, so the output would be lost; write to a file instead, or leave standard output open",
                )));
            }
            let stdout = io::stdout();
            let mut out = io::BufWriter::new(stdout.lock());
            let manifest = file(&mut out, name)?;
            out.flush().map_err(io_error(name))?;
            Ok(Rendered {
                summary: "standard output".into(),
                drawn: manifest.frame_count,
                manifest: Some(manifest),
                bytes: Vec::new(),
            })
        }
        Sink::Memory => {
            let mut out = Vec::new();
            let manifest = file(&mut out, Path::new("memory"))?;
            Ok(Rendered {
                summary: "memory".into(),
                drawn: manifest.frame_count,
                manifest: Some(manifest),
                bytes: out,
            })
        }
    }
}

/// An animation's facts in `FILE.json` beside it.
fn write_sidecar(path: &Path, manifest: &FileManifest) -> Result<(), JobError> {
    let sidecar = sidecar_path(path);
    let text = serde_json::to_string_pretty(manifest).map_err(io::Error::other);
    text.and_then(|text| {
        rotviz_output::write_atomically(&sidecar, |f| f.write_all(text.as_bytes()))
    })
    .map_err(|source| JobError::Io {
        path: sidecar,
        source,
    })
}

/// One file's bytes into `out` (`path` names it in messages): a picture drawn whole and
/// encoded, or an animation streamed frame by frame. Returns its facts.
#[allow(clippy::too_many_arguments)]
fn one_file(
    scene: &Scene,
    motion: &Motion,
    renderer: Option<&mut Renderer>,
    plan: &Plan,
    format: Format,
    out: &mut dyn Write,
    path: &Path,
    deadline: Option<Deadline>,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<FileManifest, JobError> {
    if let Product::Frames { animation } = &plan.product {
        let renderer = renderer.ok_or(JobError::NoRenderer)?;
        let animation = Animation {
            options: animation,
            format,
            size: plan.size,
            deadline,
        };
        return render_animation(scene, motion, renderer, animation, out, progress);
    }
    let (bytes, manifest) = picture_bytes(scene, motion, renderer, plan, format, deadline)?;
    out.write_all(&bytes).map_err(|source| JobError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(manifest)
}

/// Every frame of `plan` as a PNG sequence in `dir`, and what to say about it.
#[allow(clippy::too_many_arguments)]
fn sequence(
    scene: &Scene,
    motion: &Motion,
    renderer: Option<&mut Renderer>,
    plan: &Plan,
    dir: &Path,
    resume: bool,
    shard: Option<Shard>,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<Rendered, JobError> {
    let Product::Frames { animation } = &plan.product else {
        return Err(JobError::Sink(
            "a still, a sheet or a plot is one file (.png, .svg, .pdf), not a folder".into(),
        ));
    };
    let options = SequenceOptions {
        out_dir: dir.to_path_buf(),
        times: animation.times,
        size: plan.size,
        resume,
        workers: std::thread::available_parallelism()
            .map_or(2, |n| n.get())
            .clamp(1, 8),
        shard,
    };
    let renderer = renderer.ok_or(JobError::NoRenderer)?;
    let SequenceOutcome { manifest, drawn } =
        render_sequence(scene, motion, renderer, &options, progress)?;
    let count = manifest.frames.len() as u64;
    let summary = if let Some(s) = shard {
        let range = s.frames(animation.times.count);
        format!(
            "frames {}–{} of {} (shard {}/{}; drew {drawn}) to {}",
            range.start,
            range.end.saturating_sub(1),
            animation.times.count,
            s.index,
            s.count,
            dir.display()
        )
    } else if resume {
        format!(
            "{count} frames (drew {drawn}, kept {} from the earlier run) to {}",
            count - drawn,
            dir.display()
        )
    } else {
        format!("{count} frames to {}", dir.display())
    };
    Ok(Rendered {
        summary,
        drawn,
        ..Rendered::default()
    })
}

/// Where `out` and `format` send a render: `(path, None)` for a folder, `(path, Some(f))`
/// for a file (`-`: standard output).
fn route(
    out: Option<&Path>,
    format: Option<Format>,
    one_image: bool,
    default_dir: PathBuf,
) -> Result<(PathBuf, Option<Format>), RequestError> {
    let out_error = |knobs: Vec<Knob>, rule: String| {
        RequestError::of(
            Refusal::Invalid,
            knobs,
            out.map(|o| shown(&o.display().to_string())),
            rule,
        )
    };
    let Some(out) = out else {
        return match format {
            Some(f) => Err(out_error(
                vec![Knob::Format, Knob::Out],
                format!(
                    "{{0}} {} needs {{1}} FILE (or {{1}} - for standard output)",
                    f.name()
                ),
            )),
            None if one_image => Ok((default_dir.join("still.png"), Some(Format::Png))),
            None => Ok((default_dir, None)),
        };
    };
    if out == Path::new("-") {
        let f = match format {
            Some(f) => f,
            None if one_image => Format::Png,
            None => {
                return Err(out_error(
                    vec![Knob::Out, Knob::Format, Knob::Still],
                    "{0} - writes one file to standard output: say which with {1} (apng, gif, mp4, webm, mov), or add {2} T for a PNG".into(),
                ));
            }
        };
        return Ok((out.to_path_buf(), Some(f)));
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
                return Err(out_error(
                    vec![Knob::Out],
                    format!(
                        "{{0}} {}: unknown extension .{e}; {}",
                        out.display(),
                        format_list()
                    ),
                ));
            }
            Err(_) => None,
        },
    };
    match format.or(by_extension) {
        Some(f) => Ok((out.to_path_buf(), Some(f))),
        // No extension: a folder. Something else already there (a device such as
        // /dev/full, a file) cannot be one.
        None if out.exists() && !out.is_dir() => Err(out_error(
            vec![Knob::Out],
            format!(
                "{{0}} {} exists and is not a folder: without an extension {{0}} names a folder ({}); name a file with its extension ({}), or use {{0}} - for standard output",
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
            ),
        )),
        None if one_image => Ok((out.join("still.png"), Some(Format::Png))),
        None => Ok((out.to_path_buf(), None)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outputs_follow_the_extension() {
        let dir = PathBuf::from("out/x");
        let d = |out: &str, format: Option<Format>, one: bool| {
            route(Some(Path::new(out)), format, one, dir.clone())
        };
        assert_eq!(
            d("a.apng", None, false).unwrap(),
            ("a.apng".into(), Some(Format::Apng))
        );
        assert_eq!(
            d("A.GIF", None, false).unwrap(),
            ("A.GIF".into(), Some(Format::Gif))
        );
        assert_eq!(d("frames", None, false).unwrap(), ("frames".into(), None));
        let e = d("a.xyz", None, false).unwrap_err();
        assert!(e.to_string().contains(".apng"), "{e}");
        assert_eq!(e.knobs(), [Knob::Out]);
        assert_eq!(
            d("a.svg", None, true).unwrap(),
            ("a.svg".into(), Some(Format::Svg))
        );
        assert_eq!(
            d("-", Some(Format::Gif), false).unwrap(),
            ("-".into(), Some(Format::Gif))
        );
        let e = d("-", None, false).unwrap_err();
        assert_eq!(e.knobs()[1], Knob::Format);
        // The format overrides the extension.
        assert_eq!(
            d("clip.bin", Some(Format::Apng), false).unwrap(),
            ("clip.bin".into(), Some(Format::Apng))
        );
        assert_eq!(
            route(None, None, false, dir.clone()).unwrap(),
            (dir.clone(), None)
        );
        let e = Sink::route(Some(Path::new("a.gif")), None, false, dir, true, None).unwrap_err();
        assert_eq!(e.knobs(), [Knob::Resume]);
    }
}
