//! Bodies of parts and meshes: their surfaces tessellated once in body axes, turned into space
//! each frame, with their feature edges and the silhouettes of their curved parts.

use std::collections::HashMap;

use glam::{DMat3, DVec3};

use super::*;
use crate::dynamics::Primitive;
use crate::figure::frame::*;
use crate::scene::{Element, Part, Shape};

/// Facets round a cylinder, and the rows and columns of a sphere or ellipsoid.
const AROUND: usize = 48;
const ROWS: usize = 24;
/// Edges between faces that meet at more than this angle are drawn (a mesh's creases).
const CREASE_DEGREES: f64 = 30.0;

/// One piece of the body's surface, in body axes.
#[derive(Debug, Clone)]
pub(crate) struct Piece {
    triangles: Vec<[DVec3; 3]>,
    /// One per triangle: the face's.
    normals: Vec<DVec3>,
    /// A smooth piece's normals at each triangle's corners (empty for a flat one).
    corner_normals: Vec<[DVec3; 3]>,
    convex: bool,
    centre: DVec3,
    /// Feature edges, as polylines.
    edges: Vec<Vec<DVec3>>,
    /// A curved part, whose outline against the eye is drawn as an edge each frame.
    curved: Option<Part>,
}

impl Piece {
    fn flat(convex: bool, centre: DVec3) -> Piece {
        Piece {
            triangles: Vec::new(),
            normals: Vec::new(),
            corner_normals: Vec::new(),
            convex,
            centre,
            edges: Vec::new(),
            curved: None,
        }
    }
}

/// The pieces of a body of parts or a mesh (none for the box, which the figure draws itself).
pub(crate) fn pieces(shape: &Shape) -> Vec<Piece> {
    match shape {
        Shape::Box => Vec::new(),
        Shape::Parts(parts) => parts.iter().flat_map(part_pieces).collect(),
        Shape::Mesh(triangles) => vec![mesh_piece(triangles)],
    }
}

fn part_pieces(part: &Part) -> Vec<Piece> {
    let place = |p: DVec3| part.rotation * p + part.position;
    let turn = |n: DVec3| (part.rotation * n).normalize();
    let mut pieces = match part.primitive {
        Primitive::Box { half_extents: h } => {
            let corner = |i: usize| {
                DVec3::new(
                    if i & 1 == 1 { h.x } else { -h.x },
                    if i & 2 == 2 { h.y } else { -h.y },
                    if i & 4 == 4 { h.z } else { -h.z },
                )
            };
            // Each face's corners counter-clockwise seen from outside, and its normal.
            let faces = [
                ([0, 2, 3, 1], -DVec3::Z),
                ([4, 5, 7, 6], DVec3::Z),
                ([0, 1, 5, 4], -DVec3::Y),
                ([2, 6, 7, 3], DVec3::Y),
                ([0, 4, 6, 2], -DVec3::X),
                ([1, 3, 7, 5], DVec3::X),
            ];
            let mut piece = Piece::flat(true, part.position);
            for (q, n) in faces {
                let [a, b, c, d] = q.map(|i| place(corner(i)));
                piece.triangles.extend([[a, b, c], [a, c, d]]);
                piece.normals.extend([turn(n); 2]);
            }
            for i in 0..8usize {
                for k in 0..3 {
                    let j = i | (1 << k);
                    if j != i {
                        piece.edges.push(vec![place(corner(i)), place(corner(j))]);
                    }
                }
            }
            vec![piece]
        }
        Primitive::Cylinder {
            radius: r,
            half_length: h,
        } => {
            let radial = |k: usize| {
                let a = std::f64::consts::TAU * k as f64 / AROUND as f64;
                DVec3::new(a.cos(), a.sin(), 0.0)
            };
            let mut side = Piece::flat(true, part.position);
            let mut caps = Piece::flat(true, part.position);
            for k in 0..AROUND {
                let (u, w) = (radial(k), radial(k + 1));
                let [p, q] = [u, w].map(|d| place(d * r - DVec3::Z * h));
                let [p2, q2] = [u, w].map(|d| place(d * r + DVec3::Z * h));
                let (nu, nw) = (turn(u), turn(w));
                side.triangles.extend([[p, q, q2], [p, q2, p2]]);
                side.corner_normals.extend([[nu, nw, nw], [nu, nw, nu]]);
                let (bottom, top) = (place(-DVec3::Z * h), place(DVec3::Z * h));
                caps.triangles.extend([[bottom, q, p], [top, p2, q2]]);
                caps.normals.extend([turn(-DVec3::Z), turn(DVec3::Z)]);
            }
            for z in [-h, h] {
                caps.edges.push(
                    (0..=AROUND)
                        .map(|k| place(radial(k) * r + DVec3::Z * z))
                        .collect(),
                );
            }
            side.curved = Some(*part);
            vec![side, caps]
        }
        Primitive::Sphere { radius } => vec![ellipsoid_piece(part, DVec3::splat(radius))],
        Primitive::Ellipsoid { semi_axes } => vec![ellipsoid_piece(part, semi_axes)],
    };
    // Every triangle has its face's normal too (a smooth piece's corners have their own).
    for piece in &mut pieces {
        if piece.normals.len() < piece.triangles.len() {
            piece.normals = piece
                .triangles
                .iter()
                .map(|t| (t[1] - t[0]).cross(t[2] - t[0]).normalize_or_zero())
                .collect();
        }
    }
    pieces
}

