//! What a caller asks of a scene besides the scene itself — the command line's flags, the
//! service's query, the Python keywords — checked once, the same way for all, into a [`Plan`]
//! that the pipeline runs.

use std::path::Path;

use rotviz_core::scene::{FrameTimes, MAX_IMAGE_SIDE, Scene, Series};
use rotviz_output::{DEFAULT_QUALITY, Format};

use crate::draw::Deadline;
use rotviz_core::text::short_number;

/// The knobs of one render. `None` takes the scene's own setting or the default. The doc
/// comments are the command line's help (`rotviz render --help`).
#[derive(Debug, Clone, Default, PartialEq, clap::Args)]
pub struct RenderRequest {
    /// Render one frame at time T (seconds) instead of the sequence
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub still: Option<f64>,
    /// A contact sheet instead: COLSxROWS frames evenly spanning the motion in one PNG, each
    /// tile --size (default 640 pixels wide) and captioned with its time (and φ θ ψ)
    #[arg(long, value_name = "CxR", value_parser = parse_grid, conflicts_with = "still")]
    pub sheet: Option<[u32; 2]>,
    /// Render N frames spanning the scene's duration, first and last frame included
    #[arg(long, value_name = "N")]
    pub frames: Option<u64>,
    /// Frames per second (frame k at t = k / fps)
    #[arg(long, value_name = "F")]
    pub fps: Option<f64>,
    /// Image size, e.g. 1280x720
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    pub size: Option<[u32; 2]>,
    /// Multiply the image size, keeping the figure: line widths and text scale with it (a
    /// device-pixel ratio; --size 1920x1080 --scale 2 is the 1080p figure at 4K)
    #[arg(long, value_name = "S")]
    pub scale: Option<f64>,
    /// Seconds the last frame of an animation is held before it loops (default 1 for sweeps,
    /// 0 otherwise)
    #[arg(long, value_name = "S")]
    pub hold: Option<f64>,
    /// Plays of an APNG or GIF before it stops (default 0: forever)
    #[arg(long = "loop", value_name = "N")]
    pub loops: Option<u16>,
    /// Video quality for .mp4/.webm/.mov, 0 (smallest) to 100 (near lossless); default 65
    #[arg(long, value_name = "Q", value_parser = clap::value_parser!(u8).range(0..=100))]
    pub quality: Option<u8>,
    /// For .svg and .pdf: glyph outlines instead of text (for tools that lack DejaVu Sans;
    /// the text is then no longer searchable)
    #[arg(long)]
    pub text_as_paths: bool,
    /// With --still: cut the image to what it draws, with a margin of M pixels at 720 lines
    /// (default 12): PNG, SVG and PDF alike (the scene's `[output] crop = "content"`)
    #[arg(long, value_name = "M", num_args = 0..=1, default_missing_value = "12")]
    pub crop: Option<f32>,
    /// With --still: the printed width, e.g. 8cm (mm, cm, in, pt): the SVG's and PDF's page,
    /// the PNG's resolution; `label_size_pt` in the scene is then points on that page (at
    /// 96 dpi without it)
    #[arg(long, value_name = "LENGTH", value_parser = rotviz_core::text::parse_length_pt)]
    pub width: Option<f64>,
    /// Samples per pixel, 1 or 4 (default: the scene's, else 4 on a GPU and 1 on a software
    /// adapter, where lines and text are anti-aliased without it)
    #[arg(long, value_name = "N")]
    pub msaa: Option<u32>,
    /// How messages name the knobs.
    #[arg(skip)]
    pub spelling: Spelling,
}

/// The largest label `label_size_pt` may ask for (pixels at 720 lines), as `label_size` has.
const MAX_LABEL_PIXELS: f64 = 200.0;

/// What one render makes.
#[derive(Debug, Clone)]
pub enum Product {
    /// One frame at time t.
    Still(f64),
    /// A contact sheet of COLS×ROWS tiles.
    Sheet([u32; 2]),
    /// Every frame: a PNG sequence (into a folder) or an animation file.
    Frames {
        /// Which frames, and how the animation plays.
        animation: AnimationOptions,
    },
    /// The time series of the run as a figure of their own (`rotviz plot`).
    Plot {
        /// The series, one panel each, top to bottom.
        series: Vec<Series>,
    },
}

/// How vector output (SVG, PDF) is written.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct VectorOptions {
    /// Glyph outlines instead of text, for tools that lack the font.
    pub text_as_paths: bool,
}

