//! rotviz: headless, deterministic figures and animations of rigid-body rotation.
//!
//! # The front door
//!
//! A [`Pipeline`] takes a [`Scene`] (a file, a string or a built-in [`preset`]) and a
//! [`RenderRequest`] (what to draw: every frame, a still, a sheet; its size and format),
//! checks them once into a [`Plan`], and streams each instant's frame through the backend its
//! format needs (wgpu's raster for PNG and animations, the vector one for SVG and PDF) into a
//! [`Sink`]: a folder of PNG frames with a manifest, a file, standard output, or memory.
//!
//! ```
//! use rotviz::{Format, Pipeline, RenderRequest, Sink, preset};
//!
//! let pipeline = Pipeline::new(preset("euler-sweep")?);
//!
//! // A still at t = 4 s as SVG, in memory (the vector backend needs no graphics adapter).
//! let still = RenderRequest { still: Some(4.0), size: Some([640, 360]), ..Default::default() };
//! let svg = pipeline.render(&pipeline.plan(&still, Some(Format::Svg))?, &Sink::Memory, None)?;
//! assert!(svg.bytes.starts_with(b"<?xml"));
//!
//! // The same still as PNG, and the whole sweep as an MP4 file: drawn by the adapter that
//! // ROTVIZ_BACKEND names (Mesa's llvmpipe or lavapipe without a GPU), opened on first use.
//! let png = pipeline.render(&pipeline.plan(&still, Some(Format::Png))?, &Sink::Memory, None)?;
//! assert!(png.bytes.starts_with(b"\x89PNG"));
//! let dir = std::env::temp_dir().join(format!("rotviz-doc-{}", std::process::id()));
//! let sweep = RenderRequest { frames: Some(12), size: Some([320, 180]), ..Default::default() };
//! let mp4 = Sink::File(dir.join("sweep.mp4"));
//! let made = pipeline.render(&pipeline.plan(&sweep, Some(Format::Mp4))?, &mp4, None)?;
//! assert_eq!(made.manifest.map(|m| m.frame_count), Some(12));
//! # std::fs::remove_dir_all(&dir)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Keep an [`Adapter`] for many renders ([`Pipeline::render`] takes one), and use
//! [`Pipeline::render_with`] for progress and a deadline.
//!
//! # The layers
//!
//! Each layer is a crate of its own, and the dependencies run one way: `rotviz-core`
//! (rotation, dynamics, scene, figure: pure Rust, also for wasm32) ← `rotviz-raster` (wgpu)
//! and `rotviz-vector` (SVG, PDF) ← `rotviz-output` (files, sequences, animations) ←
//! `rotviz-pipeline` (this front door) ← `rotviz-serve` ← `rotviz` (this crate: the front
//! door re-exported, and the command line). What lies below the front door is used through
//! its own crate (`rotviz_core::rotation` for conversions, `rotviz_core::dynamics` for the
//! motions, `rotviz_diff` for image comparison), not re-exported here. See
//! `docs/architecture.md`.

#![deny(missing_docs)]

pub use rotviz_pipeline::{
    Adapter, AnimationOptions, Backend, Caps, Deadline, FileManifest, Format, Image, JobError,
    Knob, Pipeline, Plan, PlotRequest, Preset, Product, Refusal, RenderError, RenderRequest,
    Rendered, RequestError, SHEET_GUTTER, Scene, SceneError, Shard, Sink, VectorOptions,
    ViewWarning, check_hold, default_hold, parse_format, plot_format, preset, presets,
};

/// Cluster runs: a shard's text, `assemble`, and the encoding of assembled frames.
pub use rotviz_pipeline::shard;

// The binary's subcommands, public only so that `main.rs` (another crate) can call them. Their
// doc comments are the command line's help, where `<scene name>` is text, not HTML.
#[doc(hidden)]
#[allow(rustdoc::invalid_html_tags)]
pub mod cli;
