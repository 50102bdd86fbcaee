//! The `[figure]` section: what to draw and how, every default settled by motion type.

use serde::Deserialize;

use super::MAX_LENGTH;
use super::array::Array;

/// Zoom factors beyond these draw nothing useful (a speck, or the inside of one edge).
const ZOOM_RANGE: std::ops::RangeInclusive<f64> = 1e-3..=1e3;

/// How parts of lines hidden behind the box are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum HiddenStyle {
    /// Dashed (the textbook's hidden lines).
    Dashed,
    /// Faded.
    Faded,
    /// Not drawn.
    Omitted,
    /// Drawn through the box as if visible.
    Shown,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CameraKind {
    Orthographic,
    Perspective,
}

/// The `[figure]` section as written (every key optional).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawFigure {
    pub camera: Option<CameraKind>,
    pub azimuth_deg: Option<f64>,
    pub elevation_deg: Option<f64>,
    pub distance: Option<f64>,
    pub fov_deg: Option<f64>,
    pub eye: Option<Array<f64, 3>>,
    pub target: Option<Array<f64, 3>>,
    pub zoom: Option<f64>,
    pub background: Option<String>,
    pub msaa: Option<u32>,
    #[serde(rename = "box")]
    pub show_box: Option<bool>,
    pub box_color: Option<String>,
    pub box_opacity: Option<f64>,
    pub edges: Option<bool>,
    pub space_axes: Option<bool>,
    pub body_axes: Option<bool>,
    pub line_of_nodes: Option<bool>,
    pub angle_arcs: Option<bool>,
    pub intermediate_axes: Option<bool>,
    pub omega: Option<bool>,
    pub angular_momentum: Option<bool>,
    pub trail: Option<bool>,
    pub trail_duration: Option<f64>,
    pub euler_axis: Option<bool>,
    pub labels: Option<bool>,
    pub label_size: Option<f64>,
    pub line_width: Option<f64>,
    pub hidden: Option<HiddenStyle>,
    pub style: Option<RawStyle>,
    pub view: Option<ViewChoice>,
    pub line_gaps: Option<bool>,
    pub font: Option<String>,
    pub vector: Option<Vec<RawVector>>,
    pub point: Option<Vec<RawPoint>>,
    pub text: Option<Vec<RawText>>,
    pub trail_of: Option<RawTrailOf>,
    pub poinsot: Option<bool>,
    pub cones: Option<bool>,
    pub panels: Option<RawPanels>,
    pub moving_point: Option<RawMovingPoint>,
    pub views: Option<Vec<RawView>>,
    pub views_per_row: Option<u32>,
}

/// One of `[[figure.views]]` as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawView {
    pub caption: Option<String>,
    pub steps: Option<Vec<(String, f64)>>,
    pub azimuth_deg: Option<f64>,
    pub elevation_deg: Option<f64>,
}

/// One of several views in one figure: its own rotations and caption.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewSpec {
    pub caption: String,
    /// The view's own `steps` (else the motion's).
    pub steps: Option<Vec<crate::dynamics::RotationStep>>,
    /// The view's own viewpoint (else the figure's).
    pub azimuth_deg: Option<f64>,
    pub elevation_deg: Option<f64>,
}

/// Most views in one figure.
pub const MAX_VIEWS: usize = 16;

fn resolve_views(raw: &RawFigure, motion_type: &str) -> Result<(Vec<ViewSpec>, u32), String> {
    let Some(list) = &raw.views else {
        if raw.views_per_row.is_some() {
            return Err(
                "`figure.views_per_row` lays out `[[figure.views]]`; there are none".into(),
            );
        }
        return Ok((Vec::new(), 1));
    };
    if motion_type != "rotations" {
        return Err(format!(
            "`figure.views` shows several `rotations` motions side by side; it does not apply to {motion_type}"
        ));
    }
    if list.is_empty() || list.len() > MAX_VIEWS {
        return Err(format!(
            "`figure.views`: 1 to {MAX_VIEWS} views, got {}",
            list.len()
        ));
    }
    if raw.panels.is_some() {
        return Err("`figure.views` and `figure.panels` cannot be combined yet: give one".into());
    }
    let mut views = Vec::new();
    for (i, v) in list.iter().enumerate() {
        let caption = v.caption.clone().unwrap_or_default();
        if caption.chars().count() > 120 {
            return Err(format!(
                "`figure.views[{i}].caption` must be at most 120 characters"
            ));
        }
        let steps = v
            .steps
            .as_ref()
            .map(|s| {
                super::rotation_steps(s).map_err(|e| format!("`figure.views[{i}].steps`: {e}"))
            })
            .transpose()?;
        for (key, v) in [
            ("azimuth_deg", v.azimuth_deg),
            ("elevation_deg", v.elevation_deg),
        ] {
            if let Some(x) = v
                && !x.is_finite()
            {
                return Err(format!("`figure.views[{i}].{key}` must be finite, got {x}"));
            }
        }
        if let Some(e) = v.elevation_deg
            && e.abs() >= 90.0
        {
            return Err(format!(
                "`figure.views[{i}].elevation_deg` must be strictly between −90 and 90, got {e}"
            ));
        }
        if (v.azimuth_deg.is_some() || v.elevation_deg.is_some()) && raw.eye.is_some() {
            return Err(format!(
                "`figure.views[{i}]` sets its own viewpoint, which `figure.eye` fixes for all"
            ));
        }
        views.push(ViewSpec {
            caption,
            steps,
            azimuth_deg: v.azimuth_deg,
            elevation_deg: v.elevation_deg,
        });
    }
    let per_row = raw.views_per_row.unwrap_or(views.len() as u32);
    if !(1..=8).contains(&per_row) {
        return Err(format!(
            "`figure.views_per_row` must be 1 to 8, got {per_row}"
        ));
    }
    Ok((views, per_row))
}

