//! `cargo bench --bench dynamics`: time 10⁶ frame states of each motion (median of 5 runs).
//! A benchmark, not a test: it asserts nothing about time.

use std::hint::black_box;
use std::time::Instant;

use rotviz_core::dynamics::{HeavyTop, Motion};
use rotviz_core::scene::preset;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn time_states(name: &str, motion: &Motion, duration: f64, count: usize) {
    let runs: Vec<f64> = (0..5)
        .map(|_| {
            let start = Instant::now();
            let mut acc = 0.0;
            for k in 0..count {
                let s = motion.state(duration * k as f64 / count as f64);
                acc += s.orientation.x_axis.x + s.omega.z;
            }
            black_box(acc);
            start.elapsed().as_secs_f64()
        })
        .collect();
    let m = median(runs);
    println!(
        "{name:<20} {count} frame states: median {m:.3} s ({:.0} ns/state)",
        m / count as f64 * 1e9
    );
}

fn main() {
    const N: usize = 1_000_000;
    for name in [
        "euler-sweep",
        "ex14-symmetric-box",
        "tennis-racket",
        "heavy-top",
        "gyroscope",
        "kovalevskaya-top",
        "satellite-spin-up",
    ] {
        let scene = preset(name).unwrap();
        let build = Instant::now();
        let motion = scene.build_motion().unwrap();
        let built = build.elapsed().as_secs_f64();
        if let Motion::HeavyTop(top) = &motion {
            // 10⁶ integration steps: the same top over a longer time.
            let duration = N as f64 * top.step();
            let (w0, a0) = top.omega_orientation(0.0);
            let runs: Vec<f64> = (0..5)
                .map(|_| {
                    let start = Instant::now();
                    black_box(HeavyTop::new(top.parameters(), a0, w0, duration).unwrap());
                    start.elapsed().as_secs_f64()
                })
                .collect();
            println!(
                "{name:<20} {N} RK4 integration steps: median {:.3} s (scene build {built:.3} s)",
                median(runs)
            );
        }
        if let Motion::RigidBody(body) = &motion {
            // The adaptive Gauss–Legendre integration itself: accepted steps a second.
            let runs: Vec<f64> = (0..5)
                .map(|_| {
                    let start = Instant::now();
                    black_box(scene.build_motion().unwrap());
                    start.elapsed().as_secs_f64()
                })
                .collect();
            let m = median(runs);
            println!(
                "{name:<20} {} Gauss–Legendre steps for {} s: median {m:.4} s ({:.0} steps/s)",
                body.steps(),
                scene.duration,
                body.steps() as f64 / m
            );
        }
        time_states(name, &motion, scene.duration, N);
    }
}
