//! Offscreen rendering of a [`Frame`] with wgpu: the body's faces (lit, depth-writing), then
//! lines in three passes by depth test — visible (≤), hidden behind the body (>, drawn dashed
//! or faded) and always-shown — then labels with glyphon, into a multisampled sRGB target that
//! is resolved and read back as RGBA8.

mod gpu;
mod text;

use glam::{Mat4, Vec3, Vec4};

pub use gpu::{Backend, PendingImage, Renderer};

use crate::figure::Hidden;

/// Why rendering cannot go on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RenderError {
    #[error(
        "no graphics adapter found ({tried}). Without a GPU, install Mesa's software renderers: \
         `apt-get install -y libegl1 libgl1-mesa-dri` (llvmpipe, GL) or \
         `apt-get install -y mesa-vulkan-drivers libvulkan1` (lavapipe, Vulkan)"
    )]
    NoAdapter { tried: String },
    #[error("could not open the graphics device: {0}")]
    Device(String),
    #[error("{width}×{height} exceeds this adapter's texture limit of {limit} pixels a side")]
    TooLarge { width: u32, height: u32, limit: u32 },
    #[error("unknown backend {0:?} (expected auto, vulkan or gl)")]
    UnknownBackend(String),
    #[error("reading the image back failed: {0}")]
    Readback(String),
    #[error("text layout failed: {0}")]
    Text(String),
}

/// An RGBA8 image, rows top to bottom, straight (not premultiplied) alpha.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<u8>,
}

/// Narrowest line, shortest dash and gap, in pixels, whatever the image size.
const MIN_LINE_WIDTH: f32 = 1.0;
const MIN_DASH: f32 = 3.0;
const MIN_GAP: f32 = 2.5;

/// One line-segment (or arrowhead) instance, as the line shader reads it.
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct SegmentInstance {
    p0: [f32; 3],
    p1: [f32; 3],
    color: [f32; 4],
    style: [f32; 4],
    shape: [f32; 4],
}

/// Line instances sorted into the three depth passes.
#[derive(Default)]
pub(crate) struct LinePasses {
    pub visible: Vec<SegmentInstance>,
    pub hidden: Vec<SegmentInstance>,
    pub always: Vec<SegmentInstance>,
}

/// The matrix that takes a [`Frame::overlay`] point (pixels at 720 lines, from the top-left)
/// to clip space, in front of everything.
pub(crate) fn overlay_projection(width: u32, height: u32) -> Mat4 {
    let per_pixel = height as f32 / 720.0;
    let (sx, sy) = (2.0 * per_pixel / width as f32, 2.0 / 720.0);
    Mat4::from_cols(
        Vec4::new(sx, 0.0, 0.0, 0.0),
        Vec4::new(0.0, -sy, 0.0, 0.0),
        Vec4::new(0.0, 0.0, 0.0, 0.0),
        Vec4::new(-1.0, 1.0, 0.5, 1.0),
    )
}

/// World to pixels (from the image's top-left, y down) through the matrix the shaders use.
pub(crate) fn pixel_projector(
    view_proj: Mat4,
    width: u32,
    height: u32,
) -> impl Fn(Vec3) -> glam::Vec2 {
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
pub(crate) struct ScreenLine {
    /// The points to stroke (the last one stops short of an arrowhead's tip).
    pub points: Vec<Vec3>,
    pub half_width: f32,
    /// The arrowhead at the line's real end: length and half-width in pixels.
    pub arrow: Option<(f32, f32)>,
    /// The line's own dash (on, off) in pixels.
    pub dash: Option<(f32, f32)>,
    /// The dash of its hidden parts, where those are dashed.
    pub hidden_dash: Option<(f32, f32)>,
}

impl ScreenLine {
    pub fn new(
        line: &crate::figure::Line,
        height: u32,
        to_px: &dyn Fn(Vec3) -> glam::Vec2,
    ) -> Self {
        let scale = height as f32 / 720.0;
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
        let dash_px =
            |d: crate::figure::Dash| ((d.on * scale).max(MIN_DASH), (d.off * scale).max(MIN_GAP));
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
pub(crate) fn label_placement(
    label: &crate::figure::Label,
    view_proj: Mat4,
    width: u32,
    height: u32,
) -> Option<(glam::Vec2, f32)> {
    let scale = height as f32 / 720.0;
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
pub(crate) fn caption_size(caption: &crate::figure::Caption, height: u32) -> f32 {
    (caption.size * height as f32 / 720.0).max(8.0)
}

/// Projects to pixels on the CPU (the same matrix the shader uses) so that dash patterns run on
/// continuously along polylines and arrowheads can be cut out of the line's end.
pub(crate) fn tessellate_lines(
    lines: &[crate::figure::Line],
    view_proj: Mat4,
    width: u32,
    height: u32,
) -> LinePasses {
    let to_px = pixel_projector(view_proj, width, height);
    let mut passes = LinePasses::default();
    for line in lines {
        if line.points.len() < 2 {
            continue;
        }
        let ScreenLine {
            points,
            half_width,
            arrow,
            dash,
            hidden_dash,
        } = ScreenLine::new(line, height, &to_px);
        let emit = |style_dash: Option<(f32, f32)>, alpha: f32, out: &mut Vec<SegmentInstance>| {
            let mut color = line.color.linear();
            color[3] *= alpha;
            let mut travelled = 0.0;
            for pair in points.windows(2) {
                let (on, off) = style_dash.unwrap_or((0.0, 0.0));
                out.push(SegmentInstance {
                    p0: pair[0].into(),
                    p1: pair[1].into(),
                    color,
                    style: [half_width, on, off, travelled],
                    shape: [0.0; 4],
                });
                travelled += (to_px(pair[1]) - to_px(pair[0])).length();
            }
            if let Some((length, half)) = arrow {
                let n = line.points.len();
                out.push(SegmentInstance {
                    p0: line.points[n - 2].into(),
                    p1: line.points[n - 1].into(),
                    color,
                    style: [half_width, 0.0, 0.0, 0.0],
                    shape: [1.0, length, half, 0.0],
                });
            }
        };
        match line.hidden {
            Hidden::Shown => emit(dash, 1.0, &mut passes.always),
            Hidden::Omitted => emit(dash, 1.0, &mut passes.visible),
            Hidden::Faded { opacity } | Hidden::Dashed { opacity, .. } => {
                emit(dash, 1.0, &mut passes.visible);
                emit(hidden_dash, opacity, &mut passes.hidden);
            }
        }
    }
    passes
}
