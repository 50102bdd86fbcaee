//! What a caller asks of a scene besides the scene itself — the command line's flags, the
//! service's query — checked once, the same way for both, into a [`Plan`] the job runs.

use crate::job::{AnimationOptions, Product, SHEET_GUTTER, VectorOptions, default_hold};
use rotviz_core::scene::{FrameTimes, MAX_IMAGE_SIDE, Scene};
use rotviz_output::{DEFAULT_QUALITY, Format};

/// The knobs of one render. `None` takes the scene's own setting or the default.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RenderRequest {
    /// One frame at this time (seconds).
    pub still: Option<f64>,
    /// A contact sheet of COLS×ROWS tiles instead.
    pub sheet: Option<[u32; 2]>,
    /// Frames spanning the duration (animations and sequences).
    pub frames: Option<u64>,
    /// Frames per second (animations and sequences).
    pub fps: Option<f64>,
    /// The image (or a sheet's tile) size.
    pub size: Option<[u32; 2]>,
    /// Multiplies the size, keeping the figure (a device-pixel ratio).
    pub scale: Option<f64>,
    /// Seconds the last frame of an animation is held.
    pub hold: Option<f64>,
    /// Plays of an APNG or GIF; 0 or `None` loops forever.
    pub loops: Option<u16>,
    /// Video quality 0–100.
    pub quality: Option<u8>,
    /// SVG and PDF: glyph outlines instead of text.
    pub text_as_paths: bool,
    /// Samples per pixel, 1 or 4.
    pub msaa: Option<u32>,
    /// How messages name the knobs.
    pub spelling: Spelling,
}

/// How a request's knobs are named in its messages: `--hold` on the command line, `hold` in
/// a service's query.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Spelling {
    #[default]
    Flags,
    Query,
}

/// Why a request cannot be run: a value that makes no sense, or work over a limit.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RequestError {
    #[error("{0}")]
    Invalid(String),
    /// Well formed, but more work than the scene's limits allow.
    #[error("{0}")]
    OverBudget(String),
}

/// A checked request: what to draw, at which size, with which samples.
#[derive(Debug, Clone)]
pub struct Plan {
    pub product: Product,
    /// The image size (a sheet's tile size for sheets).
    pub size: [u32; 2],
    /// Frames drawn: 1 for a still, the tiles of a sheet, the sequence's otherwise.
    pub frames: u64,
    /// Samples per pixel asked for (the request's, else the scene's), `None` to let the
    /// renderer choose.
    pub samples: Option<u32>,
    pub vector: VectorOptions,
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
                    "{} must be a positive number, got {f}",
                    knob("fps")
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
            RequestError::OverBudget(format!("{}: {}", scene.origin, over.message))
        })?;
        if let Some(t) = self.still
            && !(t.is_finite() && (0.0..=scene.duration).contains(&t))
        {
            return Err(invalid(format!(
                "{} {t}: the time must be within the scene's duration, 0 to {} s",
                knob("still"),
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
        let product = match (self.still, self.sheet) {
            (Some(t), _) => Product::Still(t),
            (None, Some(grid)) => Product::Sheet(grid),
            (None, None) => Product::Frames {
                resume: false,
                shard: None,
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
        Ok(Plan {
            product,
            size,
            frames,
            samples: self.msaa.or(scene.figure.msaa_request()),
            vector: VectorOptions {
                text_as_paths: self.text_as_paths,
            },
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
        return Err(format!("{knob} must be above 0 and at most 8, got {s}"));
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

/// The last frame's hold of an animation: 0 to an hour. `name` is the knob as the caller spells it.
pub fn check_hold(seconds: f64, name: &str) -> Result<(), String> {
    if seconds.is_finite() && (0.0..=3600.0).contains(&seconds) {
        Ok(())
    } else {
        Err(format!(
            "{name} must be between 0 and 3600 seconds, got {seconds}"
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
