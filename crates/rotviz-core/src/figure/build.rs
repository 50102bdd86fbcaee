//! Builds the [`Frame`] of one instant.

mod body;
mod camera;
mod constructions;
mod euler;
mod geometry;
mod gimbal;
mod palette;
mod solid;
mod views;
pub use constructions::{Poinsot, PointVelocities, cone_angles, point_velocities};

use super::REFERENCE_HEIGHT;
use std::f64::consts::PI;

use glam::{DMat3, DVec3, Vec3};

use super::frame::*;
use super::layout::LabelMemory;
use crate::dynamics::Motion;
use crate::scene::{
    Axes, Element, FigureSpec, HiddenStyle, MotionSpec, PanelPosition, Scene, Series, Theme,
    TrailOf,
};
pub(crate) use camera::camera_for;
use geometry::{any_perpendicular, on_unit_sphere, rotate, sphere_grid};
use palette::*;
use views::ViewPart;

fn v(d: DVec3) -> Vec3 {
    d.as_vec3()
}

/// The frames of a run, k = 0 … count − 1, whose labels keep their places from frame to frame.
/// The memory restarts at each block of [`FrameSequence::BLOCK`] frames, from a warm-up over the
/// [`FrameSequence::WARM_UP`] frames before it, so frame k depends only on the frames from
/// ⌊k / BLOCK⌋·BLOCK − WARM_UP to k: a shard or a resumed run that starts anywhere draws the
/// same frames as one run from the start.
pub struct FrameSequence<'a> {
    figure: &'a Figure,
    motion: &'a Motion,
    times: crate::scene::FrameTimes,
    last: Option<(u64, LabelMemory)>,
}

impl<'a> FrameSequence<'a> {
    /// Frames in a block: labels remember their places within one.
    pub const BLOCK: u64 = 120;
    /// Frames laid out before a block begins, so its first frame's labels have settled.
    pub const WARM_UP: u64 = 15;

    /// The frames of `figure` over `motion` at `times`.
    pub fn new(figure: &'a Figure, motion: &'a Motion, times: crate::scene::FrameTimes) -> Self {
        Self {
            figure,
            motion,
            times,
            last: None,
        }
    }

    /// Frame k.
    pub fn frame(&mut self, k: u64) -> Frame {
        let start = k / Self::BLOCK * Self::BLOCK;
        let mut memory = match self.last.take() {
            Some((j, memory)) if j + 1 == k && k != start => memory,
            _ => {
                let mut memory = LabelMemory::new();
                for j in start.saturating_sub(Self::WARM_UP)..k {
                    let _ =
                        self.figure
                            .frame_remembering(self.motion, self.times.time(j), &mut memory);
                }
                memory
            }
        };
        let frame = self
            .figure
            .frame_remembering(self.motion, self.times.time(k), &mut memory);
        self.last = Some((k, memory));
        frame
    }
}

/// The figure of a scene: its settled style and the scales that stay fixed over the run.
#[derive(Debug, Clone)]
pub struct Figure {
    spec: FigureSpec,
    motion_type: MotionSpec,
    half_extents: DVec3,
    /// A body of parts or a mesh, tessellated (empty for the box).
    pieces: std::sync::Arc<Vec<solid::Piece>>,
    /// Principal moments (Poinsot's ellipsoid, the cones' axis).
    moments: DVec3,
    /// The body's centre in body axes (the heavy top turns about a point below it).
    body_offset: DVec3,
    space_axis: f64,
    body_axis: f64,
    omega_scale: f64,
    momentum_scale: f64,
    aspect: f64,
    /// The image's height in pixels (text has a least size in pixels).
    height: u32,
    /// Fixed for the run.
    camera: Camera,
    /// `[figure.panels]`, sampled over the run.
    panels: Option<super::Panels>,
    /// Arrows of the moving point's velocities per unit of speed: the fastest is 0.8 of a
    /// body axis.
    velocity_scale: f64,
    /// The motion's length in seconds.
    duration: f64,
    /// `[[figure.views]]`, each with its own figure and motion.
    views: Vec<ViewPart>,
    /// `[figure.gimbal]`: the rings and the run's angles.
    gimbal: Option<std::sync::Arc<gimbal::GimbalParts>>,
}

impl Figure {
    /// The figure of `scene` at its own output size.
    pub fn new(scene: &Scene, motion: &Motion) -> Self {
        Self::sized(scene, motion, scene.output.size)
    }

