//! The constructions of torque-free motion a lecturer draws beside the body: Poinsot's inertia
//! ellipsoid rolling on the invariable plane, and the body cone rolling on the space cone.

use glam::{DMat3, DVec3};

use super::{Figure, LINE, Look, NOTE, VECTOR, any_perpendicular, on_unit_sphere, sphere_grid, v};
use crate::dynamics::{Motion, State, symmetry_axis};
use crate::figure::frame::{Label, Line, Mesh};
use crate::scene::{Element, MovingPoint};

/// Poinsot's construction at one instant, in figure units. The inertia ellipsoid is
/// xᵀ I x = κ² in body axes (semi-axes κ/√Iᵢ); ω/√(2T), scaled by κ, lies on it, and its
/// tangent plane there is perpendicular to L at the fixed distance κ√(2T)/|L| from the centre:
/// the invariable plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Poinsot {
    /// κ: the ellipsoid's size in figure units.
    pub scale: f64,
    /// The point of contact, body axes.
    pub contact_body: DVec3,
    /// The point of contact, space axes.
    pub contact: DVec3,
    /// Unit normal of the invariable plane (along L), space axes.
    pub normal: DVec3,
    /// The plane's distance from the centre.
    pub distance: f64,
}

impl Poinsot {
    /// The construction for the body with these principal moments turning at ω (body axes)
    /// in orientation A, its ellipsoid `scale` (κ) in figure units. `None` when the body does not turn.
    pub fn at(moments: DVec3, omega: DVec3, orientation: DMat3, scale: f64) -> Option<Poinsot> {
        let w = omega;
        let l_body = moments * w;
        let two_t = w.dot(l_body);
        let l = l_body.length();
        if !(two_t > 0.0 && l > 0.0) {
            return None;
        }
        let contact_body = w * (scale / two_t.sqrt());
        let to_space = orientation.transpose();
        Some(Poinsot {
            scale,
            contact_body,
            contact: to_space * contact_body,
            // L from the body's own ω, so that plane and contact agree to rounding.
            normal: to_space * (l_body / l),
            distance: scale * two_t.sqrt() / l,
        })
    }
}

/// Half-angles of the body cone (ω about the symmetry axis, taken on the side ω is) and of
/// the space cone (ω about L), radians.
pub fn cone_angles(moments: DVec3, omega_body: DVec3, axis: usize) -> (f64, f64) {
    let l = moments * omega_body;
    let angle = |a: DVec3, b: DVec3| a.cross(b).length().atan2(a.dot(b));
    let e = DVec3::AXES[axis] * omega_body[axis].signum();
    (angle(omega_body, e), angle(omega_body, l))
}

/// Example 11 at one instant, in space axes: where the moving point is, its velocity as the body
/// sees it (turned into space), the body's turning carrying it (ω × r), and the sum, its velocity
/// as space sees it: (dr/dt)_space = (dr/dt)_body + ω × r.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointVelocities {
    /// The point, from the fixed point.
    pub position: DVec3,
    /// Its velocity as the body sees it, turned into space.
    pub body: DVec3,
    /// ω × r: the velocity the body's turning gives it.
    pub transport: DVec3,
    /// The sum: its velocity as space sees it.
    pub space: DVec3,
}

/// The moving point's position and velocities at t, in space axes.
pub fn point_velocities(
    point: MovingPoint,
    (omega, orientation): (DVec3, DMat3),
    t: f64,
) -> PointVelocities {
    let to_space = orientation.transpose();
    let [start, velocity] = [point.start, point.velocity].map(DVec3::from_array);
    let position = to_space * (start + velocity * t);
    let body = to_space * velocity;
    let transport = (to_space * omega).cross(position);
    PointVelocities {
        position,
        body,
        transport,
        space: body + transport,
    }
}

/// Rows × columns of the ellipsoid's latitude–longitude mesh.
const ELLIPSOID_ROWS: usize = 28;
const ELLIPSOID_COLUMNS: usize = 56;
/// Segments round a cone or the plane's disc.
const ROUND: usize = 72;

