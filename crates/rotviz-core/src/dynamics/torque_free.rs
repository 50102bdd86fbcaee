//! Torque-free motion of a rigid body, solved exactly: ω(t) in Jacobi elliptic functions
//! (trigonometric for a symmetric body), the orientation from the invariable frame in which L
//! is the z axis: θ and ψ from the body components of L, φ from the quadrature of
//! `φ̇ = |L|(I1ω1² + I2ω2²)/(I1²ω1² + I2²ω2²)` over one period plus a remainder.

use std::f64::consts::PI;

use glam::{DMat3, DVec3};

use super::elliptic::{Jacobi, complete_k_complement, elliptic_u_from_sn_cn};
use super::quadrature::{GaussLegendre, PiecewiseIntegral};

/// How ω(t) is written.
// One per motion, so the size of the elliptic variant (its AGM ladder) does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
enum OmegaSolution {
    /// ω constant (rotation about a principal axis, or a spherical body).
    Constant(DVec3),
    /// Two equal moments: ω_s constant along the symmetry axis s, and (ω_j + iω_k) turning at Ω.
    Symmetric {
        axes: [usize; 3],
        omega0: DVec3,
        rate: f64,
    },
    /// ω_q = A_q cn u, ω_b = A_b sn u, ω_p = A_p dn u, with u = λt + u0.
    Elliptic {
        q: usize,
        b: usize,
        p: usize,
        amplitude: DVec3,
        lambda: f64,
        u0: f64,
        jacobi: Jacobi,
    },
}

/// The exact torque-free motion from an initial orientation and angular velocity.
#[derive(Debug, Clone)]
pub struct TorqueFree {
    moments: DVec3,
    omega: OmegaSolution,
    /// Space → invariable frame (whose z is along L).
    to_invariable: DMat3,
    /// The orientation at t = 0, for the constant-ω case.
    initial: DMat3,
    l_magnitude: f64,
    phi0: f64,
    /// The period of φ̇, its mean over a period, and the integral of φ̇ − mean over one
    /// period as a table.
    phi_period: Option<f64>,
    phi_rate: f64,
    /// The table's integral over a whole period (≈ 0), taken out linearly.
    phi_rest_drift: f64,
    phi_table: Option<PiecewiseIntegral>,
}

impl TorqueFree {
    /// `initial` is the passive A at t = 0; `omega0` is ω in body (principal) axes.
    pub fn new(moments: DVec3, initial: DMat3, omega0: DVec3) -> Self {
        let omega = solve_omega(moments, omega0);
        let l_body = moments * omega0;
        let l_magnitude = l_body.length();
        let l_space = initial.transpose() * l_body;
        let to_invariable = invariable_frame(if l_magnitude > 0.0 {
            l_space / l_magnitude
        } else {
            DVec3::Z
        });
        let mut motion = Self {
            moments,
            omega,
            to_invariable,
            initial,
            l_magnitude,
            phi0: 0.0,
            phi_period: None,
            phi_rate: 0.0,
            phi_rest_drift: 0.0,
            phi_table: None,
        };
        if !matches!(motion.omega, OmegaSolution::Constant(_)) {
            // φ0 from the whole matrix, so it is exact even where θ is small.
            let d = motion.nutation_spin(omega0).transpose() * initial * to_invariable.transpose();
            motion.phi0 = d.y_axis.x.atan2(d.x_axis.x);
            motion.phi_period = motion.phi_dot_period();
            if let Some(period) = motion.phi_period {
                // As many panels as Gauss–Legendre needs to integrate one period to rounding;
                // the Chebyshev table on those panels is as accurate and far cheaper to query.
                let rule = GaussLegendre::get();
                let phi_dot = |t: f64| motion.phi_dot(t);
                let mut panels = 4;
                let mut previous = rule.integrate(phi_dot, 0.0, period, panels);
                while panels < 1 << 14 {
                    panels *= 2;
                    let next = rule.integrate(phi_dot, 0.0, period, panels);
                    let converged = (next - previous).abs() <= 1e-15 * next.abs().max(1.0);
                    previous = next;
                    if converged {
                        break;
                    }
                }
                // φ = φ0 + (mean rate)·t + a periodic rest: the table holds only the rest, so
                // its rounding is that of the rest (small), not of φ over a whole period (over
                // 10⁶ rad for a near-spherical body, whose period is long).
                let rate = previous / period;
                let rest = |t: f64| motion.phi_dot(t) - rate;
                let table = PiecewiseIntegral::new(rest, 0.0, period, panels);
                // The table's own integral of the rest over a period is not exactly 0 (its fit
                // and the rule differ in the last digits); that much goes into the rate, so
                // that φ is continuous from one period to the next.
                motion.phi_rate = rate + table.total() / period;
                motion.phi_rest_drift = table.total();
                motion.phi_table = Some(table);
            }
        }
        motion
    }

