//! Mass properties of any body (Theorem 3): primitives in closed form, closed polyhedra by
//! exact volume integrals, bodies made of parts, and the body axes x′ y′ z′ along the
//! principal axes about the fixed point.
//!
//! Conventions (the chapter's): the inertia tensor holds the moments on its diagonal and the
//! products of inertia off it with their minus sign, `I_xy = −Σ m x y`, so that `L = I ω`.
//! Tensors here are about the centre of mass in model axes unless a name says otherwise.

use glam::{DMat3, DVec3};

/// Mass, centre of mass and the inertia tensor about the centre of mass, in model axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Total mass.
    pub mass: f64,
    /// The centre of mass, model coordinates.
    pub center_of_mass: DVec3,
    /// About the centre of mass, model axes.
    pub inertia_cm: DMat3,
}

/// The volume of a primitive of unit density and its inertia tensor about its centre per unit
/// mass, in the primitive's own axes (principal there).
fn unit_primitive(volume: f64, moments_per_mass: DVec3) -> (f64, DMat3) {
    (volume, DMat3::from_diagonal(moments_per_mass))
}

/// A primitive's shape, in its own axes, centred on its origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Primitive {
    /// Half-extents (a, b, c): edges 2a, 2b, 2c.
    Box {
        /// Half the edge lengths along its own x, y, z.
        half_extents: DVec3,
    },
    /// A solid circular cylinder about its own z, from −half_length to +half_length.
    Cylinder {
        /// Radius of the circular cross-section.
        radius: f64,
        /// Half the length along its own z.
        half_length: f64,
    },
    /// A solid sphere.
    Sphere {
        /// Its radius.
        radius: f64,
    },
    /// Semi-axes (a, b, c) along its own x, y, z.
    Ellipsoid {
        /// Semi-axes along its own x, y, z.
        semi_axes: DVec3,
    },
}

impl Primitive {
    /// Volume and the inertia tensor per unit mass about the centre, own axes.
    fn unit(&self) -> (f64, DMat3) {
        use std::f64::consts::PI;
        match *self {
            Primitive::Box { half_extents: h } => {
                let s = h * h;
                unit_primitive(
                    8.0 * h.x * h.y * h.z,
                    DVec3::new(s.y + s.z, s.x + s.z, s.x + s.y) / 3.0,
                )
            }
            Primitive::Cylinder {
                radius: r,
                half_length: h,
            } => {
                let side = r * r / 4.0 + h * h / 3.0;
                unit_primitive(2.0 * PI * r * r * h, DVec3::new(side, side, r * r / 2.0))
            }
            Primitive::Sphere { radius: r } => {
                unit_primitive(4.0 / 3.0 * PI * r.powi(3), DVec3::splat(0.4 * r * r))
            }
            Primitive::Ellipsoid { semi_axes: a } => {
                let s = a * a;
                unit_primitive(
                    4.0 / 3.0 * PI * a.x * a.y * a.z,
                    DVec3::new(s.y + s.z, s.x + s.z, s.x + s.y) / 5.0,
                )
            }
        }
    }

    /// The solid's volume.
    pub fn volume(&self) -> f64 {
        self.unit().0
    }

    /// The primitive of this mass placed with its centre at `position` and turned by the
    /// active rotation `rotation` (own axes → model axes).
    pub fn placed(&self, mass: f64, rotation: DMat3, position: DVec3) -> MassProperties {
        let (_, unit) = self.unit();
        MassProperties {
            mass,
            center_of_mass: position,
            inertia_cm: rotation * (unit * mass) * rotation.transpose(),
        }
    }
}

impl MassProperties {
    /// The body made of both (overlapping volumes count twice: masses add).
    pub fn combined(self, other: MassProperties) -> MassProperties {
        let mass = self.mass + other.mass;
        let center = (self.center_of_mass * self.mass + other.center_of_mass * other.mass) / mass;
        let inertia = crate::dynamics::parallel_axis(
            self.inertia_cm,
            self.mass,
            self.center_of_mass - center,
        ) + crate::dynamics::parallel_axis(
            other.inertia_cm,
            other.mass,
            other.center_of_mass - center,
        );
        MassProperties {
            mass,
            center_of_mass: center,
            inertia_cm: inertia,
        }
    }

    /// The tensor about `point` (model axes), by the parallel-axis theorem.
    pub fn inertia_about(&self, point: DVec3) -> DMat3 {
        crate::dynamics::parallel_axis(self.inertia_cm, self.mass, point - self.center_of_mass)
    }

