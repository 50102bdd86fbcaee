//! Image comparison: channel differences and the FLIP perceptual error (NVIDIA's reference
//! implementation, through `nv-flip`), a tolerance that decides pass or fail, and the
//! three-panel diff image (expected | FLIP heatmap | actual).

#![deny(missing_docs)]

mod config;
mod formats;
mod html;
mod report;
mod run;

pub use report::DEFAULT_MAX_PIXELS;
pub use run::{DiffError, DiffOutcome, DiffRequest, run};

use image::RgbaImage;
use serde::Serialize;

/// When two images count as the same.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Tolerance {
    /// Fail when the mean FLIP error exceeds this.
    pub flip_mean: f64,
    /// The FLIP level above which a pixel counts as visibly different.
    pub flip_level: f64,
    /// Fail when more pixels than this exceed `flip_level`; `None`: max(8, 0.02 % of pixels).
    pub flip_pixels: Option<u64>,
    /// A pixel "differs" in the channel metrics when a channel differs by more than this.
    pub channel_threshold: u8,
    /// Fail on any difference at all.
    pub exact: bool,
}

impl Default for Tolerance {
    fn default() -> Self {
        Self {
            flip_mean: 0.02,
            flip_level: 0.2,
            flip_pixels: None,
            channel_threshold: 16,
            exact: false,
        }
    }
}

impl Tolerance {
    /// The largest number of pixels allowed over `flip_level` in an image of `pixels` pixels.
    pub fn allowed_flip_pixels(&self, pixels: u64) -> u64 {
        self.flip_pixels.unwrap_or_else(|| 8.max(pixels / 5_000))
    }
}

/// Which test a pair failed, in the order a reviewer wants to see them: what is missing or
/// misshapen first, then visible differences, then differences only an exact test sees.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Criterion {
    /// A frame on one side only.
    Missing,
    /// The images' sizes differ.
    Size,
    /// More pixels than allowed exceed the FLIP level.
    FlipPixels,
    /// The mean FLIP error exceeds its limit.
    FlipMean,
    /// Not identical, with `--exact`.
    Exact,
}

impl Criterion {
    /// The name JSON and JUnit use.
    pub fn name(self) -> &'static str {
        match self {
            Criterion::Missing => "missing",
            Criterion::Size => "size",
            Criterion::FlipPixels => "flip_pixels",
            Criterion::FlipMean => "flip_mean",
            Criterion::Exact => "exact",
        }
    }
}

/// A rectangle of pixels: x, y, width, height.
pub type Rect = [u32; 4];

/// What a comparison measured, and its verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    /// Width of the images compared, pixels.
    pub width: u32,
    /// Height of the images compared, pixels.
    pub height: u32,
    /// Largest difference of any channel (alpha included), 0–255.
    pub max_channel_difference: u8,
    /// Pixels with some channel differing by more than the threshold, and their share.
    pub pixels_over_threshold: u64,
    /// The share of pixels over the channel threshold.
    pub share_over_threshold: f64,
    /// The mean FLIP error over the image.
    pub flip_mean: f64,
    /// The largest FLIP error of a pixel.
    pub flip_max: f64,
    /// Pixels whose FLIP error exceeds the tolerance's level, and how many were allowed.
    pub flip_pixels_over_level: u64,
    /// Pixels over the FLIP level the tolerance allows.
    pub flip_pixels_allowed: u64,
    /// Pixels left out of the comparison by masks.
    pub masked_pixels: u64,
    /// Whether the pair is the same within the tolerance.
    pub passed: bool,
    /// The test that failed (`None` when passed).
    pub failed: Option<Criterion>,
    /// Why it failed, in words.
    pub reason: Option<String>,
}

/// A comparison of two images of the same size.
pub struct Comparison {
    /// What was measured.
    pub metrics: Metrics,
    /// The FLIP error per pixel, row by row.
    pub flip_map: Vec<f32>,
}

