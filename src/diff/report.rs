//! Directory comparisons and their self-contained HTML report.

use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use base64::Engine as _;
use image::RgbaImage;
use serde::Serialize;

use super::{Metrics, Tolerance, compare, diff_image};

/// One frame pair of a directory comparison.
#[derive(Debug, Clone, Serialize)]
pub struct PairResult {
    pub name: String,
    /// `None` when the file is missing on one side (see `missing`).
    pub metrics: Option<Metrics>,
    /// "expected" or "actual": the side the file is missing from.
    pub missing: Option<&'static str>,
    #[serde(skip)]
    pub diff_png: Option<Vec<u8>>,
    #[serde(skip)]
    pub expected_png: Option<Vec<u8>>,
    #[serde(skip)]
    pub actual_png: Option<Vec<u8>>,
}

impl PairResult {
    pub fn passed(&self) -> bool {
        self.missing.is_none() && self.metrics.as_ref().is_some_and(|m| m.passed)
    }

    /// Worst first: missing, then by FLIP mean.
    fn badness(&self) -> f64 {
        match (&self.missing, &self.metrics) {
            (Some(_), _) => f64::INFINITY,
            (None, Some(m)) => m.flip_mean + if m.passed { 0.0 } else { 1.0 },
            (None, None) => f64::INFINITY,
        }
    }
}

/// Why two inputs could not be compared at all.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    #[error("{}: {message}", path.display())]
    Unreadable { path: PathBuf, message: String },
    #[error("{} and {} must both be PNG files or both be directories", .0.display(), .1.display())]
    Mixed(PathBuf, PathBuf),
    #[error(
        "{}: no PNG files to compare (an empty side is an error, so that a broken render step cannot pass)",
        .0.display()
    )]
    Empty(PathBuf),
}

/// Largest image `rotviz diff` decodes by default: 8K UHD (7680×4320) fits, with room. A
/// comparison holds both images and FLIP's working images, some 60 bytes a pixel.
pub const DEFAULT_MAX_PIXELS: u64 = 40_000_000;

/// A decoded PNG: RGBA8 for the metrics, and its 16-bit samples when it has them (so that an
/// exact comparison is exact at the file's own depth).
#[derive(Debug, Clone)]
pub struct DecodedPng {
    pub image: RgbaImage,
    pub wide: Option<image::ImageBuffer<image::Rgba<u16>, Vec<u16>>>,
}

/// Reads a PNG as RGBA8, refusing one of more than `max_pixels` before decoding it (its
/// header says its size; a 20000×20000 PNG can be a few hundred kilobytes).
pub fn read_png(path: &Path, max_pixels: u64) -> Result<DecodedPng, InputError> {
    let unreadable = |message: String| InputError::Unreadable {
        path: path.into(),
        message,
    };
    let bytes = std::fs::read(path).map_err(|e| unreadable(e.to_string()))?;
    let format = image::guess_format(&bytes).ok();
    if format != Some(image::ImageFormat::Png) {
        return Err(unreadable("not a PNG file".into()));
    }
    let mut reader =
        image::ImageReader::with_format(std::io::Cursor::new(&bytes), image::ImageFormat::Png);
    let (w, h) = reader
        .into_dimensions()
        .map_err(|e| unreadable(format!("not a readable PNG: {e}")))?;
    if w as u64 * h as u64 > max_pixels {
        return Err(unreadable(format!(
            "{w}×{h} is {} pixels, over the limit of {max_pixels}; raise --max-pixels to compare it",
            w as u64 * h as u64
        )));
    }
    reader = image::ImageReader::with_format(std::io::Cursor::new(&bytes), image::ImageFormat::Png);
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(w);
    limits.max_image_height = Some(h);
    limits.max_alloc = Some(max_pixels.saturating_mul(16));
    reader.limits(limits);
    let decoded = reader
        .decode()
        .map_err(|e| unreadable(format!("not a readable PNG: {e}")))?;
    let sixteen_bit = decoded.color().bytes_per_pixel() / decoded.color().channel_count() > 1;
    Ok(DecodedPng {
        wide: sixteen_bit.then(|| decoded.to_rgba16()),
        image: decoded.to_rgba8(),
    })
}

