//! The CPU raster backend: a [`Frame`] resolved by the vector backend into its 2D
//! [`Drawing`] (faces merged per plane, the hidden parts of lines cut exactly), each item's
//! coverage found by tiny-skia's anti-aliasing rasteriser (glyphs by swash, as the GPU's
//! atlas holds them), and blended as the wgpu renderer's sRGB target blends: in linear light,
//! premultiplied. No graphics API, no device: on a machine without a GPU it draws the figure
//! a software Vulkan or GL adapter would, with none of a 3D pipeline's work (a few dozen
//! lines, some faces and text need no depth buffer).
//!
//! Curved surfaces are shaded corner to corner and filled one sample a pixel, as the GPU
//! fills them; flat faces and lines are anti-aliased by coverage. The same frame gives the
//! same bytes on every machine: nothing here depends on the host or on threads.

#![deny(missing_docs)]

mod canvas;
mod text;

use canvas::{Canvas, Source};
use rotviz_core::figure::{Color, Frame, Typeface};
use rotviz_core::image::{DrawnImage, DrawnPixels, Image, PixelRect};
use rotviz_vector::{Drawing, Halo, Item, Layer, PathSegment};
use tiny_skia::{FillRule, LineJoin, Mask, PathBuilder, Stroke, Transform};

/// How far past an item's own extent anti-aliasing may reach, pixels.
const MARGIN: f32 = 2.0;

/// Draws frames on the CPU; keeps the labels it has shaped.
#[derive(Default)]
pub struct Renderer {
    text: text::Text,
}

impl Renderer {
    /// A renderer with nothing drawn yet (its fonts loaded).
    pub fn new() -> Self {
        Self::default()
    }

    /// What draws, in words (manifests record it).
    pub fn description() -> String {
        "tiny-skia 0.11 (CPU, no graphics adapter)".to_string()
    }

    /// The frame at `width`×`height` pixels, the whole image.
    pub fn render(&mut self, frame: &Frame, width: u32, height: u32) -> Image {
        self.draw(frame, width, height).into_image()
    }

    /// The frame at `width`×`height` pixels, as the part of the image that is not background
    /// (premultiplied rows, as the GPU backends read them back).
    pub fn draw(&mut self, frame: &Frame, width: u32, height: u32) -> DrawnImage {
        let drawing = Drawing::for_raster(frame, width.max(1), height.max(1));
        self.draw_drawing(&drawing, frame.background)
    }

    /// A resolved drawing, over `background`.
    pub fn draw_drawing(&mut self, drawing: &Drawing, background: Color) -> DrawnImage {
        let part = self.extent(drawing);
        let canvas = self.fill(drawing, background, part);
        DrawnImage::new(
            drawing.width.max(1),
            drawing.height.max(1),
            part,
            DrawnPixels::Copied(canvas.pixels),
            background.0[3] < 1.0,
        )
    }

    /// The `part` of the drawing, filled.
    fn fill(&mut self, drawing: &Drawing, background: Color, part: PixelRect) -> Canvas {
        let mut under = background.linear();
        if !drawing
            .items
            .iter()
            .any(|(_, item)| matches!(item, Item::Background(_)))
        {
            under[3] = 0.0;
        }
        let mut canvas = Canvas::new(part, under);
        for (layer, item) in &drawing.items {
            self.item(&mut canvas, *layer, item, drawing.typeface);
        }
        canvas
    }