/// What an animation is made of.
#[derive(Debug, Clone)]
pub struct AnimationOptions {
    /// Which frames: t_k for k = 0 … count − 1.
    pub times: FrameTimes,
    /// The image size.
    pub size: [u32; 2],
    /// The file's format (`Png` for a folder of frames).
    pub format: Format,
    /// Seconds the last frame is held before the loop restarts.
    pub hold: f64,
    /// Plays before stopping; `None` loops forever.
    pub loops: Option<u16>,
    /// Video quality 0–100 (MP4, WebM, MOV).
    pub quality: u8,
    /// Stop between frames once this passes.
    pub deadline: Option<Deadline>,
}

/// The hold a motion's animations get by default: a second on the final frame of a sweep (it
/// ends somewhere worth seeing); none for motions that go on.
pub fn default_hold(scene: &Scene) -> f64 {
    use rotviz_core::scene::MotionSpec;
    match scene.motion {
        MotionSpec::EulerSweep { .. } | MotionSpec::EulerTheorem { .. } => 1.0,
        _ => 0.0,
    }
}

/// Pixels between the tiles of a contact sheet.
pub const SHEET_GUTTER: u32 = 4;

/// How a request's knobs are named in its messages: `--hold` on the command line, `hold` in
/// a service's query.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Spelling {
    /// `--hold`.
    #[default]
    Flags,
    /// `hold`.
    Query,
}

/// Why a request cannot be run: a value that makes no sense, or work over a limit.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RequestError {
    /// A value that makes no sense, or one that changes nothing here.
    #[error("{0}")]
    Invalid(String),
    /// Well formed, but more work than the scene's limits allow.
    #[error("{0}")]
    OverBudget(String),
}

/// A checked request: what to draw, at which size, with which samples.
#[derive(Debug, Clone)]
pub struct Plan {
    /// What to draw.
    pub product: Product,
    /// The file's format; `None` for a folder of PNG frames.
    pub format: Option<Format>,
    /// The image size (a sheet's tile size for sheets).
    pub size: [u32; 2],
    /// Frames drawn: 1 for a still, the tiles of a sheet, the sequence's otherwise.
    pub frames: u64,
    /// Samples per pixel asked for (the request's, else the scene's), `None` to let the
    /// renderer choose.
    pub samples: Option<u32>,
    /// How SVG and PDF are written.
    pub vector: VectorOptions,
    /// A still cut to what it draws, with this margin (pixels at 720 lines); `None`: whole.
    pub crop: Option<f32>,
    /// A still's printed width in points; `None`: 96 dpi.
    pub print_width_pt: Option<f64>,
}

