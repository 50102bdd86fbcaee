//! The Euler-angle construction: the line of nodes, the intermediate axes and the φ, θ, ψ arcs
//! (Theorem 2), and Euler's theorem's single rotation χ about its axis.

use glam::{DVec3, Vec3};

use super::*;
use crate::dynamics::{Motion, State};
use crate::figure::frame::*;
use crate::rotation::{EulerAngles, elementary, rates_from_body_omega};
use crate::scene::{Element, MotionSpec};

// The arcs' radii, as fractions of a body axis (1.3 × the body's reach + 0.15, so the reach
// is at most 0.77 of it): φ and θ beyond the body's reach, ψ beyond its extent in its own
// x′y′ plane for the usual boxes, so that they and their labels are seen rather than hidden
// inside the body; apart from one another (φ in xy and ψ in x′y′ coincide at θ = 0); short of
// the axes' tips and their labels.
const ARC_PSI: f64 = 0.7;
const ARC_PHI: f64 = 0.8;
const ARC_THETA: f64 = 0.9;
const ARC_CHI: f64 = 0.8;
const ARC_TURN: f64 = 0.85;
/// The width of ω's component arrows (pixels at 720p): between the space axes' and ω's.
const COMPONENT_WIDTH: f32 = 2.6;

impl Figure {
    /// Line of nodes, angle arcs, intermediate axes and Euler's axis, as the motion has them.
    pub(super) fn euler_construction(
        &self,
        state: &State,
        motion: &Motion,
        t: f64,
        lines: &mut Vec<Line>,
        labels: &mut Vec<Label>,
    ) {
        let s = &self.spec;
        let (angles, single_rotation) = match (&self.motion_type, motion) {
            (MotionSpec::EulerTheorem { .. }, Motion::EulerTheorem { theorem, .. }) => {
                let single = theorem.single_rotation(t);
                (if single { None } else { Some(state.euler) }, single)
            }
            _ => (Some(state.euler), false),
        };
        let e: EulerAngles = angles.unwrap_or(state.euler);
        let nodes = e.line_of_nodes();
        let sweep_started = e.phi.abs() > 1e-9 || e.theta.abs() > 1e-9;
        if s.line_of_nodes && angles.is_some() && sweep_started {
            let r = self.space_axis * 1.05;
            let look = self.look(Element::LineOfNodes, "N");
            lines.push(Line {
                points: vec![v(-nodes * r * 0.55), v(nodes * r)],
                color: look.color,
                width: look.width,
                dash: look.dash.or(Some(Dash { on: 10.0, off: 6.0 })),
                hidden: self.hidden(0.6),
                arrow: None,
            });
            self.label_as(labels, nodes * r, &look, self.beyond(nodes, 3.0), LINE);
        }
        if s.angle_arcs && angles.is_some() {
            self.angle_arcs(e, nodes, lines, labels);
        }
        if s.intermediate_axes && angles.is_some() {
            let first = elementary(2, e.phi);
            let second = first * elementary(0, e.theta);
            for (frame, names) in [(first, ["x₁", "y₁", "z₁"]), (second, ["x₂", "y₂", "z₂"])]
            {
                for (i, name) in names.iter().enumerate() {
                    let look = self.look(Element::Intermediate, name);
                    let tip = frame * DVec3::AXES[i] * (0.85 * self.body_axis);
                    lines.push(Line {
                        points: vec![Vec3::ZERO, v(tip)],
                        color: look.color,
                        width: look.width,
                        dash: look.dash,
                        hidden: self.hidden(0.5),
                        arrow: None,
                    });
                    self.label_as(labels, tip, &look, self.beyond(tip, 2.0), INTERMEDIATE);
                }
            }
        }
        if s.euler_axis {
            self.euler_axis(motion, t, single_rotation, lines, labels);
        }
    }

