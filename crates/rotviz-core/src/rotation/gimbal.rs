//! A gimbal: a convention's three rotations made of metal. Ring 1 (the outermost) turns about
//! an axle fixed in space, ring 2 turns in ring 1, ring 3 in ring 2, and the body sits in
//! ring 3, so ring 1 is R₁(α₁), ring 2 R₁R₂ and ring 3 R₁R₂R₃: the body's own attitude.
//!
//! Every convention is read as such a chain of active rotations about turned axes (the body's
//! model matrix is Aᵀ): an intrinsic passive sequence i-j-k turns the rings by φ, θ, ψ about
//! i, j, k; an extrinsic passive one by ψ, θ, φ about k, j, i (its last angle turns the outer
//! ring); an active sense turns them the other way (−ψ, −θ, −φ about k, j, i for intrinsic,
//! −φ, −θ, −ψ about i, j, k for extrinsic). Gimbal lock is where the middle ring's angle puts
//! ring 3's axle along ring 1's: θ = 0 or π for proper sequences, ±90° for Tait–Bryan ones.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use glam::{DMat3, DVec3};

use super::{Axis, Composition, Convention, EulerAngles, Sense, elementary};

/// The rings of a convention's gimbal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gimbal {
    convention: Convention,
    /// The rings' axles, outer first, each in the axes of the ring outside it.
    axes: [Axis; 3],
    /// Whether ring 1 carries the convention's first angle (else its third).
    first_outside: bool,
    /// +1, or −1 for an active sense.
    sign: f64,
}

impl Gimbal {
    /// The gimbal of `convention`.
    pub fn new(convention: Convention) -> Gimbal {
        let [i, j, k] = convention.axes;
        let first_outside = matches!(
            (convention.composition, convention.sense),
            (Composition::Intrinsic, Sense::Passive) | (Composition::Extrinsic, Sense::Active)
        );
        Gimbal {
            convention,
            axes: if first_outside { [i, j, k] } else { [k, j, i] },
            first_outside,
            sign: match convention.sense {
                Sense::Passive => 1.0,
                Sense::Active => -1.0,
            },
        }
    }

    /// The convention the rings realise.
    pub fn convention(&self) -> Convention {
        self.convention
    }

    /// The rings' axles, outer first, each in the axes of the ring outside it (ring 1's in
    /// space).
    pub fn axes(&self) -> [Axis; 3] {
        self.axes
    }

    /// The index (0, 1, 2: φ, θ, ψ) of the convention's angle that turns each ring, outer
    /// first.
    pub fn angle_of_ring(&self) -> [usize; 3] {
        if self.first_outside {
            [0, 1, 2]
        } else {
            [2, 1, 0]
        }
    }

    /// The angle each ring turns by, outer first.
    pub fn ring_angles(&self, a: EulerAngles) -> [f64; 3] {
        let angles = a.to_array();
        self.angle_of_ring().map(|i| self.sign * angles[i])
    }

    /// Each ring's orientation in space, outer first (active: ring axes to space); the last is
    /// the body's, Aᵀ.
    pub fn rings(&self, a: EulerAngles) -> [DMat3; 3] {
        let [a1, a2, a3] = self.ring_angles(a);
        let [i, j, k] = self.axes.map(Axis::index);
        let r1 = elementary(i, a1);
        let r2 = r1 * elementary(j, a2);
        [r1, r2, r2 * elementary(k, a3)]
    }

    /// Each ring's axle in space, outer first: ring 1's is fixed, ring 2's turns with ring 1,
    /// ring 3's with ring 2.
    pub fn axles(&self, a: EulerAngles) -> [DVec3; 3] {
        let rings = self.rings(a);
        let [i, j, k] = self.axes.map(|x| DVec3::AXES[x.index()]);
        [i, rings[0] * j, rings[1] * k]
    }

    /// The rates of the convention's angles (φ̇, θ̇, ψ̇) that turn the body at `omega_space`
    /// (ω in space axes): ω = α̇₁ a₁ + α̇₂ a₂ + α̇₃ a₃ over the axles, solved. `None` at gimbal
    /// lock, where the three axles lie in a plane and the split is indeterminate.
    pub fn rates(&self, a: EulerAngles, omega_space: DVec3) -> Option<EulerAngles> {
        let [a1, a2, a3] = self.axles(a);
        let m = DMat3::from_cols(a1, a2, a3);
        let det = m.determinant();
        if det.abs() <= 1e-12 {
            return None;
        }
        // Cramer's rule, column by column.
        let solve = |c: usize| {
            let mut cols = [a1, a2, a3];
            cols[c] = omega_space;
            DMat3::from_cols(cols[0], cols[1], cols[2]).determinant() / det
        };
        let ring_rates = [solve(0), solve(1), solve(2)];
        let mut out = [0.0; 3];
        for (ring, &i) in self.angle_of_ring().iter().enumerate() {
            out[i] = self.sign * ring_rates[ring];
        }
        Some(EulerAngles::new(out[0], out[1], out[2]))
    }

