//! Comparisons of two files or two directories of frames, pair by pair, in parallel; the
//! images a report shows are written as each pair is compared, so memory stays flat however
//! many frames there are.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use image::RgbaImage;
use serde::Serialize;

use super::config::DiffConfig;
use super::{Criterion, Metrics, Tolerance, compare_masked, heatmap};

/// One frame pair of a comparison.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct PairResult {
    pub(crate) name: String,
    /// `None` when the file is missing on one side (see `missing`).
    pub(crate) metrics: Option<Metrics>,
    /// "expected" or "actual": the side the file is missing from.
    pub(crate) missing: Option<&'static str>,
    /// The tolerance applied to this pair (`diff.toml` can change it per file).
    pub(crate) tolerance: Tolerance,
    /// The report's images of this pair, relative to the report folder.
    #[serde(skip)]
    pub(crate) images: PairImages,
}

/// Report images of a pair (paths relative to the report folder), where written.
#[derive(Debug, Clone, Default)]
pub(crate) struct PairImages {
    pub(crate) expected: Option<String>,
    pub(crate) actual: Option<String>,
    /// The FLIP error as a heatmap.
    pub(crate) heat: Option<String>,
}

impl PairResult {
    pub(crate) fn passed(&self) -> bool {
        self.missing.is_none() && self.metrics.as_ref().is_some_and(|m| m.passed)
    }

    /// The test this pair failed, if any.
    pub(crate) fn failed(&self) -> Option<Criterion> {
        match (&self.missing, &self.metrics) {
            (Some(_), _) | (None, None) => Some(Criterion::Missing),
            (None, Some(m)) => m.failed,
        }
    }

    /// Why it failed, in words.
    pub(crate) fn reason(&self) -> Option<String> {
        match (&self.missing, &self.metrics) {
            (Some(side), _) => Some(format!("missing in {side}")),
            (None, Some(m)) => m.reason.clone(),
            (None, None) => Some("not compared".into()),
        }
    }
}

/// Failures first, by the test that failed (missing, size, pixels over the FLIP level, FLIP
/// mean, exact), then the worst against its limit first; passing pairs after, by name.
pub(crate) fn sort_for_review(results: &mut [PairResult]) {
    results.sort_by(|a, b| match (a.failed(), b.failed()) {
        (Some(x), Some(y)) => x.cmp(&y).then_with(|| {
            let severity =
                |r: &PairResult| r.metrics.as_ref().map_or(f64::INFINITY, |m| m.severity());
            severity(b)
                .total_cmp(&severity(a))
                .then_with(|| a.name.cmp(&b.name))
        }),
        (Some(_), None) => std::cmp::Ordering::Less,
        (None, Some(_)) => std::cmp::Ordering::Greater,
        (None, None) => a.name.cmp(&b.name),
    });
}

/// Why two inputs could not be compared at all.
#[derive(Debug, thiserror::Error)]
pub(crate) enum InputError {
    #[error("{}: {message}", path.display())]
    Unreadable { path: PathBuf, message: String },
    #[error(
        "{}: no PNG files to compare (an empty side is an error, so that a broken render step cannot pass)",
        .0.display()
    )]
    Empty(PathBuf),
    /// An image over the pixel limit, refused before it is decoded.
    #[error("{}: {width}×{height} is {} pixels, over the limit of {max}", path.display(), *width as u64 * *height as u64)]
    TooLarge {
        path: PathBuf,
        width: u32,
        height: u32,
        max: u64,
    },
}

/// Largest image `rotviz diff` decodes by default: 8K UHD (7680×4320) fits, with room. A
/// comparison holds both images and FLIP's working images, some 60 bytes a pixel.
pub const DEFAULT_MAX_PIXELS: u64 = 40_000_000;

/// A decoded PNG: RGBA8 for the metrics, and its 16-bit samples when it has them (so that an
/// exact comparison is exact at the file's own depth).
#[derive(Debug, Clone)]
pub(crate) struct DecodedPng {
    pub(crate) image: RgbaImage,
    pub(crate) wide: Option<image::ImageBuffer<image::Rgba<u16>, Vec<u16>>>,
}

