//! The work a scene may ask for, and the sizes its numbers must keep to.

/// Runs longer than this many frames need `output.max_frames` raised explicitly.
pub const DEFAULT_MAX_FRAMES: u64 = 1_000_000;
/// Pixels of a whole run (width × height × frames): about 100 000 frames at 1280×720, an
/// hour of 720p video at 30 fps. Raised with `output.max_pixels`.
pub const DEFAULT_MAX_PIXELS: u64 = 100_000_000_000;
/// Integration steps, counted as heavy-top steps: 10⁷ of them hold about 70 MB and take
/// about 1.6 s (2-core machine). A rigid body's adaptive step weighs
/// [`STEP_WEIGHT`](crate::dynamics::RigidBody::STEP_WEIGHT) of them, so the same budget
/// bounds its time and memory alike (625 000 of its steps: about 1.4 s and 40 MB). Raised
/// with `output.max_steps`.
pub const DEFAULT_MAX_STEPS: u64 = 10_000_000;
/// Samples of the trail drawn in one frame (60 a second of trail). Raised with
/// `output.max_trail_samples`.
pub const DEFAULT_MAX_TRAIL_SAMPLES: u64 = 20_000;
/// Samples of a recorded motion (a 10-minute log at 1 kHz is 600 000). Raised with
/// `output.max_samples`.
pub const DEFAULT_MAX_SAMPLES: u64 = 10_000_000;
/// Largest log file a recorded motion reads (a 1 kHz CSV log is ~70 bytes a row). Raised with
/// `output.max_log_bytes`.
pub const DEFAULT_MAX_LOG_BYTES: u64 = 1 << 30;
/// Largest scene file read; a scene is a few hundred bytes, and reading must not run away on
/// /dev/zero.
pub const MAX_SCENE_BYTES: u64 = 1 << 20;
/// Largest length (half extents, distances, camera positions), so that everything the GPU
/// gets, squared lengths included, stays well inside f32.
pub const MAX_LENGTH: f64 = 1e6;
/// Smallest half extent: smaller boxes vanish in f32 beside axes of unit length.
pub const MIN_LENGTH: f64 = 1e-6;

/// The work a scene may ask for. Each limit is a key of `[output]`, so a scene that really
/// needs more says so explicitly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Most frames a run may draw.
    pub max_frames: u64,
    /// Most pixels a run may draw (frames × width × height).
    pub max_pixels: u64,
    /// Most integration steps.
    pub max_steps: u64,
    /// Most samples of a trail.
    pub max_trail_samples: u64,
    /// Most samples of a recorded motion.
    pub max_samples: u64,
    /// Largest log file a recorded motion reads, bytes.
    pub max_log_bytes: u64,
}

impl Limits {
    /// These limits, none above `caps`'s (a caller's caps bound what a scene may raise its own
    /// limits to).
    pub fn within(self, caps: &Limits) -> Limits {
        Limits {
            max_frames: self.max_frames.min(caps.max_frames),
            max_pixels: self.max_pixels.min(caps.max_pixels),
            max_steps: self.max_steps.min(caps.max_steps),
            max_trail_samples: self.max_trail_samples.min(caps.max_trail_samples),
            max_samples: self.max_samples.min(caps.max_samples),
            max_log_bytes: self.max_log_bytes.min(caps.max_log_bytes),
        }
    }
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_frames: DEFAULT_MAX_FRAMES,
            max_pixels: DEFAULT_MAX_PIXELS,
            max_steps: DEFAULT_MAX_STEPS,
            max_trail_samples: DEFAULT_MAX_TRAIL_SAMPLES,
            max_samples: DEFAULT_MAX_SAMPLES,
            max_log_bytes: DEFAULT_MAX_LOG_BYTES,
        }
    }
}