impl Figure {
    /// ω's arrow tip in space: on the ellipsoid at the point of contact for Poinsot's
    /// construction, else scaled like the other arrows.
    pub(super) fn omega_tip(&self, state: &State, to_space: DMat3) -> DVec3 {
        if self.spec.poinsot
            && let Some(p) = Poinsot::at(
                self.moments,
                state.omega,
                state.orientation,
                self.poinsot_scale(),
            )
        {
            return p.contact;
        }
        to_space * state.omega * self.omega_scale
    }

    /// The inertia ellipsoid of any body (`figure.inertia_ellipsoid`), translucent, turning with
    /// it: x′ᵀ I x′ = const, its longest semi-axis (about the least moment) 0.8 of a body axis.
    pub(super) fn inertia_ellipsoid(&self, to_space: DMat3, meshes: &mut Vec<Mesh>) {
        let ellipsoid = self.look(Element::Ellipsoid, "");
        meshes.push(ellipsoid_mesh(
            self.poinsot_scale() / self.moments.map(f64::sqrt),
            to_space,
            ellipsoid.color,
        ));
    }

    /// κ: the ellipsoid's longest semi-axis is 0.8 of a body axis.
    fn poinsot_scale(&self) -> f64 {
        0.8 * self.body_axis * self.moments.min_element().sqrt()
    }

    /// The invariable plane (a disc about the foot of the perpendicular from the centre), the
    /// inertia ellipsoid, and the polhode (in the body) and herpolhode (on the plane) traced
    /// over the last `trail_duration` seconds.
    pub(super) fn poinsot(
        &self,
        state: &State,
        motion: &Motion,
        t: f64,
        meshes: &mut Vec<Mesh>,
        lines: &mut Vec<Line>,
        labels: &mut Vec<Label>,
    ) {
        let scale = self.poinsot_scale();
        let Some(now) = Poinsot::at(self.moments, state.omega, state.orientation, scale) else {
            return;
        };
        let to_space = state.orientation.transpose();
        let longest = scale / self.moments.min_element().sqrt();
        // Drawn before the ellipsoid: the translucent ellipsoid then blends over it.
        let foot = now.normal * now.distance;
        let plane = self.look(Element::InvariablePlane, named(Element::InvariablePlane));
        let radius = 1.25 * longest;
        meshes.push(disc_mesh(foot, now.normal, radius, plane.color));
        let rim = foot + any_perpendicular(now.normal) * radius;
        let ellipsoid = self.look(Element::Ellipsoid, "");
        meshes.push(ellipsoid_mesh(
            scale / self.moments.map(f64::sqrt),
            to_space,
            ellipsoid.color,
        ));

        let start = (t - self.spec.trail_duration).max(0.0);
        let samples =
            (((t - start) * crate::scene::TRAIL_SAMPLES_PER_SECOND).ceil() as usize).max(1);
        let (mut polhode, mut herpolhode) = (Vec::new(), Vec::new());
        for i in 0..=samples {
            let ti = start + (t - start) * i as f64 / samples as f64;
            let (omega, orientation) = motion.omega_orientation(ti);
            let Some(p) = Poinsot::at(self.moments, omega, orientation, scale) else {
                continue;
            };
            polhode.push(to_space * p.contact_body);
            // A hair off the plane on the ellipsoid's side, so the plane never covers it.
            herpolhode.push(p.contact - now.normal * (1e-4 * scale));
        }
        if t > start {
            let look = self.look(Element::Polhode, named(Element::Polhode));
            let first = polhode[0];
            lines.push(self.curve(polhode, &look, 0.7));
            self.label_as(labels, first, &look, self.beyond(first, 4.0), LINE);
            let look = self.look(Element::Herpolhode, named(Element::Herpolhode));
            // Labelled at its front right on the screen, away from the crowd of ω and L at
            // the foot and from the ellipsoid above.
            let forward = (self.camera.target - self.camera.eye)
                .normalize()
                .as_dvec3();
            let right = forward.cross(self.camera.up.as_dvec3()).normalize_or_zero();
            let toward = right * 0.85 - forward * 0.5;
            let widest = herpolhode
                .iter()
                .copied()
                .max_by(|a, b| (*a - foot).dot(toward).total_cmp(&(*b - foot).dot(toward)))
                .unwrap_or(foot);
            lines.push(self.curve(herpolhode, &look, 0.7));
            self.label_as(labels, widest, &look, self.beyond(widest - foot, 4.0), LINE);
        }
        self.label_as(labels, rim, &plane, self.beyond(rim - foot, 4.0), NOTE);
    }

