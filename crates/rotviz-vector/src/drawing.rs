//! A [`Frame`] resolved into a flat list of 2D items in pixels, in drawing order: the body's
//! front faces as filled polygons, every line split exactly into its visible and hidden parts,
//! arrowheads as triangles, labels as text. The SVG writer prints it; the CPU rasteriser
//! (rotviz-cpu) fills it; neither needs to know about depth.
//!
//! The order is the raster renderer's: background, faces, the visible parts of lines, their
//! hidden parts (over the faces, in the hidden style), lines shown through everything, the
//! flat overlay, then text.

use glam::{DVec3, Vec2, Vec3};

use super::hidden::Occluders;
use rotviz_core::figure::{
    Color, Frame, Hidden, MathText, Mesh, REFERENCE_HEIGHT, ScreenLine, Typeface, caption_size,
    convex_hull, label_placement, overlay_projection, pixel_projector,
};

/// Pieces of a line shorter than this (pixels) take the visibility of their neighbours: they
/// come from faces that meet at the line, not from anything a reader could see.
const SHORTEST_PIECE: f32 = 0.05;

/// Which part of the figure an item belongs to (the SVG's groups), in drawing order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Layer {
    /// The background's fill.
    Background,
    /// The bodies' faces.
    Faces,
    /// Lines where nothing hides them.
    Visible,
    /// The parts of lines behind a body, in their hidden style.
    Hidden,
    /// Lines drawn through everything.
    Shown,
    /// The flat overlay (panels).
    Overlay,
    /// Labels and captions.
    Text,
}

/// Where a line of text sits against its `x`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Anchor {
    /// `x` is the text's left end.
    Start,
    /// `x` is the text's middle.
    Middle,
}

/// A halo round text: the background's colour, stroked `width` pixels wide beneath the glyphs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Halo {
    /// The halo's colour.
    pub color: Color,
    /// The stroke's whole width, pixels.
    pub width: f32,
}

/// One thing drawn, in pixels from the image's top-left.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    /// The whole image in one colour (straight alpha in the colour).
    Background(Color),
    /// A closed polygon filled in `color` at `alpha` (the colour's own alpha is not used);
    /// `edge`: also stroked that wide in the same colour, so that neighbours leave no seam.
    Polygon {
        /// The outline, closed back to its first point.
        points: Vec<Vec2>,
        /// The fill's colour.
        color: Color,
        /// The fill's opacity.
        alpha: f32,
        /// A stroke of the fill's colour round it, this wide (pixels).
        edge: Option<f32>,
    },
    /// An open polyline stroked with round caps and joins.
    Stroke {
        /// The points, pixels.
        points: Vec<Vec2>,
        /// The colour (its alpha times `alpha` is the stroke's opacity).
        color: Color,
        /// Opacity on top of the colour's.
        alpha: f32,
        /// The stroke's width, pixels.
        width: f32,
        /// Dashes (on, off, pixels) and how far along the pattern the polyline starts.
        dash: Option<(f32, f32, f32)>,
    },
    /// A line of text in the figure's typeface.
    Text {
        /// The text.
        text: String,
        /// Its anchor point's x, pixels.
        x: f32,
        /// Its baseline, pixels.
        baseline: f32,
        /// The middle of its line (1.2 sizes tall), pixels: where a raster layout that sets the
        /// line from its top places it.
        line_middle: f32,
        /// Font size, pixels.
        size: f32,
        /// The colour (with its alpha).
        color: Color,
        /// Where `x` lies on the line.
        anchor: Anchor,
        /// The halo beneath, if any.
        halo: Option<Halo>,
    },
    /// A triangle of a curved surface, each corner its own colour (linear light, straight
    /// alpha), blended across it as a GPU shades: only in [`Drawing::for_raster`].
    Shaded {
        /// The corners, pixels.
        points: [Vec2; 3],
        /// The corners' depths, 0 (near) to 1 (far), as the GPU's depth buffer holds them:
        /// shaded triangles hide one another where they overlap (translucent surfaces one
        /// inside another).
        depths: [f32; 3],
        /// The corners' colours, linear RGBA.
        colors: [[f32; 4]; 3],
    },
    /// A math label's outline, filled (paths: no math font needed).
    Outline {
        /// The outline, pixels.
        path: Vec<PathSegment>,
        /// The colour (with its alpha).
        color: Color,
        /// The halo beneath, if any.
        halo: Option<Halo>,
    },
}