    /// Mass properties of a closed, outward-wound triangle mesh of uniform `density`, exact for
    /// the polyhedron: the volume integrals of 1, x, y, z, x², y², z², xy, yz, zx by the
    /// divergence theorem over each triangle (Eberly, "Polyhedral Mass Properties (Revisited)",
    /// 2002). Returns the mass properties and the volume; the volume is negative for an
    /// inward-wound mesh.
    pub fn of_polyhedron(triangles: &[[DVec3; 3]], density: f64) -> (MassProperties, f64) {
        // Σ over triangles, in a fixed order, so that the result does not depend on threads.
        let mut integral = [0.0f64; 10];
        for &[p0, p1, p2] in triangles {
            let d = (p1 - p0).cross(p2 - p0);
            let sub = |w0: f64, w1: f64, w2: f64| {
                let t0 = w0 + w1;
                let f1 = t0 + w2;
                let t1 = w0 * w0;
                let t2 = t1 + w1 * t0;
                let f2 = t2 + w2 * f1;
                let f3 = w0 * t1 + w1 * t2 + w2 * f2;
                let g0 = f2 + w0 * (f1 + w0);
                let g1 = f2 + w1 * (f1 + w1);
                let g2 = f2 + w2 * (f1 + w2);
                (f1, f2, f3, g0, g1, g2)
            };
            let (f1x, f2x, f3x, g0x, g1x, g2x) = sub(p0.x, p1.x, p2.x);
            let (_, f2y, f3y, g0y, g1y, g2y) = sub(p0.y, p1.y, p2.y);
            let (_, f2z, f3z, g0z, g1z, g2z) = sub(p0.z, p1.z, p2.z);
            integral[0] += d.x * f1x;
            integral[1] += d.x * f2x;
            integral[2] += d.y * f2y;
            integral[3] += d.z * f2z;
            integral[4] += d.x * f3x;
            integral[5] += d.y * f3y;
            integral[6] += d.z * f3z;
            integral[7] += d.x * (p0.y * g0x + p1.y * g1x + p2.y * g2x);
            integral[8] += d.y * (p0.z * g0y + p1.z * g1y + p2.z * g2y);
            integral[9] += d.z * (p0.x * g0z + p1.x * g1z + p2.x * g2z);
        }
        let scale = [
            1.0 / 6.0,
            1.0 / 24.0,
            1.0 / 24.0,
            1.0 / 24.0,
            1.0 / 60.0,
            1.0 / 60.0,
            1.0 / 60.0,
            1.0 / 120.0,
            1.0 / 120.0,
            1.0 / 120.0,
        ];
        for (value, s) in integral.iter_mut().zip(scale) {
            *value *= s;
        }
        let volume = integral[0];
        let mass = density * volume;
        let center = DVec3::new(integral[1], integral[2], integral[3]) / volume;
        // About the origin, then shifted to the centre of mass.
        let (xx, yy, zz) = (integral[4], integral[5], integral[6]);
        let (xy, yz, zx) = (integral[7], integral[8], integral[9]);
        let about_origin = DMat3::from_cols(
            DVec3::new(yy + zz, -xy, -zx),
            DVec3::new(-xy, xx + zz, -yz),
            DVec3::new(-zx, -yz, xx + yy),
        ) * density;
        let inertia_cm = crate::dynamics::parallel_axis(about_origin, -mass, center);
        (
            MassProperties {
                mass,
                center_of_mass: center,
                inertia_cm,
            },
            volume,
        )
    }
}

/// The body axes x′ y′ z′ of a tensor: principal axes, chosen as close to the model axes as
/// the tensor allows, so that a body already aligned with its model axes keeps them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyFrame {
    /// Moments about x′, y′, z′ (repeated moments are exactly equal).
    pub moments: DVec3,
    /// Rows: x′, y′, z′ as unit vectors in model axes (a proper rotation), so that a model
    /// vector v has body components `axes · v`.
    pub axes: DMat3,
}