    /// The arcs of φ (about z, from x), θ (about N, from z) and ψ (about z′, from N).
    fn angle_arcs(
        &self,
        e: EulerAngles,
        nodes: DVec3,
        lines: &mut Vec<Line>,
        labels: &mut Vec<Label>,
    ) {
        let min = 0.5f64.to_radians();
        if e.phi.abs() > min {
            let look = self.look(Element::Phi, "φ");
            let r = ARC_PHI * self.body_axis;
            lines.push(self.arc(DVec3::Z, DVec3::X, e.phi, r, &look));
            let mid = rotate(DVec3::X, DVec3::Z, 0.5 * e.phi) * r;
            self.label_as(labels, mid, &look, self.beyond(mid, 1.0), ARC);
        }
        if e.theta.abs() > min {
            let look = self.look(Element::Theta, "θ");
            let r = ARC_THETA * self.body_axis;
            lines.push(self.arc(nodes, DVec3::Z, e.theta, r, &look));
            let mid = rotate(DVec3::Z, nodes, 0.5 * e.theta) * r;
            self.label_as(labels, mid, &look, self.beyond(mid, 1.0), ARC);
        }
        if e.psi.abs() > min {
            let look = self.look(Element::Psi, "ψ");
            let z_body = e.matrix().row(2);
            let r = ARC_PSI * self.body_axis;
            lines.push(self.arc(z_body, nodes, e.psi, r, &look));
            let mid = rotate(nodes, z_body, 0.5 * e.psi) * r;
            self.label_as(labels, mid, &look, self.beyond(mid, 1.0), ARC);
        }
    }

    /// Euler's axis n of the single rotation, χ beside it and, during the rotation, the turn
    /// so far as an arc about n.
    fn euler_axis(
        &self,
        motion: &Motion,
        t: f64,
        single_rotation: bool,
        lines: &mut Vec<Line>,
        labels: &mut Vec<Label>,
    ) {
        if let Motion::EulerTheorem { theorem, .. } = motion
            && let Some(n) = theorem.axis.axis
        {
            let r = self.space_axis;
            let look = self.look(Element::EulerAxis, "n");
            lines.push(Line {
                points: vec![v(-n * r * 0.6), v(n * r)],
                color: look.color,
                width: look.width,
                dash: look.dash.or(Some(Dash { on: 14.0, off: 5.0 })),
                hidden: self.hidden(0.6),
                arrow: None,
            });
            let chi = theorem.axis.angle.to_degrees();
            let at_tip = self.beyond(n, 3.0);
            self.label_as(labels, n * r, &look, at_tip, LINE);
            // χ beside the axis just below n's tip, on the right of it as it is drawn (clear of
            // the θ arc, which lies further in).
            let chi_look = self.look(Element::Chi, &format!("χ = {chi:.1}°"));
            let size = chi_look.label_size;
            let text = chi_look.label.clone().unwrap_or_default();
            let along = glam::Vec2::from(self.beyond(n, 0.0)).normalize_or(glam::Vec2::Y);
            let side = if along.perp().x >= 0.0 {
                along.perp()
            } else {
                -along.perp()
            };
            let beside = side * (0.3 * size * text.chars().count() as f32 + 8.0);
            self.label_as(labels, n * (0.95 * r), &chi_look, beside.into(), NOTE);
            if single_rotation {
                // The turn so far, as an arc about n, in χ's colour.
                let so_far = theorem_progress(motion, t);
                let perp = any_perpendicular(n);
                if so_far.abs() > 1e-3 {
                    let arc = Look {
                        width: self.width(1.8),
                        ..chi_look
                    };
                    lines.push(self.arc(n, perp, so_far, ARC_CHI * self.body_axis, &arc));
                }
            }
        }
    }

    /// `figure.turn_arrows`: each finite rotation of a `rotations` motion begun by t as a
    /// curved arrow about its axis (in space; a body axis as the body had turned it), as far as
    /// it has turned (whole once done), at the arcs' distance and facing the viewer, numbered
    /// in order so that "x then y" reads apart from "y then x".
    pub(super) fn turn_arrows(
        &self,
        motion: &Motion,
        t: f64,
        lines: &mut Vec<Line>,
        labels: &mut Vec<Label>,
    ) {
        let Motion::Rotations { steps, .. } = motion else {
            return;
        };
        let toward_eye = (self.camera.eye - self.camera.target)
            .normalize()
            .as_dvec3();
        let r = ARC_TURN * self.body_axis;
        for (i, (axis, turned)) in steps.turns(t).into_iter().enumerate() {
            if turned.abs() < 1e-3 {
                continue;
            }
            // Centred on the side of the axis that faces the eye.
            let facing =
                (toward_eye - axis * toward_eye.dot(axis)).normalize_or(any_perpendicular(axis));
            let from = rotate(facing, axis, -0.5 * turned);
            let number = (i + 1).to_string();
            let base = self.look(Element::Chi, &number);
            let look = Look {
                width: self.width(2.0),
                ..base
            };
            lines.push(self.arc(axis, from, turned, r, &look));
            let mid = rotate(from, axis, 0.5 * turned) * r;
            self.label_as(labels, mid, &look, self.beyond(mid, 1.0), ARC);
        }
    }