/// One step of an outline, in pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PathSegment {
    /// Starts a contour.
    Move(Vec2),
    /// A straight line.
    Line(Vec2),
    /// A quadratic curve: control point, end.
    Quad(Vec2, Vec2),
    /// A cubic curve: two control points, end.
    Cubic(Vec2, Vec2, Vec2),
    /// Closes the contour.
    Close,
}

/// A frame drawn at `width`×`height` pixels, as a flat list of items in drawing order.
#[derive(Debug, Clone, PartialEq)]
pub struct Drawing {
    /// The image's width, pixels.
    pub width: u32,
    /// The image's height, pixels.
    pub height: u32,
    /// The face of all its text.
    pub typeface: Typeface,
    /// What is drawn, in order, each with its layer (layers never interleave).
    pub items: Vec<(Layer, Item)>,
}

/// How a curved surface is drawn.
#[derive(Clone, Copy, PartialEq)]
enum Curved {
    /// Its outline, filled once in one tone (small files, no seams).
    Outline,
    /// Its front triangles, shaded smoothly corner to corner.
    Shaded,
}

impl Drawing {
    /// The frame as seen at `width`×`height` pixels, curved surfaces each one outline in one
    /// tone (what a vector file holds).
    pub fn of_frame(frame: &Frame, width: u32, height: u32) -> Drawing {
        Self::build(frame, width, height, Curved::Outline)
    }

    /// The same drawing for a rasteriser: curved surfaces as their front triangles
    /// ([`Item::Shaded`]), shaded as the GPU shades them.
    pub fn for_raster(frame: &Frame, width: u32, height: u32) -> Drawing {
        Self::build(frame, width, height, Curved::Shaded)
    }

    fn build(frame: &Frame, width: u32, height: u32, curved: Curved) -> Drawing {
        let mut drawing = Drawing {
            width,
            height,
            typeface: frame.typeface,
            items: Vec::new(),
        };
        let view_proj = frame.view_projection(width as f32 / height as f32);
        let to_px = pixel_projector(view_proj, width, height);
        if frame.background.0[3] > 0.0 {
            drawing.push(Layer::Background, Item::Background(frame.background));
        }
        faces(&mut drawing, frame, view_proj, &to_px, curved);
        lines(&mut drawing, frame, view_proj, &to_px);
        overlay(&mut drawing, frame);
        text(&mut drawing, frame, view_proj);
        drawing
    }

    fn push(&mut self, layer: Layer, item: Item) {
        self.items.push((layer, item));
    }
}

