//! `type = "rotations"`: finite rotations about named axes, in turn, from the space axes.

use super::Reading;
use crate::scene::{MotionSpec, SceneError};

pub(super) fn read(r: &Reading) -> Result<MotionSpec, SceneError> {
    let Some(list) = &r.m.steps else {
        return Err(
            r.missing("a rotations motion needs `steps`, e.g. [[\"x\", 90.0], [\"y\", 90.0]]")
        );
    };
    let steps = crate::scene::rotation_steps(list.get_ref()).map_err(|e| r.cx.spanned(list, e))?;
    Ok(MotionSpec::Rotations {
        steps,
        easing: r.m.easing(),
    })
}
