//! `[figure.gimbal]`: the body in three rings, each a flat band turning about its axle in the
//! ring outside it, with the pins it turns on; near gimbal lock the aligned axles in the
//! warning colour, labelled.
//!
//! Each band is cut into short flat pieces, each its own mesh (both sides facing out), sorted
//! with the body farthest first: the vector backend paints meshes in order, and a ring passes
//! both in front of and behind the body and the other rings. The rings stand outside the
//! body's reach, so a piece that overlaps the body on the screen lies wholly before or behind
//! it, and the order by distance is the order of painting. Every ring face hides lines behind
//! it as the body's faces do.

use std::f64::consts::TAU;

use glam::{DMat3, DVec3};

use super::*;
use crate::figure::GimbalAngles;
use crate::rotation::{EulerAngles, Gimbal};
use crate::scene::{Element, GimbalSpec, Theme};

/// Flat pieces a ring's band is cut into, and points round each of its edges.
const PIECES: usize = 64;
/// The rings' labels and the warning's: they name things, not directions (the view's
/// readability check leaves them out).
pub(super) fn gimbal_labels(figure: &Figure) -> Vec<String> {
    let Some(parts) = &figure.gimbal else {
        return Vec::new();
    };
    let gimbal = parts.gimbal();
    let names = gimbal.angle_names();
    let angle_of_ring = gimbal.angle_of_ring();
    [Element::Ring1, Element::Ring2, Element::Ring3]
        .iter()
        .enumerate()
        .filter_map(|(k, &e)| figure.look(e, names[angle_of_ring[k]]).label)
        .chain(figure.look(Element::GimbalLock, "gimbal lock").label)
        .collect()
}

/// How far the outer ring's pins stand out past it (bearings in a fixed frame), in widths.
const STUB: f64 = 1.2;

/// The rings' sizes and the run's angles, fixed for the run.
#[derive(Debug, Clone)]
pub(crate) struct GimbalParts {
    angles: GimbalAngles,
    /// Middle radii, outer ring first.
    radii: [f64; 3],
    /// Each band's width across.
    width: f64,
    labels: bool,
    lock_warning: f64,
}

impl GimbalParts {
    /// The parts of `spec` round a body reaching `reach` from the fixed point.
    pub(crate) fn new(spec: &GimbalSpec, motion: &Motion, duration: f64, reach: f64) -> Self {
        let width = spec.width.unwrap_or(0.1 * reach);
        let gap = 0.07 * reach;
        let inner = 1.06 * reach + 0.5 * width;
        let radii = spec
            .radii
            .unwrap_or([inner + 2.0 * (width + gap), inner + width + gap, inner]);
        GimbalParts {
            angles: GimbalAngles::new(Gimbal::new(spec.convention), motion, duration),
            radii,
            width,
            labels: spec.labels,
            lock_warning: spec.lock_warning_deg.to_radians(),
        }
    }

    /// The angles at t, where the motion's attitude is `a`.
    pub(crate) fn angles(&self, motion: &Motion, t: f64, a: DMat3) -> EulerAngles {
        self.angles.at(motion, t, a)
    }

    /// The gimbal.
    pub(crate) fn gimbal(&self) -> Gimbal {
        self.angles.gimbal()
    }

    /// The run's angles.
    pub(crate) fn track(&self) -> &GimbalAngles {
        &self.angles
    }

    /// How far out the parts reach: the outer ring's pins.
    pub(crate) fn reach(&self) -> f64 {
        self.radii[0] + (0.5 + STUB) * self.width
    }

    /// Whether the angles lie within the warning's reach of gimbal lock.
    pub(crate) fn near_lock(&self, angles: EulerAngles) -> bool {
        self.gimbal().from_lock(angles) <= self.lock_warning
    }
}

/// Each ring's plane in its own axes: its axle u and the direction p in the band's plane at
/// right angles to it (for rings 1 and 2 the axle of the ring inside, where its pins are; for
/// ring 3 the third axis). Outer ring first.
fn ring_planes(gimbal: &Gimbal) -> [(DVec3, DVec3); 3] {
    let axes = gimbal.axes().map(|a| a.index());
    let third = 3 - axes[2] - axes[1];
    let unit = |i: usize| DVec3::AXES[i];
    [
        (unit(axes[0]), unit(axes[1])),
        (unit(axes[1]), unit(axes[2])),
        (unit(axes[2]), unit(third)),
    ]
}

