//! From a [`Frame`](super::Frame) to pixels: the projection both drawings of a frame use, and
//! a line's and a label's sizes in pixels of an image of a given height. The raster and the
//! vector backends both take these from here, so that the two drawings of one frame agree.

use glam::{Mat4, Vec3, Vec4};

use super::{Caption, Dash, Hidden, Label, Line};

/// The image height at which a figure's sizes are given: widths, dashes, label and caption
/// sizes, label offsets and overlay coordinates are pixels of a 720-line image, scaled with
/// the image's height.
pub const REFERENCE_HEIGHT: f32 = 720.0;

/// Narrowest line, shortest dash and gap, in pixels, whatever the image size.
pub(crate) const MIN_LINE_WIDTH: f32 = 1.0;
pub(crate) const MIN_DASH: f32 = 3.0;
pub(crate) const MIN_GAP: f32 = 2.5;

/// The matrix that takes a [`Frame::overlay`](super::Frame::overlay) point (pixels at 720 lines, from the top-left)
/// to clip space, in front of everything.
pub fn overlay_projection(width: u32, height: u32) -> Mat4 {
    let per_pixel = height as f32 / REFERENCE_HEIGHT;
    let (sx, sy) = (2.0 * per_pixel / width as f32, 2.0 / REFERENCE_HEIGHT);
    Mat4::from_cols(
        Vec4::new(sx, 0.0, 0.0, 0.0),
        Vec4::new(0.0, -sy, 0.0, 0.0),
        Vec4::new(0.0, 0.0, 0.0, 0.0),
        Vec4::new(-1.0, 1.0, 0.5, 1.0),
    )
}

/// World to pixels (from the image's top-left, y down) through the matrix the shaders use.
pub fn pixel_projector(view_proj: Mat4, width: u32, height: u32) -> impl Fn(Vec3) -> glam::Vec2 {
    move |p: Vec3| {
        let c = view_proj * Vec4::new(p.x, p.y, p.z, 1.0);
        let w = if c.w.abs() < 1e-9 { 1e-9 } else { c.w };
        glam::Vec2::new(
            (c.x / w * 0.5 + 0.5) * width as f32,
            (0.5 - c.y / w * 0.5) * height as f32,
        )
    }
}

/// A line's widths, dashes and arrowhead in pixels of an image `height` pixels tall, and its
/// points with the last one pulled back into the arrowhead: what both drawings of a line share.
pub struct ScreenLine {
    /// The points to stroke (the last one stops short of an arrowhead's tip).
    pub points: Vec<Vec3>,
    /// Half the drawn width, pixels.
    pub half_width: f32,
    /// The arrowhead at the line's real end: length and half-width in pixels.
    pub arrow: Option<(f32, f32)>,
    /// The line's own dash (on, off) in pixels.
    pub dash: Option<(f32, f32)>,
    /// The dash of its hidden parts, where those are dashed.
    pub hidden_dash: Option<(f32, f32)>,
}

impl ScreenLine {
    /// `line` on an image `height` pixels high, its points projected by `to_px`.
    pub fn new(line: &Line, height: u32, to_px: &dyn Fn(Vec3) -> glam::Vec2) -> Self {
        let scale = height as f32 / REFERENCE_HEIGHT;
        let mut points = line.points.clone();
        // Small images scale widths and dashes down, but never below what still reads as a
        // line or a dash.
        let half_width = 0.5 * (line.width * scale).max(MIN_LINE_WIDTH);
        let arrow = line.arrow.map(|(l, w)| (l * scale, w * scale));
        // Stop the line short of the arrowhead's tip so its round cap stays inside the head.
        if let (Some((length, _)), n @ 2..) = (arrow, points.len()) {
            let (a, b) = (points[n - 2], points[n - 1]);
            let pixels = (to_px(b) - to_px(a)).length();
            if pixels > 1e-3 {
                let cut = (0.7 * length / pixels).min(1.0);
                points[n - 1] = b + (a - b) * cut;
            }
        }
        let dash_px = |d: Dash| ((d.on * scale).max(MIN_DASH), (d.off * scale).max(MIN_GAP));
        let dash = line.dash.map(dash_px);
        let hidden_dash = match line.hidden {
            // A line that is dashed anyway keeps its own pattern when hidden.
            Hidden::Dashed { dash: hidden, .. } => dash.or(Some(dash_px(hidden))),
            _ => dash,
        };
        ScreenLine {
            points,
            half_width,
            arrow,
            dash,
            hidden_dash,
        }
    }
}

/// Where a label's text is centred, in pixels, and its font size in pixels; `None` behind the
/// eye.
pub fn label_placement(
    label: &Label,
    view_proj: Mat4,
    width: u32,
    height: u32,
) -> Option<(glam::Vec2, f32)> {
    let scale = height as f32 / REFERENCE_HEIGHT;
    // Below about 8 px no letter reads; small images keep that much.
    let size = (label.size * scale).max(8.0);
    let c = view_proj * Vec4::new(label.anchor.x, label.anchor.y, label.anchor.z, 1.0);
    if c.w <= 0.0 {
        return None;
    }
    let x = (c.x / c.w * 0.5 + 0.5) * width as f32 + label.offset[0] * (size / label.size);
    let y = (0.5 - c.y / c.w * 0.5) * height as f32 + label.offset[1] * (size / label.size);
    Some((glam::Vec2::new(x, y), size))
}

/// A caption's font size in pixels for an image `height` pixels tall.
pub fn caption_size(caption: &Caption, height: u32) -> f32 {
    (caption.size * height as f32 / REFERENCE_HEIGHT).max(8.0)
}
