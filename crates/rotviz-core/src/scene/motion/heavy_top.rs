//! `type = "heavy_top"`: the box on its axis, its fixed point `com_distance` below the centre
//! of mass.

use super::Reading;
use crate::scene::{MAX_LENGTH, MotionSpec, SceneError};

pub(super) fn read(r: &Reading) -> Result<MotionSpec, SceneError> {
    let cx = r.cx;
    let initial = r.initial()?;
    let omega = r.initial_omega(initial)?;
    if !r.is_box {
        return Err(cx.spanned(
            &r.m.kind,
            "a heavy_top is a box on its axis; for a body of parts or a mesh on a pivot write `type = \"rigid_body\"` with `pivot = [x, y, z]`",
        ));
    }
    let gravity = r.gravity()?;
    let Some(l) = &r.m.com_distance else {
        return Err(r.missing(
            "a heavy_top needs `com_distance` (the fixed point to the centre of mass, along body z′)",
        ));
    };
    let com_distance = cx.positive("com_distance", l)?;
    if com_distance > MAX_LENGTH {
        return Err(cx.spanned(
            l,
            format!(
                "`com_distance` must be at most {MAX_LENGTH:e}, got {}",
                crate::text::short_number(com_distance)
            ),
        ));
    }
    Ok(MotionSpec::HeavyTop {
        initial,
        omega,
        gravity,
        com_distance,
    })
}
