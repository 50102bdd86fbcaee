//! Property tests of the rotation core: round trips between every representation, for every
//! convention, and the accuracy near the singular places (gimbal lock, χ = 0, χ = π).

use std::f64::consts::PI;

use glam::{DMat3, DVec3};
use proptest::prelude::*;
use rotviz_core::rotation::*;

fn max_abs_diff(a: DMat3, b: DMat3) -> f64 {
    (a - b)
        .to_cols_array()
        .iter()
        .fold(0.0, |m, v| m.max(v.abs()))
}

fn angles() -> impl Strategy<Value = EulerAngles> {
    (-10.0..10.0f64, -10.0..10.0f64, -10.0..10.0f64).prop_map(|(a, b, c)| EulerAngles::new(a, b, c))
}

fn convention() -> impl Strategy<Value = Convention> {
    let all = Convention::all();
    (0..all.len()).prop_map(move |i| all[i])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn angles_matrix_angles_matrix(a in angles(), c in convention()) {
        let m = c.matrix(a);
        prop_assert!(max_abs_diff(m.transpose() * m, DMat3::IDENTITY) < 1e-14);
        let d = c.decompose(m);
        let e = d.angles;
        prop_assert!(e.phi > -PI && e.phi <= PI && e.psi > -PI && e.psi <= PI);
        if c.is_proper() {
            prop_assert!((0.0..=PI).contains(&e.theta));
        } else {
            prop_assert!((-PI / 2.0..=PI / 2.0).contains(&e.theta));
        }
        prop_assert!(max_abs_diff(c.matrix(e), m) < 1e-13, "{} {:?} -> {:?}", c, a, e);
        // Canonical angles are a fixed point.
        let again = c.decompose(c.matrix(e)).angles;
        prop_assert!(max_abs_diff(c.matrix(again), m) < 1e-13);
    }

    #[test]
    fn convention_parameters_match_matrix(a in angles(), c in convention()) {
        prop_assert!(max_abs_diff(c.euler_parameters(a).matrix(), c.matrix(a)) < 1e-14);
        prop_assert!(c.to_string().parse::<Convention>().unwrap() == c);
    }

    #[test]
    fn matrix_quaternion_cayley_klein(a in angles()) {
        let m = a.matrix();
        let q = EulerParameters::from_matrix(m);
        prop_assert!(q.e0 >= 0.0);
        prop_assert!((q.norm() - 1.0).abs() < 1e-15);
        prop_assert!(max_abs_diff(q.matrix(), m) < 1e-14);
        // The book's parameters are the same rotation, up to sign.
        let book = a.euler_parameters().canonical();
        let d = (0..4).map(|i| (book.to_array()[i] - q.to_array()[i]).abs()).fold(0.0, f64::max);
        prop_assert!(d < 1e-14 || q.e0 < 1e-7, "{book:?} vs {q:?}");
        let ck = CayleyKlein::from_euler_parameters(q);
        prop_assert!(max_abs_diff(ck.matrix(), m) < 1e-14);
        let back = CayleyKlein::from_su2(ck.su2(), 1e-12).unwrap().euler_parameters();
        prop_assert!(back == q);
        let t = AxisAngle::from_matrix(m);
        prop_assert!((0.0..=PI).contains(&t.angle));
        prop_assert!(max_abs_diff(t.matrix(), m) < 1e-14);
    }

    #[test]
    fn composition_agrees_with_quaternion_product(a in angles(), b in angles()) {
        let (qa, qb) = (a.euler_parameters(), b.euler_parameters());
        // First a, then b about the moved axes: A = A_b · A_a.
        prop_assert!(max_abs_diff(qa.then(qb).matrix(), b.matrix() * a.matrix()) < 1e-14);
    }

    #[test]
    fn omega_and_rates_round_trip(a in angles(), r in (-5.0..5.0f64, -5.0..5.0f64, -5.0..5.0f64)) {
        prop_assume!(a.theta.sin().abs() > 1e-3);
        let rates = EulerRates::new(r.0, r.1, r.2);
        let scale = 1.0 / a.theta.sin().abs();
        let back = rates_from_body_omega(a, body_omega(a, rates)).unwrap();
        prop_assert!((back.phi_dot - rates.phi_dot).abs() < 1e-13 * scale * 10.0);
        prop_assert!((back.theta_dot - rates.theta_dot).abs() < 1e-13 * scale * 10.0);
        prop_assert!((back.psi_dot - rates.psi_dot).abs() < 1e-13 * scale * 10.0);
        let back = rates_from_space_omega(a, space_omega(a, rates)).unwrap();
        prop_assert!((back.phi_dot - rates.phi_dot).abs() < 1e-13 * scale * 10.0);
        prop_assert!((back.psi_dot - rates.psi_dot).abs() < 1e-13 * scale * 10.0);
    }
}

/// Near gimbal lock (θ within 1e-15..1e-3 of 0 and π) every sequence still rebuilds A to 1e-12,
/// and exactly at lock the third angle is 0.
#[test]
fn near_gimbal_lock_rebuilds_to_1e_12() {
    let mut worst: f64 = 0.0;
    for c in Convention::all() {
        let locks: &[f64] = if c.is_proper() {
            &[0.0, PI]
        } else {
            &[-PI / 2.0, PI / 2.0]
        };
        for &lock in locks {
            for exp in 0..=15 {
                let offset = if exp == 15 {
                    0.0
                } else {
                    10f64.powi(-(exp + 3))
                };
                for sign in [-1.0, 1.0] {
                    for &(phi, psi) in &[(0.3, 1.9), (-2.7, 0.4), (PI, -PI / 3.0)] {
                        let a = EulerAngles::new(phi, lock + sign * offset, psi);
                        let m = c.matrix(a);
                        let d = c.decompose(m);
                        let err = max_abs_diff(c.matrix(d.angles), m);
                        worst = worst.max(err);
                        assert!(err < 1e-12, "{c} {a:?}: {err:e}");
                        if offset == 0.0 {
                            assert!(d.gimbal_lock, "{c} {a:?}");
                            assert_eq!(d.angles.psi, 0.0);
                        }
                    }
                }
            }
        }
    }
    println!("worst rebuild error near gimbal lock: {worst:e}");
}