    /// The body cone (about the symmetry axis, fixed in the body) and the space cone (about L,
    /// fixed in space), touching along ω; their slant is ω's arrow.
    pub(super) fn cones(&self, state: &State, meshes: &mut Vec<Mesh>, labels: &mut Vec<Label>) {
        let Some(axis) = symmetry_axis(self.moments) else {
            return;
        };
        let to_space = state.orientation.transpose();
        let (body_half, space_half) = cone_angles(self.moments, state.omega, axis);
        let slant = self.omega_tip(state, to_space).length();
        if slant <= 1e-9 {
            return;
        }
        let body_axis = to_space * (DVec3::AXES[axis] * state.omega[axis].signum());
        let l = state.angular_momentum.normalize();
        let body = self.look(Element::BodyCone, named(Element::BodyCone));
        let space = self.look(Element::SpaceCone, named(Element::SpaceCone));
        let body_mesh = cone_mesh(body_axis, body_half, slant, body.color);
        let space_mesh = cone_mesh(l, space_half, slant, space.color);
        // The inner cone first, so that the outer one blends over it (an oblate body's cone
        // holds the space cone); else the farther first.
        let toward_eye = (self.camera.eye - self.camera.target)
            .normalize()
            .as_dvec3();
        let space_first = body_half > space_half
            || l.dot(toward_eye) * space_half.cos() < body_axis.dot(toward_eye) * body_half.cos();
        if space_first {
            meshes.extend([space_mesh, body_mesh]);
        } else {
            meshes.extend([body_mesh, space_mesh]);
        }
        for (look, axis, half) in [(&body, body_axis, body_half), (&space, l, space_half)] {
            // At the far side of the base from ω.
            let omega = to_space * state.omega;
            let across = (omega - axis * omega.dot(axis)).normalize_or(any_perpendicular(axis));
            let rim = (axis * half.cos() - across * half.sin()) * slant;
            self.label_as(
                labels,
                rim,
                look,
                self.beyond(rim - axis * slant, 4.0),
                NOTE,
            );
        }
    }

    /// Example 11: r to the moving point, its path through the body (fixed in the body, so it
    /// turns with it) and its path in space (over the trail's time), and at its tip the three
    /// velocities, the parallelogram (dr/dt)_space = (dr/dt)_body + ω × r.
    pub(super) fn moving_point(
        &self,
        point: MovingPoint,
        state: &State,
        motion: &Motion,
        t: f64,
        lines: &mut Vec<Line>,
        labels: &mut Vec<Label>,
    ) {
        let to_space = state.orientation.transpose();
        let now = point_velocities(point, (state.omega, state.orientation), t);
        let p = now.position;
        let r = self.look(Element::Position, "r");
        lines.push(self.arrow_line(DVec3::ZERO, p, &r, 0.8));
        self.label_as(
            labels,
            p * 0.55,
            &r,
            self.beyond(any_perpendicular(p), 3.0),
            LINE,
        );
        // The straight path through the body over the whole run, as the body carries it now.
        let [start, velocity] = [point.start, point.velocity].map(DVec3::from_array);
        let end = start + velocity * self.duration;
        let mut path = self.curve(vec![to_space * start, to_space * end], &r, 0.5);
        path.width *= 0.5;
        path.dash = Some(crate::figure::Dash { on: 3.0, off: 4.0 });
        lines.push(path);
        // The path in space, over the trail's time.
        let from = (t - self.spec.trail_duration).max(0.0);
        if t > from {
            let samples =
                (((t - from) * crate::scene::TRAIL_SAMPLES_PER_SECOND).ceil() as usize).max(1);
            let traced: Vec<DVec3> = (0..=samples)
                .map(|i| {
                    let ti = from + (t - from) * i as f64 / samples as f64;
                    point_velocities(point, motion.omega_orientation(ti), ti).position
                })
                .collect();
            let look = self.look(Element::Trail, "");
            lines.push(self.curve(traced, &look, 0.5));
        }
        if self.velocity_scale <= 0.0 {
            return;
        }
        let k = self.velocity_scale;
        let arrows = [
            (Element::BodyRate, "v′", p, now.body),
            (Element::Transport, "ω × r", p + now.body * k, now.transport),
            (Element::SpaceRate, "v", p, now.space),
        ];
        for (element, name, from, d) in arrows {
            if d.length() * k < 1e-6 {
                continue;
            }
            let look = self.look(element, name);
            let tip = from + d * k;
            lines.push(self.arrow_line(from, tip, &look, 0.8));
            self.label_as(labels, tip, &look, self.beyond(d, 3.0), VECTOR);
        }
    }

