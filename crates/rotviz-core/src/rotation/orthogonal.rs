//! Orthogonal matrices (Examples 3–8): construction from rows, checks, elementary rotations,
//! infinitesimal rotations `I + ε`.

use glam::{DMat3, DVec3};

/// Why a matrix is not a proper rotation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OrthogonalityError {
    #[error("matrix is not orthogonal: max |AᵀA − I| = {deviation:.3e} exceeds {tolerance:.0e}")]
    /// AᵀA differs from the identity beyond the tolerance.
    NotOrthogonal {
        /// max |AᵀA − I|.
        deviation: f64,
        /// The largest deviation allowed.
        tolerance: f64,
    },
    #[error("matrix is orthogonal but improper (det = {det:.6}): a reflection is not a rotation")]
    /// Orthogonal with determinant −1: a reflection.
    Improper {
        /// The determinant.
        det: f64,
    },
    #[error("matrix entry a{row}{col} is not finite ({value})")]
    /// An entry is not finite.
    NotFinite {
        /// Its row, 1 to 3.
        row: usize,
        /// Its column, 1 to 3.
        col: usize,
        /// The entry.
        value: f64,
    },
}

/// A matrix written as the book writes it, row by row: `rows[i][j] = a_(i+1)(j+1)`.
pub fn from_rows(rows: [[f64; 3]; 3]) -> DMat3 {
    DMat3::from_cols_array_2d(&rows).transpose()
}

/// The rows of a matrix, `rows(m)[i][j] = a_(i+1)(j+1)`.
pub fn rows(m: DMat3) -> [[f64; 3]; 3] {
    m.transpose().to_cols_array_2d()
}

/// Largest entry of `|AᵀA − I|`.
pub fn orthogonality_deviation(m: DMat3) -> f64 {
    let d = m.transpose() * m - DMat3::IDENTITY;
    d.to_cols_array()
        .iter()
        .fold(0.0_f64, |acc, v| acc.max(v.abs()))
}

/// Checks that `m` is a proper rotation: finite, `AᵀA = I` within `tolerance`, `det = +1`.
pub fn validate_rotation(m: DMat3, tolerance: f64) -> Result<(), OrthogonalityError> {
    for (i, row) in rows(m).iter().enumerate() {
        for (j, &value) in row.iter().enumerate() {
            if !value.is_finite() {
                return Err(OrthogonalityError::NotFinite {
                    row: i + 1,
                    col: j + 1,
                    value,
                });
            }
        }
    }
    let deviation = orthogonality_deviation(m);
    if deviation > tolerance {
        return Err(OrthogonalityError::NotOrthogonal {
            deviation,
            tolerance,
        });
    }
    let det = m.determinant();
    if det < 0.0 {
        return Err(OrthogonalityError::Improper { det });
    }
    Ok(())
}

/// Active rotation of vectors by `angle` (right-handed) about coordinate axis `axis` (0, 1, 2).
pub fn elementary(axis: usize, angle: f64) -> DMat3 {
    let (s, c) = angle.sin_cos();
    match axis {
        0 => from_rows([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]),
        1 => from_rows([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]),
        2 => from_rows([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]),
        _ => panic!("axis index {axis} out of range 0..3"),
    }
}

/// Passive rotation: coordinates of a fixed vector in axes turned by `angle` about `axis`.
/// `passive_elementary(2, φ)` is the book's `D(φ)`, `passive_elementary(0, θ)` its `C(θ)`.
pub fn passive_elementary(axis: usize, angle: f64) -> DMat3 {
    elementary(axis, angle).transpose()
}

/// The antisymmetric matrix `[v]×` with `[v]× w = v × w`.
pub fn skew(v: DVec3) -> DMat3 {
    from_rows([[0.0, -v.z, v.y], [v.z, 0.0, -v.x], [-v.y, v.x, 0.0]])
}

/// The infinitesimal rotation `I + ε` of Example 8, `ε = [dΩ]×` antisymmetric; orthogonal to
/// first order only (`(I + ε)⁻¹ = I − ε`).
pub fn infinitesimal(d_omega: DVec3) -> DMat3 {
    DMat3::IDENTITY + skew(d_omega)
}