    /// The figure of `scene` drawn at `size` pixels (the aspect and the pixel sizes follow it),
    /// whatever the scene's own output size.
    pub fn sized(scene: &Scene, motion: &Motion, size: [u32; 2]) -> Self {
        let body_offset = match scene.motion {
            MotionSpec::HeavyTop { com_distance, .. } => DVec3::Z * com_distance,
            _ => DVec3::ZERO,
        };
        let h = scene.body.half_extents;
        let reach = scene.body.reach(body_offset);
        let gimbal = scene.figure.gimbal.as_ref().map(|spec| {
            std::sync::Arc::new(gimbal::GimbalParts::new(
                spec,
                motion,
                scene.duration,
                reach,
            ))
        });
        // The space axes stand out of the gimbal, as from the body.
        let space_axis =
            (1.55 * reach + 0.25).max(gimbal.as_ref().map_or(0.0, |g| 1.25 * g.reach()));
        let body_axis = 1.3 * reach + 0.15;
        // ω and L arrows are scaled so that their longest over the run is about an axis long.
        let (mut max_omega, mut max_l) = (0.0f64, 0.0f64);
        for k in 0..=200 {
            let s = motion.state(scene.duration * k as f64 / 200.0);
            max_omega = max_omega.max(s.omega.length());
            max_l = max_l.max(s.angular_momentum.length());
        }
        let scale = |m: f64| if m > 0.0 { 0.95 * space_axis / m } else { 0.0 };
        let aspect = size[0] as f64 / size[1] as f64;
        let mut figure = Self {
            spec: scene.figure.clone(),
            motion_type: scene.motion.clone(),
            half_extents: h,
            pieces: std::sync::Arc::new(solid::pieces(&scene.body.shape)),
            moments: scene.body.moments,
            body_offset,
            space_axis,
            body_axis,
            omega_scale: scale(max_omega),
            momentum_scale: scale(max_l),
            aspect,
            height: size[1],
            camera: camera_for(&scene.figure, space_axis, aspect),
            panels: None,
            velocity_scale: 0.0,
            duration: scene.duration,
            views: Vec::new(),
            gimbal,
        };
        if let Some(point) = scene.figure.moving_point {
            let fastest = (0..=200)
                .map(|k| {
                    let t = scene.duration * k as f64 / 200.0;
                    let v = point_velocities(point, motion.omega_orientation(t), t);
                    [v.body, v.transport, v.space]
                        .iter()
                        .fold(0.0f64, |m, d| m.max(d.length()))
                })
                .fold(0.0f64, f64::max);
            figure.velocity_scale = if fastest > 0.0 {
                0.8 * figure.body_axis / fastest
            } else {
                0.0
            };
        }
        if let Some(spec) = &scene.figure.panels {
            let is_top = matches!(scene.motion, MotionSpec::HeavyTop { .. });
            let colors = figure.panel_colors();
            figure.panels = Some(super::Panels::new(
                spec,
                motion,
                scene.duration,
                is_top,
                colors,
                figure.gimbal.as_ref().map(|g| g.track()),
            ));
        }
        // `figure.view = "auto"`: the most readable viewpoint over the motion (or at the
        // still's instant).
        if figure.spec.auto_view && figure.spec.eye.is_none() {
            let span = match figure.spec.auto_view_at {
                Some(t) => (t, t),
                None => (0.0, scene.duration),
            };
            let (az, el) = figure.auto_view(motion, span);
            figure.spec.azimuth_deg = az;
            figure.spec.elevation_deg = el;
            figure.camera = camera_for(&figure.spec, figure.space_axis, figure.aspect);
        }
        if !scene.figure.views.is_empty() {
            figure.lay_out_views(scene, size);
        }
        figure
    }

    pub(super) fn spec(&self) -> &FigureSpec {
        &self.spec
    }

    pub(super) fn aspect(&self) -> f64 {
        self.aspect
    }

    pub(super) fn space_axis(&self) -> f64 {
        self.space_axis
    }

    /// The same figure seen by another camera.
    pub(super) fn with_camera(&self, camera: Camera) -> Figure {
        Figure {
            camera,
            ..self.clone()
        }
    }

    /// The same figure seen from another azimuth and elevation (degrees, as the scene's
    /// `azimuth_deg` and `elevation_deg` mean them) at a zoom (the scene's `zoom` × this),
    /// looking at the same target: for a viewer that orbits. An eye the scene placed is left
    /// for the orbit's.
    pub fn seen_from(&self, azimuth_deg: f64, elevation_deg: f64, zoom: f64) -> Figure {
        let mut figure = self.clone();
        figure.spec.azimuth_deg = azimuth_deg;
        figure.spec.elevation_deg = elevation_deg.clamp(-89.9, 89.9);
        figure.spec.zoom = self.spec.zoom * zoom.clamp(0.05, 50.0);
        figure.spec.eye = None;
        figure.camera = camera_for(&figure.spec, figure.space_axis, figure.aspect);
        figure
    }

    /// The azimuth and elevation the figure is seen from (degrees): the scene's, or, where
    /// `figure.eye` places the eye, the eye's as seen from the target.
    pub fn view_angles(&self) -> (f64, f64) {
        let seen = (self.camera.eye - self.camera.target).as_dvec3();
        if self.spec.eye.is_none() || seen.length() == 0.0 {
            return (self.spec.azimuth_deg, self.spec.elevation_deg);
        }
        let elevation = (seen.z / seen.length()).clamp(-1.0, 1.0).asin();
        let azimuth = if seen.x == 0.0 && seen.y == 0.0 {
            0.0
        } else {
            seen.y.atan2(seen.x)
        };
        (azimuth.to_degrees(), elevation.to_degrees())
    }

    /// Where `figure.eye` places the eye, if it does.
    pub fn eye(&self) -> Option<[f64; 3]> {
        self.spec.eye
    }

    /// A frame with the camera and nothing to draw: for projecting points.
    pub(super) fn frame_skeleton(&self) -> Frame {
        Frame {
            background: Color::WHITE,
            camera: self.camera,
            light: Vec3::Z,
            meshes: Vec::new(),
            lines: Vec::new(),
            casings: Vec::new(),
            labels: Vec::new(),
            captions: Vec::new(),
            overlay: Vec::new(),
            label_halo: None,
            typeface: Default::default(),
        }
    }

