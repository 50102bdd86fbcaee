//! Euler's theorem: a rotation is a single turn χ about an axis (the eigenvector with λ = 1).

use glam::{DMat3, DVec3};

use super::quaternion::EulerParameters;

/// The single rotation equivalent to `A`: the body turns by `angle` χ ∈ [0, π] right-handedly
/// about `axis` (unit, space coordinates; `A · axis = axis`). `axis` is `None` when χ = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisAngle {
    /// The unit axis; `None` for the identity (no axis is defined).
    pub axis: Option<DVec3>,
    /// The angle, radians, in [0, π].
    pub angle: f64,
}

impl AxisAngle {
    /// From Euler parameters, robustly: χ = 2·atan2(|e|, e0) never takes the `acos` of a
    /// number near ±1, so χ is accurate to rounding near 0 and near π.
    pub fn from_euler_parameters(q: EulerParameters) -> Self {
        let q = q.canonical();
        let v = q.vector();
        let s = v.length();
        let angle = 2.0 * s.atan2(q.e0);
        if s == 0.0 {
            return Self {
                axis: None,
                angle: 0.0,
            };
        }
        let mut axis = v / s;
        if q.e0 == 0.0 {
            // At χ = π, n and −n are the same rotation: pick the one whose largest component is
            // positive, so the answer does not depend on rounding upstream.
            let largest = axis.abs().max_position();
            if axis[largest] < 0.0 {
                axis = -axis;
            }
        }
        Self {
            axis: Some(axis),
            angle,
        }
    }

    /// Euler's axis and angle of the passive matrix `a`.
    pub fn from_matrix(a: DMat3) -> Self {
        Self::from_euler_parameters(EulerParameters::from_matrix(a))
    }

    /// The same rotation as Euler parameters.
    pub fn euler_parameters(self) -> EulerParameters {
        match self.axis {
            None => EulerParameters::IDENTITY,
            Some(n) => {
                let (s, c) = (0.5 * self.angle).sin_cos();
                EulerParameters::new(c, n.x * s, n.y * s, n.z * s)
            }
        }
    }

    /// The passive matrix `A` of this rotation.
    pub fn matrix(self) -> DMat3 {
        self.euler_parameters().matrix()
    }
}
