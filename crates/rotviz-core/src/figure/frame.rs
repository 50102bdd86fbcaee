//! The resolved picture of one instant: primitives in world space (f32), colours, widths and
//! styles settled. The renderer draws exactly this and knows nothing of Euler angles.

use glam::{Mat4, Vec3};

pub use crate::scene::{Color, Typeface};

/// How the camera projects.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Projection {
    /// Perspective.
    Perspective {
        /// Vertical field of view, radians.
        fov_y: f32,
    },
    /// Orthographic.
    Orthographic {
        /// Height of the view, world units.
        height: f32,
    },
}

/// Where the figure is seen from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// The eye, world coordinates.
    pub eye: Vec3,
    /// The point looked at.
    pub target: Vec3,
    /// The image's up direction.
    pub up: Vec3,
    /// Perspective or orthographic.
    pub projection: Projection,
    /// The part of the image the view fills, as fractions of its width and height from the
    /// top-left: left, top, right, bottom ([`Camera::WHOLE`] for all of it; less beside panels).
    pub window: [f32; 4],
}

/// Dash pattern in pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dash {
    /// Drawn length, pixels at 720 lines.
    pub on: f32,
    /// Gap length, pixels at 720 lines.
    pub off: f32,
}

/// How the parts of a line hidden behind a surface are drawn (the textbook's hidden lines).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Hidden {
    /// Dashed, with the line's colour at an opacity.
    Dashed {
        /// The dashes.
        dash: Dash,
        /// The opacity, 0 to 1.
        opacity: f32,
    },
    /// Solid at an opacity.
    Faded {
        /// The opacity, 0 to 1.
        opacity: f32,
    },
    /// Not drawn.
    Omitted,
    /// Drawn as if visible (shows through).
    Shown,
}

/// A polyline of constant width.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// The polyline's points, world coordinates.
    pub points: Vec<Vec3>,
    /// Its colour.
    pub color: Color,
    /// Pixels at 720 lines of height (scaled with the image).
    pub width: f32,
    /// Dashes, if any, where it is visible.
    pub dash: Option<Dash>,
    /// How it is drawn where a surface hides it.
    pub hidden: Hidden,
    /// An arrowhead at the last point: length and half-width in pixels at 720p.
    pub arrow: Option<(f32, f32)>,
}

/// A triangle mesh (the body or a part of it, an ellipsoid, a cone). What hides a line is
/// worked out from its front faces, whatever its shape; the raster renderer's depth test does
/// not care. Translucent meshes are drawn in order, so the farther comes first.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// Three vertices per triangle, with one normal per triangle.
    pub triangles: Vec<[Vec3; 3]>,
    /// One normal per vertex (smooth shading), or empty for flat faces.
    pub normals: Vec<Vec3>,
    /// Empty for a flat-shaded mesh (the box); for a curved surface, the surface's normal at
    /// each triangle's corners: the raster renderer shades it smoothly, and the vector backend
    /// fills its outline once rather than each facet.
    pub vertex_normals: Vec<[Vec3; 3]>,
    /// Its colour.
    pub color: Color,
    /// False for a solid of any shape (a mesh read from a file): the vector backend then
    /// paints its front triangles one by one, farthest first, rather than one outline a plane.
    pub convex: bool,
}

/// Text centred on a point in space, moved by `offset` pixels (at 720p, y down) on the screen.
#[derive(Debug, Clone, PartialEq)]
pub struct Label {
    /// The point the label belongs to, world coordinates.
    pub anchor: Vec3,
    /// Its text (`$…$` is math).
    pub text: String,
    /// Its colour.
    pub color: Color,
    /// Font size in pixels at 720p.
    pub size: f32,
    /// Its offset from the anchor on the image, pixels at 720 lines.
    pub offset: [f32; 2],
    /// Where the figure asked for it; `offset` is where the layout put it (the two differ
    /// where something else was in the way).
    pub preferred_offset: [f32; 2],
    /// Placement order: lower first (the nearer its preferred spot).
    pub priority: u8,
}

