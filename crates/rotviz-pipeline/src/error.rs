//! Why a render stopped.

use std::path::PathBuf;

use rotviz_core::scene::SceneError;
use rotviz_output::LockError;
use rotviz_raster::RenderError;

/// Why a render cannot be made or was stopped.
#[derive(Debug, thiserror::Error)]
pub enum JobError {
    /// The scene's motion cannot be built (a heavy top that blows up, a spin on the
    /// separatrix beyond the work allowed).
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The adapter failed.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// A file or folder could not be written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What went wrong.
        source: std::io::Error,
    },
    /// Another run holds the output folder.
    #[error(transparent)]
    Locked(#[from] LockError),
    /// An encoder failed.
    #[error("writing the {format}: {source}")]
    Encode {
        /// The format's name.
        format: &'static str,
        /// What went wrong.
        source: std::io::Error,
    },
    /// The camera would show an empty frame.
    #[error("{0}")]
    EmptyView(String),
    /// The vector backend failed (SVG parsing for PDF, text outlines).
    #[error(transparent)]
    Vector(#[from] rotviz_vector::VectorError),
    /// A raster output was asked for without opening a renderer (a caller's mistake).
    #[error("this output is drawn by the graphics adapter, and none was opened")]
    NoRenderer,
    /// The plan and the sink do not go together (a folder for one file, or the reverse).
    #[error("{0}")]
    Sink(String),
    /// The deadline passed between two frames; the frames drawn so far are dropped.
    #[error("stopped after {frames} of {total} frames: the time allowed ({seconds:.1} s) ran out")]
    TimedOut {
        /// Frames drawn.
        frames: u64,
        /// Frames asked for.
        total: u64,
        /// The time allowed.
        seconds: f64,
    },
    /// Whoever ran the job stopped it between two frames (a service shutting down).
    #[error("stopped after {frames} of {total} frames: the service is shutting down")]
    Stopped {
        /// Frames drawn.
        frames: u64,
        /// Frames asked for.
        total: u64,
    },
}
