//! `type = "euler_rates"`: φ̇, θ̇, ψ̇ held constant from the initial angles.

use super::Reading;
use crate::scene::{MotionSpec, SceneError};

pub(super) fn read(r: &Reading) -> Result<MotionSpec, SceneError> {
    let initial = r.initial()?;
    let rates = r
        .rates()?
        .ok_or_else(|| r.missing("an euler_rates motion needs `euler_rates` = [φ̇, θ̇, ψ̇]"))?;
    Ok(MotionSpec::EulerRates { initial, rates })
}
