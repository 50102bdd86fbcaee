//! rotviz's front door: a scene and a request, drawn frame by frame by a backend (wgpu's
//! raster, or the vector one for SVG and PDF) into a sink (a folder of PNG frames, a file,
//! standard output, memory).
//!
//! ```no_run
//! use rotviz_pipeline::{Format, Pipeline, RenderRequest, Sink, preset};
//!
//! let pipeline = Pipeline::new(preset("heavy-top")?);
//! let request = RenderRequest { frames: Some(60), size: Some([640, 360]), ..Default::default() };
//! let plan = pipeline.plan(&request, Some(Format::Mp4))?;
//! pipeline.render(&plan, &Sink::File("top.mp4".into()), None)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Everything goes one way: the [`RenderRequest`] (each front maps its flags, query or
//! keywords onto it, reading text with [`RenderRequest::set`]) is checked against the scene,
//! once and here, into a sealed [`Plan`] or a [`RequestError`] that names the [`Knob`], the
//! value and the rule, which each front words with its own spelling of the knob;
//! [`Pipeline::render`] builds each instant's `Frame` (rotviz-core), draws it with
//! the backend its format needs (rotviz-raster for PNG and animations, rotviz-vector for SVG
//! and PDF) and hands it to the sink (rotviz-output's writers). The command line, `rotviz
//! serve`, `rotviz assemble` and the Python package all come through here.

#![deny(missing_docs)]

mod animation;
mod draw;
mod drawer;
mod error;
mod knob;
mod latex;
mod latex_rules;
mod picture;
mod plan;
mod request;
mod sequence;
pub mod shard;
mod sink;

use std::sync::OnceLock;

use rotviz_core::dynamics::Motion;
use rotviz_core::figure::Figure;

pub use draw::Deadline;
pub use drawer::Backend;
pub use error::JobError;
pub use knob::{Knob, Refusal, RequestError};
pub use plan::{AnimationOptions, Caps, LatexOptions, Plan, Product, VectorOptions};
pub use request::{
    PlotRequest, RenderRequest, SHEET_GUTTER, check_hold, default_hold, parse_format, plot_format,
};
pub use rotviz_core::scene::{Preset, Scene, SceneError, preset, presets};
pub use rotviz_output::{FileManifest, Format, Shard};
pub use rotviz_raster::{Image, RenderError};
pub use sink::{Rendered, Sink};

/// An open graphics adapter: the device, its pipelines and targets, which draw every raster
/// output. Opening one takes tens of milliseconds; keep it for many renders.
pub struct Adapter {
    renderer: drawer::Renderer,
}

impl Adapter {
    /// Opens `backend`'s adapter, drawing with `samples` per pixel (`None`: 4 on a GPU, 1 on
    /// a software adapter).
    pub fn open(backend: Backend, samples: Option<u32>) -> Result<Adapter, RenderError> {
        drawer::Renderer::new(backend, samples).map(|renderer| Adapter { renderer })
    }

    /// The adapter `ROTVIZ_BACKEND` names (auto: Vulkan, then GL).
    pub fn from_env(samples: Option<u32>) -> Result<Adapter, RenderError> {
        Adapter::open(Backend::from_env()?, samples)
    }

    /// Another drawer on the same device, for another thread: pipelines shared, its own
    /// targets and text.
    pub fn sibling(&self) -> Adapter {
        Adapter {
            renderer: self.renderer.sibling(),
        }
    }

    /// A drawer on the same device with another sample count.
    pub fn with_samples(&self, samples: u32) -> Adapter {
        Adapter {
            renderer: self.renderer.with_samples(samples),
        }
    }

    /// The adapter's name, driver and API, as manifests record it.
    pub fn description(&self) -> String {
        self.renderer.adapter_description()
    }

    /// The graphics API: "vulkan" or "gl".
    pub fn backend_name(&self) -> String {
        self.renderer.backend_name()
    }

    /// Samples per pixel.
    pub fn samples(&self) -> u32 {
        self.renderer.samples()
    }
}

/// What reads badly from a scene's view, and a better one.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewWarning {
    /// The view's azimuth and elevation, degrees.
    pub view: (f64, f64),
    /// Where the scene's `figure.eye` places the eye, if it does.
    pub eye: Option<[f64; 3]>,
    /// What reads badly, in words ("the θ arc is seen edge-on").
    pub problems: Vec<String>,
    /// A view (azimuth, elevation) from which it reads well, where one was found.
    pub suggestion: Option<(f64, f64)>,
}

