//! Jacobi elliptic functions sn, cn, dn, the complete integral K and the incomplete integral F,
//! all for a parameter m = k² in [0, 1], by the arithmetic–geometric mean (A&S 16.4, 17.6)
//! and Carlson's symmetric R_F.
//!
//! Each also takes the complementary parameter m₁ = 1 − m directly (`*_complement`): near
//! m = 1 (a torque-free spin near the separatrix) m₁ carries the digits that 1 − m, formed from
//! a rounded m, would lose, and the AGM ladder starts from √m₁ anyway.

use std::f64::consts::{FRAC_PI_2, PI};

/// The AGM ladder for parameter m: `a_n`, `c_n` of A&S 17.6.
#[derive(Clone)]
struct Agm {
    a: [f64; 24],
    c: [f64; 24],
    len: usize,
}

/// The ladder for m = 1 − m1, from m1.
fn agm(m1: f64) -> Agm {
    let mut out = Agm {
        a: [0.0; 24],
        c: [0.0; 24],
        len: 1,
    };
    let (mut a, mut b) = (1.0_f64, m1.sqrt());
    out.a[0] = a;
    out.c[0] = (1.0 - m1).sqrt();
    while out.len < 24 {
        let c = 0.5 * (a - b);
        if c.abs() <= f64::EPSILON * a {
            break;
        }
        let next = 0.5 * (a + b);
        b = (a * b).sqrt();
        a = next;
        out.a[out.len] = a;
        out.c[out.len] = c;
        out.len += 1;
    }
    out
}

/// The complete elliptic integral of the first kind K(m) = π / (2·AGM(1, √(1−m))); infinite at m = 1.
pub fn complete_k(m: f64) -> f64 {
    complete_k_complement(1.0 - m)
}

/// K for the complementary parameter m1 = 1 − m: π / (2·AGM(1, √m1)); infinite at m1 = 0.
pub fn complete_k_complement(m1: f64) -> f64 {
    if m1 <= 0.0 {
        return f64::INFINITY;
    }
    let ladder = agm(m1);
    FRAC_PI_2 / ladder.a[ladder.len - 1]
}

/// (sn u, cn u, dn u) for parameter m ∈ [0, 1].
pub fn sn_cn_dn(u: f64, m: f64) -> (f64, f64, f64) {
    Jacobi::new(m).sn_cn_dn(u)
}

/// Jacobi elliptic functions for one parameter m ∈ [0, 1], with the AGM ladder computed once.
#[derive(Clone)]
pub struct Jacobi {
    m: f64,
    /// 1 − m, as given (not formed from m).
    m1: f64,
    /// Bulirsch's descending Landen ladder (the `sncndn` of Numerical Recipes): a_i and
    /// √(m₁-chain)_i for i < `steps`, and the last mean, by which u is scaled.
    landen_a: [f64; 24],
    landen_b: [f64; 24],
    steps: usize,
    mean: f64,
}

impl std::fmt::Debug for Jacobi {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Jacobi {{ m: {} }}", self.m)
    }
}

impl Jacobi {
    /// The functions of parameter `m` (0 ≤ m < 1), their AGM ladder computed once.
    pub fn new(m: f64) -> Self {
        Self::with_complement(1.0 - m.clamp(0.0, 1.0))
    }

    /// For the parameter m = 1 − m1, given by its complement.
    pub fn with_complement(m1: f64) -> Self {
        let m1 = m1.clamp(0.0, 1.0);
        let (mut landen_a, mut landen_b) = ([0.0; 24], [0.0; 24]);
        let (mut a, mut emc, mut mean, mut steps) = (1.0f64, m1, 1.0f64, 0usize);
        if m1 > 0.0 {
            while steps < 24 {
                landen_a[steps] = a;
                emc = emc.sqrt();
                landen_b[steps] = emc;
                steps += 1;
                mean = 0.5 * (a + emc);
                // Quadratic convergence: once a and √(m₁-chain) agree to √ε, the next mean is
                // exact.
                if (a - emc).abs() <= 1e-8 * a {
                    break;
                }
                emc *= a;
                a = mean;
            }
        }
        Self {
            m: 1.0 - m1,
            m1,
            landen_a,
            landen_b,
            steps,
            mean,
        }
    }