/// `[figure.moving_point]` as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMovingPoint {
    pub start: Array<f64, 3>,
    pub velocity: Array<f64, 3>,
}

/// A point moving at a constant velocity through the body (Example 11): r in body axes is
/// `start + velocity · t`, in scene lengths and per second.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovingPoint {
    pub start: [f64; 3],
    pub velocity: [f64; 3],
}

fn resolve_moving_point(raw: &Option<RawMovingPoint>) -> Result<Option<MovingPoint>, String> {
    let Some(raw) = raw else { return Ok(None) };
    for (key, v) in [("start", raw.start.0), ("velocity", raw.velocity.0)] {
        if v.iter().any(|c| !(c.is_finite() && c.abs() <= MAX_LENGTH)) {
            return Err(format!(
                "`figure.moving_point.{key}` must be finite and within ±{MAX_LENGTH:e}, got {v:?}"
            ));
        }
    }
    Ok(Some(MovingPoint {
        start: raw.start.0,
        velocity: raw.velocity.0,
    }))
}

/// `[figure.panels]` as written.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPanels {
    pub series: Option<Vec<String>>,
    pub position: Option<PanelPosition>,
    pub size: Option<f64>,
}

/// Where the panels go beside the view.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PanelPosition {
    #[default]
    Right,
    Below,
}

/// One time series a panel plots against t.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Series {
    /// ω₁, ω₂, ω₃: ω in body axes.
    Omega,
    /// The energy and |L|, each over its value at t = 0 (flat where conserved).
    Energy,
    /// φ, θ, ψ in degrees, unwrapped.
    Euler,
    /// e₀ … e₃, continuous along the motion (so a turn of 2π changes their sign).
    EulerParameters,
    /// The Cayley–Klein α = e₀ + i e₃ and β = e₂ + i e₁, as real and imaginary parts, carried
    /// along like the Euler parameters.
    CayleyKlein,
}

impl Series {
    pub const ALL: [Series; 5] = [
        Series::Omega,
        Series::Energy,
        Series::Euler,
        Series::EulerParameters,
        Series::CayleyKlein,
    ];

    /// The name in `series = [...]` and `--series`.
    pub fn name(self) -> &'static str {
        match self {
            Series::Omega => "omega",
            Series::Energy => "energy",
            Series::Euler => "euler",
            Series::EulerParameters => "euler_parameters",
            Series::CayleyKlein => "cayley_klein",
        }
    }

    /// A list of series names, checked: known, at least one, none twice.
    pub fn parse_list(names: &[String]) -> Result<Vec<Series>, String> {
        let mut out = Vec::new();
        for name in names {
            let Some(s) = Series::ALL.into_iter().find(|s| s.name() == name.trim()) else {
                let known: Vec<&str> = Series::ALL.iter().map(|s| s.name()).collect();
                return Err(format!(
                    "no series {name:?}; there are: {}",
                    known.join(", ")
                ));
            };
            if out.contains(&s) {
                return Err(format!("series {name:?} is listed twice"));
            }
            out.push(s);
        }
        if out.is_empty() {
            return Err("name at least one series".into());
        }
        Ok(out)
    }
}

/// `[figure.panels]`, checked.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelSpec {
    pub series: Vec<Series>,
    pub position: PanelPosition,
    /// The panels' share of the image's width (right) or height (below).
    pub size: f64,
}

