//! The scene file as written, with the span of every value, and its validation.

use glam::DVec3;
use serde::Deserialize;
use toml::Spanned;

use super::array::Array;
use super::figure_spec::{FigureSpec, RawFigure};
use super::{
    Body, Limits, MAX_IMAGE_SIDE, MAX_LENGTH, MotionSpec, Output, Scene, SceneError, Shape,
    initial_omega, is_folder_name, resolve_moments, suggest,
};
use crate::dynamics::Easing;
use crate::rotation::{EulerAngles, EulerRates};

type S<T> = Spanned<T>;

type F3 = Array<f64, 3>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    name: Option<S<String>>,
    // Not spanned: toml's spans fail on a table that only `[[body.part]]` opens.
    body: super::body::RawBody,
    motion: S<RawMotion>,
    output: Option<S<RawOutput>>,
    // Not spanned: toml's spans fail on a table that only `[figure.style]` opens.
    figure: Option<RawFigure>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMotion {
    #[serde(rename = "type")]
    kind: S<String>,
    euler: Option<S<F3>>,
    euler_deg: Option<S<F3>>,
    omega: Option<S<F3>>,
    euler_rates: Option<S<F3>>,
    duration: S<f64>,
    gravity: Option<S<f64>>,
    com_distance: Option<S<f64>>,
    euler_target: Option<S<F3>>,
    euler_deg_target: Option<S<F3>>,
    easing: Option<S<Easing>>,
    steps: Option<S<Vec<(String, f64)>>>,
    torque: Option<S<F3>>,
    torque_frame: Option<S<String>>,
    pivot: Option<S<F3>>,
    damping: Option<S<f64>>,
    impulse: Option<S<Vec<S<RawImpulse>>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawImpulse {
    at: S<f64>,
    angular_impulse: S<F3>,
    frame: Option<S<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOutput {
    fps: Option<S<f64>>,
    size: Option<S<Array<u32, 2>>>,
    max_frames: Option<S<u64>>,
    max_pixels: Option<S<u64>>,
    max_steps: Option<S<u64>>,
    max_trail_samples: Option<S<u64>>,
    crop: Option<S<String>>,
    crop_margin: Option<S<f64>>,
}

const MOTION_TYPES: [&str; 7] = [
    "torque_free",
    "rigid_body",
    "heavy_top",
    "euler_sweep",
    "euler_rates",
    "euler_theorem",
    "rotations",
];

struct Context<'a> {
    source: &'a str,
    origin: &'a str,
    /// The scene file's folder (meshes are read beside it).
    folder: Option<&'a std::path::Path>,
}

/// Longest scene `name`: with a frame's or a sidecar's suffix it stays a legal file name.
const MAX_NAME_CHARS: usize = 100;

/// Longest message kept whole: a 50 MB string value must not be echoed back in full.
const MAX_MESSAGE_CHARS: usize = 2000;

/// `message`, cut short if it is very long.
pub(super) fn clip(message: String) -> String {
    crate::text::clip(&message, MAX_MESSAGE_CHARS)
}

impl Context<'_> {
    fn at(&self, offset: usize, message: impl Into<String>) -> SceneError {
        SceneError {
            over_budget: false,
            origin: self.origin.into(),
            position: Some(line_col(self.source, offset)),
            message: clip(message.into()),
        }
    }

    fn spanned<T>(&self, value: &S<T>, message: impl Into<String>) -> SceneError {
        self.at(value.span().start, message)
    }

    fn finite<const N: usize>(
        &self,
        key: &str,
        value: &S<Array<f64, N>>,
    ) -> Result<[f64; N], SceneError> {
        for v in &value.get_ref().0 {
            if !v.is_finite() {
                return Err(self.spanned(
                    value,
                    format!(
                        "`{key}` must be finite, got {}",
                        crate::text::short_number(*v)
                    ),
                ));
            }
        }
        Ok(value.get_ref().0)
    }

    fn positive(&self, key: &str, value: &S<f64>) -> Result<f64, SceneError> {
        let v = *value.get_ref();
        if !(v.is_finite() && v > 0.0) {
            return Err(self.spanned(
                value,
                format!("`{key}` must be a positive finite number, got {v:?}"),
            ));
        }
        Ok(v)
    }
}

