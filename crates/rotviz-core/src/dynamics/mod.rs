//! Rigid-body dynamics (f64): inertia, the exact torque-free solution, the heavy top, and
//! prescribed Euler-angle motions, behind one [`Motion`] that yields the [`State`] at any time.

pub mod elliptic;
pub mod heavy_top;
pub mod inertia;
pub mod mass;
pub mod prescribed;
mod quadrature;
pub mod recorded;
pub mod rigid_body;
pub mod torque_free;

use glam::{DMat3, DVec3};

pub use heavy_top::{BlowUp, HeavyTop, TopParameters};
pub use inertia::{
    InertiaError, box_moments, check_moments, kinetic_energy, parallel_axis, principal_axes,
    symmetry_axis,
};
pub use mass::{BodyFrame, MassProperties, Primitive};
pub use prescribed::{
    ConstantRates, Easing, EulerSweep, EulerTheorem, RotationStep, RotationSteps,
};
pub use recorded::{Interpolation, Recording, SampleError};
pub use rigid_body::{Impulse, RigidBody, RigidBodyError, Torques};
pub use torque_free::TorqueFree;

use crate::rotation::{Convention, EulerAngles, body_omega};

/// The body's state at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Time, seconds from the start of the motion.
    pub t: f64,
    /// Euler angles (z-x-z): the prescribed ones where the motion has them, else the canonical
    /// angles of `orientation` (θ ∈ [0, π], φ and ψ in (−π, π]).
    pub euler: EulerAngles,
    /// The passive A (`x_body = A · x_space`).
    pub orientation: DMat3,
    /// ω in body axes.
    pub omega: DVec3,
    /// L in space axes.
    pub angular_momentum: DVec3,
    /// Kinetic plus potential energy.
    pub energy: f64,
}

/// A motion of the body, defined at every time.
#[derive(Debug, Clone)]
pub enum Motion {
    /// Euler's equations without torque, in closed form.
    TorqueFree(Box<TorqueFree>),
    /// The heavy symmetric top, integrated.
    HeavyTop(HeavyTop),
    /// Euler's equations with torques, integrated.
    RigidBody(Box<RigidBody>),
    /// φ, θ, ψ swept in turn to a target.
    EulerSweep {
        /// The sweep.
        sweep: EulerSweep,
        /// Principal moments (for ω, L and energy along the prescribed motion).
        moments: DVec3,
    },
    /// Constant Euler-angle rates.
    EulerRates {
        /// The rates and the angles they start from.
        rates: ConstantRates,
        /// Principal moments (for ω, L and energy along the prescribed motion).
        moments: DVec3,
    },
    /// The sweep, then Euler's single rotation to the same orientation.
    EulerTheorem {
        /// The sweep and its single rotation.
        theorem: EulerTheorem,
        /// Principal moments (for ω, L and energy along the prescribed motion).
        moments: DVec3,
    },
    /// Finite rotations in turn.
    Rotations {
        /// The rotations.
        steps: RotationSteps,
        /// Principal moments (for ω, L and energy along the prescribed motion).
        moments: DVec3,
    },
    /// Orientations recorded at times, interpolated between them.
    Recorded {
        /// The samples.
        recording: std::sync::Arc<Recording>,
        /// Principal moments (for L and energy along the recorded motion).
        moments: DVec3,
    },
}

impl Motion {
    /// Principal moments used for L and T (about the fixed point for the heavy top).
    pub fn moments(&self) -> DVec3 {
        match self {
            Motion::TorqueFree(m) => m.moments(),
            Motion::HeavyTop(top) => top.parameters().moments,
            Motion::RigidBody(body) => body.moments(),
            Motion::EulerSweep { moments, .. }
            | Motion::EulerRates { moments, .. }
            | Motion::EulerTheorem { moments, .. }
            | Motion::Rotations { moments, .. }
            | Motion::Recorded { moments, .. } => *moments,
        }
    }

    /// The period of the motion's ω where one exists (torque-free motion).
    pub fn period(&self) -> Option<f64> {
        match self {
            Motion::TorqueFree(m) => m.omega_period(),
            _ => None,
        }
    }

