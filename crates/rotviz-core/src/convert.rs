//! `rotviz convert`: one rotation in every representation the book uses.

use std::fmt::Write as _;

use glam::DMat3;
use serde::Serialize;

use crate::rotation::{
    AxisAngle, CayleyKlein, Convention, EulerAngles, EulerParameters, RotationError, from_rows,
    rows, validate_rotation,
};

/// A matrix given by a user must be orthogonal to this tolerance.
pub const MATRIX_TOLERANCE: f64 = 1e-9;
/// Euler parameters given by a user must have unit norm to this tolerance.
pub const QUATERNION_TOLERANCE: f64 = 1e-9;

/// What the user gave.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RotationInput {
    /// Euler angles in radians, in the given convention.
    Euler(EulerAngles),
    /// The passive matrix `A`, row by row.
    Matrix([[f64; 3]; 3]),
    /// Euler parameters `e0..e3`.
    EulerParameters([f64; 4]),
}

/// Why the numbers given cannot be read as a rotation's input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InputError {
    /// Not one of the kinds.
    #[error("unknown input {0:?}: euler, matrix or quaternion")]
    UnknownKind(String),
    /// The wrong count of numbers for the kind.
    #[error("{kind} needs {want} numbers, got {got}")]
    Count {
        /// The kind's name.
        kind: &'static str,
        /// How many it takes.
        want: usize,
        /// How many were given.
        got: usize,
    },
    /// Degrees asked of a matrix or Euler parameters.
    #[error("degrees applies to euler only")]
    DegreesNotEuler,
}

impl RotationInput {
    /// The input of `kind` ("euler", "matrix" row by row, "quaternion" e0..e3) from its
    /// numbers, Euler angles in degrees when `degrees`: the one reading of the command line's
    /// `convert` and Python's `rotviz.convert`.
    pub fn from_values(kind: &str, values: &[f64], degrees: bool) -> Result<Self, InputError> {
        let (name, want) = match kind {
            "euler" => ("euler", 3),
            "matrix" => ("matrix", 9),
            "quaternion" => ("quaternion", 4),
            other => return Err(InputError::UnknownKind(other.into())),
        };
        if values.len() != want {
            return Err(InputError::Count {
                kind: name,
                want,
                got: values.len(),
            });
        }
        if degrees && name != "euler" {
            return Err(InputError::DegreesNotEuler);
        }
        let v = values;
        Ok(match name {
            "euler" => {
                let unit = |x: f64| if degrees { x.to_radians() } else { x };
                RotationInput::Euler(EulerAngles::new(unit(v[0]), unit(v[1]), unit(v[2])))
            }
            "matrix" => {
                RotationInput::Matrix([[v[0], v[1], v[2]], [v[3], v[4], v[5]], [v[6], v[7], v[8]]])
            }
            _ => RotationInput::EulerParameters([v[0], v[1], v[2], v[3]]),
        })
    }
}

/// A rotation in every representation. Serialises to the JSON that `rotviz convert --json`
/// prints; the key names are a contract with users' scripts.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    #[serde(skip)]
    /// The convention the Euler angles are in.
    pub convention: Convention,
    /// Canonical Euler angles in the convention, radians.
    pub euler: EulerAngles,
    /// Whether the angles sit at gimbal lock (only a sum or difference of the outer two is determined).
    pub gimbal_lock: bool,
    /// The passive `A`, row by row.
    pub matrix: [[f64; 3]; 3],
    /// Euler parameters (e0, e1, e2, e3) of the rotation.
    pub euler_parameters: [f64; 4],
    /// The Cayley–Klein parameters α, β, γ, δ.
    pub cayley_klein: CayleyKleinJson,
    /// χ of Euler's theorem, in [0, π].
    pub angle: f64,
    /// The axis of Euler's theorem (space coordinates); `None` when χ = 0.
    pub axis: Option<[f64; 3]>,
    /// `None` where only a matrix is known and it sits at gimbal lock.
    pub line_of_nodes: Option<[f64; 3]>,
}

/// Cayley–Klein parameters as `[re, im]` pairs.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct CayleyKleinJson {
    /// α as [real, imaginary].
    pub alpha: [f64; 2],
    /// β as [real, imaginary].
    pub beta: [f64; 2],
    /// γ as [real, imaginary].
    pub gamma: [f64; 2],
    /// δ as [real, imaginary].
    pub delta: [f64; 2],
}

impl From<CayleyKlein> for CayleyKleinJson {
    fn from(c: CayleyKlein) -> Self {
        let pair = |z: num_complex::Complex64| [z.re, z.im];
        Self {
            alpha: pair(c.alpha),
            beta: pair(c.beta),
            gamma: pair(c.gamma),
            delta: pair(c.delta),
        }
    }
}

