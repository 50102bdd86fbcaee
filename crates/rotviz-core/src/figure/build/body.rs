//! The body: the box's faces (one colour, lit) and its edges.

use glam::{DMat3, DVec3};

use super::*;
use crate::figure::frame::*;
use crate::scene::{Element, HiddenStyle};

impl Figure {
    pub(super) fn box_mesh(&self, to_space: DMat3, color: Color) -> Mesh {
        let corners = self.corners(to_space);
        let mut triangles = Vec::with_capacity(12);
        let mut normals = Vec::with_capacity(12);
        for axis in 0..3 {
            for sign in [-1.0, 1.0] {
                let normal = to_space * (DVec3::AXES[axis] * sign);
                let face: Vec<usize> = (0..8)
                    .filter(|&i| ((i >> axis) & 1 == 1) == (sign > 0.0))
                    .collect();
                // Corners of a face, ordered around it: the two other axes' bits in Gray order.
                let (u, w) = ((axis + 1) % 3, (axis + 2) % 3);
                let pick = |bu: usize, bw: usize| {
                    face.iter()
                        .copied()
                        .find(|&i| (i >> u) & 1 == bu && (i >> w) & 1 == bw)
                        .unwrap()
                };
                let quad = [pick(0, 0), pick(1, 0), pick(1, 1), pick(0, 1)];
                let [p0, p1, p2, p3] = quad.map(|i| v(corners[i]));
                let n = v(normal);
                // Wind counter-clockwise seen from outside.
                let (p1, p3) = if (p1 - p0).cross(p2 - p0).dot(n) < 0.0 {
                    (p3, p1)
                } else {
                    (p1, p3)
                };
                triangles.push([p0, p1, p2]);
                triangles.push([p0, p2, p3]);
                normals.push(n);
                normals.push(n);
            }
        }
        Mesh {
            triangles,
            normals,
            vertex_normals: Vec::new(),
            color,
            convex: true,
        }
    }

    /// The box's corners in space; corner i has bit k set where its k-th coordinate is +.
    pub(super) fn corners(&self, to_space: DMat3) -> [DVec3; 8] {
        let h = self.half_extents;
        std::array::from_fn(|i| {
            let sign = |k: usize| if (i >> k) & 1 == 1 { 1.0 } else { -1.0 };
            to_space * (self.body_offset + DVec3::new(sign(0) * h.x, sign(1) * h.y, sign(2) * h.z))
        })
    }

    pub(super) fn box_edges(&self, to_space: DMat3) -> Vec<Line> {
        let corners = self.corners(to_space);
        let edges = self.look(Element::Edges, "");
        let mut out = Vec::with_capacity(12);
        for i in 0..8usize {
            for k in 0..3 {
                let j = i | (1 << k);
                if j != i {
                    out.push(Line {
                        points: vec![v(corners[i]), v(corners[j])],
                        color: edges.color,
                        width: edges.width,
                        dash: None,
                        hidden: self.edge_hidden(),
                        arrow: None,
                    });
                }
            }
        }
        out
    }

    /// How the body's hidden edges are drawn.
    pub(super) fn edge_hidden(&self) -> Hidden {
        match self.spec.hidden {
            HiddenStyle::Shown => Hidden::Shown,
            HiddenStyle::Omitted => Hidden::Omitted,
            HiddenStyle::Faded => Hidden::Faded { opacity: 0.25 },
            HiddenStyle::Dashed => Hidden::Dashed {
                dash: Dash { on: 5.0, off: 4.0 },
                opacity: 0.55,
            },
        }
    }
}
