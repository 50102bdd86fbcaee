//! A recorded motion: orientations sampled at times (a flight log, an attitude file, another
//! simulator's output), interpolated on SO(3) between the samples.
//!
//! Each sample is kept as the unit quaternion of R, which takes body components to space
//! components (`x_space = R·x_body`; the chapter's passive A is Rᵀ). Between two samples the
//! orientation is their SLERP (each quaternion is put in the hemisphere of the one before, so
//! q and −q make no flip), Shoemake's squad through the neighbours, or the earlier sample held.
//! ω in body axes is measured (interpolated linearly) or derived: over each interval the SLERP
//! turns at the constant body rate Log(R_kᵀR_{k+1})/Δt, and ω at a sample is the mean of the
//! two intervals' rates, linear in between (so that it does not jump at every sample).

use glam::{DMat3, DQuat, DVec3};

use crate::text::short_number;

/// How the orientation is found between two samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Interpolation {
    /// The shortest rotation from one sample to the next, at constant rate.
    #[default]
    Slerp,
    /// Shoemake's spherical quadrangle through the neighbours: ω continuous at the samples.
    Squad,
    /// Each sample held until the next (steps, as the log has them).
    Hold,
}

/// Orientation samples and how to draw between them. Times are the motion's (seconds from its
/// first sample, on the animation's clock); ω is per second of the recording.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    times: Vec<f64>,
    rotations: Vec<DQuat>,
    /// ω in body axes at each sample, rad per second of data.
    omega: Vec<DVec3>,
    /// Squad's inner control points, one per sample (empty unless squad).
    controls: Vec<DQuat>,
    /// Intervals that are gaps held across rather than interpolated (index of their start).
    held: Vec<bool>,
    interpolation: Interpolation,
    /// Seconds of data per second of the motion.
    speed: f64,
}

/// Why samples do not make a recording: the sample's index (from 0) and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleError {
    /// The sample at fault.
    pub index: usize,
    /// What is wrong with it.
    pub message: String,
}

impl Recording {
    /// A recording of `rotations` (R, body to space; unit quaternions) at data `times`
    /// (seconds, increasing), with measured body rates if given, drawn at `speed` seconds of
    /// data per second. Intervals longer than `max_gap` are errors, or held where `hold_gaps`.
    pub fn new(
        times: &[f64],
        rotations: &[DQuat],
        measured_omega: Option<&[DVec3]>,
        interpolation: Interpolation,
        speed: f64,
        max_gap: f64,
        hold_gaps: bool,
    ) -> Result<Recording, SampleError> {
        let n = times.len();
        assert_eq!(n, rotations.len(), "a time for each rotation");
        if n < 2 {
            return Err(SampleError {
                index: n.saturating_sub(1),
                message: format!("a recorded motion needs at least two samples, got {n}"),
            });
        }
        let mut held = vec![false; n - 1];
        for k in 1..n {
            let step = times[k] - times[k - 1];
            if step <= 0.0 {
                return Err(SampleError {
                    index: k,
                    message: format!(
                        "time does not increase: {} after {}",
                        short_number(times[k]),
                        short_number(times[k - 1])
                    ),
                });
            }
            if step > max_gap {
                if !hold_gaps {
                    return Err(SampleError {
                        index: k,
                        message: format!(
                            "a gap of {} s after time {} is longer than `max_gap` = {} s; raise it, or hold the last sample across gaps with gaps = \"hold\"",
                            short_number(step),
                            short_number(times[k - 1]),
                            short_number(max_gap)
                        ),
                    });
                }
                held[k - 1] = true;
            }
        }
        // Each quaternion in the hemisphere of the one before: the shortest way round.
        let mut aligned = Vec::with_capacity(n);
        for (k, q) in rotations.iter().enumerate() {
            let q = q.normalize();
            let q = match aligned.last() {
                Some(&before) if q.dot(before) < 0.0 => -q,
                _ => q,
            };
            debug_assert!(k == aligned.len());
            aligned.push(q);
        }
        let t0 = times[0];
        let motion_times: Vec<f64> = times.iter().map(|t| (t - t0) / speed).collect();
        let omega = match measured_omega {
            Some(w) => w.to_vec(),
            None => derived_omega(times, &aligned, &held),
        };
        let controls = match interpolation {
            Interpolation::Squad => squad_controls(&aligned),
            _ => Vec::new(),
        };
        Ok(Recording {
            times: motion_times,
            rotations: aligned,
            omega,
            controls,
            held,
            interpolation,
            speed,
        })
    }

    /// Seconds from the first sample to the last, on the motion's clock.
    pub fn duration(&self) -> f64 {
        *self.times.last().expect("two samples or more")
    }

