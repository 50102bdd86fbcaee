//! Scene files (TOML): the body, its motion and the output, parsed and validated into a
//! [`Scene`] whose every field is settled. Every error names `file:line:col` where it can.
//! The format is documented in `docs/scene-format.md`.

mod aem_file;
mod array;
mod body;
mod figure_spec;
mod log_file;
mod log_scene;
#[cfg(not(target_arch = "wasm32"))]
mod mcap_file;
mod mesh_file;
mod motion;
pub use mesh_file::{MAX_MESH_BYTES, MAX_MESH_TRIANGLES};
pub use motion::MotionKind;
mod limits;
mod presets;
mod raw;
mod spanned;
mod style;
mod ulog_file;

use std::fmt;
use std::path::Path;

use glam::DVec3;

use crate::dynamics::{
    ConstantRates, Easing, EulerSweep, EulerTheorem, HeavyTop, Motion, RigidBody, RigidBodyError,
    RotationStep, RotationSteps, TopParameters, TorqueFree, Torques, box_moments,
};
use crate::rotation::{EulerAngles, EulerRates};

pub use body::{Inertia, MAX_PARTS, Part, Shape};
pub use figure_spec::{
    Annotation, Axes, CameraKind, Element, ElementStyle, FigureSpec, GimbalSpec, HiddenStyle,
    MovingPoint, PanelPosition, PanelSpec, Series, Style, TextNote, Theme, TrailOf, ViewSpec,
};
pub use limits::{
    DEFAULT_MAX_FRAMES, DEFAULT_MAX_LOG_BYTES, DEFAULT_MAX_PIXELS, DEFAULT_MAX_SAMPLES,
    DEFAULT_MAX_STEPS, DEFAULT_MAX_TRAIL_SAMPLES, Limits, MAX_LENGTH, MAX_SCENE_BYTES, MIN_LENGTH,
};
pub use log_scene::{LOG_FILM_SECONDS, LogScene};
pub use presets::{Preset, preset, presets};
pub use style::{Color, Typeface};

/// The frame times of a run: t_k = k / fps for k = 0 … count − 1, the last one at the end of
/// the motion. A scene of duration T at fps has round(T·fps) + 1 frames (so the sweep shows
/// ψ = 75°, not 74.4°); a run of N frames spans [0, T] with N frames.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameTimes {
    /// How many frames.
    pub count: u64,
    /// Frames per second of the run (the spacing of its frames).
    pub fps: f64,
    /// The motion's duration: no frame is later.
    pub duration: f64,
}

impl FrameTimes {
    /// Frames at `fps` from 0 to `duration`: round(duration · fps) + 1 of them.
    pub fn at_fps(duration: f64, fps: f64) -> Self {
        let frames = (duration * fps).round() + 1.0;
        Self {
            // Saturates for absurd durations, which the frame limit then rejects.
            count: if frames.is_finite() {
                frames as u64
            } else {
                u64::MAX
            },
            fps,
            duration,
        }
    }

    /// `count` frames spanning [0, duration], both ends included (one frame: t = 0, at
    /// `fallback_fps` for the record).
    pub fn spanning(duration: f64, count: u64, fallback_fps: f64) -> Self {
        let fps = if count > 1 {
            (count - 1) as f64 / duration
        } else {
            fallback_fps
        };
        Self {
            count,
            fps,
            duration,
        }
    }

    /// The time of frame k: k / fps, never past the end, and the last frame exactly at the end
    /// when k / fps rounds to it.
    pub fn time(&self, k: u64) -> f64 {
        let t = (k as f64 / self.fps).min(self.duration);
        if k + 1 == self.count && (self.duration - t).abs() <= 1e-9 * self.duration {
            self.duration
        } else {
            t
        }
    }
}

/// A work limit that a run would exceed: the `[output]` key to raise, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct OverBudget {
    /// The `[output]` key of the limit that is exceeded.
    pub key: &'static str,
    /// What is asked and what the limit allows.
    pub message: String,
}
/// Largest image side accepted in a scene (the renderer may have a smaller limit).
pub const MAX_IMAGE_SIDE: u32 = 16_384;

/// A scene file that cannot be used, and where.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    /// The file (or `preset:NAME`).
    pub origin: String,
    /// 1-based line and column, where known.
    pub position: Option<(usize, usize)>,
    /// What is wrong.
    pub message: String,
    /// Well formed, but more work than the limits allow (the heavy top's steps, a trail's
    /// samples): a service answers 422 rather than 400.
    pub over_budget: bool,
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

