//! `rotviz._rotviz`: the rotviz library in-process, for the Python package `rotviz` (whose
//! `__init__.py` turns these bytes and strings into numpy arrays, dicts and exceptions).
//! Rendering releases the GIL; one renderer (adapter) per sample count serves the process.

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyBytes;

use rotviz_core::convert::{RotationInput, summarize};
use rotviz_core::rotation::{Convention, EulerAngles};
use rotviz_core::scene::FrameTimes;
use rotviz_pipeline::{
    Adapter, Deadline, Format, JobError, Pipeline, Plan, RenderRequest, Scene, Sink, Spelling,
};

pyo3::create_exception!(
    _rotviz,
    SceneError,
    PyValueError,
    "A scene that cannot be used; args are (message, line, column, origin)."
);

fn scene_error(e: rotviz_pipeline::SceneError) -> PyErr {
    let (line, column) = e.position.unzip();
    SceneError::new_err((e.to_string(), line, column, e.origin))
}

fn runtime(e: impl std::fmt::Display) -> PyErr {
    PyRuntimeError::new_err(e.to_string())
}

/// Adapters by sample count, opened on first use and kept for the process.
static ADAPTERS: Mutex<Vec<(Option<u32>, Adapter)>> = Mutex::new(Vec::new());

/// Set between frames when Ctrl-C arrived during a render (which then stops). Python delivers
/// the interrupt to the main thread only, so one flag serves the process.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Why a render run from Python did not finish: the pipeline said so, or no adapter opened.
enum Failed {
    Job(JobError),
    Adapter(String),
}

impl From<String> for Failed {
    fn from(message: String) -> Self {
        Self::Adapter(message)
    }
}

impl From<JobError> for Failed {
    fn from(e: JobError) -> Self {
        Self::Job(e)
    }
}

/// A render that Ctrl-C (and a failing progress callback) can stop between frames: the
/// deadline it gives the pipeline, what it does between frames, and the outcome as Python
/// sees it.
struct Interruptible {
    /// The first exception met between frames (KeyboardInterrupt, or the callback's).
    raised: Option<PyErr>,
}

impl Interruptible {
    fn start() -> (Self, Deadline) {
        INTERRUPTED.store(false, Ordering::Relaxed);
        let deadline = Deadline::after(f64::INFINITY).or_when(&INTERRUPTED);
        (Self { raised: None }, deadline)
    }

    /// Takes the GIL for a moment: calls `progress(done, total)` if given, then looks for
    /// Ctrl-C; either's exception stops the render at the next frame.
    fn between_frames(&mut self, progress: Option<&Py<PyAny>>, done: u64, total: u64) {
        Python::attach(|py| {
            let called = match progress {
                Some(callback) => callback.call1(py, (done, total)).map(|_| ()),
                None => Ok(()),
            };
            if let Err(e) = called.and_then(|()| py.check_signals()) {
                self.raised.get_or_insert(e);
                INTERRUPTED.store(true, Ordering::Relaxed);
            }
        });
    }

    /// The render's outcome: an interrupt is raised even when it came with the last frame
    /// (the render then finished, but the exception must not be swallowed with the result).
    fn finish<T>(self, outcome: Result<T, Failed>) -> PyResult<T> {
        if INTERRUPTED.load(Ordering::Relaxed)
            && matches!(outcome, Ok(_) | Err(Failed::Job(JobError::Stopped { .. })))
        {
            return Err(self
                .raised
                .unwrap_or_else(|| PyKeyboardInterrupt::new_err("the render was interrupted")));
        }
        outcome.map_err(|e| match e {
            Failed::Job(e) => runtime(e),
            Failed::Adapter(message) => runtime(message),
        })
    }
}

