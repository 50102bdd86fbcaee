//! Euler angles in the book's z-x-z passive convention and the eleven other sequences.

use std::f64::consts::{FRAC_PI_2, PI};
use std::fmt;
use std::str::FromStr;

use glam::{DMat3, DVec3};

use super::orthogonal::{elementary, passive_elementary};
use super::quaternion::EulerParameters;
use super::{GIMBAL_LOCK_TOLERANCE, RotationError};

/// Three Euler angles in radians, named as in the book whatever the sequence: `phi` is the
/// first rotation, `theta` the second, `psi` the third.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EulerAngles {
    /// φ, the first turn (about z), radians.
    pub phi: f64,
    /// θ, the second (about the line of nodes), radians.
    pub theta: f64,
    /// ψ, the third (about z′), radians.
    pub psi: f64,
}

impl EulerAngles {
    /// The angles φ, θ, ψ in radians.
    pub const fn new(phi: f64, theta: f64, psi: f64) -> Self {
        Self { phi, theta, psi }
    }

    /// The angles φ, θ, ψ given in degrees.
    pub fn from_degrees(phi: f64, theta: f64, psi: f64) -> Self {
        Self::new(phi.to_radians(), theta.to_radians(), psi.to_radians())
    }

    /// [φ, θ, ψ].
    pub fn to_array(self) -> [f64; 3] {
        [self.phi, self.theta, self.psi]
    }

    /// The book's passive matrix `A = B(ψ)·C(θ)·D(φ)` (z-x-z).
    pub fn matrix(self) -> DMat3 {
        passive_elementary(2, self.psi)
            * passive_elementary(0, self.theta)
            * passive_elementary(2, self.phi)
    }

    /// The book's Euler parameters for these z-x-z angles (Theorem 8), not sign-normalised:
    /// `e0 = cos(θ/2)cos((φ+ψ)/2)`, `e1 = sin(θ/2)cos((φ−ψ)/2)`, `e2 = sin(θ/2)sin((φ−ψ)/2)`,
    /// `e3 = cos(θ/2)sin((φ+ψ)/2)`.
    pub fn euler_parameters(self) -> EulerParameters {
        let (sh, ch) = (0.5 * self.theta).sin_cos();
        let (ss, cs) = (0.5 * (self.phi + self.psi)).sin_cos();
        let (sd, cd) = (0.5 * (self.phi - self.psi)).sin_cos();
        EulerParameters::new(ch * cs, sh * cd, sh * sd, ch * ss)
    }

    /// The line of nodes `(cos φ, sin φ, 0)` in space coordinates (z-x-z).
    pub fn line_of_nodes(self) -> DVec3 {
        let (s, c) = self.phi.sin_cos();
        DVec3::new(c, s, 0.0)
    }
}

/// A coordinate axis of a rotation sequence.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// The x axis.
    X,
    /// The y axis.
    Y,
    /// The z axis.
    Z,
}

impl Axis {
    /// 0, 1 or 2.
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }

    fn letter(self) -> char {
        ['x', 'y', 'z'][self.index()]
    }

    fn unit(self) -> DVec3 {
        DVec3::AXES[self.index()]
    }
}

/// How the three rotations compose: about which axes the second and third turn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Composition {
    /// About the axes as moved by the rotations before (the book's: z, then the line of nodes,
    /// then the body z′).
    Intrinsic,
    /// About the fixed space axes.
    Extrinsic,
}

/// How the matrix built from the angles relates to the passive `A`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sense {
    /// The angles turn the axes (the body): `A` is the product of passive elementary matrices,
    /// `A = Mᵀ` where `M` is the active product. The book's convention.
    Passive,
    /// The angles' active product `M` itself maps space coordinates to body coordinates:
    /// `A = M` (as in books that write `x′ = R x` with counter-clockwise `R`).
    Active,
}

/// An Euler-angle convention: a sequence of three axes (12 valid ones), intrinsic or
/// extrinsic, passive or active. Written `zxz-passive` (intrinsic is the default) or
/// `zyx-extrinsic-active`.
///
/// With `M` the active product (intrinsic `M = R_i(φ)R_j(θ)R_k(ψ)`, extrinsic
/// `M = R_k(ψ)R_j(θ)R_i(φ)`), the passive matrix is `A = Mᵀ` (passive) or `A = M` (active).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Convention {
    /// The axes of the three turns, in order.
    pub axes: [Axis; 3],
    /// Intrinsic (about the turned axes) or extrinsic (about fixed ones).
    pub composition: Composition,
    /// Passive (the axes turn) or active (the body turns).
    pub sense: Sense,
}

impl Default for Convention {
    fn default() -> Self {
        Self::TEXTBOOK
    }
}

impl Convention {
    /// The book's z-x-z intrinsic passive convention, `A = B(ψ)C(θ)D(φ)`.
    pub const TEXTBOOK: Convention = Convention {
        axes: [Axis::Z, Axis::X, Axis::Z],
        composition: Composition::Intrinsic,
        sense: Sense::Passive,
    };

