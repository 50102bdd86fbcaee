//! rotviz: headless, deterministic figures and animations of rigid-body rotation.
//!
//! The pipeline runs one way: scene → motion → frame → render → output. This crate's modules
//! follow it; see `docs/architecture.md`.

pub mod convert;
pub mod diff;
pub mod dynamics;
pub mod figure;
pub mod job;
pub mod output;
pub mod render;
pub mod request;
pub mod rotation;
pub mod scene;
#[cfg(feature = "serve")]
pub mod serve;
pub mod shard;
pub mod simulate;
pub mod text;
pub mod timings;
pub mod vector;
