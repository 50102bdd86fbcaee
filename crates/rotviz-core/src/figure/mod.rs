//! The figure: from the motion's state at time t and the scene's `[figure]` section to a
//! [`Frame`] of resolved primitives. All conventions are settled here; the renderer draws.

mod frame;

pub use frame::{
    CASING, Camera, Caption, Color, Dash, Frame, HALO_RADIUS, Hidden, Label, Line, Mesh,
    Projection, Typeface,
};
mod build;
mod gimbal;
mod layout;
mod panels;
mod screen;
mod view;

pub use crate::math::{MathText, PathOp, math_font, math_text};
pub use build::{Figure, FrameSequence, Poinsot, PointVelocities, cone_angles, point_velocities};
pub use layout::convex_hull;
pub use layout::{LabelMemory, ScreenRect, ScreenSegment, content_bounds};

/// The label layout's workings, for the test suites that check it (not used to draw): where
/// each label's box lands, the lines' pieces on the screen, the keys a label is remembered by
/// from frame to frame.
pub mod test_support {
    pub use super::layout::{label_rects, memory_keys, screen_segments};
}
pub(crate) use gimbal::GimbalAngles;
pub(crate) use panels::{PanelColors, Panels};
pub use screen::{
    REFERENCE_HEIGHT, ScreenLine, caption_size, label_placement, overlay_projection,
    pixel_projector,
};
pub use view::ViewReport;
