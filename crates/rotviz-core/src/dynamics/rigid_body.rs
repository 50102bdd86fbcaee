//! Euler's equations with applied torques (Theorem 6), for any principal moments:
//! `I ω̇ = N − ω × I ω` in body axes, with `q̇ = ½ q ⊗ ω` carrying the orientation.
//!
//! The torque N is a constant body torque, a constant space torque, gravity on the centre of
//! mass about the fixed point (the heavy top of any shape: Lagrange's, Kovalevskaya's) and
//! viscous damping −c ω; angular impulses change L at given instants.
//!
//! Integrated by the three-stage Gauss–Legendre method (order 6, implicit, solved by fixed
//! point to rounding) with step-doubling error control. Gauss methods keep every quadratic
//! invariant of the flow exactly, so |q| = 1, |L|² and the torque-free energy do not drift,
//! and the heavy top's energy (quadratic in ω and in q) neither; q is renormalised after each
//! step only to remove rounding. Every accepted step is a checkpoint: the state at any t is one
//! Gauss step from the last checkpoint at or before it, identical however it is reached.

use glam::{DMat3, DQuat, DVec3};

use crate::rotation::EulerParameters;

/// Local error allowed per step, relative to |ω| (and absolute on the unit quaternion).
pub const TOLERANCE: f64 = 2e-14;

/// The applied torques, in the body axes x′ y′ z′ (principal at the fixed point).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Torques {
    /// Constant torque in body axes.
    pub body: DVec3,
    /// Constant torque in space axes.
    pub space: DVec3,
    /// g (acceleration of gravity along −z of space); 0 for none.
    pub gravity: f64,
    /// The body's mass.
    pub mass: f64,
    /// The centre of mass in body axes, from the fixed point.
    pub center_of_mass: DVec3,
    /// c in the damping torque −c ω.
    pub damping: f64,
}

impl Torques {
    /// Whether no torque acts: the motion is then the exact torque-free one.
    pub fn is_zero(&self) -> bool {
        self.body == DVec3::ZERO
            && self.space == DVec3::ZERO
            && self.damping == 0.0
            && (self.gravity == 0.0 || self.mass == 0.0 || self.center_of_mass == DVec3::ZERO)
    }
}

/// An angular impulse at one instant: L jumps by it (body axes or space axes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Impulse {
    /// When it acts, seconds.
    pub at: f64,
    /// The jump in L.
    pub angular_impulse: DVec3,
    /// True if `angular_impulse` is in space axes.
    pub in_space: bool,
}

/// Why the motion could not be integrated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RigidBodyError {
    #[error("the simulation blew up (non-finite state) at t = {time} s")]
    /// The state left the finite numbers.
    BlowUp {
        /// When, seconds.
        time: f64,
    },
    #[error(
        "the motion needs more than {limit} integration steps (at t = {time:.6} s of {duration} s, the steps are down to {step:.3e} s)"
    )]
    /// The steps the motion needs exceed the limit.
    TooManySteps {
        /// The most steps allowed.
        limit: u64,
        /// How far the integration got, seconds.
        time: f64,
        /// The motion's duration, seconds.
        duration: f64,
        /// The step size it was down to, seconds.
        step: f64,
    },
}

/// ω (body axes) and q (the active body → space rotation; the passive A is its matrix
/// transposed), as one vector of seven numbers.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Y([f64; 7]);

impl Y {
    fn new(omega: DVec3, q: DQuat) -> Y {
        Y([omega.x, omega.y, omega.z, q.x, q.y, q.z, q.w])
    }
    fn omega(&self) -> DVec3 {
        DVec3::new(self.0[0], self.0[1], self.0[2])
    }
    fn q(&self) -> DQuat {
        DQuat::from_xyzw(self.0[3], self.0[4], self.0[5], self.0[6])
    }
    fn plus(&self, other: &Y, f: f64) -> Y {
        Y(std::array::from_fn(|i| self.0[i] + other.0[i] * f))
    }
    fn is_finite(&self) -> bool {
        self.0.iter().all(|v| v.is_finite())
    }
    fn normalized(self) -> Y {
        Y::new(self.omega(), self.q().normalize())
    }
}

/// A rigid body under torques, integrated over [0, duration].
#[derive(Debug, Clone)]
pub struct RigidBody {
    moments: DVec3,
    torques: Torques,
    /// (t, state) at each accepted step; a time holds two entries where an impulse acts there
    /// (before, then after), and the later one wins.
    checkpoints: Vec<(f64, Y)>,
    /// The scale of ω in the error norm (rad/s).
    omega_scale: f64,
}