    /// The parameter m = k².
    pub fn m(&self) -> f64 {
        self.m
    }

    /// 1 − m.
    pub fn m1(&self) -> f64 {
        self.m1
    }

    /// (sn u, cn u, dn u).
    pub fn sn_cn_dn(&self, u: f64) -> (f64, f64, f64) {
        let (m, m1) = (self.m, self.m1);
        if m == 0.0 {
            let (s, c) = u.sin_cos();
            return (s, c, 1.0);
        }
        if m1 == 0.0 {
            let sech = 1.0 / u.cosh();
            return (u.tanh(), sech, sech);
        }
        // Reduce u by the period 4K of sn and cn (4K = 2π / the AGM's mean).
        let four_k = 2.0 * PI / self.mean;
        let u = u - four_k * (u / four_k).round();
        // Bulirsch: one sine and cosine of the scaled argument, then the ladder climbed back by
        // products and quotients (no sine or arcsine per rung, as A&S 16.4's descent has).
        let (sin, cos) = (u * self.mean).sin_cos();
        let (s, c) = if sin == 0.0 {
            (sin, cos)
        } else {
            let mut a = cos / sin;
            let mut c = self.mean * a;
            let mut d = 1.0;
            for i in (0..self.steps).rev() {
                let b = self.landen_a[i];
                a *= c;
                c *= d;
                d = (self.landen_b[i] + a) / (b + a);
                a = c / b;
            }
            let s = (c * c + 1.0).sqrt().recip().copysign(sin);
            (s, c * s)
        };
        // dn² = 1 − m sn² = m1 + m cn²: a sum of two non-negative terms, accurate even at
        // u = K where A&S's cos φ0 / cos(φ1 − φ0) is 0/0.
        let dn = (m1 + m * c * c).sqrt();
        (s, c, dn)
    }
}

/// Carlson's symmetric integral R_F(x, y, z), by duplication. Each step shrinks the spread of
/// the arguments fourfold, so finite non-negative arguments converge in a few dozen steps;
/// anything else (NaN, a zero mean) is NaN after a bounded number, never an endless loop.
fn carlson_rf(mut x: f64, mut y: f64, mut z: f64) -> f64 {
    for _ in 0..200 {
        let mean = (x + y + z) / 3.0;
        let dx = 1.0 - x / mean;
        let dy = 1.0 - y / mean;
        let dz = 1.0 - z / mean;
        if dx.abs().max(dy.abs()).max(dz.abs()) < 1e-3 {
            let e2 = dx * dy - dz * dz;
            let e3 = dx * dy * dz;
            return (1.0 - e2 / 10.0 + e3 / 14.0 + e2 * e2 / 24.0 - 3.0 * e2 * e3 / 44.0)
                / mean.sqrt();
        }
        let (sx, sy, sz) = (x.sqrt(), y.sqrt(), z.sqrt());
        let lambda = sx * sy + sy * sz + sz * sx;
        x = 0.25 * (x + lambda);
        y = 0.25 * (y + lambda);
        z = 0.25 * (z + lambda);
    }
    f64::NAN
}

/// The incomplete elliptic integral of the first kind F(φ | m), for any real amplitude φ:
/// the u with am(u) = φ, so that sn u = sin φ and cn u = cos φ. Needs m < 1.
pub fn incomplete_f(phi: f64, m: f64) -> f64 {
    incomplete_f_complement(phi, 1.0 - m)
}

/// F(φ | m) for m = 1 − m1, given by its complement: 1 − m sin²φ = cos²φ + m1 sin²φ has no
/// cancellation. Needs m1 > 0.
pub fn incomplete_f_complement(phi: f64, m1: f64) -> f64 {
    let turns = (phi / PI).round();
    let rest = phi - turns * PI;
    let (s, c) = rest.sin_cos();
    let partial = s * carlson_rf(c * c, c * c + m1 * s * s, 1.0);
    partial + 2.0 * turns * complete_k_complement(m1)
}