/// RGB over white, for FLIP (which has no alpha): a transparent figure is judged as it looks
/// on a white page; alpha differences still count in the channel metrics.
fn rgb_over_white(image: &RgbaImage) -> Vec<u8> {
    let mut out = Vec::with_capacity(image.width() as usize * image.height() as usize * 3);
    for p in image.pixels() {
        let a = p[3] as u32;
        for c in &p.0[..3] {
            out.push(((*c as u32 * a + 255 * (255 - a) + 127) / 255) as u8);
        }
    }
    out
}

impl Metrics {
    /// How far past its limit the failed test is (1 = at the limit); 0 when passed.
    pub fn severity(&self) -> f64 {
        match self.failed {
            None => 0.0,
            Some(Criterion::Missing | Criterion::Size) => f64::INFINITY,
            Some(Criterion::FlipPixels) => {
                self.flip_pixels_over_level as f64 / self.flip_pixels_allowed.max(1) as f64
            }
            Some(Criterion::FlipMean) => self.flip_mean,
            Some(Criterion::Exact) => self.max_channel_difference as f64,
        }
    }
}

/// Compares `actual` with `expected`. Images of different sizes are a difference (a failed
/// comparison with a reason), not an error.
pub fn compare(expected: &RgbaImage, actual: &RgbaImage, tolerance: &Tolerance) -> Comparison {
    compare_masked(expected, actual, tolerance, &[])
}

/// [`compare`], leaving the pixels inside `mask` out: they are taken from `expected` on both
/// sides, so they neither differ nor count.
pub fn compare_masked(
    expected: &RgbaImage,
    actual: &RgbaImage,
    tolerance: &Tolerance,
    mask: &[Rect],
) -> Comparison {
    let (w, h) = expected.dimensions();
    let masked_actual;
    let (actual, masked) = if mask.is_empty() || actual.dimensions() != (w, h) {
        (actual, 0)
    } else {
        let (copy, masked) = with_mask(expected, actual, mask);
        masked_actual = copy;
        (&masked_actual, masked)
    };
    if actual.dimensions() != (w, h) {
        let (aw, ah) = actual.dimensions();
        return Comparison {
            metrics: Metrics {
                width: w,
                height: h,
                max_channel_difference: 255,
                pixels_over_threshold: w as u64 * h as u64,
                share_over_threshold: 1.0,
                flip_mean: 1.0,
                flip_max: 1.0,
                flip_pixels_over_level: w as u64 * h as u64,
                flip_pixels_allowed: tolerance.allowed_flip_pixels(w as u64 * h as u64),
                masked_pixels: 0,
                passed: false,
                failed: Some(Criterion::Size),
                reason: Some(format!("sizes differ: expected {w}×{h}, actual {aw}×{ah}")),
            },
            flip_map: Vec::new(),
        };
    }
    let mut max_channel = 0u8;
    let mut over = 0u64;
    for (a, b) in expected.pixels().zip(actual.pixels()) {
        let d = (0..4).map(|i| a[i].abs_diff(b[i])).max().unwrap_or(0);
        max_channel = max_channel.max(d);
        if d > tolerance.channel_threshold {
            over += 1;
        }
    }
    let pixels = w as u64 * h as u64;
    let flip_map = if max_channel == 0 {
        vec![0.0; pixels as usize]
    } else {
        let reference = nv_flip::FlipImageRgb8::with_data(w, h, &rgb_over_white(expected));
        let test = nv_flip::FlipImageRgb8::with_data(w, h, &rgb_over_white(actual));
        nv_flip::flip(reference, test, nv_flip::DEFAULT_PIXELS_PER_DEGREE).to_vec()
    };
    // Masked pixels are the same on both sides; the mean is over the pixels compared.
    let compared = (pixels - masked).max(1);
    let flip_mean = flip_map.iter().map(|&v| v as f64).sum::<f64>() / compared as f64;
    let flip_max = flip_map.iter().fold(0.0f32, |m, &v| m.max(v)) as f64;
    let flip_over = flip_map
        .iter()
        .filter(|&&v| v as f64 > tolerance.flip_level)
        .count() as u64;
    let allowed = tolerance.allowed_flip_pixels(pixels);
    let (failed, reason) = if flip_over > allowed {
        (
            Some(Criterion::FlipPixels),
            Some(format!(
                "{flip_over} pixels exceed FLIP {} (at most {allowed} allowed)",
                tolerance.flip_level
            )),
        )
    } else if flip_mean > tolerance.flip_mean {
        (
            Some(Criterion::FlipMean),
            Some(format!(
                "FLIP mean {flip_mean:.4} exceeds {}",
                tolerance.flip_mean
            )),
        )
    } else if tolerance.exact && max_channel > 0 {
        (
            Some(Criterion::Exact),
            Some(format!(
                "not identical (exact): largest channel difference {max_channel}"
            )),
        )
    } else {
        (None, None)
    };
    Comparison {
        metrics: Metrics {
            width: w,
            height: h,
            max_channel_difference: max_channel,
            pixels_over_threshold: over,
            share_over_threshold: over as f64 / pixels.max(1) as f64,
            flip_mean,
            flip_max,
            flip_pixels_over_level: flip_over,
            flip_pixels_allowed: allowed,
            masked_pixels: masked,
            passed: failed.is_none(),
            failed,
            reason,
        },
        flip_map,
    }
}