    /// The whole pixels that hold everything but the background, with a margin of background
    /// round them (within the image; at least one pixel).
    fn extent(&mut self, drawing: &Drawing) -> PixelRect {
        let (width, height) = (drawing.width.max(1), drawing.height.max(1));
        let mut bounds = Bounds::default();
        for (_, item) in &drawing.items {
            match item {
                Item::Background(_) => {}
                Item::Polygon { points, edge, .. } => {
                    bounds.add_points(points, MARGIN + edge.unwrap_or(0.0))
                }
                Item::Shaded { points, .. } => bounds.add_points(points, MARGIN),
                Item::Stroke { points, width, .. } => bounds.add_points(points, MARGIN + width),
                Item::Text {
                    text,
                    x,
                    line_middle,
                    size,
                    anchor,
                    halo,
                    ..
                } => {
                    let at = text::Placement {
                        x: *x,
                        middle: *line_middle,
                        size: *size,
                        anchor: *anchor,
                    };
                    let (_, [lo, hi]) = self.text.corner_and_box(text, drawing.typeface, at);
                    let reach = MARGIN + halo.map_or(0.0, |h| h.width);
                    bounds.add_points(&[lo, hi], reach);
                }
                Item::Outline { path, halo, .. } => {
                    let reach = MARGIN + halo.map_or(0.0, |h| h.width);
                    for segment in path {
                        match *segment {
                            PathSegment::Move(a) | PathSegment::Line(a) => {
                                bounds.add_points(&[a], reach)
                            }
                            PathSegment::Quad(c, a) => bounds.add_points(&[c, a], reach),
                            PathSegment::Cubic(c1, c2, a) => bounds.add_points(&[c1, c2, a], reach),
                            PathSegment::Close => {}
                        }
                    }
                }
            }
        }
        bounds.rect(width, height)
    }

    fn item(&mut self, canvas: &mut Canvas, layer: Layer, item: &Item, typeface: Typeface) {
        match item {
            // The canvas starts as the background.
            Item::Background(_) => {}
            // A line's arrowhead: covered as the GPU's line shader covers it.
            Item::Polygon {
                points,
                color,
                alpha,
                edge: None,
            } if layer != Layer::Faces && points.len() == 3 => {
                arrowhead(
                    canvas,
                    [points[0], points[1], points[2]],
                    &source(*color, *alpha),
                );
            }
            // An opaque face: its inside is the colour itself, so tiny-skia fills it straight
            // into the canvas (whole spans at once); only its anti-aliased rim blends, in sRGB,
            // and the box's edges are drawn over it.
            Item::Polygon {
                points,
                color,
                alpha,
                edge: None,
            } if layer == Layer::Faces && *alpha >= 1.0 => {
                let Some(path) = polyline(points, true) else {
                    return;
                };
                canvas.fill_opaque(&path, *color);
            }
            Item::Polygon {
                points,
                color,
                alpha,
                edge,
            } => {
                let Some(path) = polyline(points, true) else {
                    return;
                };
                cover(canvas, &with_rim(path, *edge), &source(*color, *alpha));
            }
            Item::Shaded {
                points,
                depths,
                colors,
            } => {
                let shift = glam::Vec2::new(canvas.part.x as f32, canvas.part.y as f32);
                canvas.shaded_triangle(points.map(|p| p - shift), *depths, *colors);
            }
            Item::Stroke {
                points,
                color,
                alpha,
                width,
                dash,
            } => line(
                canvas,
                points,
                &source(*color, color.0[3] * alpha),
                *width,
                *dash,
            ),
            Item::Text {
                text,
                x,
                line_middle,
                size,
                color,
                anchor,
                halo,
                ..
            } => {
                let at = text::Placement {
                    x: *x,
                    middle: *line_middle,
                    size: *size,
                    anchor: *anchor,
                };
                let (corner, _) = self.text.corner_and_box(text, typeface, at);
                if let Some(halo) = halo {
                    let mask = self
                        .text
                        .mask(text, typeface, *size, corner, 0.5 * halo.width);
                    blend_text(canvas, &mask, halo.color);
                }
                let mask = self.text.mask(text, typeface, *size, corner, 0.0);
                blend_text(canvas, &mask, *color);
            }
            Item::Outline { path, color, halo } => {
                let Some(outline) = outline(path) else {
                    return;
                };
                if let Some(Halo { color: c, width }) = halo {
                    let halo = with_rim(outline.clone(), Some(*width));
                    cover(canvas, &halo, &source(*c, c.0[3]));
                }
                cover(canvas, &[outline], &source(*color, color.0[3]));
            }
        }
    }
}

