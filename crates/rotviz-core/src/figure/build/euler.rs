//! The Euler-angle construction: the line of nodes, the intermediate axes and the φ, θ, ψ arcs
//! (Theorem 2), and Euler's theorem's single rotation χ about its axis.

use glam::{DVec3, Vec3};

use super::*;
use crate::dynamics::{Motion, State};
use crate::figure::frame::*;
use crate::rotation::{EulerAngles, elementary};
use crate::scene::{Element, MotionSpec};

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
            let min = 0.5f64.to_radians();
            if e.phi.abs() > min {
                let look = self.look(Element::Phi, "φ");
                let r = 0.5 * self.body_axis;
                lines.push(self.arc(DVec3::Z, DVec3::X, e.phi, r, &look));
                let mid = rotate(DVec3::X, DVec3::Z, 0.5 * e.phi) * r;
                self.label_as(labels, mid, &look, self.beyond(mid, 1.0), ARC);
            }
            if e.theta.abs() > min {
                let look = self.look(Element::Theta, "θ");
                let r = 0.62 * self.body_axis;
                lines.push(self.arc(nodes, DVec3::Z, e.theta, r, &look));
                let mid = rotate(DVec3::Z, nodes, 0.5 * e.theta) * r;
                self.label_as(labels, mid, &look, self.beyond(mid, 1.0), ARC);
            }
            if e.psi.abs() > min {
                let look = self.look(Element::Psi, "ψ");
                let z_body = e.matrix().row(2);
                let r = 0.42 * self.body_axis;
                lines.push(self.arc(z_body, nodes, e.psi, r, &look));
                let mid = rotate(nodes, z_body, 0.5 * e.psi) * r;
                self.label_as(labels, mid, &look, self.beyond(mid, 1.0), ARC);
            }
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
        if s.euler_axis
            && let Motion::EulerTheorem { theorem, .. } = motion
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
            // χ beside the axis, a little below n's tip, on the right of it as it is drawn.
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
            self.label_as(labels, n * (0.8 * r), &chi_look, beside.into(), NOTE);
            if single_rotation {
                // The turn so far, as an arc about n, in χ's colour.
                let so_far = theorem_progress(motion, t);
                let perp = any_perpendicular(n);
                if so_far.abs() > 1e-3 {
                    let arc = Look {
                        width: self.width(1.8),
                        ..chi_look
                    };
                    lines.push(self.arc(n, perp, so_far, 0.35 * self.body_axis, &arc));
                }
            }
        }
    }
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
