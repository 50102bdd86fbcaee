//! Math labels: a label's text with `$…$` in it is set as TeX sets math (`$\dot\phi$`,
//! `$\omega_{x'}$`, `$\vec L$`), laid out once here by `latex-rust` in STIX Two Math, and drawn
//! by every backend from the same outlines: the raster renderer fills them, the vector one
//! writes them as paths (so SVG and PDF need no math font). Text outside the dollars is set in
//! the same face's upright letters, so a label reads as one line.
//!
//! Units are ems of the label's size; the origin is the left end of the baseline; y runs down
//! (as on the screen).

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

use glam::Vec2;
use latex_rust::{BoxContent, Dim, MathBox, MathFont, MathStyle};

/// One step of an outline (points in ems, y down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PathOp {
    /// Start a contour at a point.
    Move(Vec2),
    /// A straight segment to a point.
    Line(Vec2),
    /// A quadratic Bézier (control point, end).
    Quad(Vec2, Vec2),
    /// A cubic Bézier (two control points, end).
    Cubic(Vec2, Vec2, Vec2),
    /// Close the contour.
    Close,
}

/// A label laid out as math: its box and the outlines of its glyphs and rules, filled with the
/// non-zero rule.
#[derive(Debug, Clone, PartialEq)]
pub struct MathText {
    /// Advance width, ems.
    pub width: f32,
    /// Extent above the baseline, ems.
    pub height: f32,
    /// Extent below the baseline, ems.
    pub depth: f32,
    /// The outlines of every glyph and rule, in the box's coordinates.
    pub outline: Vec<PathOp>,
}

impl MathText {
    /// The box's size in pixels at font size `size`.
    pub fn extent(&self, size: f32) -> Vec2 {
        Vec2::new(self.width, self.height + self.depth) * size
    }

    /// Where the baseline starts (pixels) for the box centred on `centre` at font size `size`,
    /// which is where a plain label's text is centred too; rounded to whole pixels, where the
    /// raster renderer draws its masks, so that SVG and PNG put the outlines in one place.
    pub fn origin(&self, centre: Vec2, size: f32) -> Vec2 {
        (centre + Vec2::new(-0.5 * self.width, 0.5 * (self.height - self.depth)) * size).round()
    }
}

/// A label's layout, or why TeX could not set it.
type LaidOut = Result<Arc<MathText>, String>;

/// The longest label laid out as math: TeX's layout is quick, but a scene is untrusted text.
const MAX_MATH_LENGTH: usize = 200;

/// `text` laid out as math when it has a `$`: `None` for plain text (`\$` is a dollar sign);
/// an error in words for TeX the layout cannot set (an unknown command, an unclosed `$` or
/// brace). Kept once laid out: frames repeat their labels.
pub fn math_text(text: &str) -> Option<Result<Arc<MathText>, String>> {
    if !text.contains('$') {
        return None;
    }
    static CACHE: OnceLock<Mutex<HashMap<String, LaidOut>>> = OnceLock::new();
    let cache = CACHE.get_or_init(Default::default);
    if let Some(found) = cache.lock().ok()?.get(text) {
        return Some(found.clone());
    }
    let made = tex_source(text)?.and_then(|source| lay_out(&source).map(Arc::new));
    let mut cache = cache.lock().ok()?;
    // Captions and labels that change every frame must not grow it without bound.
    if cache.len() > 4096 {
        cache.clear();
    }
    cache.insert(text.to_string(), made.clone());
    Some(made)
}

/// A built-in label in TeX, for figures set in the math face (`font = "tex"`): a symbol as the
/// book sets it (`x′` → `$x'$`, `φ̇` → `$\dot\varphi$`, `χ = 137.8°` → `$\chi = 137.8^\circ$`,
/// `e₃` → `$e_3$`); `None` for words ("polhode", "invariable plane"), which stay upright text.
pub(crate) fn symbol_as_tex(text: &str) -> Option<String> {
    // φ (U+03C6) is the open, looped phi (TeX's \varphi); ϕ (U+03D5) the stroked (\phi).
    const GREEK: [(char, &str); 15] = [
        ('φ', "\\varphi"),
        ('ϕ', "\\phi"),
        ('θ', "\\theta"),
        ('ψ', "\\psi"),
        ('ω', "\\omega"),
        ('χ', "\\chi"),
        ('α', "\\alpha"),
        ('β', "\\beta"),
        ('γ', "\\gamma"),
        ('δ', "\\delta"),
        ('τ', "\\tau"),
        ('ρ', "\\rho"),
        ('Ω', "\\Omega"),
        ('Δ', "\\Delta"),
        ('×', "\\times "),
    ];
    let letters = |c: char| c.is_alphabetic();
    let chars: Vec<char> = text.chars().collect();
    if chars.is_empty() || chars.windows(2).any(|w| letters(w[0]) && letters(w[1])) {
        return None;
    }
    let mut tex = String::new();
    let mut pending: Option<String> = None;
    let flush = |tex: &mut String, pending: &mut Option<String>| {
        if let Some(p) = pending.take() {
            tex.push_str(&p);
        }
    };
    for &c in &chars {
        let piece = match c {
            '\u{307}' => {
                // A combining dot: over the symbol before it.
                let p = pending.take()?;
                pending = Some(format!("\\dot{{{p}}}"));
                continue;
            }
            '′' | '\'' => "'".to_string(),
            '°' => "^\\circ".to_string(),
            '₀'..='₉' => format!("_{}", char::from(b'0' + (c as u32 - '₀' as u32) as u8)),
            'a'..='z' | 'A'..='Z' | '0'..='9' | '.' | '=' | '+' | '-' | ' ' | '/' | '(' | ')' => {
                c.to_string()
            }
            _ => match GREEK.iter().find(|(g, _)| *g == c) {
                Some((_, name)) => name.to_string(),
                None => return None,
            },
        };
        flush(&mut tex, &mut pending);
        pending = Some(piece);
    }
    flush(&mut tex, &mut pending);
    Some(format!("${tex}$"))
}

