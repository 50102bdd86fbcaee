//! The figure's elements (axes, vectors, arcs, curves) and `[figure.style]`: each element's
//! colour, width, dash and label over its theme's.

use serde::Deserialize;

use super::*;

/// The parts of a figure that can be styled one by one, by their `[figure.style.NAME]` name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Element {
    /// Space axis x.
    SpaceX,
    /// Space axis y.
    SpaceY,
    /// Space axis z.
    SpaceZ,
    /// Body axis x′.
    BodyX,
    /// Body axis y′.
    BodyY,
    /// Body axis z′.
    BodyZ,
    /// The line of nodes N.
    LineOfNodes,
    /// The angular velocity ω.
    Omega,
    /// The angular momentum L.
    AngularMomentum,
    /// The arc of φ.
    Phi,
    /// The arc of θ.
    Theta,
    /// The arc of ψ.
    Psi,
    /// Euler's axis of the single rotation.
    EulerAxis,
    /// The arc of Euler's angle χ.
    Chi,
    /// The trail.
    Trail,
    /// The box's edges.
    Edges,
    /// The intermediate axes of the sweep.
    Intermediate,
    /// The inertia ellipsoid.
    Ellipsoid,
    /// Poinsot's invariable plane.
    InvariablePlane,
    /// The polhode (traced in the body).
    Polhode,
    /// The herpolhode (traced in the plane).
    Herpolhode,
    /// The body cone.
    BodyCone,
    /// The space cone.
    SpaceCone,
    /// The moving point's position r.
    Position,
    /// Its velocity as the body sees it.
    BodyRate,
    /// ω × r.
    Transport,
    /// Its velocity as space sees it.
    SpaceRate,
    /// The gimbal's outer ring (turned by the convention's first rotation).
    Ring1,
    /// The gimbal's middle ring.
    Ring2,
    /// The gimbal's inner ring, which holds the body.
    Ring3,
    /// The aligned axles near gimbal lock, and their label.
    GimbalLock,
}

impl Element {
    /// Every element, in the order `[figure.style]` lists them.
    pub const ALL: [Element; 31] = [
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
        Element::Ring1,
        Element::Ring2,
        Element::Ring3,
        Element::GimbalLock,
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
            Element::Ring1 => "ring_1",
            Element::Ring2 => "ring_2",
            Element::Ring3 => "ring_3",
            Element::GimbalLock => "gimbal_lock",
        }
    }
}

/// One element's overrides as written.
#[derive(Debug, Clone, Default, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(rename = "ElementStyle")]
pub(crate) struct RawElementStyle {
    pub color: Option<Color>,
    pub width: Option<f64>,
    pub label: Option<String>,
    pub label_size: Option<f64>,
    pub label_color: Option<Color>,
}

/// `[figure.style]` as written: a theme and any element's overrides.
#[derive(Debug, Clone, Default, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(rename = "Style")]
pub(crate) struct RawStyle {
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
    pub ring_1: Option<RawElementStyle>,
    pub ring_2: Option<RawElementStyle>,
    pub ring_3: Option<RawElementStyle>,
    pub gimbal_lock: Option<RawElementStyle>,
}

impl RawStyle {
    fn elements(self) -> [(Element, Option<RawElementStyle>); 31] {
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
            (Element::Ring1, self.ring_1),
            (Element::Ring2, self.ring_2),
            (Element::Ring3, self.ring_3),
            (Element::GimbalLock, self.gimbal_lock),
        ]
    }
}

/// One element's overrides, checked. `None` keeps the theme's.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ElementStyle {
    /// The line's (and, unless `label_color` says, the label's) colour.
    pub color: Option<Color>,
    /// Line width in pixels at 720 lines (before `figure.line_width`'s scale).
    pub width: Option<f64>,
    /// The label's text; empty hides the label.
    pub label: Option<String>,
    /// The label's size, pixels at 720 lines.
    pub label_size: Option<f64>,
    /// The label's colour (default: the line's).
    pub label_color: Option<Color>,
}

/// The figure's style: a theme and overrides by element.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Style {
    /// The colour scheme.
    pub theme: Theme,
    /// Each element's overrides.
    pub elements: std::collections::BTreeMap<Element, ElementStyle>,
}

impl Style {
    /// The overrides of `e`, if the scene gives any.
    pub fn element(&self, e: Element) -> Option<&ElementStyle> {
        self.elements.get(&e)
    }
}

pub(super) fn resolve_style(raw: Option<RawStyle>) -> Result<Style, FigureError> {
    let Some(raw) = raw else {
        return Ok(Style::default());
    };
    let theme = raw.theme.unwrap_or_default();
    let mut elements = std::collections::BTreeMap::new();
    for (element, e) in raw.elements() {
        let Some(e) = e else { continue };
        let name = element.name();
        let path = |k: &str| format!("style.{name}.{k}");
        let key = |k: &str| format!("`figure.{}`", path(k));
        if let Some(w) = e.width
            && !(w.is_finite() && w > 0.0 && w <= 50.0)
        {
            return Err(bad(
                path("width"),
                format!(
                    "{} must be above 0 and at most 50 pixels, got {}",
                    key("width"),
                    crate::text::short_number(w)
                ),
            ));
        }
        if let Some(z) = e.label_size
            && !(z.is_finite() && z > 0.0 && z <= 200.0)
        {
            return Err(bad(
                path("label_size"),
                format!(
                    "{} must be above 0 and at most 200 pixels, got {}",
                    key("label_size"),
                    crate::text::short_number(z)
                ),
            ));
        }
        if let Some(l) = &e.label
            && l.chars().count() > 64
        {
            return Err(bad(
                path("label"),
                format!("{} must be at most 64 characters", key("label")),
            ));
        }
        if let Some(l) = &e.label {
            crate::math::check_label(&key("label"), l).map_err(|m| bad(path("label"), m))?;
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
