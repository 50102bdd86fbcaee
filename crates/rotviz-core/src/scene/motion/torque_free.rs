//! `type = "torque_free"`: the initial orientation and ω; the rest is Euler's equations.

use super::Reading;
use crate::scene::{MotionSpec, SceneError};

pub(super) fn read(r: &Reading) -> Result<MotionSpec, SceneError> {
    let initial = r.initial()?;
    Ok(MotionSpec::TorqueFree {
        initial,
        omega: r.initial_omega(initial)?,
    })
}
