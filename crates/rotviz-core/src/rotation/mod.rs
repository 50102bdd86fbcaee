//! Rotation kinematics of a rigid body with one point fixed (f64, pure, no GPU).
//!
//! Conventions, as in the textbook chapter (`shared/reference/rigid-body-kinematics-chapter.txt`):
//! - Space axes are right-handed, z up. A rotation is stored as the **passive** matrix `A` of
//!   Theorem 2: `x_body = A · x_space`. The rows of `A` are the body axes in space coordinates,
//!   so the matrix that places the body in the world (active, body → space) is `Aᵀ`.
//! - Euler angles default to the z-x-z passive sequence, `A = B(ψ)·C(θ)·D(φ)`; the other eleven
//!   sequences, intrinsic or extrinsic, active or passive, are in [`Convention`].
//! - Euler parameters `e0..e3` are the unit quaternion of the body's active rotation, so that
//!   Goldstein's matrix in `e0..e3` is `A`; Cayley–Klein `α = e0 + i e3`, `β = e2 + i e1`,
//!   `γ = −e2 + i e1`, `δ = e0 − i e3`.

mod angular_velocity;
mod axis_angle;
mod cayley_klein;
mod euler;
mod gimbal;
mod orthogonal;
mod quaternion;

pub use angular_velocity::{
    EulerRates, body_omega, rates_from_body_omega, rates_from_space_omega, space_omega,
};
pub use axis_angle::AxisAngle;
pub use cayley_klein::{CayleyKlein, Su2};
pub use euler::{Axis, Composition, Convention, EulerAngles, EulerDecomposition, Sense};
pub use gimbal::Gimbal;
pub use orthogonal::{
    OrthogonalityError, elementary, from_rows, infinitesimal, passive_elementary, rows, skew,
    validate_rotation,
};
pub use quaternion::EulerParameters;

/// Below this, an Euler decomposition's middle angle counts as gimbal lock (radians from 0 or π,
/// or from ±π/2 for Tait–Bryan). Rebuilding `A` from the locked angles errs by about this much.
pub const GIMBAL_LOCK_TOLERANCE: f64 = 1e-13;

/// Errors of the rotation core: all are about input that a caller can get wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RotationError {
    #[error(transparent)]
    /// The matrix is not a proper rotation.
    Orthogonality(#[from] OrthogonalityError),
    #[error(
        "Euler rates are undefined where sin θ = 0 (θ = {theta} rad): φ and ψ turn about the same axis"
    )]
    /// Euler rates at sin θ = 0.
    SingularRates {
        /// θ, radians.
        theta: f64,
    },
    #[error("{what} must be finite, got {value}")]
    /// A number that must be finite is not.
    NotFinite {
        /// What the number is.
        what: &'static str,
        /// The number.
        value: f64,
    },
    #[error("Euler parameters must have unit norm (e0² + e1² + e2² + e3² = 1), got norm {norm}")]
    /// Euler parameters not of unit norm.
    NotUnit {
        /// Their norm.
        norm: f64,
    },
    #[error(
        "not a convention: {0:?} (expected e.g. zxz-passive, zyx-active, xyz-extrinsic-passive)"
    )]
    /// A convention's name that is not one.
    UnknownConvention(String),
    #[error(
        "a 2×2 matrix of the SU(2) group must be unitary with determinant 1 (deviation {deviation:.3e})"
    )]
    /// A 2×2 matrix not in SU(2).
    NotSu2 {
        /// The largest deviation from unitarity or unit determinant.
        deviation: f64,
    },
}