    /// Principal moments.
    pub fn moments(&self) -> DVec3 {
        self.moments
    }

    /// The period of ω(t) in seconds, where ω is periodic and not constant.
    pub fn omega_period(&self) -> Option<f64> {
        match &self.omega {
            OmegaSolution::Constant(_) => None,
            OmegaSolution::Symmetric { rate, .. } => (*rate != 0.0).then(|| 2.0 * PI / rate.abs()),
            OmegaSolution::Elliptic { lambda, jacobi, .. } => {
                (jacobi.m1() > 0.0).then(|| 4.0 * complete_k_complement(jacobi.m1()) / lambda)
            }
        }
    }

    /// λ of ω's elliptic functions (u = λt + u0), for a body with three different moments.
    pub fn elliptic_rate(&self) -> Option<f64> {
        match &self.omega {
            OmegaSolution::Elliptic { lambda, .. } => Some(*lambda),
            _ => None,
        }
    }

    /// 1 − m of ω's elliptic functions: how near the motion is to the separatrix (0 on it).
    pub fn complementary_parameter(&self) -> Option<f64> {
        match &self.omega {
            OmegaSolution::Elliptic { jacobi, .. } => Some(jacobi.m1()),
            _ => None,
        }
    }

    /// ω in body axes at time t.
    pub fn omega(&self, t: f64) -> DVec3 {
        match &self.omega {
            OmegaSolution::Constant(w) => *w,
            OmegaSolution::Symmetric {
                axes: [s, j, k],
                omega0,
                rate,
            } => {
                let (sin, cos) = (rate * t).sin_cos();
                let mut w = DVec3::ZERO;
                w[*s] = omega0[*s];
                w[*j] = omega0[*j] * cos - omega0[*k] * sin;
                w[*k] = omega0[*j] * sin + omega0[*k] * cos;
                w
            }
            OmegaSolution::Elliptic {
                q,
                b,
                p,
                amplitude,
                lambda,
                u0,
                jacobi,
            } => {
                let (sn, cn, dn) = jacobi.sn_cn_dn(lambda * t + u0);
                let mut w = DVec3::ZERO;
                w[*q] = amplitude[*q] * cn;
                w[*b] = amplitude[*b] * sn;
                w[*p] = amplitude[*p] * dn;
                w
            }
        }
    }

    /// The passive orientation A at time t.
    pub fn orientation(&self, t: f64) -> DMat3 {
        self.omega_orientation(t).1
    }

