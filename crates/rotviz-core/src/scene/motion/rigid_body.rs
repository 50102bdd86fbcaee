//! `type = "rigid_body"`: Euler's equations with the torques the scene names — a constant
//! torque, gravity about a pivot, damping and impulses.

use glam::DVec3;
use serde::Deserialize;

use super::Reading;
use crate::scene::spanned::{Context, F3, S};
use crate::scene::{MAX_LENGTH, MotionSpec, SceneError};

/// Most `[[motion.impulse]]` tables.
const MAX_IMPULSES: usize = 1000;

/// One `[[motion.impulse]]` table as written.
#[derive(Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(rename = "Impulse")]
pub(super) struct RawImpulse {
    at: S<f64>,
    angular_impulse: S<F3>,
    frame: Option<S<String>>,
}

pub(super) fn read(r: &Reading) -> Result<MotionSpec, SceneError> {
    let (cx, m) = (r.cx, r.m);
    let initial = r.initial()?;
    let omega = r.initial_omega(initial)?;
    let finite3 = |key: &str, v: &S<F3>| cx.finite(key, v).map(DVec3::from_array);
    let torque = m
        .torque
        .as_ref()
        .map(|t| finite3("torque", t))
        .transpose()?
        .unwrap_or(DVec3::ZERO);
    if let (Some(frame), None) = (&m.torque_frame, &m.torque) {
        return Err(cx.spanned(
            frame,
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
    let gravity = if pivot.is_some() { r.gravity()? } else { 0.0 };
    Ok(MotionSpec::RigidBody {
        initial,
        omega,
        torque,
        torque_in_space,
        gravity,
        pivot,
        damping: damping(cx, &m.damping)?,
        impulses: impulses(cx, &m.impulse, r.duration)?,
    })
}

/// `damping`, c in the torque −c ω: finite, not negative; 0 unless given.
fn damping(cx: &Context, damping: &Option<S<f64>>) -> Result<f64, SceneError> {
    let Some(d) = damping else { return Ok(0.0) };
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
    Ok(v)
}

/// The `[[motion.impulse]]` tables, each at a time within the motion.
fn impulses(
    cx: &Context,
    list: &Option<S<Vec<S<RawImpulse>>>>,
    duration: f64,
) -> Result<Vec<crate::dynamics::Impulse>, SceneError> {
    let Some(list) = list else {
        return Ok(Vec::new());
    };
    if list.get_ref().len() > MAX_IMPULSES {
        return Err(cx.spanned(list, format!("at most {MAX_IMPULSES} impulses")));
    }
    list.get_ref()
        .iter()
        .map(|i| {
            let i = i.get_ref();
            let at = *i.at.get_ref();
            if !(at.is_finite() && (0.0..=duration).contains(&at)) {
                return Err(cx.spanned(
                    &i.at,
                    format!(
                        "an impulse's `at` is a time within the motion, 0 to {} s, got {}",
                        crate::text::short_number(duration),
                        crate::text::short_number(at)
                    ),
                ));
            }
            Ok(crate::dynamics::Impulse {
                at,
                angular_impulse: cx
                    .finite("angular_impulse", &i.angular_impulse)
                    .map(DVec3::from_array)?,
                in_space: in_space(cx, "frame", &i.frame)?,
            })
        })
        .collect()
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