/// A scene's label: its TeX, if it has any, must lay out (`key` names it in the error).
pub(crate) fn check_label(key: &str, text: &str) -> Result<(), String> {
    match math_text(text) {
        Some(Err(e)) => Err(format!("{key}: {e}")),
        _ => Ok(()),
    }
}

/// The math face (STIX Two Math, bundled by `latex-rust` under the OFL), from
/// `Typeface::Tex`'s file (which the browser viewer's page gives where a scene has math).
pub fn math_font() -> &'static MathFont {
    static FONT: OnceLock<MathFont> = OnceLock::new();
    FONT.get_or_init(|| {
        MathFont::from_bytes(crate::text::font_file(2)).expect("the STIX Two Math file parses")
    })
}

/// The label as one TeX math list: `$…$` as written, the text between as `\text{…}`. `None`
/// when the text has only escaped dollars (a plain label).
fn tex_source(text: &str) -> Option<Result<String, String>> {
    let mut source = String::new();
    let (mut plain, mut math) = (String::new(), String::new());
    let mut in_math = false;
    let mut any_math = false;
    let mut chars = text.chars().peekable();
    let flush_plain = |plain: &mut String, source: &mut String| {
        if !plain.is_empty() {
            source.push_str("\\text{");
            for c in plain.chars() {
                match c {
                    '{' | '}' | '#' | '%' | '&' | '_' | '$' => {
                        source.push('\\');
                        source.push(c);
                    }
                    '\\' => source.push_str("\\textbackslash{}"),
                    _ => source.push(c),
                }
            }
            source.push('}');
            plain.clear();
        }
    };
    while let Some(c) = chars.next() {
        if c == '\\' && chars.peek() == Some(&'$') {
            chars.next();
            if in_math {
                math.push_str("\\$");
            } else {
                plain.push('$');
            }
        } else if c == '$' {
            any_math = true;
            if in_math {
                source.push('{');
                source.push_str(&math);
                source.push('}');
                math.clear();
            } else {
                flush_plain(&mut plain, &mut source);
            }
            in_math = !in_math;
        } else if in_math {
            math.push(c);
        } else {
            plain.push(c);
        }
    }
    if !any_math {
        return None;
    }
    if in_math {
        return Some(Err("a `$` opens math that no `$` closes".into()));
    }
    if source.len() + plain.len() > MAX_MATH_LENGTH {
        return Some(Err(format!(
            "math labels are at most {MAX_MATH_LENGTH} characters of TeX"
        )));
    }
    flush_plain(&mut plain, &mut source);
    Some(Ok(source))
}

fn lay_out(source: &str) -> Result<MathText, String> {
    let font = math_font();
    let tree = latex_rust::parse(source).map_err(|e| format!("TeX: {e}"))?;
    let tree = latex_rust::layout(&tree, font, MathStyle::Text).map_err(|e| format!("TeX: {e}"))?;
    let mut outline = Vec::new();
    emit(&tree, font, 0.0, 0.0, &mut outline)?;
    Ok(MathText {
        width: em(&tree.width),
        height: em(&tree.height),
        depth: em(&tree.depth),
        outline,
    })
}

fn em(d: &Dim) -> f32 {
    d.as_ratio()
        .map_or(0.0, |(num, den)| (num as f64 / den as f64) as f32)
}