    fn curve(&self, points: Vec<DVec3>, look: &Look, hidden_opacity: f32) -> Line {
        Line {
            points: points.into_iter().map(v).collect(),
            color: look.color,
            width: look.width,
            dash: look.dash,
            hidden: self.hidden(hidden_opacity),
            arrow: None,
        }
    }
}

/// The curves and surfaces the constructions label, by their default names: things drawn, not
/// directions from the origin (the view check leaves them to the label layout).
const CURVES_AND_SURFACES: [(Element, &str); 5] = [
    (Element::InvariablePlane, "invariable plane"),
    (Element::Polhode, "polhode"),
    (Element::Herpolhode, "herpolhode"),
    (Element::BodyCone, "body cone"),
    (Element::SpaceCone, "space cone"),
];

fn named(element: Element) -> &'static str {
    CURVES_AND_SURFACES
        .iter()
        .find(|(e, _)| *e == element)
        .map_or("", |(_, name)| name)
}

impl Figure {
    /// The label texts that mark things rather than directions from the origin: the curves
    /// and surfaces drawn (as the scene names them), and the finite rotations' numbers.
    pub(in crate::figure) fn labels_of_things(&self) -> Vec<String> {
        let turns = match &self.motion_type {
            crate::scene::MotionSpec::Rotations { steps, .. } if self.spec.turn_arrows => {
                steps.len()
            }
            _ => 0,
        };
        CURVES_AND_SURFACES
            .iter()
            .filter_map(|&(e, name)| self.look(e, name).label)
            .chain((1..=turns).filter_map(|i| self.look(Element::Chi, &i.to_string()).label))
            .chain(super::gimbal::gimbal_labels(self))
            .collect()
    }
}

/// The ellipsoid with these semi-axes (body axes), turned into space; smooth normals.
fn ellipsoid_mesh(semi_axes: DVec3, to_space: DMat3, color: crate::figure::Color) -> Mesh {
    let point = |row: usize, column: usize| {
        let unit = on_unit_sphere(row, ELLIPSOID_ROWS, column, ELLIPSOID_COLUMNS);
        let p = unit * semi_axes;
        // The gradient of xᵀ diag(1/s²) x.
        let n = (unit / semi_axes).normalize();
        (to_space * p, to_space * n)
    };
    let mut mesh = Mesh::smooth(color);
    for corners in sphere_grid(ELLIPSOID_ROWS, ELLIPSOID_COLUMNS, point) {
        mesh.push_smooth(corners);
    }
    mesh
}

/// A right circular cone with its apex at the origin: `axis` unit, half-angle and slant
/// length, closed by its base; the side shaded smoothly.
fn cone_mesh(axis: DVec3, half_angle: f64, slant: f64, color: crate::figure::Color) -> Mesh {
    let u = any_perpendicular(axis);
    let w = axis.cross(u);
    let (sin, cos) = half_angle.sin_cos();
    let centre = axis * (slant * cos);
    let at = |k: f64| {
        let a = std::f64::consts::TAU * k / ROUND as f64;
        let radial = u * a.cos() + w * a.sin();
        (centre + radial * (slant * sin), radial * cos - axis * sin)
    };
    let mut mesh = Mesh::smooth(color);
    for k in 0..ROUND {
        let (p, n) = at(k as f64);
        let (q, m) = at(k as f64 + 1.0);
        let (_, apex_normal) = at(k as f64 + 0.5);
        // Counter-clockwise seen from outside: k runs anticlockwise about the axis.
        mesh.push_smooth([(DVec3::ZERO, apex_normal), (q, m), (p, n)]);
        mesh.push_smooth([(centre, axis), (p, axis), (q, axis)]);
    }
    mesh
}