/// 1-based line and column (in characters) of a byte offset.
fn line_col(source: &str, offset: usize) -> (usize, usize) {
    let before = &source[..offset.min(source.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |s| s.chars().count()) + 1;
    (line, col)
}

/// Each line of `source` without its indentation, with the byte offset where that starts.
fn indented_lines(source: &str) -> impl Iterator<Item = (usize, &str)> {
    source.split_inclusive('\n').scan(0, |offset, line| {
        let trimmed = line.trim_start();
        let start = *offset + (line.len() - trimmed.len());
        *offset += line.len();
        Some((start, trimmed))
    })
}

/// Where the `[NAME]` table (or the first `[NAME.…]` or `[[NAME.…]]` one) starts, 0 if
/// nowhere.
fn table_start(source: &str, name: &str) -> usize {
    let (plain, sub, array) = (
        format!("[{name}]"),
        format!("[{name}."),
        format!("[[{name}."),
    );
    indented_lines(source)
        .find(|(_, line)| {
            line.starts_with(&plain) || line.starts_with(&sub) || line.starts_with(&array)
        })
        .map_or(0, |(offset, _)| offset)
}

/// Where the `[figure]` table (or the first `[figure.…]` one) starts, 0 if nowhere.
fn figure_table_start(source: &str) -> usize {
    indented_lines(source)
        .find(|(_, line)| line.starts_with("[figure]") || line.starts_with("[figure."))
        .map_or(0, |(offset, _)| offset)
}

/// The byte offset of `key = …` in the table that starts at `table_start`, if it is written
/// there on a line of its own.
fn key_offset(source: &str, table_start: usize, key: &str) -> Option<usize> {
    let mut offset = table_start;
    for line in source.get(table_start..)?.split_inclusive('\n') {
        let trimmed = line.trim_start();
        if offset > table_start && trimmed.starts_with('[') {
            return None;
        }
        if let Some(rest) = trimmed.strip_prefix(key)
            && rest.trim_start().starts_with('=')
        {
            return Some(offset + (line.len() - trimmed.len()));
        }
        offset += line.len();
    }
    None
}

/// The byte offset of a key a figure message names: `zoom` in `[figure]`; `panels.size` in
/// `[figure.panels]`; `style.body_z.width` in `[figure.style.body_z]`; `vector[3].direction`
/// in the fourth `[[figure.vector]]` table (or, for vectors written inline, the `vector = …`
/// line of `[figure]`); `vector` alone at its first table.
fn figure_key_offset(source: &str, figure_start: usize, path: &str) -> Option<usize> {
    let name_end = path.find(['[', '.']).unwrap_or(path.len());
    let (name, rest) = path.split_at(name_end);
    // The offsets of the lines that are exactly `header` (a comment may follow).
    let header_offsets = |header: &str| -> Vec<usize> {
        indented_lines(source)
            .filter(|(_, line)| {
                line.strip_prefix(header).is_some_and(|after| {
                    let after = after.trim_start();
                    after.is_empty() || after.starts_with('#')
                })
            })
            .map(|(offset, _)| offset)
            .collect()
    };
    let in_figure = || key_offset(source, figure_start, name);
    if let Some(indexed) = rest.strip_prefix('[') {
        let (index, key) = indexed.split_once(']')?;
        let index: usize = index.parse().ok()?;
        let key = key.strip_prefix('.').unwrap_or("");
        let headers = header_offsets(&format!("[[figure.{name}]]"));
        return match headers.get(index) {
            Some(&start) if key.is_empty() => Some(start),
            Some(&start) => key_offset(source, start, key).or(Some(start)),
            None => in_figure(),
        };
    }
    if rest.starts_with('.') {
        // `style.body_z.width`: the key `width` in `[figure.style.body_z]`.
        let (table, key) = path.rsplit_once('.')?;
        if let Some(&start) = header_offsets(&format!("[figure.{table}]")).first() {
            return key_offset(source, start, key).or(Some(start));
        }
        return in_figure();
    }
    in_figure().or_else(|| {
        header_offsets(&format!("[[figure.{name}]]"))
            .first()
            .copied()
    })
}

/// Line and column of `output.KEY` in `source`, else of the motion's `duration`.
pub(super) fn limit_position(source: &str, key: &str) -> Option<(usize, usize)> {
    let table = |header: &str| {
        indented_lines(source)
            .find(|(_, line)| line.starts_with(header))
            .map(|(offset, _)| offset)
    };
    let at = |header: &str, key: &str| table(header).and_then(|t| key_offset(source, t, key));
    at("[output]", key)
        .or_else(|| at("[motion]", "duration"))
        .map(|offset| line_col(source, offset))
}

fn degrees(v: [f64; 3]) -> [f64; 3] {
    v.map(f64::to_radians)
}

pub(super) fn parse(
    source: &str,
    origin: &str,
    default_name: &str,
    folder: Option<&std::path::Path>,
    caps: Option<&Limits>,
) -> Result<Scene, SceneError> {
    let cx = Context {
        source,
        origin,
        folder,
    };
    let raw: RawScene = toml::from_str(source).map_err(|e| {
        let message = suggest(e.message());
        match e.span() {
            Some(span) => cx.at(span.start, message),
            None => SceneError {
                over_budget: false,
                origin: origin.into(),
                position: None,
                message: clip(message),
            },
        }
    })?;

    let name = match &raw.name {
        Some(n) => {
            if !is_folder_name(n.get_ref()) {
                return Err(cx.spanned(
                    n,
                    "`name` names the output folder: use letters, digits, '-', '_' and '.' only",
                ));
            }
            // A file name has at most 255 bytes, and the name becomes files' names with
            // suffixes; a longer name would fail only when the first file is written.
            let length = n.get_ref().len();
            if length > MAX_NAME_CHARS {
                return Err(cx.spanned(
                    n,
                    format!(
                        "`name` is {length} characters; at most {MAX_NAME_CHARS} (it names the output folder and files)"
                    ),
                ));
            }
            n.get_ref().clone()
        }
        None => default_name.to_string(),
    };

    // [body]
    let at = |offset: usize, message: String| cx.at(offset, message);
    let model = super::body::Reader {
        at: &at,
        folder: cx.folder,
    }
    .read(&raw.body, table_start(source, "body"))?;
    let mass = model.props.mass;

    // [motion]
    let m = raw.motion.get_ref();
    let kind = m.kind.get_ref().as_str();
    if !MOTION_TYPES.contains(&kind) {
        let expected = MOTION_TYPES.map(|t| format!("`{t}`")).join(", ");
        return Err(cx.spanned(
            &m.kind,
            suggest(&format!(
                "unknown variant `{kind}`, expected one of {expected}"
            )),
        ));
    }
    let duration = cx.positive("duration", &m.duration)?;
    let pick_angles = |radians: &Option<S<F3>>,
                       deg: &Option<S<F3>>,
                       rad_key: &str,
                       deg_key: &str| match (radians, deg) {
        (Some(_), Some(d)) => {
            Err(cx.spanned(d, format!("give `{rad_key}` or `{deg_key}`, not both")))
        }
        (Some(r), None) => cx.finite(rad_key, r).map(Some),
        (None, Some(d)) => cx.finite(deg_key, d).map(|v| Some(degrees(v))),
        (None, None) => Ok(None),
    };
    let initial = pick_angles(&m.euler, &m.euler_deg, "euler", "euler_deg")?
        .map(|[a, b, c]| EulerAngles::new(a, b, c))
        .unwrap_or(EulerAngles::new(0.0, 0.0, 0.0));
    if let (Some(_), Some(r)) = (&m.omega, &m.euler_rates) {
        return Err(cx.spanned(r, "give `omega` or `euler_rates`, not both"));
    }
    let omega = m
        .omega
        .as_ref()
        .map(|w| cx.finite("omega", w).map(DVec3::from_array))
        .transpose()?;
    let rates = m
        .euler_rates
        .as_ref()
        .map(|r| {
            cx.finite("euler_rates", r)
                .map(|[a, b, c]| EulerRates::new(a, b, c))
        })
        .transpose()?;
    // Keys that belong to other motion types are mistakes, not silent no-ops.
    let not_for = |present: bool, key: &str, span: Option<usize>| -> Result<(), SceneError> {
        if present {
            let offset = span.unwrap_or(raw.motion.span().start);
            return Err(cx.at(
                offset,
                format!("`{key}` does not apply to motion type `{kind}`"),
            ));
        }
        Ok(())
    };
    let span_of = |v: &Option<S<f64>>| v.as_ref().map(|s| s.span().start);
    let span3 = |v: &Option<S<F3>>| v.as_ref().map(|s| s.span().start);
    if kind != "rigid_body" {
        not_for(m.torque.is_some(), "torque", span3(&m.torque))?;
        not_for(
            m.torque_frame.is_some(),
            "torque_frame",
            m.torque_frame.as_ref().map(|s| s.span().start),
        )?;
        not_for(m.pivot.is_some(), "pivot", span3(&m.pivot))?;
        not_for(m.damping.is_some(), "damping", span_of(&m.damping))?;
        not_for(
            m.impulse.is_some(),
            "impulse",
            m.impulse.as_ref().map(|s| s.span().start),
        )?;
    }
    if kind == "heavy_top" && !model.is_box() {
        return Err(cx.spanned(
            &m.kind,
            "a heavy_top is a box on its axis; for a body of parts or a mesh on a pivot write `type = \"rigid_body\"` with `pivot = [x, y, z]`",
        ));
    }
    if kind != "heavy_top" && kind != "rigid_body" {
        not_for(m.gravity.is_some(), "gravity", span_of(&m.gravity))?;
        not_for(
            m.com_distance.is_some(),
            "com_distance",
            span_of(&m.com_distance),
        )?;
    }
    let sweeps = matches!(kind, "euler_sweep" | "euler_theorem");
    if !sweeps {
        not_for(
            m.euler_target.is_some(),
            "euler_target",
            span3(&m.euler_target),
        )?;
        not_for(
            m.euler_deg_target.is_some(),
            "euler_deg_target",
            span3(&m.euler_deg_target),
        )?;
        if kind != "rotations" {
            not_for(
                m.easing.is_some(),
                "easing",
                m.easing.as_ref().map(|s| s.span().start),
            )?;
        }
    }
    if kind != "rotations" {
        not_for(
            m.steps.is_some(),
            "steps",
            m.steps.as_ref().map(|s| s.span().start),
        )?;
    }
    // The prescribed turns start from the space axes at rest: no initial state to give.
    let from_rest = |euler_key: &str| -> Result<(), SceneError> {
        not_for(
            m.euler.is_some() || m.euler_deg.is_some(),
            euler_key,
            span3(&m.euler).or(span3(&m.euler_deg)),
        )?;
        not_for(m.omega.is_some(), "omega", span3(&m.omega))?;
        not_for(
            m.euler_rates.is_some(),
            "euler_rates",
            span3(&m.euler_rates),
        )
    };
    let motion = match kind {
        "torque_free" => MotionSpec::TorqueFree {
            initial,
            omega: initial_omega(initial, omega, rates),
        },
        "rigid_body" => rigid_body(
            &cx,
            m,
            initial,
            initial_omega(initial, omega, rates),
            duration,
        )?,
        "heavy_top" => {
            let gravity = gravity_of(&cx, &m.gravity)?;
            let com_distance = match &m.com_distance {
                Some(l) => {
                    let v = cx.positive("com_distance", l)?;
                    if v > MAX_LENGTH {
                        return Err(cx.spanned(
                            l,
                            format!(
                                "`com_distance` must be at most {MAX_LENGTH:e}, got {}",
                                crate::text::short_number(v)
                            ),
                        ));
                    }
                    v
                }
                None => return Err(cx.spanned(&raw.motion, "a heavy_top needs `com_distance` (the fixed point to the centre of mass, along body z′)")),
            };
            MotionSpec::HeavyTop {
                initial,
                omega: initial_omega(initial, omega, rates),
                gravity,
                com_distance,
            }
        }
        "euler_sweep" | "euler_theorem" => {
            from_rest("euler (the sweep starts from 0, 0, 0)")?;
            let target = pick_angles(
                &m.euler_target,
                &m.euler_deg_target,
                "euler_target",
                "euler_deg_target",
            )?
            .ok_or_else(|| {
                cx.spanned(
                    &raw.motion,
                    format!("an {kind} needs `euler_target` or `euler_deg_target`"),
                )
            })?;
            // θ beyond π in radians is nearly always degrees written into the radians key.
            if let Some(r) = &m.euler_target
                && r.get_ref().0[1].abs() > std::f64::consts::PI
            {
                return Err(cx.spanned(
                    r,
                    format!(
                        "`euler_target` is in radians, and θ = {} is more than π: for degrees write `euler_deg_target`",
                        r.get_ref().0[1]
                    ),
                ));
            }
            let easing = m.easing.as_ref().map(|e| *e.get_ref()).unwrap_or_default();
            let target = EulerAngles::new(target[0], target[1], target[2]);
            if kind == "euler_sweep" {
                MotionSpec::EulerSweep { target, easing }
            } else {
                MotionSpec::EulerTheorem { target, easing }
            }
        }
        "rotations" => {
            from_rest("euler (the rotations start from the space axes)")?;
            let Some(list) = &m.steps else {
                return Err(cx.spanned(
                    &raw.motion,
                    "a rotations motion needs `steps`, e.g. [[\"x\", 90.0], [\"y\", 90.0]]",
                ));
            };
            let steps = super::rotation_steps(list.get_ref()).map_err(|e| cx.spanned(list, e))?;
            let easing = m.easing.as_ref().map(|e| *e.get_ref()).unwrap_or_default();
            MotionSpec::Rotations { steps, easing }
        }
        _ => {
            not_for(
                m.omega.is_some(),
                "omega (euler_rates motion is given by its rates)",
                span3(&m.omega),
            )?;
            let rates = rates.ok_or_else(|| {
                cx.spanned(
                    &raw.motion,
                    "an euler_rates motion needs `euler_rates` = [φ̇, θ̇, ψ̇]",
                )
            })?;
            MotionSpec::EulerRates { initial, rates }
        }
    };
    let com = match &motion {
        MotionSpec::HeavyTop { com_distance, .. } => Some(*com_distance),
        _ => None,
    };
    let half_extents = model.half_extents;
    // The point the body turns about: the heavy top's below the box, the rigid body's pivot,
    // else the centre of mass.
    let fixed_point = match (&motion, com) {
        (_, Some(l)) => DVec3::new(0.0, 0.0, -l),
        (MotionSpec::RigidBody { pivot: Some(p), .. }, _) => *p,
        _ => model.props.center_of_mass,
    };
    let given_moments = model.given_moments;
    let (shape, inertia, center_of_mass) = model.about(fixed_point).map_err(|(at, m)| {
        let at = if at == 0 {
            table_start(source, "body")
        } else {
            at
        };
        cx.at(at, m)
    })?;
    let (shape, moments) = match shape {
        // The box keeps its own axes and its moments in closed form (as before parts).
        Shape::Box => (
            Shape::Box,
            resolve_moments(mass, half_extents, given_moments, None),
        ),
        _ if com.is_some() => (
            Shape::Box,
            resolve_moments(mass, half_extents, given_moments, com),
        ),
        other => (other, inertia.frame.moments),
    };

    // [output]
    let mut limits = Limits::default();
    // Where each limit's key is written, for errors about it.
    let mut limit_offsets: Vec<(&str, usize)> = Vec::new();
    let (fps, size, crop) = match &raw.output {
        Some(o) => {
            let o = o.get_ref();
            let fps = o
                .fps
                .as_ref()
                .map(|f| cx.positive("fps", f))
                .transpose()?
                .unwrap_or(30.0);
            let size = match &o.size {
                Some(s) => {
                    let [w, h] = s.get_ref().0;
                    if w == 0 || h == 0 || w > MAX_IMAGE_SIDE || h > MAX_IMAGE_SIDE {
                        return Err(cx.spanned(s, format!("`size` must be between 1 and {MAX_IMAGE_SIDE} pixels a side, got {w}×{h}")));
                    }
                    [w, h]
                }
                None => [1280, 720],
            };
            for (key, value, slot) in [
                ("max_frames", &o.max_frames, &mut limits.max_frames),
                ("max_pixels", &o.max_pixels, &mut limits.max_pixels),
                ("max_steps", &o.max_steps, &mut limits.max_steps),
                (
                    "max_trail_samples",
                    &o.max_trail_samples,
                    &mut limits.max_trail_samples,
                ),
            ] {
                if let Some(v) = value {
                    *slot = *v.get_ref();
                    limit_offsets.push((key, v.span().start));
                }
            }
            let margin = match &o.crop_margin {
                Some(m) => {
                    let value = *m.get_ref();
                    if !(0.0..=1000.0).contains(&value) {
                        return Err(cx.spanned(
                            m,
                            format!("`crop_margin` is pixels at 720 lines, 0 to 1000, got {value}"),
                        ));
                    }
                    value as f32
                }
                None => super::DEFAULT_CROP_MARGIN,
            };
            let crop = match o.crop.as_ref().map(|c| (c, c.get_ref().as_str())) {
                // A margin round nothing cut is a mistake worth saying.
                None | Some((_, "none")) if o.crop_margin.is_some() => {
                    let m = o.crop_margin.as_ref().expect("matched");
                    return Err(cx.spanned(
                        m,
                        "`crop_margin` is the margin of `crop = \"content\"`, which this scene does not ask".to_string(),
                    ));
                }
                None | Some((_, "none")) => None,
                Some((_, "content")) => Some(margin),
                Some((c, other)) => {
                    return Err(cx.spanned(
                        c,
                        format!("`crop` is \"content\" (cut a still to what is drawn) or \"none\", got \"{other}\""),
                    ));
                }
            };
            (fps, size, crop)
        }
        None => (30.0, [1280, 720], None),
    };
    // A caller's caps bound what the scene may raise its own limits to.
    if let Some(caps) = caps {
        limits.max_frames = limits.max_frames.min(caps.max_frames);
        limits.max_pixels = limits.max_pixels.min(caps.max_pixels);
        limits.max_steps = limits.max_steps.min(caps.max_steps);
        limits.max_trail_samples = limits.max_trail_samples.min(caps.max_trail_samples);
    }
    let duration_offset = raw.motion.get_ref().duration.span().start;
    let frames = super::FrameTimes::at_fps(duration, fps).count;
    let figure_start = figure_table_start(source);
    let figure = match &raw.figure {
        Some(f) => FigureSpec::resolve(f.clone(), kind).map_err(|m| {
            // Point at the offending key's line where the message names one.
            let offset = m
                .strip_prefix("`figure.")
                .and_then(|rest| rest.split('`').next())
                .and_then(|key| figure_key_offset(source, figure_start, key))
                .unwrap_or(figure_start);
            cx.at(offset, m)
        })?,
        None => FigureSpec::resolve(RawFigure::default(), kind).map_err(|m| cx.at(0, m))?,
    };
    if figure.cones && crate::dynamics::symmetry_axis(moments).is_none() {
        return Err(cx.at(
            key_offset(source, figure_start, "cones").unwrap_or(figure_start),
            format!(
                "`figure.cones` needs a symmetric body (two equal principal moments), got moments {:?}; the body cone turns about the axis of symmetry",
                moments.to_array()
            ),
        ));
    }
    let scene = Scene {
        name,
        figure,
        body: Body {
            half_extents,
            mass,
            moments,
            shape,
            inertia,
            center_of_mass,
        },
        motion,
        duration,
        output: Output { fps, size, crop },
        frame_count: frames,
        limits,
        source: source.to_string(),
        origin: origin.to_string(),
    };
    // The work the scene asks for, before any of it is done or allocated.
    scene.check_work().map_err(|over| {
        // At the limit's key if the scene sets it, else at what asks for the work.
        let asker = match (over.key, &raw.figure) {
            ("max_trail_samples", Some(_)) => key_offset(source, figure_start, "trail_duration"),
            _ => None,
        };
        let offset = limit_offsets
            .iter()
            .find(|(key, _)| *key == over.key)
            .map(|(_, offset)| *offset)
            .or(asker)
            .unwrap_or(duration_offset);
        SceneError {
            over_budget: true,
            ..cx.at(offset, over.message)
        }
    })?;
    Ok(scene)
}

/// `gravity`: finite, not negative; 9.81 m/s² unless given.
fn gravity_of(cx: &Context, gravity: &Option<S<f64>>) -> Result<f64, SceneError> {
    match gravity {
        Some(g) => {
            let v = *g.get_ref();
            if !(v.is_finite() && v >= 0.0) {
                return Err(cx.spanned(
                    g,
                    format!(
                        "`gravity` must be finite and non-negative, got {}",
                        crate::text::short_number(v)
                    ),
                ));
            }
            Ok(v)
        }
        None => Ok(9.81),
    }
}

/// `body` or `space` for a torque's or an impulse's `frame` key.
fn in_space(cx: &Context, key: &str, value: &Option<S<String>>) -> Result<bool, SceneError> {
    match value.as_ref().map(|v| (v, v.get_ref().as_str())) {
        None | Some((_, "body")) => Ok(false),
        Some((_, "space")) => Ok(true),
        Some((v, other)) => Err(cx.spanned(
            v,
            format!("`{key}` is \"body\" (the axes x′ y′ z′) or \"space\" (x y z), got {other:?}"),
        )),
    }
}

/// Most `[[motion.impulse]]` tables.
const MAX_IMPULSES: usize = 1000;

/// `type = "rigid_body"`: Euler's equations with the torques the scene names.
fn rigid_body(
    cx: &Context,
    m: &RawMotion,
    initial: EulerAngles,
    omega: DVec3,
    duration: f64,
) -> Result<MotionSpec, SceneError> {
    let finite3 = |key: &str, v: &S<F3>| cx.finite(key, v).map(DVec3::from_array);
    let torque = m
        .torque
        .as_ref()
        .map(|t| finite3("torque", t))
        .transpose()?
        .unwrap_or(DVec3::ZERO);
    if m.torque_frame.is_some() && m.torque.is_none() {
        let at = m.torque_frame.as_ref().map_or(0, |s| s.span().start);
        return Err(cx.at(
            at,
            "`torque_frame` says which axes `torque` is in; give `torque` too",
        ));
    }
    let torque_in_space = in_space(cx, "torque_frame", &m.torque_frame)?;
    let pivot = m
        .pivot
        .as_ref()
        .map(|p| {
            let v = finite3("pivot", p)?;
            if v.abs().max_element() > MAX_LENGTH {
                return Err(cx.spanned(
                    p,
                    format!("`pivot` must be within {MAX_LENGTH:e} of the origin"),
                ));
            }
            Ok(v)
        })
        .transpose()?;
    if let (Some(g), None) = (&m.gravity, &pivot) {
        return Err(cx.spanned(
            g,
            "`gravity` acts about a `pivot` (the fixed point, model coordinates); without one the body turns about its centre of mass, where gravity has no torque",
        ));
    }
    let gravity = if pivot.is_some() {
        gravity_of(cx, &m.gravity)?
    } else {
        0.0
    };
    let damping = match &m.damping {
        Some(d) => {
            let v = *d.get_ref();
            if !(v.is_finite() && v >= 0.0) {
                return Err(cx.spanned(
                    d,
                    format!(
                        "`damping` (c in the torque −c ω) must be finite and non-negative, got {}",
                        crate::text::short_number(v)
                    ),
                ));
            }
            v
        }
        None => 0.0,
    };
    let mut impulses = Vec::new();
    if let Some(list) = &m.impulse {
        if list.get_ref().len() > MAX_IMPULSES {
            return Err(cx.spanned(list, format!("at most {MAX_IMPULSES} impulses")));
        }
        for i in list.get_ref() {
            let r = i.get_ref();
            let at = *r.at.get_ref();
            if !(at.is_finite() && (0.0..=duration).contains(&at)) {
                return Err(cx.spanned(
                    &r.at,
                    format!(
                        "an impulse's `at` is a time within the motion, 0 to {} s, got {}",
                        crate::text::short_number(duration),
                        crate::text::short_number(at)
                    ),
                ));
            }
            impulses.push(crate::dynamics::Impulse {
                at,
                angular_impulse: finite3("angular_impulse", &r.angular_impulse)?,
                in_space: in_space(cx, "frame", &r.frame)?,
            });
        }
    }
    Ok(MotionSpec::RigidBody {
        initial,
        omega,
        torque,
        torque_in_space,
        gravity,
        pivot,
        damping,
        impulses,
    })
}
