//! A [`Frame`] as SVG: the body's front faces as filled polygons, every line split exactly into
//! its visible and hidden parts, arrowheads as paths, labels as text.
//!
//! The drawing order is the raster renderer's: background, faces, the visible parts of lines,
//! their hidden parts (over the faces, in the hidden style), lines shown through everything,
//! then text. Numbers are printed with two decimals (a hundredth of a pixel), so the same frame
//! gives the same bytes.

use rotviz_core::figure::REFERENCE_HEIGHT;
use std::fmt::Write;

use glam::{DVec3, Vec2, Vec3};

use super::hidden::Occluders;
use rotviz_core::figure::convex_hull;
use rotviz_core::figure::{
    Color, Frame, Hidden, ScreenLine, caption_size, label_placement, overlay_projection,
    pixel_projector,
};

/// Pieces of a line shorter than this (pixels) take the visibility of their neighbours: they
/// come from faces that meet at the line, not from anything a reader could see.
const SHORTEST_PIECE: f32 = 0.05;

/// One frame as a standalone SVG document of `width`×`height` pixels.
pub fn frame_svg(frame: &Frame, width: u32, height: u32) -> String {
    frame_svg_part(frame, width, height, [0, 0, width, height], None)
}

/// The part `[x, y, w, h]` (pixels) of the frame drawn at `width`×`height`, as a standalone SVG
/// document (a cropped still: the same drawing, a smaller view box), `w`×`h` pixels large or,
/// given `printed_width` in points, that wide on the page.
pub fn frame_svg_part(
    frame: &Frame,
    width: u32,
    height: u32,
    part: [u32; 4],
    printed_width: Option<f64>,
) -> String {
    let [_, _, w, h] = part;
    let page = printed_width
        .map(|pt| [pt, pt * h as f64 / w as f64].map(|v| format!("{}pt", trim(format!("{v:.3}")))));
    let mut out = header(page, part);
    draw(&mut out, frame, width, height);
    out.push_str("</svg>\n");
    out
}

/// Frames as the tiles of a contact sheet, `cols` across, each `tile` pixels, `gutter` pixels
/// apart, in the sheet's grey.
pub fn sheet_svg(frames: &[Frame], cols: u32, tile: [u32; 2], gutter: u32) -> String {
    let cols = cols.max(1);
    let rows = (frames.len() as u32).div_ceil(cols).max(1);
    let width = cols * tile[0] + (cols - 1) * gutter;
    let height = rows * tile[1] + (rows - 1) * gutter;
    let mut out = header(None, [0, 0, width, height]);
    let _ = writeln!(
        out,
        r##"<rect width="{width}" height="{height}" fill="#d0d0d0"/>"##
    );
    let _ = writeln!(
        out,
        r#"<clipPath id="tile"><rect width="{}" height="{}"/></clipPath>"#,
        tile[0], tile[1]
    );
    for (k, frame) in frames.iter().enumerate() {
        let (col, row) = (k as u32 % cols, k as u32 / cols);
        let _ = writeln!(
            out,
            r#"<g transform="translate({} {})" clip-path="url(#tile)">"#,
            col * (tile[0] + gutter),
            row * (tile[1] + gutter)
        );
        draw(&mut out, frame, tile[0], tile[1]);
        out.push_str("</g>\n");
    }
    out.push_str("</svg>\n");
    out
}

/// The document's start: the view box `[x, y, w, h]` (pixels), on a page of `page`
/// (width and height with their unit) or, without one, `w`×`h` pixels.
fn header(page: Option<[String; 2]>, [x, y, w, h]: [u32; 4]) -> String {
    let [page_w, page_h] = page.unwrap_or_else(|| [w.to_string(), h.to_string()]);
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
         <svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"{page_w}\" height=\"{page_h}\" viewBox=\"{x} {y} {w} {h}\">\n"
    )
}

