//! Exact hidden lines: which parts of a segment lie behind a body.
//!
//! Each body (a [`Mesh`]) is convex. A point is hidden when it lies in the shadow of one of the
//! body's front faces as seen from the eye: beyond the face's plane and inside the pyramid from
//! the eye through the face (a prism along the view direction for an orthographic camera). That
//! region is an intersection of four half-spaces, so the part of a segment inside it is one
//! interval of the segment's parameter (clipped exactly, Cyrus–Beck); the hidden part of the
//! segment is the union of these intervals over the front faces.
//!
//! The front faces are the triangles the raster renderer keeps after back-face culling, so both
//! drawings hide the same things. Tolerances lean two ways on purpose: a point on a face's plane
//! counts as in front (the box's own edges stay solid), while each face's pyramid is widened a
//! little, so that the shared edge of two front faces (and a quad's diagonal) leaves no gap.

use glam::{DVec3, Mat4, Vec4};

use rotviz_core::figure::{Frame, Projection};

/// A half-space `normal · p ≥ offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct HalfSpace {
    normal: DVec3,
    offset: f64,
}

impl HalfSpace {
    fn value(&self, p: DVec3) -> f64 {
        self.normal.dot(p) - self.offset
    }
}

/// The region hidden by one front face: four half-spaces whose intersection it is.
#[derive(Debug, Clone, PartialEq)]
struct Shadow([HalfSpace; 4]);

/// Everything that can hide a line in one frame: the shadows of every body's front faces.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct Occluders {
    shadows: Vec<Shadow>,
    /// For many faces (a dense mesh), which faces' screen boxes meet each cell of a grid over
    /// the image: a segment is clipped only against the faces whose boxes meet its own.
    grid: Option<Grid>,
}

/// Faces above which the grid pays for itself.
const GRID_FROM: usize = 512;
/// Cells a side.
const CELLS: usize = 64;
/// How far each face's box is widened, in NDC units (a quarter pixel at 4096 px): the
/// shadows' own tolerance is far smaller, so no face that can hide a point is missed.
const BOX_MARGIN: f32 = 5e-4;

/// Shadows by the cells of a grid in NDC, [−1, 1]²; what lies beyond sits in the border cells.
#[derive(Debug, Clone, PartialEq)]
struct Grid {
    view_proj: Mat4,
    /// Each cell's shadows, in ascending order.
    cells: Vec<Vec<u32>>,
}

impl Grid {
    fn cell(v: f32) -> usize {
        (((v + 1.0) * 0.5 * CELLS as f32).floor()).clamp(0.0, (CELLS - 1) as f32) as usize
    }

    /// The cells of a box in NDC: columns and rows, inclusive.
    fn span(lo: glam::Vec2, hi: glam::Vec2) -> ([usize; 2], [usize; 2]) {
        (
            [Grid::cell(lo.x - BOX_MARGIN), Grid::cell(hi.x + BOX_MARGIN)],
            [Grid::cell(lo.y - BOX_MARGIN), Grid::cell(hi.y + BOX_MARGIN)],
        )
    }

    /// The shadows whose boxes meet the segment's, in ascending order; `None` where an end
    /// does not project (at or behind the eye), and every shadow must be tried.
    fn candidates(&self, a: DVec3, b: DVec3) -> Option<Vec<u32>> {
        let project = |p: DVec3| {
            let c = self.view_proj * Vec4::new(p.x as f32, p.y as f32, p.z as f32, 1.0);
            (c.w > 1e-6).then(|| glam::Vec2::new(c.x / c.w, c.y / c.w))
        };
        let (pa, pb) = (project(a)?, project(b)?);
        if !(pa.is_finite() && pb.is_finite()) {
            return None;
        }
        let ([x0, x1], [y0, y1]) = Grid::span(pa.min(pb), pa.max(pb));
        let mut out: Vec<u32> = Vec::new();
        for y in y0..=y1 {
            for x in x0..=x1 {
                out.extend_from_slice(&self.cells[y * CELLS + x]);
            }
        }
        out.sort_unstable();
        out.dedup();
        Some(out)
    }
}