impl BodyFrame {
    /// The principal frame of a symmetric tensor. Moments equal to 1e-10 of the largest count
    /// as repeated: their axes are then the model axes projected into their eigenspace, a
    /// well-defined frame where any would do (a cube, a sphere, a symmetric top).
    pub fn of_tensor(tensor: DMat3) -> BodyFrame {
        let (values, vectors) = crate::dynamics::principal_axes(tensor);
        let v = values.to_array();
        let cols = [vectors.x_axis, vectors.y_axis, vectors.z_axis];
        let tolerance = 1e-10 * v[2].abs().max(f64::MIN_POSITIVE);
        let same = |i: usize, j: usize| (v[i] - v[j]).abs() <= tolerance;
        let rows: [DVec3; 3];
        let moments: [f64; 3];
        if same(0, 1) && same(1, 2) {
            let mean = (v[0] + v[1] + v[2]) / 3.0;
            rows = [DVec3::X, DVec3::Y, DVec3::Z];
            moments = [mean; 3];
        } else if same(0, 1) || same(1, 2) {
            // One distinct axis n; the plane of the repeated pair gets the model axes projected.
            let (distinct, pair) = if same(0, 1) { (2, [0, 1]) } else { (0, [1, 2]) };
            let repeated = (v[pair[0]] + v[pair[1]]) / 2.0;
            let mut n = cols[distinct];
            let m = nearest_model_axis(n);
            if n.dot(DVec3::AXES[m]) < 0.0 {
                n = -n;
            }
            let next = DVec3::AXES[(m + 1) % 3];
            let u = (next - n * next.dot(n)).normalize();
            let mut r = [DVec3::ZERO; 3];
            let mut mo = [repeated; 3];
            r[m] = n;
            r[(m + 1) % 3] = u;
            r[(m + 2) % 3] = n.cross(u);
            mo[m] = v[distinct];
            rows = r;
            moments = mo;
        } else {
            // Distinct moments: each axis goes to the model axis it lies nearest, with the
            // sign that points along it; the least aligned flips if that made it left-handed.
            let mut best = ([0usize, 1, 2], f64::NEG_INFINITY);
            for perm in [
                [0, 1, 2],
                [0, 2, 1],
                [1, 0, 2],
                [1, 2, 0],
                [2, 0, 1],
                [2, 1, 0],
            ] {
                // perm[k]: the eigenvector that becomes body axis k.
                let score: f64 = (0..3).map(|k| cols[perm[k]][k].abs()).sum();
                if score > best.1 + 1e-12 {
                    best = (perm, score);
                }
            }
            let perm = best.0;
            let mut r = [0, 1, 2].map(|k| {
                let e = cols[perm[k]];
                if e[k] < 0.0 { -e } else { e }
            });
            if r[0].cross(r[1]).dot(r[2]) < 0.0 {
                let weakest = (0..3)
                    .min_by(|&a, &b| r[a][a].abs().total_cmp(&r[b][b].abs()))
                    .unwrap_or(2);
                r[weakest] = -r[weakest];
            }
            rows = r;
            moments = [0, 1, 2].map(|k| v[perm[k]]);
        }
        BodyFrame {
            moments: DVec3::from_array(moments),
            axes: DMat3::from_cols(rows[0], rows[1], rows[2]).transpose(),
        }
    }

    /// The principal moments ascending and their axes as rows (right-handed): the frame's axes
    /// sorted by moment.
    pub fn ascending(&self) -> (DVec3, [DVec3; 3]) {
        let m = self.moments.to_array();
        let mut order = [0usize, 1, 2];
        order.sort_by(|&a, &b| m[a].total_cmp(&m[b]));
        let mut rows = order.map(|k| self.axes.row(k));
        if rows[0].cross(rows[1]).dot(rows[2]) < 0.0 {
            // Flipped for handedness; + 0.0 prints a zero as 0, not −0.
            rows[2] = -rows[2] + DVec3::ZERO;
        }
        (DVec3::from_array(order.map(|k| m[k])), rows)
    }
}