/// Text placed on the screen rather than in space: its top-left corner at `position` pixels
/// (at 720p, from the image's top-left, scaled with the image), e.g. a contact sheet's time.
#[derive(Debug, Clone, PartialEq)]
pub struct Caption {
    /// Its text.
    pub text: String,
    /// Where it starts on the image, pixels at 720 lines.
    pub position: [f32; 2],
    /// Its colour.
    pub color: Color,
    /// Font size in pixels at 720p.
    pub size: f32,
}

/// Everything to draw for one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// The image's background.
    pub background: Color,
    /// The camera.
    pub camera: Camera,
    /// Direction towards the key light, world space.
    pub light: Vec3,
    /// Surfaces.
    pub meshes: Vec<Mesh>,
    /// Lines, drawn over the surfaces with their hidden parts styled.
    pub lines: Vec<Line>,
    /// Bands of the background colour, [`CASING`] wider each side than the lines they lie
    /// under, drawn after the surfaces and before every line and never where hidden: a line
    /// over a face is then read against the background, as a label is against its halo.
    /// Empty where nothing is drawn to pass over.
    pub casings: Vec<Line>,
    /// Labels, placed by the layout.
    pub labels: Vec<Label>,
    /// Text on the image.
    pub captions: Vec<Caption>,
    /// Lines drawn flat on the image over everything else (plots beside the view): points
    /// are pixels at 720 lines of height from the top-left (x, y, 0), scaled with the image.
    pub overlay: Vec<Line>,
    /// A thin outline of this colour round each label's glyphs (the background), so that a
    /// line passing under a label never cuts a letter; `None` on a transparent background.
    pub label_halo: Option<Color>,
    /// The face of every label and caption.
    pub typeface: Typeface,
}

/// The label halo's radius in pixels at 720p.
pub const HALO_RADIUS: f32 = 1.6;

/// How far a line's casing reaches past each side of the line, pixels at 720p.
pub const CASING: f32 = 2.0;

impl Camera {
    /// The whole image.
    pub const WHOLE: [f32; 4] = [0.0, 0.0, 1.0, 1.0];

    /// View and projection matrices at an aspect ratio (width / height), with near and far
    /// planes that hold a scene of `scene_radius` around the origin, so that depth precision is
    /// spent on it. Depth runs 0 (near) to 1 (far).
    pub fn view_projection(&self, aspect: f32, scene_radius: f32) -> Mat4 {
        let view = glam::camera::rh::view::look_at_mat4(self.eye, self.target, self.up);
        let distance = (self.eye - self.target).length();
        let near = (distance - scene_radius * 2.0 - 1.0).max(1e-3);
        let far = distance + scene_radius * 2.0 + 1.0;
        let [left, top, right, bottom] = self.window;
        let (w, h) = (right - left, bottom - top);
        let aspect = aspect * w / h;
        let proj = match self.projection {
            Projection::Perspective { fov_y } => {
                glam::camera::rh::proj::directx::perspective(fov_y, aspect, near, far)
            }
            Projection::Orthographic { height } => {
                let (half_h, half_w) = (0.5 * height, 0.5 * height * aspect);
                glam::camera::rh::proj::directx::orthographic(
                    -half_w, half_w, -half_h, half_h, near, far,
                )
            }
        };
        // From the whole of NDC into the window's part of it (y up in NDC).
        let into_window = Mat4::from_cols(
            glam::Vec4::new(w, 0.0, 0.0, 0.0),
            glam::Vec4::new(0.0, h, 0.0, 0.0),
            glam::Vec4::new(0.0, 0.0, 1.0, 0.0),
            glam::Vec4::new(left + right - 1.0, 1.0 - top - bottom, 0.0, 1.0),
        );
        into_window * proj * view
    }
}

impl Frame {
    /// The camera's matrices for this frame's geometry.
    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        let radius = self
            .meshes
            .iter()
            .flat_map(|m| m.triangles.iter().flatten())
            .chain(self.lines.iter().flat_map(|l| l.points.iter()))
            .fold(1.0f32, |r, p| r.max(p.length()))
            + self.camera.target.length();
        self.camera.view_projection(aspect, radius)
    }
}