impl Occluders {
    /// The front faces of the frame's meshes, as the camera at `view_proj` sees them.
    pub(crate) fn of_frame(frame: &Frame, view_proj: Mat4) -> Occluders {
        let eye = frame.camera.eye.as_dvec3();
        let view_dir = (frame.camera.target - frame.camera.eye)
            .as_dvec3()
            .normalize();
        let orthographic = matches!(frame.camera.projection, Projection::Orthographic { .. });
        let radius = frame
            .meshes
            .iter()
            .flat_map(|m| m.triangles.iter().flatten())
            .fold(0.0f64, |r, p| r.max(p.as_dvec3().length()))
            .max(1e-6);
        // Lengths in world units below which "on the face" and "on the edge" are the same thing
        // (f32 vertices carry about 1e-7 relative error).
        let tolerance = 1e-5 * radius;
        let clip = |p: glam::Vec3| view_proj * Vec4::new(p.x, p.y, p.z, 1.0);
        let ndc = |c: Vec4| glam::DVec2::new(c.x as f64, c.y as f64) / (c.w as f64);
        let mut shadows = Vec::new();
        // Each shadow's box on the screen (NDC), where every corner projects.
        let mut boxes: Vec<Option<(glam::Vec2, glam::Vec2)>> = Vec::new();
        for mesh in &frame.meshes {
            for triangle in &mesh.triangles {
                // Counter-clockwise on screen (NDC, y up) is the front, as wgpu's default.
                let corners = triangle.map(clip);
                let [a, b, c] = corners.map(ndc);
                let area = (b - a).perp_dot(c - a);
                if area.is_nan() || area <= 1e-12 {
                    continue;
                }
                let [p0, p1, p2] = triangle.map(|p| p.as_dvec3());
                if let Some(shadow) = Shadow::of_triangle(
                    [p0, p1, p2],
                    eye,
                    orthographic.then_some(view_dir),
                    tolerance,
                ) {
                    let projects = corners.iter().all(|c| c.w > 1e-6)
                        && [a, b, c].iter().all(|p| p.is_finite());
                    // A sliver seen edge-on, its centre within rounding of a side: which way
                    // that side faces is rounding's choice, and its shadow need not lie
                    // behind the triangle on the screen. It is tried for every segment.
                    let centre = (p0 + p1 + p2) / 3.0;
                    let sliver = shadow.0[1..]
                        .iter()
                        .any(|h| h.value(centre) <= 3.0 * tolerance);
                    let [a, b, c] = [a, b, c].map(|p| p.as_vec2());
                    boxes.push(projects.then(|| {
                        if sliver {
                            (glam::Vec2::splat(-1.0), glam::Vec2::splat(1.0))
                        } else {
                            (a.min(b).min(c), a.max(b).max(c))
                        }
                    }));
                    shadows.push(shadow);
                }
            }
        }
        // A face that does not project (it reaches behind the eye) could hide anything: with
        // one of those, no grid.
        let grid = (shadows.len() >= GRID_FROM && boxes.iter().all(Option::is_some)).then(|| {
            let mut cells = vec![Vec::new(); CELLS * CELLS];
            for (i, (lo, hi)) in boxes.iter().flatten().enumerate() {
                let ([x0, x1], [y0, y1]) = Grid::span(*lo, *hi);
                for y in y0..=y1 {
                    for x in x0..=x1 {
                        cells[y * CELLS + x].push(i as u32);
                    }
                }
            }
            Grid { view_proj, cells }
        });
        Occluders { shadows, grid }
    }

    /// Whether the point is hidden.
    pub fn hides(&self, p: DVec3) -> bool {
        let inside = |s: &Shadow| s.0.iter().all(|h| h.value(p) >= 0.0);
        match self.grid.as_ref().and_then(|g| g.candidates(p, p)) {
            Some(near) => near.iter().any(|&i| inside(&self.shadows[i as usize])),
            None => self.shadows.iter().any(inside),
        }
    }

    /// The parts of the segment a→b that are hidden, as sorted, disjoint intervals of its
    /// parameter t ∈ [0, 1] (p = a + t·(b − a)).
    pub(crate) fn hidden_intervals(&self, a: DVec3, b: DVec3) -> Vec<(f64, f64)> {
        let mut intervals: Vec<(f64, f64)> =
            match self.grid.as_ref().and_then(|g| g.candidates(a, b)) {
                Some(near) => near
                    .iter()
                    .filter_map(|&i| clip(a, b, &self.shadows[i as usize].0))
                    .collect(),
                None => self
                    .shadows
                    .iter()
                    .filter_map(|s| clip(a, b, &s.0))
                    .collect(),
            };
        intervals.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut merged: Vec<(f64, f64)> = Vec::with_capacity(intervals.len());
        for (lo, hi) in intervals {
            match merged.last_mut() {
                Some(last) if lo <= last.1 => last.1 = last.1.max(hi),
                _ => merged.push((lo, hi)),
            }
        }
        merged
    }
}