/// Reads a PNG as RGBA8, refusing one of more than `max_pixels` before decoding it (its
/// header says its size; a 20000×20000 PNG can be a few hundred kilobytes).
pub(crate) fn read_png(path: &Path, max_pixels: u64) -> Result<DecodedPng, InputError> {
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
        return Err(InputError::TooLarge {
            path: path.into(),
            width: w,
            height: h,
            max: max_pixels,
        });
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

/// Compares two decoded PNGs: [`compare`](crate::compare), and for an exact comparison of 16-bit images, the
/// 16-bit samples too (8-bit values count as v·257, as PNG widens them).
pub(crate) fn compare_decoded(
    expected: &DecodedPng,
    actual: &DecodedPng,
    tolerance: &Tolerance,
    mask: &[super::Rect],
) -> super::Comparison {
    let mut comparison = compare_masked(&expected.image, &actual.image, tolerance, mask);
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
            m.failed = Some(super::Criterion::Exact);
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

pub(crate) fn encode(image: &RgbaImage) -> Vec<u8> {
    let mut out = std::io::Cursor::new(Vec::new());
    image
        .write_to(&mut out, image::ImageFormat::Png)
        .expect("encoding to memory");
    out.into_inner()
}

/// Where and what a comparison writes for a report.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ReportImages<'a> {
    /// The report folder; images go into its `img/`.
    pub(crate) dir: &'a Path,
    /// Images of passing pairs too (thumbnails), not only of failures.
    pub(crate) all: bool,
}

/// A name safe in a file name and a URL, without its `.png`.
fn file_stem_for(name: &str) -> String {
    rotviz_core::text::safe_chars(name.strip_suffix(".png").unwrap_or(name))
}

/// What every pair of a directory comparison shares.
#[derive(Clone, Copy)]
struct PairContext<'a> {
    tolerance: &'a Tolerance,
    config: &'a DiffConfig,
    report: Option<ReportImages<'a>>,
    max_pixels: u64,
}

/// Compares one pair (or one present file), writing its report images.
fn compare_pair(
    cx: PairContext<'_>,
    index: usize,
    name: &str,
    expected: Option<&Path>,
    actual: Option<&Path>,
) -> Result<PairResult, InputError> {
    let PairContext {
        tolerance,
        config,
        report,
        max_pixels,
    } = cx;
    let stem = format!("{index:05}-{}", file_stem_for(name));
    let tolerance = config.tolerance_for(name, tolerance);
    let write = |what: &str, image: &RgbaImage| -> Result<String, InputError> {
        let dir = report.expect("a report").dir.join("img");
        let file = format!("{stem}.{what}.png");
        let path = dir.join(&file);
        image.save(&path).map_err(|e| InputError::Unreadable {
            path: path.clone(),
            message: format!("cannot write the report image: {e}"),
        })?;
        Ok(format!("img/{file}"))
    };
    let (Some(e), Some(a)) = (expected, actual) else {
        let (present, missing) = match (expected, actual) {
            (Some(p), _) => (p, "actual"),
            (_, Some(p)) => (p, "expected"),
            _ => unreachable!("a name comes from one side at least"),
        };
        let mut images = PairImages::default();
        if report.is_some() {
            let image = read_png(present, max_pixels)?.image;
            let rel = write(
                if missing == "actual" {
                    "expected"
                } else {
                    "actual"
                },
                &image,
            )?;
            if missing == "actual" {
                images.expected = Some(rel);
            } else {
                images.actual = Some(rel);
            }
        }
        return Ok(PairResult {
            name: name.into(),
            metrics: None,
            missing: Some(missing),
            tolerance,
            images,
        });
    };
    let a_png = read_png(e, max_pixels)?;
    let b_png = read_png(a, max_pixels)?;
    let mask = config.mask_for(name, a_png.image.dimensions());
    let comparison = compare_decoded(&a_png, &b_png, &tolerance, &mask);
    let mut images = PairImages::default();
    if let Some(r) = report {
        if !comparison.metrics.passed {
            images.expected = Some(write("expected", &a_png.image)?);
            images.actual = Some(write("actual", &b_png.image)?);
            if let Some(heat) = heatmap(&comparison, a_png.image.width(), a_png.image.height()) {
                images.heat = Some(write("heat", &heat)?);
            }
        } else if r.all {
            images.actual = Some(write("actual", &b_png.image)?);
        }
    }
    Ok(PairResult {
        name: name.into(),
        metrics: Some(comparison.metrics),
        missing: None,
        tolerance,
        images,
    })
}