    /// The Euler angular velocity construction (`figure.omega_components`): ω = φ̇ ẑ + θ̇ N̂ +
    /// ψ̇ ẑ′, three arrows tip to tail along z, the line of nodes and z′ (each in that
    /// direction's colour, labelled φ̇, θ̇, ψ̇), at ω's scale, so that the last ends at ω's tip.
    /// Nothing at gimbal lock (sin θ ≈ 0), where φ̇ and ψ̇ are not defined one by one.
    pub(super) fn omega_components(
        &self,
        state: &State,
        lines: &mut Vec<Line>,
        labels: &mut Vec<Label>,
    ) {
        let Some(parts) = omega_parts(state) else {
            return;
        };
        let scale = self.omega_scale;
        let mut from = DVec3::ZERO;
        for (element, name, part) in parts {
            let to = from + part * scale;
            // A rate too small to draw as an arrow (a head longer than the shaft) is left out.
            if (to - from).length() < 0.08 * self.body_axis {
                from = to;
                continue;
            }
            let base = self.look(element, name);
            // The direction's colour and label size; the rate's own name (a label given to z,
            // N or z′ names that direction, not this part of ω).
            let look = Look {
                width: self.width(COMPONENT_WIDTH),
                dash: None,
                label: base.label.is_some().then(|| self.built_in_label(name)),
                ..base
            };
            lines.push(self.arrow_line(from, to, &look, 0.8));
            let mid = 0.5 * (from + to);
            let beside = glam::Vec2::from(self.beyond(to - from, 0.0))
                .perp()
                .normalize_or(glam::Vec2::Y)
                * (0.8 * look.label_size + 4.0);
            self.label_as(labels, mid, &look, beside.into(), VECTOR);
            from = to;
        }
    }
}

