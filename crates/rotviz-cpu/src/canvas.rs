//! The pixels being drawn, kept as a GPU's sRGB target keeps them (premultiplied colour,
//! encoded to sRGB bytes; alpha linear), and every blend worked out in linear light as the
//! GPU's blender works it: coverage from tiny-skia's masks or swash's glyphs, colour here.

use std::sync::OnceLock;

use rotviz_core::figure::Color;
use rotviz_core::image::PixelRect;

/// sRGB-encoded byte to linear light.
fn decode_table() -> &'static [f32; 256] {
    static TABLE: OnceLock<[f32; 256]> = OnceLock::new();
    TABLE.get_or_init(|| {
        std::array::from_fn(|i| {
            let c = i as f32 / 255.0;
            if c <= 0.04045 {
                c / 12.92
            } else {
                ((c + 0.055) / 1.055).powf(2.4)
            }
        })
    })
}

/// Steps of linear light the encoding table holds: fine enough that a step near black
/// (where sRGB is steepest) is a fifth of a byte.
const ENCODE_STEPS: usize = 1 << 14;

/// Linear light (in `ENCODE_STEPS`) to an sRGB-encoded byte, rounded.
fn encode_table() -> &'static [u8] {
    static TABLE: OnceLock<Vec<u8>> = OnceLock::new();
    TABLE.get_or_init(|| {
        (0..=ENCODE_STEPS)
            .map(|i| {
                let c = i as f32 / ENCODE_STEPS as f32;
                let s = if c <= 0.003_130_8 {
                    c * 12.92
                } else {
                    1.055 * c.powf(1.0 / 2.4) - 0.055
                };
                (s * 255.0).round() as u8
            })
            .collect()
    })
}

fn encode(linear: f32) -> u8 {
    encode_table()[(linear.clamp(0.0, 1.0) * ENCODE_STEPS as f32 + 0.5) as usize]
}

/// A colour ready to blend: linear light, straight alpha, and its bytes where it covers a
/// pixel whole.
#[derive(Clone, Copy)]
pub(crate) struct Source {
    linear: [f32; 4],
    opaque: [u8; 4],
}

impl Source {
    pub fn new(linear: [f32; 4]) -> Self {
        let [r, g, b, a] = linear;
        let a = a.clamp(0.0, 1.0);
        Source {
            linear: [r, g, b, a],
            opaque: [encode(r), encode(g), encode(b), 255],
        }
    }
}

/// The drawn part of an image: `part` of the whole, rows of premultiplied RGBA bytes.
pub(crate) struct Canvas {
    pub part: PixelRect,
    pub pixels: Vec<u8>,
    /// The shaded triangles' depth buffer, made when the first is drawn.
    depth: Option<Vec<f32>>,
}

impl Canvas {
    /// `part` filled with `background` (linear, straight alpha).
    pub fn new(part: PixelRect, background: [f32; 4]) -> Self {
        let a = background[3].clamp(0.0, 1.0);
        let pixel = [
            encode(background[0] * a),
            encode(background[1] * a),
            encode(background[2] * a),
            (a * 255.0).round() as u8,
        ];
        Canvas {
            part,
            pixels: pixel.repeat(part.width as usize * part.height as usize),
            depth: None,
        }
    }

    /// One pixel (`x`, `y` of the canvas) covered `coverage` (0–1) by `source`.
    #[inline]
    fn blend(&mut self, x: usize, y: usize, source: &Source, coverage: f32) {
        let at = (y * self.part.width as usize + x) * 4;
        blend_pixel(
            &mut self.pixels[at..at + 4],
            source,
            coverage,
            decode_table(),
        );
    }

