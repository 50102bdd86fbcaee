//! Offscreen rendering of a [`Frame`](rotviz_core::figure::Frame) with wgpu: the body's faces (lit, depth-writing), then
//! lines in three passes by depth test — visible (≤), hidden behind the body (>, drawn dashed
//! or faded) and always-shown — then labels with glyphon, into a multisampled sRGB target that
//! is resolved and read back as RGBA8.

#![deny(missing_docs)]

mod backend;
mod drawn;
mod gpu;
mod text;

use glam::{Mat4, Vec3};

pub use backend::{Backend, software_only};
pub use gpu::{AnotherDevice, PendingImage, Renderer};
pub use rotviz_core::image::{DrawnImage, Image, PixelRect};

use rotviz_core::figure::{Hidden, ScreenLine, pixel_projector};

/// Why rendering cannot go on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RenderError {
    #[error(
        "no graphics adapter found ({tried}). Without a GPU, install Mesa's software renderers: \
         `apt-get install -y libegl1 libgl1-mesa-dri` (llvmpipe, GL) or \
         `apt-get install -y mesa-vulkan-drivers libvulkan1` (lavapipe, Vulkan); or choose \
         the CPU backend (`cpu`), which needs neither"
    )]
    /// No adapter of the APIs tried opened.
    NoAdapter {
        /// The APIs tried, in words.
        tried: String,
    },
    /// The device could not be opened, or failed while drawing.
    #[error("could not open the graphics device: {0}")]
    Device(String),
    /// The image is larger than the adapter's textures.
    #[error("{width}×{height} exceeds this adapter's texture limit of {limit} pixels a side")]
    TooLarge {
        /// The image's width asked for.
        width: u32,
        /// The image's height asked for.
        height: u32,
        /// The adapter's largest texture side.
        limit: u32,
    },
    /// A backend name that is not auto, vulkan, gl or cpu.
    #[error("unknown backend {0:?} (expected auto, vulkan, gl or cpu)")]
    UnknownBackend(String),
    /// The frame could not be read back from the device.
    #[error("reading the image back failed: {0}")]
    Readback(String),
    /// The labels could not be laid out or drawn.
    #[error("text layout failed: {0}")]
    Text(String),
}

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

/// Projects to pixels on the CPU (the same matrix the shader uses) so that dash patterns run on
/// continuously along polylines and arrowheads can be cut out of the line's end.
pub(crate) fn tessellate_lines<'a>(
    lines: impl IntoIterator<Item = &'a rotviz_core::figure::Line>,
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

/// Drawn parts are rounded up to whole steps of this many pixels, so that a sequence's frames
/// share a few target sizes instead of making new targets every frame.
pub(crate) const CROP_STEP: u32 = 64;

/// The drawn rectangle grown to whole [`CROP_STEP`]s (within the image), moved back inside
/// the image where it grew past its edge: still holding everything, and one of few sizes.
pub(crate) fn crop_size(drawn: PixelRect, width: u32, height: u32) -> PixelRect {
    let grow = |start: u32, size: u32, limit: u32| {
        let size = size
            .div_ceil(CROP_STEP)
            .saturating_mul(CROP_STEP)
            .min(limit);
        (start.min(limit - size), size)
    };
    let (x, w) = grow(drawn.x, drawn.width, width);
    let (y, h) = grow(drawn.y, drawn.height, height);
    PixelRect {
        x,
        y,
        width: w,
        height: h,
    }
}

/// How far past what a primitive covers (by the CPU's projection) its drawing may reach: the
/// GPU projects in its own f32 arithmetic and anti-aliases edges over a pixel.
const BOUNDS_MARGIN: f32 = 2.0;

/// The pixels a frame can touch, grown primitive by primitive: everything outside is
/// background, so a software adapter need neither draw nor read it back. Conservative by
/// construction; anything it cannot bound (a point behind the eye) makes it the whole image.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PixelBounds {
    min: glam::Vec2,
    max: glam::Vec2,
    unbounded: bool,
}

impl Default for PixelBounds {
    fn default() -> Self {
        PixelBounds {
            min: glam::Vec2::splat(f32::INFINITY),
            max: glam::Vec2::splat(f32::NEG_INFINITY),
            unbounded: false,
        }
    }
}

impl PixelBounds {
    /// A box from `min` to `max`, in pixels.
    pub fn add_box(&mut self, min: glam::Vec2, max: glam::Vec2) {
        if !(min.is_finite() && max.is_finite()) {
            self.unbounded = true;
            return;
        }
        self.min = self.min.min(min);
        self.max = self.max.max(max);
    }