impl Shadow {
    /// The shadow of a front triangle seen from `eye`, or along `parallel` for an orthographic
    /// camera.
    fn of_triangle(
        p: [DVec3; 3],
        eye: DVec3,
        parallel: Option<DVec3>,
        tolerance: f64,
    ) -> Option<Shadow> {
        let face_normal = (p[1] - p[0]).cross(p[2] - p[0]).try_normalize()?;
        let centroid = (p[0] + p[1] + p[2]) / 3.0;
        // The eye is on the face's outer side; the shadow is beyond the plane by more than the
        // tolerance, so points on the face itself stay visible.
        let outward = match parallel {
            Some(d) => -d,
            None => eye - centroid,
        };
        let n = if face_normal.dot(outward) >= 0.0 {
            face_normal
        } else {
            -face_normal
        };
        let beyond = HalfSpace {
            normal: -n,
            offset: -n.dot(p[0]) + tolerance,
        };
        let mut sides = [beyond; 4];
        for i in 0..3 {
            let (u, v) = (p[i], p[(i + 1) % 3]);
            let normal = match parallel {
                Some(d) => (v - u).cross(d),
                None => (u - eye).cross(v - eye),
            }
            .try_normalize()?;
            // Oriented so that the triangle is inside, and widened by the tolerance.
            let normal = if normal.dot(centroid - u) >= 0.0 {
                normal
            } else {
                -normal
            };
            sides[i + 1] = HalfSpace {
                normal,
                offset: normal.dot(u) - tolerance,
            };
        }
        Some(Shadow(sides))
    }
}

