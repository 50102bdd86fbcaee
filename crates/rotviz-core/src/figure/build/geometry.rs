//! Points and turns the figure's parts are built from: the grid curved surfaces are
//! tessellated on, a perpendicular, Rodrigues' rotation.

use std::f64::consts::PI;

use glam::DVec3;

/// The unit vector at polar row `row` of `rows` (from +z) and azimuth column `column` of
/// `columns`: the grid an ellipsoid is tessellated on.
pub(super) fn on_unit_sphere(row: usize, rows: usize, column: usize, columns: usize) -> DVec3 {
    let polar = PI * row as f64 / rows as f64;
    let azimuth = std::f64::consts::TAU * column as f64 / columns as f64;
    DVec3::new(
        polar.sin() * azimuth.cos(),
        polar.sin() * azimuth.sin(),
        polar.cos(),
    )
}

/// The triangles of a surface on the grid of [`on_unit_sphere`], each corner a point and its
/// normal from `point(row, column)`: counter-clockwise seen from outside, the poles' degenerate
/// triangles skipped.
pub(super) fn sphere_grid(
    rows: usize,
    columns: usize,
    point: impl Fn(usize, usize) -> (DVec3, DVec3),
) -> Vec<[(DVec3, DVec3); 3]> {
    let mut out = Vec::with_capacity(2 * rows * columns);
    for row in 0..rows {
        for column in 0..columns {
            let [a, b, c, d] = [
                point(row, column),
                point(row + 1, column),
                point(row + 1, column + 1),
                point(row, column + 1),
            ];
            if row > 0 {
                out.push([a, b, d]);
            }
            if row + 1 < rows {
                out.push([b, c, d]);
            }
        }
    }
    out
}

pub(super) fn any_perpendicular(n: DVec3) -> DVec3 {
    let helper = if n.z.abs() < 0.9 { DVec3::Z } else { DVec3::X };
    (helper - n * helper.dot(n)).normalize()
}

/// Active rotation of `p` about the unit `axis` by `angle` (Rodrigues).
pub(super) fn rotate(p: DVec3, axis: DVec3, angle: f64) -> DVec3 {
    let (s, c) = angle.sin_cos();
    p * c + axis.cross(p) * s + axis * axis.dot(p) * (1.0 - c)
}