/// ω = φ̇ ẑ + θ̇ N̂ + ψ̇ ẑ′ (rad/s, in space), each part with the element whose colour it takes
/// and its label; `None` at gimbal lock (sin θ ≈ 0), where the rates are not defined one by one.
fn omega_parts(state: &State) -> Option<[(Element, &'static str, DVec3); 3]> {
    let e = state.euler;
    let rates = rates_from_body_omega(e, state.omega).ok()?;
    Some([
        (Element::SpaceZ, "φ\u{307}", DVec3::Z * rates.phi_dot),
        (
            Element::LineOfNodes,
            "θ\u{307}",
            e.line_of_nodes() * rates.theta_dot,
        ),
        (
            Element::BodyZ,
            "ψ\u{307}",
            e.matrix().row(2) * rates.psi_dot,
        ),
    ])
}

/// How far the single rotation of Euler's theorem has turned at t.
fn theorem_progress(motion: &Motion, t: f64) -> f64 {
    if let Motion::EulerTheorem { theorem, .. } = motion {
        let half = theorem.sweep.duration;
        let (f, _) = theorem.sweep.easing.eval((t - half) / half);
        return theorem.axis.angle * f;
    }
    0.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;

    /// The heavy top's precession, nutation and spin as the chapter adds them (Example 13):
    /// three arrows tip to tail along z, N and z′, whose sum is ω's arrow.
    #[test]
    fn the_omega_components_run_along_z_n_and_z_prime_and_sum_to_omega() {
        // Spun slowly enough that precession and nutation are not lost beside the spin; no
        // gaps where lines cross, so that each arrow stays one line.
        let text = "[body]\nhalf_extents = [0.5, 0.5, 0.2]\nmass = 1.0\n[motion]\n\
                    type = \"heavy_top\"\neuler_deg = [0.0, 50.0, 0.0]\nomega = [0.0, 0.0, 6.0]\n\
                    gravity = 9.81\ncom_distance = 0.6\nduration = 6.0\n\
                    [figure]\nomega = true\nomega_components = true\nline_gaps = false\n";
        let scene = Scene::parse(text, "top", "top").unwrap();
        let motion = scene.build_motion().unwrap();
        let figure = Figure::new(&scene, &motion);
        for t in [0.7, 2.9, 5.3] {
            let frame = figure.frame(&motion, t);
            let state = motion.state(t);
            let e = state.euler;
            let omega_look = figure.look(Element::Omega, "");
            let omega = frame
                .lines
                .iter()
                .find(|l| l.color == omega_look.color && l.arrow.is_some())
                .expect("ω's arrow");
            let drawn: Vec<&Line> = frame
                .lines
                .iter()
                .filter(|l| l.arrow.is_some() && l.width == figure.width(COMPONENT_WIDTH))
                .collect();
            // Each part along its direction (z, N, z′); a rate too short to draw is left out
            // and the chain goes on from where it ends.
            let parts = omega_parts(&state).unwrap();
            for ((_, _, part), direction) in
                parts
                    .iter()
                    .zip([DVec3::Z, e.line_of_nodes(), e.matrix().row(2)])
            {
                assert!(part.cross(direction).length() < 1e-9 * (1.0 + part.length()));
            }
            let labels: Vec<&str> = frame.labels.iter().map(|l| l.text.as_str()).collect();
            let mut lines = drawn.iter();
            let mut at = DVec3::ZERO;
            let mut count = 0;
            for (element, name, part) in parts {
                let next = at + part * figure.omega_scale;
                if (next - at).length() >= 0.08 * figure.body_axis {
                    let line = lines.next().expect("a drawn component");
                    assert_eq!(line.color, figure.look(element, "").color);
                    assert!(
                        (line.points[0].as_dvec3() - at).length() < 1e-5,
                        "tip to tail: {:?} vs {at} ({element:?}, t = {t})",
                        line.points
                    );
                    assert!(
                        (line.points[1].as_dvec3() - next).length() < 1e-5,
                        "{element:?}"
                    );
                    assert!(labels.contains(&name), "{name} in {labels:?}");
                    count += 1;
                }
                at = next;
            }
            assert_eq!(count, drawn.len(), "nothing else drawn at t = {t}");
            assert!(count >= 2, "at t = {t}");
            let tip = omega.points.last().unwrap().as_dvec3();
            assert!((at - tip).length() < 1e-5, "the sum {at} is ω's tip {tip}");
        }
    }

    /// Examples 5 and 8's turns as curved arrows: x then y gives an arc about x and one about y,
    /// each turning as far as its step has (all of 90° once done), numbered 1 and 2.
    #[test]
    fn each_finite_rotation_is_an_arc_about_its_axis_as_far_as_it_has_turned() {
        let text = "[body]\nhalf_extents = [1.0, 0.6, 0.3]\nmass = 1.0\n[motion]\n\
                    type = \"rotations\"\nsteps = [[\"x\", 90.0], [\"y\", 60.0]]\n\
                    duration = 4.0\n[figure]\nline_gaps = false\n";
        let scene = Scene::parse(text, "turns", "turns").unwrap();
        let motion = scene.build_motion().unwrap();
        let figure = Figure::new(&scene, &motion);
        let ink = figure.look(Element::Chi, "").color;
        for (t, expected) in [(1.0, vec![45.0]), (4.0, vec![90.0, 60.0])] {
            let frame = figure.frame(&motion, t);
            let arcs: Vec<&Line> = frame
                .lines
                .iter()
                .filter(|l| l.color == ink && l.arrow.is_some() && l.points.len() > 2)
                .collect();
            assert_eq!(arcs.len(), expected.len(), "at t = {t}");
            for ((arc, degrees), axis) in arcs.iter().zip(&expected).zip([DVec3::X, DVec3::Y]) {
                let (a, b) = (
                    arc.points[0].as_dvec3(),
                    arc.points.last().unwrap().as_dvec3(),
                );
                assert!(
                    a.dot(axis).abs() < 1e-5 && b.dot(axis).abs() < 1e-5,
                    "about {axis}"
                );
                let turned = a.angle_between(b).to_degrees();
                assert!((turned - degrees).abs() < 0.01, "{turned}° of {degrees}°");
            }
            let labels: Vec<&str> = frame.labels.iter().map(|l| l.text.as_str()).collect();
            assert!(labels.contains(&"1"), "{labels:?}");
            assert_eq!(labels.contains(&"2"), expected.len() == 2, "{labels:?}");
        }
    }
}