    /// The planes of the angle arcs drawn at t, by name, as unit normals.
    pub(super) fn arc_normals(&self, motion: &Motion, t: f64) -> Vec<(&'static str, DVec3)> {
        let mut out = Vec::new();
        if self.spec.turn_arrows
            && let Motion::Rotations { steps, .. } = motion
        {
            out.extend(steps.turns(t).into_iter().map(|(axis, _)| ("turn", axis)));
        }
        if !self.spec.angle_arcs {
            return out;
        }
        if let Motion::EulerTheorem { theorem, .. } = motion
            && theorem.single_rotation(t)
        {
            return out;
        }
        let e = motion.state(t).euler;
        let min = 0.5f64.to_radians();
        if e.phi.abs() > min {
            out.push(("φ", DVec3::Z));
        }
        if e.theta.abs() > min {
            out.push(("θ", e.line_of_nodes()));
        }
        if e.psi.abs() > min {
            out.push(("ψ", e.matrix().row(2)));
        }
        out
    }

    /// A line that says which instant a frame shows: its time and, for motions given by Euler
    /// angles, the angles (for contact sheets).
    pub fn instant_caption(&self, motion: &Motion, t: f64) -> String {
        let time = format!("t = {t:.2} s");
        match self.motion_type {
            MotionSpec::EulerSweep { .. } | MotionSpec::EulerRates { .. } => {
                let e = motion.state(t).euler;
                format!(
                    "{time}   φ {:.1}°  θ {:.1}°  ψ {:.1}°",
                    e.phi.to_degrees(),
                    e.theta.to_degrees(),
                    e.psi.to_degrees()
                )
            }
            _ => time,
        }
    }

    fn hidden(&self, opacity: f32) -> Hidden {
        match self.spec.hidden {
            HiddenStyle::Dashed => Hidden::Dashed {
                dash: palette(self.spec.style.theme).hidden_dash,
                opacity,
            },
            HiddenStyle::Faded => Hidden::Faded {
                opacity: 0.3 * opacity,
            },
            HiddenStyle::Omitted => Hidden::Omitted,
            HiddenStyle::Shown => Hidden::Shown,
        }
    }

    /// How `element` is drawn, its label `text` unless the scene says otherwise.
    fn look(&self, element: Element, text: &str) -> Look {
        let (color, width, dash) = (palette(self.spec.style.theme).element)(element);
        let over = self.spec.style.element(element);
        // The theme's lines and every label it colours stand at WCAG's 4.5:1 against the
        // background (a surface keeps its pale tint, its label does not); colours the scene
        // gives are its own.
        let backdrop = self.backdrop();
        // A translucent theme line is drawn opaque in the shade it had over the background:
        // overlapping pieces of a trail then look alike in every backend.
        let themed_line = if width > 0.0 {
            readable_line(color, backdrop)
        } else {
            color
        };
        let given = over.and_then(|o| o.color);
        let label_color = over
            .and_then(|o| o.label_color)
            .or(given)
            .unwrap_or_else(|| readable(color.with_alpha(1.0), backdrop));
        let color = given.unwrap_or(themed_line);
        let width = over.and_then(|o| o.width).map_or(width, |w| w as f32);
        let label = over
            .and_then(|o| o.label.clone())
            .unwrap_or_else(|| self.built_in_label(text));
        Look {
            color,
            width: self.width(width),
            dash,
            label: (self.spec.labels && !label.is_empty()).then_some(label),
            label_size: over
                .and_then(|o| o.label_size)
                .unwrap_or(self.spec.label_size) as f32,
            label_color,
        }
    }

    /// A label of the figure's own (not the scene's): in a figure set in the math face, a
    /// symbol is math as the book sets it (italic x′, φ̇ with its dot).
    fn built_in_label(&self, text: &str) -> String {
        match self.spec.typeface {
            Typeface::Tex => crate::math::symbol_as_tex(text).unwrap_or_else(|| text.to_string()),
            _ => text.to_string(),
        }
    }

    /// What lines and labels are read against: the background, or the theme's own where the
    /// background is transparent (the page it will be laid on).
    fn backdrop(&self) -> Color {
        match self.background() {
            c if c.0[3] > 0.0 => c.with_alpha(1.0),
            _ => self.spec.style.theme.background(),
        }
    }

    fn background(&self) -> Color {
        self.spec.background
    }

    /// Time series of the motion over the run, alone (`rotviz plot`): one panel per series,
    /// stacked, filling the image, each curve whole.
    pub fn plot_frame(&self, motion: &Motion, series: &[Series], duration: f64) -> Frame {
        let is_top = matches!(self.motion_type, MotionSpec::HeavyTop { .. });
        let spec = crate::scene::PanelSpec {
            series: series.to_vec(),
            position: PanelPosition::Right,
            size: 1.0,
        };
        let panels = super::Panels::new(
            &spec,
            motion,
            duration,
            is_top,
            self.panel_colors(),
            self.gimbal.as_ref().map(|g| g.track()),
        );
        let background = self.background();
        let mut frame = Frame {
            background,
            label_halo: (background.0[3] >= 1.0).then_some(background),
            typeface: self.spec.typeface,
            ..self.frame_skeleton()
        };
        let area = panels.area(REFERENCE_HEIGHT * self.aspect as f32);
        panels.draw(
            None,
            area,
            self.height,
            self.spec.typeface,
            &mut frame.overlay,
            &mut frame.captions,
        );
        frame
    }