/// The body: its shape, mass and principal moments about the point it turns about.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// a, b, c: edges 2a, 2b, 2c along body x′, y′, z′ for a box; for parts and meshes, half
    /// the model-axes bounding box.
    pub half_extents: DVec3,
    /// The body's mass.
    pub mass: f64,
    /// Principal moments used by the motion, about x′ y′ z′: about the centre of mass, or
    /// about the fixed point for the heavy top and a rigid body on a pivot.
    pub moments: DVec3,
    /// What is drawn.
    pub shape: Shape,
    /// Mass properties in model axes and the body axes.
    pub inertia: Inertia,
    /// The centre of mass in body axes, from the fixed point.
    pub center_of_mass: DVec3,
}

impl Body {
    /// The farthest point of the body from the fixed point, body axes (for the figure's scale).
    pub fn reach(&self, box_offset: DVec3) -> f64 {
        match &self.shape {
            Shape::Box => (box_offset.abs() + self.half_extents).length(),
            Shape::Parts(parts) => parts
                .iter()
                .map(|p| {
                    let own = match p.primitive {
                        crate::dynamics::Primitive::Box { half_extents } => half_extents.length(),
                        crate::dynamics::Primitive::Cylinder {
                            radius,
                            half_length,
                        } => radius.hypot(half_length),
                        crate::dynamics::Primitive::Sphere { radius } => radius,
                        crate::dynamics::Primitive::Ellipsoid { semi_axes } => {
                            semi_axes.max_element()
                        }
                    };
                    p.position.length() + own
                })
                .fold(0.0, f64::max),
            Shape::Mesh(triangles) => triangles
                .iter()
                .flatten()
                .map(|p| p.length())
                .fold(0.0, f64::max),
        }
    }
}

/// The motion, with every default filled in.
#[derive(Debug, Clone, PartialEq)]
pub enum MotionSpec {
    /// Euler's equations without torque (`type = "torque_free"`).
    TorqueFree {
        /// The orientation at t = 0.
        initial: EulerAngles,
        /// ω at t = 0, body axes.
        omega: DVec3,
    },
    /// The heavy symmetric top (`type = "heavy_top"`).
    HeavyTop {
        /// The orientation at t = 0.
        initial: EulerAngles,
        /// ω at t = 0, body axes.
        omega: DVec3,
        /// g.
        gravity: f64,
        /// The fixed point to the centre of mass, along body z′.
        com_distance: f64,
    },
    /// φ, θ, ψ in turn from zero (`type = "euler_sweep"`).
    EulerSweep {
        /// The angles reached.
        target: EulerAngles,
        /// How each angle speeds up and slows down.
        easing: Easing,
    },
    /// Constant Euler-angle rates (`type = "euler_rates"`).
    EulerRates {
        /// The angles at t = 0.
        initial: EulerAngles,
        /// φ̇, θ̇, ψ̇.
        rates: EulerRates,
    },
    /// Finite rotations in turn (`type = "rotations"`).
    Rotations {
        /// The rotations, each about its axis.
        steps: Vec<RotationStep>,
        /// How each rotation speeds up and slows down.
        easing: Easing,
    },
    /// Euler's equations with applied torques (`type = "rigid_body"`), about the centre of
    /// mass or, with gravity, a pivot.
    RigidBody {
        /// The orientation at t = 0.
        initial: EulerAngles,
        /// ω at t = 0, body axes.
        omega: DVec3,
        /// A constant torque, in body axes or (`torque_in_space`) space axes.
        torque: DVec3,
        /// Whether `torque` is in space axes.
        torque_in_space: bool,
        /// g about the pivot (0 without one).
        gravity: f64,
        /// The fixed point, model coordinates; `None`: the centre of mass.
        pivot: Option<DVec3>,
        /// c in the torque −c ω.
        damping: f64,
        /// Angular impulses at given times.
        impulses: Vec<crate::dynamics::Impulse>,
    },
    /// The sweep to `target` in the first half, then the single rotation of Euler's theorem
    /// from the space axes to the same orientation in the second.
    EulerTheorem {
        /// The orientation reached.
        target: EulerAngles,
        /// How each angle speeds up and slows down.
        easing: Easing,
    },
    /// Orientations recorded at times (`type = "recorded"`), read when the scene is.
    Recorded(std::sync::Arc<crate::dynamics::Recording>),
}