impl Figure {
    /// The gimbal at t: its rings sorted with the body's meshes (already in `meshes`), their
    /// edges, the pins, and the lock warning.
    pub(super) fn gimbal(
        &self,
        parts: &GimbalParts,
        motion: &Motion,
        state: &crate::dynamics::State,
        meshes: &mut Vec<Mesh>,
        lines: &mut Vec<Line>,
        labels: &mut Vec<Label>,
    ) {
        let gimbal = parts.gimbal();
        let angles = parts.angles(motion, state.t, state.orientation);
        let rings = gimbal.rings(angles);
        let axles = gimbal.axles(angles);
        let planes = ring_planes(&gimbal);
        let eye = self.camera.eye.as_dvec3();
        let forward = (self.camera.target.as_dvec3() - eye).normalize();
        // The body as one unit, at its centre; each piece of band at its own.
        let body_centre = state.orientation.transpose() * self.body_offset;
        let mut units: Vec<(f64, Vec<Mesh>)> =
            vec![((body_centre - eye).length(), std::mem::take(meshes))];
        let elements = [Element::Ring1, Element::Ring2, Element::Ring3];
        let names = gimbal.angle_names();
        let angle_of_ring = gimbal.angle_of_ring();
        let w = 0.5 * parts.width;
        let pin_look = self.look(Element::Edges, "");
        for k in 0..3 {
            let (u, p) = planes[k];
            let radius = parts.radii[k];
            let look = self.look(elements[k], names[angle_of_ring[k]]);
            let face = self.ring_face(k, elements[k]);
            let at = |beta: f64, r: f64| rings[k] * ((u * beta.cos() + p * beta.sin()) * r);
            let normal = rings[k] * u.cross(p);
            for j in 0..PIECES {
                let (b0, b1) = (
                    TAU * j as f64 / PIECES as f64,
                    TAU * (j + 1) as f64 / PIECES as f64,
                );
                let quad = [
                    at(b0, radius - w),
                    at(b0, radius + w),
                    at(b1, radius + w),
                    at(b1, radius - w),
                ];
                let centre = quad.iter().copied().sum::<DVec3>() / 4.0;
                units.push((
                    (centre - eye).length(),
                    vec![band_piece(quad, normal, face)],
                ));
            }
            let edge = |r: f64| Line {
                points: (0..=PIECES)
                    .map(|j| v(at(TAU * j as f64 / PIECES as f64, r)))
                    .collect(),
                color: look.color,
                width: look.width,
                dash: None,
                hidden: self.edge_hidden(),
                arrow: None,
            };
            lines.extend([edge(radius - w), edge(radius + w)]);
            // At the ring's pin on the negative end of its axle: the one point of the ring its
            // own turning does not move (a spinning ring's label stays put), and away from the
            // axes, drawn on their positive ends. Left out while the axle points within 30° of
            // the eye, where the pin is seen in the middle of the figure.
            if parts.labels && axles[k].cross(forward).length() > 0.5 {
                let spot = -axles[k] * radius;
                self.label_as(labels, spot, &look, self.beyond(spot, 4.0), LINE);
            }
            // The pins this ring turns on, out to the ring outside it (or a fixed frame).
            let (from, to) = match k {
                0 => (radius + w, radius + w + STUB * parts.width),
                _ => (radius + w, parts.radii[k - 1] - w),
            };
            for sign in [-1.0, 1.0] {
                lines.push(Line {
                    points: vec![v(axles[k] * (sign * from)), v(axles[k] * (sign * to))],
                    color: pin_look.color,
                    width: 2.6 * pin_look.width,
                    dash: None,
                    hidden: self.edge_hidden(),
                    arrow: None,
                });
            }
        }
        units.sort_by(|a, b| b.0.total_cmp(&a.0));
        meshes.extend(units.into_iter().flat_map(|(_, m)| m));
        if parts.near_lock(angles) {
            self.lock_warning(parts, axles, lines, labels);
        }
    }

    /// The axles of the outer and inner rings, nearly or wholly aligned, drawn through the
    /// gimbal in the warning colour and labelled.
    fn lock_warning(
        &self,
        parts: &GimbalParts,
        axles: [DVec3; 3],
        lines: &mut Vec<Line>,
        labels: &mut Vec<Label>,
    ) {
        let look = self.look(Element::GimbalLock, "gimbal lock");
        let reach = parts.reach();
        for axle in [axles[0], axles[2]] {
            lines.push(Line {
                points: vec![v(-axle * reach), v(axle * reach)],
                color: look.color,
                width: look.width,
                dash: look.dash,
                hidden: self.hidden(0.6),
                arrow: None,
            });
        }
        // At the end of the fixed axle that stands higher on the image.
        let top = if axles[0].z >= 0.0 {
            axles[0]
        } else {
            -axles[0]
        };
        let spot = top * reach;
        self.label_as(labels, spot, &look, self.beyond(spot, 6.0), VECTOR);
    }