    /// The colours plots are drawn in: the body axes' hues, ink and L's colour.
    pub(crate) fn panel_colors(&self) -> super::PanelColors {
        super::PanelColors {
            axes: [Element::BodyX, Element::BodyY, Element::BodyZ].map(|e| self.look(e, "").color),
            ink: self.ink(),
            momentum: self.look(Element::AngularMomentum, "").color,
            dashed: self.spec.style.theme == Theme::Print,
        }
    }

    /// The colour of text that belongs to no element (a contact sheet's captions).
    pub fn ink(&self) -> Color {
        palette(self.spec.style.theme).ink
    }

    /// Labels `anchor` as `look` says (nothing where its label is hidden).
    fn label_as(
        &self,
        labels: &mut Vec<Label>,
        anchor: DVec3,
        look: &Look,
        offset: [f32; 2],
        priority: u8,
    ) {
        if let Some(text) = &look.label {
            labels.push(Label {
                anchor: v(anchor),
                text: text.clone(),
                color: look.label_color,
                size: look.label_size,
                offset,
                preferred_offset: offset,
                priority,
            });
        }
    }

    fn width(&self, w: f32) -> f32 {
        w * self.spec.line_width as f32
    }

    fn arrow_line(&self, from: DVec3, to: DVec3, look: &Look, hidden_opacity: f32) -> Line {
        Line {
            points: vec![v(from), v(to)],
            color: look.color,
            width: look.width,
            dash: look.dash,
            hidden: self.hidden(hidden_opacity),
            arrow: Some((
                12.0 * self.spec.line_width as f32,
                4.5 * self.spec.line_width as f32,
            )),
        }
    }

    /// A label offset (pixels at 720p) that puts the label's centre just past a point in the
    /// screen direction of `direction` from the origin, clear of the line that ends there.
    fn beyond(&self, direction: DVec3, gap: f32) -> [f32; 2] {
        let camera = self.camera;
        let forward = (camera.target - camera.eye).normalize();
        let right = forward.cross(camera.up).normalize_or(Vec3::X);
        let up = right.cross(forward);
        let d = v(direction);
        let screen =
            glam::Vec2::new(d.dot(right), -d.dot(up)).normalize_or(glam::Vec2::new(0.0, -1.0));
        let reach = gap + 0.65 * self.spec.label_size as f32;
        (screen * reach).into()
    }

    /// An arc of radius r from `from` turning about `axis` by `angle` (both unit), as a polyline.
    /// An angle of more than a turn is drawn as its last turn, ending where it ends: more
    /// windings look the same, and their segments would grow without bound with the angle.
    fn arc(&self, axis: DVec3, from: DVec3, angle: f64, r: f64, look: &Look) -> Line {
        let (from, angle) = if angle.abs() > 2.0 * PI {
            let start = angle - 2.0 * PI * angle.signum();
            (rotate(from, axis, start), 2.0 * PI * angle.signum())
        } else {
            (from, angle)
        };
        let steps = ((angle.abs() / (PI / 90.0)).ceil() as usize).max(2);
        let points = (0..=steps)
            .map(|i| {
                let a = angle * i as f64 / steps as f64;
                v(rotate(from, axis, a) * r)
            })
            .collect();
        Line {
            points,
            color: look.color,
            width: look.width,
            dash: look.dash,
            hidden: self.hidden(0.7),
            arrow: Some((
                9.0 * self.spec.line_width as f32,
                3.6 * self.spec.line_width as f32,
            )),
        }
    }

    /// The frame at time t.
    pub fn frame(&self, motion: &Motion, t: f64) -> Frame {
        self.frame_remembering(motion, t, &mut LabelMemory::new())
    }

    /// The frame at time t, its labels kept where `memory` (the frame before's) says while
    /// those spots stay free; `memory` becomes this frame's. See [`FrameSequence`].
    pub fn frame_remembering(&self, motion: &Motion, t: f64, memory: &mut LabelMemory) -> Frame {
        let mut frame = if self.views.is_empty() {
            self.contents(motion, t)
        } else {
            self.views_contents(t)
        };
        let s = &self.spec;
        if let Some(panels) = &self.panels {
            let area = panels.area(REFERENCE_HEIGHT * self.aspect as f32);
            panels.draw(
                Some(t),
                area,
                self.height,
                s.typeface,
                &mut frame.overlay,
                &mut frame.captions,
            );
        }
        if self.spec.line_gaps {
            super::layout::gap_crossings(&mut frame, self.aspect as f32);
        }
        super::layout::place_labels(&mut frame, self.aspect as f32, memory);
        frame
    }

