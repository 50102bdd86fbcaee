//! The worked examples and exercises of the textbook chapter
//! (`shared/reference/rigid-body-kinematics-chapter.txt`), with the book's numbers.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_3, PI};

use glam::{DMat3, DVec3};
use num_complex::Complex64;
use rotviz_core::rotation::*;

fn max_abs_diff(a: DMat3, b: DMat3) -> f64 {
    (a - b)
        .to_cols_array()
        .iter()
        .fold(0.0, |m, v| m.max(v.abs()))
}

fn assert_mat_close(a: DMat3, b: DMat3, tol: f64) {
    let d = max_abs_diff(a, b);
    assert!(d <= tol, "matrices differ by {d:e} (> {tol:e}):\n{a}\n{b}");
}

fn assert_vec_close(a: DVec3, b: DVec3, tol: f64) {
    let d = (a - b).abs().max_element();
    assert!(d <= tol, "vectors differ by {d:e}: {a} vs {b}");
}

/// Example 3 (and Ex. 4): finite rotations do not commute.
#[test]
fn example_3_finite_rotations_do_not_commute() {
    let a = passive_elementary(0, FRAC_PI_2);
    let b = passive_elementary(2, FRAC_PI_2);
    assert!(max_abs_diff(a * b, b * a) > 0.5);
    // The composite C = AB of Ex. 4 is applied as x″ = A(Bx).
    let x = DVec3::new(1.0, 2.0, 3.0);
    assert_vec_close((a * b) * x, a * (b * x), 1e-15);
}

/// Example 3, eq. (4): Σ_i a_ij a_ik = δ_jk for the matrix of Theorem 2.
#[test]
fn example_3_orthogonality_condition() {
    let a = EulerAngles::new(0.3, 1.1, -2.0).matrix();
    let r = rows(a);
    for j in 0..3 {
        for k in 0..3 {
            let sum: f64 = (0..3).map(|i| r[i][j] * r[i][k]).sum();
            let delta = if j == k { 1.0 } else { 0.0 };
            assert!((sum - delta).abs() < 1e-15, "j={j} k={k}: {sum}");
        }
    }
}

/// Example 5: the product of two orthogonal transformations is orthogonal.
#[test]
fn example_5_product_of_orthogonal_is_orthogonal() {
    let a = EulerAngles::new(0.4, 0.5, 0.6).matrix();
    let b = EulerAngles::new(-1.4, 2.5, 3.0).matrix();
    validate_rotation(a * b, 1e-14).unwrap();
}

/// Example 6 and Theorem 2: the inverse of an orthogonal matrix is its transpose.
#[test]
fn example_6_inverse_is_transpose() {
    let a = EulerAngles::new(1.0, 0.7, -0.2).matrix();
    assert_mat_close(a.inverse(), a.transpose(), 1e-15);
    assert_mat_close(a * a.transpose(), DMat3::IDENTITY, 1e-15);
}

