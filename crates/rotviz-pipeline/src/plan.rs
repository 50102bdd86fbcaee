//! A checked request: made only by the pipeline's planning (the one place every knob is
//! checked), read through accessors, never changed afterwards.

use rotviz_core::scene::{FrameTimes, Series};
use rotviz_output::Format;

/// What one render makes.
#[derive(Debug, Clone, PartialEq)]
pub enum Product {
    /// One frame at time t.
    Still(f64),
    /// A contact sheet of COLS×ROWS tiles.
    Sheet([u32; 2]),
    /// Every frame: a PNG sequence (into a folder) or an animation file.
    Frames {
        /// Which frames, and how the animation plays.
        animation: AnimationOptions,
    },
    /// A page per instant, for the steps of a Beamer slide (`.tex`).
    Steps(Vec<f64>),
    /// The time series of the run as a figure of their own (`rotviz plot`).
    Plot {
        /// The series, one panel each, top to bottom.
        series: Vec<Series>,
    },
}

/// How vector output (SVG, PDF) is written.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct VectorOptions {
    /// Glyph outlines instead of text, for tools that lack the font.
    pub text_as_paths: bool,
}

/// What an animation is made of.
#[derive(Debug, Clone, PartialEq)]
pub struct AnimationOptions {
    /// Which frames: t_k for k = 0 … count − 1.
    pub times: FrameTimes,
    /// Seconds the last frame is held before the loop restarts.
    pub hold: f64,
    /// Plays before stopping; `None` loops forever.
    pub loops: Option<u16>,
    /// Video quality 0–100 (MP4, WebM, MOV).
    pub quality: u8,
}

/// How a LaTeX animation plays.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LatexOptions {
    /// The frame shown where the animation cannot play (viewers without JavaScript), and
    /// before it starts.
    pub poster: u64,
    /// A control bar beneath the animation (else a click plays and pauses it).
    pub controls: bool,
    /// Plays again from the start (else once).
    pub looped: bool,
}

/// Limits a caller puts on the requests it plans, over the scene's own (a service's largest
/// image and run).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Caps {
    /// The most frames a run may have.
    pub max_frames: Option<u64>,
    /// The most pixels an image (a whole sheet) may have.
    pub max_pixels: Option<u64>,
    /// Whose caps they are, for messages: "this service".
    pub owner: &'static str,
}

impl Default for Caps {
    fn default() -> Self {
        Self {
            max_frames: None,
            max_pixels: None,
            owner: "the caller",
        }
    }
}

/// A checked request: what to draw, at which size, with which samples. Made only by
/// [`Pipeline::plan`](crate::Pipeline::plan) and its kin.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    pub(crate) product: Product,
    pub(crate) format: Option<Format>,
    pub(crate) size: [u32; 2],
    pub(crate) frames: u64,
    pub(crate) samples: Option<u32>,
    pub(crate) vector: VectorOptions,
    pub(crate) crop: Option<f32>,
    pub(crate) print_width_pt: Option<f64>,
    pub(crate) latex: Option<LatexOptions>,
}

impl Plan {
    /// What to draw.
    pub fn product(&self) -> &Product {
        &self.product
    }

    /// The file's format; `None` for a folder of PNG frames.
    pub fn format(&self) -> Option<Format> {
        self.format
    }

    /// The image size (a sheet's tile size for sheets).
    pub fn size(&self) -> [u32; 2] {
        self.size
    }

    /// Frames drawn: 1 for a still, the tiles of a sheet, the sequence's otherwise.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Samples per pixel asked for (the request's, else the scene's), `None` to let the
    /// renderer choose.
    pub fn samples(&self) -> Option<u32> {
        self.samples
    }

    /// How SVG and PDF are written.
    pub fn vector(&self) -> VectorOptions {
        self.vector
    }

    /// A still cut to what it draws, with this margin (pixels at 720 lines); `None`: whole.
    pub fn crop(&self) -> Option<f32> {
        self.crop
    }

    /// A still's printed width in points; `None`: 96 dpi.
    pub fn print_width_pt(&self) -> Option<f64> {
        self.print_width_pt
    }

    /// How a `.tex` animation plays; `None` for every other output.
    pub fn latex(&self) -> Option<LatexOptions> {
        self.latex
    }

    /// Whether drawing it needs a graphics adapter (everything but SVG and PDF does).
    pub fn needs_adapter(&self) -> bool {
        !self.format.is_some_and(Format::is_vector)
    }
}