/// The interval of t ∈ [0, 1] where a + t·(b − a) is inside every half-space (Cyrus–Beck).
fn clip(a: DVec3, b: DVec3, halves: &[HalfSpace]) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for h in halves {
        let (va, vb) = (h.value(a), h.value(b));
        match (va >= 0.0, vb >= 0.0) {
            (true, true) => {}
            (false, false) => return None,
            (inside_a, _) => {
                let t = va / (va - vb);
                if inside_a {
                    hi = hi.min(t);
                } else {
                    lo = lo.max(t);
                }
            }
        }
        if lo > hi {
            return None;
        }
    }
    (hi > lo).then_some((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;
    use rotviz_core::figure::{Camera, Color, Mesh};

    /// A unit cube (half extent 0.5) at the origin, seen from +z, in either projection.
    fn cube_frame(projection: Projection) -> Frame {
        let corners: Vec<Vec3> = (0..8)
            .map(|i| {
                let s = |k: usize| if (i >> k) & 1 == 1 { 0.5 } else { -0.5 };
                Vec3::new(s(0), s(1), s(2))
            })
            .collect();
        let mut triangles = Vec::new();
        let mut normals = Vec::new();
        for axis in 0..3 {
            for sign in [-1.0f32, 1.0] {
                let n = Vec3::AXES[axis] * sign;
                let (u, w) = ((axis + 1) % 3, (axis + 2) % 3);
                let pick = |bu: usize, bw: usize| {
                    *corners
                        .iter()
                        .find(|c| {
                            (c[axis] > 0.0) == (sign > 0.0)
                                && (c[u] > 0.0) == (bu == 1)
                                && (c[w] > 0.0) == (bw == 1)
                        })
                        .unwrap()
                };
                let (p0, mut p1, p2, mut p3) = (pick(0, 0), pick(1, 0), pick(1, 1), pick(0, 1));
                if (p1 - p0).cross(p2 - p0).dot(n) < 0.0 {
                    std::mem::swap(&mut p1, &mut p3);
                }
                triangles.push([p0, p1, p2]);
                triangles.push([p0, p2, p3]);
                normals.extend([n, n]);
            }
        }
        Frame {
            background: Color::WHITE,
            camera: Camera {
                eye: Vec3::new(0.0, 0.0, 10.0),
                target: Vec3::ZERO,
                up: Vec3::Y,
                projection,
                window: Camera::WHOLE,
            },
            light: Vec3::Z,
            meshes: vec![Mesh {
                triangles,
                normals,
                vertex_normals: vec![],
                color: Color::WHITE,
                convex: true,
            }],
            lines: vec![],
            casings: Vec::new(),
            labels: vec![],
            label_halo: None,
            typeface: Default::default(),
            captions: vec![],
            overlay: vec![],
        }
    }

    fn both_projections() -> [Occluders; 2] {
        [
            Projection::Orthographic { height: 4.0 },
            Projection::Perspective { fov_y: 0.5 },
        ]
        .map(|projection| {
            let frame = cube_frame(projection);
            Occluders::of_frame(&frame, frame.view_projection(16.0 / 9.0))
        })
    }

    fn assert_intervals(got: &[(f64, f64)], want: &[(f64, f64)], tol: f64) {
        assert_eq!(got.len(), want.len(), "{got:?} vs {want:?}");
        for (g, w) in got.iter().zip(want) {
            assert!(
                (g.0 - w.0).abs() < tol && (g.1 - w.1).abs() < tol,
                "{got:?} vs {want:?}"
            );
        }
    }

    fn d(x: f64, y: f64, z: f64) -> DVec3 {
        DVec3::new(x, y, z)
    }

    #[test]
    fn only_the_faces_towards_the_eye_hide() {
        for occluders in both_projections() {
            // The top face (two triangles) alone faces the eye on +z; the sides are edge-on.
            assert_eq!(occluders.shadows.len(), 2);
        }
    }

    #[test]
    fn a_segment_in_front_is_visible() {
        for occluders in both_projections() {
            assert!(
                occluders
                    .hidden_intervals(d(-0.4, 0.1, 1.0), d(0.4, -0.1, 1.0))
                    .is_empty()
            );
            // Beside the box, at any depth.
            assert!(
                occluders
                    .hidden_intervals(d(2.0, 0.0, 1.0), d(2.0, 0.0, -3.0))
                    .is_empty()
            );
        }
    }

    #[test]
    fn a_segment_behind_is_hidden_whole() {
        for occluders in both_projections() {
            let got = occluders.hidden_intervals(d(-0.2, 0.1, -2.0), d(0.2, -0.1, -2.0));
            assert_intervals(&got, &[(0.0, 1.0)], 1e-12);
        }
    }

    #[test]
    fn a_segment_passing_behind_is_hidden_in_the_middle() {
        let [ortho, persp] = both_projections();
        // Orthographic: hidden exactly where |x| ≤ 0.5, t = (x + 3) / 6.
        let got = ortho.hidden_intervals(d(-3.0, 0.0, -2.0), d(3.0, 0.0, -2.0));
        assert_intervals(&got, &[(2.5 / 6.0, 3.5 / 6.0)], 1e-5);
        // Perspective from z = 10: the top face (z = 0.5) covers |x| ≤ 0.5 · 12 / 9.5 at z = −2.
        let half = 0.5 * 12.0 / 9.5;
        let got = persp.hidden_intervals(d(-3.0, 0.0, -2.0), d(3.0, 0.0, -2.0));
        assert_intervals(&got, &[((3.0 - half) / 6.0, (3.0 + half) / 6.0)], 1e-5);
    }

    #[test]
    fn a_segment_through_the_box_is_hidden_inside_it() {
        for occluders in both_projections() {
            // From the centre up through the top face: hidden below z = 0.5, visible above.
            let got = occluders.hidden_intervals(d(0.0, 0.0, 0.0), d(0.0, 0.0, 2.0));
            assert_intervals(&got, &[(0.0, 0.25)], 1e-4);
            // And down out of the bottom: hidden all the way (under the box as seen from +z).
            let got = occluders.hidden_intervals(d(0.1, 0.1, 0.0), d(0.1, 0.1, -2.0));
            assert_intervals(&got, &[(0.0, 1.0)], 1e-12);
        }
    }

    #[test]
    fn the_boxs_own_edges_and_faces_stay_visible() {
        for occluders in both_projections() {
            // An edge of the top face, and a line in the top face across its diagonal.
            assert!(
                occluders
                    .hidden_intervals(d(-0.5, 0.5, 0.5), d(0.5, 0.5, 0.5))
                    .is_empty()
            );
            assert!(
                occluders
                    .hidden_intervals(d(-0.5, 0.5, 0.5), d(0.5, -0.5, 0.5))
                    .is_empty()
            );
            assert!(
                occluders
                    .hidden_intervals(d(0.5, -0.5, 0.5), d(-0.5, 0.5, 0.5))
                    .is_empty()
            );
        }
    }

    #[test]
    fn a_segment_parallel_to_a_face_just_beneath_it_is_hidden() {
        for occluders in both_projections() {
            // Parallel to the top face, inside the box, crossing the quad's diagonal: no gap.
            let got = occluders.hidden_intervals(d(-0.3, 0.3, 0.49), d(0.3, -0.2, 0.49));
            assert_intervals(&got, &[(0.0, 1.0)], 1e-12);
        }
    }

    #[test]
    fn an_edge_under_the_top_face_is_hidden_and_the_silhouette_is_not() {
        let [ortho, persp] = both_projections();
        // Seen straight down orthographically, the bottom face's edges lie on the silhouette of
        // the top face: the widening makes them hidden, as the depth test makes them in raster.
        let got = ortho.hidden_intervals(d(-0.5, 0.5, -0.5), d(0.5, 0.5, -0.5));
        assert_intervals(&got, &[(0.0, 1.0)], 1e-6);
        // In perspective, the bottom edges are inside the top face's outline: hidden.
        let got = persp.hidden_intervals(d(-0.5, 0.5, -0.5), d(0.5, 0.5, -0.5));
        assert_intervals(&got, &[(0.0, 1.0)], 1e-6);
        // A vertical edge runs down the side, seen end-on orthographically, or inside the
        // outline in perspective: visible only at the top (t = 0 end here).
        let got = persp.hidden_intervals(d(0.5, 0.5, 0.5), d(0.5, 0.5, -0.5));
        assert_eq!(got.len(), 1);
        assert!(got[0].0 < 1e-4 && (got[0].1 - 1.0).abs() < 1e-12, "{got:?}");
    }

    /// A bumpy sphere of many faces (a dense mesh, so the grid is built), in a frame of either
    /// projection.
    fn dense_frame(projection: Projection) -> Frame {
        let mut frame = cube_frame(projection);
        let (rows, columns) = (24usize, 48usize);
        let at = |i: usize, j: usize| {
            let (th, ph) = (
                std::f32::consts::PI * i as f32 / rows as f32,
                std::f32::consts::TAU * j as f32 / columns as f32,
            );
            let r = 0.8 + 0.15 * (5.0 * ph).sin() * (3.0 * th).sin();
            Vec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()) * r
        };
        let mut triangles = Vec::new();
        for i in 0..rows {
            for j in 0..columns {
                let [a, b, c, e] = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
                triangles.extend([[a, b, c], [a, c, e]]);
            }
        }
        frame.meshes[0].normals = triangles
            .iter()
            .map(|t| (t[1] - t[0]).cross(t[2] - t[0]).normalize_or_zero())
            .collect();
        frame.meshes[0].triangles = triangles;
        frame.meshes[0].convex = false;
        frame.camera.eye = Vec3::new(3.0, -4.0, 6.0);
        frame
    }

    #[test]
    fn the_grid_hides_exactly_what_every_face_hides() {
        for projection in [
            Projection::Orthographic { height: 3.0 },
            Projection::Perspective { fov_y: 0.6 },
        ] {
            let frame = dense_frame(projection);
            let with_grid = Occluders::of_frame(&frame, frame.view_projection(16.0 / 9.0));
            assert!(
                with_grid.grid.is_some(),
                "{} faces",
                with_grid.shadows.len()
            );
            let every_face = Occluders {
                grid: None,
                ..with_grid.clone()
            };
            // Segments all over and through the body, short and long, and points.
            let mut seed = 3u64;
            let mut next = || {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((seed >> 11) as f64 / (1u64 << 53) as f64) * 3.0 - 1.5
            };
            let mut hidden = 0;
            for k in 0..3000 {
                let a = d(next(), next(), next());
                let b = if k % 3 == 0 {
                    a + d(next(), next(), next()) * 0.05
                } else {
                    d(next(), next(), next())
                };
                let want = every_face.hidden_intervals(a, b);
                assert_eq!(with_grid.hidden_intervals(a, b), want, "{a} to {b}");
                assert_eq!(with_grid.hides(a), every_face.hides(a), "{a}");
                hidden += usize::from(!want.is_empty());
            }
            assert!(hidden > 500, "only {hidden} segments pass behind the body");
        }
    }
}
