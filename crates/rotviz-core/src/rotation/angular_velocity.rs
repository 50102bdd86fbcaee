//! Angular velocity from Euler rates (Example 13, Exercise 1) and back, z-x-z angles.

use glam::DVec3;

use super::RotationError;
use super::euler::EulerAngles;

/// Below this |sin θ| the rates cannot be recovered from ω (φ̇ and ψ̇ turn about one axis).
pub const RATES_SINGULARITY: f64 = 1e-12;

/// Time derivatives of the z-x-z Euler angles, rad/s.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EulerRates {
    /// φ̇, rad/s.
    pub phi_dot: f64,
    /// θ̇, rad/s.
    pub theta_dot: f64,
    /// ψ̇, rad/s.
    pub psi_dot: f64,
}

impl EulerRates {
    /// The rates φ̇, θ̇, ψ̇.
    pub const fn new(phi_dot: f64, theta_dot: f64, psi_dot: f64) -> Self {
        Self {
            phi_dot,
            theta_dot,
            psi_dot,
        }
    }
}

/// ω in body axes x′ y′ z′ (Example 13):
/// `ω_x′ = φ̇ sinθ sinψ + θ̇ cosψ`, `ω_y′ = φ̇ sinθ cosψ − θ̇ sinψ`, `ω_z′ = φ̇ cosθ + ψ̇`.
pub fn body_omega(a: EulerAngles, r: EulerRates) -> DVec3 {
    let (st, ct) = a.theta.sin_cos();
    let (sp, cp) = a.psi.sin_cos();
    DVec3::new(
        r.phi_dot * st * sp + r.theta_dot * cp,
        r.phi_dot * st * cp - r.theta_dot * sp,
        r.phi_dot * ct + r.psi_dot,
    )
}

/// ω in space axes x y z (Exercise 1):
/// `ω_x = θ̇ cosφ + ψ̇ sinθ sinφ`, `ω_y = θ̇ sinφ − ψ̇ sinθ cosφ`, `ω_z = ψ̇ cosθ + φ̇`.
pub fn space_omega(a: EulerAngles, r: EulerRates) -> DVec3 {
    let (st, ct) = a.theta.sin_cos();
    let (sf, cf) = a.phi.sin_cos();
    DVec3::new(
        r.theta_dot * cf + r.psi_dot * st * sf,
        r.theta_dot * sf - r.psi_dot * st * cf,
        r.psi_dot * ct + r.phi_dot,
    )
}

fn check_sin_theta(a: EulerAngles) -> Result<f64, RotationError> {
    let st = a.theta.sin();
    if st.abs() < RATES_SINGULARITY || !st.is_finite() {
        return Err(RotationError::SingularRates { theta: a.theta });
    }
    Ok(st)
}

/// Euler rates from ω in body axes; an error where sin θ = 0.
pub fn rates_from_body_omega(a: EulerAngles, w: DVec3) -> Result<EulerRates, RotationError> {
    let st = check_sin_theta(a)?;
    let (sp, cp) = a.psi.sin_cos();
    let phi_dot = (w.x * sp + w.y * cp) / st;
    Ok(EulerRates::new(
        phi_dot,
        w.x * cp - w.y * sp,
        w.z - phi_dot * a.theta.cos(),
    ))
}

/// Euler rates from ω in space axes; an error where sin θ = 0.
pub fn rates_from_space_omega(a: EulerAngles, w: DVec3) -> Result<EulerRates, RotationError> {
    let st = check_sin_theta(a)?;
    let (sf, cf) = a.phi.sin_cos();
    let psi_dot = (w.x * sf - w.y * cf) / st;
    Ok(EulerRates::new(
        w.z - psi_dot * a.theta.cos(),
        w.x * cf + w.y * sf,
        psi_dot,
    ))
}