    /// The figure of one body at t, before gaps and label layout.
    fn contents(&self, motion: &Motion, t: f64) -> Frame {
        let state = motion.state(t);
        let s = &self.spec;
        let mut lines = Vec::new();
        let mut labels = Vec::new();
        let mut meshes = Vec::new();
        let a = state.orientation;
        let to_space = a.transpose();

        self.body_shape(to_space, &mut meshes, &mut lines);
        if let Some(parts) = &self.gimbal {
            self.gimbal(parts, motion, &state, &mut meshes, &mut lines, &mut labels);
        }
        // The body's own edges and outlines are read against its faces; every line after them
        // gets a casing.
        let cased_from = lines.len();
        self.axes(to_space, &mut lines, &mut labels);
        self.euler_construction(&state, motion, t, &mut lines, &mut labels);
        if s.turn_arrows {
            self.turn_arrows(motion, t, &mut lines, &mut labels);
        }
        if s.inertia_ellipsoid && !s.poinsot {
            self.inertia_ellipsoid(to_space, &mut meshes);
        }
        // Curves drawn on a surface (the polhode on the ellipsoid, the herpolhode on the
        // plane) get no casing: half of it would sink into the surface beside them.
        let mut on_surfaces = Vec::new();
        if s.poinsot {
            self.poinsot(
                &state,
                motion,
                t,
                &mut meshes,
                &mut on_surfaces,
                &mut labels,
            );
        }
        if s.cones {
            self.cones(&state, &mut meshes, &mut labels);
        }
        if let Some(point) = s.moving_point {
            self.moving_point(point, &state, motion, t, &mut lines, &mut labels);
        }
        self.vectors(&state, to_space, &mut lines, &mut labels);
        self.annotations(&to_space, &mut lines, &mut labels);
        lines.extend(self.trail(motion, t));
        // On a transparent background a casing would show over the page itself (as a halo
        // would): none there.
        let background = self.background();
        let casings = if meshes.is_empty() || background.0[3] < 1.0 {
            Vec::new()
        } else {
            lines[cased_from..]
                .iter()
                .map(|line| casing(line, background))
                .collect()
        };
        lines.extend(on_surfaces);
        Frame {
            casings,
            ..self.contents_around(meshes, lines, labels)
        }
    }

    /// The body: its solid parts or mesh with their edges, or the box.
    fn body_shape(&self, to_space: DMat3, meshes: &mut Vec<Mesh>, lines: &mut Vec<Line>) {
        let s = &self.spec;
        if s.show_box && !self.pieces.is_empty() {
            let color = s.box_color.with_alpha(s.box_opacity as f32);
            let (solid, edges) = self.solid(to_space, color, s.edges);
            meshes.extend(solid);
            lines.extend(edges);
        } else {
            if s.show_box {
                let color = s.box_color.with_alpha(s.box_opacity as f32);
                meshes.push(self.box_mesh(to_space, color));
            }
            if s.show_box && s.edges {
                lines.extend(self.box_edges(to_space));
            }
        }
    }

    /// The space axes x, y, z and the body axes x′, y′, z′, as the figure asks.
    fn axes(&self, to_space: DMat3, lines: &mut Vec<Line>, labels: &mut Vec<Label>) {
        let s = &self.spec;
        if s.space_axes {
            let axes = [
                (Element::SpaceX, "x"),
                (Element::SpaceY, "y"),
                (Element::SpaceZ, "z"),
            ];
            for (i, (element, name)) in axes.into_iter().enumerate() {
                let look = self.look(element, name);
                let tip = DVec3::AXES[i] * self.space_axis;
                lines.push(self.arrow_line(DVec3::ZERO, tip, &look, 0.75));
                self.label_as(labels, tip, &look, self.beyond(tip, 3.0), SPACE_AXIS);
            }
        }
        if s.body_axes {
            let axes = [
                (Element::BodyX, "x′"),
                (Element::BodyY, "y′"),
                (Element::BodyZ, "z′"),
            ];
            for (i, (element, name)) in axes.into_iter().enumerate() {
                let look = self.look(element, name);
                let tip = to_space * DVec3::AXES[i] * self.body_axis;
                lines.push(self.arrow_line(DVec3::ZERO, tip, &look, 0.85));
                self.label_as(labels, tip, &look, self.beyond(tip, 3.0), BODY_AXIS);
            }
        }
    }

    /// ω (whole or in its Euler-rate components) and L, as the figure asks.
    fn vectors(
        &self,
        state: &crate::dynamics::State,
        to_space: DMat3,
        lines: &mut Vec<Line>,
        labels: &mut Vec<Label>,
    ) {
        let s = &self.spec;
        if s.omega && self.omega_scale > 0.0 {
            let w = self.omega_tip(state, to_space);
            if w.length() > 1e-9 {
                let look = self.look(Element::Omega, "ω");
                let mut arrow = self.arrow_line(DVec3::ZERO, w, &look, 0.8);
                if s.cones {
                    // On the cones' line of contact, on both surfaces: never behind them.
                    arrow.hidden = Hidden::Shown;
                }
                lines.push(arrow);
                self.label_as(labels, w, &look, self.beyond(w, 3.0), VECTOR);
            }
        }
        if s.omega_components && self.omega_scale > 0.0 {
            self.omega_components(state, lines, labels);
        }
        if s.angular_momentum && self.momentum_scale > 0.0 {
            let l = state.angular_momentum * self.momentum_scale;
            if l.length() > 1e-9 {
                let look = self.look(Element::AngularMomentum, "L");
                lines.push(self.arrow_line(DVec3::ZERO, l, &look, 0.8));
                self.label_as(labels, l, &look, self.beyond(l, 3.0), VECTOR);
            }
        }
    }

