//! `.tex` output: an animation for LaTeX's `animate` package, or the steps of a Beamer slide.
//! Beside the snippet `NAME.tex` go `NAME-frames.pdf` (one vector page per frame, every page
//! the same box) and, for an animation with fixed layers or a hold, `NAME.timeline`.
//!
//! What every frame draws alike (the background, the space axes, fixed labels) is lifted into
//! a page drawn once beneath the frames and one drawn once above them
//! ([`rotviz_vector::split_layers`]), which the timeline stacks with each frame; frames carry
//! only what moves. Frames and steps carry their text as outlines, so no font is embedded per
//! frame; the fixed pages keep theirs as text, each font embedded once.

use std::path::{Path, PathBuf};

use rotviz_core::dynamics::Motion;
use rotviz_core::figure::FrameSequence;
use rotviz_core::scene::Scene;
use rotviz_output::{FileManifest, Format};
use rotviz_vector::{Drawing, PdfPage, drawing_svg, pages_to_pdf, split_layers};

use crate::JobError;
use crate::draw::{Deadline, sized_figure};
use crate::plan::{LatexOptions, Plan, Product};

/// The files of one `.tex` output, and how the snippet names them.
struct Files {
    frames: PathBuf,
    timeline: PathBuf,
    /// The frames' PDF as TeX names it: the path without `.pdf`.
    frames_name: String,
    timeline_name: String,
}