/// The u in [−2K, 2K] with sn u = `s` and cn u = `c` (scaled onto the unit circle), for
/// m = 1 − m1 > 0: F from the sine and cosine themselves, not from an angle. Near u = ±K with m
/// near 1, du/dφ = 1/dn is about 1/√m1, so the rounding of an angle such as π/2 would move u by
/// ε/√m1; sn and cn taken from data (cn = 0 exactly at a spin's turning point) keep u exact.
pub fn elliptic_u_from_sn_cn(s: f64, c: f64, m1: f64) -> f64 {
    let r = s.hypot(c);
    let (s, c) = if r > 0.0 { (s / r, c / r) } else { (0.0, 1.0) };
    // F(φ) = sin φ · R_F(cos²φ, 1 − m sin²φ, 1) for |φ| ≤ π/2; beyond, F(π − φ) = 2K − F(φ).
    let near = s * carlson_rf(c * c, c * c + m1 * s * s, 1.0);
    if c >= 0.0 {
        near
    } else {
        2.0 * complete_k_complement(m1) * if s < 0.0 { -1.0 } else { 1.0 } - near
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identities_and_special_values() {
        for &m in &[0.0, 1e-9, 0.1, 0.5, 0.9, 0.999999] {
            let k = complete_k(m);
            for i in -40..40 {
                let u = i as f64 * 0.37;
                let (s, c, d) = sn_cn_dn(u, m);
                assert!((s * s + c * c - 1.0).abs() < 1e-15);
                assert!((d * d + m * s * s - 1.0).abs() < 1e-14, "m={m} u={u}");
                // F inverts am: F(am u) = u on the principal branch, with the conditioning
                // du/dφ = 1/dn (large near u = ±K as m → 1).
                if u.abs() < 2.0 * k {
                    assert!(
                        (incomplete_f(s.atan2(c), m) - u).abs() < 1e-13 * u.abs().max(1.0) / d,
                        "m={m} u={u}"
                    );
                }
            }
            let (s, c, d) = sn_cn_dn(k, m);
            assert!(
                (s - 1.0).abs() < 1e-12 && c.abs() < 1e-7 && (d - (1.0 - m).sqrt()).abs() < 1e-12,
                "m={m}: sn K = {s}, cn K = {c}, dn K = {d}"
            );
        }
        // K(1/2) = Γ(1/4)² / (4√π).
        assert!((complete_k(0.5) - 1.854_074_677_301_372).abs() < 1e-15);
    }

    #[test]
    fn u_from_sn_and_cn_inverts_sn_cn_dn() {
        for &m1 in &[1.0, 0.5, 1e-3, 1e-8, 1e-12] {
            let k = complete_k_complement(m1);
            let jacobi = Jacobi::with_complement(m1);
            for i in -19..=19 {
                let u = 2.0 * k * i as f64 / 20.0;
                let (s, c, d) = jacobi.sn_cn_dn(u);
                let back = elliptic_u_from_sn_cn(s, c, m1);
                assert!(
                    (back - u).abs() < 1e-13 * k / d.clamp(1e-3, 1.0),
                    "m1={m1} u={u} back={back}"
                );
            }
            // The turning point: cn = 0 exactly is u = K to rounding, however small m1 is.
            let at_k = elliptic_u_from_sn_cn(1.0, 0.0, m1);
            assert!(
                (at_k - k).abs() <= 4.0 * f64::EPSILON * k,
                "m1={m1}: {at_k} vs K = {k}"
            );
        }
    }

    #[test]
    fn derivatives_match_the_definitions() {
        // d sn/du = cn dn, d cn/du = −sn dn, d dn/du = −m sn cn.
        let m = 0.73;
        let h = 1e-5;
        for i in 0..50 {
            let u = -7.0 + 0.29 * i as f64;
            let (sp, cp, dp) = sn_cn_dn(u + h, m);
            let (sm, cm, dm) = sn_cn_dn(u - h, m);
            let (s, c, d) = sn_cn_dn(u, m);
            assert!(((sp - sm) / (2.0 * h) - c * d).abs() < 1e-9);
            assert!(((cp - cm) / (2.0 * h) + s * d).abs() < 1e-9);
            assert!(((dp - dm) / (2.0 * h) + m * s * c).abs() < 1e-9);
        }
    }
}
