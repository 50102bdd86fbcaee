//! `rotviz simulate`: the state at every frame time, as CSV or JSON.

use std::f64::consts::{PI, TAU};
use std::io::{self, Write};

use serde_json::json;

use crate::dynamics::{Motion, State};
use crate::rotation::rows;
use crate::scene::{MotionSpec, Scene};

/// The CSV header; a contract with users' scripts.
pub const CSV_HEADER: &str = "t,phi,theta,psi,omega_x,omega_y,omega_z,L_x,L_y,L_z,energy,a11,a12,a13,a21,a22,a23,a31,a32,a33";

/// Frame states in order, with φ and ψ made continuous in time (no jumps of 2π).
pub struct FrameStates<'a> {
    scene: &'a Scene,
    motion: &'a Motion,
    /// Times of the caller's own, in order; `None`: the scene's frame times.
    times: Option<Vec<f64>>,
    next: u64,
    previous: Option<(f64, f64)>,
    unwrap: bool,
}

impl<'a> FrameStates<'a> {
    /// The states of `motion` at the frame times of `scene`.
    pub fn new(scene: &'a Scene, motion: &'a Motion) -> Self {
        // Prescribed motions carry their own continuous angles.
        let unwrap = !matches!(
            scene.motion,
            MotionSpec::EulerSweep { .. } | MotionSpec::EulerRates { .. }
        );
        Self {
            scene,
            motion,
            times: None,
            next: 0,
            previous: None,
            unwrap,
        }
    }

    /// The states at `times` instead of the frame times: checked with [`check_times`].
    pub fn at_times(scene: &'a Scene, motion: &'a Motion, times: Vec<f64>) -> Self {
        Self {
            times: Some(times),
            ..Self::new(scene, motion)
        }
    }
}

/// `times` for [`FrameStates::at_times`]: finite, within the scene's duration, in order (φ and
/// ψ are made continuous from one to the next), at most the scene's frame limit.
pub fn check_times(scene: &Scene, times: &[f64]) -> Result<(), String> {
    let max = scene.limits.max_frames;
    if times.len() as u64 > max {
        return Err(format!(
            "{} times are over the limit of {max} (output.max_frames)",
            times.len()
        ));
    }
    for (i, &t) in times.iter().enumerate() {
        if !(t.is_finite() && (0.0..=scene.duration).contains(&t)) {
            return Err(format!(
                "times[{i}] = {}: the times must be within the scene's duration, 0 to {} s",
                crate::text::short_number(t),
                scene.duration
            ));
        }
        if i > 0 && t < times[i - 1] {
            return Err(format!(
                "times[{i}] = {} comes before times[{}] = {}: give the times in order",
                crate::text::short_number(t),
                i - 1,
                crate::text::short_number(times[i - 1])
            ));
        }
    }
    Ok(())
}

/// The multiple of 2π that brings `angle` closest to `reference`.
fn nearest(angle: f64, reference: f64) -> f64 {
    angle + TAU * ((reference - angle + PI) / TAU).floor()
}

impl Iterator for FrameStates<'_> {
    type Item = State;

    fn next(&mut self) -> Option<State> {
        let t = match &self.times {
            Some(times) => *times.get(self.next as usize)?,
            None if self.next >= self.scene.frame_count => return None,
            None => self.scene.frame_time(self.next),
        };
        let mut state = self.motion.state(t);
        self.next += 1;
        if self.unwrap {
            if let Some((phi, psi)) = self.previous {
                state.euler.phi = nearest(state.euler.phi, phi);
                state.euler.psi = nearest(state.euler.psi, psi);
            }
            self.previous = Some((state.euler.phi, state.euler.psi));
        }
        Some(state)
    }
}

fn fields(s: &State) -> [f64; 20] {
    let a = rows(s.orientation);
    let (w, l) = (s.omega, s.angular_momentum);
    [
        s.t,
        s.euler.phi,
        s.euler.theta,
        s.euler.psi,
        w.x,
        w.y,
        w.z,
        l.x,
        l.y,
        l.z,
        s.energy,
        a[0][0],
        a[0][1],
        a[0][2],
        a[1][0],
        a[1][1],
        a[1][2],
        a[2][0],
        a[2][1],
        a[2][2],
    ]
}

/// Writes one CSV row per frame (shortest round-trip number formatting).
pub fn write_csv(scene: &Scene, motion: &Motion, out: &mut dyn Write) -> io::Result<()> {
    write_csv_rows(FrameStates::new(scene, motion), out)
}

/// Writes one CSV row per state of `states` (frame times, or the caller's own).
pub fn write_csv_rows(states: FrameStates<'_>, out: &mut dyn Write) -> io::Result<()> {
    writeln!(out, "{CSV_HEADER}")?;
    for state in states {
        let row: Vec<String> = fields(&state).iter().map(|v| format!("{v:?}")).collect();
        writeln!(out, "{}", row.join(","))?;
    }
    Ok(())
}

