//! The `[figure]` section: what to draw and how, every default settled by motion type.

use serde::Deserialize;

mod annotations;
mod elements;
mod gimbal;
mod panels;
mod views;

pub use annotations::*;
pub use elements::*;
pub use gimbal::*;
pub use panels::*;
pub use views::*;

use super::array::Array;
use super::{Color, MAX_LENGTH, MotionKind};

/// A `[figure]` key refused: which key, as a path below `figure` (`zoom`, `panels.size`,
/// `style.body_z.width`, `vector[3].direction`), and the message, which names it for a reader.
/// The scene reader finds the key's line from the path.
#[derive(Debug)]
pub(crate) struct FigureError {
    pub(crate) key: String,
    pub(crate) message: String,
}

/// The refusal of `key` (a path below `figure`) with `message`.
pub(super) fn bad(key: impl Into<String>, message: String) -> FigureError {
    FigureError {
        key: key.into(),
        message,
    }
}

/// Zoom factors beyond these draw nothing useful (a speck, or the inside of one edge).
const ZOOM_RANGE: std::ops::RangeInclusive<f64> = 1e-3..=1e3;

/// How parts of lines hidden behind the box are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, schemars::JsonSchema)]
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

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
/// The camera's projection.
pub enum CameraKind {
    /// Parallel lines stay parallel (the textbook's figures).
    Orthographic,
    /// Nearer is larger.
    Perspective,
}

/// The `[figure]` section as written (every key optional).
#[derive(Debug, Clone, Default, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(rename = "Figure")]
pub(crate) struct RawFigure {
    pub camera: Option<CameraKind>,
    pub azimuth_deg: Option<f64>,
    pub elevation_deg: Option<f64>,
    pub distance: Option<f64>,
    pub fov_deg: Option<f64>,
    pub eye: Option<Array<f64, 3>>,
    pub target: Option<Array<f64, 3>>,
    pub zoom: Option<f64>,
    pub background: Option<Background>,
    pub msaa: Option<u32>,
    #[serde(rename = "box")]
    pub show_box: Option<bool>,
    pub box_color: Option<Color>,
    pub box_opacity: Option<f64>,
    pub edges: Option<bool>,
    pub space_axes: Option<bool>,
    pub body_axes: Option<bool>,
    pub line_of_nodes: Option<bool>,
    pub angle_arcs: Option<bool>,
    pub intermediate_axes: Option<bool>,
    pub omega_components: Option<bool>,
    pub turn_arrows: Option<bool>,
    pub omega: Option<bool>,
    pub angular_momentum: Option<bool>,
    pub trail: Option<bool>,
    pub trail_duration: Option<f64>,
    pub euler_axis: Option<bool>,
    pub labels: Option<bool>,
    pub label_size: Option<f64>,
    pub label_size_pt: Option<f64>,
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
    pub inertia_ellipsoid: Option<bool>,
    pub cones: Option<bool>,
    pub panels: Option<RawPanels>,
    pub gimbal: Option<RawGimbal>,
    pub moving_point: Option<RawMovingPoint>,
    pub views: Option<Vec<RawView>>,
    pub views_per_row: Option<u32>,
}

/// `figure.background` as written: a colour, or `"transparent"`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Background(Color);

impl schemars::JsonSchema for Background {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "Background".into()
    }

    fn json_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "anyOf": [generator.subschema_for::<Color>(), { "const": "transparent" }],
        })
    }
}

impl<'de> Deserialize<'de> for Background {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = String::deserialize(deserializer)?;
        match text.as_str() {
            "transparent" => Ok(Background(Color::TRANSPARENT)),
            _ => Color::from_hex(&text).map(Background).ok_or_else(|| {
                serde::de::Error::custom(format!(
                    "a background is \"#rrggbb\", \"#rrggbbaa\" or \"transparent\", got {text:?}"
                ))
            }),
        }
    }
}

/// `figure.view`: the viewpoint as given, or chosen for readability.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum ViewChoice {
    /// `azimuth_deg` and `elevation_deg` (or `eye`) as given.
    Fixed,
    /// The azimuth and elevation that keep every labelled direction and arc readable over the
    /// motion.
    Auto,
}

/// A colour scheme for the whole figure.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, schemars::JsonSchema)]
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

impl Theme {
    /// The theme's background (what `figure.background` defaults to).
    pub fn background(self) -> Color {
        match self {
            Theme::Light | Theme::Print => Color::WHITE,
            Theme::Dark => Color::rgb(0x17, 0x19, 0x1e),
        }
    }
}

