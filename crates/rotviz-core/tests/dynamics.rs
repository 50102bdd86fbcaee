//! Dynamics against the book (Examples 12 and 14) and against exact solutions and invariants.

use glam::{DMat3, DQuat, DVec3};
use rotviz_core::dynamics::*;
use rotviz_core::rotation::{EulerAngles, EulerParameters};

fn max_abs(m: DMat3) -> f64 {
    m.to_cols_array().iter().fold(0.0, |a, v| a.max(v.abs()))
}

/// An independent reference: RK4 on Euler's equations and q̇ = ½ q ω at a small fixed step.
fn reference(moments: DVec3, a0: DMat3, w0: DVec3, t_end: f64, h: f64) -> (DVec3, DMat3) {
    let f = |w: DVec3, q: DQuat| {
        let wd = DVec3::new(
            (moments.y - moments.z) * w.y * w.z / moments.x,
            (moments.z - moments.x) * w.z * w.x / moments.y,
            (moments.x - moments.y) * w.x * w.y / moments.z,
        );
        (wd, q * DQuat::from_xyzw(w.x, w.y, w.z, 0.0) * 0.5)
    };
    let mut w = w0;
    let mut q = EulerParameters::from_matrix(a0).quat();
    let n = (t_end / h).round() as usize;
    let h = t_end / n as f64;
    for _ in 0..n {
        let (k1w, k1q) = f(w, q);
        let (k2w, k2q) = f(w + k1w * (h / 2.0), q + k1q * (h / 2.0));
        let (k3w, k3q) = f(w + k2w * (h / 2.0), q + k2q * (h / 2.0));
        let (k4w, k4q) = f(w + k3w * h, q + k3q * h);
        w += (k1w + k2w * 2.0 + k3w * 2.0 + k4w) * (h / 6.0);
        q = (q + (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (h / 6.0)).normalize();
    }
    (w, EulerParameters::from_quat(q).matrix())
}

struct Case {
    name: &'static str,
    moments: DVec3,
    a0: DMat3,
    w0: DVec3,
}

fn cases() -> Vec<Case> {
    let a0 = EulerAngles::new(0.2, 0.5, -0.3).matrix();
    vec![
        Case {
            name: "asymmetric, near major axis",
            moments: DVec3::new(1.0, 2.0, 3.0),
            a0,
            w0: DVec3::new(0.3, -0.2, 2.0),
        },
        Case {
            name: "asymmetric, near minor axis",
            moments: DVec3::new(1.0, 2.0, 3.0),
            a0,
            w0: DVec3::new(2.5, 0.3, 0.2),
        },
        // Spin about the intermediate axis with a small wobble: the tennis-racket flip.
        Case {
            name: "tennis racket",
            moments: box_moments(1.0, DVec3::new(1.0, 0.6, 0.15)),
            a0,
            w0: DVec3::new(0.02, 3.0, 0.02),
        },
        Case {
            name: "symmetric (Example 14 box)",
            moments: box_moments(3.0, DVec3::new(1.0, 1.0, 0.5)),
            a0,
            w0: DVec3::new(0.6, -0.2, 2.0),
        },
        Case {
            name: "symmetric about x",
            moments: DVec3::new(2.0, 1.5, 1.5),
            a0,
            w0: DVec3::new(1.0, 0.5, -0.4),
        },
        Case {
            name: "steady spin about z",
            moments: DVec3::new(1.0, 2.0, 3.0),
            a0,
            w0: DVec3::new(0.0, 0.0, 1.5),
        },
    ]
}

#[test]
fn torque_free_matches_an_independent_integration() {
    let mut worst_w: f64 = 0.0;
    let mut worst_a: f64 = 0.0;
    for case in cases() {
        let motion = TorqueFree::new(case.moments, case.a0, case.w0);
        let periods = motion.omega_period().unwrap_or(5.0);
        let t_end = (3.3 * periods).min(25.0);
        let (w_ref, a_ref) = reference(case.moments, case.a0, case.w0, t_end, 2e-4);
        let w = motion.omega(t_end);
        let a = motion.orientation(t_end);
        let ew = (w - w_ref).length() / w_ref.length();
        let ea = max_abs(a - a_ref);
        worst_w = worst_w.max(ew);
        worst_a = worst_a.max(ea);
        assert!(ew < 1e-10, "{}: ω error {ew:e} at t = {t_end}", case.name);
        assert!(
            ea < 1e-9,
            "{}: orientation error {ea:e} at t = {t_end}",
            case.name
        );
    }
    println!(
        "torque-free vs RK4 reference: worst ω error {worst_w:e} (relative), worst A error {worst_a:e}"
    );
}

#[test]
fn torque_free_conserves_invariants_and_orthogonality() {
    let mut worst: [f64; 4] = [0.0; 4];
    for case in cases() {
        let motion = Motion::TorqueFree(Box::new(TorqueFree::new(case.moments, case.a0, case.w0)));
        let s0 = motion.state(0.0);
        assert!(
            max_abs(s0.orientation - case.a0) < 1e-12,
            "{}: A(0)",
            case.name
        );
        assert!(
            (s0.omega - case.w0).abs().max_element() < 1e-12 * case.w0.length(),
            "{}: ω(0) {}",
            case.name,
            s0.omega
        );
        for k in 0..400 {
            let s = motion.state(k as f64 * 0.0731);
            let de = (s.energy - s0.energy).abs() / s0.energy;
            let dl = (s.angular_momentum.length() - s0.angular_momentum.length()).abs()
                / s0.angular_momentum.length();
            let dv =
                (s.angular_momentum - s0.angular_momentum).length() / s0.angular_momentum.length();
            let ortho = max_abs(s.orientation.transpose() * s.orientation - DMat3::IDENTITY);
            for (w, v) in worst.iter_mut().zip([de, dl, dv, ortho]) {
                *w = w.max(v);
            }
            assert!(
                de < 1e-12 && dl < 1e-12 && dv < 1e-12,
                "{}: t={} dE={de:e} d|L|={dl:e} dL={dv:e}",
                case.name,
                s.t
            );
            assert!(ortho < 1e-13, "{}: AᵀA − I = {ortho:e}", case.name);
        }
    }
    println!(
        "worst relative drift: T {:e}, |L| {:e}, L vector {:e}; worst |AᵀA − I| {:e}",
        worst[0], worst[1], worst[2], worst[3]
    );
}

/// The tennis-racket flip: spun near the intermediate axis, the body's y′ turns over.
#[test]
fn tennis_racket_flips() {
    let case = &cases()[2];
    let motion = TorqueFree::new(case.moments, DMat3::IDENTITY, case.w0);
    let period = motion.omega_period().unwrap();
    // Half a period after the start, ω_y′ has reversed.
    let w = motion.omega(0.5 * period);
    assert!(w.y < -2.9, "{w}");
    // And the body y′ axis (row 2 of A) points the other way in space, along −L.
    let a = motion.orientation(0.5 * period);
    assert!(a.row(1).dot(DVec3::Y) < -0.9, "{}", a.row(1));
}

/// Example 14: edges 2a, 2a, 2b under no force: ω_z′ = n constant, ω_x′ and ω_y′ periodic with
/// angular frequency n(a² − b²)/(a² + b²) = n(I3 − I1)/I1.
#[test]
fn example_14_symmetric_box() {
    let (a, b, m) = (1.0, 0.5, 3.0);
    let moments = box_moments(m, DVec3::new(a, a, b));
    assert!((moments.x - m * (a * a + b * b) / 3.0).abs() < 1e-15);
    assert!((moments.z - 2.0 * m * a * a / 3.0).abs() < 1e-15);
    let n = 2.0;
    let w0 = DVec3::new(0.6, 0.0, n);
    let motion = TorqueFree::new(moments, DMat3::IDENTITY, w0);
    let frequency = n * (a * a - b * b) / (a * a + b * b);
    assert!((frequency - n * (moments.z - moments.x) / moments.x).abs() < 1e-15);
    for k in 0..200 {
        let t = k as f64 * 0.05;
        let w = motion.omega(t);
        assert!((w.z - n).abs() < 1e-15);
        // The book's eq. (4): (a² + b²)ω̇x = (b² − a²)nω_y ⇒ ω_x = ω0 cos(Ωt), ω_y = ω0 sin(Ωt).
        assert!((w.x - 0.6 * (frequency * t).cos()).abs() < 1e-14, "t={t}");
        assert!((w.y - 0.6 * (frequency * t).sin()).abs() < 1e-14, "t={t}");
    }
    // Eq. (5): ω̈x = −Ω² ωx.
    let h = 1e-4;
    let t = 0.7;
    let second =
        (motion.omega(t + h).x - 2.0 * motion.omega(t).x + motion.omega(t - h).x) / (h * h);
    assert!((second + frequency * frequency * motion.omega(t).x).abs() < 1e-6);
    assert!(
        (motion.omega_period().unwrap() - 2.0 * std::f64::consts::PI / frequency).abs() < 1e-14
    );
}

/// Example 12: rotating about principal axes, T and |L| are constant (here for an asymmetric
/// body, the general case of the example's proof).
#[test]
fn example_12_energy_and_momentum_magnitude_constant() {
    let moments = DVec3::new(1.0, 2.0, 3.0);
    let motion = TorqueFree::new(moments, DMat3::IDENTITY, DVec3::new(1.0, 1.0, 1.0));
    let t0 = kinetic_energy(moments, DVec3::ONE);
    let l0 = (moments * DVec3::ONE).length();
    for k in 0..100 {
        let w = motion.omega(k as f64 * 0.3);
        assert!((kinetic_energy(moments, w) - t0).abs() < 1e-13 * t0);
        assert!(((moments * w).length() - l0).abs() < 1e-13 * l0);
    }
}

fn top_energy(top: &HeavyTop, t: f64) -> (f64, DVec3, DMat3) {
    let (w, a) = top.omega_orientation(t);
    let p = top.parameters();
    (kinetic_energy(p.moments, w) + top.potential_energy(a), w, a)
}

#[test]
fn heavy_top_conserves_energy_and_vertical_momentum() {
    for (name, moments, w0) in [
        (
            "symmetric fast top",
            DVec3::new(1.2, 1.2, 0.6),
            DVec3::new(0.0, 0.0, 30.0),
        ),
        (
            "asymmetric top",
            DVec3::new(1.0, 1.4, 0.5),
            DVec3::new(0.5, -0.3, 12.0),
        ),
        (
            "slow symmetric top",
            DVec3::new(1.0, 1.0, 0.4),
            DVec3::new(0.0, 0.6, 4.0),
        ),
    ] {
        let params = TopParameters {
            moments,
            mass: 1.0,
            gravity: 9.81,
            com_distance: 0.5,
        };
        let a0 = EulerAngles::new(0.0, 0.5, 0.0).matrix();
        let top = HeavyTop::new(params, a0, w0, 10.0).unwrap();
        let (e0, w, a) = top_energy(&top, 0.0);
        let lz0 = (a.transpose() * (moments * w)).z;
        let mut worst: f64 = 0.0;
        for k in 0..=100 {
            let t = k as f64 * 0.1;
            let (e, w, a) = top_energy(&top, t);
            worst = worst.max((e - e0).abs() / e0.abs());
            let lz = (a.transpose() * (moments * w)).z;
            assert!(
                (lz - lz0).abs() < 1e-9 * lz0.abs().max(1.0),
                "{name}: L_z drift at t={t}"
            );
            assert!(max_abs(a.transpose() * a - DMat3::IDENTITY) < 1e-13);
        }
        println!(
            "{name}: worst relative energy drift over 10 s {worst:e} (step {:e} s)",
            top.step()
        );
        assert!(worst < 1e-10, "{name}: energy drift {worst:e}");
    }
}

/// The state at a time does not depend on how far the top was integrated: a run of 1.5 s and
/// one of 4 s (different checkpoint tables) agree bit for bit where both reach, which is what
/// lets a sharded or resumed render start anywhere.
#[test]
fn heavy_top_state_is_the_same_however_reached() {
    let params = TopParameters {
        moments: DVec3::new(1.0, 1.0, 0.4),
        mass: 1.0,
        gravity: 9.81,
        com_distance: 0.5,
    };
    let a0 = EulerAngles::new(0.0, 0.4, 0.0).matrix();
    let w0 = DVec3::new(0.0, 0.0, 8.0);
    let long = HeavyTop::new(params, a0, w0, 4.0).unwrap();
    let short = HeavyTop::new(params, a0, w0, 1.5).unwrap();
    assert_eq!(long.step(), short.step());
    for k in 0..=45 {
        let t = k as f64 / 30.0;
        assert_eq!(
            long.omega_orientation(t),
            short.omega_orientation(t),
            "t = {t}"
        );
    }
    // And it has moved: the comparison is not between two constant states.
    assert_ne!(long.omega_orientation(1.5), long.omega_orientation(0.0));
}

/// A symmetric top's θ stays between the turning points of the cubic
/// f(u) = (α − βu)(1 − u²) − (b − au)², u = cos θ, and reaches both.
#[test]
fn symmetric_top_stays_between_turning_points() {
    let (i1, i3, mass, g, l) = (1.0, 0.4, 1.0, 9.81, 0.5);
    let params = TopParameters {
        moments: DVec3::new(i1, i1, i3),
        mass,
        gravity: g,
        com_distance: l,
    };
    let theta0: f64 = 0.6;
    let w0 = DVec3::new(0.0, 0.0, 6.0);
    let a0 = EulerAngles::new(0.0, theta0, 0.0).matrix();
    let top = HeavyTop::new(params, a0, w0, 10.0).unwrap();
    // Conserved: p_ψ = I3 ω3, p_φ = L_z, E' = E − ½ I3 ω3².
    let (e, w, a) = top_energy(&top, 0.0);
    let p_phi = (a.transpose() * (params.moments * w)).z;
    let p_psi = i3 * w.z;
    let e_prime = e - 0.5 * i3 * w.z * w.z;
    let (alpha, beta) = (2.0 * e_prime / i1, 2.0 * mass * g * l / i1);
    let (ca, cb) = (p_psi / i1, p_phi / i1);
    let f = |u: f64| (alpha - beta * u) * (1.0 - u * u) - (cb - ca * u).powi(2);
    // Started at rest in θ: u0 = cos θ0 is a root; find the other root in [−1, 1] by bisection.
    let u0 = theta0.cos();
    assert!(f(u0).abs() < 1e-12);
    let (mut lo, mut hi) = (-1.0, u0 - 1e-9);
    assert!(
        f(lo) < 0.0 && f(hi) > 0.0,
        "f(-1) = {}, f(u0−) = {}",
        f(lo),
        f(hi)
    );
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 { hi = mid } else { lo = mid }
    }
    let u_low = 0.5 * (lo + hi);
    let (mut seen_min, mut seen_max) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..=5000 {
        let (_, a) = top.omega_orientation(k as f64 * 0.002);
        let u = a.z_axis.z;
        seen_min = seen_min.min(u);
        seen_max = seen_max.max(u);
        assert!(
            u >= u_low - 1e-9 && u <= u0 + 1e-9,
            "u = {u} outside [{u_low}, {u0}]"
        );
    }
    assert!((seen_max - u0).abs() < 1e-6, "{seen_max} vs {u0}");
    assert!((seen_min - u_low).abs() < 1e-4, "{seen_min} vs {u_low}");
}