fn with_adapter<T, E: From<String>>(
    samples: Option<u32>,
    f: impl FnOnce(&mut Adapter) -> Result<T, E>,
) -> Result<T, E> {
    let mut all = ADAPTERS.lock().unwrap_or_else(|p| p.into_inner());
    let index = match all.iter().position(|(s, _)| *s == samples) {
        Some(i) => i,
        None => {
            let adapter = Adapter::from_env(samples).map_err(|e| E::from(e.to_string()))?;
            all.push((samples, adapter));
            all.len() - 1
        }
    };
    f(&mut all[index].1)
}

/// The JSON of `rotviz convert --json` for one rotation: `kind` is "euler", "matrix" or
/// "quaternion".
#[pyfunction]
#[pyo3(signature = (kind, values, convention = "zxz-passive", degrees = false))]
fn convert_json(kind: &str, values: Vec<f64>, convention: &str, degrees: bool) -> PyResult<String> {
    let convention: Convention = convention
        .parse()
        .map_err(|e: rotviz_core::rotation::RotationError| PyValueError::new_err(e.to_string()))?;
    let want = |n: usize| {
        if values.len() == n {
            Ok(())
        } else {
            Err(PyValueError::new_err(format!(
                "{kind} needs {n} numbers, got {}",
                values.len()
            )))
        }
    };
    if degrees && kind != "euler" {
        return Err(PyValueError::new_err("degrees applies to euler only"));
    }
    let input = match kind {
        "euler" => {
            want(3)?;
            let unit = |x: f64| if degrees { x.to_radians() } else { x };
            RotationInput::Euler(EulerAngles::new(
                unit(values[0]),
                unit(values[1]),
                unit(values[2]),
            ))
        }
        "matrix" => {
            want(9)?;
            let v = &values;
            RotationInput::Matrix([[v[0], v[1], v[2]], [v[3], v[4], v[5]], [v[6], v[7], v[8]]])
        }
        "quaternion" => {
            want(4)?;
            RotationInput::EulerParameters([values[0], values[1], values[2], values[3]])
        }
        other => {
            return Err(PyValueError::new_err(format!(
                "unknown input {other:?}: euler, matrix or quaternion"
            )));
        }
    };
    summarize(input, convention)
        .map(|s| s.to_json())
        .map_err(|e| PyValueError::new_err(e.to_string()))
}

/// A validated scene, through the front door: its motion built on first use.
#[pyclass(name = "SceneCore", frozen)]
struct SceneCore {
    pipeline: Pipeline,
}

impl SceneCore {
    fn new(scene: Scene) -> Self {
        Self {
            pipeline: Pipeline::new(scene),
        }
    }

    fn scene(&self) -> &Scene {
        self.pipeline.scene()
    }

    /// Builds the motion (once): its failure is a `SceneError` without a position.
    /// The heavy top's integration can take a second: it runs with the GIL released.
    fn check_motion(&self, py: Python<'_>) -> PyResult<()> {
        py.detach(|| {
            self.pipeline
                .motion()
                .map(|_| ())
                .map_err(|e| e.to_string())
        })
        .map_err(|message| {
            SceneError::new_err((
                message,
                None::<usize>,
                None::<usize>,
                self.scene().origin.clone(),
            ))
        })
    }

    /// `request` planned for `format`, its knobs named as Python's keywords.
    fn plan(&self, request: RenderRequest, format: Format) -> PyResult<Plan> {
        let request = RenderRequest {
            spelling: Spelling::Query,
            ..request
        };
        self.pipeline
            .plan(&request, Some(format))
            .map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// The plan's file in memory, drawn with the GIL released. Between frames the GIL is
    /// taken for a moment to look for Ctrl-C (Jupyter's interrupt), which stops the render at
    /// the next frame and raises `KeyboardInterrupt`, and to call `progress(done, total)` if
    /// given (an exception from it stops the render too, and is raised).
    fn bytes<'py>(
        &self,
        py: Python<'py>,
        plan: &Plan,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<Bound<'py, PyBytes>> {
        self.check_motion(py)?;
        let pipeline = &self.pipeline;
        let (mut interruptible, deadline) = Interruptible::start();
        let outcome = py.detach(|| {
            let mut render = |adapter: Option<&mut Adapter>| -> Result<Vec<u8>, Failed> {
                let mut between_frames =
                    |done, total| interruptible.between_frames(progress.as_ref(), done, total);
                Ok(pipeline
                    .render_with(
                        plan,
                        &Sink::Memory,
                        adapter,
                        &mut between_frames,
                        Some(deadline),
                    )?
                    .bytes)
            };
            if Pipeline::needs_adapter(plan) {
                with_adapter(plan.samples, |a| render(Some(a)))
            } else {
                render(None)
            }
        });
        let bytes = interruptible.finish(outcome)?;
        Ok(PyBytes::new(py, &bytes))
    }