/// What to draw, settled.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureSpec {
    /// The projection.
    pub camera: CameraKind,
    /// The eye's azimuth about space z, degrees.
    pub azimuth_deg: f64,
    /// The eye's elevation above the x-y plane, degrees.
    pub elevation_deg: f64,
    /// Perspective camera distance; `None` fits the axes.
    pub distance: Option<f64>,
    /// Vertical field of view of the perspective camera, degrees.
    pub fov_deg: f64,
    /// The eye, placed (overrides azimuth and elevation).
    pub eye: Option<[f64; 3]>,
    /// The point looked at (default the origin).
    pub target: Option<[f64; 3]>,
    /// Magnification of the fitted view.
    pub zoom: f64,
    /// The image's background ([`Color::TRANSPARENT`] for `"transparent"`).
    pub background: Color,
    /// Samples per pixel, 1 or 4; `None` lets the renderer choose (see [`FigureSpec::msaa_request`]).
    pub msaa: Option<u32>,
    /// Whether the body is drawn.
    pub show_box: bool,
    /// The body's colour.
    pub box_color: Color,
    /// The body's opacity, 0 to 1.
    pub box_opacity: f64,
    /// Whether the box's edges are drawn.
    pub edges: bool,
    /// The space axes x, y, z.
    pub space_axes: bool,
    /// The body axes x′, y′, z′.
    pub body_axes: bool,
    /// The line of nodes.
    pub line_of_nodes: bool,
    /// The arcs of φ, θ and ψ.
    pub angle_arcs: bool,
    /// The intermediate axes of the sweep.
    pub intermediate_axes: bool,
    /// ω = φ̇ ẑ + θ̇ N̂ + ψ̇ ẑ′ drawn as three arrows, tip to tail, along z, N and z′.
    pub omega_components: bool,
    /// `rotations` only: each finite rotation as a curved arrow about its axis, numbered.
    pub turn_arrows: bool,
    /// The angular velocity ω.
    pub omega: bool,
    /// The angular momentum L.
    pub angular_momentum: bool,
    /// The trail of `trail_of`.
    pub trail: bool,
    /// Seconds of trail behind the present.
    pub trail_duration: f64,
    /// Euler's axis (euler_theorem).
    pub euler_axis: bool,
    /// Whether labels are drawn.
    pub labels: bool,
    /// Label size, pixels at 720 lines.
    pub label_size: f64,
    /// `label_size_pt`: labels sized in points on the printed still (its printed width, else
    /// 96 dpi), which sets `label_size` when the still is drawn.
    pub label_size_pt: Option<f64>,
    /// A scale of the default line widths.
    pub line_width: f64,
    /// How lines behind the body are drawn.
    pub hidden: HiddenStyle,
    /// The theme and each element's overrides.
    pub style: Style,
    /// Choose azimuth and elevation for readability (`figure.view = "auto"`, or the front's automatic-view switch).
    pub auto_view: bool,
    /// The one instant an automatic view is chosen for (a still); `None`: the whole motion.
    pub auto_view_at: Option<f64>,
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
    /// The body's inertia ellipsoid about the fixed point (semi-axes ∝ 1/√I), in the body.
    pub inertia_ellipsoid: bool,
    /// The body and space cones of a symmetric body's torque-free motion.
    pub cones: bool,
    /// `[figure.panels]`: time series beside the view.
    pub panels: Option<PanelSpec>,
    /// `[figure.gimbal]`: the body in three rings turning by a convention's angles.
    pub gimbal: Option<GimbalSpec>,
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
    pub(super) fn resolve(raw: RawFigure, kind: MotionKind) -> Result<Self, FigureError> {
        let raw_label_size_given = raw.label_size.is_some();
        Self::refuse_other_motions_constructions(&raw, kind)?;
        let construction = raw.poinsot == Some(true) || raw.cones == Some(true);
        let dynamic = kind.is_dynamic();
        let euler_figure = kind.draws_euler_angles();
        let Annotations {
            vectors,
            points,
            texts,
            trail_of,
        } = resolve_annotations(&raw)?;
        let (views, views_per_row) = resolve_views(&raw, kind)?;
        let style = resolve_style(raw.style)?;
        let background = style.theme.background();
        let box_color = match style.theme {
            Theme::Light => Color::rgb(0xe9, 0xe4, 0xd8),
            Theme::Dark => Color::rgb(0x5d, 0x64, 0x70),
            Theme::Print => Color::rgb(0xf0, 0xf0, 0xf0),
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
            background: raw.background.map_or(background, |b| b.0),
            msaa: raw.msaa,
            show_box: raw.show_box.unwrap_or(true),
            box_color: raw.box_color.unwrap_or(box_color),
            box_opacity: raw.box_opacity.unwrap_or(1.0),
            edges: raw.edges.unwrap_or(true),
            space_axes: raw.space_axes.unwrap_or(true),
            body_axes: raw.body_axes.unwrap_or(true),
            line_of_nodes: raw.line_of_nodes.unwrap_or(euler_figure),
            angle_arcs: raw.angle_arcs.unwrap_or(euler_figure),
            intermediate_axes: raw.intermediate_axes.unwrap_or(false),
            omega_components: raw.omega_components.unwrap_or(false),
            turn_arrows: raw.turn_arrows.unwrap_or(kind == MotionKind::Rotations),
            omega: raw.omega.unwrap_or(dynamic),
            angular_momentum: raw.angular_momentum.unwrap_or(dynamic),
            // The constructions trace their own curves.
            trail: raw.trail.unwrap_or(dynamic && !construction),
            trail_duration: raw.trail_duration.unwrap_or(3.0),
            euler_axis: raw.euler_axis.unwrap_or(kind == MotionKind::EulerTheorem),
            labels: raw.labels.unwrap_or(true),
            label_size: raw.label_size.unwrap_or(22.0),
            label_size_pt: raw.label_size_pt,
            line_width: raw.line_width.unwrap_or(1.0),
            hidden: raw.hidden.unwrap_or(HiddenStyle::Dashed),
            style,
            auto_view: raw.view == Some(ViewChoice::Auto),
            auto_view_at: None,
            vectors,
            points,
            texts,
            trail_of,
            line_gaps: raw.line_gaps.unwrap_or(true),
            poinsot: raw.poinsot.unwrap_or(false),
            inertia_ellipsoid: raw.inertia_ellipsoid.unwrap_or(false),
            cones: raw.cones.unwrap_or(false),
            moving_point: resolve_moving_point(&raw.moving_point)?,
            views,
            views_per_row,
            panels: resolve_panels(raw.panels)?,
            gimbal: resolve_gimbal(raw.gimbal)?,
            typeface: match raw.font.as_deref() {
                None | Some("sans") => super::Typeface::Sans,
                Some("serif") => super::Typeface::Serif,
                Some("tex") => super::Typeface::Tex,
                Some(other) => {
                    return Err(bad(
                        "font",
                        format!(
                            "`figure.font` is \"sans\" (DejaVu Sans), \"serif\" (DejaVu Serif) or \"tex\" (STIX Two Math's letters, as math labels are set), all embedded so the output is the same everywhere; got {other:?} (font files are not read)"
                        ),
                    ));
                }
            },
        };
        spec.check_view(raw_label_size_given)?;
        spec.check_numbers()?;
        Ok(spec)
    }

    /// Keys drawn from one motion type's construction are mistakes on another.
    fn refuse_other_motions_constructions(
        raw: &RawFigure,
        kind: MotionKind,
    ) -> Result<(), FigureError> {
        let motion_type = kind.name();
        if raw.turn_arrows == Some(true) && kind != MotionKind::Rotations {
            return Err(bad(
                "turn_arrows",
                format!(
                    "`figure.turn_arrows` draws the finite rotations of a rotations motion; it does not apply to {motion_type}"
                ),
            ));
        }
        if raw.euler_axis == Some(true) && kind != MotionKind::EulerTheorem {
            return Err(bad(
                "euler_axis",
                format!(
                    "`figure.euler_axis` draws Euler's axis of an euler_theorem motion; it does not apply to {motion_type}"
                ),
            ));
        }
        for (key, on) in [("poinsot", raw.poinsot), ("cones", raw.cones)] {
            if on == Some(true) && kind != MotionKind::TorqueFree {
                return Err(bad(
                    key,
                    format!(
                        "`figure.{key}` draws a construction of torque-free motion; it does not apply to {motion_type}"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The numbers' ranges: finite, positive where a size, bounded above where work grows.
    fn check_numbers(&self) -> Result<(), FigureError> {
        let spec = self;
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
                return Err(bad(
                    key,
                    format!("`figure.{key}` must be finite, got {v:?}"),
                ));
            }
        }
        if !(spec.fov_deg > 1.0 && spec.fov_deg < 170.0) {
            return Err(bad(
                "fov_deg",
                format!(
                    "`figure.fov_deg` must be between 1 and 170, got {}",
                    spec.fov_deg
                ),
            ));
        }
        if spec.elevation_deg.abs() >= 90.0 {
            return Err(bad(
                "elevation_deg",
                format!(
                    "`figure.elevation_deg` must be strictly between −90 and 90, got {}",
                    spec.elevation_deg
                ),
            ));
        }
        for (key, v) in [
            ("zoom", spec.zoom),
            ("label_size", spec.label_size),
            ("line_width", spec.line_width),
        ] {
            if v <= 0.0 {
                return Err(bad(
                    key,
                    format!(
                        "`figure.{key}` must be positive, got {}",
                        crate::text::short_number(v)
                    ),
                ));
            }
        }
        // Upper bounds, as every numeric key has one: a label of 1e30 pixels would ask the
        // text renderer for an atlas no memory holds.
        for (key, v, max, unit) in [
            ("label_size", spec.label_size, 200.0, " pixels"),
            (
                "line_width",
                spec.line_width,
                20.0,
                " (a scale of the default widths)",
            ),
            ("trail_duration", spec.trail_duration, 1e6, " seconds"),
        ] {
            if v > max {
                return Err(bad(
                    key,
                    format!(
                        "`figure.{key}` must be at most {max}{unit}, got {}",
                        crate::text::short_number(v)
                    ),
                ));
            }
        }
        if !ZOOM_RANGE.contains(&spec.zoom) {
            return Err(bad(
                "zoom",
                format!(
                    "`figure.zoom` must be between {} and {}, got {:?}",
                    ZOOM_RANGE.start(),
                    ZOOM_RANGE.end(),
                    spec.zoom
                ),
            ));
        }
        if spec.trail_duration < 0.0 {
            return Err(bad(
                "trail_duration",
                format!(
                    "`figure.trail_duration` must not be negative, got {}",
                    spec.trail_duration
                ),
            ));
        }
        if !(0.0..=1.0).contains(&spec.box_opacity) {
            return Err(bad(
                "box_opacity",
                format!(
                    "`figure.box_opacity` must be in [0, 1], got {}",
                    spec.box_opacity
                ),
            ));
        }
        Ok(())
    }

    /// The view and the sampling: the camera, the eye and target, the sample count.
    fn check_view(&self, label_size_given: bool) -> Result<(), FigureError> {
        let (spec, raw_label_size_given) = (self, label_size_given);
        if spec.auto_view && spec.eye.is_some() {
            return Err(bad("view", "`figure.view = \"auto\"` chooses the azimuth and elevation; it cannot move an eye placed by `figure.eye`".into(),));
        }
        if let Some(pt) = spec.label_size_pt {
            if raw_label_size_given {
                return Err(bad("label_size_pt", "`figure.label_size_pt` sizes the labels in points; `figure.label_size` in pixels: give one"
                        .to_string(),));
            }
            if !(pt.is_finite() && (1.0..=144.0).contains(&pt)) {
                return Err(bad(
                    "label_size_pt",
                    format!(
                        "`figure.label_size_pt` must be 1 to 144 points, got {}",
                        crate::text::short_number(pt)
                    ),
                ));
            }
        }
        if let Some(d) = spec.distance
            && !(d.is_finite() && d > 0.0 && d <= MAX_LENGTH)
        {
            return Err(bad(
                "distance",
                format!(
                    "`figure.distance` must be positive and at most {MAX_LENGTH:e}, got {}",
                    crate::text::short_number(d)
                ),
            ));
        }
        for (key, v) in [("eye", spec.eye), ("target", spec.target)] {
            if let Some(v) = v
                && v.iter().any(|c| !(c.is_finite() && c.abs() <= MAX_LENGTH))
            {
                return Err(bad(
                    key,
                    format!("`figure.{key}` must be finite and within ±{MAX_LENGTH:e}, got {v:?}"),
                ));
            }
        }
        if let Some(e) = spec.eye
            && e == spec.target.unwrap_or([0.0; 3])
        {
            return Err(bad(
                "eye",
                "`figure.eye` must differ from `figure.target`".into(),
            ));
        }
        if let Some(m) = spec.msaa
            && !matches!(m, 1 | 4)
        {
            return Err(bad(
                "msaa",
                format!(
                    "`figure.msaa` must be 1 or 4 (the sample counts every adapter has), got {}",
                    m
                ),
            ));
        }
        Ok(())
    }
}
