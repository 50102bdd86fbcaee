//! Euler parameters `e0..e3` (a unit quaternion) of a rotation.

use glam::{DMat3, DQuat, DVec3};

use super::RotationError;
use super::orthogonal::rows;

/// Euler parameters: `e0 = cos(χ/2)`, `(e1, e2, e3) = n sin(χ/2)` for the body's active rotation
/// by χ about the unit axis n (space coordinates). Goldstein's matrix in these parameters,
/// [`EulerParameters::matrix`], is the passive `A`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EulerParameters {
    /// The scalar part, cos(χ/2).
    pub e0: f64,
    /// The axis's x component times sin(χ/2).
    pub e1: f64,
    /// The axis's y component times sin(χ/2).
    pub e2: f64,
    /// The axis's z component times sin(χ/2).
    pub e3: f64,
}

impl EulerParameters {
    /// No rotation.
    pub const IDENTITY: Self = Self::new(1.0, 0.0, 0.0, 0.0);

    /// The parameters (e0, e1, e2, e3), taken as given.
    pub const fn new(e0: f64, e1: f64, e2: f64, e3: f64) -> Self {
        Self { e0, e1, e2, e3 }
    }

    /// Checked construction from user input: finite and of unit norm within `tolerance`;
    /// the result is normalised.
    pub fn from_unit(e: [f64; 4], tolerance: f64) -> Result<Self, RotationError> {
        for value in e {
            if !value.is_finite() {
                return Err(RotationError::NotFinite {
                    what: "an Euler parameter",
                    value,
                });
            }
        }
        let q = Self::new(e[0], e[1], e[2], e[3]);
        let norm = q.norm();
        if (norm - 1.0).abs() > tolerance {
            return Err(RotationError::NotUnit { norm });
        }
        Ok(q.normalized())
    }

    /// Active rotation by `angle` about coordinate axis `axis` (0, 1, 2).
    pub fn about_axis(axis: usize, angle: f64) -> Self {
        let (s, c) = (0.5 * angle).sin_cos();
        let mut v = [0.0; 3];
        v[axis] = s;
        Self::new(c, v[0], v[1], v[2])
    }

    /// [e0, e1, e2, e3].
    pub fn to_array(self) -> [f64; 4] {
        [self.e0, self.e1, self.e2, self.e3]
    }

    /// (e1, e2, e3).
    pub fn vector(self) -> DVec3 {
        DVec3::new(self.e1, self.e2, self.e3)
    }

    /// √(e0² + e1² + e2² + e3²).
    pub fn norm(self) -> f64 {
        self.to_array().iter().map(|v| v * v).sum::<f64>().sqrt()
    }

    /// Scaled to unit norm.
    pub fn normalized(self) -> Self {
        let n = self.norm();
        Self::new(self.e0 / n, self.e1 / n, self.e2 / n, self.e3 / n)
    }

    /// The same rotation with `e0 ≥ 0` (q and −q describe one rotation).
    pub fn canonical(self) -> Self {
        if self.e0 < 0.0 { self.negated() } else { self }
    }

    /// All four negated: the same rotation.
    pub fn negated(self) -> Self {
        Self::new(-self.e0, -self.e1, -self.e2, -self.e3)
    }

    /// The inverse rotation.
    pub fn conjugate(self) -> Self {
        Self::new(self.e0, -self.e1, -self.e2, -self.e3)
    }

    /// First `self`, then `next` about the axes as moved: the Hamilton product `self · next`,
    /// whose passive matrix is `next.matrix() · self.matrix()`.
    pub fn then(self, next: Self) -> Self {
        Self::from_quat(self.quat() * next.quat())
    }

    /// As a glam quaternion (x, y, z, w) = (e1, e2, e3, e0), the active body → space rotation.
    pub fn quat(self) -> DQuat {
        DQuat::from_xyzw(self.e1, self.e2, self.e3, self.e0)
    }

    /// From glam's quaternion (x, y, z, w) = (e1, e2, e3, e0).
    pub fn from_quat(q: DQuat) -> Self {
        Self::new(q.w, q.x, q.y, q.z)
    }

    /// Goldstein's passive matrix `A` in Euler parameters (`x_body = A · x_space`).
    pub fn matrix(self) -> DMat3 {
        let Self { e0, e1, e2, e3 } = self;
        super::orthogonal::from_rows([
            [
                e0 * e0 + e1 * e1 - e2 * e2 - e3 * e3,
                2.0 * (e1 * e2 + e0 * e3),
                2.0 * (e1 * e3 - e0 * e2),
            ],
            [
                2.0 * (e1 * e2 - e0 * e3),
                e0 * e0 - e1 * e1 + e2 * e2 - e3 * e3,
                2.0 * (e2 * e3 + e0 * e1),
            ],
            [
                2.0 * (e1 * e3 + e0 * e2),
                2.0 * (e2 * e3 - e0 * e1),
                e0 * e0 - e1 * e1 - e2 * e2 + e3 * e3,
            ],
        ])
    }

    /// Euler parameters of a passive matrix `A`, with `e0 ≥ 0`.
    pub fn from_matrix(a: DMat3) -> Self {
        Self::from_active_matrix(a.transpose())
    }

    /// Euler parameters of an active rotation matrix `R = Aᵀ`, with `e0 ≥ 0`. Shepperd's method:
    /// the largest of the four squared parameters is taken from the diagonal and the rest from
    /// off-diagonal sums, so no square root of a small difference is ever taken.
    pub fn from_active_matrix(r: DMat3) -> Self {
        let m = rows(r);
        let trace = m[0][0] + m[1][1] + m[2][2];
        let candidates = [trace, m[0][0], m[1][1], m[2][2]];
        let largest = (0..4).fold(0, |best, i| {
            if candidates[i] > candidates[best] {
                i
            } else {
                best
            }
        });
        let q = match largest {
            0 => {
                let w = 0.5 * (1.0 + trace).sqrt();
                let f = 0.25 / w;
                Self::new(
                    w,
                    (m[2][1] - m[1][2]) * f,
                    (m[0][2] - m[2][0]) * f,
                    (m[1][0] - m[0][1]) * f,
                )
            }
            1 => {
                let x = 0.5 * (1.0 + m[0][0] - m[1][1] - m[2][2]).sqrt();
                let f = 0.25 / x;
                Self::new(
                    (m[2][1] - m[1][2]) * f,
                    x,
                    (m[0][1] + m[1][0]) * f,
                    (m[0][2] + m[2][0]) * f,
                )
            }
            2 => {
                let y = 0.5 * (1.0 - m[0][0] + m[1][1] - m[2][2]).sqrt();
                let f = 0.25 / y;
                Self::new(
                    (m[0][2] - m[2][0]) * f,
                    (m[0][1] + m[1][0]) * f,
                    y,
                    (m[1][2] + m[2][1]) * f,
                )
            }
            _ => {
                let z = 0.5 * (1.0 - m[0][0] - m[1][1] + m[2][2]).sqrt();
                let f = 0.25 / z;
                Self::new(
                    (m[1][0] - m[0][1]) * f,
                    (m[0][2] + m[2][0]) * f,
                    (m[1][2] + m[2][1]) * f,
                    z,
                )
            }
        };
        q.normalized().canonical()
    }
}
