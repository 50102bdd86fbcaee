//! Annotations: `figure.axes`, `[[figure.vector]]`, `[[figure.point]]`, `[[figure.text]]` and
//! `figure.trail_of`.

use serde::Deserialize;

use super::*;

/// Which frame a direction or point is given in.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Axes {
    /// Fixed in space.
    #[default]
    Space,
    /// Turning with the body (body axes x′, y′, z′).
    Body,
}

/// `[[figure.vector]]` as written.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(rename = "Vector")]
pub(crate) struct RawVector {
    pub direction: Array<f64, 3>,
    pub frame: Option<Axes>,
    pub length: Option<f64>,
    pub label: Option<String>,
    pub color: Option<Color>,
}

/// `[[figure.point]]` as written.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(rename = "Point")]
pub(crate) struct RawPoint {
    pub position: Array<f64, 3>,
    pub frame: Option<Axes>,
    pub label: Option<String>,
    pub color: Option<Color>,
}

/// `[[figure.text]]` as written.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(rename = "Text")]
pub(crate) struct RawText {
    pub text: String,
    pub position: Array<f64, 2>,
    pub size: Option<f64>,
    pub color: Option<Color>,
}

/// `figure.trail_of`: a body axis by name, or a point in body axes.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(untagged)]
#[schemars(rename = "TrailOf")]
pub(crate) enum RawTrailOf {
    Axis(String),
    Point(Array<f64, 3>),
}

/// An extra arrow from the origin: a direction fixed in space or in the body.
#[derive(Debug, Clone, PartialEq)]
pub struct Annotation {
    /// A unit direction, or a point (scene lengths) for points.
    pub at: [f64; 3],
    /// The axes the direction or point is given in.
    pub frame: Axes,
    /// Vectors: a multiple of the body axes' drawn length.
    pub length: f64,
    /// Its label (empty: none).
    pub label: String,
    /// Its colour; `None`: the theme's ink.
    pub color: Option<Color>,
}

/// Text placed on the image.
#[derive(Debug, Clone, PartialEq)]
pub struct TextNote {
    /// The text.
    pub text: String,
    /// Top-left corner, pixels at 720 lines from the image's top-left.
    pub position: [f64; 2],
    /// Its size, pixels at 720 lines.
    pub size: f64,
    /// Its colour; `None`: the theme's ink.
    pub color: Option<Color>,
}

/// What the trail follows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TrailOf {
    /// The tip of body axis 0 (x′), 1 (y′) or 2 (z′), at the body axes' drawn length.
    Axis(usize),
    /// A point fixed in the body, in body axes (scene lengths).
    Point([f64; 3]),
}

/// At most this many vectors, points or texts (each is drawn every frame).
pub(super) const MAX_ANNOTATIONS: usize = 64;

/// The scene's own additions to the figure, checked.
pub(super) struct Annotations {
    pub(super) vectors: Vec<Annotation>,
    pub(super) points: Vec<Annotation>,
    pub(super) texts: Vec<TextNote>,
    pub(super) trail_of: TrailOf,
}

/// A label of the scene's own: at most 64 characters, its `$…$` math well formed. `path` is
/// the key below `figure`, e.g. `vector[2].label`.
fn check_text(path: String, t: &Option<String>) -> Result<(), FigureError> {
    match t {
        Some(t) if t.chars().count() > 64 => Err(bad(
            &path,
            format!("`figure.{path}` must be at most 64 characters"),
        )),
        Some(t) => {
            crate::math::check_label(&format!("`figure.{path}`"), t).map_err(|m| bad(path, m))
        }
        None => Ok(()),
    }
}

/// At most [`MAX_ANNOTATIONS`] of one kind.
fn check_count(key: &str, n: usize) -> Result<(), FigureError> {
    if n > MAX_ANNOTATIONS {
        return Err(bad(
            key,
            format!("`figure.{key}`: at most {MAX_ANNOTATIONS} of them, got {n}"),
        ));
    }
    Ok(())
}

pub(super) fn resolve_annotations(raw: &RawFigure) -> Result<Annotations, FigureError> {
    Ok(Annotations {
        vectors: vectors(raw)?,
        points: points(raw)?,
        texts: texts(raw)?,
        trail_of: trail_of(raw)?,
    })
}

