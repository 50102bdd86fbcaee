//! The exact torque-free solution against a double-double reference, near the separatrix
//! (1 − m from 1e-3 to 1e-12), for the tennis racket, a near-spherical body and generic ones.
//!
//! The reference integrates Euler's equations ω̇_i = (I_j − I_k)/I_i · ω_j ω_k and
//! Ȧ = −[ω]× A (A passive, x_body = A·x_space) by Taylor series of order 40 in double-double
//! arithmetic (`twofloat`, about 32 digits), with steps well inside the series' radius of
//! convergence (the poles of ω lie K′/λ ≥ π/(2λ) off the real axis). Both start from the same
//! f64 initial data, so what is compared is the solution alone.

use glam::{DMat3, DVec3};
use rotviz_core::dynamics::TorqueFree;
use rotviz_core::rotation::EulerAngles;
use twofloat::TwoFloat as Dd;

const ORDER: usize = 40;

/// The reference state: ω in body axes and A, as double-doubles.
#[derive(Clone)]
struct Reference {
    c: [Dd; 3],
    w: [Dd; 3],
    a: [[Dd; 3]; 3],
    /// The time reached, in double-double: f64 sums of the steps would drift by ~ε·t each.
    t: Dd,
    /// Largest step: a fraction of the distance to ω's nearest complex pole, and short enough
    /// that A's series (growing like |ω| h) needs few terms.
    h_max: f64,
}

fn dd(x: f64) -> Dd {
    Dd::from(x)
}

impl Reference {
    fn new(moments: DVec3, a0: DMat3, w0: DVec3, lambda: f64) -> Self {
        let i = [dd(moments.x), dd(moments.y), dd(moments.z)];
        let c = std::array::from_fn(|k| (i[(k + 1) % 3] - i[(k + 2) % 3]) / i[k]);
        let a = std::array::from_fn(|r| std::array::from_fn(|col| dd(a0.col(col)[r])));
        let h_max =
            (0.25 * std::f64::consts::FRAC_PI_2 / lambda.max(1e-300)).min(1.0 / w0.length());
        Reference {
            c,
            w: [dd(w0.x), dd(w0.y), dd(w0.z)],
            a,
            t: dd(0.0),
            h_max,
        }
    }

    /// One Taylor step of length h.
    fn step(&mut self, h: Dd) {
        let zero = dd(0.0);
        let mut w = vec![[zero; 3]; ORDER + 1];
        let mut a = vec![[[zero; 3]; 3]; ORDER + 1];
        w[0] = self.w;
        a[0] = self.a;
        for n in 0..ORDER {
            let scale = dd(1.0) / dd((n + 1) as f64);
            // (n + 1) ω_{n+1,i} = c_i Σ_k ω_{k,j} ω_{n−k,l}
            for i in 0..3 {
                let (j, l) = ((i + 1) % 3, (i + 2) % 3);
                let mut sum = zero;
                for k in 0..=n {
                    sum += w[k][j] * w[n - k][l];
                }
                w[n + 1][i] = self.c[i] * sum * scale;
            }
            // (n + 1) A_{n+1} = −Σ_k [ω_k]× A_{n−k}, [ω]× = ((0, −ω3, ω2), (ω3, 0, −ω1), (−ω2, ω1, 0))
            for col in 0..3 {
                for row in 0..3 {
                    let mut sum = zero;
                    for k in 0..=n {
                        let wk = w[k];
                        let am = &a[n - k];
                        let cross = match row {
                            0 => wk[1] * am[2][col] - wk[2] * am[1][col],
                            1 => wk[2] * am[0][col] - wk[0] * am[2][col],
                            _ => wk[0] * am[1][col] - wk[1] * am[0][col],
                        };
                        sum += cross;
                    }
                    a[n + 1][row][col] = -sum * scale;
                }
            }
        }
        // Horner in h.
        let mut wn = w[ORDER];
        let mut an = a[ORDER];
        for n in (0..ORDER).rev() {
            for i in 0..3 {
                wn[i] = wn[i] * h + w[n][i];
            }
            for row in 0..3 {
                for col in 0..3 {
                    an[row][col] = an[row][col] * h + a[n][row][col];
                }
            }
        }
        self.w = wn;
        self.a = an;
        self.t += h;
    }

    /// Steps to exactly t (a double-double sum of the steps).
    fn advance_to(&mut self, t: f64) {
        let remaining = dd(t) - self.t;
        let steps = (remaining.hi() / self.h_max).ceil().max(1.0);
        let h = remaining / dd(steps);
        for _ in 0..steps as usize {
            self.step(h);
        }
        self.t = dd(t);
    }

    fn omega(&self) -> DVec3 {
        DVec3::new(self.w[0].hi(), self.w[1].hi(), self.w[2].hi())
    }

    fn orientation(&self) -> DMat3 {
        DMat3::from_cols_array_2d(&std::array::from_fn(|col| {
            std::array::from_fn(|row| self.a[row][col].hi())
        }))
    }
}