    /// Proper Euler (first axis = third, e.g. z-x-z) rather than Tait–Bryan (z-y-x).
    pub fn is_proper(self) -> bool {
        self.axes[0] == self.axes[2]
    }

    /// All 48 conventions: 12 sequences × intrinsic/extrinsic × passive/active.
    pub fn all() -> Vec<Convention> {
        use Axis::*;
        let mut out = Vec::new();
        for a in [X, Y, Z] {
            for b in [X, Y, Z] {
                for c in [X, Y, Z] {
                    if a == b || b == c {
                        continue;
                    }
                    for composition in [Composition::Intrinsic, Composition::Extrinsic] {
                        for sense in [Sense::Passive, Sense::Active] {
                            out.push(Convention {
                                axes: [a, b, c],
                                composition,
                                sense,
                            });
                        }
                    }
                }
            }
        }
        out
    }

    /// The active product `M` of the three elementary rotations.
    fn active_product(self, a: EulerAngles) -> DMat3 {
        let [i, j, k] = self.axes.map(Axis::index);
        match self.composition {
            Composition::Intrinsic => {
                elementary(i, a.phi) * elementary(j, a.theta) * elementary(k, a.psi)
            }
            Composition::Extrinsic => {
                elementary(k, a.psi) * elementary(j, a.theta) * elementary(i, a.phi)
            }
        }
    }

    /// The passive matrix `A` for angles in this convention.
    pub fn matrix(self, a: EulerAngles) -> DMat3 {
        if self == Self::TEXTBOOK {
            return a.matrix();
        }
        let m = self.active_product(a);
        match self.sense {
            Sense::Passive => m.transpose(),
            Sense::Active => m,
        }
    }

    /// Euler parameters for angles in this convention; for the book's convention exactly the
    /// book's formulas (so `e0` may be negative), otherwise the product of the three
    /// elementary quaternions.
    pub fn euler_parameters(self, a: EulerAngles) -> EulerParameters {
        if self == Self::TEXTBOOK {
            return a.euler_parameters();
        }
        let [i, j, k] = self.axes.map(Axis::index);
        let q = |axis: usize, angle: f64| EulerParameters::about_axis(axis, angle);
        // `M` as a quaternion; passive sense carries the body by M, active sense by Mᵀ.
        let m = match self.composition {
            Composition::Intrinsic => q(i, a.phi).then(q(j, a.theta)).then(q(k, a.psi)),
            Composition::Extrinsic => q(k, a.psi).then(q(j, a.theta)).then(q(i, a.phi)),
        };
        match self.sense {
            Sense::Passive => m,
            Sense::Active => m.conjugate(),
        }
    }

    /// The line of nodes (the axis of the second rotation, where it turns) in space coordinates.
    pub fn line_of_nodes(self, a: EulerAngles) -> DVec3 {
        let sign = match self.sense {
            Sense::Passive => 1.0,
            Sense::Active => -1.0,
        };
        // The body's active rotation, read as an intrinsic sequence, starts about `first`.
        let (first, angle) = match (self.composition, self.sense) {
            (Composition::Intrinsic, Sense::Passive) | (Composition::Extrinsic, Sense::Active) => {
                (self.axes[0], a.phi)
            }
            _ => (self.axes[2], a.psi),
        };
        elementary(first.index(), sign * angle) * self.axes[1].unit()
    }

    /// Canonical angles of a rotation matrix `A` in this convention: first and third in
    /// (−π, π], the middle in [0, π] (proper) or [−π/2, π/2] (Tait–Bryan). At gimbal lock the
    /// third angle is set to 0 and the first carries the sum (or difference).
    ///
    /// Works through the quaternion (Bernardes & Viollet 2022), so no `acos`/`asin` of a
    /// matrix entry: accurate to rounding at and near gimbal lock.
    pub fn decompose(self, a: DMat3) -> EulerDecomposition {
        let m = match self.sense {
            Sense::Passive => a.transpose(),
            Sense::Active => a,
        };
        let q = EulerParameters::from_active_matrix(m);
        self.decompose_active_quaternion(q)
    }