impl RenderRequest {
    /// Checks the request against `scene` for output in `format` (`None`: a folder of PNG
    /// frames) and says what to draw.
    pub fn plan(&self, scene: &Scene, format: Option<Format>) -> Result<Plan, RequestError> {
        let invalid = RequestError::Invalid;
        let knob = |name: &str| self.knob(name);
        self.check_applies(format).map_err(invalid)?;
        let base = match (self.size, self.sheet) {
            (Some(size), _) => size,
            // A sheet's tiles default to 640 pixels wide, in the scene's aspect.
            (None, Some(_)) => {
                let [w, h] = scene.output.size;
                [640, ((640.0 * h as f64 / w as f64).round() as u32).max(1)]
            }
            (None, None) => scene.output.size,
        };
        let size = scaled_size(base, self.scale, &knob("scale")).map_err(invalid)?;
        match (self.frames, self.fps) {
            (Some(_), Some(_)) => {
                return Err(invalid(format!(
                    "give {} or {}, not both",
                    knob("frames"),
                    knob("fps")
                )));
            }
            (Some(0), _) => return Err(invalid(format!("{} must be at least 1", knob("frames")))),
            (_, Some(f)) if !(f.is_finite() && f > 0.0) => {
                return Err(invalid(format!(
                    "{} must be a positive number, got {}",
                    knob("fps"),
                    short_number(f)
                )));
            }
            _ => {}
        }
        let times = FrameTimes::for_run(scene, self.frames, self.fps).map_err(invalid)?;
        let frames = match (self.still, self.sheet) {
            (Some(_), Some(_)) => {
                return Err(invalid(format!(
                    "give {} or {}, not both",
                    knob("still"),
                    knob("sheet")
                )));
            }
            (Some(_), None) => 1,
            (None, Some([c, r])) => {
                let side = |n: u32, tile: u32| n * tile + (n - 1) * SHEET_GUTTER;
                let (w, h) = (side(c, size[0]), side(r, size[1]));
                if w > MAX_IMAGE_SIDE || h > MAX_IMAGE_SIDE {
                    return Err(RequestError::OverBudget(format!(
                        "a {c}x{r} sheet of {}×{} tiles is {w}×{h}, over {MAX_IMAGE_SIDE} pixels a side; use a smaller size",
                        size[0], size[1]
                    )));
                }
                c as u64 * r as u64
            }
            (None, None) => times.count,
        };
        scene.check_run(frames, size).map_err(|over| {
            RequestError::OverBudget(format!(
                "{}: {}",
                scene.locate_limit(over.key),
                over.message
            ))
        })?;
        if let Some(t) = self.still
            && !(t.is_finite() && (0.0..=scene.duration).contains(&t))
        {
            return Err(invalid(format!(
                "{} {}: the time must be within the scene's duration, 0 to {} s",
                knob("still"),
                short_number(t),
                scene.duration
            )));
        }
        if let Some(h) = self.hold {
            check_hold(h, &knob("hold")).map_err(invalid)?;
        }
        if let Some(m) = self.msaa
            && !matches!(m, 1 | 4)
        {
            return Err(invalid(format!("{} must be 1 or 4, got {m}", knob("msaa"))));
        }
        if let Some(m) = self.crop
            && !(m.is_finite() && (0.0..=1000.0).contains(&m))
        {
            return Err(invalid(format!(
                "{} is a margin in pixels at 720 lines, 0 to 1000, got {m}",
                knob("crop")
            )));
        }
        let product = match (self.still, self.sheet) {
            (Some(t), _) => Product::Still(t),
            (None, Some(grid)) => Product::Sheet(grid),
            (None, None) => Product::Frames {
                animation: AnimationOptions {
                    times,
                    size,
                    format: format.unwrap_or(Format::Png),
                    hold: self.hold.unwrap_or_else(|| default_hold(scene)),
                    loops: self.loops.filter(|&n| n > 0),
                    quality: self.quality.unwrap_or(DEFAULT_QUALITY),
                    deadline: None,
                },
            },
        };
        // Labels in points on a page of the width asked: the whole image's width gives the
        // largest size (a crop is narrower, so its labels are smaller in pixels).
        if let (Product::Still(_), Some(points)) = (&product, scene.figure.label_size_pt) {
            let points_per_pixel = self.width.map_or(0.75, |w| w / size[0] as f64);
            let reference = rotviz_core::figure::REFERENCE_HEIGHT as f64;
            let pixels = points / (points_per_pixel * size[1] as f64 / reference);
            if pixels > MAX_LABEL_PIXELS {
                return Err(invalid(format!(
                    "`figure.label_size_pt` = {} on a page {:.1} pt wide makes labels of {:.0} pixels at 720 lines, over {MAX_LABEL_PIXELS}; print it wider or the labels smaller",
                    short_number(points),
                    self.width.unwrap_or(0.75 * size[0] as f64),
                    pixels
                )));
            }
        }
        // The scene's own crop is for its stills; a sequence keeps the whole image.
        let crop = match product {
            Product::Still(_) => self.crop.or(scene.output.crop),
            _ => None,
        };
        Ok(Plan {
            product,
            format,
            size,
            frames,
            samples: self.msaa.or(scene.figure.msaa_request()),
            vector: VectorOptions {
                text_as_paths: self.text_as_paths,
            },
            crop,
            print_width_pt: self.width,
        })
    }

    /// Options that would change nothing for this output are mistakes worth saying.
    fn check_applies(&self, format: Option<Format>) -> Result<(), String> {
        let animation = format.is_some_and(Format::is_animation);
        let video = matches!(format, Some(Format::Mp4 | Format::Webm | Format::Mov));
        let one_image = self.still.is_some() || self.sheet.is_some();
        let misplaced = [
            (
                self.hold.is_some() && !animation,
                "hold",
                "animation files (.apng .gif .mp4 .webm .mov)",
            ),
            (
                self.loops.is_some() && !matches!(format, Some(Format::Apng | Format::Gif)),
                "loop",
                ".apng and .gif (video players loop on their own)",
            ),
            (
                self.quality.is_some() && !video,
                "quality",
                ".mp4, .webm and .mov",
            ),
            (
                self.text_as_paths && !format.is_some_and(Format::is_vector),
                "text-as-paths",
                ".svg and .pdf",
            ),
            (
                self.crop.is_some() && self.still.is_none(),
                "crop",
                "a still (--still T)",
            ),
            (
                self.width.is_some() && self.still.is_none(),
                "width",
                "a still (--still T)",
            ),
            (
                one_image && (self.frames.is_some() || self.fps.is_some()),
                "frames and fps",
                "sequences and animations, not a still or a sheet",
            ),
        ];
        for (wrong, name, applies) in misplaced {
            if wrong {
                let name = match name.split_once(" and ") {
                    Some((a, b)) => format!("{} and {}", self.knob(a), self.knob(b)),
                    None => self.knob(name),
                };
                return Err(format!(
                    "{name} is for {applies}; here it would change nothing"
                ));
            }
        }
        Ok(())
    }