    fn check_time(&self, t: f64) -> PyResult<()> {
        if !(t.is_finite() && (0.0..=self.scene().duration).contains(&t)) {
            return Err(PyValueError::new_err(format!(
                "t = {t}: the time must be within the scene's duration, 0 to {} s",
                self.scene().duration
            )));
        }
        Ok(())
    }

    /// The size asked for: the scene's, or one side given and the other kept in the scene's
    /// aspect (`width=640` of a 1280×720 scene is 640×360).
    fn size(&self, width: Option<u32>, height: Option<u32>) -> PyResult<[u32; 2]> {
        let [w, h] = self.scene().output.size;
        let scaled = |side: u32, of: u32, by: u32| {
            ((side as f64 * of as f64 / by as f64).round() as u32).max(1)
        };
        let size = match (width, height) {
            (Some(x), Some(y)) => [x, y],
            (Some(x), None) => [x, scaled(x, h, w)],
            (None, Some(y)) => [scaled(y, w, h), y],
            (None, None) => [w, h],
        };
        let max = rotviz_core::scene::MAX_IMAGE_SIDE;
        if size.iter().any(|&s| s == 0 || s > max) {
            return Err(PyValueError::new_err(format!(
                "width and height must be 1 to {max}, got {}×{}",
                size[0], size[1]
            )));
        }
        Ok(size)
    }
}

#[pymethods]
impl SceneCore {
    /// Scene text; `origin` names it in errors, and the scene is called "scene" unless its
    /// `name` key says otherwise.
    #[staticmethod]
    #[pyo3(signature = (text, origin = "<string>", default_name = "scene"))]
    fn from_toml(text: &str, origin: &str, default_name: &str) -> PyResult<Self> {
        Scene::parse(text, origin, default_name)
            .map(Self::new)
            .map_err(scene_error)
    }

    #[staticmethod]
    fn from_file(path: std::path::PathBuf) -> PyResult<Self> {
        Scene::from_path(&path).map(Self::new).map_err(scene_error)
    }

    #[staticmethod]
    fn preset(name: &str) -> PyResult<Self> {
        rotviz_core::scene::preset(name)
            .map(Self::new)
            .map_err(scene_error)
    }

    #[staticmethod]
    fn presets() -> Vec<(String, String)> {
        rotviz_core::scene::presets()
            .iter()
            .map(|p| (p.name.to_string(), p.summary.to_string()))
            .collect()
    }

    #[getter]
    fn name(&self) -> &str {
        &self.scene().name
    }

    /// The interactive page for this scene, opening at `start`, as `rotviz render --out
    /// figure.html` writes it (a scene that does not stand alone as text is an error).
    fn page(&self, start: f64) -> PyResult<String> {
        let scene = self.scene();
        rotviz_web::Viewer::new(&scene.source).map_err(|e| {
            PyValueError::new_err(format!(
                "the page carries the scene's text alone, and it does not stand alone: {e}"
            ))
        })?;
        Ok(rotviz_web::page(&scene.source, &scene.name, start))
    }

    /// The body's mass properties as `rotviz inertia --json` prints them.
    fn inertia_json(&self) -> String {
        rotviz_core::simulate::inertia_json(self.scene()).to_string()
    }