    /// The path of the tip of z′ (or what `trail_of` names) over the last trail_duration
    /// seconds, recomputed from the motion so that each frame stands alone.
    fn trail(&self, motion: &Motion, t: f64) -> Option<Line> {
        let s = &self.spec;
        if !(s.trail && s.trail_duration > 0.0) {
            return None;
        }
        let traced = |ti: f64| match s.trail_of {
            TrailOf::Axis(i) => motion.orientation(ti).row(i) * self.body_axis,
            TrailOf::Point(p) => motion.orientation(ti).transpose() * DVec3::from_array(p),
        };
        let start = (t - s.trail_duration).max(0.0);
        if t <= start {
            return None;
        }
        let samples =
            (((t - start) * crate::scene::TRAIL_SAMPLES_PER_SECOND).ceil() as usize).max(1);
        let points: Vec<Vec3> = (0..=samples)
            .map(|i| {
                let ti = start + (t - start) * i as f64 / samples as f64;
                v(traced(ti))
            })
            .collect();
        let mut look = self.look(Element::Trail, "");
        // A body axis's trail takes that axis's hue, unless the scene colours it.
        let coloured = self
            .spec
            .style
            .element(Element::Trail)
            .is_some_and(|e| e.color.is_some());
        if let (TrailOf::Axis(i @ 0..=1), false) = (s.trail_of, coloured) {
            // The axis's hue at the theme's trail opacity, made readable as every
            // theme line is.
            let axis = [Element::BodyX, Element::BodyY][i];
            let alpha = (palette(s.style.theme).element)(Element::Trail).0.0[3];
            let faint = self.look(axis, "").color.with_alpha(alpha);
            look.color = readable_line(faint, self.backdrop());
        }
        Some(Line {
            points,
            color: look.color,
            width: look.width,
            dash: look.dash,
            hidden: self.hidden(0.5),
            arrow: None,
        })
    }

    /// A frame of these primitives with the figure's background, camera, light and text.
    fn contents_around(&self, meshes: Vec<Mesh>, lines: Vec<Line>, labels: Vec<Label>) -> Frame {
        let s = &self.spec;
        let background = self.background();
        let camera = self.camera;
        let toward_eye = (camera.eye - camera.target).normalize();
        let light =
            (toward_eye + Vec3::Z * 0.9 + toward_eye.cross(Vec3::Z).normalize_or_zero() * 0.6)
                .normalize();
        Frame {
            background,
            camera,
            light,
            meshes,
            lines,
            casings: Vec::new(),
            labels,
            captions: s
                .texts
                .iter()
                .map(|n| crate::figure::Caption {
                    text: n.text.clone(),
                    position: [n.position[0] as f32, n.position[1] as f32],
                    color: n.color.unwrap_or(self.ink()),
                    size: n.size as f32,
                })
                .collect(),
            overlay: Vec::new(),
            label_halo: (background.0[3] >= 1.0).then_some(background),
            typeface: s.typeface,
        }
    }

    /// The scene's own vectors, points and text (`[[figure.vector]]`, `[[figure.point]]`,
    /// `[[figure.text]]`), in the theme's ink unless coloured.
    fn annotations(&self, to_space: &DMat3, lines: &mut Vec<Line>, labels: &mut Vec<Label>) {
        let s = &self.spec;
        let ink = self.ink();
        let look = |color: &Option<Color>, label: &str, width: f32| {
            let color = color.unwrap_or(ink);
            Look {
                color,
                width: self.width(width),
                dash: None,
                label: (s.labels && !label.is_empty()).then(|| label.to_string()),
                label_size: s.label_size as f32,
                label_color: color,
            }
        };
        let place = |a: &crate::scene::Annotation, scale: f64| {
            let p = DVec3::from_array(a.at) * scale;
            match a.frame {
                Axes::Body => *to_space * p,
                Axes::Space => p,
            }
        };
        for a in &s.vectors {
            let look = look(&a.color, &a.label, 2.6);
            let tip = place(a, self.body_axis * a.length);
            lines.push(self.arrow_line(DVec3::ZERO, tip, &look, 0.8));
            self.label_as(labels, tip, &look, self.beyond(tip, 3.0), VECTOR);
        }
        for a in &s.points {
            let look = look(&a.color, &a.label, 4.0);
            let at = place(a, 1.0);
            lines.push(self.dot(at, &look));
            let offset = [0.0, -(6.0 + 0.6 * look.label_size)];
            self.label_as(labels, at, &look, offset, VECTOR);
        }
    }

    /// A filled dot of about 7 pixels at `at`: a ring of radius 2 px drawn 4 px wide, in the
    /// plane facing the camera.
    fn dot(&self, at: DVec3, look: &Look) -> Line {
        let camera = self.camera;
        let forward = (camera.target - camera.eye).normalize();
        let right = forward.cross(camera.up).normalize_or(Vec3::X);
        let up = right.cross(forward);
        let per_pixel = match camera.projection {
            Projection::Orthographic { height } => height / REFERENCE_HEIGHT,
            Projection::Perspective { fov_y } => {
                let depth = (v(at) - camera.eye).dot(forward).max(1e-3);
                2.0 * depth * (0.5 * fov_y).tan() / REFERENCE_HEIGHT
            }
        };
        let r = 2.0 * per_pixel;
        let points = (0..=16)
            .map(|k| {
                let a = k as f32 * std::f32::consts::TAU / 16.0;
                v(at) + (right * a.cos() + up * a.sin()) * r
            })
            .collect();
        Line {
            points,
            color: look.color,
            width: look.width,
            dash: None,
            hidden: self.hidden(0.8),
            arrow: None,
        }
    }
}

/// A band of `backdrop` beneath `line`, [`CASING`] past each side and round its arrowhead.
fn casing(line: &Line, backdrop: Color) -> Line {
    Line {
        points: line.points.clone(),
        color: backdrop.with_alpha(1.0),
        width: line.width + 2.0 * CASING,
        dash: None,
        hidden: Hidden::Omitted,
        arrow: line
            .arrow
            .map(|(length, half)| (length + 2.0 * CASING, half + 1.5 * CASING)),
    }
}

#[cfg(test)]
mod tests {
    use crate::scene::Scene;