/// Walks the box tree as `latex-rust`'s own SVG writer does (lists left to right, a vertical
/// list down from its first box's baseline, shifts raising a box), collecting outlines.
fn emit(
    b: &MathBox,
    font: &MathFont,
    x: f32,
    parent_baseline: f32,
    out: &mut Vec<PathOp>,
) -> Result<(), String> {
    let baseline = parent_baseline - em(&b.shift);
    match &b.content {
        BoxContent::Empty | BoxContent::Kern(_) => {}
        BoxContent::Glyph {
            ch,
            glyph_id,
            scale,
            ..
        } => {
            let k = em(scale) / f32::from(font.units_per_em());
            let mut pen = Pen {
                out,
                origin: Vec2::new(x, baseline),
                k,
            };
            let drawn = font
                .face()
                .outline_glyph(latex_rust::ttf_parser::GlyphId(*glyph_id), &mut pen);
            if drawn.is_none() && !ch.is_whitespace() {
                return Err(format!("TeX: the math face has no glyph for {ch:?}"));
            }
        }
        BoxContent::Rule => rectangle(
            out,
            Vec2::new(x, baseline - em(&b.height)),
            Vec2::new(x + em(&b.width), baseline + em(&b.depth)),
        ),
        BoxContent::HList(kids) => {
            let mut x = x;
            for k in kids {
                emit(k, font, x, baseline, out)?;
                x += em(&k.width);
            }
        }
        BoxContent::VList(kids) => {
            if let Some((first, rest)) = kids.split_first() {
                emit(first, font, x, baseline, out)?;
                let mut below = em(&first.depth);
                for k in rest {
                    emit(k, font, x, baseline + below + em(&k.height), out)?;
                    below += em(&k.height) + em(&k.depth);
                }
            }
        }
        BoxContent::Overlap(kids) => {
            for k in kids {
                emit(k, font, x, baseline, out)?;
            }
        }
        // Colours are the label's; a coloured or framed part is drawn in it.
        BoxContent::Color(_, inner) | BoxContent::BackColor(_, inner) => {
            emit(inner, font, x, baseline, out)?
        }
        BoxContent::Frame {
            thickness, inner, ..
        } => {
            let t = em(thickness);
            let (min, max) = (
                Vec2::new(x, baseline - em(&b.height)),
                Vec2::new(x + em(&b.width), baseline + em(&b.depth)),
            );
            rectangle(out, min, Vec2::new(max.x, min.y + t));
            rectangle(out, Vec2::new(min.x, max.y - t), max);
            rectangle(out, min, Vec2::new(min.x + t, max.y));
            rectangle(out, Vec2::new(max.x - t, min.y), max);
            emit(inner, font, x, baseline, out)?;
        }
        BoxContent::Line {
            x1,
            y1,
            x2,
            y2,
            thickness,
        } => {
            // A stroke as the quadrilateral it covers.
            let a = Vec2::new(x + em(x1), baseline - em(y1));
            let b = Vec2::new(x + em(x2), baseline - em(y2));
            let n = (b - a).perp().normalize_or_zero() * (0.5 * em(thickness));
            out.extend([
                PathOp::Move(a + n),
                PathOp::Line(b + n),
                PathOp::Line(b - n),
                PathOp::Line(a - n),
                PathOp::Close,
            ]);
        }
    }
    Ok(())
}

fn rectangle(out: &mut Vec<PathOp>, min: Vec2, max: Vec2) {
    if max.x > min.x && max.y > min.y {
        // Wound as the face's outlines are (clockwise on the screen), so that the non-zero
        // rule adds rather than cancels where a rule touches a glyph.
        out.extend([
            PathOp::Move(min),
            PathOp::Line(Vec2::new(max.x, min.y)),
            PathOp::Line(max),
            PathOp::Line(Vec2::new(min.x, max.y)),
            PathOp::Close,
        ]);
    }
}

/// Font units (y up) to ems on the screen (y down) from a glyph's origin.
struct Pen<'a> {
    out: &'a mut Vec<PathOp>,
    origin: Vec2,
    k: f32,
}

impl Pen<'_> {
    fn at(&self, x: f32, y: f32) -> Vec2 {
        self.origin + Vec2::new(x, -y) * self.k
    }
}

