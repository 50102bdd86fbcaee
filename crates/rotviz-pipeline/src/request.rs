//! What a caller asks of a scene besides the scene itself — the command line's flags, the
//! service's query, the Python keywords, each mapped onto a [`RenderRequest`] — checked once,
//! here, the same way for all, into a sealed [`Plan`].

use std::path::Path;

use rotviz_core::scene::{FrameTimes, MAX_IMAGE_SIDE, Scene, Series};
use rotviz_output::{DEFAULT_QUALITY, Format};

use crate::knob::{self, Knob, Refusal, RequestError, num, shown};
use crate::plan::{AnimationOptions, Caps, Plan, Product, VectorOptions};

/// The knobs of one render. `None` takes the scene's own setting or the default. The fields
/// are wide (a `u64` quality), so that a value out of range meets the plan's rule, worded
/// alike for every front, rather than a conversion error of one of them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RenderRequest {
    /// One frame at this time (seconds) instead of the sequence.
    pub still: Option<f64>,
    /// A contact sheet of COLS×ROWS frames evenly spanning the motion.
    pub sheet: Option<[u32; 2]>,
    /// N frames spanning the scene's duration, first and last included.
    pub frames: Option<u64>,
    /// Frames per second (frame k at t = k / fps).
    pub fps: Option<f64>,
    /// The image size (a sheet's tile size).
    pub size: Option<[u32; 2]>,
    /// A factor on the size that keeps the figure (a device-pixel ratio).
    pub scale: Option<f64>,
    /// Seconds the last frame of an animation is held before it loops.
    pub hold: Option<f64>,
    /// Plays of an APNG or GIF before it stops (0: forever).
    pub loops: Option<u64>,
    /// Video quality, 0 (smallest) to 100 (near lossless).
    pub quality: Option<u64>,
    /// Glyph outlines instead of text in SVG and PDF.
    pub text_as_paths: bool,
    /// A still cut to what it draws, with this margin (pixels at 720 lines).
    pub crop: Option<f64>,
    /// A still's printed width, in points.
    pub width: Option<f64>,
    /// Samples per pixel, 1 or 4.
    pub msaa: Option<u64>,
    /// The instant a `.tex` animation shows where it cannot play, seconds.
    pub poster: Option<f64>,
    /// A control bar beneath a `.tex` animation.
    pub controls: bool,
    /// Beamer steps: a `.tex` of one page per instant, seconds.
    pub steps: Option<Vec<f64>>,
}

/// The largest label `label_size_pt` may ask for (pixels at 720 lines), as `label_size` has.
const MAX_LABEL_PIXELS: f64 = 200.0;

/// The largest contact sheet, in tiles a side.
const MAX_GRID: u32 = 32;

/// Pixels between the tiles of a contact sheet.
pub const SHEET_GUTTER: u32 = 4;

/// The hold a motion's animations get by default: a second on the final frame of a sweep (it
/// ends somewhere worth seeing); none for motions that go on.
pub fn default_hold(scene: &Scene) -> f64 {
    use rotviz_core::scene::MotionSpec;
    match scene.motion {
        MotionSpec::EulerSweep { .. } | MotionSpec::EulerTheorem { .. } => 1.0,
        _ => 0.0,
    }
}

/// Reads a format's name (`png`, `mp4`, …), for every front.
pub fn parse_format(text: &str) -> Result<Format, RequestError> {
    text.parse::<Format>().map_err(|_| {
        RequestError::invalid(
            Knob::Format,
            Some(shown(text)),
            format!(
                "{{0}}: unknown format {:?}; formats: png, svg, pdf (one frame or a sheet), apng, gif, mp4, webm, mov",
                shown(text)
            ),
        )
    })
}

/// An error of `knob` breaking `rule` when `broken`.
fn refuse(broken: bool, knob: Knob, value: String, rule: String) -> Result<(), RequestError> {
    if broken {
        Err(RequestError::invalid(knob, Some(value), rule))
    } else {
        Ok(())
    }
}