    #[getter]
    fn duration(&self) -> f64 {
        self.scene().duration
    }

    #[getter]
    fn fps(&self) -> f64 {
        self.scene().output.fps
    }

    #[getter]
    fn size_default(&self) -> (u32, u32) {
        (self.scene().output.size[0], self.scene().output.size[1])
    }

    #[getter]
    fn frame_count(&self) -> u64 {
        self.scene().frame_count
    }

    #[getter]
    fn source(&self) -> &str {
        &self.scene().source
    }

    /// The image size for `width` and `height` (either or both None: the scene's, in its
    /// aspect).
    #[pyo3(signature = (width = None, height = None))]
    fn size_for(&self, width: Option<u32>, height: Option<u32>) -> PyResult<(u32, u32)> {
        self.size(width, height).map(|[w, h]| (w, h))
    }

    /// Where the scene came from: a path, `preset:NAME`, or the origin given with its text.
    #[getter]
    fn origin(&self) -> &str {
        &self.scene().origin
    }

    /// The `rotviz simulate` CSV: at the scene's frame times, at `times` (seconds, in order),
    /// or at `fps` over the duration.
    #[pyo3(signature = (times = None, fps = None))]
    fn simulate_csv(
        &self,
        py: Python<'_>,
        times: Option<Vec<f64>>,
        fps: Option<f64>,
    ) -> PyResult<String> {
        use rotviz_core::simulate::{FrameStates, check_times, write_csv_rows};
        self.check_motion(py)?;
        let scene = self.scene();
        let times = match (times, fps) {
            (Some(_), Some(_)) => return Err(PyValueError::new_err("give times or fps, not both")),
            (Some(times), None) => Some(times),
            (None, Some(fps)) => {
                let grid = FrameTimes::for_run(scene, None, Some(fps))
                    .map_err(|m| PyValueError::new_err(m.replace("--fps", "fps")))?;
                Some((0..grid.count).map(|k| grid.time(k)).collect())
            }
            (None, None) => {
                scene.check_frames().map_err(|m| {
                    SceneError::new_err((m, None::<usize>, None::<usize>, scene.origin.clone()))
                })?;
                None
            }
        };
        if let Some(times) = &times {
            check_times(scene, times).map_err(PyValueError::new_err)?;
        }
        let motion = self.pipeline.motion().expect("checked");
        py.detach(|| {
            let states = match times {
                Some(times) => FrameStates::at_times(scene, motion, times),
                None => FrameStates::new(scene, motion),
            };
            let mut out = Vec::new();
            write_csv_rows(states, &mut out)
                .map_err(|e| e.to_string())
                .and_then(|()| String::from_utf8(out).map_err(|e| e.to_string()))
        })
        .map_err(runtime)
    }

    /// Frame k of n spanning the duration (n = None: the scene's own frame times): its time.
    #[pyo3(signature = (k, n = None))]
    fn frame_time(&self, k: u64, n: Option<u64>) -> PyResult<f64> {
        let times = FrameTimes::for_run(self.scene(), n, None).map_err(PyValueError::new_err)?;
        if k >= times.count {
            return Err(PyValueError::new_err(format!(
                "frame {k} of {}",
                times.count
            )));
        }
        Ok(times.time(k))
    }