/// Example 7: det of an orthogonal matrix is ±1; −1 (a reflection) is rejected as a rotation.
#[test]
fn example_7_determinant_is_plus_or_minus_one() {
    let a = EulerAngles::new(2.0, 0.1, 0.9).matrix();
    assert!((a.determinant() - 1.0).abs() < 1e-15);
    let reflection = from_rows([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]]);
    let r = a * reflection;
    assert!((r.determinant() + 1.0).abs() < 1e-15);
    assert!(matches!(
        validate_rotation(r, 1e-9),
        Err(OrthogonalityError::Improper { .. })
    ));
    let skewed = from_rows([[1.0, 0.1, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    assert!(matches!(
        validate_rotation(skewed, 1e-9),
        Err(OrthogonalityError::NotOrthogonal { .. })
    ));
}

/// Example 8: infinitesimal rotations I + ε have ε antisymmetric, (I + ε)⁻¹ = I − ε, and
/// commute to first order (the commutator is second order in ε).
#[test]
fn example_8_infinitesimal_rotations_commute_to_first_order() {
    for scale in [1e-2, 1e-3, 1e-4] {
        let e1 = infinitesimal(DVec3::new(1.0, -2.0, 0.5) * scale);
        let e2 = infinitesimal(DVec3::new(0.3, 0.7, -1.1) * scale);
        let eps = e1 - DMat3::IDENTITY;
        assert_mat_close(eps.transpose(), -eps, 0.0);
        // (I + ε)(I − ε) = I − ε², second order.
        let inv = DMat3::IDENTITY - eps;
        assert!(max_abs_diff(e1 * inv, DMat3::IDENTITY) <= 6.0 * scale * scale);
        let commutator = max_abs_diff(e1 * e2, e2 * e1);
        assert!(
            commutator <= 4.0 * scale * scale,
            "commutator {commutator:e} at {scale:e}"
        );
        assert!(commutator > 0.0);
        // The finite versions do not commute at first order either way: their difference is
        // second order too, but the rotations themselves differ from I at first order.
        assert!(max_abs_diff(e1, DMat3::IDENTITY) >= scale);
    }
}

/// Example 9: X = i + 4j + 2√3k in axes turned by π/3 about x is i + 5j − √3k, |X′| = √29.
#[test]
fn example_9_vector_in_rotated_axes() {
    let x = DVec3::new(1.0, 4.0, 2.0 * 3f64.sqrt());
    let c = passive_elementary(0, FRAC_PI_3);
    let s = 3f64.sqrt() / 2.0;
    assert_mat_close(
        c,
        from_rows([[1.0, 0.0, 0.0], [0.0, 0.5, s], [0.0, -s, 0.5]]),
        1e-15,
    );
    let x_new = c * x;
    assert_vec_close(x_new, DVec3::new(1.0, 5.0, -(3f64.sqrt())), 1e-14);
    assert!((x_new.length() - 29f64.sqrt()).abs() < 1e-14);
    assert!((x_new.length() - x.length()).abs() < 1e-14);
    // The same through the Euler-angle machinery: φ = 0, θ = π/3, ψ = 0.
    assert_mat_close(EulerAngles::new(0.0, FRAC_PI_3, 0.0).matrix(), c, 1e-15);
}

/// Theorem 2: A = B(ψ)C(θ)D(φ) written out, orthogonal, its inverse the transpose.
#[test]
fn theorem_2_euler_angle_matrix() {
    let (phi, theta, psi) = (0.7, 1.2, -0.4);
    let (sf, cf) = f64::sin_cos(phi);
    let (st, ct) = f64::sin_cos(theta);
    let (sp, cp) = f64::sin_cos(psi);
    let book = from_rows([
        [cp * cf - ct * sf * sp, cp * sf + ct * cf * sp, sp * st],
        [-sp * cf - ct * sf * cp, -sp * sf + ct * cf * cp, cp * st],
        [st * sf, -st * cf, ct],
    ]);
    let a = EulerAngles::new(phi, theta, psi).matrix();
    assert_mat_close(a, book, 1e-15);
    validate_rotation(a, 1e-14).unwrap();
    // D, C, B as the book writes them.
    assert_mat_close(
        passive_elementary(2, phi),
        from_rows([[cf, sf, 0.0], [-sf, cf, 0.0], [0.0, 0.0, 1.0]]),
        0.0,
    );
    assert_mat_close(
        passive_elementary(0, theta),
        from_rows([[1.0, 0.0, 0.0], [0.0, ct, st], [0.0, -st, ct]]),
        0.0,
    );
    // The inverse transformation body → space is Aᵀ; its columns are the body axes.
    let z_body_in_space = a.transpose() * DVec3::Z;
    assert_vec_close(z_body_in_space, DVec3::new(st * sf, -st * cf, ct), 1e-15);
}

/// Euler's theorem 1: A has the eigenvalue λ = 1; det(A − I) = 0; the axis is fixed.
#[test]
fn euler_theorem_eigenvalue_one() {
    let a = EulerAngles::new(0.9, 0.6, 2.1).matrix();
    assert!((a - DMat3::IDENTITY).determinant().abs() < 1e-15);
    let t = AxisAngle::from_matrix(a);
    let n = t.axis.unwrap();
    assert_vec_close(a * n, n, 1e-15);
    assert_mat_close(t.matrix(), a, 1e-15);
}

/// Example 10: trace A = 1 + 2cos χ and cos(χ/2) = cos((φ+ψ)/2)cos(θ/2) (in magnitude).
#[test]
fn example_10_trace_relation() {
    for &(phi, theta, psi) in &[
        (0.3, 0.4, 0.5),
        (2.0, 2.5, 1.0),
        (-1.0, 0.1, 3.0),
        (PI, 1.0, PI),
    ] {
        let e = EulerAngles::new(phi, theta, psi);
        let a = e.matrix();
        let chi = AxisAngle::from_matrix(a).angle;
        let trace = a.x_axis.x + a.y_axis.y + a.z_axis.z;
        assert!((trace - (1.0 + 2.0 * chi.cos())).abs() < 1e-14);
        let book = ((0.5 * (phi + psi)).cos() * (0.5 * theta).cos()).abs();
        assert!(((0.5 * chi).cos() - book).abs() < 1e-15);
    }
}

/// Example 16 (aliter): the same relation from Cayley–Klein: Re α = cos(χ/2) up to sign.
#[test]
fn example_16_trace_relation_from_cayley_klein() {
    let e = EulerAngles::new(1.3, 0.8, -0.6);
    let ck = CayleyKlein::from_euler_angles(e);
    // trace Q = α + δ = 2 cos((φ+ψ)/2) cos(θ/2); Q is similar to diag(e^{iχ/2}, e^{−iχ/2}).
    let trace_q = ck.alpha + ck.delta;
    let book = 2.0 * (0.5 * (e.phi + e.psi)).cos() * (0.5 * e.theta).cos();
    assert!((trace_q - Complex64::new(book, 0.0)).norm() < 1e-15);
    let chi = AxisAngle::from_matrix(e.matrix()).angle;
    assert!(((0.5 * chi).cos() - (0.5 * book).abs()).abs() < 1e-15);
}

/// Example 13: ω in body axes from the Euler rates, checked against dA/dt = −[ω]× A.
#[test]
fn example_13_body_angular_velocity() {
    let a0 = EulerAngles::new(0.4, 0.9, -1.3);
    let rates = EulerRates::new(0.7, -0.3, 1.9);
    let w = body_omega(a0, rates);
    let (st, ct) = a0.theta.sin_cos();
    let (sp, cp) = a0.psi.sin_cos();
    let book = DVec3::new(
        rates.phi_dot * st * sp + rates.theta_dot * cp,
        rates.phi_dot * st * cp - rates.theta_dot * sp,
        rates.phi_dot * ct + rates.psi_dot,
    );
    assert_vec_close(w, book, 1e-15);
    // Independent check: central difference of A(t) along the rates.
    let h = 1e-5;
    let at = |t: f64| {
        EulerAngles::new(
            a0.phi + rates.phi_dot * t,
            a0.theta + rates.theta_dot * t,
            a0.psi + rates.psi_dot * t,
        )
        .matrix()
    };
    let a_dot = (at(h) - at(-h)) * (0.5 / h);
    // For the passive A: dA/dt = −[ω_body]× A.
    let w_cross = -(a_dot * at(0.0).transpose());
    let from_derivative = DVec3::new(w_cross.y_axis.z, w_cross.z_axis.x, w_cross.x_axis.y);
    assert_vec_close(from_derivative, w, 1e-9);
}

/// Exercise 1: ω in space axes, which is Aᵀ ω_body.
#[test]
fn exercise_1_space_angular_velocity() {
    let a0 = EulerAngles::new(-0.8, 2.2, 0.35);
    let rates = EulerRates::new(-1.1, 0.45, 0.6);
    let w = space_omega(a0, rates);
    let (st, ct) = a0.theta.sin_cos();
    let (sf, cf) = a0.phi.sin_cos();
    let book = DVec3::new(
        rates.theta_dot * cf + rates.psi_dot * st * sf,
        rates.theta_dot * sf - rates.psi_dot * st * cf,
        rates.psi_dot * ct + rates.phi_dot,
    );
    assert_vec_close(w, book, 1e-15);
    assert_vec_close(a0.matrix().transpose() * body_omega(a0, rates), w, 1e-15);
    // And back: rates from ω in either frame; undefined where sin θ = 0.
    let back = rates_from_space_omega(a0, w).unwrap();
    assert!((back.phi_dot - rates.phi_dot).abs() < 1e-14);
    assert!((back.theta_dot - rates.theta_dot).abs() < 1e-14);
    assert!((back.psi_dot - rates.psi_dot).abs() < 1e-14);
    let locked = EulerAngles::new(0.2, 0.0, 0.1);
    assert!(matches!(
        rates_from_body_omega(locked, w),
        Err(RotationError::SingularRates { .. })
    ));
    assert!(matches!(
        rates_from_space_omega(locked, w),
        Err(RotationError::SingularRates { .. })
    ));
}

/// Example 17: Q = [[cos θ/2, i sin θ/2], [i sin θ/2, cos θ/2]] gives the real matrix C(θ).
#[test]
fn example_17_su2_to_rotation_about_x() {
    let theta: f64 = 0.83;
    let (s, c) = (0.5 * theta).sin_cos();
    let q = [
        [Complex64::new(c, 0.0), Complex64::new(0.0, s)],
        [Complex64::new(0.0, s), Complex64::new(c, 0.0)],
    ];
    let ck = CayleyKlein::from_su2(q, 1e-12).unwrap();
    let (st, ct) = theta.sin_cos();
    let book = from_rows([[1.0, 0.0, 0.0], [0.0, ct, st], [0.0, -st, ct]]);
    assert_mat_close(ck.matrix(), book, 1e-15);
    // The same Q from Euler angles (0, θ, 0).
    let from_angles = CayleyKlein::from_euler_angles(EulerAngles::new(0.0, theta, 0.0));
    assert!(
        (from_angles.beta - q[0][1]).norm() < 1e-16 && (from_angles.alpha - q[0][0]).norm() < 1e-16
    );
}

/// Exercises 2 and 3: Q = diag(e^{iφ/2}, e^{−iφ/2}) gives D(φ); with ψ, B(ψ).
#[test]
fn exercises_2_and_3_diagonal_su2() {
    for angle in [0.6f64, -2.4, PI] {
        let q = [
            [
                Complex64::from_polar(1.0, 0.5 * angle),
                Complex64::new(0.0, 0.0),
            ],
            [
                Complex64::new(0.0, 0.0),
                Complex64::from_polar(1.0, -0.5 * angle),
            ],
        ];
        let ck = CayleyKlein::from_su2(q, 1e-12).unwrap();
        let (s, c) = angle.sin_cos();
        let d = from_rows([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]);
        assert_mat_close(ck.matrix(), d, 1e-15);
        assert_mat_close(
            ck.matrix(),
            EulerAngles::new(angle, 0.0, 0.0).matrix(),
            1e-15,
        );
        assert_mat_close(
            ck.matrix(),
            EulerAngles::new(0.0, 0.0, angle).matrix(),
            1e-15,
        );
    }
    let not_unitary = [
        [Complex64::new(2.0, 0.0), Complex64::new(0.0, 0.0)],
        [Complex64::new(0.0, 0.0), Complex64::new(0.5, 0.0)],
    ];
    assert!(CayleyKlein::from_su2(not_unitary, 1e-9).is_err());
}

/// Theorem 8: Euler parameters from the angles, and α* = δ, β* = −γ.
#[test]
fn theorem_8_euler_parameters_and_cayley_klein() {
    let e = EulerAngles::new(1.1, 0.7, 0.3);
    let p = e.euler_parameters();
    let (sh, ch) = (0.35f64).sin_cos();
    assert!((p.e0 - ch * 0.7f64.cos()).abs() < 1e-15);
    assert!((p.e1 - sh * 0.4f64.cos()).abs() < 1e-15);
    assert!((p.e2 - sh * 0.4f64.sin()).abs() < 1e-15);
    assert!((p.e3 - ch * 0.7f64.sin()).abs() < 1e-15);
    assert_mat_close(p.matrix(), e.matrix(), 1e-15);
    let ck = CayleyKlein::from_euler_parameters(p);
    assert!((ck.alpha.conj() - ck.delta).norm() < 1e-16);
    assert!((ck.beta.conj() + ck.gamma).norm() < 1e-16);
    let direct = CayleyKlein::from_euler_angles(e);
    for (x, y) in [
        (ck.alpha, direct.alpha),
        (ck.beta, direct.beta),
        (ck.gamma, direct.gamma),
        (ck.delta, direct.delta),
    ] {
        assert!((x - y).norm() < 1e-15);
    }
    assert_mat_close(ck.matrix(), e.matrix(), 1e-15);
}

/// Gimbal lock: θ = 0 keeps φ + ψ in φ; θ = π keeps φ − ψ.
#[test]
fn gimbal_lock_is_resolved_deterministically() {
    let c = Convention::TEXTBOOK;
    let d = c.decompose(EulerAngles::new(0.5, 0.0, 0.7).matrix());
    assert!(d.gimbal_lock);
    assert_eq!(d.angles.psi, 0.0);
    assert!((d.angles.phi - 1.2).abs() < 1e-15 && d.angles.theta == 0.0);
    assert!(d.line_of_nodes(c).is_none());
    let d = c.decompose(EulerAngles::new(0.5, PI, 0.7).matrix());
    assert!(d.gimbal_lock);
    assert_eq!(d.angles.psi, 0.0);
    assert!((d.angles.phi - (0.5 - 0.7)).abs() < 1e-15, "{:?}", d.angles);
    assert!((d.angles.theta - PI).abs() < 1e-15);
    // The line of nodes from the angles is (cos φ, sin φ, 0).
    let e = EulerAngles::new(0.9, 0.4, 0.1);
    assert_vec_close(
        c.decompose(e.matrix()).line_of_nodes(c).unwrap(),
        DVec3::new(0.9f64.cos(), 0.9f64.sin(), 0.0),
        1e-15,
    );
}
