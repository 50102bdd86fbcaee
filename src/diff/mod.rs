//! Image comparison: channel differences and the FLIP perceptual error (NVIDIA's reference
//! implementation, through `nv-flip`), a tolerance that decides pass or fail, and the
//! three-panel diff image (expected | FLIP heatmap | actual).

pub mod report;

use image::RgbaImage;
use serde::Serialize;

/// When two images count as the same.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Tolerance {
    /// Fail when the mean FLIP error exceeds this.
    pub flip_mean: f64,
    /// The FLIP level above which a pixel counts as visibly different.
    pub flip_level: f32,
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

/// What a comparison measured, and its verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    pub width: u32,
    pub height: u32,
    /// Largest difference of any channel (alpha included), 0–255.
    pub max_channel_difference: u8,
    /// Pixels with some channel differing by more than the threshold, and their share.
    pub pixels_over_threshold: u64,
    pub share_over_threshold: f64,
    pub flip_mean: f64,
    pub flip_max: f64,
    /// Pixels whose FLIP error exceeds the tolerance's level.
    pub flip_pixels_over_level: u64,
    pub passed: bool,
    /// Why it failed, in words.
    pub reason: Option<String>,
}

/// A comparison of two images of the same size.
pub struct Comparison {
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

/// Compares `actual` with `expected`. Images of different sizes are a difference (a failed
/// comparison with a reason), not an error.
pub fn compare(expected: &RgbaImage, actual: &RgbaImage, tolerance: &Tolerance) -> Comparison {
    let (w, h) = expected.dimensions();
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
                passed: false,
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
    let flip_mean = flip_map.iter().map(|&v| v as f64).sum::<f64>() / pixels.max(1) as f64;
    let flip_max = flip_map.iter().fold(0.0f32, |m, &v| m.max(v)) as f64;
    let flip_over = flip_map
        .iter()
        .filter(|&&v| v > tolerance.flip_level)
        .count() as u64;
    let allowed = tolerance.allowed_flip_pixels(pixels);
    let reason = if tolerance.exact && max_channel > 0 {
        Some(format!(
            "not identical (exact): largest channel difference {max_channel}"
        ))
    } else if flip_mean > tolerance.flip_mean {
        Some(format!(
            "FLIP mean {flip_mean:.4} exceeds {}",
            tolerance.flip_mean
        ))
    } else if flip_over > allowed {
        Some(format!(
            "{flip_over} pixels exceed FLIP {} (at most {allowed} allowed)",
            tolerance.flip_level
        ))
    } else {
        None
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
            passed: reason.is_none(),
            reason,
        },
        flip_map,
    }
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
fn magma(value: f32) -> [u8; 4] {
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
