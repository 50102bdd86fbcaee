//! The gimbal's angles over a run: the motion's own where it is given by the gimbal's
//! convention's angles, else read from its attitude and carried on continuously (through full
//! turns and through gimbal lock) along a track sampled once for the run. The track, not the
//! frames before, is what each frame's angles are carried from, so any frame is computed alone.

use glam::DMat3;

use crate::dynamics::Motion;
use crate::rotation::{Convention, EulerAngles, Gimbal};

/// Samples a second the track starts from (as the panels do), and how finely an interval is
/// cut where the angles move fast between two samples (near gimbal lock).
const SAMPLES_PER_SECOND: f64 = 60.0;
const LARGEST_STEP: f64 = 0.35;
const DEEPEST_CUT: u32 = 14;

/// A run's gimbal angles, ready at any instant.
#[derive(Debug, Clone)]
pub(crate) struct GimbalAngles {
    gimbal: Gimbal,
    times: Vec<f64>,
    track: Vec<EulerAngles>,
}

impl GimbalAngles {
    /// The track of `motion` over [0, duration] for `gimbal`.
    pub(crate) fn new(gimbal: Gimbal, motion: &Motion, duration: f64) -> Self {
        let mut angles = GimbalAngles {
            gimbal,
            times: Vec::new(),
            track: Vec::new(),
        };
        let count = ((duration * SAMPLES_PER_SECOND).ceil() as usize).clamp(1, 4000);
        let at = |k: usize| duration * k as f64 / count as f64;
        let first = angles.read(motion, 0.0, None);
        angles.times.push(0.0);
        angles.track.push(first);
        for k in 1..=count {
            angles.follow(motion, at(k - 1), at(k), 0);
        }
        angles
    }

    /// Appends the samples from `from` (the last) to `to`, cutting the interval in two while
    /// an angle moves more than [`LARGEST_STEP`] across it.
    fn follow(&mut self, motion: &Motion, from: f64, to: f64, depth: u32) {
        let last = *self.track.last().expect("the track starts with t = 0");
        let next = self.read(motion, to, Some(last));
        let step = (next.phi - last.phi)
            .abs()
            .max((next.theta - last.theta).abs())
            .max((next.psi - last.psi).abs());
        if step > LARGEST_STEP && depth < DEEPEST_CUT {
            let middle = 0.5 * (from + to);
            self.follow(motion, from, middle, depth + 1);
            self.follow(motion, middle, to, depth + 1);
            return;
        }
        self.times.push(to);
        self.track.push(next);
    }

    /// The angles at t, carried from `near` (the track's value there) where they are read
    /// from the attitude.
    fn read(&self, motion: &Motion, t: f64, near: Option<EulerAngles>) -> EulerAngles {
        self.angles_of(motion, t, motion.orientation(t), near)
    }

    /// The motion's own angles where it has them in the gimbal's convention, else those of
    /// the attitude `a` it has at t, carried from `near`.
    fn angles_of(
        &self,
        motion: &Motion,
        t: f64,
        a: DMat3,
        near: Option<EulerAngles>,
    ) -> EulerAngles {
        if self.gimbal.convention() == Convention::TEXTBOOK
            && let Some(angles) = motion.prescribed_euler(t)
        {
            return angles;
        }
        let decomposition = self.gimbal.convention().decompose(a);
        let Some(near) = near else {
            return decomposition.angles;
        };
        let angles = self.gimbal.nearest(decomposition.angles, near);
        if decomposition.gimbal_lock {
            self.gimbal.split_at_lock(angles, near)
        } else {
            angles
        }
    }

    /// The track at t, between its samples linearly.
    fn near(&self, t: f64) -> EulerAngles {
        let i = self.times.partition_point(|&s| s <= t);
        if i == 0 {
            return self.track[0];
        }
        if i == self.times.len() {
            return self.track[i - 1];
        }
        let (a, b) = (self.track[i - 1], self.track[i]);
        let f = (t - self.times[i - 1]) / (self.times[i] - self.times[i - 1]);
        let mix = |x: f64, y: f64| x + (y - x) * f;
        EulerAngles::new(mix(a.phi, b.phi), mix(a.theta, b.theta), mix(a.psi, b.psi))
    }

    /// The gimbal.
    pub(crate) fn gimbal(&self) -> Gimbal {
        self.gimbal
    }

    /// The angles at t of the attitude `a` the motion has there.
    pub(crate) fn at(&self, motion: &Motion, t: f64, a: DMat3) -> EulerAngles {
        self.angles_of(motion, t, a, Some(self.near(t)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn angles_read_from_the_attitude_are_continuous_and_give_it_back() {
        // A cube turning steadily about a tilted axis: its z′ passes 2° from space z, where
        // the canonical φ and ψ swing by half a turn within a fraction of a second.
        let scene = crate::scene::preset("gimbal-lock").unwrap();
        let motion = scene.build_motion().unwrap();
        for convention in ["zxz", "zyx", "xyz-extrinsic", "yzy-active"] {
            let convention: Convention = convention.parse().unwrap();
            let track = GimbalAngles::new(Gimbal::new(convention), &motion, scene.duration);
            let mut last: Option<EulerAngles> = None;
            for k in 0..=2000 {
                let t = scene.duration * k as f64 / 2000.0;
                let a = motion.orientation(t);
                let angles = track.at(&motion, t, a);
                let back = convention.matrix(angles);
                let error = (back - a)
                    .to_cols_array()
                    .iter()
                    .fold(0.0f64, |m, v| m.max(v.abs()));
                assert!(error < 1e-12, "{convention:?} at {t}: {error}");
                if let Some(last) = last {
                    for (x, y) in angles.to_array().iter().zip(last.to_array()) {
                        assert!((x - y).abs() < 0.5, "{convention:?} jumps at {t}");
                    }
                }
                last = Some(angles);
            }
        }
    }
}