/// The frame's elements, in drawing order.
fn draw(out: &mut String, frame: &Frame, width: u32, height: u32) {
    let view_proj = frame.view_projection(width as f32 / height as f32);
    let to_px = pixel_projector(view_proj, width, height);
    let background = frame.background;
    if background.0[3] > 0.0 {
        let _ = writeln!(
            out,
            r#"<rect width="{width}" height="{height}" fill="{}"{}/>"#,
            hex(background),
            opacity_attr("fill-opacity", background.0[3])
        );
    }
    draw_faces(out, frame, &to_px);

    let occluders = Occluders::of_frame(frame, view_proj);
    let (mut visible, mut hidden, mut always) = (String::new(), String::new(), String::new());
    // Casings first: every line is drawn over them.
    let lines = frame.casings.iter().chain(&frame.lines);
    for line in lines.filter(|l| l.points.len() >= 2) {
        let screen = ScreenLine::new(line, height, &to_px);
        let n = line.points.len();
        let arrow = screen.arrow.map(|(length, half)| {
            arrowhead(
                to_px(line.points[n - 2]),
                to_px(line.points[n - 1]),
                length,
                half,
            )
        });
        let stroke = |out: &mut String, run: &Run, dash: Option<(f32, f32)>, alpha: f32| {
            stroke_path(out, run, line.color, alpha, 2.0 * screen.half_width, dash)
        };
        match line.hidden {
            Hidden::Shown => {
                let all = Run {
                    points: screen.points.iter().map(|&p| to_px(p)).collect(),
                    travelled: 0.0,
                };
                stroke(&mut always, &all, screen.dash, 1.0);
                if let Some(head) = &arrow {
                    fill_path(&mut always, head, line.color, 1.0);
                }
            }
            Hidden::Omitted | Hidden::Faded { .. } | Hidden::Dashed { .. } => {
                let (shown, behind) = split(&screen.points, &occluders, &to_px);
                for run in &shown {
                    stroke(&mut visible, run, screen.dash, 1.0);
                }
                let opacity = match line.hidden {
                    Hidden::Faded { opacity } | Hidden::Dashed { opacity, .. } => Some(opacity),
                    _ => None,
                };
                if let Some(opacity) = opacity {
                    for run in &behind {
                        stroke(&mut hidden, run, screen.hidden_dash, opacity);
                    }
                }
                if let Some(head) = &arrow {
                    // The whole head is as visible as its tip, as in the raster renderer, where
                    // the head is drawn at the tip's depth.
                    if !occluders.hides(line.points[n - 1].as_dvec3()) {
                        fill_path(&mut visible, head, line.color, 1.0);
                    } else if let Some(opacity) = opacity {
                        fill_path(&mut hidden, head, line.color, opacity);
                    }
                }
            }
        }
    }
    for (class, body) in [("visible", visible), ("hidden", hidden), ("shown", always)] {
        if !body.is_empty() {
            let _ = writeln!(
                out,
                r#"<g class="lines {class}" fill="none" stroke-linecap="round" stroke-linejoin="round">"#
            );
            out.push_str(&body);
            out.push_str("</g>\n");
        }
    }
    draw_overlay(out, frame, width, height);
    draw_text(out, frame, view_proj, width, height);
}

/// The flat overlay (panels), over the figure, as the raster renderer draws it.
fn draw_overlay(out: &mut String, frame: &Frame, width: u32, height: u32) {
    if frame.overlay.is_empty() {
        return;
    }
    let to_px = pixel_projector(overlay_projection(width, height), width, height);
    let mut body = String::new();
    for line in frame.overlay.iter().filter(|l| l.points.len() >= 2) {
        let screen = ScreenLine::new(line, height, &to_px);
        let run = Run {
            points: screen.points.iter().map(|&p| to_px(p)).collect(),
            travelled: 0.0,
        };
        stroke_path(
            &mut body,
            &run,
            line.color,
            1.0,
            2.0 * screen.half_width,
            screen.dash,
        );
    }
    let _ = writeln!(
        out,
        r#"<g class="overlay" fill="none" stroke-linecap="round" stroke-linejoin="round">"#
    );
    out.push_str(&body);
    out.push_str("</g>\n");
}

/// The faces that look towards the eye (those the raster renderer keeps after culling), each
/// plane's triangles merged into one polygon so no seam shows between them. Over an opaque
/// background a face's colour is blended here, in linear light as the raster renderer blends,
/// and printed opaque.
fn draw_faces(out: &mut String, frame: &Frame, to_px: &dyn Fn(Vec3) -> Vec2) {
    let mut faces = String::new();
    for mesh in &frame.meshes {
        if !mesh.vertex_normals.is_empty() {
            curved_face(&mut faces, frame, mesh, to_px);
            continue;
        }
        if !mesh.convex {
            facets(&mut faces, frame, mesh, to_px);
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
            let diffuse = normal.normalize_or_zero().dot(frame.light).max(0.0);
            let shade = 0.5 + 0.5 * diffuse;
            let [r, g, b, a] = mesh.color.linear();
            let lit = [r * shade, g * shade, b * shade, a];
            let (fill, alpha) = over_background(lit, frame.background);
            filled_outline(&mut faces, &convex_hull(points), fill, alpha);
        }
    }
    if !faces.is_empty() {
        out.push_str("<g class=\"faces\">\n");
        out.push_str(&faces);
        out.push_str("</g>\n");
    }
}