/// Every line's visible, hidden and always-shown parts, each layer in the lines' order.
fn lines(
    drawing: &mut Drawing,
    frame: &Frame,
    view_proj: glam::Mat4,
    to_px: &dyn Fn(Vec3) -> Vec2,
) {
    let height = drawing.height;
    let occluders = Occluders::of_frame(frame, view_proj);
    let (mut visible, mut hidden, mut always) = (Vec::new(), Vec::new(), Vec::new());
    // Casings first: every line is drawn over them.
    let all = frame.casings.iter().chain(&frame.lines);
    for line in all.filter(|l| l.points.len() >= 2) {
        let screen = ScreenLine::new(line, height, to_px);
        let n = line.points.len();
        let arrow = screen.arrow.map(|(length, half)| {
            arrowhead(
                to_px(line.points[n - 2]),
                to_px(line.points[n - 1]),
                length,
                half,
            )
        });
        let stroke = |run: Run, dash: Option<(f32, f32)>, alpha: f32| Item::Stroke {
            dash: dash.map(|(on, off)| (on, off, run.travelled)),
            points: run.points,
            color: line.color,
            alpha,
            width: 2.0 * screen.half_width,
        };
        let head = |points: &Vec<Vec2>, alpha: f32| Item::Polygon {
            points: points.clone(),
            color: line.color,
            alpha: line.color.0[3] * alpha,
            edge: None,
        };
        match line.hidden {
            Hidden::Shown => {
                let run = Run {
                    points: screen.points.iter().map(|&p| to_px(p)).collect(),
                    travelled: 0.0,
                };
                always.push(stroke(run, screen.dash, 1.0));
                if let Some(points) = &arrow {
                    always.push(head(points, 1.0));
                }
            }
            Hidden::Omitted | Hidden::Faded { .. } | Hidden::Dashed { .. } => {
                let (shown, behind) = split(&screen.points, &occluders, to_px);
                visible.extend(shown.into_iter().map(|run| stroke(run, screen.dash, 1.0)));
                let opacity = match line.hidden {
                    Hidden::Faded { opacity } | Hidden::Dashed { opacity, .. } => Some(opacity),
                    _ => None,
                };
                if let Some(opacity) = opacity {
                    hidden.extend(
                        behind
                            .into_iter()
                            .map(|run| stroke(run, screen.hidden_dash, opacity)),
                    );
                }
                if let Some(points) = &arrow {
                    // The whole head is as visible as its tip, as in the raster renderer, where
                    // the head is drawn at the tip's depth.
                    if !occluders.hides(line.points[n - 1].as_dvec3()) {
                        visible.push(head(points, 1.0));
                    } else if let Some(opacity) = opacity {
                        hidden.push(head(points, opacity));
                    }
                }
            }
        }
    }
    for (layer, items) in [
        (Layer::Visible, visible),
        (Layer::Hidden, hidden),
        (Layer::Shown, always),
    ] {
        drawing
            .items
            .extend(items.into_iter().map(|item| (layer, item)));
    }
}

/// The flat overlay (panels), over the figure, as the raster renderer draws it.
fn overlay(drawing: &mut Drawing, frame: &Frame) {
    let (width, height) = (drawing.width, drawing.height);
    let to_px = pixel_projector(overlay_projection(width, height), width, height);
    for line in frame.overlay.iter().filter(|l| l.points.len() >= 2) {
        let screen = ScreenLine::new(line, height, &to_px);
        let points: Vec<Vec2> = screen.points.iter().map(|&p| to_px(p)).collect();
        drawing.push(
            Layer::Overlay,
            Item::Stroke {
                points,
                color: line.color,
                alpha: 1.0,
                width: 2.0 * screen.half_width,
                dash: screen.dash.map(|(on, off)| (on, off, 0.0)),
            },
        );
    }
}

/// The faces that look towards the eye (those the raster renderer keeps after culling), each
/// plane's triangles merged into one polygon so no seam shows between them. Over an opaque
/// background a face's colour is blended here, in linear light as the raster renderer blends,
/// and given opaque.
fn faces(
    drawing: &mut Drawing,
    frame: &Frame,
    view_proj: glam::Mat4,
    to_px: &dyn Fn(Vec3) -> Vec2,
    curved: Curved,
) {
    for mesh in &frame.meshes {
        if !mesh.vertex_normals.is_empty() {
            match curved {
                Curved::Outline => curved_face(drawing, frame, mesh, to_px),
                Curved::Shaded => shaded_triangles(drawing, frame, mesh, view_proj, to_px),
            }
            continue;
        }
        if !mesh.convex {
            match curved {
                // A rasteriser has a depth buffer: an opaque solid's triangles go to it as
                // they are, as the GPU draws them, with no sort and no seams to hide.
                Curved::Shaded if mesh.color.0[3] >= 1.0 => {
                    shaded_triangles(drawing, frame, mesh, view_proj, to_px)
                }
                _ => facets(drawing, frame, mesh, to_px),
            }
            continue;
        }
        let mut planes: Vec<(Vec3, f32, Vec<Vec2>)> = Vec::new();
        for (triangle, normal) in mesh.triangles.iter().zip(&mesh.normals) {
            let [a, b, c] = triangle.map(to_px);
            // y runs down in pixels, so a front (counter-clockwise) face has negative area.
            if (b - a).perp_dot(c - a) >= -1e-6 {
                continue;
            }
            let offset = normal.dot(triangle[0]);
            match planes
                .iter_mut()
                .find(|(n, d, _)| *n == *normal && (d - offset).abs() <= 1e-5 * (1.0 + d.abs()))
            {
                Some((_, _, points)) => points.extend([a, b, c]),
                None => planes.push((*normal, offset, vec![a, b, c])),
            }
        }
        for (normal, _, points) in planes {
            let (color, alpha) = lit(frame, mesh, normal);
            drawing.push(
                Layer::Faces,
                Item::Polygon {
                    points: convex_hull(points),
                    color,
                    alpha,
                    edge: None,
                },
            );
        }
    }
}