    /// A disc of `radius` pixels about `centre`.
    pub fn add_disc(&mut self, centre: glam::Vec2, radius: f32) {
        self.add_box(centre - radius, centre + radius);
    }

    /// A world point through `view_proj`, with `radius` pixels about it; `None` (and the
    /// bounds become the whole image) where the point is not in front of the eye.
    pub fn add_world(
        &mut self,
        view_proj: Mat4,
        width: u32,
        height: u32,
        p: Vec3,
        radius: f32,
    ) -> Option<glam::Vec2> {
        let c = view_proj * p.extend(1.0);
        // The line shader divides by w itself; near zero the quad it builds is unbounded.
        if !(c.w > 1e-6 && c.is_finite()) {
            self.unbounded = true;
            return None;
        }
        let px = glam::Vec2::new(
            (c.x / c.w * 0.5 + 0.5) * width as f32,
            (0.5 - c.y / c.w * 0.5) * height as f32,
        );
        self.add_disc(px, radius);
        Some(px)
    }

    /// What the line shader's quads can cover: a segment's capsule (half width + 1 px of
    /// anti-aliasing round both ends, the quad's corners at √2 of that) or an arrowhead's
    /// triangle (length + 1 back from the tip, half-width + 1 across).
    pub fn add_segments(
        &mut self,
        segments: &[SegmentInstance],
        view_proj: Mat4,
        width: u32,
        height: u32,
    ) {
        for s in segments {
            let reach = if s.shape[0] < 0.5 {
                std::f32::consts::SQRT_2 * (s.style[0] + 1.0)
            } else {
                s.shape[1] + s.shape[2] + 2.0
            };
            self.add_world(view_proj, width, height, s.p0.into(), reach);
            self.add_world(view_proj, width, height, s.p1.into(), reach);
            if self.unbounded {
                return;
            }
        }
    }

    /// The whole pixels that hold the bounds and a margin, within a `width`×`height` image; at
    /// least one pixel, so that a frame with nothing on it still reads its background.
    pub fn rect(&self, width: u32, height: u32) -> PixelRect {
        if self.unbounded {
            return PixelRect::full(width, height);
        }
        if self.min.x > self.max.x || self.min.y > self.max.y {
            return PixelRect {
                x: 0,
                y: 0,
                width: 1.min(width),
                height: 1.min(height),
            };
        }
        let clamp = |v: f32, limit: u32| v.clamp(0.0, limit as f32) as u32;
        let x0 = clamp((self.min.x - BOUNDS_MARGIN).floor(), width);
        let y0 = clamp((self.min.y - BOUNDS_MARGIN).floor(), height);
        let x1 = clamp((self.max.x + BOUNDS_MARGIN).ceil(), width);
        let y1 = clamp((self.max.y + BOUNDS_MARGIN).ceil(), height);
        if x1 <= x0 || y1 <= y0 {
            // All of it off the image.
            return PixelRect {
                x: 0,
                y: 0,
                width: 1.min(width),
                height: 1.min(height),
            };
        }
        PixelRect {
            x: x0,
            y: y0,
            width: x1 - x0,
            height: y1 - y0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec4;

    #[test]
    fn bounds_hold_their_primitives_and_give_up_behind_the_eye() {
        let mut b = PixelBounds::default();
        // Nothing drawn: one pixel, to read the background from.
        assert_eq!(
            b.rect(100, 50),
            PixelRect {
                x: 0,
                y: 0,
                width: 1,
                height: 1
            }
        );
        b.add_disc(glam::Vec2::new(40.0, 20.0), 3.0);
        b.add_box(glam::Vec2::new(50.0, 10.0), glam::Vec2::new(60.5, 12.0));
        // 37…60.5 by 10…23, and the margin.
        assert_eq!(
            b.rect(100, 50),
            PixelRect {
                x: 35,
                y: 8,
                width: 28,
                height: 17
            }
        );
        // Clamped to the image.
        b.add_disc(glam::Vec2::new(99.0, 49.0), 5.0);
        assert_eq!(
            b.rect(100, 50),
            PixelRect {
                x: 35,
                y: 8,
                width: 65,
                height: 42
            }
        );
        // A point behind the eye could reach anywhere.
        // w = −z: the eye looks down −z.
        let proj = Mat4::from_cols(Vec4::X, Vec4::Y, Vec4::ZERO, Vec4::new(0.0, 0.0, -1.0, 0.0));
        assert!(
            b.add_world(proj, 100, 50, Vec3::new(0.0, 0.0, 1.0), 1.0)
                .is_none()
        );
        assert!(b.rect(100, 50).is_full(100, 50));
    }
}