/// `[[figure.vector]]`, checked.
fn vectors(raw: &RawFigure) -> Result<Vec<Annotation>, FigureError> {
    let mut vectors = Vec::new();
    let raw_vectors = raw.vector.as_deref().unwrap_or_default();
    check_count("vector", raw_vectors.len())?;
    for (i, r) in raw_vectors.iter().enumerate() {
        let path = |k: &str| format!("vector[{i}].{k}");
        let key = |k: &str| format!("`figure.{}`", path(k));
        let d = glam::DVec3::from_array(r.direction.0);
        if !(d.is_finite() && d.length() > 1e-12 && d.abs().max_element() <= MAX_LENGTH) {
            return Err(bad(
                path("direction"),
                format!(
                    "{} must be a non-zero, finite direction, got {:?}",
                    key("direction"),
                    r.direction.0
                ),
            ));
        }
        let length = r.length.unwrap_or(1.0);
        if !(length.is_finite() && length > 0.0 && length <= 10.0) {
            return Err(bad(
                path("length"),
                format!(
                    "{} must be above 0 and at most 10 (body-axis lengths), got {}",
                    key("length"),
                    crate::text::short_number(length)
                ),
            ));
        }
        check_text(path("label"), &r.label)?;
        vectors.push(Annotation {
            at: d.normalize().to_array(),
            frame: r.frame.unwrap_or_default(),
            length,
            label: r.label.clone().unwrap_or_default(),
            color: r.color,
        });
    }
    Ok(vectors)
}

/// `[[figure.point]]`, checked.
fn points(raw: &RawFigure) -> Result<Vec<Annotation>, FigureError> {
    let mut points = Vec::new();
    let raw_points = raw.point.as_deref().unwrap_or_default();
    check_count("point", raw_points.len())?;
    for (i, r) in raw_points.iter().enumerate() {
        let path = |k: &str| format!("point[{i}].{k}");
        let key = |k: &str| format!("`figure.{}`", path(k));
        if r.position
            .0
            .iter()
            .any(|c| !(c.is_finite() && c.abs() <= MAX_LENGTH))
        {
            return Err(bad(
                path("position"),
                format!(
                    "{} must be finite and within ±{MAX_LENGTH:e}, got {:?}",
                    key("position"),
                    r.position.0
                ),
            ));
        }
        check_text(path("label"), &r.label)?;
        points.push(Annotation {
            at: r.position.0,
            frame: r.frame.unwrap_or_default(),
            length: 1.0,
            label: r.label.clone().unwrap_or_default(),
            color: r.color,
        });
    }
    Ok(points)
}

/// `[[figure.text]]`, checked.
fn texts(raw: &RawFigure) -> Result<Vec<TextNote>, FigureError> {
    let mut texts = Vec::new();
    let raw_texts = raw.text.as_deref().unwrap_or_default();
    check_count("text", raw_texts.len())?;
    for (i, r) in raw_texts.iter().enumerate() {
        let path = |k: &str| format!("text[{i}].{k}");
        let key = |k: &str| format!("`figure.{}`", path(k));
        if r.text.chars().count() > 200 {
            return Err(bad(
                path("text"),
                format!("{} must be at most 200 characters", key("text")),
            ));
        }
        if r.position
            .0
            .iter()
            .any(|c| !(c.is_finite() && (-1e4..=1e5).contains(c)))
        {
            return Err(bad(
                path("position"),
                format!(
                    "{} must be pixels at 720 lines, got {:?}",
                    key("position"),
                    r.position.0
                ),
            ));
        }
        let size = r.size.unwrap_or(22.0);
        if !(size.is_finite() && size > 0.0 && size <= 200.0) {
            return Err(bad(
                path("size"),
                format!(
                    "{} must be above 0 and at most 200 pixels, got {}",
                    key("size"),
                    crate::text::short_number(size)
                ),
            ));
        }
        texts.push(TextNote {
            text: r.text.clone(),
            position: r.position.0,
            size,
            color: r.color,
        });
    }
    Ok(texts)
}

/// `figure.trail_of`: a body axis or a point in the body (default z′).
fn trail_of(raw: &RawFigure) -> Result<TrailOf, FigureError> {
    Ok(match &raw.trail_of {
        None => TrailOf::Axis(2),
        Some(RawTrailOf::Axis(name)) => {
            let plain: String = name.chars().filter(|c| !matches!(c, '′' | '\'')).collect();
            match plain.as_str() {
                "x" => TrailOf::Axis(0),
                "y" => TrailOf::Axis(1),
                "z" => TrailOf::Axis(2),
                _ => {
                    return Err(bad(
                        "trail_of",
                        format!(
                            "`figure.trail_of` is a body axis (\"x′\", \"y′\" or \"z′\") or a point [x, y, z] in body axes, got {name:?}"
                        ),
                    ));
                }
            }
        }
        Some(RawTrailOf::Point(p)) => {
            if p.0
                .iter()
                .any(|c| !(c.is_finite() && c.abs() <= MAX_LENGTH))
            {
                return Err(bad(
                    "trail_of",
                    format!(
                        "`figure.trail_of` must be finite and within ±{MAX_LENGTH:e}, got {:?}",
                        p.0
                    ),
                ));
            }
            TrailOf::Point(p.0)
        }
    })
}