    const SWEEP: &str = include_str!("../../scenes/euler-sweep.toml");

    fn frame(figure_toml: &str) -> super::Frame {
        let scene = Scene::parse(&format!("{SWEEP}\n{figure_toml}"), "t", "t").unwrap();
        let motion = scene.build_motion().unwrap();
        super::Figure::new(&scene, &motion).frame(&motion, 3.9)
    }

    /// Every line but the body's edges gets a casing of the background beneath it, wider by
    /// CASING each side, never drawn where hidden; none on a transparent background, and none
    /// for the curves drawn on Poinsot's surfaces.
    #[test]
    fn lines_that_may_pass_over_a_surface_have_casings() {
        use super::{CASING, Hidden};
        let f = frame("");
        let edges = f
            .lines
            .iter()
            .filter(|l| l.points.len() == 2 && l.arrow.is_none() && l.dash.is_none())
            .count();
        assert!(!f.casings.is_empty() && f.casings.len() < f.lines.len());
        for casing in &f.casings {
            assert_eq!(casing.color, f.background);
            assert_eq!(casing.hidden, Hidden::Omitted);
            // Its line, CASING narrower each side (gaps at crossings may have cut the line
            // since; an end stays).
            let under = f.lines.iter().any(|l| {
                (l.points.first() == casing.points.first()
                    || l.points.last() == casing.points.last())
                    && (casing.width - l.width - 2.0 * CASING).abs() < 1e-6
                    && l.arrow.is_some() == casing.arrow.is_some()
            });
            assert!(under, "a casing with no line: {casing:?}");
        }
        // The box's twelve edges are among the uncased lines.
        assert!(f.lines.len() - f.casings.len() >= 12 && edges >= 12);
        assert!(frame("background = \"transparent\"").casings.is_empty());

        let scene = crate::scene::preset("poinsot").unwrap();
        let motion = scene.build_motion().unwrap();
        let p = super::Figure::new(&scene, &motion).frame(&motion, 6.0);
        let curves = p.lines.iter().filter(|l| l.points.len() > 20).count();
        assert!(curves >= 2, "polhode and herpolhode");
        assert!(p.casings.iter().all(|c| c.points.len() <= 20));
    }

    #[test]
    fn element_styles_change_that_element_only() {
        let plain = frame("");
        let styled = frame(
            "[figure.style.body_z]\nlabel = \"e₃\"\ncolor = \"#ff0000\"\nwidth = 7.0\n\
             [figure.style.line_of_nodes]\nlabel = \"\"",
        );
        let texts = |f: &super::Frame| f.labels.iter().map(|l| l.text.clone()).collect::<Vec<_>>();
        assert!(texts(&plain).contains(&"z′".to_string()) && texts(&plain).contains(&"N".into()));
        assert!(texts(&styled).contains(&"e₃".to_string()));
        assert!(!texts(&styled).contains(&"z′".to_string()));
        assert!(
            !texts(&styled).contains(&"N".to_string()),
            "label = \"\" hides it"
        );
        let red: Vec<_> = styled
            .lines
            .iter()
            .filter(|l| l.color.0 == [1.0, 0.0, 0.0, 1.0])
            .collect();
        assert_eq!(red.len(), 1, "one red line, z′");
        assert_eq!(red[0].width, 7.0);
        let e3 = styled.labels.iter().find(|l| l.text == "e₃").unwrap();
        assert_eq!(
            e3.color.0,
            [1.0, 0.0, 0.0, 1.0],
            "the label takes the element's colour"
        );
        // Nothing else changed: the same lines, the same colours elsewhere.
        assert_eq!(plain.lines.len(), styled.lines.len());
    }

    #[test]
    fn annotations_are_drawn_in_their_frames_and_the_trail_follows_what_it_is_told() {
        let racket = include_str!("../../scenes/tennis-racket.toml");
        let scene = Scene::parse(
            &format!(
                "{racket}\n[figure]\ntrail_of = \"y′\"\n\
                 [[figure.vector]]\ndirection = [0.0, 0.0, 2.0]\nframe = \"body\"\nlabel = \"r\"\n\
                 [[figure.vector]]\ndirection = [1.0, 0.0, 0.0]\nlabel = \"e\"\nlength = 0.5\n\
                 [[figure.point]]\nposition = [1.0, 0.6, 0.15]\nframe = \"body\"\nlabel = \"P\"\n\
                 [[figure.text]]\ntext = \"note\"\nposition = [10.0, 12.0]\n"
            ),
            "t",
            "t",
        )
        .unwrap();
        let motion = scene.build_motion().unwrap();
        let figure = super::Figure::new(&scene, &motion);
        let t = 5.0;
        let frame = figure.frame(&motion, t);
        let a = motion.orientation(t);
        let label = |text: &str| frame.labels.iter().find(|l| l.text == text).unwrap();
        // A body vector along z′ (its length given by `length`, not its direction's norm).
        let r = label("r").anchor.as_dvec3();
        let z_body = a.row(2) * figure.body_axis;
        assert!((r - z_body).length() < 1e-5, "{r} vs {z_body}");
        // A space vector stays put, at half the body axes' length.
        let e = label("e").anchor.as_dvec3();
        assert!((e - glam::DVec3::X * 0.5 * figure.body_axis).length() < 1e-5);
        // The point turns with the body.
        let p = label("P").anchor.as_dvec3();
        assert!((p - a.transpose() * glam::DVec3::new(1.0, 0.6, 0.15)).length() < 1e-5);
        assert_eq!(frame.captions.len(), 1);
        assert_eq!(frame.captions[0].text, "note");
        // The trail ends at y′'s tip now.
        let trail = frame.lines.iter().max_by_key(|l| l.points.len()).unwrap();
        let end = trail.points.last().unwrap().as_dvec3();
        assert!((end - a.row(1) * figure.body_axis).length() < 1e-5, "{end}");
    }