/// A solid of any shape: its front triangles painted one by one, farthest first, each
/// stroked in its own fill so that no seam shows between neighbours.
fn facets(
    out: &mut String,
    frame: &Frame,
    mesh: &rotviz_core::figure::Mesh,
    to_px: &dyn Fn(Vec3) -> Vec2,
) {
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
        let diffuse = mesh.normals[i]
            .normalize_or_zero()
            .dot(frame.light)
            .max(0.0);
        let shade = 0.5 + 0.5 * diffuse;
        let [r, g, b, a] = mesh.color.linear();
        let (fill, alpha) = over_background([r * shade, g * shade, b * shade, a], frame.background);
        let points = mesh.triangles[i].map(to_px);
        let _ = write!(
            out,
            r#"<path d="{}Z" fill="{}" stroke="{}" stroke-width="0.6" stroke-linejoin="round""#,
            path_data(&points),
            hex(fill),
            hex(fill)
        );
        out.push_str(&opacity_attr("fill-opacity", alpha));
        out.push_str("/>\n");
    }
}

/// A curved surface (a convex one: an ellipsoid, a cone) as its outline on the screen, filled
/// once in the colour its facets have where they face the eye, and as translucent as it is
/// (facets filled one by one would show seams, and a curved surface is drawn smooth anyway).
fn curved_face(
    out: &mut String,
    frame: &Frame,
    mesh: &rotviz_core::figure::Mesh,
    to_px: &dyn Fn(Vec3) -> Vec2,
) {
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
    let fill = matched_over_background(fill, frame.background);
    filled_outline(out, &outline, fill, a);
}