    /// RGBA8 pixels of the instant t: (bytes, width, height).
    #[pyo3(signature = (t, width = None, height = None))]
    fn render<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        width: Option<u32>,
        height: Option<u32>,
    ) -> PyResult<(Bound<'py, PyBytes>, u32, u32)> {
        self.check_time(t)?;
        let size = self.size(width, height)?;
        self.check_motion(py)?;
        let pipeline = &self.pipeline;
        let image = py
            .detach(|| {
                with_adapter(self.scene().figure.msaa_request(), |a| {
                    pipeline.image(t, size, a).map_err(|e| e.to_string())
                })
            })
            .map_err(runtime)?;
        Ok((PyBytes::new(py, &image.pixels), image.width, image.height))
    }

    /// Frames `start` … `start + count − 1` of a run of `n` frames spanning the duration (the
    /// scene's own frame times when `n` is None) as RGBA8 pixels, drawn as `rotviz render`
    /// draws the sequence: `([bytes, …], width, height)`. Ctrl-C stops it between frames.
    #[pyo3(signature = (start, count, n = None, width = None, height = None))]
    fn frames_chunk<'py>(
        &self,
        py: Python<'py>,
        start: u64,
        count: u64,
        n: Option<u64>,
        width: Option<u32>,
        height: Option<u32>,
    ) -> PyResult<(Vec<Bound<'py, PyBytes>>, u32, u32)> {
        let times = FrameTimes::for_run(self.scene(), n, None)
            .map_err(|m| PyValueError::new_err(m.replace("--frames", "n")))?;
        let end = start.saturating_add(count).min(times.count);
        let size = self.size(width, height)?;
        self.check_motion(py)?;
        let pipeline = &self.pipeline;
        let (mut interruptible, deadline) = Interruptible::start();
        let outcome = py.detach(|| {
            with_adapter(self.scene().figure.msaa_request(), |adapter| {
                let mut images = Vec::new();
                pipeline.frame_images(
                    times,
                    start..end,
                    size,
                    adapter,
                    Some(deadline),
                    &mut |k, image| {
                        images.push(image.pixels);
                        interruptible.between_frames(None, k + 1 - start, end - start);
                        Ok(())
                    },
                )?;
                Ok::<_, Failed>(images)
            })
        });
        let images = interruptible.finish(outcome)?;
        Ok((
            images.iter().map(|p| PyBytes::new(py, p)).collect(),
            size[0],
            size[1],
        ))
    }

    /// The still at t as PNG bytes, exactly as `rotviz render --still` writes it (with
    /// `--crop M` and `--width LENGTH` where `crop` and `print_width` are given).
    #[pyo3(signature = (t, width = None, height = None, crop = None, print_width = None))]
    fn still_png<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        width: Option<u32>,
        height: Option<u32>,
        crop: Option<f32>,
        print_width: Option<&str>,
    ) -> PyResult<Bound<'py, PyBytes>> {
        self.check_time(t)?;
        let size = self.size(width, height)?;
        let still = RenderRequest {
            still: Some(t),
            size: Some(size),
            crop,
            width: printed_width(print_width)?,
            ..Default::default()
        };
        let plan = self.plan(still, Format::Png)?;
        self.bytes(py, &plan, None)
    }

    /// The frame at t drawn by the vector backend: format "svg" or "pdf" (no adapter needed).
    #[pyo3(signature = (t, format = "svg", width = None, height = None, text_as_paths = false, crop = None, print_width = None))]
    #[allow(clippy::too_many_arguments)] // the keywords of Scene.still
    fn still_vector<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        format: &str,
        width: Option<u32>,
        height: Option<u32>,
        text_as_paths: bool,
        crop: Option<f32>,
        print_width: Option<&str>,
    ) -> PyResult<Bound<'py, PyBytes>> {
        let format: Format = format.parse().map_err(PyValueError::new_err)?;
        if !format.is_vector() {
            return Err(PyValueError::new_err(
                "still_vector writes svg or pdf; use still_png for png",
            ));
        }
        format.availability().map_err(PyValueError::new_err)?;
        self.check_time(t)?;
        let size = self.size(width, height)?;
        let still = RenderRequest {
            still: Some(t),
            size: Some(size),
            text_as_paths,
            crop,
            width: printed_width(print_width)?,
            ..Default::default()
        };
        let plan = self.plan(still, format)?;
        self.bytes(py, &plan, None)
    }

    /// A contact sheet, `cols`×`rows` frames evenly spanning the motion, each tile `width`×
    /// `height` (default: the scene's size), as `rotviz render --sheet CxR` writes it: format
    /// "png", "svg" or "pdf".
    #[pyo3(signature = (cols, rows, format = "png", width = None, height = None))]
    fn sheet<'py>(
        &self,
        py: Python<'py>,
        cols: u32,
        rows: u32,
        format: &str,
        width: Option<u32>,
        height: Option<u32>,
    ) -> PyResult<Bound<'py, PyBytes>> {
        let format: Format = format.parse().map_err(PyValueError::new_err)?;
        if format.is_animation() {
            return Err(PyValueError::new_err(
                "a sheet is one picture: png, svg or pdf",
            ));
        }
        format.availability().map_err(PyValueError::new_err)?;
        let grid = rotviz_pipeline::request::parse_grid(&format!("{cols}x{rows}"))
            .map_err(PyValueError::new_err)?;
        let request = RenderRequest {
            sheet: Some(grid),
            size: Some(self.size(width, height)?),
            ..Default::default()
        };
        let plan = self.plan(request, format)?;
        self.bytes(py, &plan, None)
    }

    /// Time series of the motion as `rotviz plot` draws them: `series` among "omega",
    /// "energy", "euler", "euler_parameters", "cayley_klein" (default: the scene's panels', else
    /// ω and the energy); format "png", "svg" or "pdf".
    #[pyo3(signature = (series = None, format = "png", width = None, height = None))]
    fn plot<'py>(
        &self,
        py: Python<'py>,
        series: Option<Vec<String>>,
        format: &str,
        width: Option<u32>,
        height: Option<u32>,
    ) -> PyResult<Bound<'py, PyBytes>> {
        let format: Format = format.parse().map_err(PyValueError::new_err)?;
        let size = match (width, height) {
            (None, None) => None,
            (Some(w), Some(h)) => Some([w, h]),
            _ => {
                return Err(PyValueError::new_err(
                    "give both width and height of a plot, or neither",
                ));
            }
        };
        let request = rotviz_pipeline::request::PlotRequest {
            series,
            size,
            text_as_paths: false,
        };
        let plan = self
            .pipeline
            .plan_plot(&request, format)
            .map_err(|e| PyValueError::new_err(e.to_string().replace("--series", "series")))?;
        self.bytes(py, &plan, None)
    }

    /// An animation file's bytes: format "mp4", "apng", "gif" (or "webm", "mov" with ffmpeg),
    /// planned as the command line plans `render --out FILE`.
    #[pyo3(signature = (format = "mp4", width = None, height = None, frames = None, fps = None, hold = None, loops = None, quality = None, progress = None))]
    #[allow(clippy::too_many_arguments)]
    fn animate<'py>(
        &self,
        py: Python<'py>,
        format: &str,
        width: Option<u32>,
        height: Option<u32>,
        frames: Option<u64>,
        fps: Option<f64>,
        hold: Option<f64>,
        loops: Option<u16>,
        quality: Option<u8>,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<Bound<'py, PyBytes>> {
        let format: Format = format.parse().map_err(PyValueError::new_err)?;
        if !format.is_animation() {
            return Err(PyValueError::new_err(
                "png holds one frame: use still(t, path) or render(t)",
            ));
        }
        format.availability().map_err(PyValueError::new_err)?;
        let size = self.size(width, height)?;
        let request = RenderRequest {
            frames,
            fps,
            size: Some(size),
            hold,
            loops,
            quality,
            ..Default::default()
        };
        let plan = self.plan(request, format)?;
        self.bytes(py, &plan, progress)
    }
}

#[pymodule]
fn _rotviz(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(convert_json, m)?)?;
    m.add_class::<SceneCore>()?;
    m.add("SceneError", m.py().get_type::<SceneError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

/// A printed width as `--width` reads it ("8cm", "80mm", "3in", "226pt"), in points.
fn printed_width(text: Option<&str>) -> PyResult<Option<f64>> {
    text.map(|t| rotviz_core::text::parse_length_pt(t).map_err(PyValueError::new_err))
        .transpose()
}