impl PanelSpec {
    /// The part of the image left to the 3D view (see `Camera::window`).
    pub fn view_window(&self) -> [f32; 4] {
        let f = self.size as f32;
        match self.position {
            PanelPosition::Right => [0.0, 0.0, 1.0 - f, 1.0],
            PanelPosition::Below => [0.0, 0.0, 1.0, 1.0 - f],
        }
    }
}

fn resolve_panels(raw: Option<RawPanels>) -> Result<Option<PanelSpec>, String> {
    let Some(raw) = raw else { return Ok(None) };
    let series = match &raw.series {
        Some(names) => {
            Series::parse_list(names).map_err(|e| format!("`figure.panels.series`: {e}"))?
        }
        None => vec![Series::Omega, Series::Energy],
    };
    let position = raw.position.unwrap_or_default();
    let size = raw.size.unwrap_or(match position {
        PanelPosition::Right => 0.4,
        PanelPosition::Below => 0.36,
    });
    if !(size.is_finite() && (0.15..=0.7).contains(&size)) {
        return Err(format!(
            "`figure.panels.size` is the panels' share of the image, from 0.15 to 0.7; got {size}"
        ));
    }
    Ok(Some(PanelSpec {
        series,
        position,
        size,
    }))
}

/// Which frame a direction or point is given in.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Axes {
    /// Fixed in space.
    #[default]
    Space,
    /// Turning with the body (body axes x′, y′, z′).
    Body,
}

/// `[[figure.vector]]` as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawVector {
    pub direction: Array<f64, 3>,
    pub frame: Option<Axes>,
    pub length: Option<f64>,
    pub label: Option<String>,
    pub color: Option<String>,
}

/// `[[figure.point]]` as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPoint {
    pub position: Array<f64, 3>,
    pub frame: Option<Axes>,
    pub label: Option<String>,
    pub color: Option<String>,
}

/// `[[figure.text]]` as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawText {
    pub text: String,
    pub position: Array<f64, 2>,
    pub size: Option<f64>,
    pub color: Option<String>,
}

/// `figure.trail_of`: a body axis by name, or a point in body axes.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub(super) enum RawTrailOf {
    Axis(String),
    Point(Array<f64, 3>),
}

/// An extra arrow from the origin: a direction fixed in space or in the body.
#[derive(Debug, Clone, PartialEq)]
pub struct Annotation {
    /// A unit direction, or a point (scene lengths) for points.
    pub at: [f64; 3],
    pub frame: Axes,
    /// Vectors: a multiple of the body axes' drawn length.
    pub length: f64,
    pub label: String,
    pub color: Option<String>,
}