// The three-stage Gauss–Legendre tableau (Butcher 1964).
const SQRT15: f64 = 3.872_983_346_207_417;
const GAUSS_C: [f64; 3] = [0.5 - SQRT15 / 10.0, 0.5, 0.5 + SQRT15 / 10.0];
const GAUSS_B: [f64; 3] = [5.0 / 18.0, 4.0 / 9.0, 5.0 / 18.0];
const GAUSS_A: [[f64; 3]; 3] = [
    [
        5.0 / 36.0,
        2.0 / 9.0 - SQRT15 / 15.0,
        5.0 / 36.0 - SQRT15 / 30.0,
    ],
    [
        5.0 / 36.0 + SQRT15 / 24.0,
        2.0 / 9.0,
        5.0 / 36.0 - SQRT15 / 24.0,
    ],
    [
        5.0 / 36.0 + SQRT15 / 30.0,
        2.0 / 9.0 + SQRT15 / 15.0,
        5.0 / 36.0,
    ],
];

impl RigidBody {
    /// What one of this integrator's steps weighs against a step budget counted in heavy-top
    /// steps (`output.max_steps`): three implicit Gauss solves and a kept state of 64 bytes
    /// against the heavy top's one explicit step and 8 bytes. Measured on the 2-core machine:
    /// 2.2 µs and 56 bytes a step against 0.16 µs and 9 bytes, so 14× the time; rounded up.
    pub const STEP_WEIGHT: u64 = 16;

    /// Integrates from the passive orientation `initial` and body ω `omega0` to `duration`,
    /// applying `impulses` at their times, in at most `max_steps` steps.
    pub fn new(
        moments: DVec3,
        torques: Torques,
        initial: DMat3,
        omega0: DVec3,
        impulses: &[Impulse],
        duration: f64,
        max_steps: u64,
    ) -> Result<Self, RigidBodyError> {
        let omega_scale = Self::rate(moments, &torques, omega0, impulses);
        let mut body = RigidBody {
            moments,
            torques,
            checkpoints: Vec::new(),
            omega_scale,
        };
        let q0 = EulerParameters::from_matrix(initial).quat();
        let mut y = Y::new(omega0, q0);
        let mut t = 0.0;
        let mut h = 0.05 / omega_scale;
        body.checkpoints.push((0.0, y));
        let mut pending: Vec<Impulse> = impulses.to_vec();
        pending.sort_by(|a, b| a.at.total_cmp(&b.at));
        let mut pending = pending.into_iter().peekable();
        let mut steps = 0u64;
        loop {
            // Impulses due now.
            while let Some(i) = pending.peek().copied().filter(|i| i.at <= t) {
                pending.next();
                y = body.kicked(y, &i);
                body.checkpoints.push((t, y));
            }
            if t >= duration {
                break;
            }
            let stop = pending.peek().map_or(duration, |i| i.at.min(duration));
            let last = t + h >= stop;
            let step = if last { stop - t } else { h };
            steps += 1;
            if steps > max_steps {
                return Err(RigidBodyError::TooManySteps {
                    limit: max_steps,
                    time: t,
                    duration,
                    step: h,
                });
            }
            let full = body.gauss(y, step);
            let half = body
                .gauss(y, 0.5 * step)
                .and_then(|m| body.gauss(m, 0.5 * step));
            let (Some(full), Some(half)) = (full, half) else {
                h *= 0.25;
                // (NaN counts as too small.)
                if h.is_nan() || h <= 1e-12 * duration.max(1.0) / omega_scale {
                    return Err(RigidBodyError::BlowUp { time: t });
                }
                continue;
            };
            let err = body.error(&full, &half);
            if !err.is_finite() || !half.is_finite() {
                return Err(RigidBodyError::BlowUp { time: t });
            }
            if err <= TOLERANCE {
                t = if last { stop } else { t + step };
                y = half;
                body.checkpoints.push((t, y));
            }
            let grow = if err == 0.0 {
                2.0
            } else {
                (0.9 * (TOLERANCE / err).powf(1.0 / 7.0)).clamp(0.2, 2.0)
            };
            // After a short step to an impulse or the end, keep the step that was working.
            if !(last && err <= TOLERANCE) || step >= h {
                h = step * grow;
            }
        }
        Ok(body)
    }