impl ViewWarning {
    /// One sentence, naming `automatic` as the front spells the choice of a view for
    /// readability (the scene's `figure.view = "auto"`, a flag).
    pub fn worded(&self, automatic: &str) -> String {
        let (az, el) = self.view;
        // The view chosen for readability cannot move an eye the scene placed.
        let advice = match (self.suggestion, self.eye) {
            (Some((saz, sel)), None) => {
                format!("; try azimuth_deg = {saz:.0}, elevation_deg = {sel:.0} (or {automatic})")
            }
            (Some((saz, sel)), Some(_)) => format!(
                "; try azimuth_deg = {saz:.0}, elevation_deg = {sel:.0} in place of `figure.eye`"
            ),
            (None, _) => String::new(),
        };
        let from = match self.eye {
            Some([x, y, z]) => {
                format!("from the eye at [{x}, {y}, {z}] (azimuth {az:.0}°, elevation {el:.0}°)")
            }
            None => format!("from azimuth {az:.0}°, elevation {el:.0}°"),
        };
        format!("{from}, {}{advice}", self.problems.join(", and "))
    }
}

/// A scene ready to render: the scene, and its motion, built on first use (the heavy top's
/// integration included) and kept.
pub struct Pipeline {
    scene: Scene,
    motion: OnceLock<Result<Motion, SceneError>>,
}