/// Text placed on the image.
#[derive(Debug, Clone, PartialEq)]
pub struct TextNote {
    pub text: String,
    /// Top-left corner, pixels at 720 lines from the image's top-left.
    pub position: [f64; 2],
    pub size: f64,
    pub color: Option<String>,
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
const MAX_ANNOTATIONS: usize = 64;

/// The scene's own additions to the figure, checked.
struct Annotations {
    vectors: Vec<Annotation>,
    points: Vec<Annotation>,
    texts: Vec<TextNote>,
    trail_of: TrailOf,
}

fn resolve_annotations(raw: &RawFigure) -> Result<Annotations, String> {
    let colour = |key: String, c: &Option<String>| match c {
        Some(c) if super::Color::from_hex(c).is_none() => {
            Err(format!("{key} must be #rrggbb or #rrggbbaa, got {c:?}"))
        }
        _ => Ok(()),
    };
    let text = |key: String, t: &Option<String>| match t {
        Some(t) if t.chars().count() > 64 => Err(format!("{key} must be at most 64 characters")),
        _ => Ok(()),
    };
    let count = |key: &str, n: usize| {
        if n > MAX_ANNOTATIONS {
            Err(format!(
                "`figure.{key}`: at most {MAX_ANNOTATIONS} of them, got {n}"
            ))
        } else {
            Ok(())
        }
    };
    let mut vectors = Vec::new();
    let raw_vectors = raw.vector.as_deref().unwrap_or_default();
    count("vector", raw_vectors.len())?;
    for (i, r) in raw_vectors.iter().enumerate() {
        let key = |k: &str| format!("`figure.vector[{i}].{k}`");
        let d = glam::DVec3::from_array(r.direction.0);
        if !(d.is_finite() && d.length() > 1e-12 && d.abs().max_element() <= MAX_LENGTH) {
            return Err(format!(
                "{} must be a non-zero, finite direction, got {:?}",
                key("direction"),
                r.direction.0
            ));
        }
        let length = r.length.unwrap_or(1.0);
        if !(length.is_finite() && length > 0.0 && length <= 10.0) {
            return Err(format!(
                "{} must be above 0 and at most 10 (body-axis lengths), got {length}",
                key("length")
            ));
        }
        colour(key("color"), &r.color)?;
        text(key("label"), &r.label)?;
        vectors.push(Annotation {
            at: d.normalize().to_array(),
            frame: r.frame.unwrap_or_default(),
            length,
            label: r.label.clone().unwrap_or_default(),
            color: r.color.clone(),
        });
    }
    let mut points = Vec::new();
    let raw_points = raw.point.as_deref().unwrap_or_default();
    count("point", raw_points.len())?;
    for (i, r) in raw_points.iter().enumerate() {
        let key = |k: &str| format!("`figure.point[{i}].{k}`");
        if r.position
            .0
            .iter()
            .any(|c| !(c.is_finite() && c.abs() <= MAX_LENGTH))
        {
            return Err(format!(
                "{} must be finite and within ±{MAX_LENGTH:e}, got {:?}",
                key("position"),
                r.position.0
            ));
        }
        colour(key("color"), &r.color)?;
        text(key("label"), &r.label)?;
        points.push(Annotation {
            at: r.position.0,
            frame: r.frame.unwrap_or_default(),
            length: 1.0,
            label: r.label.clone().unwrap_or_default(),
            color: r.color.clone(),
        });
    }
    let mut texts = Vec::new();
    let raw_texts = raw.text.as_deref().unwrap_or_default();
    count("text", raw_texts.len())?;
    for (i, r) in raw_texts.iter().enumerate() {
        let key = |k: &str| format!("`figure.text[{i}].{k}`");
        if r.text.chars().count() > 200 {
            return Err(format!("{} must be at most 200 characters", key("text")));
        }
        if r.position
            .0
            .iter()
            .any(|c| !(c.is_finite() && (-1e4..=1e5).contains(c)))
        {
            return Err(format!(
                "{} must be pixels at 720 lines, got {:?}",
                key("position"),
                r.position.0
            ));
        }
        let size = r.size.unwrap_or(22.0);
        if !(size.is_finite() && size > 0.0 && size <= 200.0) {
            return Err(format!(
                "{} must be above 0 and at most 200 pixels, got {size}",
                key("size")
            ));
        }
        colour(key("color"), &r.color)?;
        texts.push(TextNote {
            text: r.text.clone(),
            position: r.position.0,
            size,
            color: r.color.clone(),
        });
    }
    let trail_of = match &raw.trail_of {
        None => TrailOf::Axis(2),
        Some(RawTrailOf::Axis(name)) => {
            let plain: String = name.chars().filter(|c| !matches!(c, '′' | '\'')).collect();
            match plain.as_str() {
                "x" => TrailOf::Axis(0),
                "y" => TrailOf::Axis(1),
                "z" => TrailOf::Axis(2),
                _ => {
                    return Err(format!(
                        "`figure.trail_of` is a body axis (\"x′\", \"y′\" or \"z′\") or a point [x, y, z] in body axes, got {name:?}"
                    ));
                }
            }
        }
        Some(RawTrailOf::Point(p)) => {
            if p.0
                .iter()
                .any(|c| !(c.is_finite() && c.abs() <= MAX_LENGTH))
            {
                return Err(format!(
                    "`figure.trail_of` must be finite and within ±{MAX_LENGTH:e}, got {:?}",
                    p.0
                ));
            }
            TrailOf::Point(p.0)
        }
    };
    Ok(Annotations {
        vectors,
        points,
        texts,
        trail_of,
    })
}

/// `figure.view`: the viewpoint as given, or chosen for readability.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ViewChoice {
    /// `azimuth_deg` and `elevation_deg` (or `eye`) as given.
    Fixed,
    /// The azimuth and elevation that keep every labelled direction and arc readable over the
    /// motion.
    Auto,
}

/// A colour scheme for the whole figure.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Theme {
    /// Colour-blind-safe hues (Okabe–Ito) on white: screens and the web.
    #[default]
    Light,
    /// Light lines on a dark slate: slides in a dark room.
    Dark,
    /// Black and greys, told apart by weight and dashes: print.
    Print,
}

/// The parts of a figure that can be styled one by one, by their `[figure.style.NAME]` name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Element {
    SpaceX,
    SpaceY,
    SpaceZ,
    BodyX,
    BodyY,
    BodyZ,
    LineOfNodes,
    Omega,
    AngularMomentum,
    Phi,
    Theta,
    Psi,
    EulerAxis,
    Chi,
    Trail,
    Edges,
    Intermediate,
    Ellipsoid,
    InvariablePlane,
    Polhode,
    Herpolhode,
    BodyCone,
    SpaceCone,
    Position,
    BodyRate,
    Transport,
    SpaceRate,
}