impl MotionSpec {
    /// The motion's `type`.
    pub fn kind(&self) -> MotionKind {
        match self {
            MotionSpec::TorqueFree { .. } => MotionKind::TorqueFree,
            MotionSpec::HeavyTop { .. } => MotionKind::HeavyTop,
            MotionSpec::RigidBody { .. } => MotionKind::RigidBody,
            MotionSpec::EulerSweep { .. } => MotionKind::EulerSweep,
            MotionSpec::EulerRates { .. } => MotionKind::EulerRates,
            MotionSpec::EulerTheorem { .. } => MotionKind::EulerTheorem,
            MotionSpec::Rotations { .. } => MotionKind::Rotations,
            MotionSpec::Recorded(_) => MotionKind::Recorded,
        }
    }
}

/// Frame rate and image size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Output {
    /// Frames per second.
    pub fps: f64,
    /// Width and height, pixels.
    pub size: [u32; 2],
    /// `crop = "content"`: a still is cut to what it draws, with this margin (pixels at 720
    /// lines); `None`: the whole image.
    pub crop: Option<f32>,
}

/// The margin round a cropped still (pixels at 720 lines).
pub const DEFAULT_CROP_MARGIN: f32 = 12.0;

/// A validated scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// The name (the output folder's).
    pub name: String,
    /// The body.
    pub body: Body,
    /// The motion.
    pub motion: MotionSpec,
    /// Seconds.
    pub duration: f64,
    /// Frame rate, size and crop.
    pub output: Output,
    /// What to draw.
    pub figure: FigureSpec,
    /// `round(duration · fps) + 1`: frame k at k / fps, the last at the end.
    pub frame_count: u64,
    /// The work limits, the scene's within the caller's caps.
    pub limits: Limits,
    /// The source text, as read (for hashing into manifests).
    pub source: String,
    /// Where it came from: a path or `preset:NAME`.
    pub origin: String,
    /// What the scene was read with but reads oddly (angles in the radians key that look like
    /// degrees), each `origin:line:col: message`: the front says them unless asked not to.
    pub warnings: Vec<String>,
}

impl Scene {
    /// Reads and validates a scene file.
    pub fn from_path(path: &Path) -> Result<Self, SceneError> {
        use std::io::Read;
        let origin = path.display().to_string();
        let fail = |message: String| SceneError {
            over_budget: false,
            origin: origin.clone(),
            position: None,
            message,
        };
        let file = std::fs::File::open(path)
            .map_err(|e| fail(format!("cannot read the scene file: {e}")))?;
        // Read one byte past the limit, to tell a file at the limit from a longer one.
        let mut bytes = Vec::new();
        file.take(MAX_SCENE_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(|e| fail(format!("cannot read the scene file: {e}")))?;
        if bytes.len() as u64 > MAX_SCENE_BYTES {
            return Err(fail(format!(
                "larger than {} KiB; a scene file is a short TOML text",
                MAX_SCENE_BYTES / 1024
            )));
        }
        let source = String::from_utf8(bytes).map_err(|e| {
            fail(format!(
                "not UTF-8 text (byte {})",
                e.utf8_error().valid_up_to()
            ))
        })?;
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let folder = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => std::path::PathBuf::from("."),
        };
        Self::parse_in(&source, &origin, &folder_name(&stem), &folder)
    }

    /// Parses scene text; `origin` names it in errors, `default_name` is used when the file has
    /// no `name`.
    pub fn parse(source: &str, origin: &str, default_name: &str) -> Result<Self, SceneError> {
        raw::parse(source, origin, default_name, None, None)
    }

    /// Parses scene text whose work limits may be raised by its `[output]` keys no further
    /// than `caps` (a service's): the scene is checked once, within them.
    pub fn parse_within(
        source: &str,
        origin: &str,
        default_name: &str,
        caps: &Limits,
    ) -> Result<Self, SceneError> {
        raw::parse(source, origin, default_name, None, Some(caps))
    }

    /// Parses scene text that lives in `folder` (a `mesh` is read from there).
    pub fn parse_in(
        source: &str,
        origin: &str,
        default_name: &str,
        folder: &Path,
    ) -> Result<Self, SceneError> {
        raw::parse(source, origin, default_name, Some(folder), None)
    }