/// Compares two decoded PNGs: [`compare`], and for an exact comparison of 16-bit images, the
/// 16-bit samples too (8-bit values count as v·257, as PNG widens them).
pub fn compare_decoded(
    expected: &DecodedPng,
    actual: &DecodedPng,
    tolerance: &Tolerance,
) -> super::Comparison {
    let mut comparison = compare(&expected.image, &actual.image, tolerance);
    let m = &mut comparison.metrics;
    if tolerance.exact && m.passed && (expected.wide.is_some() || actual.wide.is_some()) {
        let widen = |p: &DecodedPng| {
            p.wide
                .clone()
                .unwrap_or_else(|| image::DynamicImage::ImageRgba8(p.image.clone()).to_rgba16())
        };
        let (a, b) = (widen(expected), widen(actual));
        let largest = a
            .as_raw()
            .iter()
            .zip(b.as_raw())
            .map(|(x, y)| x.abs_diff(*y))
            .max()
            .unwrap_or(0);
        if largest > 0 {
            m.passed = false;
            m.reason = Some(format!(
                "not identical at 16 bits (exact): largest sample difference {largest} of 65535"
            ));
        }
    }
    comparison
}

fn png_names(dir: &Path) -> Result<BTreeSet<String>, InputError> {
    let entries = std::fs::read_dir(dir).map_err(|e| InputError::Unreadable {
        path: dir.into(),
        message: e.to_string(),
    })?;
    let mut names = BTreeSet::new();
    for entry in entries {
        let entry = entry.map_err(|e| InputError::Unreadable {
            path: dir.into(),
            message: e.to_string(),
        })?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.to_ascii_lowercase().ends_with(".png") && entry.path().is_file() {
            names.insert(name);
        }
    }
    Ok(names)
}

pub fn encode(image: &RgbaImage) -> Vec<u8> {
    let mut out = std::io::Cursor::new(Vec::new());
    image
        .write_to(&mut out, image::ImageFormat::Png)
        .expect("encoding to memory");
    out.into_inner()
}