impl Element {
    pub const ALL: [Element; 27] = [
        Element::SpaceX,
        Element::SpaceY,
        Element::SpaceZ,
        Element::BodyX,
        Element::BodyY,
        Element::BodyZ,
        Element::LineOfNodes,
        Element::Omega,
        Element::AngularMomentum,
        Element::Phi,
        Element::Theta,
        Element::Psi,
        Element::EulerAxis,
        Element::Chi,
        Element::Trail,
        Element::Edges,
        Element::Intermediate,
        Element::Ellipsoid,
        Element::InvariablePlane,
        Element::Polhode,
        Element::Herpolhode,
        Element::BodyCone,
        Element::SpaceCone,
        Element::Position,
        Element::BodyRate,
        Element::Transport,
        Element::SpaceRate,
    ];

    /// The name in `[figure.style.NAME]`.
    pub fn name(self) -> &'static str {
        match self {
            Element::SpaceX => "space_x",
            Element::SpaceY => "space_y",
            Element::SpaceZ => "space_z",
            Element::BodyX => "body_x",
            Element::BodyY => "body_y",
            Element::BodyZ => "body_z",
            Element::LineOfNodes => "line_of_nodes",
            Element::Omega => "omega",
            Element::AngularMomentum => "angular_momentum",
            Element::Phi => "phi",
            Element::Theta => "theta",
            Element::Psi => "psi",
            Element::EulerAxis => "euler_axis",
            Element::Chi => "chi",
            Element::Trail => "trail",
            Element::Edges => "edges",
            Element::Intermediate => "intermediate",
            Element::Ellipsoid => "ellipsoid",
            Element::InvariablePlane => "invariable_plane",
            Element::Polhode => "polhode",
            Element::Herpolhode => "herpolhode",
            Element::BodyCone => "body_cone",
            Element::SpaceCone => "space_cone",
            Element::Position => "position",
            Element::BodyRate => "body_rate",
            Element::Transport => "transport",
            Element::SpaceRate => "space_rate",
        }
    }
}

/// One element's overrides as written.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawElementStyle {
    pub color: Option<String>,
    pub width: Option<f64>,
    pub label: Option<String>,
    pub label_size: Option<f64>,
    pub label_color: Option<String>,
}

/// `[figure.style]` as written: a theme and any element's overrides.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawStyle {
    pub theme: Option<Theme>,
    pub space_x: Option<RawElementStyle>,
    pub space_y: Option<RawElementStyle>,
    pub space_z: Option<RawElementStyle>,
    pub body_x: Option<RawElementStyle>,
    pub body_y: Option<RawElementStyle>,
    pub body_z: Option<RawElementStyle>,
    pub line_of_nodes: Option<RawElementStyle>,
    pub omega: Option<RawElementStyle>,
    pub angular_momentum: Option<RawElementStyle>,
    pub phi: Option<RawElementStyle>,
    pub theta: Option<RawElementStyle>,
    pub psi: Option<RawElementStyle>,
    pub euler_axis: Option<RawElementStyle>,
    pub chi: Option<RawElementStyle>,
    pub trail: Option<RawElementStyle>,
    pub edges: Option<RawElementStyle>,
    pub intermediate: Option<RawElementStyle>,
    pub ellipsoid: Option<RawElementStyle>,
    pub invariable_plane: Option<RawElementStyle>,
    pub polhode: Option<RawElementStyle>,
    pub herpolhode: Option<RawElementStyle>,
    pub body_cone: Option<RawElementStyle>,
    pub space_cone: Option<RawElementStyle>,
    pub position: Option<RawElementStyle>,
    pub body_rate: Option<RawElementStyle>,
    pub transport: Option<RawElementStyle>,
    pub space_rate: Option<RawElementStyle>,
}

impl RawStyle {
    fn elements(self) -> [(Element, Option<RawElementStyle>); 27] {
        [
            (Element::SpaceX, self.space_x),
            (Element::SpaceY, self.space_y),
            (Element::SpaceZ, self.space_z),
            (Element::BodyX, self.body_x),
            (Element::BodyY, self.body_y),
            (Element::BodyZ, self.body_z),
            (Element::LineOfNodes, self.line_of_nodes),
            (Element::Omega, self.omega),
            (Element::AngularMomentum, self.angular_momentum),
            (Element::Phi, self.phi),
            (Element::Theta, self.theta),
            (Element::Psi, self.psi),
            (Element::EulerAxis, self.euler_axis),
            (Element::Chi, self.chi),
            (Element::Trail, self.trail),
            (Element::Edges, self.edges),
            (Element::Intermediate, self.intermediate),
            (Element::Ellipsoid, self.ellipsoid),
            (Element::InvariablePlane, self.invariable_plane),
            (Element::Polhode, self.polhode),
            (Element::Herpolhode, self.herpolhode),
            (Element::BodyCone, self.body_cone),
            (Element::SpaceCone, self.space_cone),
            (Element::Position, self.position),
            (Element::BodyRate, self.body_rate),
            (Element::Transport, self.transport),
            (Element::SpaceRate, self.space_rate),
        ]
    }
}