    /// Checks a run of `frames` frames of `size` against the scene's limits (a request's
    /// frames, fps and size can ask for more than the scene's own settings).
    pub fn check_run(&self, frames: u64, size: [u32; 2]) -> Result<(), OverBudget> {
        let l = &self.limits;
        if frames > l.max_frames {
            // A count that saturated is said as what the duration asks for.
            let count = if frames == u64::MAX {
                format!(
                    "{} s at {} fps is more frames than can be counted, and",
                    crate::text::short_number(self.duration),
                    self.output.fps
                )
            } else {
                format!("{frames} frames")
            };
            return Err(OverBudget {
                key: "max_frames",
                message: format!(
                    "{count} exceeds the limit of {} frames; raise `output.max_frames` to ask for it explicitly",
                    l.max_frames
                ),
            });
        }
        let pixels = frames as u128 * size[0] as u128 * size[1] as u128;
        if pixels > l.max_pixels as u128 {
            return Err(OverBudget {
                key: "max_pixels",
                message: format!(
                    "{frames} frames of {}×{} are {pixels} pixels, over the limit of {}; raise `output.max_pixels` to ask for it explicitly",
                    size[0], size[1], l.max_pixels
                ),
            });
        }
        Ok(())
    }

    /// Checks the work of building the motion and its figures against the scene's limits.
    pub fn check_work(&self) -> Result<(), OverBudget> {
        let l = &self.limits;
        if let MotionSpec::HeavyTop {
            omega,
            gravity,
            com_distance,
            ..
        } = &self.motion
        {
            let params = TopParameters {
                moments: self.body.moments,
                mass: self.body.mass,
                gravity: *gravity,
                com_distance: *com_distance,
            };
            let steps = HeavyTop::steps_for(&params, *omega, self.duration);
            if steps > l.max_steps {
                return Err(OverBudget {
                    key: "max_steps",
                    message: format!(
                        "the heavy top needs {steps} integration steps of {:.3e} s for {} s, over the limit of {}; shorten `duration`, or raise `output.max_steps` to ask for it explicitly",
                        HeavyTop::step_for(&params, *omega),
                        self.duration,
                        l.max_steps
                    ),
                });
            }
        }
        if let (
            Some(torques),
            MotionSpec::RigidBody {
                omega, impulses, ..
            },
        ) = (self.torques(), &self.motion)
        {
            let steps = RigidBody::least_steps(
                self.body.moments,
                &torques,
                *omega,
                impulses,
                self.duration,
            );
            if steps.saturating_mul(RigidBody::STEP_WEIGHT) > l.max_steps
                && !(torques.is_zero() && impulses.is_empty())
            {
                return Err(OverBudget {
                    key: "max_steps",
                    message: format!(
                        "this rigid body turns fast enough to need at least {steps} integration steps for {} s, over its limit of {} (each of its steps counts {} against `output.max_steps`, {}); shorten `duration`, or raise `output.max_steps` to ask for it explicitly",
                        self.duration,
                        l.max_steps / RigidBody::STEP_WEIGHT,
                        RigidBody::STEP_WEIGHT,
                        l.max_steps
                    ),
                });
            }
        }
        let f = &self.figure;
        // The trail, Poinsot's polhode and herpolhode and the moving point's path are sampled
        // alike, over `trail_duration`.
        if (f.trail || f.poinsot || f.moving_point.is_some()) && f.trail_duration > 0.0 {
            let samples = (f.trail_duration.min(self.duration) * TRAIL_SAMPLES_PER_SECOND).ceil();
            if samples > l.max_trail_samples as f64 {
                return Err(OverBudget {
                    key: "max_trail_samples",
                    message: format!(
                        "a trail of {} s is {samples} samples a frame, over the limit of {}; shorten `figure.trail_duration`, or raise `output.max_trail_samples`",
                        f.trail_duration.min(self.duration),
                        l.max_trail_samples
                    ),
                });
            }
        }
        // The frames and pixels are the run's, not the scene's: a still of a long scene is one
        // frame. They are checked when a run is planned (`check_run`).
        Ok(())
    }

    /// The scene's own frames against its frame limit, for what samples every frame
    /// (`rotviz simulate`): `Err` is the whole message, at its line.
    pub fn check_frames(&self) -> Result<(), String> {
        self.check_run(self.frame_count, [0, 0])
            .map_err(|over| format!("{}: {}", self.locate_limit(over.key), over.message))
    }

    /// Where a message about the `[output]` limit `key` should point: `origin:line:col` of
    /// `output.KEY` where the scene sets it, else of the motion's `duration` (what asks for the
    /// work), else the origin alone.
    pub fn locate_limit(&self, key: &str) -> String {
        match raw::limit_position(&self.source, key) {
            Some((line, column)) => format!("{}:{line}:{column}", self.origin),
            None => self.origin.clone(),
        }
    }