impl Pipeline {
    /// A pipeline for `scene` (from [`Scene::from_path`], [`Scene::parse`] or [`preset`]).
    pub fn new(scene: Scene) -> Pipeline {
        Pipeline {
            scene,
            motion: OnceLock::new(),
        }
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The scene's motion, built the first time it is asked for.
    pub fn motion(&self) -> Result<&Motion, SceneError> {
        self.motion
            .get_or_init(|| self.scene.build_motion())
            .as_ref()
            .map_err(Clone::clone)
    }

    /// Checks `request` against the scene for output in `format` (`None`: a folder of PNG
    /// frames) and says what to draw: the one place every knob is checked.
    pub fn plan(
        &self,
        request: &RenderRequest,
        format: Option<Format>,
    ) -> Result<Plan, RequestError> {
        request.plan(&self.scene, format, &Caps::default())
    }

    /// [`plan`](Self::plan) within a caller's `caps` (a service's largest image and run).
    pub fn plan_within(
        &self,
        request: &RenderRequest,
        format: Option<Format>,
        caps: &Caps,
    ) -> Result<Plan, RequestError> {
        request.plan(&self.scene, format, caps)
    }

    /// Checks a plot's request against the scene for output in `format` (PNG, SVG, PDF).
    pub fn plan_plot(&self, request: &PlotRequest, format: Format) -> Result<Plan, RequestError> {
        request.plan(&self.scene, format)
    }

    /// Checks that the camera shows something at the plan's size, before an adapter is
    /// opened.
    pub fn check_view(&self, plan: &Plan) -> Result<(), JobError> {
        if matches!(plan.product, Product::Plot { .. }) {
            return Ok(());
        }
        draw::sized_figure(&self.scene, self.motion()?, plan.size).map(|_| ())
    }

    /// What reads badly from the scene's view over what the plan shows (labels piling up, an
    /// arc edge-on), with a better view; `None` when the view reads well (or was chosen
    /// automatically, which is the most readable found).
    pub fn view_warning(&self, plan: &Plan) -> Result<Option<ViewWarning>, JobError> {
        if self.scene.figure.auto_view || matches!(plan.product, Product::Plot { .. }) {
            return Ok(None);
        }
        let motion = self.motion()?;
        let figure = Figure::sized(&self.scene, motion, plan.size);
        let span = match plan.product {
            Product::Still(t) => (t, t),
            _ => (0.0, self.scene.duration),
        };
        let report = figure.view_report(motion, span);
        if report.problems.is_empty() {
            return Ok(None);
        }
        Ok(Some(ViewWarning {
            view: figure.view_angles(),
            eye: figure.eye(),
            problems: report.problems,
            suggestion: report.suggestion,
        }))
    }

    /// Renders `plan` into `sink`. Raster output is drawn by `adapter`, or by one opened for
    /// the purpose (`ROTVIZ_BACKEND`, the plan's samples) when it is `None`.
    pub fn render(
        &self,
        plan: &Plan,
        sink: &Sink,
        adapter: Option<&mut Adapter>,
    ) -> Result<Rendered, JobError> {
        self.render_with(plan, sink, adapter, &mut |_, _| {}, None)
    }

    /// [`render`](Self::render), calling `progress(done, total)` as frames finish and stopping
    /// between frames once `deadline` passes ([`JobError::TimedOut`]).
    pub fn render_with(
        &self,
        plan: &Plan,
        sink: &Sink,
        adapter: Option<&mut Adapter>,
        progress: &mut dyn FnMut(u64, u64),
        deadline: Option<Deadline>,
    ) -> Result<Rendered, JobError> {
        let motion = self.motion()?;
        let mut opened = None;
        let adapter = match adapter {
            Some(adapter) => Some(adapter),
            None if plan.needs_adapter() => Some(opened.insert(Adapter::from_env(plan.samples)?)),
            None => None,
        };
        let renderer = adapter.map(|a| &mut a.renderer);
        sink::run(
            &self.scene,
            motion,
            renderer,
            plan,
            sink,
            deadline,
            progress,
        )
    }

    /// A still's pixels (RGBA8, the whole image at the plan's size), exactly as its PNG
    /// holds them before any crop.
    pub fn image(&self, plan: &Plan, adapter: &mut Adapter) -> Result<Image, JobError> {
        let Product::Still(t) = plan.product else {
            return Err(JobError::Sink("pixels in memory are of one still".into()));
        };
        picture::render_image(
            &self.scene,
            self.motion()?,
            &mut adapter.renderer,
            t,
            plan.size,
        )
    }

    /// Frames `ks` of a planned run of frames as RGBA8 pixels, handed to `each` in order,
    /// drawn as a PNG sequence or an animation draws them (labels keep their places from frame
    /// to frame, so frame k is the same whichever frames are drawn with it). Stops at
    /// `deadline`.
    pub fn frame_images(
        &self,
        plan: &Plan,
        ks: std::ops::Range<u64>,
        adapter: &mut Adapter,
        deadline: Option<Deadline>,
        each: &mut dyn FnMut(u64, Image) -> Result<(), JobError>,
    ) -> Result<(), JobError> {
        let Product::Frames { animation } = &plan.product else {
            return Err(JobError::Sink(
                "frames in memory are of a run of frames, not a still, a sheet or a plot".into(),
            ));
        };
        let motion = self.motion()?;
        let figure = draw::sized_figure(&self.scene, motion, plan.size)?;
        let times = animation.times;
        let mut sequence = rotviz_core::figure::FrameSequence::new(&figure, motion, times);
        let ks = ks.start.min(times.count)..ks.end.min(times.count);
        draw::draw_frames(
            &mut adapter.renderer,
            &mut |k, _| sequence.frame(k),
            &times,
            plan.size,
            ks,
            deadline,
            &mut |k, _, drawn| each(k, drawn.into_image()),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::ViewWarning;

    /// The warning names the view drawn, and suggests only what can change it: an eye the
    /// scene placed is not moved by the view chosen for readability.
    #[test]
    fn a_view_warning_names_the_view_drawn_and_what_would_change_it() {
        let mut warning = ViewWarning {
            view: (28.0, 20.0),
            eye: None,
            problems: vec!["the θ arc is seen edge-on".into()],
            suggestion: Some((40.0, 25.0)),
        };
        assert_eq!(
            warning.worded("--auto-view"),
            "from azimuth 28°, elevation 20°, the θ arc is seen edge-on; try azimuth_deg = 40, elevation_deg = 25 (or --auto-view)"
        );
        warning.view = (0.0, 90.0);
        warning.eye = Some([0.0, 0.0, 10.0]);
        assert_eq!(
            warning.worded("--auto-view"),
            "from the eye at [0, 0, 10] (azimuth 0°, elevation 90°), the θ arc is seen edge-on; try azimuth_deg = 40, elevation_deg = 25 in place of `figure.eye`"
        );
    }
}