    /// A coverage mask `width` wide whose top-left pixel is the canvas's (`left`, `top`),
    /// in `source` (scaled by `opacity`); what falls outside the canvas is left out.
    pub fn blend_mask(
        &mut self,
        mask: &[u8],
        width: usize,
        [left, top]: [i64; 2],
        source: &Source,
        opacity: f32,
    ) {
        if width == 0 {
            return;
        }
        let (cw, ch) = (self.part.width as i64, self.part.height as i64);
        let decode = decode_table();
        let scale = opacity / 255.0;
        for (row, line) in mask.chunks_exact(width).enumerate() {
            let y = top + row as i64;
            if y < 0 || y >= ch {
                continue;
            }
            let start = y as usize * cw as usize * 4;
            let pixels = &mut self.pixels[start..start + cw as usize * 4];
            // Only the covered stretch of the row: a slanted line's box is mostly empty.
            let (Some(first), Some(last)) = (
                line.iter().position(|&c| c != 0),
                line.iter().rposition(|&c| c != 0),
            ) else {
                continue;
            };
            for (col, &c) in line.iter().enumerate().take(last + 1).skip(first) {
                let x = left + col as i64;
                if c == 0 || x < 0 || x >= cw {
                    continue;
                }
                let at = x as usize * 4;
                blend_pixel(&mut pixels[at..at + 4], source, c as f32 * scale, decode);
            }
        }
    }

    /// One segment of a line, `s0` to `s1` (canvas pixels), `half_width` wide each side with
    /// round caps, dashed `(on, off)` from `travelled` pixels along the pattern: each pixel
    /// covered as the GPU's line shader covers it (by its distance to the segment, or to the
    /// nearest dash, half a pixel either side of the edge), over the same quad (a pixel past
    /// the line all round), and blended once per segment as the GPU blends each instance.
    pub fn segment(
        &mut self,
        [s0, s1]: [glam::Vec2; 2],
        half_width: f32,
        dash: Option<(f32, f32, f32)>,
        source: &Source,
    ) {
        let delta = s1 - s0;
        let len = delta.length();
        let d = if len > 1e-6 {
            delta / len
        } else {
            glam::Vec2::X
        };
        let n = d.perp();
        let r = half_width + 1.0;
        if !(s0.is_finite() && s1.is_finite() && r.is_finite()) {
            return;
        }
        let (width, height) = (self.part.width as i64, self.part.height as i64);
        let lo = (s0.min(s1) - r).floor();
        let hi = (s0.max(s1) + r).ceil();
        let (y0, y1) = ((lo.y as i64).max(0), (hi.y as i64).min(height));
        let decode = decode_table();
        for y in y0..y1 {
            let py = y as f32 + 0.5 - s0.y;
            // The quad's row: along ∈ [−r, len + r] and across ∈ [−r, r], each linear in x.
            let mut range = (lo.x.max(0.0), hi.x.min(width as f32));
            for (axis, from, to) in [(d, -r, len + r), (n, -r, r)] {
                let offset = axis.y * py;
                if axis.x.abs() < 1e-9 {
                    if offset < from || offset > to {
                        range = (1.0, 0.0);
                    }
                    continue;
                }
                let (a, b) = ((from - offset) / axis.x, (to - offset) / axis.x);
                range.0 = range.0.max(a.min(b) + s0.x - 0.5);
                range.1 = range.1.min(a.max(b) + s0.x - 0.5);
            }
            if range.1 < range.0 {
                continue;
            }
            let (x0, x1) = (
                (range.0.ceil() as i64).max(0),
                (range.1.floor() as i64 + 1).min(width),
            );
            let row = y as usize * width as usize * 4;
            for x in x0..x1 {
                let rel = glam::Vec2::new(x as f32 + 0.5 - s0.x, py);
                let (along, across) = (rel.dot(d), rel.dot(n));
                let mut gap = (-along).max(along - len).max(0.0);
                if let Some((on, off, travelled)) = dash
                    && on > 0.0
                {
                    let period = on + off;
                    let s = along.clamp(0.0, len) + travelled;
                    let local = s - (s / period).floor() * period;
                    let outside = if local <= on {
                        0.0
                    } else {
                        (local - on).min(period - local)
                    };
                    gap = gap.max(outside);
                }
                let distance = glam::Vec2::new(gap, across).length() - half_width;
                let coverage = (0.5 - distance).clamp(0.0, 1.0);
                if coverage > 0.0 {
                    let at = row + x as usize * 4;
                    blend_pixel(&mut self.pixels[at..at + 4], source, coverage, decode);
                }
            }
        }
    }

    /// `path` (image pixels) filled in an opaque `color` by tiny-skia itself, anti-aliased.
    pub fn fill_opaque(&mut self, path: &tiny_skia::Path, color: Color) {
        let (w, h) = (self.part.width, self.part.height);
        let Some(mut pixmap) = tiny_skia::PixmapMut::from_bytes(&mut self.pixels, w, h) else {
            return;
        };
        let mut paint = tiny_skia::Paint::default();
        let [r, g, b, _] = color.to_rgba8();
        paint.set_color_rgba8(r, g, b, 255);
        paint.anti_alias = true;
        let shift =
            tiny_skia::Transform::from_translate(-(self.part.x as f32), -(self.part.y as f32));
        pixmap.fill_path(path, &paint, tiny_skia::FillRule::Winding, shift, None);
    }

