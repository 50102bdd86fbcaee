//! Prescribed motions: the textbook's Euler sweep and constant Euler rates.

use glam::{DMat3, DVec3};

use crate::rotation::{AxisAngle, EulerAngles, EulerRates};

/// How a sweep segment starts and stops.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Default,
    serde::Deserialize,
    serde::Serialize,
    schemars::JsonSchema,
)]
#[serde(rename_all = "lowercase")]
pub enum Easing {
    /// At constant speed.
    Linear,
    /// 3s² − 2s³: zero rate at both ends.
    #[default]
    Smoothstep,
    /// 6s⁵ − 15s⁴ + 10s³: zero rate and acceleration at both ends.
    Smootherstep,
    /// (1 − cos πs)/2.
    Cosine,
}

impl Easing {
    /// The eased fraction and its derivative with respect to s ∈ [0, 1].
    pub fn eval(self, s: f64) -> (f64, f64) {
        let s = s.clamp(0.0, 1.0);
        match self {
            Easing::Linear => (s, 1.0),
            Easing::Smoothstep => (s * s * (3.0 - 2.0 * s), 6.0 * s * (1.0 - s)),
            Easing::Smootherstep => (
                s * s * s * (s * (6.0 * s - 15.0) + 10.0),
                30.0 * s * s * (s - 1.0) * (s - 1.0),
            ),
            Easing::Cosine => {
                let x = std::f64::consts::PI * s;
                (0.5 * (1.0 - x.cos()), 0.5 * std::f64::consts::PI * x.sin())
            }
        }
    }
}

/// φ from 0 to φ₁, then θ from 0 to θ₁, then ψ from 0 to ψ₁, each in a third of the duration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerSweep {
    /// The angles reached at the end.
    pub target: EulerAngles,
    /// Seconds the sweep takes.
    pub duration: f64,
    /// How each angle speeds up and slows down.
    pub easing: Easing,
}

impl EulerSweep {
    /// The angles and their rates at time t (held at the ends outside [0, duration]).
    pub fn angles_rates(&self, t: f64) -> (EulerAngles, EulerRates) {
        let third = self.duration / 3.0;
        let target = self.target.to_array();
        let mut angles = [0.0; 3];
        let mut rates = [0.0; 3];
        for i in 0..3 {
            let s = (t - i as f64 * third) / third;
            let (f, df) = self.easing.eval(s);
            angles[i] = target[i] * f;
            if (0.0..1.0).contains(&s) {
                rates[i] = target[i] * df / third;
            }
        }
        (
            EulerAngles::new(angles[0], angles[1], angles[2]),
            EulerRates::new(rates[0], rates[1], rates[2]),
        )
    }
}

/// Constant Euler rates from initial angles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantRates {
    /// The angles at t = 0.
    pub initial: EulerAngles,
    /// φ̇, θ̇, ψ̇, constant.
    pub rates: EulerRates,
}

impl ConstantRates {
    /// The angles at time `t`.
    pub fn angles(&self, t: f64) -> EulerAngles {
        let a = self.initial;
        let r = self.rates;
        EulerAngles::new(
            a.phi + r.phi_dot * t,
            a.theta + r.theta_dot * t,
            a.psi + r.psi_dot * t,
        )
    }
}

/// Euler's theorem as a motion: the three-step sweep to `target` in the first half of the
/// duration, then, from the space axes again, the single rotation χ about the Euler axis that
/// reaches the same orientation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerTheorem {
    /// The sweep of the first half.
    pub sweep: EulerSweep,
    /// χ about this axis (space coordinates) takes the space axes to `target`.
    pub axis: AxisAngle,
}

impl EulerTheorem {
    /// The sweep to `target` in the first half of `duration`, Euler's rotation in the second.
    pub fn new(target: EulerAngles, duration: f64, easing: Easing) -> Self {
        let sweep = EulerSweep {
            target,
            duration: 0.5 * duration,
            easing,
        };
        Self {
            sweep,
            axis: AxisAngle::from_matrix(target.matrix()),
        }
    }

    /// Whether t falls in the second half (the single rotation).
    pub fn single_rotation(&self, t: f64) -> bool {
        t >= self.sweep.duration
    }