/// A face of `normal` lit by the frame's key light, over the background.
fn lit(frame: &Frame, mesh: &Mesh, normal: Vec3) -> (Color, f32) {
    let diffuse = normal.normalize_or_zero().dot(frame.light).max(0.0);
    let shade = 0.5 + 0.5 * diffuse;
    let [r, g, b, a] = mesh.color.linear();
    over_background([r * shade, g * shade, b * shade, a], frame.background)
}

/// A solid of any shape: its front triangles painted one by one, farthest first, each
/// stroked in its own fill so that no seam shows between neighbours.
fn facets(drawing: &mut Drawing, frame: &Frame, mesh: &Mesh, to_px: &dyn Fn(Vec3) -> Vec2) {
    let eye = frame.camera.eye;
    let mut front: Vec<(f32, usize)> = Vec::new();
    for (i, triangle) in mesh.triangles.iter().enumerate() {
        let [a, b, c] = triangle.map(to_px);
        if (b - a).perp_dot(c - a) >= -1e-6 {
            continue;
        }
        let centre = (triangle[0] + triangle[1] + triangle[2]) / 3.0;
        front.push(((centre - eye).length(), i));
    }
    front.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
    for (_, i) in front {
        let (color, alpha) = lit(frame, mesh, mesh.normals[i]);
        drawing.push(
            Layer::Faces,
            Item::Polygon {
                points: mesh.triangles[i].map(to_px).to_vec(),
                color,
                alpha,
                edge: Some(0.6),
            },
        );
    }
}

/// A mesh's front triangles (those the GPU keeps after culling) for a rasteriser's depth
/// buffer, each corner lit by its normal as the GPU's vertex shader lights it: a curved
/// surface's own corner normals, a solid's face normal at all three (flat, as the GPU's flat
/// faces are). A convex surface's front triangles do not overlap on the screen, and a depth
/// buffer sorts the rest, so their order does not matter.
fn shaded_triangles(
    drawing: &mut Drawing,
    frame: &Frame,
    mesh: &Mesh,
    view_proj: glam::Mat4,
    to_px: &dyn Fn(Vec3) -> Vec2,
) {
    let base = mesh.color.linear();
    let depth = |p: Vec3| {
        let c = view_proj * p.extend(1.0);
        c.z / c.w
    };
    let corner_normals = |i: usize| match mesh.vertex_normals.get(i) {
        Some(normals) => *normals,
        None => [mesh.normals[i]; 3],
    };
    for (i, triangle) in mesh.triangles.iter().enumerate() {
        let points = triangle.map(to_px);
        let [a, b, c] = points;
        if !(a.is_finite() && b.is_finite() && c.is_finite()) || (b - a).perp_dot(c - a) >= -1e-6 {
            continue;
        }
        let colors = corner_normals(i).map(|n| {
            let shade = 0.5 + 0.5 * n.normalize_or_zero().dot(frame.light).max(0.0);
            [base[0] * shade, base[1] * shade, base[2] * shade, base[3]]
        });
        drawing.push(
            Layer::Faces,
            Item::Shaded {
                points,
                depths: triangle.map(depth),
                colors,
            },
        );
    }
}