    /// ω in body axes and the passive A at time t, ω computed once for both.
    pub fn omega_orientation(&self, t: f64) -> (DVec3, DMat3) {
        if let OmegaSolution::Constant(w) = self.omega {
            // Rotation about a fixed body axis: A(t) = R(ω t)ᵀ-about-that-axis · A0.
            let angle = w.length() * t;
            if angle == 0.0 {
                return (w, self.initial);
            }
            let turn = crate::rotation::AxisAngle {
                axis: Some(w.normalize()),
                angle,
            };
            return (w, turn.matrix() * self.initial);
        }
        let omega = self.omega(t);
        let (sin_phi, cos_phi) = self.phi(t).sin_cos();
        let d = DMat3::from_cols(
            DVec3::new(cos_phi, -sin_phi, 0.0),
            DVec3::new(sin_phi, cos_phi, 0.0),
            DVec3::Z,
        );
        (omega, self.nutation_spin(omega) * d * self.to_invariable)
    }

    /// B(ψ)·C(θ) of the invariable-frame Euler angles, straight from L in body axes =
    /// |L|(sθ sψ, sθ cψ, cθ): no angle is formed, so no atan2 and no sine of it.
    fn nutation_spin(&self, omega: DVec3) -> DMat3 {
        let l = (self.moments * omega).normalize();
        // A unit vector's components: their squares neither overflow nor matter if they
        // underflow (then θ is 0 to rounding and ψ is set to 0).
        let sin_theta = (l.x * l.x + l.y * l.y).sqrt();
        let (sin_psi, cos_psi) = if sin_theta > 0.0 {
            (l.x / sin_theta, l.y / sin_theta)
        } else {
            (0.0, 1.0)
        };
        let cos_theta = l.z;
        // Rows: (cψ, sψ cθ, sψ sθ), (−sψ, cψ cθ, cψ sθ), (0, −sθ, cθ).
        DMat3::from_cols(
            DVec3::new(cos_psi, -sin_psi, 0.0),
            DVec3::new(sin_psi * cos_theta, cos_psi * cos_theta, -sin_theta),
            DVec3::new(sin_psi * sin_theta, cos_psi * sin_theta, cos_theta),
        )
    }

    fn phi_dot(&self, t: f64) -> f64 {
        let w = self.omega(t);
        let i = self.moments;
        let num = i.x * w.x * w.x + i.y * w.y * w.y;
        let den = (i.x * w.x).powi(2) + (i.y * w.y).powi(2);
        self.l_magnitude * num / den
    }

    /// The period of φ̇: that of ω1² and ω2², half the period of ω (a dn-only axis 3 has the
    /// same). `None` where φ̇ is constant or the motion is not periodic.
    fn phi_dot_period(&self) -> Option<f64> {
        match &self.omega {
            OmegaSolution::Symmetric { axes, .. } if axes[0] == 2 => None,
            _ => self.omega_period().map(|p| 0.5 * p),
        }
    }

    /// Gauss–Legendre panels one evaluation of φ at time `t` integrates: 0 where a table of one
    /// period serves (the usual case), λ·t·16 on (or numerically at) the separatrix, where φ
    /// is integrated from 0 each time. Callers bound their work with it.
    pub fn phi_panels_at(&self, t: f64) -> f64 {
        match (&self.phi_table, &self.omega) {
            (None, OmegaSolution::Elliptic { lambda, .. }) => (lambda * t.abs() * 16.0).ceil(),
            _ => 0.0,
        }
    }

    fn phi(&self, t: f64) -> f64 {
        if let (Some(period), Some(table)) = (self.phi_period, &self.phi_table) {
            let whole = (t / period).floor();
            let within = t - whole * period;
            return self.phi0
                + self.phi_rate * t
                + (table.at(within) - self.phi_rest_drift * (within / period));
        }
        match &self.omega {
            // Constant φ̇ (symmetric about z′).
            OmegaSolution::Symmetric { axes, .. } if axes[0] == 2 => {
                self.phi0 + self.phi_dot(0.0) * t
            }
            // On the separatrix: no period; integrate from 0 with a density set by λ.
            OmegaSolution::Elliptic { lambda, .. } => {
                let panels = (lambda * t.abs() * 16.0).ceil().max(1.0) as usize;
                self.phi0 + GaussLegendre::get().integrate(|s| self.phi_dot(s), 0.0, t, panels)
            }
            _ => self.phi0,
        }
    }
}