/// One element's overrides, checked. `None` keeps the theme's.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ElementStyle {
    /// `#rrggbb[aa]`.
    pub color: Option<String>,
    /// Line width in pixels at 720 lines (before `figure.line_width`'s scale).
    pub width: Option<f64>,
    /// The label's text; empty hides the label.
    pub label: Option<String>,
    pub label_size: Option<f64>,
    pub label_color: Option<String>,
}

/// The figure's style: a theme and overrides by element.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Style {
    pub theme: Theme,
    pub elements: std::collections::BTreeMap<Element, ElementStyle>,
}

impl Style {
    pub fn element(&self, e: Element) -> Option<&ElementStyle> {
        self.elements.get(&e)
    }
}

fn resolve_style(raw: Option<RawStyle>) -> Result<Style, String> {
    let Some(raw) = raw else {
        return Ok(Style::default());
    };
    let theme = raw.theme.unwrap_or_default();
    let mut elements = std::collections::BTreeMap::new();
    for (element, e) in raw.elements() {
        let Some(e) = e else { continue };
        let name = element.name();
        let key = |k: &str| format!("`figure.style.{name}.{k}`");
        for (k, c) in [("color", &e.color), ("label_color", &e.label_color)] {
            if let Some(c) = c
                && super::Color::from_hex(c).is_none()
            {
                return Err(format!(
                    "{} must be #rrggbb or #rrggbbaa, got {c:?}",
                    key(k)
                ));
            }
        }
        if let Some(w) = e.width
            && !(w.is_finite() && w > 0.0 && w <= 50.0)
        {
            return Err(format!(
                "{} must be above 0 and at most 50 pixels, got {w}",
                key("width")
            ));
        }
        if let Some(z) = e.label_size
            && !(z.is_finite() && z > 0.0 && z <= 200.0)
        {
            return Err(format!(
                "{} must be above 0 and at most 200 pixels, got {z}",
                key("label_size")
            ));
        }
        if let Some(l) = &e.label
            && l.chars().count() > 64
        {
            return Err(format!("{} must be at most 64 characters", key("label")));
        }
        elements.insert(
            element,
            ElementStyle {
                color: e.color,
                width: e.width,
                label: e.label,
                label_size: e.label_size,
                label_color: e.label_color,
            },
        );
    }
    Ok(Style { theme, elements })
}

/// What to draw, settled.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureSpec {
    pub camera: CameraKind,
    pub azimuth_deg: f64,
    pub elevation_deg: f64,
    /// Perspective camera distance; `None` fits the axes.
    pub distance: Option<f64>,
    pub fov_deg: f64,
    pub eye: Option<[f64; 3]>,
    pub target: Option<[f64; 3]>,
    pub zoom: f64,
    /// `#rrggbb[aa]` or `transparent`.
    pub background: String,
    /// Samples per pixel, 1 or 4; `None` lets the renderer choose (see [`FigureSpec::msaa_request`]).
    pub msaa: Option<u32>,
    pub show_box: bool,
    pub box_color: String,
    pub box_opacity: f64,
    pub edges: bool,
    pub space_axes: bool,
    pub body_axes: bool,
    pub line_of_nodes: bool,
    pub angle_arcs: bool,
    pub intermediate_axes: bool,
    pub omega: bool,
    pub angular_momentum: bool,
    pub trail: bool,
    pub trail_duration: f64,
    pub euler_axis: bool,
    pub labels: bool,
    pub label_size: f64,
    pub line_width: f64,
    pub hidden: HiddenStyle,
    pub style: Style,
    /// Choose azimuth and elevation for readability (`figure.view = "auto"`, `--auto-view`).
    pub auto_view: bool,
    /// `[[figure.vector]]`: extra arrows from the origin.
    pub vectors: Vec<Annotation>,
    /// `[[figure.point]]`: marked points.
    pub points: Vec<Annotation>,
    /// `[[figure.text]]`: text on the image.
    pub texts: Vec<TextNote>,
    /// What the trail traces (default: the tip of z′).
    pub trail_of: TrailOf,
    /// A small gap in the line behind where two straight lines cross on the image.
    pub line_gaps: bool,
    /// The face of labels and captions.
    pub typeface: super::Typeface,
    /// Poinsot's construction (torque-free motion): the inertia ellipsoid rolling on the
    /// invariable plane, with the polhode and herpolhode traced over the trail's time.
    pub poinsot: bool,
    /// The body and space cones of a symmetric body's torque-free motion.
    pub cones: bool,
    /// `[figure.panels]`: time series beside the view.
    pub panels: Option<PanelSpec>,
    /// `[figure.moving_point]`: a point moving through the body, with its velocities.
    pub moving_point: Option<MovingPoint>,
    /// `[[figure.views]]`: several bodies side by side, each with its own rotations.
    pub views: Vec<ViewSpec>,
    /// Views in a row before the next row starts.
    pub views_per_row: u32,
}