impl RenderRequest {
    /// Sets `knob` from text as a front received it (`"1280x720"`, `"4"`, `"8cm"`): the one
    /// reading of each knob's text. Only the text is read here; the rules (ranges, what goes
    /// with what) are the plan's.
    pub fn set(&mut self, knob: Knob, text: &str) -> Result<(), RequestError> {
        let size_rule = "WxH with sides 1 to 16384, e.g. 1280x720";
        match knob {
            Knob::Still => self.still = Some(knob::number(knob, text, "a time in seconds")?),
            Knob::Sheet => {
                self.sheet = Some(knob::pair(
                    knob,
                    text,
                    "COLSxROWS with 1 to 32 of each, e.g. 4x3",
                )?)
            }
            Knob::Frames => self.frames = Some(knob::whole(knob, text)?),
            Knob::Fps => {
                self.fps = Some(knob::number(knob, text, "a number of frames per second")?)
            }
            Knob::Size => self.size = Some(knob::pair(knob, text, size_rule)?),
            Knob::Scale => self.scale = Some(knob::number(knob, text, "a number")?),
            Knob::Hold => self.hold = Some(knob::number(knob, text, "a number of seconds")?),
            Knob::Loop => self.loops = Some(knob::whole(knob, text)?),
            Knob::Quality => self.quality = Some(knob::whole(knob, text)?),
            Knob::Msaa => self.msaa = Some(knob::whole(knob, text)?),
            Knob::TextAsPaths => self.text_as_paths = knob::switch(knob, text)?,
            // A bare crop is the default margin.
            Knob::Crop if text.trim().is_empty() => {
                self.crop = Some(rotviz_core::scene::DEFAULT_CROP_MARGIN as f64)
            }
            Knob::Crop => {
                self.crop = Some(knob::number(knob, text, "a margin in pixels at 720 lines")?)
            }
            Knob::Width => {
                let points = rotviz_core::text::parse_length(text).map_err(|m| {
                    RequestError::invalid(knob, Some(shown(text)), format!("{{0}}: {m}"))
                })?;
                self.width = Some(points);
            }
            Knob::Poster => self.poster = Some(knob::number(knob, text, "a time in seconds")?),
            Knob::Controls => self.controls = knob::switch(knob, text)?,
            Knob::Steps => self.steps = Some(crate::latex_rules::parse_steps(text)?),
            other => {
                return Err(RequestError::invalid(
                    other,
                    Some(shown(text)),
                    "{0} is not a knob of a render request",
                ));
            }
        }
        Ok(())
    }

    /// The instants a run of the request's `frames` or `fps` shows: the scene's own frame
    /// times without either.
    pub fn frame_times(&self, scene: &Scene) -> Result<FrameTimes, RequestError> {
        match (self.frames, self.fps) {
            (Some(_), Some(_)) => Err(RequestError::of(
                Refusal::Invalid,
                vec![Knob::Frames, Knob::Fps],
                None,
                "give {0} or {1}, not both",
            )),
            (Some(0), _) => Err(RequestError::invalid(
                Knob::Frames,
                Some("0".into()),
                "{0} must be at least 1",
            )),
            (Some(n), None) => Ok(FrameTimes::spanning(scene.duration, n, scene.output.fps)),
            (None, Some(f)) if !(f.is_finite() && f > 0.0) => Err(RequestError::invalid(
                Knob::Fps,
                Some(num(f)),
                format!("{{0}} must be a positive number, got {}", num(f)),
            )),
            (None, Some(f)) => Ok(FrameTimes::at_fps(scene.duration, f)),
            (None, None) => Ok(scene.frame_times()),
        }
    }

    /// Checks the request against `scene` for output in `format` (`None`: a folder of PNG
    /// frames) within `caps`, and says what to draw.
    pub(crate) fn plan(
        &self,
        scene: &Scene,
        format: Option<Format>,
        caps: &Caps,
    ) -> Result<Plan, RequestError> {
        self.check_product(format)?;
        self.check_applies(format)?;
        if let Some(f) = format {
            check_available(f)?;
        }
        self.check_values(scene)?;
        let size = self.image_size(scene)?;
        let times = self.frame_times(scene)?;
        let asked = crate::latex_rules::TexAsked {
            poster: self.poster,
            controls: self.controls,
            steps: self.steps.as_deref(),
            loops: self.loops,
            frames: self.frames.is_some(),
            fps: self.fps.is_some(),
            hold: self.hold.is_some(),
            default_hold: default_hold(scene),
        };
        let latex = crate::latex_rules::plan_options(&asked, scene, &times, format)?;
        let frames = match (self.sheet, &self.steps) {
            (Some(grid), _) => sheet_tiles(grid, size)?,
            _ if self.still.is_some() => 1,
            (None, Some(steps)) => steps.len() as u64,
            (None, None) => times.count,
        };
        self.check_budget(scene, frames, size, caps)?;
        let product = match (self.still, self.sheet, &self.steps) {
            (Some(t), _, _) => Product::Still(t),
            (None, Some(grid), _) => Product::Sheet(grid),
            (None, None, Some(steps)) => Product::Steps(steps.clone()),
            (None, None, None) => Product::Frames {
                animation: AnimationOptions {
                    times,
                    hold: self.hold.unwrap_or_else(|| default_hold(scene)),
                    loops: self.loops.filter(|&n| n > 0).map(|n| n as u16),
                    quality: self.quality.map_or(DEFAULT_QUALITY, |q| q as u8),
                },
            },
        };
        if matches!(product, Product::Still(_)) {
            self.check_label_points(scene, size)?;
        }
        // The scene's own crop is for its stills; a sequence keeps the whole image.
        let crop = match product {
            Product::Still(_) => self.crop.map(|m| m as f32).or(scene.output.crop),
            _ => None,
        };
        Ok(Plan {
            product,
            format,
            size,
            frames,
            samples: self.msaa.map(|m| m as u32).or(scene.figure.msaa_request()),
            vector: VectorOptions {
                text_as_paths: self.text_as_paths,
            },
            crop,
            print_width_pt: self.width,
            latex,
        })
    }