    /// The fastest rate of the motion (rad/s): ω, and those that gravity, the torques, the
    /// impulses and the damping give the body.
    fn rate(moments: DVec3, torques: &Torques, omega0: DVec3, impulses: &[Impulse]) -> f64 {
        let i_min = moments.min_element();
        let gravity_rate = (torques.mass * torques.gravity * torques.center_of_mass.length()
            / i_min)
            .abs()
            .sqrt();
        let torque_rate = ((torques.body.length() + torques.space.length()) / i_min).sqrt();
        let impulse_rate = impulses
            .iter()
            .fold(0.0f64, |m, i| m.max(i.angular_impulse.length() / i_min));
        omega0
            .length()
            .max(gravity_rate)
            .max(torque_rate)
            .max(impulse_rate)
            .max(torques.damping.abs() / i_min)
            .max(1e-6)
    }

    /// At least how many steps [`RigidBody::new`] takes to `duration`: the steps it accepts
    /// turn the body by under 0.1 rad at its initial rates (measured: 0.05–0.07), so a scene
    /// over its step limit by this count is refused before any is taken (saturating).
    pub fn least_steps(
        moments: DVec3,
        torques: &Torques,
        omega0: DVec3,
        impulses: &[Impulse],
        duration: f64,
    ) -> u64 {
        let steps =
            (duration.max(0.0) * Self::rate(moments, torques, omega0, impulses) / 0.1).ceil();
        if steps.is_finite() {
            steps as u64
        } else {
            u64::MAX
        }
    }

    /// Principal moments about the fixed point.
    pub fn moments(&self) -> DVec3 {
        self.moments
    }

    /// The torques the body feels.
    pub fn torques(&self) -> &Torques {
        &self.torques
    }

    /// How many states the integration kept.
    pub fn steps(&self) -> usize {
        self.checkpoints.len() - 1
    }

    /// The error of a step of h against two of h/2, relative to the scale of ω.
    fn error(&self, full: &Y, half: &Y) -> f64 {
        let scale = self.omega_scale.max(half.omega().length());
        let omega = (full.omega() - half.omega()).abs().max_element() / scale;
        let q = (0..4)
            .map(|i| (full.0[3 + i] - half.0[3 + i]).abs())
            .fold(0.0f64, f64::max);
        omega.max(q)
    }

    /// L changes by the impulse: ω by I⁻¹ ΔL (body axes).
    fn kicked(&self, y: Y, impulse: &Impulse) -> Y {
        let q = y.q();
        let dl = if impulse.in_space {
            q.inverse() * impulse.angular_impulse
        } else {
            impulse.angular_impulse
        };
        Y::new(y.omega() + dl / self.moments, q)
    }

    /// The body torque at this state.
    pub fn torque(&self, omega: DVec3, q: DQuat) -> DVec3 {
        let p = &self.torques;
        let mut n = p.body - omega * p.damping;
        if p.space != DVec3::ZERO {
            n += q.inverse() * p.space;
        }
        if p.gravity != 0.0 {
            // Gravity −M g ẑ, in body axes, on the centre of mass.
            let down = q.inverse() * DVec3::NEG_Z * (p.mass * p.gravity);
            n += p.center_of_mass.cross(down);
        }
        n
    }

    fn derivative(&self, y: &Y) -> Y {
        let (w, q) = (y.omega(), y.q());
        let i = self.moments;
        let omega_dot = (self.torque(w, q) - w.cross(i * w)) / i;
        let q_dot = q * DQuat::from_xyzw(w.x, w.y, w.z, 0.0) * 0.5;
        Y::new(omega_dot, q_dot)
    }

    /// One Gauss–Legendre step of h, or `None` if its stage equations did not converge.
    fn gauss(&self, y: Y, h: f64) -> Option<Y> {
        let f0 = self.derivative(&y);
        let mut z: [Y; 3] = GAUSS_C.map(|c| Y([0.0; 7]).plus(&f0, c * h));
        let mut k = [f0; 3];
        let scale = 1.0 + y.0.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut converged = false;
        for _ in 0..60 {
            for (ki, zi) in k.iter_mut().zip(&z) {
                *ki = self.derivative(&y.plus(zi, 1.0));
            }
            let mut change = 0.0f64;
            for (i, zi) in z.iter_mut().enumerate() {
                let new = Y(std::array::from_fn(|n| {
                    h * (GAUSS_A[i][0] * k[0].0[n]
                        + GAUSS_A[i][1] * k[1].0[n]
                        + GAUSS_A[i][2] * k[2].0[n])
                }));
                for n in 0..7 {
                    change = change.max((new.0[n] - zi.0[n]).abs());
                }
                *zi = new;
            }
            if !change.is_finite() {
                return None;
            }
            if change <= 4.0 * f64::EPSILON * scale {
                converged = true;
                break;
            }
        }
        if !converged {
            return None;
        }
        for (ki, zi) in k.iter_mut().zip(&z) {
            *ki = self.derivative(&y.plus(zi, 1.0));
        }
        let next = Y(std::array::from_fn(|n| {
            y.0[n] + h * (GAUSS_B[0] * k[0].0[n] + GAUSS_B[1] * k[1].0[n] + GAUSS_B[2] * k[2].0[n])
        }));
        Some(next.normalized())
    }