/// `actual` with the pixels inside `mask` (rectangles, clipped to the image) taken from
/// `expected`, so they compare equal; and how many pixels that is.
fn with_mask(expected: &RgbaImage, actual: &RgbaImage, mask: &[Rect]) -> (RgbaImage, u64) {
    let (w, h) = expected.dimensions();
    let mut copy = actual.clone();
    let mut masked = 0u64;
    let mut inside = vec![false; w as usize * h as usize];
    for &[x, y, rw, rh] in mask {
        for yy in y.min(h)..y.saturating_add(rh).min(h) {
            for xx in x.min(w)..x.saturating_add(rw).min(w) {
                let i = yy as usize * w as usize + xx as usize;
                if !inside[i] {
                    inside[i] = true;
                    masked += 1;
                    copy.put_pixel(xx, yy, *expected.get_pixel(xx, yy));
                }
            }
        }
    }
    (copy, masked)
}

/// The FLIP error as a magma heatmap, where the comparison has one (same sizes).
pub fn heatmap(comparison: &Comparison, width: u32, height: u32) -> Option<RgbaImage> {
    (comparison.flip_map.len() == width as usize * height as usize).then(|| {
        RgbaImage::from_fn(width, height, |x, y| {
            image::Rgba(magma(comparison.flip_map[(y * width + x) as usize]))
        })
    })
}

/// Expected | FLIP heatmap (magma) | actual, side by side. For a size mismatch, the two images
/// side by side with an empty middle.
pub fn diff_image(expected: &RgbaImage, actual: &RgbaImage, comparison: &Comparison) -> RgbaImage {
    let (w, h) = expected.dimensions();
    let (aw, ah) = actual.dimensions();
    let mut out = RgbaImage::from_pixel(w * 2 + aw, h.max(ah), image::Rgba([255, 255, 255, 255]));
    image::imageops::overlay(&mut out, expected, 0, 0);
    image::imageops::overlay(&mut out, actual, (2 * w) as i64, 0);
    if comparison.flip_map.len() == (w * h) as usize {
        for (i, &e) in comparison.flip_map.iter().enumerate() {
            let (x, y) = (i as u32 % w, i as u32 / w);
            out.put_pixel(w + x, y, image::Rgba(magma(e)));
        }
    }
    out
}

/// A compact magma colour map (black → purple → orange → pale yellow), for error 0 → 1.
pub(crate) fn magma(value: f32) -> [u8; 4] {
    const STOPS: [[f32; 3]; 5] = [
        [0.0, 0.0, 0.016],
        [0.317, 0.071, 0.486],
        [0.716, 0.215, 0.475],
        [0.987, 0.535, 0.382],
        [0.987, 0.991, 0.750],
    ];
    let x = value.clamp(0.0, 1.0) * 4.0;
    let i = (x.floor() as usize).min(3);
    let f = x - i as f32;
    let c: Vec<u8> = (0..3)
        .map(|k| ((STOPS[i][k] + (STOPS[i + 1][k] - STOPS[i][k]) * f) * 255.0).round() as u8)
        .collect();
    [c[0], c[1], c[2], 255]
}