    /// Knobs that would change nothing for this output are mistakes worth saying.
    fn check_applies(&self, format: Option<Format>) -> Result<(), RequestError> {
        let animation = format.is_some_and(Format::is_animation);
        let video = matches!(format, Some(Format::Mp4 | Format::Webm | Format::Mov));
        let one_image = self.still.is_some() || self.sheet.is_some();
        let still = "a still ({1} T)";
        let misplaced: [(bool, &[Knob], &str); 7] = [
            (
                self.hold.is_some() && !animation,
                &[Knob::Hold],
                "animation files (.apng .gif .mp4 .webm .mov)",
            ),
            (
                self.loops.is_some()
                    && !matches!(format, Some(Format::Apng | Format::Gif | Format::Tex)),
                &[Knob::Loop],
                ".apng, .gif and .tex (video players loop on their own)",
            ),
            (
                self.quality.is_some() && !video,
                &[Knob::Quality],
                ".mp4, .webm and .mov",
            ),
            (
                self.text_as_paths && !format.is_some_and(Format::is_vector),
                &[Knob::TextAsPaths],
                ".svg, .pdf and .tex",
            ),
            (
                self.crop.is_some() && self.still.is_none(),
                &[Knob::Crop, Knob::Still],
                still,
            ),
            (
                self.width.is_some() && self.still.is_none() && format != Some(Format::Tex),
                &[Knob::Width, Knob::Still],
                "a still ({1} T) or a .tex animation",
            ),
            (
                one_image && (self.frames.is_some() || self.fps.is_some()),
                &[Knob::Frames, Knob::Fps],
                "sequences and animations, not a still or a sheet",
            ),
        ];
        for (wrong, knobs, applies) in misplaced {
            if wrong {
                let name = if knobs == [Knob::Frames, Knob::Fps] {
                    "{0} and {1}"
                } else {
                    "{0}"
                };
                return Err(RequestError::of(
                    Refusal::Invalid,
                    knobs.to_vec(),
                    None,
                    format!("{name} is for {applies}; here it would change nothing"),
                ));
            }
        }
        Ok(())
    }

    /// One image or many, and a format that holds them.
    fn check_product(&self, format: Option<Format>) -> Result<(), RequestError> {
        let both = RequestError::of(
            Refusal::Invalid,
            vec![Knob::Still, Knob::Sheet],
            None,
            "give {0} or {1}, not both",
        );
        let one_image = match (self.still, self.sheet) {
            (Some(_), Some(_)) => return Err(both),
            (still, sheet) => still.is_some() || sheet.is_some(),
        };
        let Some(f) = format else {
            return Ok(());
        };
        let name = f.name();
        let rule = if one_image && f.is_animation() {
            format!(
                "{{0}} and {{1}} make one image, and {name} is an animation: write it as .png, .svg or .pdf"
            )
        } else if !one_image && f.is_vector() && !f.is_animation() {
            format!("a {name} file holds one figure: add {{0}} T (or {{1}} CxR)")
        } else if !one_image && !f.is_animation() {
            "a png file holds one frame: add {0} T (or {1} CxR), use apng for an animated PNG, or write a folder for the PNG sequence".into()
        } else {
            return Ok(());
        };
        Err(RequestError::of(
            Refusal::Invalid,
            vec![Knob::Still, Knob::Sheet, Knob::Format],
            Some(name.into()),
            rule,
        ))
    }