    /// Two views of two bodies in one image: each body in its own half, turned its own way,
    /// and each view's caption over it.
    #[test]
    fn views_stand_side_by_side_each_with_its_own_motion() {
        let scene = crate::scene::preset("finite-rotations-do-not-commute").unwrap();
        let motion = scene.build_motion().unwrap();
        let figure = super::Figure::new(&scene, &motion);
        let frame = figure.frame(&motion, scene.duration);
        assert_eq!(frame.meshes.len(), 2);
        let view_proj = frame.view_projection(1280.0 / 720.0);
        let centre_x = |m: &super::Mesh| {
            let points: Vec<glam::Vec3> = m.triangles.iter().flatten().copied().collect();
            let c = points.iter().copied().sum::<glam::Vec3>() / points.len() as f32;
            let p = view_proj * c.extend(1.0);
            p.x / p.w
        };
        assert!(centre_x(&frame.meshes[0]) < -0.2 && centre_x(&frame.meshes[1]) > 0.2);
        // The same box, turned differently: its face normals differ.
        let normals = |m: &super::Mesh| m.normals.iter().map(|n| n.to_array()).collect::<Vec<_>>();
        let (a, b) = (normals(&frame.meshes[0]), normals(&frame.meshes[1]));
        assert!(
            a.iter()
                .zip(&b)
                .any(|(p, q)| (glam::Vec3::from(*p) - glam::Vec3::from(*q)).length() > 0.5)
        );
        let captions: Vec<&str> = frame.captions.iter().map(|c| c.text.as_str()).collect();
        assert!(
            captions.contains(&"90° about x, then 90° about y"),
            "{captions:?}"
        );
        assert!(
            captions.contains(&"90° about y, then 90° about x"),
            "{captions:?}"
        );
        // At t = 0 the two bodies are the same.
        let start = figure.frame(&motion, 0.0);
        assert_eq!(normals(&start.meshes[0]), normals(&start.meshes[1]));
    }

    /// A view with its own viewpoint is drawn as a figure seen from there: one view at azimuth
    /// 80°, elevation 35° projects the box's corners where a plain figure from there does.
    #[test]
    fn a_view_with_its_own_viewpoint_looks_as_seen_from_it() {
        let body = "[body]\nhalf_extents = [1.0, 0.6, 0.3]\nmass = 1.0\n[motion]\ntype = \"rotations\"\n\
                    steps = [[\"x\", 60.0], [\"y\", 30.0]]\nduration = 2.0\n";
        let plain = format!("{body}[figure]\nazimuth_deg = 80.0\nelevation_deg = 35.0\n");
        let viewed = format!(
            "{body}[figure]\nazimuth_deg = -20.0\n[[figure.views]]\nazimuth_deg = 80.0\nelevation_deg = 35.0\n"
        );
        let corners = |src: &str| {
            let scene = Scene::parse(src, "t", "t").unwrap();
            let motion = scene.build_motion().unwrap();
            let frame = super::Figure::new(&scene, &motion).frame(&motion, 1.3);
            let view_proj = frame.view_projection(1280.0 / 720.0);
            let points: Vec<glam::Vec2> = frame.meshes[0]
                .triangles
                .iter()
                .flatten()
                .map(|p| {
                    let c = view_proj * p.extend(1.0);
                    glam::Vec2::new(c.x, c.y) / c.w
                })
                .collect();
            let centre = points.iter().copied().sum::<glam::Vec2>() / points.len() as f32;
            points.into_iter().map(|p| p - centre).collect::<Vec<_>>()
        };
        let (a, b) = (corners(&plain), corners(&viewed));
        assert_eq!(a.len(), b.len());
        for (p, q) in a.iter().zip(&b) {
            assert!((*p - *q).length() < 1e-4, "{p} vs {q}");
        }
        // And not as seen from the figure's own azimuth.
        let other = corners(&format!("{body}[figure]\nazimuth_deg = -20.0\n"));
        assert!(a.iter().zip(&other).any(|(p, q)| (*p - *q).length() > 0.05));
    }

    #[test]
    fn themes_recolour_the_figure() {
        let light = frame("");
        let dark = frame("[figure.style]\ntheme = \"dark\"");
        let print = frame("[figure.style]\ntheme = \"print\"");
        assert_eq!(light.background.0, [1.0, 1.0, 1.0, 1.0]);
        assert!(dark.background.0[..3].iter().all(|c| *c < 0.15));
        // Print is greys only.
        for l in &print.lines {
            let [r, g, b, _] = l.color.0;
            assert!(
                (r - g).abs() < 1e-6 && (g - b).abs() < 1e-6,
                "{:?}",
                l.color
            );
        }
        // On the dark slate, every line is lighter than the background.
        let luma = |c: [f32; 4]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        for l in &dark.lines {
            assert!(
                luma(l.color.0) > luma(dark.background.0) + 0.2,
                "{:?}",
                l.color
            );
        }
        assert_eq!(dark.label_halo, Some(dark.background));
    }
}