impl FigureSpec {
    /// The sample count to ask the renderer for: the scene's, or 4 where the box is drawn
    /// without its (anti-aliased) edge lines, or `None` to let the renderer choose.
    pub fn msaa_request(&self) -> Option<u32> {
        self.msaa.or((self.show_box && !self.edges).then_some(4))
    }

    /// Fills in defaults: the Euler-angle constructions for prescribed motions, ω, L and the
    /// z′ trail for dynamic ones.
    pub(super) fn resolve(raw: RawFigure, motion_type: &str) -> Result<Self, String> {
        // Keys drawn from one motion type's construction are mistakes on another.
        if raw.euler_axis == Some(true) && motion_type != "euler_theorem" {
            return Err(format!(
                "`figure.euler_axis` draws Euler's axis of an euler_theorem motion; it does not apply to {motion_type}"
            ));
        }
        for (key, on) in [("poinsot", raw.poinsot), ("cones", raw.cones)] {
            if on == Some(true) && motion_type != "torque_free" {
                return Err(format!(
                    "`figure.{key}` draws a construction of torque-free motion; it does not apply to {motion_type}"
                ));
            }
        }
        let construction = raw.poinsot == Some(true) || raw.cones == Some(true);
        let dynamic = matches!(motion_type, "torque_free" | "heavy_top");
        let euler_figure = matches!(motion_type, "euler_sweep" | "euler_rates" | "euler_theorem");
        let Annotations {
            vectors,
            points,
            texts,
            trail_of,
        } = resolve_annotations(&raw)?;
        let (views, views_per_row) = resolve_views(&raw, motion_type)?;
        let style = resolve_style(raw.style)?;
        let (background, box_color) = match style.theme {
            Theme::Light => ("#ffffff", "#e9e4d8"),
            Theme::Dark => ("#17191e", "#5d6470"),
            Theme::Print => ("#ffffff", "#f0f0f0"),
        };
        let spec = FigureSpec {
            camera: raw.camera.unwrap_or(CameraKind::Orthographic),
            azimuth_deg: raw.azimuth_deg.unwrap_or(28.0),
            elevation_deg: raw.elevation_deg.unwrap_or(20.0),
            distance: raw.distance,
            fov_deg: raw.fov_deg.unwrap_or(30.0),
            eye: raw.eye.map(|a| a.0),
            target: raw.target.map(|a| a.0),
            zoom: raw.zoom.unwrap_or(1.0),
            background: raw.background.unwrap_or_else(|| background.into()),
            msaa: raw.msaa,
            show_box: raw.show_box.unwrap_or(true),
            box_color: raw.box_color.unwrap_or_else(|| box_color.into()),
            box_opacity: raw.box_opacity.unwrap_or(1.0),
            edges: raw.edges.unwrap_or(true),
            space_axes: raw.space_axes.unwrap_or(true),
            body_axes: raw.body_axes.unwrap_or(true),
            line_of_nodes: raw.line_of_nodes.unwrap_or(euler_figure),
            angle_arcs: raw.angle_arcs.unwrap_or(euler_figure),
            intermediate_axes: raw.intermediate_axes.unwrap_or(false),
            omega: raw.omega.unwrap_or(dynamic),
            angular_momentum: raw.angular_momentum.unwrap_or(dynamic),
            // The constructions trace their own curves.
            trail: raw.trail.unwrap_or(dynamic && !construction),
            trail_duration: raw.trail_duration.unwrap_or(3.0),
            euler_axis: raw.euler_axis.unwrap_or(motion_type == "euler_theorem"),
            labels: raw.labels.unwrap_or(true),
            label_size: raw.label_size.unwrap_or(22.0),
            line_width: raw.line_width.unwrap_or(1.0),
            hidden: raw.hidden.unwrap_or(HiddenStyle::Dashed),
            style,
            auto_view: raw.view == Some(ViewChoice::Auto),
            vectors,
            points,
            texts,
            trail_of,
            line_gaps: raw.line_gaps.unwrap_or(true),
            poinsot: raw.poinsot.unwrap_or(false),
            cones: raw.cones.unwrap_or(false),
            moving_point: resolve_moving_point(&raw.moving_point)?,
            views,
            views_per_row,
            panels: resolve_panels(raw.panels)?,
            typeface: match raw.font.as_deref() {
                None | Some("sans") => super::Typeface::Sans,
                Some("serif") => super::Typeface::Serif,
                Some(other) => {
                    return Err(format!(
                        "`figure.font` is \"sans\" (DejaVu Sans) or \"serif\" (DejaVu Serif), both embedded so the output is the same everywhere; got {other:?} (font files are not read)"
                    ));
                }
            },
        };
        if spec.auto_view && spec.eye.is_some() {
            return Err(
                "`figure.view = \"auto\"` chooses the azimuth and elevation; it cannot move an eye placed by `figure.eye`".into(),
            );
        }
        let finite = [
            ("azimuth_deg", spec.azimuth_deg),
            ("elevation_deg", spec.elevation_deg),
            ("fov_deg", spec.fov_deg),
            ("zoom", spec.zoom),
            ("box_opacity", spec.box_opacity),
            ("trail_duration", spec.trail_duration),
            ("label_size", spec.label_size),
            ("line_width", spec.line_width),
        ];
        for (key, v) in finite {
            if !v.is_finite() {
                return Err(format!("`figure.{key}` must be finite, got {v:?}"));
            }
        }
        if !(spec.fov_deg > 1.0 && spec.fov_deg < 170.0) {
            return Err(format!(
                "`figure.fov_deg` must be between 1 and 170, got {}",
                spec.fov_deg
            ));
        }
        if spec.elevation_deg.abs() >= 90.0 {
            return Err(format!(
                "`figure.elevation_deg` must be strictly between −90 and 90, got {}",
                spec.elevation_deg
            ));
        }
        for (key, v) in [
            ("zoom", spec.zoom),
            ("label_size", spec.label_size),
            ("line_width", spec.line_width),
        ] {
            if v <= 0.0 {
                return Err(format!("`figure.{key}` must be positive, got {v}"));
            }
        }
        if !ZOOM_RANGE.contains(&spec.zoom) {
            return Err(format!(
                "`figure.zoom` must be between {} and {}, got {:?}",
                ZOOM_RANGE.start(),
                ZOOM_RANGE.end(),
                spec.zoom
            ));
        }
        if spec.trail_duration < 0.0 {
            return Err(format!(
                "`figure.trail_duration` must not be negative, got {}",
                spec.trail_duration
            ));
        }
        if !(0.0..=1.0).contains(&spec.box_opacity) {
            return Err(format!(
                "`figure.box_opacity` must be in [0, 1], got {}",
                spec.box_opacity
            ));
        }
        if let Some(d) = spec.distance
            && !(d.is_finite() && d > 0.0 && d <= MAX_LENGTH)
        {
            return Err(format!(
                "`figure.distance` must be positive and at most {MAX_LENGTH:e}, got {d}"
            ));
        }
        for (key, v) in [("eye", spec.eye), ("target", spec.target)] {
            if let Some(v) = v
                && v.iter().any(|c| !(c.is_finite() && c.abs() <= MAX_LENGTH))
            {
                return Err(format!(
                    "`figure.{key}` must be finite and within ±{MAX_LENGTH:e}, got {v:?}"
                ));
            }
        }
        if let Some(e) = spec.eye
            && e == spec.target.unwrap_or([0.0; 3])
        {
            return Err("`figure.eye` must differ from `figure.target`".into());
        }
        if let Some(m) = spec.msaa
            && !matches!(m, 1 | 4)
        {
            return Err(format!(
                "`figure.msaa` must be 1 or 4 (the sample counts every adapter has), got {}",
                m
            ));
        }
        if spec.background != "transparent" && super::Color::from_hex(&spec.background).is_none() {
            return Err(format!(
                "`figure.background` must be #rrggbb, #rrggbbaa or \"transparent\", got {:?}",
                spec.background
            ));
        }
        if super::Color::from_hex(&spec.box_color).is_none() {
            return Err(format!(
                "`figure.box_color` must be #rrggbb or #rrggbbaa, got {:?}",
                spec.box_color
            ));
        }
        Ok(spec)
    }
}