    /// How many samples.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether there are no samples (never: a recording has two or more).
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The samples' times on the motion's clock.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The interval holding t, and how far into it (0 to 1).
    fn locate(&self, t: f64) -> (usize, f64) {
        let last = self.times.len() - 1;
        if t.is_nan() || t <= self.times[0] {
            return (0, 0.0);
        }
        if t >= self.times[last] {
            return (last - 1, 1.0);
        }
        // The first sample after t, so t lies in [times[k], times[k + 1]).
        let next = self.times.partition_point(|&s| s <= t);
        let k = next - 1;
        let h = (t - self.times[k]) / (self.times[k + 1] - self.times[k]);
        (k, h.clamp(0.0, 1.0))
    }

    /// R (body to space) at t.
    fn rotation(&self, k: usize, h: f64) -> DQuat {
        let (a, b) = (self.rotations[k], self.rotations[k + 1]);
        if h == 0.0 {
            return a;
        }
        if h == 1.0 {
            return b;
        }
        if self.held[k] {
            return a;
        }
        match self.interpolation {
            Interpolation::Hold => a,
            Interpolation::Slerp => slerp(a, b, h),
            Interpolation::Squad => {
                let (sa, sb) = (self.controls[k], self.controls[k + 1]);
                slerp(slerp(a, b, h), slerp(sa, sb, h), 2.0 * h * (1.0 - h))
            }
        }
    }

    /// The passive A (`x_body = A·x_space`) at t.
    pub fn orientation(&self, t: f64) -> DMat3 {
        let (k, h) = self.locate(t);
        DMat3::from_quat(self.rotation(k, h)).transpose()
    }

    /// ω in body axes (rad per second of data) and the passive A at t.
    pub fn omega_orientation(&self, t: f64) -> (DVec3, DMat3) {
        let (k, h) = self.locate(t);
        let omega = if self.held[k] {
            DVec3::ZERO
        } else {
            self.omega[k].lerp(self.omega[k + 1], h)
        };
        (omega, DMat3::from_quat(self.rotation(k, h)).transpose())
    }

    /// Seconds of data per second of the motion.
    pub fn speed(&self) -> f64 {
        self.speed
    }
}

/// The rotation vector of a unit quaternion with w ≥ 0: axis × angle, exact near zero.
fn log(q: DQuat) -> DVec3 {
    let q = if q.w < 0.0 { -q } else { q };
    let v = DVec3::new(q.x, q.y, q.z);
    let s = v.length();
    if s < 1e-300 {
        return 2.0 * v;
    }
    // atan2 keeps the half angle accurate at both ends (acos loses it near zero).
    v * (2.0 * s.atan2(q.w) / s)
}

/// The unit quaternion of a rotation vector.
fn exp(v: DVec3) -> DQuat {
    let angle = v.length();
    let half = 0.5 * angle;
    // sin(half)/angle, by its series where the angle is tiny.
    let k = if angle < 1e-8 {
        0.5 - angle * angle / 48.0
    } else {
        half.sin() / angle
    };
    DQuat::from_xyzw(v.x * k, v.y * k, v.z * k, half.cos())
}

/// The SLERP of a to b at h: a · Exp(h · Log(a⁻¹b)), the short way round.
fn slerp(a: DQuat, b: DQuat, h: f64) -> DQuat {
    let d = a.conjugate() * b;
    (a * exp(log(d) * h)).normalize()
}

/// Shoemake's inner points: s_k = q_k · Exp(−(Log(q_k⁻¹q_{k+1}) + Log(q_k⁻¹q_{k−1}))/4), the
/// ends their own samples.
fn squad_controls(q: &[DQuat]) -> Vec<DQuat> {
    let n = q.len();
    (0..n)
        .map(|k| {
            if k == 0 || k == n - 1 {
                return q[k];
            }
            let inv = q[k].conjugate();
            let v = log(inv * q[k + 1]) + log(inv * q[k - 1]);
            (q[k] * exp(v * -0.25)).normalize()
        })
        .collect()
}