    /// A triangle (canvas pixels) whose colour and depth run linearly between its corners,
    /// filled at pixel centres without anti-aliasing where it is nearer than what the depth
    /// buffer holds, as a GPU fills one sample a pixel: triangles that share an edge cover
    /// each pixel along it once (the top-left rule), so a surface of them shows no seam and a
    /// translucent one no doubled edge.
    pub fn shaded_triangle(
        &mut self,
        points: [glam::Vec2; 3],
        depths: [f32; 3],
        colors: [[f32; 4]; 3],
    ) {
        let [a, mut b, mut c] = points;
        let [ca, mut cb, mut cc] = colors;
        let [da, mut db, mut dc] = depths;
        // One winding on the screen, for the edge functions' signs.
        if (b - a).perp_dot(c - a) > 0.0 {
            std::mem::swap(&mut b, &mut c);
            std::mem::swap(&mut cb, &mut cc);
            std::mem::swap(&mut db, &mut dc);
        }
        let pixels = self.part.width as usize * self.part.height as usize;
        let mut depth = self.depth.take().unwrap_or_else(|| vec![1.0; pixels]);
        let area = (c - a).perp_dot(b - a);
        if area.abs() < 1e-12 || !area.is_finite() {
            return;
        }
        let lo = a.min(b).min(c).floor().max(glam::Vec2::ZERO);
        let hi = a.max(b).max(c).ceil().min(glam::Vec2::new(
            self.part.width as f32,
            self.part.height as f32,
        ));
        // Edge p→q: a pixel centre exactly on it is inside for a top or left edge only.
        let edge = |p: glam::Vec2, q: glam::Vec2, at: glam::Vec2| (at - p).perp_dot(q - p);
        let top_left = |p: glam::Vec2, q: glam::Vec2| {
            let d = q - p;
            (d.y == 0.0 && d.x > 0.0) || d.y < 0.0
        };
        let (tl_bc, tl_ca, tl_ab) = (top_left(b, c), top_left(c, a), top_left(a, b));
        let inside = |w: f32, top_left: bool| w > 0.0 || (w == 0.0 && top_left);
        for y in lo.y as usize..hi.y.max(lo.y) as usize {
            for x in lo.x as usize..hi.x.max(lo.x) as usize {
                let at = glam::Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                let (wa, wb, wc) = (edge(b, c, at), edge(c, a, at), edge(a, b, at));
                if !(inside(wa, tl_bc) && inside(wb, tl_ca) && inside(wc, tl_ab)) {
                    continue;
                }
                let (wa, wb, wc) = (wa / area, wb / area, wc / area);
                let z = da * wa + db * wb + dc * wc;
                let held = &mut depth[y * self.part.width as usize + x];
                // Nearer only, as the GPU's `Less`; NaN never.
                if z.partial_cmp(held) != Some(std::cmp::Ordering::Less) {
                    continue;
                }
                *held = z;
                let mix: [f32; 4] = std::array::from_fn(|i| ca[i] * wa + cb[i] * wb + cc[i] * wc);
                self.blend(x, y, &Source::new(mix), 1.0);
            }
        }
        self.depth = Some(depth);
    }
}

/// A pixel (premultiplied, sRGB-encoded bytes) covered `coverage` (0–1) by `source`, blended
/// in linear light.
#[inline(always)]
fn blend_pixel(pixel: &mut [u8], source: &Source, coverage: f32, decode: &[f32; 256]) {
    let s = coverage * source.linear[3];
    if s >= 1.0 {
        pixel.copy_from_slice(&source.opaque);
        return;
    }
    if s <= 0.0 {
        return;
    }
    let keep = 1.0 - s;
    for c in 0..3 {
        let under = decode[pixel[c] as usize];
        pixel[c] = encode(source.linear[c] * s + under * keep);
    }
    let alpha = s + pixel[3] as f32 / 255.0 * keep;
    pixel[3] = (alpha * 255.0 + 0.5) as u8;
}