/// A filled path and, `width` given, its round-joined outline that wide (a face's seamless
/// edge, a math label's halo).
fn with_rim(path: tiny_skia::Path, width: Option<f32>) -> Vec<tiny_skia::Path> {
    let rim = width.and_then(|width| {
        let stroke = Stroke {
            width,
            line_join: LineJoin::Round,
            ..Stroke::default()
        };
        path.stroke(&stroke, 1.0)
    });
    std::iter::once(path).chain(rim).collect()
}

/// A polyline segment by segment, as the GPU draws a line: one instance each, the dash
/// pattern running on from one to the next.
fn line(
    canvas: &mut Canvas,
    points: &[glam::Vec2],
    source: &Source,
    width: f32,
    mut dash: Option<(f32, f32, f32)>,
) {
    let origin = glam::Vec2::new(canvas.part.x as f32, canvas.part.y as f32);
    for pair in points.windows(2) {
        let (s0, s1) = (pair[0] - origin, pair[1] - origin);
        canvas.segment([s0, s1], 0.5 * width, dash, source);
        if let Some((_, _, travelled)) = &mut dash {
            *travelled += (s1 - s0).length();
        }
    }
}

/// The pixels a drawing covers, grown item by item.
struct Bounds {
    min: glam::Vec2,
    max: glam::Vec2,
}

impl Default for Bounds {
    fn default() -> Self {
        Bounds {
            min: glam::Vec2::splat(f32::INFINITY),
            max: glam::Vec2::splat(f32::NEG_INFINITY),
        }
    }
}

impl Bounds {
    fn add_points(&mut self, points: &[glam::Vec2], reach: f32) {
        for &p in points {
            if p.is_finite() {
                self.min = self.min.min(p - reach);
                self.max = self.max.max(p + reach);
            }
        }
    }

    /// Whole pixels within a `width`×`height` image; one pixel where nothing is covered.
    fn rect(&self, width: u32, height: u32) -> PixelRect {
        let one = PixelRect {
            x: 0,
            y: 0,
            width: 1,
            height: 1,
        };
        if self.min.x > self.max.x || self.min.y > self.max.y {
            return one;
        }
        let clamp = |v: f32, limit: u32| v.clamp(0.0, limit as f32) as u32;
        let (x0, y0) = (
            clamp(self.min.x.floor(), width),
            clamp(self.min.y.floor(), height),
        );
        let (x1, y1) = (
            clamp(self.max.x.ceil(), width),
            clamp(self.max.y.ceil(), height),
        );
        if x1 <= x0 || y1 <= y0 {
            return one;
        }
        PixelRect {
            x: x0,
            y: y0,
            width: x1 - x0,
            height: y1 - y0,
        }
    }
}

/// A colour (sRGB, straight) at `alpha`, ready to blend.
fn source(color: Color, alpha: f32) -> Source {
    let [r, g, b, _] = color.linear();
    Source::new([r, g, b, alpha])
}

/// Text's coverage in `color`; glyphs are given whole-pixel places on the image, so the mask
/// is moved into the canvas by whole pixels.
fn blend_text(canvas: &mut Canvas, mask: &text::Mask, color: Color) {
    let at = [
        mask.left - canvas.part.x as i64,
        mask.top - canvas.part.y as i64,
    ];
    let source = source(color, color.0[3]);
    canvas.blend_mask(&mask.coverage, mask.width, at, &source, 1.0);
}

