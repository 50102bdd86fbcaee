//! `rotviz._rotviz`: the rotviz library in-process, for the Python package `rotviz` (whose
//! `__init__.py` turns these bytes and strings into numpy arrays, dicts and exceptions).
//! Rendering releases the GIL; one renderer (adapter) per sample count serves the process.

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicPtr, Ordering};

use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyBytes;

use rotviz_core::convert::{RotationInput, summarize};
use rotviz_core::rotation::Convention;
use rotviz_pipeline::{
    Adapter, Deadline, Format, JobError, Knob, Pipeline, Plan, PlotRequest, RenderRequest,
    RequestError, Scene, Sink, parse_format,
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

/// The adapters one process opened, by sample count.
struct Adapters {
    pid: u32,
    open: Mutex<Vec<(Option<u32>, Adapter)>>,
}

/// This process's adapters, opened on first use and kept. A child forked from a process that
/// had opened some (multiprocessing's default on Linux) must not touch them: their devices'
/// threads are not in the child and their locks may be held for ever, so it starts a store of
/// its own; the parent's is left as it is, never dropped (dropping would take those locks).
static ADAPTERS: AtomicPtr<Adapters> = AtomicPtr::new(std::ptr::null_mut());

fn adapters() -> &'static Adapters {
    let pid = std::process::id();
    let current = ADAPTERS.load(Ordering::Acquire);
    // SAFETY: a store, once published, is never freed (see ADAPTERS).
    if let Some(store) = unsafe { current.as_ref() }
        && store.pid == pid
    {
        return store;
    }
    let fresh = Box::into_raw(Box::new(Adapters {
        pid,
        open: Mutex::new(Vec::new()),
    }));
    match ADAPTERS.compare_exchange(current, fresh, Ordering::AcqRel, Ordering::Acquire) {
        // SAFETY: just published, never freed.
        Ok(_) => unsafe { &*fresh },
        Err(other) => {
            // Another thread of this process published its store first: use that one.
            // SAFETY: `fresh` was never shared; `other` is published and never freed.
            drop(unsafe { Box::from_raw(fresh) });
            unsafe { &*other }
        }
    }
}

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
    let mut all = adapters().open.lock().unwrap_or_else(|p| p.into_inner());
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
    let input = RotationInput::from_values(kind, &values, degrees)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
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
    fn plan(&self, request: &Keywords, format: Format) -> PyResult<Plan> {
        let request = request.request(self.scene())?;
        self.pipeline
            .plan(&request, Some(format))
            .map_err(|e| refused(&e))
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
        let bytes = self.render_into(py, plan, &Sink::Memory, progress)?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// The plan rendered into `sink` as [`bytes`](Self::bytes) renders it; the bytes of a
    /// render in memory (none for a file).
    fn render_into(
        &self,
        py: Python<'_>,
        plan: &Plan,
        sink: &Sink,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<Vec<u8>> {
        self.check_motion(py)?;
        let pipeline = &self.pipeline;
        let (mut interruptible, deadline) = Interruptible::start();
        let outcome = py.detach(|| {
            let mut render = |adapter: Option<&mut Adapter>| -> Result<Vec<u8>, Failed> {
                let mut between_frames =
                    |done, total| interruptible.between_frames(progress.as_ref(), done, total);
                Ok(pipeline
                    .render_with(plan, sink, adapter, &mut between_frames, Some(deadline))?
                    .bytes)
            };
            if plan.needs_adapter() {
                with_adapter(plan.samples(), |a| render(Some(a)))
            } else {
                render(None)
            }
        });
        interruptible.finish(outcome)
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

    /// What the scene was read with but reads oddly, each `origin:line:col: message`.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.scene().warnings.clone()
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
    fn size_for(&self, width: Option<i64>, height: Option<i64>) -> PyResult<(u32, u32)> {
        let still = Keywords {
            still: Some(0.0),
            width,
            height,
            ..Keywords::default()
        };
        let [w, h] = self.plan(&still, Format::Png)?.size();
        Ok((w, h))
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
                let asked = Keywords {
                    fps: Some(fps),
                    ..Keywords::default()
                };
                let grid = asked.frame_times(scene)?;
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
    fn frame_time(&self, k: u64, n: Option<i64>) -> PyResult<f64> {
        let asked = Keywords {
            frames: n,
            ..Keywords::default()
        };
        let times = asked.frame_times(self.scene())?;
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
        width: Option<i64>,
        height: Option<i64>,
    ) -> PyResult<(Bound<'py, PyBytes>, u32, u32)> {
        let still = Keywords {
            still: Some(t),
            width,
            height,
            ..Keywords::default()
        };
        let plan = self.plan(&still, Format::Png)?;
        self.check_motion(py)?;
        let pipeline = &self.pipeline;
        let image = py
            .detach(|| {
                with_adapter(plan.samples(), |a| {
                    pipeline.image(&plan, a).map_err(|e| e.to_string())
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
        n: Option<i64>,
        width: Option<i64>,
        height: Option<i64>,
    ) -> PyResult<(Vec<Bound<'py, PyBytes>>, u32, u32)> {
        let run = Keywords {
            frames: n,
            width,
            height,
            ..Keywords::default()
        };
        let plan = self
            .pipeline
            .plan(&run.request(self.scene())?, None)
            .map_err(|e| refused(&e))?;
        let total = plan.frames();
        let end = start.saturating_add(count).min(total);
        let size = plan.size();
        self.check_motion(py)?;
        let pipeline = &self.pipeline;
        let (mut interruptible, deadline) = Interruptible::start();
        let outcome = py.detach(|| {
            with_adapter(plan.samples(), |adapter| {
                let mut images = Vec::new();
                pipeline.frame_images(
                    &plan,
                    start..end,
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
    #[pyo3(signature = (t, width = None, height = None, crop = None, print_width = None, text_as_paths = false))]
    #[allow(clippy::too_many_arguments)] // the keywords of Scene.still
    fn still_png<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        width: Option<i64>,
        height: Option<i64>,
        crop: Option<f64>,
        print_width: Option<String>,
        text_as_paths: bool,
    ) -> PyResult<Bound<'py, PyBytes>> {
        let still = Keywords {
            still: Some(t),
            width,
            height,
            crop,
            print_width,
            text_as_paths,
            ..Keywords::default()
        };
        let plan = self.plan(&still, Format::Png)?;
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
        width: Option<i64>,
        height: Option<i64>,
        text_as_paths: bool,
        crop: Option<f64>,
        print_width: Option<String>,
    ) -> PyResult<Bound<'py, PyBytes>> {
        let format = parse_format(format).map_err(|e| refused(&e))?;
        if !format.is_vector() {
            return Err(PyValueError::new_err(
                "still_vector writes svg or pdf; use still_png for png",
            ));
        }
        let still = Keywords {
            still: Some(t),
            width,
            height,
            text_as_paths,
            crop,
            print_width,
            ..Keywords::default()
        };
        let plan = self.plan(&still, format)?;
        self.bytes(py, &plan, None)
    }

    /// A contact sheet, `cols`×`rows` frames evenly spanning the motion, each tile `width`×
    /// `height` (default: the scene's size), as `rotviz render --sheet CxR` writes it: format
    /// "png", "svg" or "pdf".
    #[pyo3(signature = (cols, rows, format = "png", width = None, height = None))]
    fn sheet<'py>(
        &self,
        py: Python<'py>,
        cols: i64,
        rows: i64,
        format: &str,
        width: Option<i64>,
        height: Option<i64>,
    ) -> PyResult<Bound<'py, PyBytes>> {
        let format = parse_format(format).map_err(|e| refused(&e))?;
        let request = Keywords {
            sheet: Some((cols, rows)),
            width,
            height,
            ..Keywords::default()
        };
        let plan = self.plan(&request, format)?;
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
        let format = parse_format(format).map_err(|e| refused(&e))?;
        let size = match (width, height) {
            (None, None) => None,
            (Some(w), Some(h)) => Some([w, h]),
            _ => {
                return Err(PyValueError::new_err(
                    "give both width and height of a plot, or neither",
                ));
            }
        };
        let request = PlotRequest {
            series,
            size,
            text_as_paths: false,
        };
        let plan = self
            .pipeline
            .plan_plot(&request, format)
            .map_err(|e| refused(&e))?;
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
        width: Option<i64>,
        height: Option<i64>,
        frames: Option<i64>,
        fps: Option<f64>,
        hold: Option<f64>,
        loops: Option<i64>,
        quality: Option<i64>,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<Bound<'py, PyBytes>> {
        let format = parse_format(format).map_err(|e| refused(&e))?;
        let request = Keywords {
            frames,
            fps,
            width,
            height,
            hold,
            loops,
            quality,
            ..Keywords::default()
        };
        let plan = self.plan(&request, format)?;
        self.bytes(py, &plan, progress)
    }

    /// A LaTeX `animate` animation, or Beamer steps at the instants `steps`, written to
    /// `path` (`NAME.tex`) and the files beside it, as `rotviz render --out NAME.tex` writes
    /// them.
    #[pyo3(signature = (path, frames = None, fps = None, width = None, height = None, poster = None, controls = false, loops = None, print_width = None, steps = None, text_as_paths = false, progress = None))]
    #[allow(clippy::too_many_arguments)] // the keywords of Scene.latex
    fn latex(
        &self,
        py: Python<'_>,
        path: std::path::PathBuf,
        frames: Option<i64>,
        fps: Option<f64>,
        width: Option<i64>,
        height: Option<i64>,
        poster: Option<f64>,
        controls: bool,
        loops: Option<i64>,
        print_width: Option<String>,
        steps: Option<Vec<f64>>,
        text_as_paths: bool,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<()> {
        let request = Keywords {
            frames,
            fps,
            width,
            height,
            loops,
            print_width,
            text_as_paths,
            poster,
            controls,
            steps,
            ..Keywords::default()
        };
        let plan = self.plan(&request, Format::Tex)?;
        self.render_into(py, &plan, &Sink::File(path), progress)
            .map(|_| ())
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

/// A knob as Python's keywords spell it.
fn keyword(knob: Knob) -> String {
    match knob {
        Knob::Still => "t",
        Knob::Size => "width and height",
        Knob::Sheet => "cols and rows",
        Knob::Loop => "loops",
        Knob::Width => "print_width",
        other => other.name(),
    }
    .to_string()
}

/// The pipeline's refusal as Python's ValueError, in the keywords' words.
fn refused(e: &RequestError) -> PyErr {
    PyValueError::new_err(e.worded(&keyword))
}

/// A render's keywords as Python passed them. Each is handed to the pipeline as the text a
/// command-line flag or a query parameter would be, so that a value out of range (a negative
/// count, an infinite time) meets the same rule, worded alike, on every front.
#[derive(Default)]
struct Keywords {
    still: Option<f64>,
    sheet: Option<(i64, i64)>,
    frames: Option<i64>,
    fps: Option<f64>,
    /// One side alone keeps the scene's aspect (`width=640` of 1280×720 is 640×360).
    width: Option<i64>,
    height: Option<i64>,
    hold: Option<f64>,
    loops: Option<i64>,
    quality: Option<i64>,
    text_as_paths: bool,
    crop: Option<f64>,
    print_width: Option<String>,
    poster: Option<f64>,
    controls: bool,
    steps: Option<Vec<f64>>,
}

impl Keywords {
    /// The request these keywords map onto.
    fn request(&self, scene: &Scene) -> PyResult<RenderRequest> {
        let mut request = RenderRequest {
            text_as_paths: self.text_as_paths,
            controls: self.controls,
            ..RenderRequest::default()
        };
        let [w, h] = scene.output.size;
        let other = |side: i64, of: u32, by: u32| {
            (side as f64 * of as f64 / by as f64).round().max(1.0) as i64
        };
        let size = match (self.width, self.height) {
            (Some(x), Some(y)) => Some((x, y)),
            (Some(x), None) => Some((x, other(x, h, w))),
            (None, Some(y)) => Some((other(y, w, h), y)),
            (None, None) => None,
        };
        let texts = [
            (Knob::Still, self.still.map(|v| v.to_string())),
            (Knob::Sheet, self.sheet.map(|(c, r)| format!("{c}x{r}"))),
            (Knob::Frames, self.frames.map(|v| v.to_string())),
            (Knob::Fps, self.fps.map(|v| v.to_string())),
            (Knob::Size, size.map(|(x, y)| format!("{x}x{y}"))),
            (Knob::Hold, self.hold.map(|v| v.to_string())),
            (Knob::Loop, self.loops.map(|v| v.to_string())),
            (Knob::Quality, self.quality.map(|v| v.to_string())),
            (Knob::Crop, self.crop.map(|v| v.to_string())),
            (Knob::Width, self.print_width.clone()),
            (Knob::Poster, self.poster.map(|v| v.to_string())),
            (
                Knob::Steps,
                self.steps.as_ref().map(|ts| {
                    ts.iter()
                        .map(|t| t.to_string())
                        .collect::<Vec<_>>()
                        .join(",")
                }),
            ),
        ];
        for (knob, text) in texts {
            if let Some(text) = text {
                request.set(knob, &text).map_err(|e| refused(&e))?;
            }
        }
        Ok(request)
    }

    /// The instants a run of these keywords' frames or fps shows.
    fn frame_times(&self, scene: &Scene) -> PyResult<rotviz_core::scene::FrameTimes> {
        self.request(scene)?
            .frame_times(scene)
            .map_err(|e| refused(&e))
    }
}