    /// A knob's name as this request's caller spells it.
    fn knob(&self, name: &str) -> String {
        match self.spelling {
            Spelling::Flags => format!("--{name}"),
            Spelling::Query => name.to_string(),
        }
    }
}

/// `size` times `scale`, each side at least 1 and at most the largest side allowed.
fn scaled_size(size: [u32; 2], scale: Option<f64>, knob: &str) -> Result<[u32; 2], String> {
    let Some(s) = scale else {
        return Ok(size);
    };
    if !(s.is_finite() && s > 0.0 && s <= 8.0) {
        return Err(format!(
            "{knob} must be above 0 and at most 8, got {}",
            short_number(s)
        ));
    }
    let side = |v: u32| (v as f64 * s).round().max(1.0);
    let (w, h) = (side(size[0]), side(size[1]));
    if w > MAX_IMAGE_SIDE as f64 || h > MAX_IMAGE_SIDE as f64 {
        return Err(format!(
            "{knob} {s} makes {w}×{h}, over {MAX_IMAGE_SIDE} pixels a side; use a smaller size or {knob}"
        ));
    }
    Ok([w as u32, h as u32])
}

/// The knobs of a plot (`rotviz plot`): a figure of the run's time series alone. The doc
/// comments are the command line's help.
#[derive(Debug, Clone, Default, PartialEq, clap::Args)]
pub struct PlotRequest {
    /// Comma-separated: omega, energy, euler, euler_parameters, cayley_klein
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    pub series: Option<Vec<String>>,
    /// Image size (default 1280 wide, 250 high per series)
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    pub size: Option<[u32; 2]>,
    /// Text as glyph outlines in SVG or PDF, for tools without DejaVu Sans
    #[arg(long)]
    pub text_as_paths: bool,
}

impl PlotRequest {
    /// The plot of `scene` in `format` (PNG, SVG or PDF): the series asked for, else the
    /// scene's `[figure.panels]` series, else ω and the energy; 1280 pixels wide and 250 high
    /// per series unless a size is given.
    pub fn plan(&self, scene: &Scene, format: Format) -> Result<Plan, RequestError> {
        if !matches!(format, Format::Png | Format::Svg | Format::Pdf) {
            return Err(RequestError::Invalid(format!(
                "a plot is one figure: png, svg or pdf, not {format:?}"
            )));
        }
        let series = match &self.series {
            Some(names) => Series::parse_list(names)
                .map_err(|e| RequestError::Invalid(format!("--series: {e}")))?,
            None => scene
                .figure
                .panels
                .as_ref()
                .map_or(vec![Series::Omega, Series::Energy], |p| p.series.clone()),
        };
        let size = self
            .size
            .unwrap_or([1280, (250 * series.len() as u32).clamp(300, 1400)]);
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
        })
    }
}

/// A plot's format: `--format` if given, else the extension of `--out` (`-`, standard output,
/// needs `--format`).
pub fn plot_format(out: &Path, format: Option<&str>) -> Result<Format, String> {
    if let Some(f) = format {
        return f.parse();
    }
    if out.as_os_str() == "-" {
        return Err("--out - needs --format png, svg or pdf".into());
    }
    match out.extension() {
        Some(ext) => ext.to_string_lossy().to_ascii_lowercase().parse(),
        None => Err(format!(
            "--out {}: give the file an extension (.png, .svg, .pdf) or --format",
            out.display()
        )),
    }
}

/// The last frame's hold of an animation: 0 to an hour. `name` is the knob as the caller spells it.
pub fn check_hold(seconds: f64, name: &str) -> Result<(), String> {
    if seconds.is_finite() && (0.0..=3600.0).contains(&seconds) {
        Ok(())
    } else {
        Err(format!(
            "{name} must be between 0 and 3600 seconds, got {}",
            short_number(seconds)
        ))
    }
}

/// Parses an image size `WxH`, e.g. `1280x720`.
pub fn parse_size(s: &str) -> Result<[u32; 2], String> {
    let bad = || format!("expected WxH with sides 1..{MAX_IMAGE_SIDE}, e.g. 1280x720, got {s:?}");
    let (w, h) = s
        .to_ascii_lowercase()
        .split_once('x')
        .map_or((None, None), |(w, h)| {
            (w.trim().parse::<u32>().ok(), h.trim().parse::<u32>().ok())
        });
    match (w, h) {
        (Some(w), Some(h))
            if (1..=MAX_IMAGE_SIDE).contains(&w) && (1..=MAX_IMAGE_SIDE).contains(&h) =>
        {
            Ok([w, h])
        }
        _ => Err(bad()),
    }
}