struct Body {
    name: &'static str,
    moments: DVec3,
    w0: DVec3,
    /// How long to follow it: three periods of ω, or this many seconds where that is endless.
    max_time: f64,
}

fn box_moments(mass: f64, h: DVec3) -> DVec3 {
    DVec3::new(
        h.y * h.y + h.z * h.z,
        h.z * h.z + h.x * h.x,
        h.x * h.x + h.y * h.y,
    ) * (mass / 3.0)
}

fn bodies() -> Vec<Body> {
    let mut out = vec![
        Body {
            name: "tennis racket (preset)",
            moments: box_moments(1.0, DVec3::new(1.0, 0.6, 0.15)),
            w0: DVec3::new(0.02, 3.0, 0.02),
            max_time: 1e3,
        },
        Body {
            name: "asymmetric, near the major axis",
            moments: DVec3::new(1.0, 2.0, 3.0),
            w0: DVec3::new(0.3, -0.2, 2.0),
            max_time: 1e3,
        },
        Body {
            name: "asymmetric, near the minor axis",
            moments: DVec3::new(1.0, 2.0, 3.0),
            w0: DVec3::new(2.5, 0.3, 0.2),
            max_time: 1e3,
        },
        // Its period is 10⁷ s: followed for 40 s, over which φ alone grows steadily.
        Body {
            name: "near-spherical (1e-6)",
            moments: DVec3::new(1.0, 1.0 + 1e-6, 1.0 + 3e-6),
            w0: DVec3::new(0.7, 0.5, 0.4),
            max_time: 40.0,
        },
        Body {
            name: "near-spherical (1e-2)",
            moments: DVec3::new(1.0, 1.01, 1.03),
            w0: DVec3::new(0.7, 0.5, 0.4),
            max_time: 1e4,
        },
    ];
    // Spins about the intermediate axis nudged towards the minor axis: 1 − m ≈ ε²/4 for moments
    // (1, 2, 3) and ω = (ε, 2, 0), so ε = 2·10^(−k/2) gives 1 − m ≈ 10^−k. The second family
    // nudges towards both axes at once (the ω₁ and ω₃ terms of 2T·I₂ − L² then nearly cancel).
    for (k, name) in [
        (3, "1 − m ≈ 1e-3"),
        (6, "1 − m ≈ 1e-6"),
        (9, "1 − m ≈ 1e-9"),
        (12, "1 − m ≈ 1e-12"),
    ] {
        out.push(Body {
            name,
            moments: DVec3::new(1.0, 2.0, 3.0),
            w0: DVec3::new(2.0 * 10f64.powf(-(k as f64) / 2.0), 2.0, 0.0),
            max_time: 1e4,
        });
    }
    out.push(Body {
        name: "1 − m small, nudged two ways",
        moments: DVec3::new(1.0, 2.0, 3.0),
        w0: DVec3::new(3e-4, 2.0, 1e-4),
        max_time: 1e4,
    });
    out
}

/// Over three periods of ω, at 60 instants: ω within 1e-12·|ω| and A within 1e-11.
#[test]
fn torque_free_motion_agrees_with_a_double_double_integration() {
    let a0 = EulerAngles::new(0.2, 0.5, -0.3).matrix();
    let mut report = Vec::new();
    let mut failures = Vec::new();
    for body in bodies() {
        let motion = TorqueFree::new(body.moments, a0, body.w0);
        let span = motion
            .omega_period()
            .map_or(body.max_time, |p| (3.0 * p).min(body.max_time));
        let lambda = motion.elliptic_rate().unwrap_or(0.0);
        let mut reference = Reference::new(body.moments, a0, body.w0, lambda);
        let (mut worst_w, mut worst_a) = (0.0f64, 0.0f64);
        for k in 1..=60 {
            let t = span * k as f64 / 60.0;
            reference.advance_to(t);
            let w_ref = reference.omega();
            let ew = (motion.omega(t) - w_ref).length() / w_ref.length();
            let ea = (motion.orientation(t) - reference.orientation())
                .to_cols_array()
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()));
            worst_w = worst_w.max(ew);
            worst_a = worst_a.max(ea);
        }
        let m1 = motion.complementary_parameter();
        report.push(format!(
            "{:34} 1 − m = {:9.2e}  over {:8.1} s: ω {:8.1e}  A {:8.1e}",
            body.name,
            m1.unwrap_or(f64::NAN),
            span,
            worst_w,
            worst_a
        ));
        if !(worst_w <= 1e-12 && worst_a <= 1e-11) {
            failures.push(format!(
                "{}: ω {worst_w:e} (allowed 1e-12), A {worst_a:e} (allowed 1e-11)",
                body.name
            ));
        }
    }
    println!("{}", report.join("\n"));
    assert!(
        failures.is_empty(),
        "{}\n\n{}",
        failures.join("\n"),
        report.join("\n")
    );
}