    /// Where a message that blames one of `keys` of `[figure]` should point: the first of them
    /// the scene sets, as `origin:line:col`, with its name; `None` where it sets none.
    pub fn locate_figure_key<'k>(&self, keys: &[&'k str]) -> Option<(&'k str, String)> {
        keys.iter().find_map(|&key| {
            raw::figure_key_position(&self.source, key)
                .map(|(line, column)| (key, format!("{}:{line}:{column}", self.origin)))
        })
    }

    /// Lets the figure choose its azimuth and elevation (as `figure.view = "auto"`); refused
    /// where `figure.eye` places the eye itself.
    pub fn use_auto_view(&mut self) -> Result<(), String> {
        self.use_auto_view_at(None)
    }

    /// [`use_auto_view`](Self::use_auto_view) for one instant (a still at `t` seconds): the
    /// view is the most readable at that instant rather than over the motion.
    pub fn use_auto_view_at(&mut self, t: Option<f64>) -> Result<(), String> {
        if self.figure.eye.is_some() {
            return Err(format!(
                "the view chosen for readability sets the azimuth and elevation, but {} places the eye with `figure.eye`",
                self.origin
            ));
        }
        self.figure.auto_view = true;
        self.figure.auto_view_at = t;
        Ok(())
    }

    /// The scene's own frame times (its fps over its duration).
    pub fn frame_times(&self) -> FrameTimes {
        FrameTimes::at_fps(self.duration, self.output.fps)
    }

    /// Time of frame k of the scene's own frames.
    pub fn frame_time(&self, k: u64) -> f64 {
        self.frame_times().time(k)
    }

    /// Builds the motion (integrating the heavy top over the duration). Fails if the
    /// simulation blows up.
    pub fn build_motion(&self) -> Result<Motion, SceneError> {
        let moments = self.body.moments;
        let motion = match &self.motion {
            MotionSpec::TorqueFree { initial, omega } => {
                let motion = TorqueFree::new(moments, initial.matrix(), *omega);
                // On the separatrix φ has no period to tabulate and each evaluation integrates
                // from 0: beyond this many panels a frame (and its trail) would run away.
                let panels = motion.phi_panels_at(self.duration);
                if panels.is_nan() || panels > MAX_SEPARATRIX_PANELS {
                    return Err(self.error(format!(
                        "this spin is on the separatrix (about the intermediate axis), where φ is integrated from 0 at every instant: {panels:e} panels at t = {} s is beyond {MAX_SEPARATRIX_PANELS}; shorten `duration` or move ω off the intermediate axis",
                        self.duration
                    )));
                }
                Motion::TorqueFree(Box::new(motion))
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
            MotionSpec::RigidBody {
                initial,
                omega,
                impulses,
                ..
            } => {
                let torques = self.torques().expect("a rigid_body motion");
                if torques.is_zero() && impulses.is_empty() {
                    // No torque: the exact solution, for any inertia.
                    return Scene {
                        motion: MotionSpec::TorqueFree {
                            initial: *initial,
                            omega: *omega,
                        },
                        ..self.clone()
                    }
                    .build_motion();
                }
                let body = RigidBody::new(
                    moments,
                    torques,
                    initial.matrix(),
                    *omega,
                    impulses,
                    self.duration,
                    self.limits.max_steps / RigidBody::STEP_WEIGHT,
                )
                .map_err(|e| match e {
                    RigidBodyError::TooManySteps { .. } => SceneError {
                        over_budget: true,
                        origin: self.locate_limit("max_steps"),
                        position: None,
                        message: format!(
                            "{e}; shorten `duration`, or raise `output.max_steps` to ask for it explicitly"
                        ),
                    },
                    other => self.error(other.to_string()),
                })?;
                Motion::RigidBody(Box::new(body))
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
            MotionSpec::Rotations { steps, easing } => Motion::Rotations {
                steps: RotationSteps {
                    steps: steps.clone(),
                    duration: self.duration,
                    easing: *easing,
                },
                moments,
            },
            MotionSpec::Recorded(recording) => Motion::Recorded {
                recording: recording.clone(),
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

    /// The torques of a `rigid_body` motion, in its body axes.
    fn torques(&self) -> Option<Torques> {
        let MotionSpec::RigidBody {
            torque,
            torque_in_space,
            gravity,
            pivot,
            damping,
            ..
        } = &self.motion
        else {
            return None;
        };
        Some(Torques {
            body: if *torque_in_space {
                DVec3::ZERO
            } else {
                *torque
            },
            space: if *torque_in_space {
                *torque
            } else {
                DVec3::ZERO
            },
            gravity: if pivot.is_some() { *gravity } else { 0.0 },
            mass: self.body.mass,
            center_of_mass: self.body.center_of_mass,
            damping: *damping,
        })
    }

    fn error(&self, message: String) -> SceneError {
        SceneError {
            over_budget: false,
            origin: self.origin.clone(),
            position: None,
            message,
        }
    }
}

/// The JSON Schema (draft 2020-12) of a scene file, generated from the types the scene reader
/// fills, so it names every key the reader takes and no other: what `rotviz schema` prints and
/// editors read (taplo, VS Code's Even Better TOML) from a file's `#:schema` line. Ranges and
/// rules between keys are the reader's; the schema gives keys and types.
pub fn schema() -> String {
    let mut text = serde_json::to_string_pretty(&raw::schema()).expect("a schema serializes");
    text.push('\n');
    text
}

/// Most steps of a `rotations` motion.
pub const MAX_ROTATION_STEPS: usize = 64;

/// `steps` of a rotations motion, checked: each an axis (x, y, z fixed in space; x′, y′, z′ the
/// body's own) and an angle in degrees.
pub(crate) fn rotation_steps(list: &[(String, f64)]) -> Result<Vec<RotationStep>, String> {
    if list.is_empty() || list.len() > MAX_ROTATION_STEPS {
        return Err(format!(
            "`steps` holds 1 to {MAX_ROTATION_STEPS} rotations, got {}",
            list.len()
        ));
    }
    list.iter()
        .map(|(axis, degrees)| {
            let name = axis.trim().replace('\'', "′");
            let (index, body) = match name.as_str() {
                "x" => (0, false),
                "y" => (1, false),
                "z" => (2, false),
                "x′" => (0, true),
                "y′" => (1, true),
                "z′" => (2, true),
                _ => {
                    return Err(format!(
                        "a step's axis is x, y or z (fixed in space) or x′, y′ or z′ (the body's), got {axis:?}"
                    ));
                }
            };
            if !(degrees.is_finite() && degrees.abs() <= 36_000.0) {
                return Err(format!(
                    "a step's angle is in degrees, finite and at most 36000 in size, got {}",
                    crate::text::short_number(*degrees)
                ));
            }
            Ok(RotationStep {
                axis: DVec3::AXES[index],
                angle: degrees.to_radians(),
                body,
            })
        })
        .collect()
}

/// Most Gauss–Legendre panels one evaluation of φ may take on the separatrix.
pub const MAX_SEPARATRIX_PANELS: f64 = 4096.0;

/// Samples a second of a trail (the figure draws the trail as a polyline of these).
pub const TRAIL_SAMPLES_PER_SECOND: f64 = 60.0;

/// Whether `name` can name an output folder: letters, digits, `-`, `_`, `.`, not starting with
/// a dot (so never `.` or `..`).
pub(crate) fn is_folder_name(name: &str) -> bool {
    !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
        && !name.starts_with('.')
}

/// A scene's default name from its file's stem, made safe as a folder name (`...toml` has the
/// stem `..`, which would put its frames in the folder above).
fn folder_name(stem: &str) -> String {
    let cleaned = crate::text::safe_chars(stem);
    let cleaned = cleaned.trim_start_matches('.');
    if cleaned.is_empty() {
        "scene".into()
    } else {
        cleaned.into()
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

/// Adds "did you mean" to serde's "unknown field `x`, expected one of `a`, `b`" messages.
pub(crate) fn suggest(message: &str) -> String {
    let first_line = message.lines().next().unwrap_or(message).trim();
    let unknown = first_line
        .strip_prefix("unknown field `")
        .or_else(|| first_line.strip_prefix("unknown variant `"))
        .and_then(|rest| rest.split('`').next());
    let Some(unknown) = unknown else {
        return first_line.to_string();
    };
    let candidates: Vec<&str> = first_line.split('`').skip(3).step_by(2).collect();
    let best = candidates
        .iter()
        .map(|c| (strsim::jaro_winkler(unknown, c), *c))
        .max_by(|a, b| a.0.total_cmp(&b.0));
    match best {
        Some((score, name)) if score > 0.7 => format!("{first_line}; did you mean `{name}`?"),
        _ => first_line.to_string(),
    }
}
