//! `[[figure.views]]`: several views of one idea in one figure, each with its own figure and
//! motion, laid out in a grid and seen by one camera.

use glam::{DMat3, DVec3, Vec3};

use super::*;
use crate::dynamics::Motion;
use crate::figure::frame::*;
use crate::scene::{MotionSpec, Scene};

/// One of several views: its figure and motion, where it sits in space (seen by the one
/// camera), and its caption's place (pixels at 720 lines).
#[derive(Debug, Clone)]
pub(super) struct ViewPart {
    pub(super) figure: Figure,
    pub(super) motion: Motion,
    /// Turns the view's figure about `pivot` (the target) so that the one camera sees it from
    /// the view's own viewpoint; the identity where the view has none.
    pub(super) turn: DMat3,
    pub(super) pivot: DVec3,
    pub(super) offset: DVec3,
    pub(super) caption: String,
    pub(super) caption_at: [f32; 2],
}

impl Figure {
    /// `[[figure.views]]`: a figure for each view, in a cell of a grid, all seen by one camera
    /// (the same viewpoint for each, so that they compare), which is fitted to the grid.
    pub(super) fn lay_out_views(&mut self, scene: &Scene, size: [u32; 2]) {
        let n = scene.figure.views.len() as u32;
        let columns = scene.figure.views_per_row.clamp(1, n);
        let rows = n.div_ceil(columns);
        let [width, height] = size;
        let cell = [(width / columns).max(1), (height / rows).max(1)];
        let easing = match &scene.motion {
            MotionSpec::Rotations { easing, .. } => *easing,
            _ => Default::default(),
        };
        let mut parts = Vec::new();
        for (i, view) in scene.figure.views.iter().enumerate() {
            let mut sub = scene.clone();
            if let (Some(steps), MotionSpec::Rotations { .. }) = (&view.steps, &scene.motion) {
                sub.motion = MotionSpec::Rotations {
                    steps: steps.clone(),
                    easing,
                };
            }
            if let Some(w) = view.omega {
                match &mut sub.motion {
                    MotionSpec::TorqueFree { omega, .. } | MotionSpec::RigidBody { omega, .. } => {
                        *omega = DVec3::from_array(w)
                    }
                    _ => {}
                }
            }
            sub.figure.views.clear();
            sub.figure.texts.clear();
            sub.figure.auto_view = false;
            sub.figure.azimuth_deg = view.azimuth_deg.unwrap_or(self.spec.azimuth_deg);
            sub.figure.elevation_deg = view.elevation_deg.unwrap_or(self.spec.elevation_deg);
            sub.output.size = cell;
            let Ok(motion) = sub.build_motion() else {
                continue;
            };
            let figure = Figure::new(&sub, &motion);
            parts.push((i as u32, figure, motion, view.caption.clone()));
        }
        if parts.is_empty() {
            return;
        }
        // One camera for all, from the figure's viewpoint, seeing `rows` cells high; a view
        // with its own viewpoint is turned about the target so that this camera sees it as its
        // own camera would.
        let cell_aspect = cell[0] as f64 / cell[1] as f64;
        let mut camera = camera_for(&self.spec, self.space_axis, cell_aspect);
        let (cell_height, grow) = match camera.projection {
            Projection::Orthographic { height } => (height as f64, rows as f32),
            Projection::Perspective { fov_y } => {
                let distance = (camera.eye - camera.target).length();
                (
                    2.0 * distance as f64 * (0.5 * fov_y as f64).tan(),
                    rows as f32,
                )
            }
        };
        match &mut camera.projection {
            Projection::Orthographic { height } => *height *= grow,
            Projection::Perspective { .. } => {
                camera.eye = camera.target + (camera.eye - camera.target) * grow;
            }
        }
        camera.window = self.camera.window;
        let forward = (camera.target - camera.eye).normalize().as_dvec3();
        let right = forward.cross(camera.up.as_dvec3()).normalize();
        let up = right.cross(forward);
        let cell_width = cell_height * cell[0] as f64 / cell[1] as f64;
        let image_width = REFERENCE_HEIGHT * self.aspect as f32;
        let basis = |c: &Camera| {
            let forward = (c.target - c.eye).normalize().as_dvec3();
            let right = forward.cross(c.up.as_dvec3()).normalize();
            DMat3::from_cols(right, right.cross(forward), forward)
        };
        let seen_from = basis(&camera);
        let pivot = camera.target.as_dvec3();
        self.views = parts
            .into_iter()
            .map(|(i, figure, motion, caption)| {
                let turn = seen_from * basis(&figure.camera).transpose();
                let (column, row) = (i % columns, i / columns);
                let caption_width =
                    crate::figure::layout::text_advance(&caption, self.spec.typeface)
                        * (self.spec.label_size * 1.05) as f32;
                let across = column as f64 - 0.5 * (columns - 1) as f64;
                let down = row as f64 - 0.5 * (rows - 1) as f64;
                ViewPart {
                    figure,
                    motion,
                    turn,
                    pivot,
                    offset: right * (across * cell_width) - up * (down * cell_height),
                    caption,
                    // Centred over its cell, clear of a contact sheet's time at the top left.
                    caption_at: [
                        (column as f32 + 0.5) * image_width / columns as f32 - 0.5 * caption_width,
                        row as f32 * REFERENCE_HEIGHT / rows as f32 + 14.0,
                    ],
                }
            })
            .collect();
        self.camera = camera;
    }

    /// `[[figure.views]]`: each view's figure, motion and caption.
    pub(in crate::figure) fn view_parts(&self) -> impl Iterator<Item = (&Figure, &Motion, &str)> {
        self.views
            .iter()
            .map(|v| (&v.figure, &v.motion, v.caption.as_str()))
    }

    /// `[[figure.views]]`: each view's figure at t, moved to its place beside the others, with
    /// its caption above it; one camera sees them all.
    pub(super) fn views_contents(&self, t: f64) -> Frame {
        let mut frame = self.contents_around(Vec::new(), Vec::new(), Vec::new());
        for view in &self.views {
            let part = view.figure.contents(&view.motion, t);
            let (turn, pivot) = (view.turn.as_mat3(), v(view.pivot));
            let shift = v(view.offset);
            let place = |p: Vec3| pivot + turn * (p - pivot) + shift;
            frame.meshes.extend(part.meshes.into_iter().map(|mut m| {
                for triangle in &mut m.triangles {
                    for p in triangle {
                        *p = place(*p);
                    }
                }
                for n in &mut m.normals {
                    *n = turn * *n;
                }
                for corners in &mut m.vertex_normals {
                    for n in corners {
                        *n = turn * *n;
                    }
                }
                m
            }));
            let placed = |mut l: Line| {
                for p in &mut l.points {
                    *p = place(*p);
                }
                l
            };
            frame.lines.extend(part.lines.into_iter().map(&placed));
            frame.casings.extend(part.casings.into_iter().map(&placed));
            frame.labels.extend(part.labels.into_iter().map(|mut l| {
                l.anchor = place(l.anchor);
                l
            }));
            if !view.caption.is_empty() {
                frame.captions.push(crate::figure::Caption {
                    text: view.caption.clone(),
                    position: view.caption_at,
                    color: self.ink(),
                    size: (self.spec.label_size * 1.05) as f32,
                });
            }
        }
        frame
    }
}