impl latex_rust::ttf_parser::OutlineBuilder for Pen<'_> {
    fn move_to(&mut self, x: f32, y: f32) {
        let p = self.at(x, y);
        self.out.push(PathOp::Move(p));
    }
    fn line_to(&mut self, x: f32, y: f32) {
        let p = self.at(x, y);
        self.out.push(PathOp::Line(p));
    }
    fn quad_to(&mut self, x1: f32, y1: f32, x: f32, y: f32) {
        let (c, p) = (self.at(x1, y1), self.at(x, y));
        self.out.push(PathOp::Quad(c, p));
    }
    fn curve_to(&mut self, x1: f32, y1: f32, x2: f32, y2: f32, x: f32, y: f32) {
        let (c1, c2, p) = (self.at(x1, y1), self.at(x2, y2), self.at(x, y));
        self.out.push(PathOp::Cubic(c1, c2, p));
    }
    fn close(&mut self) {
        self.out.push(PathOp::Close);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The outline's ink box (its points; control points lie near for these glyphs).
    fn ink(m: &MathText) -> (Vec2, Vec2) {
        let points = m.outline.iter().flat_map(|op| match *op {
            PathOp::Move(p) | PathOp::Line(p) => vec![p],
            PathOp::Quad(c, p) => vec![c, p],
            PathOp::Cubic(a, b, p) => vec![a, b, p],
            PathOp::Close => vec![],
        });
        points.fold(
            (Vec2::splat(f32::MAX), Vec2::splat(f32::MIN)),
            |(lo, hi), p| (lo.min(p), hi.max(p)),
        )
    }

    fn laid(text: &str) -> Arc<MathText> {
        math_text(text).expect("math").expect("laid out")
    }

    #[test]
    fn plain_text_and_escaped_dollars_are_not_math() {
        assert!(math_text("ω × r").is_none());
        assert!(math_text(r"costs \$5").is_none());
        assert_eq!(
            tex_source(r"a \$ and $x$"),
            Some(Ok(r"\text{a \$ and }{x}".into()))
        );
        // TeX's special characters outside the dollars are letters.
        for text in [r"cost \$5 at $x$", r"a{b}_c #1 50% & $x$", r"a\b $x$"] {
            let m = math_text(text).expect("math");
            assert!(m.is_ok(), "{text}: {m:?}");
        }
    }

    #[test]
    fn a_subscript_sits_below_the_baseline_and_is_smaller() {
        let base = laid(r"$\omega$");
        let sub = laid(r"$\omega_{x'}$");
        assert!(
            sub.width > base.width + 0.3,
            "{} vs {}",
            sub.width,
            base.width
        );
        // The x′ reaches below ω's baseline (y down: positive).
        let (_, hi) = ink(&sub);
        assert!(hi.y > 0.15, "the subscript's bottom at {}", hi.y);
        assert!(sub.depth > base.depth + 0.1);
    }

    #[test]
    fn a_dot_accent_sits_above_its_letter() {
        let phi = laid(r"$\phi$");
        let dot = laid(r"$\dot\phi$");
        let (lo_phi, _) = ink(&phi);
        let (lo_dot, _) = ink(&dot);
        // The dot adds ink above φ (y down: more negative) and a closed contour.
        assert!(lo_dot.y < lo_phi.y - 0.05, "{} vs {}", lo_dot.y, lo_phi.y);
        let contours = |m: &MathText| m.outline.iter().filter(|op| **op == PathOp::Close).count();
        assert!(contours(&dot) > contours(&phi));
    }

    #[test]
    fn text_beside_math_is_one_line() {
        let m = laid(r"angle $\chi = 137.8^\circ$");
        let alone = laid(r"$\chi = 137.8^\circ$");
        assert!(m.width > alone.width + 1.5);
        let (lo, hi) = ink(&m);
        assert!(lo.x >= -0.05 && hi.x <= m.width + 0.05);
        assert!(lo.y > -1.0 && hi.y < 0.5);
    }

    #[test]
    fn the_box_is_centred_where_a_plain_label_is() {
        let m = laid(r"$\vec L$");
        let o = m.origin(Vec2::new(100.0, 50.0), 20.0);
        let e = m.extent(20.0);
        assert_eq!(o, o.round());
        assert!((o.x + 0.5 * e.x - 100.0).abs() <= 0.5);
        // Top of the box at centre − half its height.
        assert!((o.y - m.height * 20.0 - (50.0 - 0.5 * e.y)).abs() <= 0.5);
    }

    #[test]
    fn built_in_symbols_read_as_tex_and_words_stay_text() {
        for (plain, tex) in [
            ("x′", "$x'$"),
            ("φ\u{307}", r"$\dot{\varphi}$"),
            ("χ = 137.8°", r"$\chi = 137.8^\circ$"),
            ("e₃", "$e_3$"),
            ("ω × r", r"$\omega \times  r$"),
            ("2", "$2$"),
        ] {
            assert_eq!(symbol_as_tex(plain).as_deref(), Some(tex), "{plain}");
            assert!(matches!(math_text(tex), Some(Ok(_))), "{tex}");
        }
        for words in ["polhode", "invariable plane", "body cone", ""] {
            assert_eq!(symbol_as_tex(words), None, "{words}");
        }
    }

    #[test]
    fn bad_tex_is_an_error_in_words() {
        let err = |t: &str| math_text(t).expect("math").expect_err("bad");
        assert!(err(r"$\foo$").contains(r"\foo"), "{}", err(r"$\foo$"));
        assert!(
            err(r"$\frac{1}{2$").contains("unmatched"),
            "{}",
            err(r"$\frac{1}{2$")
        );
        assert!(err(r"$x").contains("closes"));
    }
}
