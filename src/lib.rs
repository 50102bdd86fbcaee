//! rotviz: headless, deterministic figures and animations of rigid-body rotation.
//!
//! The pipeline runs one way: scene → motion → frame → render → output. Each layer is a crate
//! of its own; this one re-exports them and holds the command line. See `docs/architecture.md`.

pub use rotviz_core::{convert, dynamics, figure, rotation, scene, simulate, text, timings};
pub use rotviz_diff as diff;
pub use rotviz_output as output;
pub use rotviz_pipeline::{job, request, shard};
pub use rotviz_raster as render;
#[cfg(feature = "serve")]
pub use rotviz_serve as serve;
pub use rotviz_vector as vector;
