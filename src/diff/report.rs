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
}

/// Reads a PNG as RGBA8.
pub fn read_png(path: &Path) -> Result<RgbaImage, InputError> {
    let bytes = std::fs::read(path).map_err(|e| InputError::Unreadable {
        path: path.into(),
        message: e.to_string(),
    })?;
    let format = image::guess_format(&bytes).ok();
    if format != Some(image::ImageFormat::Png) {
        return Err(InputError::Unreadable {
            path: path.into(),
            message: "not a PNG file".into(),
        });
    }
    image::load_from_memory_with_format(&bytes, image::ImageFormat::Png)
        .map(|i| i.to_rgba8())
        .map_err(|e| InputError::Unreadable {
            path: path.into(),
            message: format!("not a readable PNG: {e}"),
        })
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

/// Compares two directories of frames, paired by file name. With `keep_images`, each pair
/// keeps its PNGs and diff image (for the HTML report).
pub fn compare_dirs(
    expected: &Path,
    actual: &Path,
    tolerance: &Tolerance,
    keep_images: bool,
) -> Result<Vec<PairResult>, InputError> {
    let (left, right) = (png_names(expected)?, png_names(actual)?);
    let mut results = Vec::new();
    for name in left.union(&right) {
        let missing = match (left.contains(name), right.contains(name)) {
            (true, false) => Some("actual"),
            (false, true) => Some("expected"),
            _ => None,
        };
        if missing.is_some() {
            let present = if left.contains(name) {
                expected.join(name)
            } else {
                actual.join(name)
            };
            let png = keep_images.then(|| std::fs::read(&present).ok()).flatten();
            let (expected_png, actual_png) = if left.contains(name) {
                (png, None)
            } else {
                (None, png)
            };
            results.push(PairResult {
                name: name.clone(),
                metrics: None,
                missing,
                diff_png: None,
                expected_png,
                actual_png,
            });
            continue;
        }
        let a = read_png(&expected.join(name))?;
        let b = read_png(&actual.join(name))?;
        let comparison = compare(&a, &b, tolerance);
        let (diff_png, expected_png, actual_png) = if keep_images {
            (
                Some(encode(&diff_image(&a, &b, &comparison))),
                Some(encode(&a)),
                Some(encode(&b)),
            )
        } else {
            (None, None, None)
        };
        results.push(PairResult {
            name: name.clone(),
            metrics: Some(comparison.metrics),
            missing: None,
            diff_png,
            expected_png,
            actual_png,
        });
    }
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