/// ω at each sample from the intervals' constant body rates: the mean of the two beside it
/// (the one interval at either end), a held gap counting as none.
fn derived_omega(times: &[f64], q: &[DQuat], held: &[bool]) -> Vec<DVec3> {
    let rates: Vec<Option<DVec3>> = (0..q.len() - 1)
        .map(|k| (!held[k]).then(|| log(q[k].conjugate() * q[k + 1]) / (times[k + 1] - times[k])))
        .collect();
    (0..q.len())
        .map(|k| {
            let before = k.checked_sub(1).and_then(|i| rates[i]);
            let after = rates.get(k).copied().flatten();
            match (before, after) {
                (Some(a), Some(b)) => 0.5 * (a + b),
                (Some(a), None) | (None, Some(a)) => a,
                (None, None) => DVec3::ZERO,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The largest entry of a − b.
    fn off(a: DMat3, b: DMat3) -> f64 {
        (a - b)
            .to_cols_array()
            .iter()
            .fold(0.0, |most, v| most.max(v.abs()))
    }

    fn spin(rate: DVec3, times: &[f64]) -> Vec<DQuat> {
        times.iter().map(|&t| exp(rate * t)).collect()
    }

    /// At each sample the orientation is the sample's; between two, their SLERP: for a spin at
    /// a constant body rate the SLERP is the spin itself, and ω is the rate.
    #[test]
    fn samples_are_exact_and_a_constant_spin_is_slerped_exactly() {
        let rate = DVec3::new(0.3, -1.2, 2.0);
        let times: Vec<f64> = (0..11).map(|k| 0.1 * k as f64).collect();
        let q = spin(rate, &times);
        let rec = Recording::new(&times, &q, None, Interpolation::Slerp, 1.0, 1.0, false).unwrap();
        for (t, q) in times.iter().zip(&q) {
            let a = DMat3::from_quat(*q).transpose();
            assert!(off(rec.orientation(*t), a) < 1e-14);
        }
        for t in [0.05, 0.333, 0.999] {
            let (w, a) = rec.omega_orientation(t);
            let exact = DMat3::from_quat(exp(rate * t)).transpose();
            assert!(off(a, exact) < 1e-13, "t = {t}");
            assert!((w - rate).length() < 1e-12, "{w} at {t}");
        }
        // −q is the same rotation: no flip between samples of either sign.
        let flipped: Vec<DQuat> = q
            .iter()
            .enumerate()
            .map(|(k, q)| if k % 2 == 1 { -*q } else { *q })
            .collect();
        let again = Recording::new(
            &times,
            &flipped,
            None,
            Interpolation::Slerp,
            1.0,
            1.0,
            false,
        )
        .unwrap();
        assert!(off(again.orientation(0.15), rec.orientation(0.15)) < 1e-14);
    }

    /// `speed` maps the motion's t to data time start + t·speed; ω stays per data second.
    #[test]
    fn speed_runs_the_data_faster_and_keeps_omega_in_data_seconds() {
        let rate = DVec3::new(0.0, 0.0, 1.0);
        let times: Vec<f64> = (0..21).map(|k| 5.0 + k as f64).collect();
        let q: Vec<DQuat> = times.iter().map(|&t| exp(rate * (t - 5.0))).collect();
        let rec = Recording::new(&times, &q, None, Interpolation::Slerp, 10.0, 1.0, false).unwrap();
        assert_eq!(rec.duration(), 2.0);
        let (w, a) = rec.omega_orientation(0.55);
        let exact = DMat3::from_quat(exp(rate * 5.5)).transpose();
        assert!(off(a, exact) < 1e-13);
        assert!((w - rate).length() < 1e-12);
    }

    /// Hold keeps the earlier sample; squad passes through every sample; bad times and gaps
    /// are errors at their sample.
    #[test]
    fn hold_squad_and_bad_times() {
        let times = [0.0, 1.0, 2.0, 3.0];
        let q = spin(DVec3::new(0.0, 0.0, 0.5), &times);
        let hold = Recording::new(&times, &q, None, Interpolation::Hold, 1.0, 1.0, false).unwrap();
        assert_eq!(hold.orientation(1.7), hold.orientation(1.0));
        let squad =
            Recording::new(&times, &q, None, Interpolation::Squad, 1.0, 1.0, false).unwrap();
        for t in times {
            let a = DMat3::from_quat(exp(DVec3::new(0.0, 0.0, 0.5) * t)).transpose();
            assert!(off(squad.orientation(t), a) < 1e-14);
        }
        // Uniform spin: squad is the spin too.
        let a = DMat3::from_quat(exp(DVec3::new(0.0, 0.0, 0.5) * 1.5)).transpose();
        assert!(off(squad.orientation(1.5), a) < 1e-12);
        let e = Recording::new(
            &[0.0, 1.0, 1.0],
            &q[..3],
            None,
            Interpolation::Slerp,
            1.0,
            1.0,
            false,
        )
        .unwrap_err();
        assert_eq!(e.index, 2);
        assert!(e.message.contains("does not increase"), "{}", e.message);
        let gap = [0.0, 1.0, 4.0, 5.0];
        let e = Recording::new(&gap, &q, None, Interpolation::Slerp, 1.0, 1.0, false).unwrap_err();
        assert_eq!(e.index, 2);
        assert!(e.message.contains("gaps = \"hold\""), "{}", e.message);
        let held = Recording::new(&gap, &q, None, Interpolation::Slerp, 1.0, 1.0, true).unwrap();
        assert_eq!(held.orientation(3.0), held.orientation(1.0));
        assert_eq!(held.omega_orientation(3.0).0, DVec3::ZERO);
    }
}