fn nearest_model_axis(n: DVec3) -> usize {
    let a = n.abs();
    if a.x >= a.y && a.x >= a.z {
        0
    } else if a.y >= a.z {
        1
    } else {
        2
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rotation::EulerAngles;

    fn close(a: DMat3, b: DMat3, tol: f64) -> bool {
        let scale = b
            .to_cols_array()
            .iter()
            .fold(1e-300f64, |m, x| m.max(x.abs()));
        (a - b)
            .to_cols_array()
            .iter()
            .all(|x| x.abs() <= tol * scale)
    }

    /// The 12 outward triangles of an axis-aligned box.
    fn box_triangles(lo: DVec3, hi: DVec3) -> Vec<[DVec3; 3]> {
        let c = |i: usize| {
            DVec3::new(
                if i & 1 == 1 { hi.x } else { lo.x },
                if i & 2 == 2 { hi.y } else { lo.y },
                if i & 4 == 4 { hi.z } else { lo.z },
            )
        };
        let quads = [
            [0, 2, 3, 1], // z = lo
            [4, 5, 7, 6], // z = hi
            [0, 1, 5, 4], // y = lo
            [2, 6, 7, 3], // y = hi
            [0, 4, 6, 2], // x = lo
            [1, 3, 7, 5], // x = hi
        ];
        quads
            .iter()
            .flat_map(|q| [[c(q[0]), c(q[1]), c(q[2])], [c(q[0]), c(q[2]), c(q[3])]])
            .collect()
    }

    #[test]
    fn a_box_mesh_has_the_boxs_closed_form() {
        let (lo, hi) = (DVec3::new(0.5, -1.0, 2.0), DVec3::new(2.5, 0.2, 2.7));
        let density = 3.0;
        let (p, volume) = MassProperties::of_polyhedron(&box_triangles(lo, hi), density);
        let h = (hi - lo) / 2.0;
        assert!((volume - 8.0 * h.x * h.y * h.z).abs() < 1e-14 * volume);
        let want =
            Primitive::Box { half_extents: h }.placed(p.mass, DMat3::IDENTITY, (lo + hi) / 2.0);
        assert!((p.mass - density * volume).abs() < 1e-14 * p.mass);
        assert!((p.center_of_mass - want.center_of_mass).length() < 1e-14 * 3.0);
        assert!(
            close(p.inertia_cm, want.inertia_cm, 1e-13),
            "{p:?} vs {want:?}"
        );
        // Inward winding gives a negative volume.
        let flipped: Vec<_> = box_triangles(lo, hi)
            .into_iter()
            .map(|[a, b, c]| [a, c, b])
            .collect();
        assert!(MassProperties::of_polyhedron(&flipped, 1.0).1 < 0.0);
    }

    #[test]
    fn a_tetrahedron_has_its_closed_form() {
        // The corner tetrahedron (0, e1, e2, e3): V = 1/6, centroid 1/4, and about the origin
        // ∫x² = 1/60, ∫xy = 1/120 (so I_xx = 1/30, I_xy = −1/120).
        let o = DVec3::ZERO;
        let (x, y, z) = (DVec3::X, DVec3::Y, DVec3::Z);
        let tris = [[o, y, x], [o, x, z], [o, z, y], [x, y, z]];
        let (p, volume) = MassProperties::of_polyhedron(&tris, 1.0);
        assert!((volume - 1.0 / 6.0).abs() < 1e-15);
        assert!((p.center_of_mass - DVec3::splat(0.25)).length() < 1e-15);
        let about_origin = p.inertia_about(DVec3::ZERO);
        let d = 1.0 / 30.0;
        let o = -1.0 / 120.0;
        let want = DMat3::from_cols(
            DVec3::new(d, o, o),
            DVec3::new(o, d, o),
            DVec3::new(o, o, d),
        );
        assert!(close(about_origin, want, 1e-14), "{about_origin:?}");
    }

    #[test]
    fn parts_add_with_the_parallel_axis_theorem() {
        // Two unit-mass spheres of radius 0.1 at ±x: I about the middle is 2(2/5 m r²) on x and
        // that plus 2 m d² on y and z.
        let s = Primitive::Sphere { radius: 0.1 };
        let a = s.placed(1.0, DMat3::IDENTITY, DVec3::X);
        let b = s.placed(1.0, DMat3::IDENTITY, -DVec3::X);
        let both = a.combined(b);
        assert_eq!(both.center_of_mass, DVec3::ZERO);
        let own = 2.0 * 0.4 * 0.01;
        let want = DMat3::from_diagonal(DVec3::new(own, own + 2.0, own + 2.0));
        assert!(close(both.inertia_cm, want, 1e-15));
    }

    #[test]
    fn a_turned_box_is_the_box_turned() {
        let r = EulerAngles::new(0.4, 0.9, -1.2).matrix().transpose();
        let h = DVec3::new(1.0, 0.5, 0.2);
        let p = Primitive::Box { half_extents: h }.placed(2.0, r, DVec3::new(0.1, 0.2, 0.3));
        let frame = BodyFrame::of_tensor(p.inertia_cm);
        let (ascending, rows) = frame.ascending();
        let want = crate::dynamics::box_moments(2.0, h);
        assert!(
            (ascending - DVec3::new(want.x, want.y, want.z))
                .abs()
                .max_element()
                < 1e-14
        );
        // The smallest moment's axis is the box's long side, turned.
        assert!((rows[0].dot(r * DVec3::X)).abs() > 1.0 - 1e-13);
        assert!((frame.axes.determinant() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn repeated_moments_keep_a_well_defined_frame() {
        // A cube made of eight small cubes (rounding leaves tiny products of inertia): the
        // model axes, three equal moments.
        let mut cube: Option<MassProperties> = None;
        for i in 0..8 {
            let at = DVec3::new(
                if i & 1 == 1 { 0.3 } else { -0.3 },
                if i & 2 == 2 { 0.3 } else { -0.3 },
                if i & 4 == 4 { 0.3 } else { -0.3 },
            ) + DVec3::splat(0.1);
            let part = Primitive::Box {
                half_extents: DVec3::splat(0.3),
            }
            .placed(0.7, DMat3::IDENTITY, at);
            cube = Some(cube.map_or(part, |c| c.combined(part)));
        }
        let cube = cube.unwrap();
        let frame = BodyFrame::of_tensor(cube.inertia_cm);
        assert_eq!(frame.axes, DMat3::IDENTITY);
        assert_eq!(frame.moments.x, frame.moments.y);
        assert_eq!(frame.moments.y, frame.moments.z);
        let want = crate::dynamics::box_moments(5.6, DVec3::splat(0.6)).x;
        assert!((frame.moments.x - want).abs() < 1e-14 * want);
        // A symmetric top turned by 30° about z: the symmetry axis is z, the other two the
        // model's x and y, whatever the eigen-solver's own choice in that plane.
        let turn = crate::rotation::EulerAngles::new(0.0, 0.0, 30f64.to_radians()).matrix();
        let top = turn * DMat3::from_diagonal(DVec3::new(2.0, 2.0, 1.0)) * turn.transpose();
        let frame = BodyFrame::of_tensor(top);
        assert!(
            close(frame.axes, DMat3::IDENTITY, 1e-14),
            "{:?}",
            frame.axes
        );
        assert_eq!(frame.moments.x, frame.moments.y);
        assert!(
            (frame.moments - DVec3::new(2.0, 2.0, 1.0))
                .abs()
                .max_element()
                < 1e-14
        );
        // Tilted, the distinct axis follows the tilt and the frame stays right-handed.
        let tilt = crate::rotation::EulerAngles::new(0.3, 0.5, 0.0)
            .matrix()
            .transpose();
        let top = tilt * DMat3::from_diagonal(DVec3::new(2.0, 2.0, 1.0)) * tilt.transpose();
        let frame = BodyFrame::of_tensor(top);
        assert!((frame.axes.row(2).dot(tilt * DVec3::Z) - 1.0).abs() < 1e-13);
        assert!((frame.axes.determinant() - 1.0).abs() < 1e-14);
        let rebuilt = frame.axes.transpose() * DMat3::from_diagonal(frame.moments) * frame.axes;
        assert!(close(rebuilt, top, 1e-13));
    }

    #[test]
    fn primitives_have_their_closed_forms() {
        use std::f64::consts::PI;
        let c = Primitive::Cylinder {
            radius: 0.5,
            half_length: 1.0,
        }
        .placed(3.0, DMat3::IDENTITY, DVec3::ZERO);
        // I_zz = m r²/2, I_xx = m(3r² + L²)/12 with L = 2.
        assert!((c.inertia_cm.z_axis.z - 3.0 * 0.25 / 2.0).abs() < 1e-15);
        assert!((c.inertia_cm.x_axis.x - 3.0 * (3.0 * 0.25 + 4.0) / 12.0).abs() < 1e-15);
        let e = Primitive::Ellipsoid {
            semi_axes: DVec3::new(1.0, 2.0, 3.0),
        };
        assert!((e.volume() - 8.0 * PI).abs() < 1e-14);
        let e = e.placed(5.0, DMat3::IDENTITY, DVec3::ZERO);
        assert!((e.inertia_cm.x_axis.x - 5.0 * 13.0 / 5.0).abs() < 1e-14);
        let s = Primitive::Sphere { radius: 2.0 }.placed(1.0, DMat3::IDENTITY, DVec3::ZERO);
        assert!((s.inertia_cm.y_axis.y - 1.6).abs() < 1e-15);
    }
}