    /// Ring k's band colour: its edge's hue, paler (towards the background where that is
    /// dark); in print three greys, the outer ring the lightest.
    fn ring_face(&self, k: usize, element: Element) -> Color {
        let given = self.spec.style.element(element).and_then(|o| o.color);
        let theme_edge = (palette(self.spec.style.theme).element)(element).0;
        let base = given.unwrap_or(theme_edge).linear();
        let (toward, amount) = match self.spec.style.theme {
            Theme::Dark => (self.spec.background.linear(), 0.55),
            Theme::Print => ([1.0; 4], [0.9, 0.84, 0.78][k]),
            Theme::Light => ([1.0; 4], 0.62),
        };
        let mix = |i: usize| base[i] + (toward[i] - base[i]) * amount;
        Color::from_linear([mix(0), mix(1), mix(2), 1.0])
    }
}

/// One flat piece of a band, both sides facing out (a band is seen from either side).
fn band_piece(quad: [DVec3; 4], normal: DVec3, color: Color) -> Mesh {
    let [a, b, c, d] = quad.map(v);
    let n = v(normal);
    let front = if (b - a).cross(c - a).dot(n) >= 0.0 {
        [[a, b, c], [a, c, d]]
    } else {
        [[a, c, b], [a, d, c]]
    };
    let back = front.map(|[p, q, r]| [p, r, q]);
    Mesh {
        triangles: vec![front[0], front[1], back[0], back[1]],
        normals: vec![n, n, -n, -n],
        vertex_normals: Vec::new(),
        color,
        convex: false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Scene, preset};

    fn scene_and_motion(name: &str) -> (Scene, Motion) {
        let scene = preset(name).unwrap();
        let motion = scene.build_motion().unwrap();
        (scene, motion)
    }

    #[test]
    fn each_ring_is_drawn_at_its_partial_product() {
        for name in ["gimbal-lock", "aircraft-gimbal", "gyroscope-in-gimbals"] {
            let (scene, motion) = scene_and_motion(name);
            let figure = Figure::new(&scene, &motion);
            let parts = figure.gimbal.clone().unwrap();
            for k in 0..=8 {
                let t = scene.duration * k as f64 / 8.0;
                let frame = figure.frame(&motion, t);
                let a = motion.orientation(t);
                let angles = parts.angles(&motion, t, a);
                let rings = parts.gimbal().rings(angles);
                // The body sits in ring 3: its attitude is the body's.
                let body = (rings[2] - a.transpose())
                    .to_cols_array()
                    .iter()
                    .fold(0.0f64, |m, v| m.max(v.abs()));
                assert!(body < 1e-12, "{name} at {t}: {body}");
                let planes = ring_planes(&parts.gimbal());
                for (ring, (u, p)) in planes.iter().enumerate() {
                    let normal = v(rings[ring] * u.cross(*p));
                    let radius = parts.radii[ring] as f32;
                    // Every band piece of this ring lies in its plane, at its radius.
                    let pieces: Vec<&Mesh> = frame
                        .meshes
                        .iter()
                        .filter(|m| m.triangles.len() == 4)
                        .filter(|m| m.normals[0].cross(normal).length() < 1e-5)
                        .filter(|m| {
                            let r = m.triangles[0].iter().map(|p| p.length()).sum::<f32>() / 3.0;
                            (r - radius).abs() < 0.6 * parts.width as f32
                        })
                        .collect();
                    assert_eq!(pieces.len(), PIECES, "{name} ring {ring} at {t}");
                    for piece in pieces {
                        for p in piece.triangles.iter().flatten() {
                            assert!(p.dot(normal).abs() < 1e-5, "{name}: off the ring's plane");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn the_lock_warning_shows_within_its_window_only() {
        let (scene, motion) = scene_and_motion("gimbal-lock");
        let figure = Figure::new(&scene, &motion);
        let parts = figure.gimbal.clone().unwrap();
        let lock = figure.look(Element::GimbalLock, "").color;
        let (mut inside, mut outside) = (0, 0);
        for k in 0..=400 {
            let t = scene.duration * k as f64 / 400.0;
            let frame = figure.frame(&motion, t);
            let shown = frame.lines.iter().filter(|l| l.color == lock).count();
            let labelled = frame.labels.iter().any(|l| l.text == "gimbal lock");
            let angles = parts.angles(&motion, t, motion.orientation(t));
            let from_lock = parts.gimbal().from_lock(angles).to_degrees();
            if from_lock <= 10.0 {
                inside += 1;
                assert!(shown >= 2, "at {t} ({from_lock:.2}° from lock)");
                assert!(labelled);
                // The two highlighted axles: the outer ring's and the inner ring's.
                let axles = parts.gimbal().axles(angles);
                let angle = axles[0].cross(axles[2]).length().asin().to_degrees();
                assert!((angle - from_lock).abs() < 1e-9, "{angle} vs {from_lock}");
            } else {
                outside += 1;
                assert_eq!(shown, 0, "at {t} ({from_lock:.2}° from lock)");
                assert!(!labelled);
            }
        }
        assert!(
            inside > 10 && outside > 100,
            "{inside} inside, {outside} outside"
        );
    }
}