/// Compares two PNG files as one pair named after the actual file.
pub(crate) fn compare_files(
    expected: &Path,
    actual: &Path,
    tolerance: &Tolerance,
    config: &DiffConfig,
    max_pixels: u64,
) -> Result<(PairResult, super::Comparison, DecodedPng, DecodedPng), InputError> {
    let a = read_png(expected, max_pixels)?;
    let b = read_png(actual, max_pixels)?;
    let name = actual
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tolerance = config.tolerance_for(&name, tolerance);
    let mask = config.mask_for(&name, a.image.dimensions());
    let comparison = compare_decoded(&a, &b, &tolerance, &mask);
    let result = PairResult {
        name,
        metrics: Some(comparison.metrics.clone()),
        missing: None,
        tolerance,
        images: PairImages::default(),
    };
    Ok((result, comparison, a, b))
}

/// Compares two directories of frames, paired by file name, pairs in parallel, sorted for
/// review. With `report`, each failing pair's images (every pair's with `all`) are written to
/// the report's `img/` as it is compared.
pub(crate) fn compare_dirs(
    expected: &Path,
    actual: &Path,
    tolerance: &Tolerance,
    config: &DiffConfig,
    report: Option<ReportImages<'_>>,
    max_pixels: u64,
) -> Result<Vec<PairResult>, InputError> {
    use rayon::prelude::*;
    let (left, right) = (png_names(expected)?, png_names(actual)?);
    for (names, dir) in [(&left, expected), (&right, actual)] {
        if names.is_empty() {
            return Err(InputError::Empty(dir.into()));
        }
    }
    if let Some(r) = report {
        let img = r.dir.join("img");
        std::fs::create_dir_all(&img).map_err(|e| InputError::Unreadable {
            path: img,
            message: e.to_string(),
        })?;
    }
    let names: Vec<&String> = left.union(&right).collect();
    let cx = PairContext {
        tolerance,
        config,
        report,
        max_pixels,
    };
    let mut results = names
        .par_iter()
        .enumerate()
        .map(|(i, name)| {
            let e = left.contains(*name).then(|| expected.join(name));
            let a = right.contains(*name).then(|| actual.join(name));
            compare_pair(cx, i, name, e.as_deref(), a.as_deref())
        })
        .collect::<Result<Vec<_>, _>>()?;
    sort_for_review(&mut results);
    Ok(results)
}

/// Copies the actual frames that differ (or are new) over the expected ones, atomically, and
/// returns what it replaced or added. Frames missing from the actual side are left alone (a
/// reference is never deleted by accepting).
pub(crate) fn accept(
    expected: &Path,
    actual: &Path,
    results: &[PairResult],
) -> std::io::Result<Vec<String>> {
    let mut done = Vec::new();
    for r in results.iter().filter(|r| !r.passed()) {
        if r.missing == Some("actual") {
            continue;
        }
        let bytes = std::fs::read(actual.join(&r.name))?;
        rotviz_output::write_atomically(&expected.join(&r.name), |out| {
            std::io::Write::write_all(out, &bytes)
        })?;
        let what = if r.missing.is_some() {
            "added"
        } else {
            "replaced"
        };
        done.push(format!("{what} {}", expected.join(&r.name).display()));
    }
    Ok(done)
}
