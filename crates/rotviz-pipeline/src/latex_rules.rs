//! The rules of the `.tex` knobs (`poster`, `controls`, `steps`, and `loop` for LaTeX),
//! checked with the rest of a request's when it is planned.

use rotviz_core::scene::{FrameTimes, Scene};
use rotviz_output::Format;

use crate::knob::{Knob, RequestError};
use crate::plan::LatexOptions;

/// What a request asks that the `.tex` rules read.
pub(crate) struct TexAsked<'a> {
    pub poster: Option<f64>,
    pub controls: bool,
    pub steps: Option<&'a [f64]>,
    pub loops: Option<u64>,
    /// Whether `frames`, `fps` or `hold` is given.
    pub frames: bool,
    pub fps: bool,
    pub hold: bool,
    /// The scene's hold by default: a sweep's, which ends where it is worth seeing.
    pub default_hold: f64,
}

/// Most Beamer steps of one slide.
const MAX_STEPS: usize = 100;

/// The `.tex` knobs of `request` for a run of `times` of `scene` in `format`: refused where
/// they do not apply, and the animation's playing options for `.tex`.
pub(crate) fn plan_options(
    request: &TexAsked,
    scene: &Scene,
    times: &FrameTimes,
    format: Option<Format>,
) -> Result<Option<LatexOptions>, RequestError> {
    let tex = format == Some(Format::Tex);
    let for_tex = |knob: Knob, given: bool| {
        if given && !tex {
            return Err(RequestError::invalid(
                knob,
                None,
                "{0} is for .tex (LaTeX animations and Beamer steps); here it would change nothing",
            ));
        }
        Ok(())
    };
    for_tex(Knob::Poster, request.poster.is_some())?;
    for_tex(Knob::Controls, request.controls)?;
    for_tex(Knob::Steps, request.steps.is_some())?;
    if !tex {
        return Ok(None);
    }
    if let Some(steps) = request.steps {
        check_steps(request, scene, steps)?;
        return Ok(None);
    }
    let looped = match request.loops {
        None | Some(0) => true,
        Some(1) => false,
        Some(n) => {
            return Err(RequestError::invalid(
                Knob::Loop,
                Some(n.to_string()),
                format!(
                    "{{0}} {n}: a LaTeX animation plays once ({{0}} 1) or again and again ({{0}} 0)"
                ),
            ));
        }
    };
    let poster = match request.poster {
        Some(t) if !(t.is_finite() && (0.0..=scene.duration).contains(&t)) => {
            return Err(RequestError::invalid(
                Knob::Poster,
                Some(crate::knob::num(t)),
                format!(
                    "{{0}} {}: the time must be within the scene's duration, 0 to {} s",
                    crate::knob::num(t),
                    scene.duration
                ),
            ));
        }
        Some(t) => nearest_frame(times, t),
        None => default_poster(request.default_hold, times),
    };
    Ok(Some(LatexOptions {
        poster,
        controls: request.controls,
        looped,
    }))
}

/// A sweep ends where it is worth seeing (it holds its last frame); a motion that goes on is
/// shown halfway.
fn default_poster(default_hold: f64, times: &FrameTimes) -> u64 {
    if default_hold > 0.0 {
        times.count.saturating_sub(1)
    } else {
        times.count / 2
    }
}

fn nearest_frame(times: &FrameTimes, t: f64) -> u64 {
    (0..times.count)
        .min_by(|&a, &b| {
            (times.time(a) - t)
                .abs()
                .total_cmp(&(times.time(b) - t).abs())
        })
        .unwrap_or(0)
}

fn check_steps(request: &TexAsked, scene: &Scene, steps: &[f64]) -> Result<(), RequestError> {
    let alone = |other: Knob| {
        RequestError::of(
            crate::knob::Refusal::Invalid,
            vec![Knob::Steps, other],
            None,
            "{0} are the pages of a Beamer slide, each at its own time: {1} would change nothing",
        )
    };
    for (given, knob) in [
        (request.frames, Knob::Frames),
        (request.fps, Knob::Fps),
        (request.poster.is_some(), Knob::Poster),
        (request.controls, Knob::Controls),
        (request.loops.is_some(), Knob::Loop),
        (request.hold, Knob::Hold),
    ] {
        if given {
            return Err(alone(knob));
        }
    }
    let listed = steps
        .iter()
        .map(|&t| crate::knob::num(t))
        .collect::<Vec<_>>()
        .join(",");
    if steps.is_empty() || steps.len() > MAX_STEPS {
        return Err(RequestError::invalid(
            Knob::Steps,
            Some(listed),
            format!("{{0}} must list 1 to {MAX_STEPS} times, e.g. 0,1.5,3"),
        ));
    }
    if let Some(&t) = steps
        .iter()
        .find(|t| !(t.is_finite() && (0.0..=scene.duration).contains(*t)))
    {
        return Err(RequestError::invalid(
            Knob::Steps,
            Some(listed),
            format!(
                "{{0}}: {} is not within the scene's duration, 0 to {} s",
                crate::knob::num(t),
                scene.duration
            ),
        ));
    }
    Ok(())
}

/// The times of a `--steps` list, as the command line and Python give it: `0,1.5,3`.
pub(crate) fn parse_steps(text: &str) -> Result<Vec<f64>, RequestError> {
    text.split(',')
        .map(|part| {
            crate::knob::number(
                Knob::Steps,
                part,
                "a list of times in seconds, e.g. 0,1.5,3",
            )
        })
        .collect()
}