/// The union of `paths`' anti-aliased coverage (image pixels), blended in `source`.
fn cover(canvas: &mut Canvas, paths: &[tiny_skia::Path], source: &Source) {
    let Some(bounds) = paths.iter().map(|p| p.bounds()).reduce(|a, b| {
        tiny_skia::Rect::from_ltrb(
            a.left().min(b.left()),
            a.top().min(b.top()),
            a.right().max(b.right()),
            a.bottom().max(b.bottom()),
        )
        .unwrap_or(a)
    }) else {
        return;
    };
    // The paths' box, in whole canvas pixels, within the canvas.
    let part = canvas.part;
    let x0 = ((bounds.left().floor() - 1.0) as i64 - part.x as i64).max(0);
    let y0 = ((bounds.top().floor() - 1.0) as i64 - part.y as i64).max(0);
    let x1 = ((bounds.right().ceil() + 1.0) as i64 - part.x as i64).min(part.width as i64);
    let y1 = ((bounds.bottom().ceil() + 1.0) as i64 - part.y as i64).min(part.height as i64);
    if x1 <= x0 || y1 <= y0 {
        return;
    }
    let Some(mut mask) = Mask::new((x1 - x0) as u32, (y1 - y0) as u32) else {
        return;
    };
    let shift = Transform::from_translate(
        -((x0 + part.x as i64) as f32),
        -((y0 + part.y as i64) as f32),
    );
    for path in paths {
        mask.fill_path(path, FillRule::Winding, true, shift);
    }
    canvas.blend_mask(mask.data(), (x1 - x0) as usize, [x0, y0], source, 1.0);
}

/// An arrowhead (its tip, then the base's two corners), each pixel covered as the GPU's line
/// shader covers it: by the signed distance to the triangle, half a pixel either side of its
/// edges. (That distance is the larger of the distances to the slanted sides' lines and to
/// the back, so beyond the sharp tip coverage fades over a little more than a pixel, as the
/// GPU draws it.)
fn arrowhead(canvas: &mut Canvas, [tip, left, right]: [glam::Vec2; 3], source: &Source) {
    let base = 0.5 * (left + right);
    let (l, w) = ((tip - base).length(), 0.5 * (left - right).length());
    let Some(d) = (tip - base).try_normalize() else {
        return;
    };
    let n = d.perp();
    let norm = (l * l + w * w).sqrt();
    if !(norm > 0.0 && tip.is_finite()) {
        return;
    }
    // The GPU's quad: from a pixel behind the base to a pixel past the tip, a pixel wider.
    let corners = [
        tip + d + n * (w + 1.0),
        tip + d - n * (w + 1.0),
        tip - d * (l + 1.0) + n * (w + 1.0),
        tip - d * (l + 1.0) - n * (w + 1.0),
    ];
    let origin = glam::Vec2::new(canvas.part.x as f32, canvas.part.y as f32);
    let lo = corners.iter().fold(glam::Vec2::INFINITY, |a, &c| a.min(c)) - origin;
    let hi = corners
        .iter()
        .fold(glam::Vec2::NEG_INFINITY, |a, &c| a.max(c))
        - origin;
    let (x0, y0) = (lo.x.floor().max(0.0) as i64, lo.y.floor().max(0.0) as i64);
    let x1 = (hi.x.ceil() as i64).min(canvas.part.width as i64);
    let y1 = (hi.y.ceil() as i64).min(canvas.part.height as i64);
    if x1 <= x0 || y1 <= y0 {
        return;
    }
    let width = (x1 - x0) as usize;
    let mut mask = vec![0u8; width * (y1 - y0) as usize];
    for y in y0..y1 {
        for x in x0..x1 {
            let p = glam::Vec2::new(x as f32 + 0.5, y as f32 + 0.5) + origin;
            let rel = p - tip;
            let (along, across) = (rel.dot(d), rel.dot(n));
            let slanted = (across.abs() * l + along * w) / norm;
            let distance = slanted.max(-l - along);
            let coverage = (0.5 - distance).clamp(0.0, 1.0);
            mask[(y - y0) as usize * width + (x - x0) as usize] = (coverage * 255.0).round() as u8;
        }
    }
    canvas.blend_mask(&mask, width, [x0, y0], source, 1.0);
}

/// A polyline (or, `closed`, a polygon) as a path; `None` for fewer than two points or any
/// that is not finite.
fn polyline(points: &[glam::Vec2], closed: bool) -> Option<tiny_skia::Path> {
    if points.len() < 2 || !points.iter().all(|p| p.is_finite()) {
        return None;
    }
    let mut builder = PathBuilder::with_capacity(points.len() + 1, points.len());
    builder.move_to(points[0].x, points[0].y);
    for p in &points[1..] {
        builder.line_to(p.x, p.y);
    }
    if closed {
        builder.close();
    }
    builder.finish()
}

