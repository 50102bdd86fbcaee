//! Euler's equations with torque (the `rigid_body` motion's integrator) keep the integrals of
//! conservative motions over 100 periods: the asymmetric free body (its exact path switched
//! off), Lagrange's top and Kovalevskaya's top, whose fourth integral is quartic.

use glam::{DMat3, DVec3};
use rotviz_core::dynamics::{RigidBody, TorqueFree, Torques};
use rotviz_core::rotation::EulerAngles;

/// The largest relative change of each integral over `samples` instants of [0, duration].
fn drift(
    body: &RigidBody,
    duration: f64,
    samples: usize,
    integrals: &dyn Fn(DVec3, DMat3) -> Vec<f64>,
) -> Vec<f64> {
    let (w0, a0) = body.omega_orientation(0.0);
    let first = integrals(w0, a0);
    let mut worst = vec![0.0f64; first.len()];
    for k in 1..=samples {
        let (w, a) = body.omega_orientation(duration * k as f64 / samples as f64);
        for (i, value) in integrals(w, a).into_iter().enumerate() {
            let scale = first[i].abs().max(1e-300);
            worst[i] = worst[i].max((value - first[i]).abs() / scale);
        }
    }
    worst
}

fn report(name: &str, body: &RigidBody, duration: f64, worst: &[f64], names: &[&str]) {
    let figures: Vec<String> = names
        .iter()
        .zip(worst)
        .map(|(n, w)| format!("{n} {w:.1e}"))
        .collect();
    eprintln!(
        "{name}: {} steps for {duration:.1} s; relative drift: {}",
        body.steps(),
        figures.join(", ")
    );
}

#[test]
fn the_free_asymmetric_body_keeps_energy_and_momentum_over_100_periods() {
    let moments = DVec3::new(1.0, 2.0, 3.0);
    let initial = EulerAngles::new(0.2, 0.7, 0.1).matrix();
    let omega = DVec3::new(0.9, 0.3, 1.5);
    let period = TorqueFree::new(moments, initial, omega)
        .omega_period()
        .unwrap();
    let duration = 100.0 * period;
    let body = RigidBody::new(
        moments,
        Torques::default(),
        initial,
        omega,
        &[],
        duration,
        10_000_000,
    )
    .unwrap();
    let worst = drift(&body, duration, 2000, &|w, a| {
        let l = a.transpose() * (moments * w);
        vec![0.5 * w.dot(moments * w), l.x, l.y, l.z, l.length()]
    });
    report(
        "free body",
        &body,
        duration,
        &worst,
        &["T", "Lx", "Ly", "Lz", "|L|"],
    );
    assert!(worst.iter().all(|w| *w < 1e-10), "{worst:?}");
}

#[test]
fn lagranges_top_keeps_energy_and_both_momenta_over_100_turns() {
    let (mass, g, l) = (1.0, 9.81, 0.4);
    let moments = DVec3::new(0.8, 0.8, 0.3);
    let torques = Torques {
        gravity: g,
        mass,
        center_of_mass: DVec3::Z * l,
        ..Torques::default()
    };
    let initial = EulerAngles::new(0.0, 0.6, 0.0).matrix();
    let omega = DVec3::new(0.5, 0.0, 18.0);
    let duration = 100.0 * std::f64::consts::TAU / omega.length();
    let body = RigidBody::new(moments, torques, initial, omega, &[], duration, 10_000_000).unwrap();
    let worst = drift(&body, duration, 2000, &|w, a| {
        let up = a * DVec3::Z; // the vertical in body axes
        let energy = 0.5 * w.dot(moments * w) + mass * g * l * up.z;
        vec![energy, (moments * w).dot(up), moments.z * w.z]
    });
    report("Lagrange top", &body, duration, &worst, &["E", "L·ẑ", "L₃"]);
    assert!(worst.iter().all(|w| *w < 1e-10), "{worst:?}");
}

#[test]
fn kovalevskayas_top_keeps_its_four_integrals_over_100_turns() {
    // I₁ = I₂ = 2 I₃, the centre of mass in the equatorial plane along x′ at x₀.
    let (mass, g, x0, i3) = (1.0, 9.81, 0.1, 0.05);
    let moments = DVec3::new(2.0 * i3, 2.0 * i3, i3);
    let torques = Torques {
        gravity: g,
        mass,
        center_of_mass: DVec3::X * x0,
        ..Torques::default()
    };
    let initial = EulerAngles::new(0.3, 1.0, 0.5).matrix();
    let omega = DVec3::new(1.0, -2.0, 7.0);
    let duration = 100.0 * std::f64::consts::TAU / omega.length();
    let body = RigidBody::new(moments, torques, initial, omega, &[], duration, 10_000_000).unwrap();
    let c = mass * g * x0 / i3;
    let worst = drift(&body, duration, 2000, &|w, a| {
        // γ: the upward vertical in body axes. With it the torque is M g x₀ (0, γ₃, −γ₂) and
        // ξ = p + iq, ζ = γ₁ + iγ₂ obey d(ξ² − cζ)/dt = −ir(ξ² − cζ): |ξ² − cζ|² is constant.
        let gamma = a * DVec3::Z;
        let energy = 0.5 * w.dot(moments * w) + mass * g * x0 * gamma.x;
        let area = (moments * w).dot(gamma);
        let (p, q) = (w.x, w.y);
        let k = (p * p - q * q - c * gamma.x).powi(2) + (2.0 * p * q - c * gamma.y).powi(2);
        vec![energy, area, gamma.length(), k]
    });
    report(
        "Kovalevskaya top",
        &body,
        duration,
        &worst,
        &["E", "L·γ", "|γ|", "K"],
    );
    assert!(worst.iter().all(|w| *w < 1e-10), "{worst:?}");
}
