//! Moments of inertia (Theorems 3 and 4): the parallelepiped, a general tensor and its
//! principal axes, the parallel-axis shift, kinetic energy and angular momentum.

use glam::{DMat3, DVec3};

/// Principal moments of a homogeneous box of mass `m` with half-extents (a, b, c) along body
/// x′, y′, z′ (edges 2a, 2b, 2c), about its centre: `I1 = m(b² + c²)/3`, `I2 = m(a² + c²)/3`,
/// `I3 = m(a² + b²)/3`. The chapter's Example 14 box "with edges 2a, 2a, 2b" is half-extents
/// (a, a, b).
pub fn box_moments(mass: f64, half_extents: DVec3) -> DVec3 {
    let s = half_extents * half_extents;
    DVec3::new(s.y + s.z, s.x + s.z, s.x + s.y) * (mass / 3.0)
}

/// Shifts an inertia tensor about the centre of mass to the point at `offset` from it
/// (parallel axes): `I_O = I_cm + m(|d|² 1 − d dᵀ)`.
pub fn parallel_axis(tensor_cm: DMat3, mass: f64, offset: DVec3) -> DMat3 {
    let outer = DMat3::from_cols(offset * offset.x, offset * offset.y, offset * offset.z);
    tensor_cm + (DMat3::IDENTITY * offset.length_squared() - outer) * mass
}

/// Why a set of moments cannot belong to a body.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InertiaError {
    #[error("principal moments must be positive and finite, got {0:?}")]
    /// A moment is zero, negative or not finite.
    NotPositive([f64; 3]),
    #[error(
        "principal moments {0:?} violate the triangle inequality I1 + I2 ≥ I3 (and cyclic): no body has them"
    )]
    /// One moment exceeds the sum of the other two.
    Triangle([f64; 3]),
}

/// Checks that principal moments belong to some body: positive, finite and each at most the sum
/// of the other two (to a relative 1e-12, so that a flat plate is allowed).
pub fn check_moments(moments: DVec3) -> Result<(), InertiaError> {
    let m = moments.to_array();
    if m.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
        return Err(InertiaError::NotPositive(m));
    }
    let slack = 1e-12 * (m[0] + m[1] + m[2]);
    for i in 0..3 {
        if m[i] > m[(i + 1) % 3] + m[(i + 2) % 3] + slack {
            return Err(InertiaError::Triangle(m));
        }
    }
    Ok(())
}

/// Principal moments and axes of a symmetric tensor, by cyclic Jacobi rotations: returns the
/// moments in ascending order and the matrix whose columns are the matching unit axes (a proper
/// rotation), so that `tensor = axes · diag(moments) · axesᵀ`.
#[allow(clippy::needless_range_loop)] // index loops read as the textbook's Jacobi rotation
pub fn principal_axes(tensor: DMat3) -> (DVec3, DMat3) {
    let mut a = tensor.to_cols_array_2d();
    let mut v = DMat3::IDENTITY.to_cols_array_2d();
    for _sweep in 0..64 {
        let off = a[0][1].powi(2) + a[0][2].powi(2) + a[1][2].powi(2);
        let scale = a[0][0].powi(2) + a[1][1].powi(2) + a[2][2].powi(2);
        if off <= 1e-34 * scale {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            // The rotation in the (p, q) plane that zeroes a[p][q] (Golub & Van Loan 8.4).
            let tau = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = tau.signum() / (tau.abs() + (1.0 + tau * tau).sqrt());
            let t = if tau == 0.0 { 1.0 } else { t };
            let c = 1.0 / (1.0 + t * t).sqrt();
            let s = t * c;
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
            for k in 0..3 {
                // v is stored by columns: v[col][row]; rotate columns p and q.
                let (vp, vq) = (v[p][k], v[q][k]);
                v[p][k] = c * vp - s * vq;
                v[q][k] = s * vp + c * vq;
            }
        }
    }
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| a[i][i].total_cmp(&a[j][j]));
    let moments = DVec3::new(
        a[order[0]][order[0]],
        a[order[1]][order[1]],
        a[order[2]][order[2]],
    );
    let mut axes = DMat3::from_cols(
        DVec3::from_array(v[order[0]]),
        DVec3::from_array(v[order[1]]),
        DVec3::from_array(v[order[2]]),
    );
    if axes.determinant() < 0.0 {
        axes.z_axis = -axes.z_axis;
    }
    (moments, axes)
}

