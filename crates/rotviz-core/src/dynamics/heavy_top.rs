//! The heavy top: a body with one point fixed, under gravity (Euler's equations with the
//! torque N = r × F, Theorem 6), for any principal moments about the fixed point.
//!
//! Integrated with the classical fourth-order Runge–Kutta method on (ω, q) at a fixed step on
//! a global time grid; checkpoints every `CHECKPOINT_EVERY` steps make the state at any time
//! cheap and identical however it is reached.

use glam::{DMat3, DQuat, DVec3};

use crate::rotation::EulerParameters;

const CHECKPOINT_EVERY: usize = 8;

/// Parameters of a heavy top.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TopParameters {
    /// Principal moments about the fixed point.
    pub moments: DVec3,
    /// The body's mass.
    pub mass: f64,
    /// g, along −z of space.
    pub gravity: f64,
    /// Distance l of the centre of mass from the fixed point, along body +z′.
    pub com_distance: f64,
}

#[derive(Debug, Clone, Copy)]
struct TopState {
    omega: DVec3,
    /// Active body → space rotation (so the passive A is its matrix transposed).
    q: DQuat,
}

/// A heavy top integrated over [0, duration].
#[derive(Debug, Clone)]
pub struct HeavyTop {
    params: TopParameters,
    step: f64,
    checkpoints: Vec<TopState>,
}

/// The simulation left the finite numbers (the step was too coarse or the input absurd).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("the heavy-top simulation blew up (non-finite state) at t = {time} s")]
pub struct BlowUp {
    /// When the state left the finite numbers, seconds.
    pub time: f64,
}

impl HeavyTop {
    /// Integrates from the passive orientation `initial` and body ω `omega0` up to `duration`.
    pub fn new(
        params: TopParameters,
        initial: DMat3,
        omega0: DVec3,
        duration: f64,
    ) -> Result<Self, BlowUp> {
        let step = Self::step_for(&params, omega0);
        let q0 = EulerParameters::from_matrix(initial).quat();
        let mut state = TopState {
            omega: omega0,
            q: q0,
        };
        let total_steps = Self::steps_for(&params, omega0, duration) as usize;
        // Grown as it goes (not reserved from the user's numbers): a scene's work budget is
        // checked before this, and an absurd request must fail by that check, not an abort.
        let mut checkpoints = vec![state];
        let top = Self {
            params,
            step,
            checkpoints: Vec::new(),
        };
        for n in 1..=total_steps.div_ceil(CHECKPOINT_EVERY) {
            for _ in 0..CHECKPOINT_EVERY {
                state = top.rk4(state, step);
            }
            if !(state.omega.is_finite() && state.q.is_finite()) {
                return Err(BlowUp {
                    time: (n * CHECKPOINT_EVERY) as f64 * step,
                });
            }
            checkpoints.push(state);
        }
        Ok(Self { checkpoints, ..top })
    }

    /// The fixed step for these parameters and initial ω: 1/500 of the fastest time scale,
    /// which keeps RK4's energy drift below 1e-10 over thousands of turns.
    pub fn step_for(params: &TopParameters, omega0: DVec3) -> f64 {
        let i_min = params.moments.min_element();
        let gravity_rate =
            (params.mass * params.gravity * params.com_distance.abs() / i_min).sqrt();
        let l = (params.moments * omega0).length();
        let rate = omega0.length().max(gravity_rate).max(l / i_min).max(1e-3);
        (0.002 / rate).min(1e-3)
    }

    /// How many integration steps [`HeavyTop::new`] takes to reach `duration` (saturating, so
    /// that an absurd request reads as a huge number rather than wrapping).
    pub fn steps_for(params: &TopParameters, omega0: DVec3, duration: f64) -> u64 {
        let steps = (duration.max(0.0) / Self::step_for(params, omega0)).ceil() + 1.0;
        if steps.is_finite() {
            steps as u64
        } else {
            u64::MAX
        }
    }

    /// The top's moments, mass, gravity and centre-of-mass distance.
    pub fn parameters(&self) -> TopParameters {
        self.params
    }

    /// The integrator's fixed step, seconds.
    pub fn step(&self) -> f64 {
        self.step
    }

    fn derivative(&self, s: TopState) -> TopState {
        let p = &self.params;
        let i = p.moments;
        // Gravity −Mg ẑ in body axes is −Mg times the body components of ẑ.
        let z_body = s.q.inverse() * DVec3::Z;
        let torque = DVec3::Z.cross(-z_body * (p.mass * p.gravity)) * p.com_distance;
        let w = s.omega;
        let omega_dot = (torque - w.cross(i * w)) / i;
        // q̇ = ½ q ⊗ (0, ω_body).
        let q_dot = s.q * DQuat::from_xyzw(w.x, w.y, w.z, 0.0) * 0.5;
        TopState {
            omega: omega_dot,
            q: q_dot,
        }
    }

    fn rk4(&self, s: TopState, h: f64) -> TopState {
        let add = |a: TopState, k: TopState, f: f64| TopState {
            omega: a.omega + k.omega * f,
            q: a.q + k.q * f,
        };
        let k1 = self.derivative(s);
        let k2 = self.derivative(add(s, k1, 0.5 * h));
        let k3 = self.derivative(add(s, k2, 0.5 * h));
        let k4 = self.derivative(add(s, k3, h));
        let omega = s.omega + (k1.omega + k2.omega * 2.0 + k3.omega * 2.0 + k4.omega) * (h / 6.0);
        let q = s.q + (k1.q + k2.q * 2.0 + k3.q * 2.0 + k4.q) * (h / 6.0);
        TopState {
            omega,
            q: q.normalize(),
        }
    }

    fn state(&self, t: f64) -> TopState {
        let t = t.max(0.0);
        let n = (t / self.step).floor() as usize;
        let last = (self.checkpoints.len() - 1) * CHECKPOINT_EVERY;
        let n = n.min(last);
        let mut state = self.checkpoints[n / CHECKPOINT_EVERY];
        for _ in 0..n % CHECKPOINT_EVERY {
            state = self.rk4(state, self.step);
        }
        let rest = t - n as f64 * self.step;
        if rest > 0.0 {
            self.rk4(state, rest)
        } else {
            state
        }
    }

    /// ω in body axes and the passive A at time t.
    pub fn omega_orientation(&self, t: f64) -> (DVec3, DMat3) {
        let s = self.state(t);
        (s.omega, EulerParameters::from_quat(s.q).matrix())
    }

    /// Potential energy M g l cos θ, θ from the upward space z to body z′.
    pub fn potential_energy(&self, orientation: DMat3) -> f64 {
        let p = &self.params;
        p.mass * p.gravity * p.com_distance * orientation.z_axis.z
    }
}
