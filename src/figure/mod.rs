//! The figure: from the motion's state at time t and the scene's `[figure]` section to a
//! [`Frame`] of resolved primitives. All conventions are settled here; the renderer draws.

mod frame;

pub use frame::{Camera, Caption, Color, Dash, Frame, Hidden, Label, Line, Mesh, Projection};
mod build;

pub use build::Figure;