/// Kinetic energy `T = ½ ω·Iω` for principal moments and ω in principal axes (Theorem 4).
pub fn kinetic_energy(moments: DVec3, omega: DVec3) -> f64 {
    0.5 * omega.dot(moments * omega)
}

/// Angular momentum `L = Iω` in principal axes (Theorem 3).
pub fn angular_momentum(moments: DVec3, omega: DVec3) -> DVec3 {
    moments * omega
}

/// The body's axis of symmetry (the index of the moment that differs from the other two), if
/// two of its principal moments are equal to 1e-9.
pub fn symmetry_axis(moments: DVec3) -> Option<usize> {
    let m = moments.to_array();
    let equal = |i: usize, j: usize| (m[i] - m[j]).abs() <= 1e-9 * m[i].abs().max(m[j].abs());
    (0..3).find(|&k| {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        equal(i, j) && !equal(i, k)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rotation::EulerAngles;

    #[test]
    fn symmetric_bodies_have_their_axis_found() {
        assert_eq!(symmetry_axis(DVec3::new(2.0, 2.0, 3.0)), Some(2));
        assert_eq!(symmetry_axis(DVec3::new(1.0, 2.0, 2.0)), Some(0));
        assert_eq!(symmetry_axis(DVec3::new(2.0, 1.0, 2.0)), Some(1));
        assert_eq!(symmetry_axis(DVec3::new(1.0, 2.0, 3.0)), None);
        assert_eq!(symmetry_axis(DVec3::splat(2.0)), None);
    }

    #[test]
    fn principal_axes_diagonalise() {
        let r = EulerAngles::new(0.3, 1.1, -0.7).matrix();
        let d = DMat3::from_diagonal(DVec3::new(2.0, 3.0, 4.5));
        let tensor = r * d * r.transpose();
        let (moments, axes) = principal_axes(tensor);
        assert!((moments - DVec3::new(2.0, 3.0, 4.5)).abs().max_element() < 1e-13);
        let rebuilt = axes * DMat3::from_diagonal(moments) * axes.transpose();
        assert!(
            (rebuilt - tensor)
                .to_cols_array()
                .iter()
                .all(|x| x.abs() < 1e-13)
        );
        assert!((axes.determinant() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn parallel_axis_shift_of_a_box() {
        let m = 2.0;
        let cm = DMat3::from_diagonal(box_moments(m, DVec3::new(1.0, 0.5, 0.25)));
        let shifted = parallel_axis(cm, m, DVec3::new(0.0, 0.0, 0.8));
        assert!((shifted.x_axis.x - (cm.x_axis.x + m * 0.64)).abs() < 1e-15);
        assert!((shifted.z_axis.z - cm.z_axis.z).abs() < 1e-15);
    }

    #[test]
    fn moments_must_be_physical() {
        assert!(check_moments(DVec3::new(1.0, 2.0, 3.0)).is_ok());
        assert!(check_moments(DVec3::new(1.0, 1.0, 2.0)).is_ok());
        assert!(matches!(
            check_moments(DVec3::new(1.0, 1.0, 2.5)),
            Err(InertiaError::Triangle(_))
        ));
        assert!(matches!(
            check_moments(DVec3::new(0.0, 1.0, 1.0)),
            Err(InertiaError::NotPositive(_))
        ));
        assert!(matches!(
            check_moments(DVec3::new(f64::NAN, 1.0, 1.0)),
            Err(InertiaError::NotPositive(_))
        ));
    }
}