    /// Each value within its range.
    fn check_values(&self, scene: &Scene) -> Result<(), RequestError> {
        if let Some(size) = self.size {
            check_size(size)?;
        }
        if let Some([c, r]) = self.sheet {
            let sides = 1..=MAX_GRID;
            refuse(
                !(sides.contains(&c) && sides.contains(&r)),
                Knob::Sheet,
                format!("{c}x{r}"),
                format!("{{0}} must be COLSxROWS with 1 to 32 of each, e.g. 4x3, got {c}x{r}"),
            )?;
        }
        if let Some(s) = self.scale {
            refuse(
                !(s.is_finite() && s > 0.0 && s <= 8.0),
                Knob::Scale,
                num(s),
                format!("{{0}} must be above 0 and at most 8, got {}", num(s)),
            )?;
        }
        if let Some(t) = self.still {
            refuse(
                !(t.is_finite() && (0.0..=scene.duration).contains(&t)),
                Knob::Still,
                num(t),
                format!(
                    "{{0}} {}: the time must be within the scene's duration, 0 to {} s",
                    num(t),
                    scene.duration
                ),
            )?;
        }
        if let Some(h) = self.hold {
            check_hold(h)?;
        }
        if let Some(n) = self.loops {
            check_loops(n)?;
        }
        if let Some(q) = self.quality {
            check_quality(q)?;
        }
        if let Some(m) = self.msaa {
            refuse(
                !matches!(m, 1 | 4),
                Knob::Msaa,
                m.to_string(),
                format!("{{0}} must be 1 or 4, got {m}"),
            )?;
        }
        if let Some(m) = self.crop {
            refuse(
                !(m.is_finite() && (0.0..=1000.0).contains(&m)),
                Knob::Crop,
                num(m),
                format!(
                    "{{0}} is a margin in pixels at 720 lines, 0 to 1000, got {}",
                    num(m)
                ),
            )?;
        }
        if let Some(w) = self.width {
            // Up to a metre: a poster, not a typo's 1e30.
            refuse(
                !(w.is_finite() && w > 0.0 && w <= 2835.0),
                Knob::Width,
                num(w),
                format!(
                    "{{0}} must be a length above 0 and at most 1 m, got {} pt",
                    num(w)
                ),
            )?;
        }
        Ok(())
    }

    /// The image (or tile) size: the request's, else a sheet's 640-pixel-wide tiles in the
    /// scene's aspect, else the scene's; times the scale.
    fn image_size(&self, scene: &Scene) -> Result<[u32; 2], RequestError> {
        let base = match (self.size, self.sheet) {
            (Some(size), _) => size,
            (None, Some(_)) => {
                let [w, h] = scene.output.size;
                [640, ((640.0 * h as f64 / w as f64).round() as u32).max(1)]
            }
            (None, None) => scene.output.size,
        };
        let Some(s) = self.scale else {
            return Ok(base);
        };
        let side = |v: u32| (v as f64 * s).round().max(1.0);
        let (w, h) = (side(base[0]), side(base[1]));
        if w > MAX_IMAGE_SIDE as f64 || h > MAX_IMAGE_SIDE as f64 {
            return Err(RequestError::of(
                Refusal::Invalid,
                vec![Knob::Scale, Knob::Size],
                Some(num(s)),
                format!(
                    "{{0}} {} makes {w}×{h}, over {MAX_IMAGE_SIDE} pixels a side; use a smaller {{1}} or {{0}}",
                    num(s)
                ),
            ));
        }
        Ok([w as u32, h as u32])
    }