/// Compares two directories of frames, paired by file name, pairs in parallel. With
/// `keep_images`, each pair keeps its PNGs and diff image (for the HTML report).
pub fn compare_dirs(
    expected: &Path,
    actual: &Path,
    tolerance: &Tolerance,
    keep_images: bool,
    max_pixels: u64,
) -> Result<Vec<PairResult>, InputError> {
    use rayon::prelude::*;
    let (left, right) = (png_names(expected)?, png_names(actual)?);
    for (names, dir) in [(&left, expected), (&right, actual)] {
        if names.is_empty() {
            return Err(InputError::Empty(dir.into()));
        }
    }
    let names: Vec<&String> = left.union(&right).collect();
    let mut results = names
        .par_iter()
        .map(|name| -> Result<PairResult, InputError> {
            let name = (*name).clone();
            let (in_left, in_right) = (left.contains(&name), right.contains(&name));
            if !(in_left && in_right) {
                let present = if in_left {
                    expected.join(&name)
                } else {
                    actual.join(&name)
                };
                let png = keep_images.then(|| std::fs::read(&present).ok()).flatten();
                let (expected_png, actual_png) = if in_left { (png, None) } else { (None, png) };
                return Ok(PairResult {
                    name,
                    metrics: None,
                    missing: Some(if in_left { "actual" } else { "expected" }),
                    diff_png: None,
                    expected_png,
                    actual_png,
                });
            }
            let a = read_png(&expected.join(&name), max_pixels)?;
            let b = read_png(&actual.join(&name), max_pixels)?;
            let comparison = compare_decoded(&a, &b, tolerance);
            let (diff_png, expected_png, actual_png) = if keep_images {
                (
                    Some(encode(&diff_image(&a.image, &b.image, &comparison))),
                    Some(encode(&a.image)),
                    Some(encode(&b.image)),
                )
            } else {
                (None, None, None)
            };
            Ok(PairResult {
                name,
                metrics: Some(comparison.metrics),
                missing: None,
                diff_png,
                expected_png,
                actual_png,
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    results.sort_by(|a, b| {
        b.badness()
            .total_cmp(&a.badness())
            .then_with(|| a.name.cmp(&b.name))
    });
    Ok(results)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn img_tag(png: &Option<Vec<u8>>, alt: &str) -> String {
    match png {
        Some(bytes) => format!(
            "<img alt=\"{}\" src=\"data:image/png;base64,{}\">",
            escape(alt),
            base64::engine::general_purpose::STANDARD.encode(bytes)
        ),
        None => "<span class=missing>missing</span>".into(),
    }
}

/// One self-contained HTML page (images embedded), every pair with its metrics, worst first.
pub fn html_report(
    expected: &Path,
    actual: &Path,
    results: &[PairResult],
    tolerance: &Tolerance,
) -> String {
    let failed = results.iter().filter(|r| !r.passed()).count();
    let mut html = String::new();
    let _ = write!(
        html,
        "<!doctype html><meta charset=utf-8><title>rotviz diff: {failed} of {} differ</title>\
<style>body{{font:14px system-ui,sans-serif;margin:1.5em}}table{{border-collapse:collapse}}\
td,th{{border-bottom:1px solid #ddd;padding:6px;vertical-align:top;text-align:left}}\
img{{max-width:100%;image-rendering:pixelated}}.fail{{color:#b00}}.pass{{color:#070}}\
.missing{{color:#b00;font-style:italic}}</style>\
<h1>rotviz diff</h1><p>expected <code>{}</code>, actual <code>{}</code>: <b class={}>{failed} of {} pairs differ</b>. \
Tolerance: FLIP mean ≤ {}, pixels over FLIP {} ≤ {}{}.</p>\
<table><tr><th>frame</th><th>verdict and metrics</th><th>expected | FLIP error | actual</th></tr>",
        results.len(),
        escape(&expected.display().to_string()),
        escape(&actual.display().to_string()),
        if failed > 0 { "fail" } else { "pass" },
        results.len(),
        tolerance.flip_mean,
        tolerance.flip_level,
        tolerance
            .flip_pixels
            .map_or("max(8, 0.02 % of pixels)".to_string(), |n| n.to_string()),
        if tolerance.exact { ", exact" } else { "" },
    );
    for r in results {
        let verdict = if r.passed() {
            "<b class=pass>same</b>".to_string()
        } else {
            "<b class=fail>differs</b>".to_string()
        };
        let details = match (&r.metrics, r.missing) {
            (_, Some(side)) => format!("missing in {side}"),
            (Some(m), None) => format!(
                "{}<br>FLIP mean {:.4}, max {:.3}<br>{} px over FLIP level<br>max channel Δ {}<br>{} px ({:.3} %) over channel threshold",
                m.reason.as_deref().map(escape).unwrap_or_default(),
                m.flip_mean,
                m.flip_max,
                m.flip_pixels_over_level,
                m.max_channel_difference,
                m.pixels_over_threshold,
                100.0 * m.share_over_threshold
            ),
            (None, None) => String::new(),
        };
        let picture = if r.missing.is_some() {
            format!(
                "{} {}",
                img_tag(&r.expected_png, "expected"),
                img_tag(&r.actual_png, "actual")
            )
        } else {
            img_tag(&r.diff_png, "expected | FLIP | actual")
        };
        let _ = write!(
            html,
            "<tr><td><code>{}</code></td><td>{verdict}<br>{details}</td><td>{picture}</td></tr>",
            escape(&r.name)
        );
    }
    html.push_str("</table>\n");
    html
}