    fn state(&self, t: f64) -> Y {
        let t = t.max(0.0);
        // The last checkpoint at or before t.
        let after = self.checkpoints.partition_point(|(tk, _)| *tk <= t);
        let (tk, y) = self.checkpoints[after.max(1) - 1];
        let rest = t - tk;
        if rest <= 0.0 {
            return y;
        }
        // Within the run the rest is shorter than the accepted step after tk; past its end
        // (t beyond the duration) it may be long, and goes in pieces no longer than the last.
        let within = after < self.checkpoints.len();
        match within.then(|| self.gauss(y, rest)).flatten() {
            Some(s) => s,
            None => self.coast(tk, y, t),
        }
    }

    /// From (tk, y) to t in steps no longer than the integration's last.
    fn coast(&self, tk: f64, mut y: Y, t: f64) -> Y {
        let n = self.checkpoints.len();
        let last = if n >= 2 {
            (self.checkpoints[n - 1].0 - self.checkpoints[n - 2].0).max(1e-9)
        } else {
            0.05 / self.omega_scale
        };
        let pieces = ((t - tk) / last).ceil().clamp(1.0, 1e6) as usize;
        let h = (t - tk) / pieces as f64;
        for _ in 0..pieces {
            match self.gauss(y, h) {
                Some(next) => y = next,
                None => return Y([f64::NAN; 7]),
            }
        }
        y
    }

    /// ω in body axes and the passive A at time t.
    pub fn omega_orientation(&self, t: f64) -> (DVec3, DMat3) {
        let y = self.state(t);
        (y.omega(), EulerParameters::from_quat(y.q()).matrix())
    }