    /// The frames and pixels of the run against the scene's limits and the caller's caps,
    /// naming first the knob that asked for them.
    fn check_budget(
        &self,
        scene: &Scene,
        frames: u64,
        size: [u32; 2],
        caps: &Caps,
    ) -> Result<(), RequestError> {
        let asked = |candidates: &[(bool, Knob, String)]| -> (Vec<Knob>, Option<String>, String) {
            match candidates.iter().find(|(given, _, _)| *given) {
                Some((_, knob, value)) => {
                    (vec![*knob], Some(value.clone()), format!("{{0}} {value}: "))
                }
                None => (Vec::new(), None, String::new()),
            }
        };
        let size_text = format!("{}x{}", size[0], size[1]);
        let by_frames = [
            (self.frames.is_some(), Knob::Frames, frames.to_string()),
            (
                self.fps.is_some(),
                Knob::Fps,
                self.fps.map_or(String::new(), num),
            ),
            (self.sheet.is_some(), Knob::Sheet, format!("{}", frames)),
        ];
        let by_pixels = [
            (self.size.is_some(), Knob::Size, size_text.clone()),
            (
                self.scale.is_some(),
                Knob::Scale,
                self.scale.map_or(String::new(), num),
            ),
            by_frames[0].clone(),
            by_frames[1].clone(),
        ];
        if let Err(over) = scene.check_run(frames, size) {
            let asker = if over.key == "max_frames" {
                &by_frames[..]
            } else {
                &by_pixels[..]
            };
            let (knobs, value, lead) = asked(asker);
            return Err(RequestError::of(
                Refusal::OverBudget,
                knobs,
                value,
                format!("{lead}{}: {}", scene.locate_limit(over.key), over.message),
            ));
        }
        let pixels =
            size[0] as u64 * size[1] as u64 * self.sheet.map_or(1, |[c, r]| c as u64 * r as u64);
        if let Some(max) = caps.max_pixels
            && pixels > max
        {
            return Err(RequestError::of(
                Refusal::OverCap,
                vec![Knob::Size],
                Some(size_text),
                format!(
                    "{pixels} pixels an image is over {}'s limit of {max}",
                    caps.owner
                ),
            ));
        }
        if let Some(max) = caps.max_frames
            && frames > max
        {
            return Err(RequestError::of(
                Refusal::OverCap,
                vec![Knob::Frames],
                Some(frames.to_string()),
                format!("{frames} frames is over {}'s limit of {max}", caps.owner),
            ));
        }
        Ok(())
    }

    /// Labels in points on a page of the width asked: the whole image's width gives the
    /// largest size (a crop is narrower, so its labels are smaller in pixels).
    fn check_label_points(&self, scene: &Scene, size: [u32; 2]) -> Result<(), RequestError> {
        let Some(points) = scene.figure.label_size_pt else {
            return Ok(());
        };
        let points_per_pixel = self.width.map_or(0.75, |w| w / size[0] as f64);
        let reference = rotviz_core::figure::REFERENCE_HEIGHT as f64;
        let pixels = points / (points_per_pixel * size[1] as f64 / reference);
        if pixels > MAX_LABEL_PIXELS {
            return Err(RequestError::invalid(
                Knob::Width,
                self.width.map(num),
                format!(
                    "`figure.label_size_pt` = {} on a page {:.1} pt wide makes labels of {:.0} pixels at 720 lines, over {MAX_LABEL_PIXELS}; print it wider ({{0}}) or the labels smaller",
                    num(points),
                    self.width.unwrap_or(0.75 * size[0] as f64),
                    pixels
                ),
            ));
        }
        Ok(())
    }
}

/// The tiles of a `grid` sheet of `tile`-sized frames, if the sheet fits the largest image.
fn sheet_tiles([c, r]: [u32; 2], tile: [u32; 2]) -> Result<u64, RequestError> {
    let side = |n: u32, tile: u32| n as u64 * tile as u64 + (n as u64 - 1) * SHEET_GUTTER as u64;
    let (w, h) = (side(c, tile[0]), side(r, tile[1]));
    if w > MAX_IMAGE_SIDE as u64 || h > MAX_IMAGE_SIDE as u64 {
        return Err(RequestError::of(
            Refusal::OverBudget,
            vec![Knob::Sheet, Knob::Size],
            Some(format!("{c}x{r}")),
            format!(
                "a {c}x{r} {{0}} of {}×{} tiles is {w}×{h}, over {MAX_IMAGE_SIDE} pixels a side; use a smaller {{1}}",
                tile[0], tile[1]
            ),
        ));
    }
    Ok(c as u64 * r as u64)
}

/// An image size: each side 1 to the largest.
fn check_size([w, h]: [u32; 2]) -> Result<(), RequestError> {
    let sides = 1..=MAX_IMAGE_SIDE;
    refuse(
        !(sides.contains(&w) && sides.contains(&h)),
        Knob::Size,
        format!("{w}x{h}"),
        format!("{{0}} must be WxH with sides 1 to {MAX_IMAGE_SIDE}, e.g. 1280x720, got {w}x{h}"),
    )
}

/// A format this build and machine can write (MP4 needs the `mp4` feature, WebM and MOV
/// ffmpeg).
pub(crate) fn check_available(format: Format) -> Result<(), RequestError> {
    format.availability().map_err(|m| {
        RequestError::of(
            Refusal::Unavailable,
            vec![Knob::Format],
            Some(format.name().into()),
            m,
        )
    })
}