    /// The passive A at time t alone, without the derived quantities of [`Motion::state`]
    /// (for trails, which sample many times per frame).
    pub fn orientation(&self, t: f64) -> DMat3 {
        match self {
            Motion::TorqueFree(m) => m.orientation(t),
            Motion::HeavyTop(top) => top.omega_orientation(t).1,
            Motion::RigidBody(body) => body.omega_orientation(t).1,
            Motion::EulerSweep { sweep, .. } => sweep.angles_rates(t).0.matrix(),
            Motion::EulerRates { rates, .. } => rates.angles(t).matrix(),
            Motion::EulerTheorem { theorem, .. } => theorem.state(t).1,
            Motion::Rotations { steps, .. } => steps.state(t).0,
            Motion::Recorded { recording, .. } => recording.orientation(t),
        }
    }

    /// The Euler angles (z-x-z) the motion is given by at t, where it is given by them (the
    /// sweep, constant rates, the sweep of Euler's theorem): these run on continuously through
    /// gimbal lock, where angles read back from the attitude need not.
    pub fn prescribed_euler(&self, t: f64) -> Option<EulerAngles> {
        match self {
            Motion::EulerSweep { sweep, .. } => Some(sweep.angles_rates(t).0),
            Motion::EulerRates { rates, .. } => Some(rates.angles(t)),
            Motion::EulerTheorem { theorem, .. } => theorem.state(t).0,
            _ => None,
        }
    }

    /// ω in body axes and the passive A at t, without the rest of [`Motion::state`] (the Euler
    /// angles, L, the energy): for curves that sample many instants per frame.
    pub fn omega_orientation(&self, t: f64) -> (DVec3, DMat3) {
        match self {
            Motion::TorqueFree(m) => m.omega_orientation(t),
            Motion::HeavyTop(top) => top.omega_orientation(t),
            Motion::RigidBody(body) => body.omega_orientation(t),
            Motion::Recorded { recording, .. } => recording.omega_orientation(t),
            _ => {
                let s = self.state(t);
                (s.omega, s.orientation)
            }
        }
    }

    /// The state at time `t`, without the states before it.
    pub fn state(&self, t: f64) -> State {
        let moments = self.moments();
        let (euler, orientation, omega, potential) = match self {
            Motion::TorqueFree(m) => {
                let (omega, a) = m.omega_orientation(t);
                (None, a, omega, 0.0)
            }
            Motion::HeavyTop(top) => {
                let (omega, a) = top.omega_orientation(t);
                (None, a, omega, top.potential_energy(a))
            }
            Motion::RigidBody(body) => {
                let (omega, a) = body.omega_orientation(t);
                (None, a, omega, body.potential_energy(a))
            }
            Motion::EulerSweep { sweep, .. } => {
                let (angles, rates) = sweep.angles_rates(t);
                (
                    Some(angles),
                    angles.matrix(),
                    body_omega(angles, rates),
                    0.0,
                )
            }
            Motion::EulerTheorem { theorem, .. } => {
                let (angles, a, omega) = theorem.state(t);
                (angles, a, omega, 0.0)
            }
            Motion::Rotations { steps, .. } => {
                let (a, omega) = steps.state(t);
                (None, a, omega, 0.0)
            }
            Motion::Recorded { recording, .. } => {
                let (omega, a) = recording.omega_orientation(t);
                (None, a, omega, 0.0)
            }
            Motion::EulerRates { rates, .. } => {
                let angles = rates.angles(t);
                (
                    Some(angles),
                    angles.matrix(),
                    body_omega(angles, rates.rates),
                    0.0,
                )
            }
        };
        let euler = euler.unwrap_or_else(|| Convention::TEXTBOOK.decompose(orientation).angles);
        State {
            t,
            euler,
            orientation,
            omega,
            angular_momentum: orientation.transpose() * (moments * omega),
            energy: kinetic_energy(moments, omega) + potential,
        }
    }
}