    /// How far (radians) the middle angle is from gimbal lock: |θ| from 0 or π for a proper
    /// sequence, from ±90° for a Tait–Bryan one. The axles of rings 1 and 3 are parallel at 0.
    pub fn from_lock(&self, a: EulerAngles) -> f64 {
        let theta = a.theta;
        if self.convention.is_proper() {
            // |sin θ| small: θ near a multiple of π.
            let r = theta.rem_euclid(PI);
            r.min(PI - r)
        } else {
            let r = (theta - FRAC_PI_2).rem_euclid(PI);
            r.min(PI - r)
        }
    }

    /// The other angles of the same rotation: (φ + π, −θ, ψ + π) for a proper sequence,
    /// (φ + π, π − θ, ψ + π) for a Tait–Bryan one.
    pub fn other_branch(&self, a: EulerAngles) -> EulerAngles {
        let theta = if self.convention.is_proper() {
            -a.theta
        } else {
            PI - a.theta
        };
        EulerAngles::new(a.phi + PI, theta, a.psi + PI)
    }

    /// Of the angles that give the same rotation as `a` (its two branches, each angle moved by
    /// whole turns), those nearest `near`: so angles read from attitudes one after another run
    /// on continuously through a full turn and through gimbal lock.
    pub fn nearest(&self, a: EulerAngles, near: EulerAngles) -> EulerAngles {
        let unwrap = |v: f64, to: f64| v + TAU * ((to - v) / TAU).round();
        let moved = |b: EulerAngles| {
            EulerAngles::new(
                unwrap(b.phi, near.phi),
                unwrap(b.theta, near.theta),
                unwrap(b.psi, near.psi),
            )
        };
        let distance = |b: EulerAngles| {
            (b.phi - near.phi).powi(2) + (b.theta - near.theta).powi(2) + (b.psi - near.psi).powi(2)
        };
        let (one, other) = (moved(a), moved(self.other_branch(a)));
        if distance(other) < distance(one) {
            other
        } else {
            one
        }
    }

    /// At gimbal lock only the sum (or the difference) of the outer and inner rings' angles is
    /// fixed by the attitude; this splits `a`'s so that both angles move from `near`'s by the
    /// same amount (the rule for the indeterminate split, documented in docs/scene-format.md).
    pub fn split_at_lock(&self, a: EulerAngles, near: EulerAngles) -> EulerAngles {
        // The ring angles of the first and third rotations turn about parallel axles: their
        // sum (same sense) or difference (opposite senses) is what the attitude fixes.
        let [a1, _, a3] = self.axles(a);
        let same_sense = a1.dot(a3) > 0.0;
        let (f, l) = (a.phi, a.psi);
        let (nf, nl) = (near.phi, near.psi);
        if same_sense {
            // f + l fixed: share the change from near's sum.
            let fixed = f + l;
            let change = fixed - (nf + nl);
            let change = change - TAU * (change / TAU).round();
            EulerAngles::new(nf + 0.5 * change, a.theta, nl + 0.5 * change)
        } else {
            let fixed = f - l;
            let change = fixed - (nf - nl);
            let change = change - TAU * (change / TAU).round();
            EulerAngles::new(nf + 0.5 * change, a.theta, nl - 0.5 * change)
        }
    }