/// The last frame's hold of an animation: 0 to an hour.
pub fn check_hold(seconds: f64) -> Result<(), RequestError> {
    refuse(
        !(seconds.is_finite() && (0.0..=3600.0).contains(&seconds)),
        Knob::Hold,
        num(seconds),
        format!(
            "{{0}} must be between 0 and 3600 seconds, got {}",
            num(seconds)
        ),
    )
}

/// Plays of an APNG or GIF: what the files can say.
pub fn check_loops(n: u64) -> Result<(), RequestError> {
    refuse(
        n > u16::MAX as u64,
        Knob::Loop,
        n.to_string(),
        format!("{{0}} must be 0 to 65535, got {n}"),
    )
}

/// A video's quality: 0 to 100.
pub fn check_quality(q: u64) -> Result<(), RequestError> {
    refuse(
        q > 100,
        Knob::Quality,
        q.to_string(),
        format!("{{0}} must be 0 to 100, got {q}"),
    )
}

/// The knobs of a plot (`rotviz plot`): a figure of the run's time series alone.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlotRequest {
    /// The series by name (omega, energy, euler, euler_parameters, cayley_klein).
    pub series: Option<Vec<String>>,
    /// The image size (default 1280 wide, 250 high per series, 300 to 1400 in all).
    pub size: Option<[u32; 2]>,
    /// Glyph outlines instead of text in SVG and PDF.
    pub text_as_paths: bool,
}

impl PlotRequest {
    /// The plot of `scene` in `format` (PNG, SVG or PDF): the series asked for, else the
    /// scene's `[figure.panels]` series, else ω and the energy; 1280 pixels wide and 250 high
    /// per series (300 to 1400 in all) unless a size is given.
    pub(crate) fn plan(&self, scene: &Scene, format: Format) -> Result<Plan, RequestError> {
        if !matches!(format, Format::Png | Format::Svg | Format::Pdf) {
            return Err(RequestError::invalid(
                Knob::Format,
                Some(format.name().into()),
                format!(
                    "a plot is one figure: png, svg or pdf, not {}",
                    format.name()
                ),
            ));
        }
        check_available(format)?;
        if self.text_as_paths && !format.is_vector() {
            return Err(RequestError::invalid(
                Knob::TextAsPaths,
                None,
                "{0} is for .svg and .pdf; here it would change nothing",
            ));
        }
        let series = match &self.series {
            Some(names) => Series::parse_list(names).map_err(|e| {
                RequestError::invalid(
                    Knob::Series,
                    Some(shown(&names.join(","))),
                    format!("{{0}}: {e}"),
                )
            })?,
            None => scene
                .figure
                .panels
                .as_ref()
                .map_or(vec![Series::Omega, Series::Energy], |p| p.series.clone()),
        };
        let size = match self.size {
            Some([w, h]) => {
                let sides = 1..=MAX_IMAGE_SIDE;
                refuse(
                    !(sides.contains(&w) && sides.contains(&h)),
                    Knob::Size,
                    format!("{w}x{h}"),
                    format!("{{0}} must be WxH with sides 1 to 16384, e.g. 1280x720, got {w}x{h}"),
                )?;
                [w, h]
            }
            None => [1280, (250 * series.len() as u32).clamp(300, 1400)],
        };
        Ok(Plan {
            product: Product::Plot { series },
            format: Some(format),
            size,
            frames: 1,
            samples: None,
            vector: VectorOptions {
                text_as_paths: self.text_as_paths,
            },
            crop: None,
            print_width_pt: None,
            latex: None,
        })
    }
}

/// A plot's format: `format` if given, else the extension of `out` (`-`, standard output,
/// needs a format).
pub fn plot_format(out: &Path, format: Option<&str>) -> Result<Format, RequestError> {
    if let Some(f) = format {
        return parse_format(f);
    }
    let needs = |rule: String| {
        RequestError::of(
            Refusal::Invalid,
            vec![Knob::Out, Knob::Format],
            Some(out.display().to_string()),
            rule,
        )
    };
    if out.as_os_str() == "-" {
        return Err(needs("{0} - needs {1} png, svg or pdf".into()));
    }
    match out.extension() {
        Some(ext) => parse_format(&ext.to_string_lossy().to_ascii_lowercase()),
        None => Err(needs(format!(
            "{{0}} {}: give the file an extension (.png, .svg, .pdf) or {{1}}",
            out.display()
        ))),
    }
}

#[cfg(test)]
#[path = "request_tests.rs"]
mod tests;