/// Writes one JSON object: a header (principal moments, invariants, period) and the frames.
pub fn write_json(scene: &Scene, motion: &Motion, out: &mut dyn Write) -> io::Result<()> {
    let first = motion.state(0.0);
    let conserved: &[&str] = match &scene.motion {
        MotionSpec::TorqueFree { .. } => &["energy", "angular_momentum"],
        MotionSpec::HeavyTop { .. } => &["energy", "angular_momentum_z"],
        // No applied torque: the free body's two, or with gravity about a pivot the top's.
        MotionSpec::RigidBody {
            torque,
            damping,
            impulses,
            gravity,
            pivot,
            ..
        } if *torque == glam::DVec3::ZERO && *damping == 0.0 && impulses.is_empty() => {
            if pivot.is_some() && *gravity != 0.0 {
                &["energy", "angular_momentum_z"]
            } else {
                &["energy", "angular_momentum"]
            }
        }
        _ => &[],
    };
    let header = json!({
        "name": scene.name,
        "motion": scene.motion.kind().name(),
        "principal_moments": motion.moments().to_array(),
        "invariants": {
            "energy": first.energy,
            "angular_momentum": first.angular_momentum.to_array(),
            "angular_momentum_magnitude": first.angular_momentum.length(),
            "conserved": conserved,
        },
        "period": motion.period(),
        "fps": scene.output.fps,
        "duration": scene.duration,
        "frame_count": scene.frame_count,
    });
    // Streamed frame by frame, so memory does not grow with the run.
    let header = header.to_string();
    write!(out, "{{\"header\":{header},\"frames\":[")?;
    let keys: Vec<&str> = CSV_HEADER.split(',').collect();
    for (k, state) in FrameStates::new(scene, motion).enumerate() {
        let object: serde_json::Map<String, serde_json::Value> = keys
            .iter()
            .zip(fields(&state))
            .map(|(key, v)| (key.to_string(), json!(v)))
            .collect();
        if k > 0 {
            out.write_all(b",")?;
        }
        serde_json::to_writer(&mut *out, &object)?;
    }
    writeln!(out, "]}}")
}

/// The body's mass properties as `rotviz inertia --json` prints them: model axes, the tensor
/// about the fixed point with the chapter's signs (`I_xy = −Σ m x y`), the principal moments
/// ascending with their axes as rows (right-handed), and the body axes x′ y′ z′ the figure and
/// the motion use (principal, as near the model axes as the body allows) with their moments.
pub fn inertia_json(scene: &Scene) -> serde_json::Value {
    let i = &scene.body.inertia;
    let rows = |m: glam::DMat3| -> Vec<[f64; 3]> { (0..3).map(|r| m.row(r).to_array()).collect() };
    let (ascending, axes) = i.frame.ascending();
    json!({
        "name": scene.name,
        "mass": i.mass,
        "center_of_mass": i.center_of_mass.to_array(),
        "fixed_point": i.fixed_point.to_array(),
        "inertia_at_fixed_point": rows(i.inertia_at_fixed_point),
        "principal_moments": ascending.to_array(),
        "principal_axes": axes.map(|a| a.to_array()),
        "body_axes": rows(i.frame.axes),
        "body_moments": scene.body.moments.to_array(),
    })
}

/// The same, for people.
pub fn inertia_text(scene: &Scene) -> String {
    use std::fmt::Write as _;
    let i = &scene.body.inertia;
    let v = |x: glam::DVec3| format!("[{:>12.6e}, {:>12.6e}, {:>12.6e}]", x.x, x.y, x.z);
    let (ascending, axes) = i.frame.ascending();
    let mut out = String::new();
    let _ = writeln!(out, "{} (model axes)", scene.name);
    let _ = writeln!(out, "mass                  {:.6e}", i.mass);
    let _ = writeln!(out, "centre of mass        {}", v(i.center_of_mass));
    let _ = writeln!(out, "fixed point           {}", v(i.fixed_point));
    let _ = writeln!(
        out,
        "inertia tensor there  {}",
        v(i.inertia_at_fixed_point.row(0))
    );
    let _ = writeln!(
        out,
        "  (I_xy = −Σ m x y)   {}",
        v(i.inertia_at_fixed_point.row(1))
    );
    let _ = writeln!(
        out,
        "                      {}",
        v(i.inertia_at_fixed_point.row(2))
    );
    for (k, name) in ["I1", "I2", "I3"].iter().enumerate() {
        let _ = writeln!(
            out,
            "principal {name}          {:.6e}  along {}",
            ascending[k],
            v(axes[k])
        );
    }
    for (k, name) in ["x′", "y′", "z′"].iter().enumerate() {
        let _ = writeln!(
            out,
            "body axis {name}          {}  moment {:.6e}",
            v(i.frame.axes.row(k)),
            scene.body.moments[k]
        );
    }
    out
}