/// Resolves an input into every representation, validating it.
pub fn summarize(input: RotationInput, convention: Convention) -> Result<Summary, RotationError> {
    let (matrix, euler_parameters, given_angles) = match input {
        RotationInput::Euler(angles) => {
            for value in angles.to_array() {
                if !value.is_finite() {
                    return Err(RotationError::NotFinite {
                        what: "an Euler angle",
                        value,
                    });
                }
            }
            (
                convention.matrix(angles),
                convention.euler_parameters(angles),
                Some(angles),
            )
        }
        RotationInput::Matrix(r) => {
            let a = from_rows(r);
            validate_rotation(a, MATRIX_TOLERANCE)?;
            (a, EulerParameters::from_matrix(a), None)
        }
        RotationInput::EulerParameters(e) => {
            let q = EulerParameters::from_unit(e, QUATERNION_TOLERANCE)?;
            (q.matrix(), q, None)
        }
    };
    let decomposition = convention.decompose(matrix);
    let line_of_nodes = match given_angles {
        Some(angles) => Some(convention.line_of_nodes(angles)),
        None => decomposition.line_of_nodes(convention),
    };
    let theorem = AxisAngle::from_euler_parameters(euler_parameters);
    // `x + 0.0` turns −0 into +0, which scripts and people read more easily.
    let tidy3 = |v: [f64; 3]| v.map(|x| x + 0.0);
    let tidy2 = |v: [f64; 2]| v.map(|x| x + 0.0);
    let ck = CayleyKleinJson::from(CayleyKlein::from_euler_parameters(euler_parameters));
    let e = decomposition.angles;
    Ok(Summary {
        convention,
        euler: EulerAngles::new(e.phi + 0.0, e.theta + 0.0, e.psi + 0.0),
        gimbal_lock: decomposition.gimbal_lock,
        matrix: rows(matrix).map(tidy3),
        euler_parameters: euler_parameters.to_array().map(|x| x + 0.0),
        cayley_klein: CayleyKleinJson {
            alpha: tidy2(ck.alpha),
            beta: tidy2(ck.beta),
            gamma: tidy2(ck.gamma),
            delta: tidy2(ck.delta),
        },
        angle: theorem.angle,
        axis: theorem.axis.map(|v| tidy3(v.to_array())),
        line_of_nodes: line_of_nodes.map(|v| tidy3(v.to_array())),
    })
}

impl Summary {
    /// The one-line JSON object of `rotviz convert --json`. Negative zeros print as 0.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("a summary always serialises")
    }

    /// The passive matrix as a glam matrix.
    pub fn matrix(&self) -> DMat3 {
        from_rows(self.matrix)
    }

    /// A table for people: matrix, angles (radians and degrees), parameters, axis and angle.
    pub fn table(&self) -> String {
        let mut s = String::new();
        let deg = f64::to_degrees;
        let _ = writeln!(s, "Convention        {}", self.convention);
        let _ = writeln!(
            s,
            "Passive matrix A  (x_body = A · x_space; rows are the body axes)"
        );
        for row in &self.matrix {
            let _ = writeln!(
                s,
                "    [{:>12.9} {:>12.9} {:>12.9}]",
                row[0], row[1], row[2]
            );
        }
        let e = self.euler;
        let _ = writeln!(
            s,
            "Euler angles      φ = {:.9} rad ({:.6}°)\n                  θ = {:.9} rad ({:.6}°)\n                  ψ = {:.9} rad ({:.6}°)",
            e.phi,
            deg(e.phi),
            e.theta,
            deg(e.theta),
            e.psi,
            deg(e.psi)
        );
        if self.gimbal_lock {
            let _ = writeln!(
                s,
                "                  gimbal lock: only the first angle is kept (ψ = 0)"
            );
        }
        let [e0, e1, e2, e3] = self.euler_parameters;
        let _ = writeln!(
            s,
            "Euler parameters  e0 = {e0:.9}  e1 = {e1:.9}  e2 = {e2:.9}  e3 = {e3:.9}"
        );
        let ck = &self.cayley_klein;
        let c = |z: [f64; 2]| {
            format!(
                "{:.9} {} {:.9}i",
                z[0],
                if z[1] < 0.0 { '−' } else { '+' },
                z[1].abs()
            )
        };
        let _ = writeln!(
            s,
            "Cayley–Klein      α = {}   β = {}",
            c(ck.alpha),
            c(ck.beta)
        );
        let _ = writeln!(
            s,
            "                  γ = {}   δ = {}",
            c(ck.gamma),
            c(ck.delta)
        );
        let _ = writeln!(
            s,
            "Euler's theorem   χ = {:.9} rad ({:.6}°)",
            self.angle,
            deg(self.angle)
        );
        match self.axis {
            Some(n) => {
                let _ = writeln!(
                    s,
                    "                  axis = ({:.9}, {:.9}, {:.9})",
                    n[0], n[1], n[2]
                );
            }
            None => {
                let _ = writeln!(s, "                  axis: none (no rotation)");
            }
        }
        match self.line_of_nodes {
            Some(n) => {
                let _ = writeln!(
                    s,
                    "Line of nodes     ({:.9}, {:.9}, {:.9})",
                    n[0], n[1], n[2]
                );
            }
            None => {
                let _ = writeln!(s, "Line of nodes     undefined (gimbal lock)");
            }
        }
        s
    }
}
