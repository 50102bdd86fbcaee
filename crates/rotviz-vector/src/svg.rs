//! A [`Frame`] as SVG: its [`Drawing`] printed, each layer a group, faces and lines as paths,
//! labels as text. Numbers are printed with two decimals (a hundredth of a pixel), so the same
//! frame gives the same bytes.

use std::fmt::Write;

use glam::Vec2;

use super::drawing::{Anchor, Drawing, Halo, Item, Layer, PathSegment};
use rotviz_core::figure::{Color, Frame};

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

/// A drawing as a standalone SVG document of its size in pixels or, given `printed_width` in
/// points, that wide on the page.
pub fn drawing_svg(drawing: &Drawing, printed_width: Option<f64>) -> String {
    let (w, h) = (drawing.width, drawing.height);
    let page = printed_width
        .map(|pt| [pt, pt * h as f64 / w as f64].map(|v| format!("{}pt", trim(format!("{v:.3}")))));
    let mut out = header(page, [0, 0, w, h]);
    write_drawing(&mut out, drawing);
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
    write_drawing(out, &Drawing::of_frame(frame, width, height));
}

/// The drawing's items, each layer in its group.
fn write_drawing(out: &mut String, drawing: &Drawing) {
    let mut open: Option<Layer> = None;
    for (layer, item) in &drawing.items {
        if open != Some(*layer) {
            if open.is_some_and(|l| l != Layer::Background) {
                out.push_str("</g>\n");
            }
            let _ = match layer {
                Layer::Background => Ok(()),
                Layer::Faces => writeln!(out, r#"<g class="faces">"#),
                Layer::Visible | Layer::Hidden | Layer::Shown => writeln!(
                    out,
                    r#"<g class="lines {}" fill="none" stroke-linecap="round" stroke-linejoin="round">"#,
                    match layer {
                        Layer::Visible => "visible",
                        Layer::Hidden => "hidden",
                        _ => "shown",
                    }
                ),
                Layer::Overlay => writeln!(
                    out,
                    r#"<g class="overlay" fill="none" stroke-linecap="round" stroke-linejoin="round">"#
                ),
                // Spaces in captions are kept, as the raster renderer keeps them.
                Layer::Text => writeln!(
                    out,
                    r#"<g class="text" font-family="'{}', {}" xml:space="preserve">"#,
                    drawing.typeface.family(),
                    drawing.typeface.generic()
                ),
            };
            open = Some(*layer);
        }
        write_item(out, *layer, item, drawing);
    }
    if open.is_some_and(|l| l != Layer::Background) {
        out.push_str("</g>\n");
    }
}

fn write_item(out: &mut String, layer: Layer, item: &Item, drawing: &Drawing) {
    match item {
        Item::Background(color) => {
            let _ = writeln!(
                out,
                r#"<rect width="{}" height="{}" fill="{}"{}/>"#,
                drawing.width,
                drawing.height,
                hex(*color),
                opacity_attr("fill-opacity", color.0[3])
            );
        }
        Item::Polygon {
            points,
            color,
            alpha,
            edge,
        } => {
            let _ = write!(
                out,
                r#"<path d="{}Z" fill="{}""#,
                path_data(points),
                hex(*color)
            );
            if let Some(width) = edge {
                let _ = write!(
                    out,
                    r#" stroke="{}" stroke-width="{}" stroke-linejoin="round""#,
                    hex(*color),
                    num(*width)
                );
            } else if layer != Layer::Faces {
                // Arrowheads, in a group that strokes nothing anyway.
                out.push_str(r#" stroke="none""#);
            }
            out.push_str(&opacity_attr("fill-opacity", *alpha));
            out.push_str("/>\n");
        }
        Item::Stroke {
            points,
            color,
            alpha,
            width,
            dash,
        } => {
            let _ = write!(
                out,
                r#"<path d="{}" stroke="{}" stroke-width="{}""#,
                path_data(points),
                hex(*color),
                num(*width)
            );
            out.push_str(&opacity_attr("stroke-opacity", color.0[3] * alpha));
            if let Some((on, off, offset)) = dash {
                let _ = write!(
                    out,
                    r#" stroke-dasharray="{} {}" stroke-dashoffset="{}""#,
                    num(*on),
                    num(*off),
                    num(*offset)
                );
            }
            out.push_str("/>\n");
        }
        Item::Text {
            text,
            x,
            baseline,
            size,
            line_middle: _,
            color,
            anchor,
            halo,
        } => write_text(
            out,
            text,
            [*x, *baseline, *size],
            *color,
            *anchor,
            halo.as_ref(),
        ),
        Item::Shaded { points, colors, .. } => {
            // Only a rasteriser's drawing holds these; in a file, the triangle in its mean.
            let mean = std::array::from_fn(|i| colors.iter().map(|c| c[i]).sum::<f32>() / 3.0);
            let color = Color::from_linear(mean);
            let _ = write!(
                out,
                r#"<path d="{}Z" fill="{}""#,
                path_data(points),
                hex(color)
            );
            out.push_str(&opacity_attr("fill-opacity", mean[3]));
            out.push_str("/>\n");
        }
        Item::Outline { path, color, halo } => {
            let d = outline_data(path);
            if let Some(Halo { color: c, width }) = halo {
                let _ = writeln!(
                    out,
                    r#"<path class="halo" d="{d}" fill="{c}" stroke="{c}" stroke-width="{}" stroke-linejoin="round"/>"#,
                    num(*width),
                    c = hex(*c),
                );
            }
            let _ = write!(out, r#"<path class="math" d="{d}" fill="{}""#, hex(*color));
            out.push_str(&opacity_attr("fill-opacity", color.0[3]));
            out.push_str("/>\n");
        }
    }
}

/// A line of text at `[x, baseline, size]`, with its halo beneath.
fn write_text(
    out: &mut String,
    text: &str,
    [x, baseline, size]: [f32; 3],
    color: Color,
    anchor: Anchor,
    halo: Option<&Halo>,
) {
    let anchor = match anchor {
        Anchor::Start => "",
        Anchor::Middle => r#" text-anchor="middle""#,
    };
    let escaped = rotviz_core::text::escape_xml(text);
    let at = format!(
        r#"x="{}" y="{}" font-size="{}""#,
        num(x),
        num(baseline),
        num(size)
    );
    // The halo: the text outlined in the background colour, beneath (a separate
    // element, which every viewer and the PDF draw alike).
    if let Some(Halo { color: c, width }) = halo {
        let _ = writeln!(
            out,
            r#"<text class="halo" {at} fill="{c}" stroke="{c}" stroke-width="{}" stroke-linejoin="round"{anchor}>{escaped}</text>"#,
            num(*width),
            c = hex(*c),
        );
    }
    let _ = write!(out, r#"<text {at} fill="{}""#, hex(color));
    out.push_str(&opacity_attr("fill-opacity", color.0[3]));
    let _ = writeln!(out, "{anchor}>{escaped}</text>");
}

/// An outline as path data.
fn outline_data(path: &[PathSegment]) -> String {
    let mut d = String::new();
    let p = |q: Vec2| format!("{} {}", num(q.x), num(q.y));
    for segment in path {
        let _ = match *segment {
            PathSegment::Move(a) => write!(d, "M{}", p(a)),
            PathSegment::Line(a) => write!(d, "L{}", p(a)),
            PathSegment::Quad(c, a) => write!(d, "Q{} {}", p(c), p(a)),
            PathSegment::Cubic(c1, c2, a) => write!(d, "C{} {} {}", p(c1), p(c2), p(a)),
            PathSegment::Close => write!(d, "Z"),
        };
    }
    d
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
    use rotviz_core::figure::convex_hull;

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