    /// The passive A and ω in body axes at t; the Euler angles too during the sweep.
    pub fn state(&self, t: f64) -> (Option<EulerAngles>, DMat3, DVec3) {
        if !self.single_rotation(t) {
            let (angles, rates) = self.sweep.angles_rates(t);
            return (
                Some(angles),
                angles.matrix(),
                crate::rotation::body_omega(angles, rates),
            );
        }
        let half = self.sweep.duration;
        let (f, df) = self.sweep.easing.eval((t - half) / half);
        let Some(n) = self.axis.axis else {
            return (None, DMat3::IDENTITY, DVec3::ZERO);
        };
        let a = AxisAngle {
            axis: Some(n),
            angle: self.axis.angle * f,
        }
        .matrix();
        // ω along n in space; in body axes A·ω (A·n = n).
        let omega = a * (n * (self.axis.angle * df / half));
        (None, a, omega)
    }
}

/// One finite rotation of a [`RotationSteps`]: by `angle` about a unit axis, fixed in space or
/// the body's own (turned by the steps before).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotationStep {
    /// The axis, a unit vector (in space, or in the body when `body`).
    pub axis: DVec3,
    /// The angle, radians.
    pub angle: f64,
    /// Whether the axis is the body's own (x′, y′, z′) rather than fixed in space.
    pub body: bool,
}

/// Finite rotations one after another, each eased over an equal share of the duration
/// (Examples 5 and 8: the order matters).
#[derive(Debug, Clone, PartialEq)]
pub struct RotationSteps {
    /// The rotations, in turn.
    pub steps: Vec<RotationStep>,
    /// Seconds they take, shared equally.
    pub duration: f64,
    /// How each rotation speeds up and slows down.
    pub easing: Easing,
}

impl RotationSteps {
    /// The steps begun by t, each as its axis in space (a body axis where the body had turned
    /// it when the step began) and the angle turned about it so far (the whole once it is done).
    pub fn turns(&self, t: f64) -> Vec<(DVec3, f64)> {
        let share = self.duration / self.steps.len().max(1) as f64;
        let mut out = Vec::new();
        for (i, step) in self.steps.iter().enumerate() {
            let start = share * i as f64;
            if t < start {
                break;
            }
            let before = self.state(start).0;
            let axis = if step.body {
                before.transpose() * step.axis
            } else {
                step.axis
            };
            out.push((axis, step.angle * self.easing.eval((t - start) / share).0));
        }
        out
    }