/// A flat disc, seen from both sides (each side wound towards its own normal).
fn disc_mesh(centre: DVec3, normal: DVec3, radius: f64, color: crate::figure::Color) -> Mesh {
    let u = any_perpendicular(normal);
    let w = normal.cross(u);
    let at = |k: usize| {
        let a = std::f64::consts::TAU * k as f64 / ROUND as f64;
        centre + (u * a.cos() + w * a.sin()) * radius
    };
    let mut mesh = Mesh {
        triangles: Vec::new(),
        normals: Vec::new(),
        vertex_normals: Vec::new(),
        color,
        convex: true,
    };
    for k in 0..ROUND {
        let (p, q) = (at(k), at(k + 1));
        for side in [1.0, -1.0] {
            let n = normal * side;
            let tri = if side > 0.0 {
                [centre, p, q]
            } else {
                [centre, q, p]
            };
            mesh.triangles.push(tri.map(v));
            mesh.normals.push(v(n));
        }
    }
    mesh
}

impl Mesh {
    /// An empty curved surface (see [`Mesh::vertex_normals`]).
    fn smooth(color: crate::figure::Color) -> Mesh {
        Mesh {
            triangles: Vec::new(),
            normals: Vec::new(),
            vertex_normals: Vec::new(),
            color,
            convex: true,
        }
    }