/// Parses a contact sheet's grid `COLSxROWS`, 1 to 32 of each.
pub fn parse_grid(s: &str) -> Result<[u32; 2], String> {
    let bad = || format!("expected COLSxROWS with 1 to 32 of each, e.g. 4x3, got {s:?}");
    let (c, r) = s
        .to_ascii_lowercase()
        .split_once('x')
        .map(|(c, r)| (c.trim().parse::<u32>(), r.trim().parse::<u32>()))
        .ok_or_else(bad)?;
    match (c, r) {
        (Ok(c), Ok(r)) if (1..=32).contains(&c) && (1..=32).contains(&r) => Ok([c, r]),
        _ => Err(bad()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sweep() -> Scene {
        rotviz_core::scene::preset("euler-sweep").unwrap()
    }

    /// `--crop` alone is the scene format's default margin (clap needs the number as text).
    #[test]
    fn a_bare_crop_flag_is_the_default_margin() {
        use clap::Parser;
        #[derive(Parser)]
        struct Flags {
            #[command(flatten)]
            request: RenderRequest,
        }
        let flags = Flags::try_parse_from(["rotviz", "--still", "1", "--crop"]).unwrap();
        assert_eq!(
            flags.request.crop,
            Some(rotviz_core::scene::DEFAULT_CROP_MARGIN)
        );
    }

    #[test]
    fn sizes_and_grids_parse_within_their_bounds() {
        assert_eq!(parse_size("1280x720"), Ok([1280, 720]));
        assert_eq!(parse_size(" 320 X 180"), Ok([320, 180]));
        for bad in ["0x10", "10x0", "16385x10", "12", "axb", ""] {
            assert!(parse_size(bad).is_err(), "{bad}");
        }
        assert_eq!(parse_grid("4x3"), Ok([4, 3]));
        assert!(parse_grid("33x1").is_err());
    }

    #[test]
    fn a_still_plans_one_frame_at_the_requested_size() {
        let request = RenderRequest {
            still: Some(1.0),
            size: Some([320, 180]),
            scale: Some(2.0),
            ..Default::default()
        };
        let plan = request.plan(&sweep(), Some(Format::Png)).unwrap();
        assert!(matches!(plan.product, Product::Still(t) if t == 1.0));
        assert_eq!((plan.size, plan.frames), ([640, 360], 1));
    }

    #[test]
    fn an_animation_takes_its_frames_and_the_sweeps_hold() {
        let request = RenderRequest {
            frames: Some(30),
            ..Default::default()
        };
        let plan = request.plan(&sweep(), Some(Format::Apng)).unwrap();
        let Product::Frames { animation, .. } = plan.product else {
            panic!("frames expected")
        };
        assert_eq!((plan.frames, animation.times.count), (30, 30));
        assert_eq!(animation.hold, 1.0);
    }

    #[test]
    fn misplaced_or_out_of_range_knobs_are_refused() {
        let scene = sweep();
        let refused = |request: RenderRequest, format| match request.plan(&scene, format) {
            Err(RequestError::Invalid(m)) => m,
            other => panic!("expected a refusal, got {other:?}"),
        };
        let m = refused(
            RenderRequest {
                still: Some(1.0),
                frames: Some(3),
                ..Default::default()
            },
            Some(Format::Png),
        );
        assert!(m.contains("--frames and --fps"), "{m}");
        let m = refused(
            RenderRequest {
                quality: Some(50),
                ..Default::default()
            },
            Some(Format::Gif),
        );
        assert!(m.contains("quality"), "{m}");
        let m = refused(
            RenderRequest {
                still: Some(1e9),
                ..Default::default()
            },
            Some(Format::Png),
        );
        assert!(m.contains("duration"), "{m}");
        let m = refused(
            RenderRequest {
                msaa: Some(2),
                spelling: Spelling::Query,
                ..Default::default()
            },
            None,
        );
        assert!(m.starts_with("msaa must be 1 or 4"), "{m}");
    }

    #[test]
    fn work_over_the_scenes_limits_is_over_budget_not_invalid() {
        let request = RenderRequest {
            frames: Some(2_000_000),
            ..Default::default()
        };
        let result = request.plan(&sweep(), Some(Format::Apng));
        assert!(matches!(result, Err(RequestError::OverBudget(m)) if m.contains("max_frames")));
    }
}