fn outline(path: &[PathSegment]) -> Option<tiny_skia::Path> {
    let mut builder = PathBuilder::new();
    for segment in path {
        match *segment {
            PathSegment::Move(a) => builder.move_to(a.x, a.y),
            PathSegment::Line(a) => builder.line_to(a.x, a.y),
            PathSegment::Quad(c, a) => builder.quad_to(c.x, c.y, a.x, a.y),
            PathSegment::Cubic(c1, c2, a) => builder.cubic_to(c1.x, c1.y, c2.x, c2.y, a.x, a.y),
            PathSegment::Close => builder.close(),
        }
    }
    builder.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;
    use rotviz_vector::{Anchor, Layer};

    fn sample() -> Drawing {
        let grey = Color([0.3, 0.3, 0.35, 1.0]);
        Drawing {
            width: 200,
            height: 120,
            typeface: Typeface::Sans,
            items: vec![
                (
                    Layer::Background,
                    Item::Background(Color([1.0, 1.0, 0.95, 1.0])),
                ),
                (
                    Layer::Faces,
                    Item::Polygon {
                        points: vec![
                            Vec2::new(60.0, 30.0),
                            Vec2::new(120.0, 40.0),
                            Vec2::new(90.0, 80.0),
                        ],
                        color: Color([0.8, 0.7, 0.6, 1.0]),
                        alpha: 1.0,
                        edge: None,
                    },
                ),
                (
                    Layer::Visible,
                    Item::Stroke {
                        points: vec![Vec2::new(50.0, 90.0), Vec2::new(140.0, 60.0)],
                        color: grey,
                        alpha: 0.5,
                        width: 3.0,
                        dash: Some((6.0, 4.0, 1.0)),
                    },
                ),
                (
                    Layer::Text,
                    Item::Text {
                        text: "θ′".into(),
                        x: 100.0,
                        baseline: 100.0,
                        line_middle: 96.0,
                        size: 14.0,
                        color: grey,
                        anchor: Anchor::Middle,
                        halo: Some(Halo {
                            color: Color([1.0, 1.0, 0.95, 1.0]),
                            width: 3.0,
                        }),
                    },
                ),
            ],
        }
    }

    #[test]
    fn the_drawn_part_is_the_whole_image_cut_to_what_is_not_background() {
        let drawing = sample();
        let mut renderer = Renderer::new();
        let whole = renderer
            .fill(
                &drawing,
                Color([1.0, 1.0, 0.95, 1.0]),
                PixelRect::full(200, 120),
            )
            .pixels;
        let drawn = renderer.draw_drawing(&drawing, Color([1.0, 1.0, 0.95, 1.0]));
        let part = drawn.drawn();
        assert!(part.width < 200 && part.height < 120, "{part:?}");
        assert_eq!(drawn.into_image().pixels, whole);
        // Text is drawn: ink below the triangle, round the label's anchor.
        let ink = (92..108)
            .flat_map(|x| (88..104).map(move |y| (x, y)))
            .filter(|&(x, y)| whole[(y * 200 + x) * 4] < 128)
            .count();
        assert!(ink > 10, "{ink} dark pixels where the label is");
    }

    #[test]
    fn nothing_but_background_is_one_pixel_of_it() {
        let mut drawing = sample();
        drawing.items.truncate(1);
        let drawn = Renderer::new().draw_drawing(&drawing, Color([1.0, 1.0, 0.95, 1.0]));
        assert_eq!(
            drawn.drawn(),
            PixelRect {
                x: 0,
                y: 0,
                width: 1,
                height: 1
            }
        );
        let image = drawn.into_image();
        assert_eq!(&image.pixels[..4], &[255, 255, 242, 255]);
        assert!(image.pixels.chunks(4).all(|p| p == [255, 255, 242, 255]));
    }
}