/// A rotation whose third row is `l`: it takes the unit vector `l` to z.
fn invariable_frame(l: DVec3) -> DMat3 {
    let helper = if l.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
    let u = (helper - l * helper.dot(l)).normalize();
    let v = l.cross(u);
    DMat3::from_cols(u, v, l).transpose()
}

fn solve_omega(moments: DVec3, w0: DVec3) -> OmegaSolution {
    let nonzero = (0..3).filter(|&i| w0[i] != 0.0).count();
    let i = moments;
    if nonzero <= 1 || (i.x == i.y && i.y == i.z) {
        return OmegaSolution::Constant(w0);
    }
    // Two equal moments: the symmetric top, in trigonometric functions.
    for s in 0..3 {
        let (j, k) = ((s + 1) % 3, (s + 2) % 3);
        if i[j] == i[k] {
            let rate = (i[s] - i[j]) * w0[s] / i[j];
            return OmegaSolution::Symmetric {
                axes: [s, j, k],
                omega0: w0,
                rate,
            };
        }
    }
    // Euler's equations ω̇_i = c_i ω_j ω_k, (i, j, k) cyclic.
    let c = DVec3::new((i.y - i.z) / i.x, (i.z - i.x) / i.y, (i.x - i.y) / i.z);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| i[a].total_cmp(&i[b]));
    let [small, b, large] = order;
    // L² − 2T·I_k = Σ_i I_i ω_i² (I_i − I_k), in which the k-th term vanishes exactly: formed
    // so, it keeps its digits where L² and 2T·I_k nearly cancel (near the separatrix for
    // k = b, where the spin about b dominates both; for every k on a near-spherical body).
    let excess = |k: usize| -> f64 {
        (0..3)
            .filter(|&n| n != k)
            .map(|n| i[n] * w0[n] * w0[n] * (i[n] - i[k]))
            .sum()
    };
    // The axis about which ω never changes sign (dn) is the largest-moment axis when
    // L² > 2T·I_b, the smallest otherwise; sn is the middle axis, cn the remaining one.
    let excess_b = excess(b);
    let (p, q) = if excess_b >= 0.0 {
        (large, small)
    } else {
        (small, large)
    };
    let (excess_p, excess_q) = (excess(p), excess(q));
    let amp_q = (excess_p / (i[q] * (i[q] - i[p]))).max(0.0).sqrt();
    let amp_p = (excess_q / (i[p] * (i[p] - i[q])))
        .max(0.0)
        .sqrt()
        .copysign(w0[p]);
    let lambda = (-c[b] * c[q]).max(0.0).sqrt() * amp_p.abs();
    let amp_b = c[b] * amp_q * amp_p / lambda;
    // 1 − m = (I_p − I_q)(L² − 2T·I_b) / ((I_p − I_b)(L² − 2T·I_q)), m by Landau & Lifshitz
    // §37 with the axes named by role; each factor is a sum above or a difference of moments.
    let m1 = ((i[p] - i[q]) * excess_b / ((i[p] - i[b]) * excess_q)).clamp(0.0, 1.0);
    let jacobi = Jacobi::with_complement(m1);
    // u0 from sn u0 = ω_b/A_b, cn u0 = ω_q/A_q (A_q > 0).
    let u0 = if m1 > 0.0 {
        elliptic_u_from_sn_cn(w0[b] / amp_b, w0[q] / amp_q, m1)
    } else {
        (w0[b] / amp_b).atanh()
    };
    let mut amplitude = DVec3::ZERO;
    amplitude[q] = amp_q;
    amplitude[b] = amp_b;
    amplitude[p] = amp_p;
    OmegaSolution::Elliptic {
        q,
        b,
        p,
        amplitude,
        lambda,
        u0,
        jacobi,
    }
}
