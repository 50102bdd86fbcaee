//! `[[figure.views]]` (several views of one idea in one figure) and `[figure.moving_point]`
//! (Example 11's point moving in the body).

use crate::scene::MotionKind;
use serde::Deserialize;

use super::*;

/// One of `[[figure.views]]` as written.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(rename = "View")]
pub(crate) struct RawView {
    pub caption: Option<String>,
    pub steps: Option<Vec<(String, f64)>>,
    pub omega: Option<Array<f64, 3>>,
    pub azimuth_deg: Option<f64>,
    pub elevation_deg: Option<f64>,
}

/// One of several views in one figure: its own rotations (or initial ω) and caption.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewSpec {
    /// The caption under the view.
    pub caption: String,
    /// The view's own `steps` (else the motion's).
    pub steps: Option<Vec<crate::dynamics::RotationStep>>,
    /// The view's own initial ω, body axes (else the motion's), for spins side by side.
    pub omega: Option<[f64; 3]>,
    /// The view's own viewpoint (else the figure's).
    pub azimuth_deg: Option<f64>,
    /// Its own elevation, degrees (default the figure's).
    pub elevation_deg: Option<f64>,
}

/// Most views in one figure.
pub const MAX_VIEWS: usize = 16;

pub(super) fn resolve_views(
    raw: &RawFigure,
    kind: MotionKind,
) -> Result<(Vec<ViewSpec>, u32), FigureError> {
    let motion_type = kind.name();
    let Some(list) = &raw.views else {
        if raw.views_per_row.is_some() {
            return Err(bad(
                "views_per_row",
                "`figure.views_per_row` lays out `[[figure.views]]`; there are none".into(),
            ));
        }
        return Ok((Vec::new(), 1));
    };
    if !matches!(
        kind,
        MotionKind::Rotations | MotionKind::TorqueFree | MotionKind::RigidBody
    ) {
        return Err(bad(
            "views",
            format!(
                "`figure.views` shows several `rotations`, `torque_free` or `rigid_body` motions side by side; it does not apply to {motion_type}"
            ),
        ));
    }
    if list.is_empty() || list.len() > MAX_VIEWS {
        return Err(bad(
            "views",
            format!("`figure.views`: 1 to {MAX_VIEWS} views, got {}", list.len()),
        ));
    }
    if raw.panels.is_some() {
        return Err(bad(
            "views",
            "`figure.views` and `figure.panels` cannot be combined yet: give one".into(),
        ));
    }
    let views = list
        .iter()
        .enumerate()
        .map(|(i, v)| view(i, v, raw, kind))
        .collect::<Result<Vec<_>, _>>()?;
    let per_row = raw.views_per_row.unwrap_or(views.len() as u32);
    if !(1..=8).contains(&per_row) {
        return Err(bad(
            "views_per_row",
            format!("`figure.views_per_row` must be 1 to 8, got {per_row}"),
        ));
    }
    Ok((views, per_row))
}

/// `figure.views[i]`, checked.
fn view(i: usize, v: &RawView, raw: &RawFigure, kind: MotionKind) -> Result<ViewSpec, FigureError> {
    let motion_type = kind.name();
    let caption = v.caption.clone().unwrap_or_default();
    if caption.chars().count() > 120 {
        return Err(bad(
            format!("views[{i}].caption"),
            format!("`figure.views[{i}].caption` must be at most 120 characters"),
        ));
    }
    let steps = v
        .steps
        .as_ref()
        .map(|s| {
            crate::scene::rotation_steps(s).map_err(|e| {
                bad(
                    format!("views[{i}].steps"),
                    format!("`figure.views[{i}].steps`: {e}"),
                )
            })
        })
        .transpose()?;
    if steps.is_some() && kind != MotionKind::Rotations {
        return Err(bad(
            format!("views[{i}].steps"),
            format!(
                "`figure.views[{i}].steps` gives a `rotations` motion its own steps; for {motion_type} give `omega`"
            ),
        ));
    }
    let omega = match &v.omega {
        Some(_) if kind == MotionKind::Rotations => {
            return Err(bad(
                format!("views[{i}].omega"),
                format!(
                    "`figure.views[{i}].omega` gives a spin its own ω; for rotations give `steps`"
                ),
            ));
        }
        Some(w) if w.0.iter().any(|c| !(c.is_finite() && c.abs() <= 1e6)) => {
            return Err(bad(
                format!("views[{i}].omega"),
                format!(
                    "`figure.views[{i}].omega` must be finite and within ±1e6 rad/s, got {:?}",
                    w.0
                ),
            ));
        }
        w => w.map(|w| w.0),
    };
    for (key, v) in [
        ("azimuth_deg", v.azimuth_deg),
        ("elevation_deg", v.elevation_deg),
    ] {
        if let Some(x) = v
            && !x.is_finite()
        {
            return Err(bad(
                format!("views[{i}].{key}"),
                format!("`figure.views[{i}].{key}` must be finite, got {x}"),
            ));
        }
    }
    if let Some(e) = v.elevation_deg
        && e.abs() >= 90.0
    {
        return Err(bad(
            format!("views[{i}].elevation_deg"),
            format!(
                "`figure.views[{i}].elevation_deg` must be strictly between −90 and 90, got {}",
                crate::text::short_number(e)
            ),
        ));
    }
    if (v.azimuth_deg.is_some() || v.elevation_deg.is_some()) && raw.eye.is_some() {
        return Err(bad(
            format!("views[{i}]"),
            format!("`figure.views[{i}]` sets its own viewpoint, which `figure.eye` fixes for all"),
        ));
    }
    Ok(ViewSpec {
        caption,
        steps,
        omega,
        azimuth_deg: v.azimuth_deg,
        elevation_deg: v.elevation_deg,
    })
}

/// `[figure.moving_point]` as written.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(rename = "MovingPoint")]
pub(crate) struct RawMovingPoint {
    pub start: Array<f64, 3>,
    pub velocity: Array<f64, 3>,
}

/// A point moving at a constant velocity through the body (Example 11): r in body axes is
/// `start + velocity · t`, in scene lengths and per second.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovingPoint {
    /// Where the point starts, body coordinates.
    pub start: [f64; 3],
    /// Its velocity through the body, body coordinates.
    pub velocity: [f64; 3],
}

pub(super) fn resolve_moving_point(
    raw: &Option<RawMovingPoint>,
) -> Result<Option<MovingPoint>, FigureError> {
    let Some(raw) = raw else { return Ok(None) };
    for (key, v) in [("start", raw.start.0), ("velocity", raw.velocity.0)] {
        if v.iter().any(|c| !(c.is_finite() && c.abs() <= MAX_LENGTH)) {
            return Err(bad(
                format!("moving_point.{key}"),
                format!(
                    "`figure.moving_point.{key}` must be finite and within ±{MAX_LENGTH:e}, got {v:?}"
                ),
            ));
        }
    }
    Ok(Some(MovingPoint {
        start: raw.start.0,
        velocity: raw.velocity.0,
    }))
}