    /// The angles' names as the gimbal's labels and the rates panel give them: φ, θ, ψ for a
    /// proper sequence; yaw, pitch, roll (first, second, third) for a Tait–Bryan one.
    pub fn angle_names(&self) -> [&'static str; 3] {
        if self.convention.is_proper() {
            ["φ", "θ", "ψ"]
        } else {
            ["yaw", "pitch", "roll"]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (no crate for a test's numbers).
    fn angles(seed: &mut u64) -> EulerAngles {
        let mut next = || {
            *seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((*seed >> 11) as f64 / (1u64 << 53) as f64) * TAU - PI
        };
        EulerAngles::new(next(), next(), next())
    }

    /// A middle angle at gimbal lock: θ = 0 (proper), pitch 90° (Tait–Bryan).
    fn locked_middle(convention: Convention) -> f64 {
        if convention.is_proper() {
            0.0
        } else {
            FRAC_PI_2
        }
    }

    fn close(a: DMat3, b: DMat3) -> f64 {
        (a - b)
            .to_cols_array()
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()))
    }

    #[test]
    fn the_rings_are_the_conventions_partial_products_and_the_last_is_the_body() {
        let mut seed = 7;
        for convention in Convention::all() {
            let gimbal = Gimbal::new(convention);
            for _ in 0..50 {
                let a = angles(&mut seed);
                let rings = gimbal.rings(a);
                // The body's model matrix is Aᵀ.
                assert!(
                    close(rings[2], convention.matrix(a).transpose()) < 1e-12,
                    "{convention:?}"
                );
                // Each ring is the one outside it turned about its own axle.
                let [i, j, k] = gimbal.axes().map(Axis::index);
                let [r1, r2, r3] = gimbal.ring_angles(a);
                assert!(close(rings[0], elementary(i, r1)) < 1e-12);
                assert!(close(rings[1], rings[0] * elementary(j, r2)) < 1e-12);
                assert!(close(rings[2], rings[1] * elementary(k, r3)) < 1e-12);
                // The other branch is the same rotation.
                let other = gimbal.other_branch(a);
                assert!(close(convention.matrix(other), convention.matrix(a)) < 1e-12);
            }
        }
    }

    #[test]
    fn at_lock_the_outer_and_inner_axles_are_parallel() {
        for convention in Convention::all() {
            let gimbal = Gimbal::new(convention);
            let middle = locked_middle(convention);
            let a = EulerAngles::new(0.4, middle, -1.1);
            let [a1, _, a3] = gimbal.axles(a);
            assert!(a1.cross(a3).length() < 1e-12, "{convention:?}");
            assert!(gimbal.from_lock(a) < 1e-12);
            assert!(gimbal.rates(a, DVec3::new(0.1, 0.2, 0.3)).is_none());
            // Away from it they are not.
            let b = EulerAngles::new(0.4, middle + 0.3, -1.1);
            assert!((gimbal.from_lock(b) - 0.3).abs() < 1e-12);
            let [b1, _, b3] = gimbal.axles(b);
            assert!(b1.cross(b3).length() > 0.29);
        }
    }

    #[test]
    fn rates_turn_the_body_at_omega() {
        let mut seed = 11;
        for convention in Convention::all() {
            let gimbal = Gimbal::new(convention);
            for _ in 0..20 {
                let a = angles(&mut seed);
                let rate = angles(&mut seed);
                let h = 1e-6;
                let at = |s: f64| {
                    convention.matrix(EulerAngles::new(
                        a.phi + s * rate.phi,
                        a.theta + s * rate.theta,
                        a.psi + s * rate.psi,
                    ))
                };
                // ω in space from the attitude's derivative: [ω]× = Ṁ Mᵀ with M = Aᵀ.
                let m_dot = (at(h).transpose() - at(-h).transpose()) * (0.5 / h);
                let w = m_dot * at(0.0);
                let omega = DVec3::new(w.y_axis.z, w.z_axis.x, w.x_axis.y);
                if gimbal.from_lock(a) < 0.05 {
                    continue;
                }
                let got = gimbal.rates(a, omega).unwrap();
                for (g, want) in got.to_array().iter().zip(rate.to_array()) {
                    assert!((g - want).abs() < 1e-6, "{convention:?}: {g} vs {want}");
                }
            }
        }
    }

    #[test]
    fn the_nearest_angles_run_on_through_a_turn_and_through_lock() {
        let gimbal = Gimbal::new(Convention::TEXTBOOK);
        // θ passing through 0 with φ and ψ turning: the canonical angles jump there.
        let mut last = EulerAngles::new(0.3, 0.5, 0.2);
        for k in 1..=200 {
            let s = k as f64 / 100.0;
            let want = EulerAngles::new(0.3 + 2.0 * s, 0.5 - 0.5 * s, 0.2 + 4.0 * s);
            let canonical = Convention::TEXTBOOK
                .decompose(Convention::TEXTBOOK.matrix(want))
                .angles;
            let got = gimbal.nearest(canonical, last);
            if gimbal.from_lock(want) > 1e-6 {
                for (g, w) in got.to_array().iter().zip(want.to_array()) {
                    assert!((g - w).abs() < 1e-9, "step {k}: {g} vs {w}");
                }
            }
            last = got;
        }
    }

    #[test]
    fn the_split_at_lock_keeps_the_attitude_and_shares_the_change() {
        for convention in Convention::all() {
            let gimbal = Gimbal::new(convention);
            let middle = locked_middle(convention);
            let near = EulerAngles::new(0.2, middle, 0.1);
            let a = EulerAngles::new(0.9, middle, -0.4);
            let split = gimbal.split_at_lock(a, near);
            assert!(
                close(convention.matrix(split), convention.matrix(a)) < 1e-12,
                "{convention:?}"
            );
            let (dp, ds) = (split.phi - near.phi, split.psi - near.psi);
            assert!((dp.abs() - ds.abs()).abs() < 1e-12);
        }
    }
}