/// A curved surface (a convex one: an ellipsoid, a cone) as its outline on the screen, filled
/// once in the colour its facets have where they face the eye, and as translucent as it is
/// (facets filled one by one would show seams, and a curved surface is drawn smooth anyway).
fn curved_face(drawing: &mut Drawing, frame: &Frame, mesh: &Mesh, to_px: &dyn Fn(Vec3) -> Vec2) {
    let points: Vec<Vec2> = mesh
        .triangles
        .iter()
        .flat_map(|t| t.map(to_px))
        .filter(|p| p.is_finite())
        .collect();
    if points.len() < 3 {
        return;
    }
    let outline = convex_hull(points);
    let toward_eye = (frame.camera.eye - frame.camera.target).normalize_or_zero();
    let shade = 0.5 + 0.5 * toward_eye.dot(frame.light).max(0.0);
    let [r, g, b, a] = mesh.color.linear();
    let fill = Color::from_linear([r * shade, g * shade, b * shade, a]);
    let color = matched_over_background(fill, frame.background);
    drawing.push(
        Layer::Faces,
        Item::Polygon {
            points: outline,
            color,
            alpha: a,
            edge: None,
        },
    );
}

/// A translucent fill whose blend over an opaque background, as SVG blends (in sRGB), gives
/// the colour the raster renderer's linear-light blend gives there; over what else lies
/// behind it the two differ a little.
fn matched_over_background(fill: Color, background: Color) -> Color {
    let a = fill.0[3];
    if background.0[3] < 1.0 || a <= 0.0 || a >= 1.0 {
        return fill;
    }
    let (lit, under) = (fill.linear(), background.linear());
    let target = Color::from_linear(std::array::from_fn(|i| {
        if i == 3 {
            1.0
        } else {
            lit[i] * a + under[i] * (1.0 - a)
        }
    }));
    let channel = |i: usize| ((target.0[i] - background.0[i] * (1.0 - a)) / a).clamp(0.0, 1.0);
    Color([channel(0), channel(1), channel(2), a])
}

/// A lit colour (linear, straight alpha) as drawn over the background: blended in linear light
/// where the background is opaque, else left translucent.
fn over_background(lit: [f32; 4], background: Color) -> (Color, f32) {
    let alpha = lit[3];
    if background.0[3] < 1.0 || alpha >= 1.0 {
        return (Color::from_linear(lit), alpha);
    }
    let under = background.linear();
    let mix = |i: usize| lit[i] * alpha + under[i] * (1.0 - alpha);
    (Color::from_linear([mix(0), mix(1), mix(2), 1.0]), 1.0)
}

/// Captions, then labels (each with its halo), where the raster renderer puts them.
fn text(drawing: &mut Drawing, frame: &Frame, view_proj: glam::Mat4) {
    let (width, height) = (drawing.width, drawing.height);
    let scale = height as f32 / REFERENCE_HEIGHT;
    let metrics = super::font_metrics(frame.typeface);
    for caption in &frame.captions {
        let size = caption_size(caption, height);
        // The raster renderer sets a line 1.2 sizes tall from the top and centres the glyphs'
        // ascent and descent in it.
        let baseline = caption.position[1] * scale + size * (0.6 + metrics.baseline_from_centre);
        drawing.push(
            Layer::Text,
            Item::Text {
                text: caption.text.clone(),
                x: caption.position[0] * scale,
                baseline,
                line_middle: caption.position[1] * scale + 0.6 * size,
                size,
                color: caption.color,
                anchor: Anchor::Start,
                halo: None,
            },
        );
    }
    let halo = frame.label_halo.map(|color| Halo {
        color,
        width: 2.0 * (rotviz_core::figure::HALO_RADIUS * scale).max(1.0),
    });
    for label in &frame.labels {
        let Some((centre, size)) = label_placement(label, view_proj, width, height) else {
            continue;
        };
        let item = if let Some(Ok(math)) = rotviz_core::figure::math_text(&label.text) {
            Item::Outline {
                path: math_path(&math, math.origin(centre, size), size),
                color: label.color,
                halo,
            }
        } else {
            Item::Text {
                text: label.text.clone(),
                x: centre.x,
                baseline: centre.y + size * metrics.baseline_from_centre,
                line_middle: centre.y,
                size,
                color: label.color,
                anchor: Anchor::Middle,
                halo,
            }
        };
        drawing.push(Layer::Text, item);
    }
}