fn ellipsoid_piece(part: &Part, semi_axes: DVec3) -> Piece {
    let point = |row: usize, column: usize| {
        let unit = on_unit_sphere(row, ROWS, column, AROUND);
        (
            part.rotation * (unit * semi_axes) + part.position,
            (part.rotation * (unit / semi_axes)).normalize(),
        )
    };
    let mut piece = Piece::flat(true, part.position);
    for [a, b, c] in sphere_grid(ROWS, AROUND, point) {
        piece.triangles.push([a.0, b.0, c.0]);
        piece.corner_normals.push([a.1, b.1, c.1]);
    }
    piece.curved = Some(*part);
    piece
}

/// A mesh's facets (flat) and its creases: edges whose two faces meet at more than 30°.
fn mesh_piece(triangles: &[[DVec3; 3]]) -> Piece {
    let centre = triangles.iter().flatten().copied().sum::<DVec3>() / (3 * triangles.len()) as f64;
    let mut piece = Piece::flat(false, centre);
    let normal = |t: &[DVec3; 3]| (t[1] - t[0]).cross(t[2] - t[0]).normalize_or_zero();
    let key = |p: DVec3| p.to_array().map(|c| (c + 0.0).to_bits());
    // Each undirected edge (by its welded ends): its corners and the normals of its faces.
    type Faces = (DVec3, DVec3, Vec<DVec3>);
    let mut faces_of: HashMap<([u64; 3], [u64; 3]), Faces> = HashMap::new();
    for t in triangles {
        let n = normal(t);
        piece.triangles.push(*t);
        piece.normals.push(n);
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let (ka, kb) = (key(a), key(b));
            let edge = if ka < kb { (ka, kb) } else { (kb, ka) };
            faces_of
                .entry(edge)
                .or_insert_with(|| (a, b, Vec::new()))
                .2
                .push(n);
        }
    }
    let crease = CREASE_DEGREES.to_radians().cos();
    let mut edges: Vec<_> = faces_of
        .into_values()
        .filter(|(_, _, normals)| normals.len() != 2 || normals[0].dot(normals[1]) < crease)
        .map(|(a, b, _)| vec![a, b])
        .collect();
    // In a fixed order (the map's is not), so that frames are the same from run to run.
    edges.sort_by(|x, y| {
        let key = |e: &Vec<DVec3>| [e[0].x, e[0].y, e[0].z, e[1].x, e[1].y, e[1].z];
        key(x)
            .iter()
            .zip(key(y).iter())
            .map(|(a, b)| a.total_cmp(b))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    piece.edges = edges;
    piece
}

impl Figure {
    /// The body's pieces in space, farthest from the eye first (the vector backend paints in
    /// that order), and their edges: feature edges and the outlines of curved parts.
    pub(super) fn solid(
        &self,
        to_space: DMat3,
        color: Color,
        edges: bool,
    ) -> (Vec<Mesh>, Vec<Line>) {
        let eye = self.camera.eye.as_dvec3();
        let mut order: Vec<(f64, usize)> = self
            .pieces
            .iter()
            .enumerate()
            .map(|(i, p)| (-(to_space * p.centre - eye).length(), i))
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut meshes = Vec::with_capacity(order.len());
        let mut lines = Vec::new();
        let look = self.look(Element::Edges, "");
        let edge = |points: Vec<DVec3>| Line {
            points: points.into_iter().map(|p| v(to_space * p)).collect(),
            color: look.color,
            width: look.width,
            dash: None,
            hidden: self.edge_hidden(),
            arrow: None,
        };
        for (_, i) in order {
            let piece = &self.pieces[i];
            let space = |t: &[DVec3; 3]| t.map(|p| v(to_space * p));
            meshes.push(Mesh {
                triangles: piece.triangles.iter().map(space).collect(),
                normals: piece.normals.iter().map(|n| v(to_space * *n)).collect(),
                vertex_normals: piece.corner_normals.iter().map(space).collect(),
                color,
                convex: piece.convex,
            });
            if !edges {
                continue;
            }
            lines.extend(piece.edges.iter().cloned().map(edge));
            if let Some(part) = &piece.curved {
                let toward = (to_space * part.position - eye).normalize_or(DVec3::Z);
                // The view direction in the part's own axes.
                let d = (to_space * part.rotation).transpose() * toward;
                for outline in outlines(part, d) {
                    lines.push(edge(outline));
                }
            }
        }
        (meshes, lines)
    }
}

/// Where a curved part turns away from the eye (seen along `d`, own axes), in body axes.
fn outlines(part: &Part, d: DVec3) -> Vec<Vec<DVec3>> {
    let place = |p: DVec3| part.rotation * p + part.position;
    match part.primitive {
        Primitive::Cylinder {
            radius,
            half_length,
        } => {
            let n = DVec3::Z.cross(d);
            if n.length() < 1e-6 {
                return Vec::new();
            }
            let n = n.normalize() * radius;
            [n, -n]
                .iter()
                .map(|s| {
                    vec![
                        place(*s - DVec3::Z * half_length),
                        place(*s + DVec3::Z * half_length),
                    ]
                })
                .collect()
        }
        Primitive::Sphere { radius } => vec![ellipse_outline(DVec3::splat(radius), d, &place)],
        Primitive::Ellipsoid { semi_axes } => vec![ellipse_outline(semi_axes, d, &place)],
        Primitive::Box { .. } => Vec::new(),
    }
}

/// The ellipsoid's outline seen along d: x = S y for the unit y on the great circle
/// perpendicular to S d (S the semi-axes), where the normal S⁻¹ y is perpendicular to d.
fn ellipse_outline(semi_axes: DVec3, d: DVec3, place: &dyn Fn(DVec3) -> DVec3) -> Vec<DVec3> {
    let m = (d / semi_axes).normalize_or(DVec3::Z);
    let e1 = any_perpendicular(m);
    let e2 = m.cross(e1);
    (0..=AROUND * 2)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / (AROUND * 2) as f64;
            place((e1 * a.cos() + e2 * a.sin()) * semi_axes)
        })
        .collect()
}