    /// The passive A and ω in body axes at t.
    pub fn state(&self, t: f64) -> (DMat3, DVec3) {
        let n = self.steps.len().max(1) as f64;
        let share = self.duration / n;
        // A of a rotation χ about u (passive: x_body = A x_space).
        let passive = |u: DVec3, chi: f64| {
            AxisAngle {
                axis: Some(u),
                angle: chi,
            }
            .matrix()
        };
        let mut a = DMat3::IDENTITY;
        let mut omega = DVec3::ZERO;
        for (i, step) in self.steps.iter().enumerate() {
            let start = share * i as f64;
            let (f, df) = self.easing.eval((t - start) / share);
            if t < start {
                break;
            }
            let turn = passive(step.axis, step.angle * f);
            let rate = step.angle * df / share;
            // The active rotations compose R = R₂R₁ about space axes and R = R₁R₂ about body
            // axes; A is Rᵀ.
            let during = t < start + share;
            if step.body {
                a = turn * a;
                if during {
                    omega = step.axis * rate;
                }
            } else {
                a *= turn;
                if during {
                    omega = a * (step.axis * rate);
                }
            }
        }
        (a, omega)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steps(list: &[(usize, f64, bool)]) -> RotationSteps {
        RotationSteps {
            steps: list
                .iter()
                .map(|&(i, angle, body)| RotationStep {
                    axis: DVec3::AXES[i],
                    angle,
                    body,
                })
                .collect(),
            duration: 2.0,
            easing: Easing::Smoothstep,
        }
    }

    fn distance(a: DMat3, b: DMat3) -> f64 {
        let d = a - b;
        [d.x_axis, d.y_axis, d.z_axis]
            .iter()
            .map(|c| c.length_squared())
            .sum::<f64>()
            .sqrt()
    }

    /// Each turn's axis and angle rebuild the orientation: the steps' rotations about the axes
    /// `turns` gives, in order, are the state's A (body steps included, whose axes have turned).
    #[test]
    fn the_turns_so_far_compose_to_the_orientation() {
        use std::f64::consts::FRAC_PI_2;
        let run = steps(&[(0, FRAC_PI_2, false), (1, 0.7, true), (2, -1.1, false)]);
        for t in [0.3, 0.9, 1.4, 2.0] {
            let mut rotation = DMat3::IDENTITY;
            for (axis, angle) in run.turns(t) {
                // Active rotations about space axes compose on the left.
                let r = AxisAngle {
                    axis: Some(axis),
                    angle,
                }
                .matrix()
                .transpose();
                rotation = r * rotation;
            }
            let a = run.state(t).0;
            assert!(distance(rotation.transpose(), a) < 1e-12, "t = {t}");
        }
        assert_eq!(run.turns(0.0).len(), 1);
        assert_eq!(run.turns(2.0).len(), 3);
    }

    /// Examples 5 and 8: 90° about x then y is not y then x; for small angles δ, ε the two
    /// orders differ by a term of order δε (the commutator), while each differs from the
    /// identity at first order.
    #[test]
    fn finite_rotations_do_not_commute_and_small_ones_do_to_first_order() {
        use std::f64::consts::FRAC_PI_2;
        let xy = steps(&[(0, FRAC_PI_2, false), (1, FRAC_PI_2, false)])
            .state(2.0)
            .0;
        let yx = steps(&[(1, FRAC_PI_2, false), (0, FRAC_PI_2, false)])
            .state(2.0)
            .0;
        assert!(distance(xy, yx) > 1.0);
        // x then y, active R = R_y R_x: body x′ ends along −z, y′ along x, z′ along −y; the
        // rows of A are the body axes in space.
        let rows = [xy.row(0), xy.row(1), xy.row(2)];
        let want = [-DVec3::Z, DVec3::X, -DVec3::Y];
        for (got, want) in rows.iter().zip(want) {
            assert!((*got - want).length() < 1e-15, "{got} vs {want}");
        }
        for d in [1e-2, 1e-3, 1e-4] {
            let a = steps(&[(0, d, false), (1, d, false)]).state(2.0).0;
            let b = steps(&[(1, d, false), (0, d, false)]).state(2.0).0;
            let apart = distance(a, b);
            // ‖[Rx, Ry]‖ ≈ √2 δε: second order, while each is first order from the identity.
            assert!((apart / (d * d) - 2f64.sqrt()).abs() < 0.05, "{d}: {apart}");
            assert!(distance(a, DMat3::IDENTITY) > d);
        }
        // About the body's own axes the order reverses: x′ then y′ is y then x in space.
        let body = steps(&[(0, FRAC_PI_2, true), (1, FRAC_PI_2, true)])
            .state(2.0)
            .0;
        assert!(distance(body, yx) < 1e-14);
    }

    /// ω is the rate of the turn: A(t + h) ≈ (I − [ω]× h) A(t) (ω in body axes: Ȧ = −[ω]× A).
    #[test]
    fn the_angular_velocity_matches_the_turning() {
        for body in [false, true] {
            let motion = steps(&[(0, 1.2, body), (2, -0.7, body), (1, 2.0, body)]);
            for k in 1..40 {
                let t = 0.05 * k as f64;
                let h = 1e-6;
                let (a, w) = motion.state(t);
                let da = (motion.state(t + h).0 - motion.state(t - h).0) * (0.5 / h);
                let skew = DMat3::from_cols(
                    DVec3::new(0.0, w.z, -w.y),
                    DVec3::new(-w.z, 0.0, w.x),
                    DVec3::new(w.y, -w.x, 0.0),
                );
                let want = -(skew * a);
                assert!(distance(da, want) < 1e-6, "body {body} t {t}");
            }
        }
    }
}