/// A closed outline filled in one colour at `alpha`.
fn filled_outline(out: &mut String, outline: &[Vec2], fill: Color, alpha: f32) {
    let _ = write!(
        out,
        r#"<path d="{}Z" fill="{}""#,
        path_data(outline),
        hex(fill)
    );
    out.push_str(&opacity_attr("fill-opacity", alpha));
    out.push_str("/>\n");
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

fn draw_text(out: &mut String, frame: &Frame, view_proj: glam::Mat4, width: u32, height: u32) {
    if frame.labels.is_empty() && frame.captions.is_empty() {
        return;
    }
    // Spaces in captions are kept, as the raster renderer keeps them.
    let _ = writeln!(
        out,
        r#"<g class="text" font-family="'{}', {}" xml:space="preserve">"#,
        frame.typeface.family(),
        frame.typeface.generic()
    );
    let scale = height as f32 / REFERENCE_HEIGHT;
    let metrics = super::font_metrics(frame.typeface);
    for caption in &frame.captions {
        let size = caption_size(caption, height);
        let left = caption.position[0] * scale;
        // The raster renderer sets a line 1.2 sizes tall from the top and centres the glyphs'
        // ascent and descent in it.
        let baseline = caption.position[1] * scale + size * (0.6 + metrics.baseline_from_centre);
        text_element(
            out,
            &caption.text,
            left,
            baseline,
            size,
            caption.color,
            "start",
        );
    }
    for label in &frame.labels {
        let Some((centre, size)) = label_placement(label, view_proj, width, height) else {
            continue;
        };
        if let Some(Ok(math)) = rotviz_core::figure::math_text(&label.text) {
            // Outlines, as the raster renderer fills them: paths need no math font.
            let d = math_path(&math, math.origin(centre, size), size);
            if let Some(halo) = frame.label_halo {
                let r = (rotviz_core::figure::HALO_RADIUS * scale).max(1.0);
                let _ = writeln!(
                    out,
                    r#"<path class="halo" d="{d}" fill="{c}" stroke="{c}" stroke-width="{}" stroke-linejoin="round"/>"#,
                    num(2.0 * r),
                    c = hex(halo),
                );
            }
            let _ = write!(
                out,
                r#"<path class="math" d="{d}" fill="{}""#,
                hex(label.color)
            );
            out.push_str(&opacity_attr("fill-opacity", label.color.0[3]));
            out.push_str("/>\n");
            continue;
        }
        let baseline = centre.y + size * metrics.baseline_from_centre;
        // The halo: the text outlined in the background colour, beneath (a separate element,
        // which every viewer and the PDF draw alike).
        if let Some(halo) = frame.label_halo {
            let r = (rotviz_core::figure::HALO_RADIUS * scale).max(1.0);
            let _ = write!(
                out,
                r#"<text class="halo" x="{}" y="{}" font-size="{}" fill="{c}" stroke="{c}" stroke-width="{}" stroke-linejoin="round" text-anchor="middle">"#,
                num(centre.x),
                num(baseline),
                num(size),
                num(2.0 * r),
                c = hex(halo),
            );
            let _ = writeln!(out, "{}</text>", rotviz_core::text::escape_xml(&label.text));
        }
        text_element(
            out,
            &label.text,
            centre.x,
            baseline,
            size,
            label.color,
            "middle",
        );
    }
    out.push_str("</g>\n");
}

/// A math label's outline as path data, from its baseline's start at `origin` (pixels).
fn math_path(math: &rotviz_core::figure::MathText, origin: Vec2, size: f32) -> String {
    use rotviz_core::figure::PathOp;
    let mut d = String::new();
    let p = |v: Vec2| {
        let q = origin + v * size;
        format!("{} {}", num(q.x), num(q.y))
    };
    for op in &math.outline {
        let _ = match *op {
            PathOp::Move(a) => write!(d, "M{}", p(a)),
            PathOp::Line(a) => write!(d, "L{}", p(a)),
            PathOp::Quad(c, a) => write!(d, "Q{} {}", p(c), p(a)),
            PathOp::Cubic(c1, c2, a) => write!(d, "C{} {} {}", p(c1), p(c2), p(a)),
            PathOp::Close => write!(d, "Z"),
        };
    }
    d
}

fn text_element(
    out: &mut String,
    text: &str,
    x: f32,
    y: f32,
    size: f32,
    color: Color,
    anchor: &str,
) {
    let _ = write!(
        out,
        r#"<text x="{}" y="{}" font-size="{}" fill="{}""#,
        num(x),
        num(y),
        num(size),
        hex(color)
    );
    out.push_str(&opacity_attr("fill-opacity", color.0[3]));
    if anchor != "start" {
        let _ = write!(out, r#" text-anchor="{anchor}""#);
    }
    let _ = writeln!(out, ">{}</text>", rotviz_core::text::escape_xml(text));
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

fn stroke_path(
    out: &mut String,
    run: &Run,
    color: Color,
    alpha: f32,
    width: f32,
    dash: Option<(f32, f32)>,
) {
    let _ = write!(
        out,
        r#"<path d="{}" stroke="{}" stroke-width="{}""#,
        path_data(&run.points),
        hex(color),
        num(width)
    );
    out.push_str(&opacity_attr("stroke-opacity", color.0[3] * alpha));
    if let Some((on, off)) = dash {
        let _ = write!(
            out,
            r#" stroke-dasharray="{} {}" stroke-dashoffset="{}""#,
            num(on),
            num(off),
            num(run.travelled)
        );
    }
    out.push_str("/>\n");
}

fn fill_path(out: &mut String, points: &[Vec2], color: Color, alpha: f32) {
    let _ = write!(
        out,
        r#"<path d="{}Z" fill="{}" stroke="none""#,
        path_data(points),
        hex(color)
    );
    out.push_str(&opacity_attr("fill-opacity", color.0[3] * alpha));
    out.push_str("/>\n");
}

fn path_data(points: &[Vec2]) -> String {
    let mut d = String::with_capacity(points.len() * 14);
    for (i, p) in points.iter().enumerate() {
        let _ = write!(
            d,
            "{}{} {}",
            if i == 0 { "M" } else { "L" },
            num(p.x),
            num(p.y)
        );
    }
    d
}

fn opacity_attr(name: &str, alpha: f32) -> String {
    if alpha >= 1.0 {
        String::new()
    } else {
        format!(r#" {name}="{}""#, num_fine(alpha.max(0.0)))
    }
}

fn hex(color: Color) -> String {
    let [r, g, b, _] = color.to_rgba8();
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// A coordinate to a hundredth of a pixel, without trailing zeros.
fn num(x: f32) -> String {
    trim(format!("{:.2}", x))
}

/// An opacity to a thousandth.
fn num_fine(x: f32) -> String {
    trim(format!("{:.3}", x))
}

fn trim(s: String) -> String {
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".into() } else { s }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_fixed_and_short() {
        assert_eq!(num(1.0), "1");
        assert_eq!(num(-0.001), "0");
        assert_eq!(num(12.345), "12.35");
        assert_eq!(num(-3.5), "-3.5");
        assert_eq!(num_fine(0.55), "0.55");
    }

    #[test]
    fn text_is_escaped() {
        assert_eq!(
            rotviz_core::text::escape_xml("a<b & \"c\"\u{7}"),
            "a&lt;b &amp; &quot;c&quot;"
        );
    }

    #[test]
    fn hull_of_a_square_with_a_diagonal() {
        let p = |x: f32, y: f32| Vec2::new(x, y);
        let hull = convex_hull(vec![
            p(0.0, 0.0),
            p(1.0, 0.0),
            p(1.0, 1.0),
            p(0.0, 0.0),
            p(1.0, 1.0),
            p(0.0, 1.0),
        ]);
        assert_eq!(hull.len(), 4);
    }
}