    /// Potential energy of gravity, M g (r_cm · ẑ) in space, from the passive A.
    pub fn potential_energy(&self, orientation: DMat3) -> f64 {
        let p = &self.torques;
        p.mass * p.gravity * (orientation.transpose() * p.center_of_mass).z
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::TorqueFree;
    use crate::rotation::EulerAngles;

    fn max_diff(a: DMat3, b: DMat3) -> f64 {
        (a - b)
            .to_cols_array()
            .iter()
            .fold(0.0f64, |m, x| m.max(x.abs()))
    }

    /// The exact torque-free motion, against the integrator with the exact path switched off.
    fn against_torque_free(moments: DVec3, omega0: DVec3, duration: f64) -> (f64, f64) {
        let initial = EulerAngles::new(0.3, 0.8, -0.4).matrix();
        let exact = TorqueFree::new(moments, initial, omega0);
        let body = RigidBody::new(
            moments,
            Torques::default(),
            initial,
            omega0,
            &[],
            duration,
            10_000_000,
        )
        .unwrap();
        let (mut da, mut dw) = (0.0f64, 0.0f64);
        for k in 0..=200 {
            let t = duration * k as f64 / 200.0;
            let (w1, a1) = exact.omega_orientation(t);
            let (w2, a2) = body.omega_orientation(t);
            da = da.max(max_diff(a1, a2));
            dw = dw.max((w1 - w2).length() / omega0.length());
        }
        (da, dw)
    }

    #[test]
    fn agrees_with_the_exact_torque_free_motion() {
        let moments = DVec3::new(1.0, 2.0, 3.0);
        let (da, dw) = against_torque_free(moments, DVec3::new(0.5, 0.2, 2.0), 20.0);
        eprintln!("torque-free: A {da:e}, ω {dw:e}");
        assert!(da < 1e-10 && dw < 1e-10, "A off by {da:e}, ω by {dw:e}");
        // Near the separatrix (ω close to the intermediate axis): the flips.
        let (da, dw) = against_torque_free(moments, DVec3::new(1e-3, 3.0, 1e-3), 12.0);
        eprintln!("near the separatrix: A {da:e}, ω {dw:e}");
        assert!(da < 1e-10 && dw < 1e-10, "A off by {da:e}, ω by {dw:e}");
    }

    #[test]
    fn agrees_with_the_heavy_top() {
        use crate::dynamics::{HeavyTop, TopParameters};
        let params = TopParameters {
            moments: DVec3::new(1.2, 1.2, 0.6),
            mass: 1.0,
            gravity: 9.81,
            com_distance: 0.5,
        };
        let initial = EulerAngles::new(0.0, 0.5, 0.0).matrix();
        let omega0 = DVec3::new(0.0, 0.0, 25.0);
        let top = HeavyTop::new(params, initial, omega0, 3.0).unwrap();
        let torques = Torques {
            gravity: 9.81,
            mass: 1.0,
            center_of_mass: DVec3::Z * 0.5,
            ..Torques::default()
        };
        let body = RigidBody::new(
            params.moments,
            torques,
            initial,
            omega0,
            &[],
            3.0,
            10_000_000,
        )
        .unwrap();
        let (mut da, mut dw) = (0.0f64, 0.0f64);
        for k in 0..=60 {
            let t = 3.0 * k as f64 / 60.0;
            let (w1, a1) = top.omega_orientation(t);
            let (w2, a2) = body.omega_orientation(t);
            da = da.max(max_diff(a1, a2));
            dw = dw.max((w1 - w2).length() / 25.0);
        }
        eprintln!("heavy top: A {da:e}, ω {dw:e}");
        assert!(da < 1e-10 && dw < 1e-10, "A off by {da:e}, ω by {dw:e}");
    }

    #[test]
    fn the_state_at_a_time_does_not_depend_on_the_way_there() {
        let torques = Torques {
            body: DVec3::new(0.0, 0.0, 0.5),
            damping: 0.01,
            ..Torques::default()
        };
        let body = RigidBody::new(
            DVec3::new(1.0, 2.0, 3.0),
            torques,
            DMat3::IDENTITY,
            DVec3::new(0.1, 1.0, 0.2),
            &[],
            5.0,
            1_000_000,
        )
        .unwrap();
        let a = body.omega_orientation(3.3);
        for t in [0.1, 2.0, 3.0] {
            body.omega_orientation(t);
        }
        assert_eq!(a, body.omega_orientation(3.3));
    }

    #[test]
    fn a_constant_torque_spins_up_and_an_impulse_kicks() {
        // About a principal axis, from rest: ω_z = N t / I, the angle N t² / 2I.
        let torques = Torques {
            body: DVec3::Z * 0.6,
            ..Torques::default()
        };
        let moments = DVec3::new(2.0, 2.5, 3.0);
        let kick = Impulse {
            at: 2.0,
            angular_impulse: DVec3::Z * 1.5,
            in_space: true,
        };
        let body = RigidBody::new(
            moments,
            torques,
            DMat3::IDENTITY,
            DVec3::ZERO,
            &[kick],
            4.0,
            1_000_000,
        )
        .unwrap();
        let (w, a) = body.omega_orientation(1.5);
        assert!((w.z - 0.6 * 1.5 / 3.0).abs() < 1e-13, "{w}");
        let angle = 0.6 * 1.5 * 1.5 / 6.0;
        let want = EulerAngles::new(angle, 0.0, 0.0).matrix();
        assert!(max_diff(a, want) < 1e-12);
        // After the kick, ω_z is 0.5 rad/s higher for ever after.
        let (w, _) = body.omega_orientation(3.0);
        assert!((w.z - (0.6 * 3.0 + 1.5) / 3.0).abs() < 1e-12, "{w}");
        let (w, _) = body.omega_orientation(2.0);
        assert!((w.z - (0.6 * 2.0 + 1.5) / 3.0).abs() < 1e-12, "{w}");
    }

    #[test]
    fn damping_decays_a_principal_spin_exponentially() {
        let torques = Torques {
            damping: 0.3,
            ..Torques::default()
        };
        let moments = DVec3::new(2.0, 2.5, 3.0);
        let body = RigidBody::new(
            moments,
            torques,
            DMat3::IDENTITY,
            DVec3::X * 2.0,
            &[],
            10.0,
            1_000_000,
        )
        .unwrap();
        let (w, _) = body.omega_orientation(7.0);
        let want = 2.0 * (-0.3 * 7.0 / 2.0f64).exp();
        assert!((w.x - want).abs() < 1e-12 * want, "{w} vs {want}");
    }

    #[test]
    fn the_step_limit_is_an_error() {
        let r = RigidBody::new(
            DVec3::new(1.0, 2.0, 3.0),
            Torques {
                body: DVec3::X,
                ..Torques::default()
            },
            DMat3::IDENTITY,
            DVec3::new(0.0, 0.0, 50.0),
            &[],
            100.0,
            100,
        );
        assert!(matches!(r, Err(RigidBodyError::TooManySteps { .. })));
    }
}