/// A math label's outline in pixels, from its baseline's start at `origin`.
fn math_path(math: &MathText, origin: Vec2, size: f32) -> Vec<PathSegment> {
    use rotviz_core::figure::PathOp;
    let p = |v: Vec2| origin + v * size;
    math.outline
        .iter()
        .map(|op| match *op {
            PathOp::Move(a) => PathSegment::Move(p(a)),
            PathOp::Line(a) => PathSegment::Line(p(a)),
            PathOp::Quad(c, a) => PathSegment::Quad(p(c), p(a)),
            PathOp::Cubic(c1, c2, a) => PathSegment::Cubic(p(c1), p(c2), p(a)),
            PathOp::Close => PathSegment::Close,
        })
        .collect()
}

/// A stretch of a line, in pixels, and how far along the whole line (pixels) it starts, which
/// places its dashes where the raster renderer puts them.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Run {
    pub points: Vec<Vec2>,
    pub travelled: f32,
}

/// Splits a polyline into the runs in front of every body and the runs behind one.
pub(crate) fn split(
    points: &[Vec3],
    occluders: &Occluders,
    to_px: &dyn Fn(Vec3) -> Vec2,
) -> (Vec<Run>, Vec<Run>) {
    let (mut shown, mut behind) = (Vec::new(), Vec::new());
    let mut current: Option<(bool, Run)> = None;
    let mut travelled = 0.0f32;
    for pair in points.windows(2) {
        let (a, b) = (pair[0].as_dvec3(), pair[1].as_dvec3());
        let at = |t: f64| to_px((a + (b - a) * t).as_vec3());
        let (sa, sb) = (to_px(pair[0]), to_px(pair[1]));
        for (t0, t1, is_hidden) in pieces(a, b, occluders, &at) {
            let (p0, p1) = (at(t0), at(t1));
            match &mut current {
                Some((kind, run)) if *kind == is_hidden => run.points.push(p1),
                _ => {
                    if let Some((kind, run)) = current.take() {
                        if kind { &mut behind } else { &mut shown }.push(run);
                    }
                    current = Some((
                        is_hidden,
                        Run {
                            points: vec![p0, p1],
                            travelled: travelled + (p0 - sa).length(),
                        },
                    ));
                }
            }
        }
        travelled += (sb - sa).length();
    }
    if let Some((kind, run)) = current {
        if kind { &mut behind } else { &mut shown }.push(run);
    }
    (shown, behind)
}

/// The segment a→b cut into pieces (t0, t1, hidden) that cover [0, 1] in order, alternating.
fn pieces(
    a: DVec3,
    b: DVec3,
    occluders: &Occluders,
    at: &dyn Fn(f64) -> Vec2,
) -> Vec<(f64, f64, bool)> {
    let mut out: Vec<(f64, f64, bool)> = Vec::new();
    let mut start = 0.0;
    for (lo, hi) in occluders.hidden_intervals(a, b) {
        if lo > start {
            out.push((start, lo, false));
        }
        out.push((lo, hi, true));
        start = hi;
    }
    if start < 1.0 || out.is_empty() {
        out.push((start, 1.0, false));
    }
    // Slivers take their neighbours' side; then neighbours of one side join.
    let long = |p: &(f64, f64, bool)| (at(p.1) - at(p.0)).length() >= SHORTEST_PIECE;
    let mut merged: Vec<(f64, f64, bool)> = Vec::with_capacity(out.len());
    for piece in out {
        match merged.last_mut() {
            Some(last) if !long(&piece) || last.2 == piece.2 => last.1 = piece.1,
            Some(last) if !long(last) => *last = (last.0, piece.1, piece.2),
            _ => merged.push(piece),
        }
    }
    merged
}

/// The arrowhead's triangle: tip at the line's end, base `length` back, `half` either side.
fn arrowhead(from: Vec2, tip: Vec2, length: f32, half: f32) -> Vec<Vec2> {
    let d = (tip - from).try_normalize().unwrap_or(Vec2::X);
    let n = d.perp();
    let base = tip - d * length;
    vec![tip, base + n * half, base - n * half]
}
