//! rotviz's core: the rotation math, the motion of a rigid body, scenes (parsed, checked,
//! built in), and the figure of an instant — a [`Frame`](figure::Frame) of resolved
//! primitives that every backend draws. Pure Rust, f64 physics: no GPU, no threads of its
//! own, no file system beyond reading a scene; it compiles for `wasm32-unknown-unknown`.
//!
//! The layers run one way: `rotation` < `dynamics` < `scene` < `figure`.

#![deny(missing_docs)]

pub mod convert;
pub mod dynamics;
pub mod figure;
pub mod image;
// Math labels' layout, beneath the scene (which checks them) and the figure (which sets them).
mod math;
pub mod rotation;
pub mod scene;
pub mod simulate;
pub mod text;
pub mod timings;