/// `Motion::orientation` (used alone for trails) turns as the ω of `Motion::state` says: for
/// the passive A and body ω, dA/dt = −[ω]× A (body coordinates of a fixed space vector turn
/// by −ω). Checked by central differences for every preset, away from the switch of the
/// euler-theorem motion.
#[test]
fn orientation_alone_matches_the_full_state() {
    let skew = |w: DVec3| {
        DMat3::from_cols(
            DVec3::new(0.0, w.z, -w.y),
            DVec3::new(-w.z, 0.0, w.x),
            DVec3::new(w.y, -w.x, 0.0),
        )
    };
    for p in rotviz_core::scene::presets() {
        let scene = rotviz_core::scene::preset(p.name).unwrap();
        let motion = scene.build_motion().unwrap();
        let h = 1e-5;
        let mut moved = 0.0f64;
        for k in 1..20 {
            let t = scene.duration * (k as f64 + 0.37) / 20.0;
            if p.name == "euler-theorem" && (t - 0.5 * scene.duration).abs() < 0.1 {
                continue;
            }
            let a = motion.orientation(t);
            let derivative = (motion.orientation(t + h) - motion.orientation(t - h)) * (0.5 / h);
            let omega = motion.state(t).omega;
            let expected = -(skew(omega) * a);
            let scale = omega.length().max(1.0);
            let error = max_abs(derivative - expected) / scale;
            assert!(
                error < 1e-6,
                "{} at t = {t}: dA/dt off by {error:e}",
                p.name
            );
            moved = moved.max(omega.length());
        }
        assert!(moved > 0.1, "{} does not move", p.name);
    }
}
