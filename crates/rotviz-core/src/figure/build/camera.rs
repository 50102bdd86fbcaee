//! The figure's camera: fixed for the run, from the scene's view.

use glam::{DVec3, Vec3};

use super::v;
use crate::figure::frame::{Camera, Projection};
use crate::scene::{CameraKind, FigureSpec};

/// The camera of a figure: fixed for the run.
pub(crate) fn camera_for(s: &FigureSpec, space_axis: f64, aspect: f64) -> Camera {
    let target = s
        .target
        .map(DVec3::from_array)
        .unwrap_or(DVec3::Z * (0.18 * space_axis));
    let (az, el) = (s.azimuth_deg.to_radians(), s.elevation_deg.to_radians());
    let direction = DVec3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin());
    let window = s.panels.as_ref().map_or(Camera::WHOLE, |p| p.view_window());
    let aspect = aspect * ((window[2] - window[0]) / (window[3] - window[1])) as f64;
    // Fit the space axes: a view about 2.1 axis lengths high (wider for tall images).
    let fit = 2.1 * space_axis * (1.0f64).max(1.4 / aspect) / s.zoom;
    let fov = s.fov_deg.to_radians();
    let distance = s.distance.unwrap_or(0.5 * fit / (0.5 * fov).tan());
    let projection = match s.camera {
        CameraKind::Orthographic => Projection::Orthographic { height: fit as f32 },
        CameraKind::Perspective => Projection::Perspective { fov_y: fov as f32 },
    };
    // An orthographic view looks the same from any distance; keep the eye well outside.
    let standoff = match s.camera {
        CameraKind::Perspective => distance,
        CameraKind::Orthographic => distance.max(4.0 * space_axis),
    };
    let eye = s
        .eye
        .map(DVec3::from_array)
        .unwrap_or(target + direction * standoff);
    Camera {
        eye: v(eye),
        target: v(target),
        up: up_for(eye - target),
        projection,
        window,
    }
}

/// Space z up on the screen, unless the view looks (nearly) along z: then space y, so that a
/// view from straight above shows x to the right and y up, as on a page.
fn up_for(toward_eye: DVec3) -> Vec3 {
    let d = toward_eye.normalize();
    if d.cross(DVec3::Z).length() < 1e-6 {
        Vec3::Y
    } else {
        Vec3::Z
    }
}

impl super::Figure {
    /// Why every frame from this camera would show nothing, if it would: the figure (within a
    /// sphere of the space axes' length about the origin) out of view, or under a pixel; with
    /// the `[figure]` keys to blame, most likely first.
    pub fn empty_view(&self) -> Option<(String, &'static [&'static str])> {
        let r = self.space_axis as f32;
        let camera = self.camera;
        let aspect = self.aspect as f32;
        let clip = camera.view_projection(aspect, r + camera.target.length())
            * glam::Vec4::new(0.0, 0.0, 0.0, 1.0);
        let (centre, radius) = match camera.projection {
            Projection::Orthographic { height } => (clip.truncate().truncate(), 2.0 * r / height),
            Projection::Perspective { fov_y } => {
                let depth = clip.w;
                if camera.eye.length() <= r {
                    return None;
                }
                if depth <= 0.0 {
                    return Some((
                        "the camera looks away from the figure; check `figure.eye` and `figure.target`"
                            .into(),
                        &["target", "eye"],
                    ));
                }
                (
                    clip.truncate().truncate() / depth,
                    r / (depth * (0.5 * fov_y).tan()),
                )
            }
        };
        if !(centre.is_finite() && radius.is_finite()) || radius * 360.0 < 0.5 {
            return Some((
                "the figure would be smaller than a pixel; check `figure.zoom`, `figure.distance` and `figure.eye`"
                    .into(),
                &["zoom", "distance", "eye"],
            ));
        }
        if centre.x.abs() > 1.0 + radius / aspect || centre.y.abs() > 1.0 + radius {
            return Some((
                "the figure is outside the view; check `figure.target` and `figure.eye`".into(),
                &["target", "eye"],
            ));
        }
        None
    }
}
