//! Prescribed motions: the textbook's Euler sweep and constant Euler rates.

use glam::{DMat3, DVec3};

use crate::rotation::{AxisAngle, EulerAngles, EulerRates};

/// How a sweep segment starts and stops.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Easing {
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
    pub target: EulerAngles,
    pub duration: f64,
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
    pub initial: EulerAngles,
    pub rates: EulerRates,
}

impl ConstantRates {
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
    pub sweep: EulerSweep,
    /// χ about this axis (space coordinates) takes the space axes to `target`.
    pub axis: AxisAngle,
}

impl EulerTheorem {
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
