//! rotviz's integration tests, one binary with a module per area (ripgrep's layout): each
//! drives the binary, the service or the front door as a user would. The pure rotation and
//! dynamics suites live with their code, in crates/rotviz-core/tests.
//!
//! Run one area with a filter, e.g. `cargo test --test tests -- golden::`.

mod common;

mod animations;
mod bodies;
mod browser;
mod cli_convert;
mod cli_diff;
mod cli_simulate;
mod cpu;
mod fuzz;
mod golden;
mod hostile;
mod latex;
mod layout;
mod numeric_keys;
mod output_safety;
mod plots;
mod recorded;
mod render;
mod scene_files;
#[cfg(feature = "serve")]
mod serve;
mod shards;
mod slurm;
mod usage;
mod vector;
