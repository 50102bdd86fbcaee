//! Cayley–Klein parameters and the SU(2) matrix Q (Unit 3, Example 17, Exercises 2–3).

use glam::{DMat3, DVec3};
use num_complex::Complex64;

use super::RotationError;
use super::euler::EulerAngles;
use super::quaternion::EulerParameters;

/// A 2×2 complex matrix, row by row: `[[α, β], [γ, δ]]`.
pub type Su2 = [[Complex64; 2]; 2];

/// Cayley–Klein parameters of a rotation: the entries of the unitary matrix
/// `Q = [[α, β], [γ, δ]]` with `α* = δ`, `β* = −γ`, `αδ − βγ = 1`, acting on
/// `P = [[z, x − iy], [x + iy, −z]]` by `P′ = Q P Q†`, which is `x′ = A x`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CayleyKlein {
    /// α = e0 + i e3.
    pub alpha: Complex64,
    /// β = e2 + i e1.
    pub beta: Complex64,
    /// γ = −e2 + i e1.
    pub gamma: Complex64,
    /// δ = e0 − i e3.
    pub delta: Complex64,
}

impl CayleyKlein {
    /// `α = e0 + i e3`, `β = e2 + i e1`, `γ = −e2 + i e1`, `δ = e0 − i e3`.
    pub fn from_euler_parameters(e: EulerParameters) -> Self {
        Self {
            alpha: Complex64::new(e.e0, e.e3),
            beta: Complex64::new(e.e2, e.e1),
            gamma: Complex64::new(-e.e2, e.e1),
            delta: Complex64::new(e.e0, -e.e3),
        }
    }

    /// Theorem 8 in the book's z-x-z angles: `α = e^{i(ψ+φ)/2} cos(θ/2)`,
    /// `β = i e^{i(ψ−φ)/2} sin(θ/2)`, `γ = i e^{−i(ψ−φ)/2} sin(θ/2)`, `δ = e^{−i(ψ+φ)/2} cos(θ/2)`.
    pub fn from_euler_angles(a: EulerAngles) -> Self {
        let (sh, ch) = (0.5 * a.theta).sin_cos();
        let i = Complex64::i();
        let sum = 0.5 * (a.psi + a.phi);
        let diff = 0.5 * (a.psi - a.phi);
        Self {
            alpha: Complex64::from_polar(ch, sum),
            beta: i * Complex64::from_polar(sh, diff),
            gamma: i * Complex64::from_polar(sh, -diff),
            delta: Complex64::from_polar(ch, -sum),
        }
    }

    /// The same rotation as Euler parameters.
    pub fn euler_parameters(self) -> EulerParameters {
        EulerParameters::new(self.alpha.re, self.beta.im, self.beta.re, self.alpha.im)
    }

    /// The 2×2 unitary matrix [[α, β], [γ, δ]].
    pub fn su2(self) -> Su2 {
        [[self.alpha, self.beta], [self.gamma, self.delta]]
    }

    /// From a matrix of SU(2), checked: unitary and of determinant 1 within `tolerance`.
    pub fn from_su2(q: Su2, tolerance: f64) -> Result<Self, RotationError> {
        let [[alpha, beta], [gamma, delta]] = q;
        let det = alpha * delta - beta * gamma;
        // Unitary with det 1 ⇔ δ = α*, γ = −β*, |α|² + |β|² = 1.
        let deviation = [
            (delta - alpha.conj()).norm(),
            (gamma + beta.conj()).norm(),
            (det - 1.0).norm(),
        ]
        .into_iter()
        .fold(0.0, f64::max);
        if !deviation.is_finite() || deviation > tolerance {
            return Err(RotationError::NotSu2 { deviation });
        }
        Ok(Self {
            alpha,
            beta,
            gamma,
            delta,
        })
    }

    /// `P′ = Q P Q†` with `P = [[z, x − iy], [x + iy, −z]]`: the point's new coordinates.
    pub fn transform(self, p: DVec3) -> DVec3 {
        let q = self.su2();
        let pm = [
            [Complex64::new(p.z, 0.0), Complex64::new(p.x, -p.y)],
            [Complex64::new(p.x, p.y), Complex64::new(-p.z, 0.0)],
        ];
        let q_dagger = [
            [q[0][0].conj(), q[1][0].conj()],
            [q[0][1].conj(), q[1][1].conj()],
        ];
        let out = mul2(mul2(q, pm), q_dagger);
        // P′ = [[z′, x′ − iy′], [x′ + iy′, −z′]].
        DVec3::new(out[1][0].re, out[1][0].im, out[0][0].re)
    }

    /// The real orthogonal 3×3 matrix of `P′ = Q P Q†` (Example 17): the passive `A`.
    pub fn matrix(self) -> DMat3 {
        DMat3::from_cols(
            self.transform(DVec3::X),
            self.transform(DVec3::Y),
            self.transform(DVec3::Z),
        )
    }
}

fn mul2(a: Su2, b: Su2) -> Su2 {
    let mut out = [[Complex64::new(0.0, 0.0); 2]; 2];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, cell) in row.iter_mut().enumerate() {
            *cell = a[i][0] * b[0][j] + a[i][1] * b[1][j];
        }
    }
    out
}
