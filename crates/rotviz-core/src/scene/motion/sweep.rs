//! `type = "euler_sweep"` and `"euler_theorem"`: from the space axes to a target orientation,
//! angle by angle (and, for Euler's theorem, then in one rotation).

use super::{MotionKind, Reading};
use crate::rotation::EulerAngles;
use crate::scene::{MotionSpec, SceneError};

pub(super) fn read(r: &Reading) -> Result<MotionSpec, SceneError> {
    let m = r.m;
    let [phi, theta, psi] = r
        .angles(
            &m.euler_target,
            &m.euler_deg_target,
            "euler_target",
            "euler_deg_target",
        )?
        .ok_or_else(|| {
            r.missing(format!(
                "an {} needs `euler_target` or `euler_deg_target`",
                r.kind.name()
            ))
        })?;
    // θ beyond π in radians is nearly always degrees written into the radians key.
    if let Some(given) = &m.euler_target
        && theta.abs() > std::f64::consts::PI
    {
        return Err(r.cx.spanned(
            given,
            format!(
                "`euler_target` is in radians, and θ = {theta} is more than π: for degrees write `euler_deg_target`"
            ),
        ));
    }
    let target = EulerAngles::new(phi, theta, psi);
    let easing = m.easing();
    Ok(if r.kind == MotionKind::EulerTheorem {
        MotionSpec::EulerTheorem { target, easing }
    } else {
        MotionSpec::EulerSweep { target, easing }
    })
}