    fn decompose_active_quaternion(self, q: EulerParameters) -> EulerDecomposition {
        // The algorithm is for extrinsic sequences; an intrinsic sequence i-j-k is the
        // extrinsic k-j-i with the angles reversed.
        let seq = match self.composition {
            Composition::Extrinsic => self.axes,
            Composition::Intrinsic => [self.axes[2], self.axes[1], self.axes[0]],
        };
        let [i, j, mut k] = seq.map(Axis::index);
        let proper = i == k;
        if proper {
            k = 3 - i - j;
        }
        // Levi-Civita sign of (i, j, k).
        let sign =
            ((i as i32 - j as i32) * (j as i32 - k as i32) * (k as i32 - i as i32) / 2) as f64;
        let v = [q.e1, q.e2, q.e3];
        let (qa, qb, qc, qd) = if proper {
            (q.e0, v[i], v[j], v[k] * sign)
        } else {
            (
                q.e0 - v[j],
                v[i] + v[k] * sign,
                v[j] + q.e0,
                v[k] * sign - v[i],
            )
        };
        let half_sum = qb.atan2(qa);
        let half_diff = qd.atan2(qc);
        // The components are at most 1 in size, so the squares cannot overflow (libm's hypot
        // guards against that at several times the cost); below 1e-154 they underflow, deep
        // inside the gimbal-lock tolerance either way.
        let norm = |x: f64, y: f64| (x * x + y * y).sqrt();
        let mut middle = 2.0 * norm(qc, qd).atan2(norm(qa, qb));
        let low = middle.abs() <= GIMBAL_LOCK_TOLERANCE;
        let high = (middle - PI).abs() <= GIMBAL_LOCK_TOLERANCE;
        let gimbal_lock = low || high;
        // `first`/`last` are the extrinsic algorithm's first and last angles.
        let (mut first, mut last) = (half_sum - half_diff, half_sum + half_diff);
        if gimbal_lock {
            // The user's third angle is set to 0: for an intrinsic sequence that is the
            // extrinsic `first`, for an extrinsic one the extrinsic `last`.
            let zero_first = self.composition == Composition::Intrinsic;
            if low {
                // Only first + last = 2·half_sum is determined.
                (first, last) = if zero_first {
                    (0.0, 2.0 * half_sum)
                } else {
                    (2.0 * half_sum, 0.0)
                };
            } else {
                // Only last − first = 2·half_diff is determined.
                (first, last) = if zero_first {
                    (0.0, 2.0 * half_diff)
                } else {
                    (-2.0 * half_diff, 0.0)
                };
            }
        }
        if !proper {
            last *= sign;
            middle -= FRAC_PI_2;
        }
        let (phi, psi) = match self.composition {
            Composition::Extrinsic => (first, last),
            Composition::Intrinsic => (last, first),
        };
        EulerDecomposition {
            angles: EulerAngles::new(wrap_pi(phi), middle, wrap_pi(psi)),
            gimbal_lock,
        }
    }
}

/// Canonical Euler angles of a matrix, and whether they sit at gimbal lock (where only the
/// sum or difference of the first and third angles is determined).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerDecomposition {
    /// The canonical angles.
    pub angles: EulerAngles,
    /// Whether they sit at gimbal lock.
    pub gimbal_lock: bool,
}

impl EulerDecomposition {
    /// The line of nodes, or `None` at gimbal lock, where a matrix alone does not fix it.
    pub fn line_of_nodes(&self, convention: Convention) -> Option<DVec3> {
        (!self.gimbal_lock).then(|| convention.line_of_nodes(self.angles))
    }
}

/// Wraps an angle into (−π, π].
pub fn wrap_pi(angle: f64) -> f64 {
    let mut a = angle % (2.0 * PI);
    if a > PI {
        a -= 2.0 * PI;
    } else if a <= -PI {
        a += 2.0 * PI;
    }
    a
}

impl fmt::Display for Convention {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let axes: String = self.axes.iter().map(|a| a.letter()).collect();
        let frame = match self.composition {
            Composition::Intrinsic => "",
            Composition::Extrinsic => "-extrinsic",
        };
        let sense = match self.sense {
            Sense::Passive => "passive",
            Sense::Active => "active",
        };
        write!(f, "{axes}{frame}-{sense}")
    }
}

impl FromStr for Convention {
    type Err = RotationError;

    /// Parses `zxz`, `zxz-passive`, `zyx-intrinsic-active`, `xyz-extrinsic-passive`, … (case
    /// does not matter; intrinsic and passive are the defaults).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || RotationError::UnknownConvention(s.to_string());
        let lower = s.trim().to_ascii_lowercase();
        let mut parts = lower.split(['-', '_']);
        let seq = parts.next().ok_or_else(bad)?;
        let letters: Vec<Axis> = seq
            .chars()
            .map(|c| match c {
                'x' => Some(Axis::X),
                'y' => Some(Axis::Y),
                'z' => Some(Axis::Z),
                _ => None,
            })
            .collect::<Option<_>>()
            .ok_or_else(bad)?;
        let axes: [Axis; 3] = letters.try_into().map_err(|_| bad())?;
        if axes[0] == axes[1] || axes[1] == axes[2] {
            return Err(bad());
        }
        let mut convention = Convention {
            axes,
            composition: Composition::Intrinsic,
            sense: Sense::Passive,
        };
        let (mut frame_seen, mut sense_seen) = (false, false);
        for part in parts {
            match part {
                "intrinsic" | "extrinsic" if !frame_seen => {
                    frame_seen = true;
                    convention.composition = if part == "intrinsic" {
                        Composition::Intrinsic
                    } else {
                        Composition::Extrinsic
                    };
                }
                "passive" | "active" if !sense_seen => {
                    sense_seen = true;
                    convention.sense = if part == "passive" {
                        Sense::Passive
                    } else {
                        Sense::Active
                    };
                }
                _ => return Err(bad()),
            }
        }
        Ok(convention)
    }
}