/// Near χ = 0 and χ = π, Euler's axis and angle stay accurate to rounding.
#[test]
fn axis_angle_accuracy_near_zero_and_pi() {
    let axis = DVec3::new(0.36, -0.48, 0.8);
    let mut worst_angle: f64 = 0.0;
    let mut worst_axis: f64 = 0.0;
    for exp in 1..=15 {
        let small = 10f64.powi(-exp);
        for chi in [small, PI - small, PI] {
            let m = AxisAngle {
                axis: Some(axis),
                angle: chi,
            }
            .matrix();
            let t = AxisAngle::from_matrix(m);
            let err = (t.angle - chi).abs() / chi;
            worst_angle = worst_angle.max(err);
            assert!(
                err < 4e-16 * 8.0,
                "χ = {chi:e}: got {}, relative error {err:e}",
                t.angle
            );
            let n = t.axis.unwrap();
            // At χ = π, ±axis is the same rotation.
            let axis_err = (n - axis).length().min((n + axis).length());
            // The axis is carried by entries of size sin χ: its error grows as ε/χ near 0.
            let bound = 2e-15 * (1.0 / chi).max(1.0);
            worst_axis = worst_axis.max(axis_err * chi.min(1.0));
            assert!(
                axis_err < bound,
                "χ = {chi:e}: axis {n}, error {axis_err:e}"
            );
            assert!(max_abs_diff(t.matrix(), m) < 1e-15);
        }
    }
    assert!(AxisAngle::from_matrix(DMat3::IDENTITY).axis.is_none());
    println!(
        "worst relative χ error (|Δχ|/χ) {worst_angle:e}, worst axis error × min(χ, 1) {worst_axis:e}"
    );
}

/// glam's Euler angles (Shoemake's code, all 24 sequences) as an independent reference for the
/// 47 conventions besides the book's, which the other tests only round-trip through rotviz.
/// rotviz's intrinsic i-j-k is glam's `IJK` (M = R_i(φ)R_j(θ)R_k(ψ)), its extrinsic i-j-k
/// glam's `IJKEx` (M = R_k(ψ)R_j(θ)R_i(φ)); passive A = Mᵀ, active A = M.
fn glam_rot(c: Convention) -> glam::EulerRot {
    use glam::EulerRot::*;
    let name = c.to_string();
    let axes = &name[..3];
    let extrinsic = c.composition == Composition::Extrinsic;
    let table = [
        ("xyz", XYZ, XYZEx),
        ("xzy", XZY, XZYEx),
        ("yxz", YXZ, YXZEx),
        ("yzx", YZX, YZXEx),
        ("zxy", ZXY, ZXYEx),
        ("zyx", ZYX, ZYXEx),
        ("xyx", XYX, XYXEx),
        ("xzx", XZX, XZXEx),
        ("yxy", YXY, YXYEx),
        ("yzy", YZY, YZYEx),
        ("zxz", ZXZ, ZXZEx),
        ("zyz", ZYZ, ZYZEx),
    ];
    let (_, intrinsic_rot, extrinsic_rot) = table
        .into_iter()
        .find(|(n, _, _)| *n == axes)
        .unwrap_or_else(|| panic!("no glam sequence for {name}"));
    if extrinsic {
        extrinsic_rot
    } else {
        intrinsic_rot
    }
}

fn glam_passive(c: Convention, a: EulerAngles) -> DMat3 {
    let m = DMat3::from_euler(glam_rot(c), a.phi, a.theta, a.psi);
    match c.sense {
        Sense::Passive => m.transpose(),
        Sense::Active => m,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn every_convention_agrees_with_glam(a in angles(), c in convention()) {
        let ours = c.matrix(a);
        let theirs = glam_passive(c, a);
        prop_assert!(max_abs_diff(ours, theirs) < 1e-12, "{c}: {ours} vs {theirs}");
        // rotviz's decomposition, rebuilt by glam, is the same matrix.
        let back = c.decompose(ours).angles;
        prop_assert!(max_abs_diff(glam_passive(c, back), ours) < 1e-9, "{c}: decomposition {back:?}");
        // glam's decomposition, rebuilt by rotviz, is the same matrix.
        let m = match c.sense { Sense::Passive => ours.transpose(), Sense::Active => ours };
        let (p, t, s) = m.to_euler(glam_rot(c));
        prop_assert!(max_abs_diff(c.matrix(EulerAngles::new(p, t, s)), ours) < 1e-9, "{c}: glam's angles");
    }
}

#[test]
fn glam_reference_covers_all_48_conventions() {
    let all = Convention::all();
    assert_eq!(all.len(), 48);
    // Distinct conventions give distinct matrices for generic angles, so a wrong mapping to
    // glam's sequences could not pass the property above by accident.
    let a = EulerAngles::new(0.3, 0.7, 1.1);
    for (i, c) in all.iter().enumerate() {
        for d in &all[i + 1..] {
            assert!(
                max_abs_diff(c.matrix(a), d.matrix(a)) > 1e-3,
                "{c} and {d} coincide"
            );
        }
    }
}