/// The file names beside `snippet`, refused where TeX would read them otherwise.
fn files(snippet: &Path) -> Result<Files, JobError> {
    let text = snippet.to_string_lossy();
    let stem = text.strip_suffix(".tex").unwrap_or(&text).to_string();
    let unsafe_char = stem
        .chars()
        .find(|c| !(c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-' | '/')));
    if let Some(c) = unsafe_char {
        return Err(JobError::Sink(format!(
            "{text}: LaTeX reads file names with letters, digits, '.', '_', '-' and '/' only, and this one has {c:?}; name the .tex file without it"
        )));
    }
    Ok(Files {
        frames: PathBuf::from(format!("{stem}-frames.pdf")),
        timeline: PathBuf::from(format!("{stem}.timeline")),
        frames_name: format!("{stem}-frames"),
        timeline_name: format!("{stem}.timeline"),
    })
}

/// Writes `plan` (a run of frames or Beamer steps in `.tex`) as the snippet at `path` and
/// the files beside it; the facts are of the frames' PDF.
pub(crate) fn write(
    scene: &Scene,
    motion: &Motion,
    plan: &Plan,
    path: &Path,
    deadline: Option<Deadline>,
    progress: &mut dyn FnMut(u64, u64),
) -> Result<FileManifest, JobError> {
    let files = files(path)?;
    let [w, h] = plan.size;
    let figure = sized_figure(scene, motion, plan.size)?;
    let (times, fps): (Vec<f64>, f64) = match &plan.product {
        Product::Frames { animation } => (
            (0..animation.times.count)
                .map(|k| animation.times.time(k))
                .collect(),
            animation.times.fps,
        ),
        Product::Steps(steps) => (steps.clone(), scene.output.fps),
        _ => {
            return Err(JobError::Sink(
                "a .tex file holds an animation or Beamer steps, not a still or a sheet".into(),
            ));
        }
    };
    let total = times.len() as u64;
    let mut drawings = Vec::with_capacity(times.len());
    let mut sequence = match &plan.product {
        Product::Frames { animation } => Some(FrameSequence::new(&figure, motion, animation.times)),
        _ => None,
    };
    for (k, &t) in times.iter().enumerate() {
        Deadline::check(deadline, k as u64, total)?;
        let frame = match sequence.as_mut() {
            Some(s) => s.frame(k as u64),
            None => figure.frame(motion, t),
        };
        drawings.push(Drawing::of_frame(&frame, w, h));
        progress(k as u64 + 1, total);
    }
    let width = plan.print_width_pt;
    let outlined = |d: &Drawing| PdfPage {
        svg: drawing_svg(d, width),
        text_as_paths: true,
    };
    let (pages, snippet, timeline) = match (&plan.product, plan.latex) {
        (Product::Frames { animation }, Some(options)) => {
            let layers = split_layers(&drawings).expect("a run has frames");
            let fixed = [&layers.under, &layers.over].map(|d| !d.items.is_empty());
            // The fixed pages keep their text, but one font is embedded once: the page above
            // has its text as outlines where the one beneath has text too.
            let mut pages = Vec::new();
            if fixed[0] {
                pages.push(PdfPage {
                    svg: drawing_svg(&layers.under, width),
                    text_as_paths: plan.vector.text_as_paths,
                });
            }
            if fixed[1] {
                pages.push(PdfPage {
                    svg: drawing_svg(&layers.over, width),
                    text_as_paths: plan.vector.text_as_paths || has_text(&layers.under),
                });
            }
            pages.extend(layers.frames.iter().map(outlined));
            let timeline = (fixed.contains(&true) || animation.hold > 0.0)
                .then(|| timeline_text(fixed, total, fps, animation.hold));
            let snippet = animation_snippet(scene, &files, &options, fps, total, width, &timeline);
            (pages, snippet, timeline)
        }
        _ => {
            let pages: Vec<PdfPage> = drawings.iter().map(outlined).collect();
            (pages, steps_snippet(scene, &files, &times), None)
        }
    };
    let pdf = pages_to_pdf(&pages)?;
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| JobError::Io { path, source }
    };
    rotviz_output::write_atomically(&files.frames, |f| f.write_all(&pdf))
        .map_err(io(&files.frames))?;
    match &timeline {
        Some(text) => {
            rotviz_output::write_atomically(&files.timeline, |f| f.write_all(text.as_bytes()))
                .map_err(io(&files.timeline))?
        }
        // A timeline of an earlier run would not match these frames.
        None => {
            let _ = std::fs::remove_file(&files.timeline);
        }
    }
    rotviz_output::write_atomically(path, |f| f.write_all(snippet.as_bytes())).map_err(io(path))?;
    Ok(FileManifest {
        size: plan.size,
        fps,
        frame_count: total,
        frame_times: times,
        bytes: pdf.len() as u64,
        sha256: rotviz_output::sequence::sha256_hex(&pdf),
        ..FileManifest::of_scene(scene, Format::Tex)
    })
}

fn has_text(d: &Drawing) -> bool {
    d.items
        .iter()
        .any(|(_, item)| matches!(item, rotviz_vector::Item::Text { .. }))
}

/// `animate`'s timeline: a line a frame, `:FPS:` then its layers (`;` between): the page
/// beneath (transparency 0, shown until the end: `0x0`), the frame, the page above. The first
/// line states the frame rate (a loop comes back to it); the last holds for `hold` more.
fn timeline_text([under, over]: [bool; 2], frames: u64, fps: f64, hold: f64) -> String {
    let first_frame = under as u64 + over as u64;
    let mut text = String::new();
    for k in 0..frames {
        let mut layers = Vec::new();
        if under {
            layers.push(if k == 0 {
                "0x0".to_string()
            } else {
                String::new()
            });
        }
        layers.push((first_frame + k).to_string());
        if over {
            let page = under as u64;
            layers.push(if k == 0 {
                format!("{page}x0")
            } else {
                String::new()
            });
        }
        let rate = if k + 1 == frames && hold > 0.0 {
            tex_number(1.0 / (1.0 / fps + hold))
        } else if k == 0 {
            tex_number(fps)
        } else {
            String::new()
        };
        text.push_str(&format!(":{rate}:{}\n", layers.join(";")));
    }
    text
}

/// A number for TeX: at most three decimals, no trailing zeros.
fn tex_number(v: f64) -> String {
    let text = format!("{v:.3}");
    text.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The snippet's first lines: what made it, and how to use it.
fn preamble(scene: &Scene, what: &str, needs: &str) -> String {
    format!(
        "% rotviz {}: {what} of the scene {:?}.\n% Needs {needs} in the preamble; \\input this file where the figure goes.\n",
        env!("CARGO_PKG_VERSION"),
        scene.name
    )
}

fn animation_snippet(
    scene: &Scene,
    files: &Files,
    options: &LatexOptions,
    fps: f64,
    frames: u64,
    width: Option<f64>,
    timeline: &Option<String>,
) -> String {
    let mut keys = vec![format!("poster={}", options.poster)];
    if options.controls {
        keys.push("controls".into());
    }
    if options.looped {
        keys.push("loop".into());
    }
    if let Some(pt) = width {
        keys.push(format!("width={}pt", tex_number(pt)));
    }
    if timeline.is_some() {
        keys.push(format!("timeline={}", files.timeline_name));
    }
    let mut text = preamble(
        scene,
        &format!("{frames} frames at {} fps", tex_number(fps)),
        "\\usepackage{graphicx} and \\usepackage{animate}",
    );
    text.push_str(&format!(
        "% Acrobat, Okular, PDF-XChange, Foxit and pdf.js play it; viewers without its JavaScript\n% (evince and other poppler viewers, pdfpc, mupdf, SumatraPDF) show frame {}, the poster.\n",
        options.poster
    ));
    text.push_str(&format!(
        "\\animategraphics[{}]{{{}}}{{{}}}{{}}{{}}%\n",
        keys.join(","),
        tex_number(fps),
        files.frames_name
    ));
    text
}

fn steps_snippet(scene: &Scene, files: &Files, times: &[f64]) -> String {
    let listed: Vec<String> = times.iter().map(|&t| tex_number(t)).collect();
    let mut text = preamble(
        scene,
        &format!(
            "{} Beamer steps at t = {} s",
            times.len(),
            listed.join(", ")
        ),
        "\\documentclass{beamer}",
    );
    text.push_str("% Step k shows on overlay k; every page has the same box, so nothing jumps.\n");
    for k in 1..=times.len() {
        text.push_str(&format!(
            "\\includegraphics<{k}>[page={k}]{{{}}}%\n",
            files.frames_name
        ));
    }
    text
}