    /// A triangle of (point, normal) pairs, counter-clockwise seen from outside.
    fn push_smooth(&mut self, corners: [(DVec3, DVec3); 3]) {
        let p = corners.map(|(p, _)| p);
        let face = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
        self.triangles.push(p.map(v));
        self.normals.push(v(face));
        self.vertex_normals
            .push(corners.map(|(_, n)| v(n.normalize())));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::TorqueFree;
    use crate::rotation::EulerAngles;

    #[test]
    fn the_contact_point_lies_on_the_ellipsoid_and_on_the_fixed_plane() {
        let moments = DVec3::new(1.0, 2.3, 3.1);
        let initial = EulerAngles::from_degrees(20.0, 50.0, -30.0).matrix();
        for omega in [
            DVec3::new(0.3, 0.4, 2.0),
            DVec3::new(1.5, 0.05, 0.2),
            DVec3::new(0.01, 2.0, 0.02),
        ] {
            let motion = Motion::TorqueFree(Box::new(TorqueFree::new(moments, initial, omega)));
            let s0 = motion.state(0.0);
            let first = Poinsot::at(moments, s0.omega, s0.orientation, 1.7).unwrap();
            for k in 0..200 {
                let state = motion.state(0.37 * k as f64);
                let p = Poinsot::at(moments, state.omega, state.orientation, 1.7).unwrap();
                // On the ellipsoid xᵀ I x = κ².
                let on_ellipsoid = p.contact_body.dot(moments * p.contact_body) / (1.7 * 1.7);
                assert!((on_ellipsoid - 1.0).abs() < 1e-14, "{on_ellipsoid}");
                // On the plane, which does not move: the same normal and distance.
                let height = p.contact.dot(first.normal);
                assert!((height - first.distance).abs() < 1e-13, "{height}");
                assert!((p.normal - first.normal).length() < 1e-13);
                assert!((p.distance - first.distance).abs() < 1e-14);
                // Touching it: the ellipsoid's normal there is the plane's.
                let gradient =
                    (state.orientation.transpose() * (moments * p.contact_body)).normalize();
                assert!((gradient - p.normal).length() < 1e-13);
            }
        }
    }

    /// The preset's frames draw what the construction says: ω's arrow ends on the plane's disc
    /// and on the ellipsoid (to f32 rounding), and the herpolhode lies on the plane.
    #[test]
    fn the_poinsot_preset_draws_the_contact_at_the_tip_of_omega() {
        let scene = crate::scene::preset("poinsot").unwrap();
        let motion = scene.build_motion().unwrap();
        let figure = Figure::new(&scene, &motion);
        for t in [0.0, 3.3, 7.9] {
            let frame = figure.frame(&motion, t);
            assert_eq!(frame.meshes.len(), 2, "plane and ellipsoid");
            let state = motion.state(t);
            let p = Poinsot::at(
                scene.body.moments,
                state.omega,
                state.orientation,
                figure.poinsot_scale(),
            )
            .unwrap();
            let disc = &frame.meshes[0];
            let plane_at = |q: glam::Vec3| (q.as_dvec3().dot(p.normal) - p.distance).abs();
            assert!(disc.triangles.iter().flatten().all(|&q| plane_at(q) < 1e-5));
            let omega = frame
                .lines
                .iter()
                .find(|l| l.color == figure.look(Element::Omega, "").color)
                .unwrap();
            let tip = *omega.points.last().unwrap();
            assert!(plane_at(tip) < 1e-5, "{}", plane_at(tip));
            let body = state.orientation * tip.as_dvec3();
            let on = body.dot(scene.body.moments * body) / (p.scale * p.scale);
            assert!((on - 1.0).abs() < 1e-5, "{on}");
            if t > 0.0 {
                let herpolhode = frame
                    .lines
                    .iter()
                    .find(|l| l.color == figure.look(Element::Herpolhode, "").color)
                    .unwrap();
                assert!(herpolhode.points.len() > 10);
                assert!(
                    herpolhode
                        .points
                        .iter()
                        .all(|&q| plane_at(q) < 1e-3 * p.scale)
                );
            }
        }
    }

    /// Example 11: the velocity of the moving point as space sees it is the derivative of its
    /// position in space, (dr/dt)_space = (dr/dt)_body + ω × r, for a uniform turn and for a
    /// tumbling torque-free body alike.
    #[test]
    fn the_moving_points_space_velocity_is_the_derivative_of_its_position() {
        let point = MovingPoint {
            start: [-0.8, 0.9, 0.35],
            velocity: [0.2, -0.05, 0.1],
        };
        for name in ["rotating-frame", "tennis-racket", "heavy-top"] {
            let scene = crate::scene::preset(name).unwrap();
            let motion = scene.build_motion().unwrap();
            for k in 1..20 {
                let t = 0.37 * k as f64;
                let at = |t: f64| point_velocities(point, motion.omega_orientation(t), t);
                let h = 1e-5;
                let derivative = (at(t + h).position - at(t - h).position) / (2.0 * h);
                let v = at(t);
                let scale = v.space.length().max(1.0);
                assert!(
                    (derivative - v.space).length() < 1e-6 * scale,
                    "{name} at {t}: {derivative} vs {}",
                    v.space
                );
                assert!((v.space - v.body - v.transport).length() < 1e-12 * scale);
            }
        }
    }

    /// Example 14: I₁ = I₂ = m(a² + b²)/3, I₃ = 2ma²/3, ω₃ = n. The body cone's half-angle α
    /// has tan α = ω⊥/n; L makes γ with z′, tan γ = I₁ω⊥/(I₃n); the space cone's half-angle is
    /// |γ − α|: inside the body cone for the oblate box (a > b), outside for the prolate one.
    #[test]
    fn the_cones_have_the_books_half_angles_and_touch_along_omega() {
        for (a, b) in [(1.0, 0.5), (0.5, 1.0)] {
            let m = 3.0;
            let i1 = m * (a * a + b * b) / 3.0;
            let i3 = 2.0 * m * a * a / 3.0;
            let moments = DVec3::new(i1, i1, i3);
            let (n, perp) = (2.0, 0.6f64.hypot(-0.2));
            let alpha = (perp / n).atan();
            let gamma = (i1 * perp / (i3 * n)).atan();
            let omega = DVec3::new(0.6, -0.2, n);
            let initial = EulerAngles::from_degrees(0.0, 17.0, 0.0).matrix();
            let motion = Motion::TorqueFree(Box::new(TorqueFree::new(moments, initial, omega)));
            for k in 0..50 {
                let state = motion.state(0.41 * k as f64);
                let (body, space) = cone_angles(moments, state.omega, 2);
                assert!((body - alpha).abs() < 1e-13, "{body} {alpha}");
                assert!((space - (gamma - alpha).abs()).abs() < 1e-13);
                // ω lies on both cones, in space: at α from z′ and at the space half-angle
                // from the fixed L.
                let w = state.orientation.transpose() * state.omega;
                let z = state.orientation.row(2);
                let l = state.angular_momentum;
                let angle = |p: DVec3, q: DVec3| p.cross(q).length().atan2(p.dot(q));
                assert!((angle(w, z) - body).abs() < 1e-13);
                assert!((angle(w, l) - space).abs() < 1e-13);
            }
            // Oblate: the space cone inside the body cone (L between z′ and ω).
            assert_eq!(gamma < alpha, a > b);
        }
    }
}
