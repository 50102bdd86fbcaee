//! Scene files (TOML): the body, its motion and the output, parsed and validated into a
//! [`Scene`] whose every field is settled. Every error names `file:line:col` where it can.
//! The format is documented in `docs/scene-format.md`.

mod figure_spec;
mod presets;
mod raw;

use std::fmt;
use std::path::Path;

use glam::DVec3;

use crate::dynamics::{
    ConstantRates, Easing, EulerSweep, EulerTheorem, HeavyTop, Motion, TopParameters, TorqueFree,
    box_moments, check_moments,
};
use crate::rotation::{EulerAngles, EulerRates, body_omega};

pub use figure_spec::{CameraKind, FigureSpec, HiddenStyle};
pub use presets::{Preset, preset, presets};

/// Runs longer than this many frames need `output.max_frames` raised explicitly.
pub const DEFAULT_MAX_FRAMES: u64 = 1_000_000;
/// Largest image side accepted in a scene (the renderer may have a smaller limit).
pub const MAX_IMAGE_SIDE: u32 = 16_384;

/// A scene file that cannot be used, and where.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    /// The file (or `preset:NAME`).
    pub origin: String,
    /// 1-based line and column, where known.
    pub position: Option<(usize, usize)>,
    pub message: String,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.position {
            Some((line, col)) => write!(f, "{}:{line}:{col}: {}", self.origin, self.message),
            None => write!(f, "{}: {}", self.origin, self.message),
        }
    }
}

impl std::error::Error for SceneError {}

/// The body: a homogeneous box and its principal moments.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// a, b, c: edges 2a, 2b, 2c along body x′, y′, z′.
    pub half_extents: DVec3,
    pub mass: f64,
    /// Principal moments used by the motion: about the centre of mass, or about the fixed
    /// point for the heavy top.
    pub moments: DVec3,
}

/// The motion, with every default filled in.
#[derive(Debug, Clone, PartialEq)]
pub enum MotionSpec {
    TorqueFree {
        initial: EulerAngles,
        omega: DVec3,
    },
    HeavyTop {
        initial: EulerAngles,
        omega: DVec3,
        gravity: f64,
        com_distance: f64,
    },
    EulerSweep {
        target: EulerAngles,
        easing: Easing,
    },
    EulerRates {
        initial: EulerAngles,
        rates: EulerRates,
    },
    /// The sweep to `target` in the first half, then the single rotation of Euler's theorem
    /// from the space axes to the same orientation in the second.
    EulerTheorem {
        target: EulerAngles,
        easing: Easing,
    },
}

impl MotionSpec {
    /// The `type` key's value.
    pub fn type_name(&self) -> &'static str {
        match self {
            MotionSpec::TorqueFree { .. } => "torque_free",
            MotionSpec::HeavyTop { .. } => "heavy_top",
            MotionSpec::EulerSweep { .. } => "euler_sweep",
            MotionSpec::EulerRates { .. } => "euler_rates",
            MotionSpec::EulerTheorem { .. } => "euler_theorem",
        }
    }
}

/// Frame rate and image size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Output {
    pub fps: f64,
    pub size: [u32; 2],
}

/// A validated scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub name: String,
    pub body: Body,
    pub motion: MotionSpec,
    /// Seconds.
    pub duration: f64,
    pub output: Output,
    pub figure: FigureSpec,
    /// `round(duration · fps)`.
    pub frame_count: u64,
    /// The source text, as read (for hashing into manifests).
    pub source: String,
    /// Where it came from: a path or `preset:NAME`.
    pub origin: String,
}

impl Scene {
    /// Reads and validates a scene file.
    pub fn from_path(path: &Path) -> Result<Self, SceneError> {
        let origin = path.display().to_string();
        let source = std::fs::read_to_string(path).map_err(|e| SceneError {
            origin: origin.clone(),
            position: None,
            message: format!("cannot read the scene file: {e}"),
        })?;
        let default_name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        Self::parse(&source, &origin, &default_name)
    }

    /// Parses scene text; `origin` names it in errors, `default_name` is used when the file has
    /// no `name`.
    pub fn parse(source: &str, origin: &str, default_name: &str) -> Result<Self, SceneError> {
        raw::parse(source, origin, default_name)
    }

    /// Time of frame k: `k / fps`.
    pub fn frame_time(&self, k: u64) -> f64 {
        k as f64 / self.output.fps
    }

    /// Builds the motion (integrating the heavy top over the duration). Fails if the
    /// simulation blows up.
    pub fn build_motion(&self) -> Result<Motion, SceneError> {
        let moments = self.body.moments;
        let motion = match &self.motion {
            MotionSpec::TorqueFree { initial, omega } => {
                Motion::TorqueFree(Box::new(TorqueFree::new(moments, initial.matrix(), *omega)))
            }
            MotionSpec::HeavyTop {
                initial,
                omega,
                gravity,
                com_distance,
            } => {
                let params = TopParameters {
                    moments,
                    mass: self.body.mass,
                    gravity: *gravity,
                    com_distance: *com_distance,
                };
                let top = HeavyTop::new(params, initial.matrix(), *omega, self.duration)
                    .map_err(|e| self.error(e.to_string()))?;
                Motion::HeavyTop(top)
            }
            MotionSpec::EulerSweep { target, easing } => Motion::EulerSweep {
                sweep: EulerSweep {
                    target: *target,
                    duration: self.duration,
                    easing: *easing,
                },
                moments,
            },
            MotionSpec::EulerTheorem { target, easing } => Motion::EulerTheorem {
                theorem: EulerTheorem::new(*target, self.duration, *easing),
                moments,
            },
            MotionSpec::EulerRates { initial, rates } => Motion::EulerRates {
                rates: ConstantRates {
                    initial: *initial,
                    rates: *rates,
                },
                moments,
            },
        };
        // A motion whose numbers overflow is as unusable as one that diverges.
        for t in [0.0, self.duration] {
            let s = motion.state(t);
            let finite = s.orientation.is_finite() && s.omega.is_finite() && s.energy.is_finite();
            if !finite {
                return Err(self.error(format!(
                    "the simulation blew up (non-finite state) at t = {t} s"
                )));
            }
        }
        Ok(motion)
    }

    fn error(&self, message: String) -> SceneError {
        SceneError {
            origin: self.origin.clone(),
            position: None,
            message,
        }
    }
}

/// ω in body axes from the scene's initial angles and either `omega` or `euler_rates`.
fn initial_omega(initial: EulerAngles, omega: Option<DVec3>, rates: Option<EulerRates>) -> DVec3 {
    match (omega, rates) {
        (Some(w), _) => w,
        (None, Some(r)) => body_omega(initial, r),
        (None, None) => DVec3::ZERO,
    }
}

/// Principal moments: given ones, or the box's, shifted to the fixed point for a heavy top.
fn resolve_moments(
    mass: f64,
    half_extents: DVec3,
    given: Option<DVec3>,
    com_distance: Option<f64>,
) -> DVec3 {
    if let Some(m) = given {
        return m;
    }
    let cm = box_moments(mass, half_extents);
    match com_distance {
        Some(l) => cm + DVec3::new(1.0, 1.0, 0.0) * (mass * l * l),
        None => cm,
    }
}

fn validate_moments(moments: DVec3) -> Result<(), String> {
    check_moments(moments).map_err(|e| e.to_string())
}
