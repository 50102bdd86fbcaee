//! Whether a viewpoint keeps the figure readable over the whole motion: no two labelled
//! directions drawn on top of each other, no angle arc seen edge-on. Used to warn about a
//! degenerate view and to choose one (`figure.view = "auto"`, or the front's automatic-view switch).

use glam::{DVec3, Vec2};

use super::build::{Figure, camera_for};
use super::layout::Screen;
use crate::dynamics::Motion;

/// Instants of the motion looked at.
const SAMPLES: usize = 24;
/// Labelled tips closer than this on the screen (pixels at 720p) are drawn on top of each other.
const CLOSE_PX: f32 = 12.0;
/// An arc whose plane's normal is within this of perpendicular to the view (|n·d|) is a line.
const EDGE_ON: f64 = 0.12;
/// Directions this close in space (radians, 8°) are one direction by construction (z₁ = z) or
/// by the physics (ω beside L in a near-axial spin), not by the view.
const SAME_DIRECTION: f64 = 0.14;
/// Two directions drawn within this angle of each other on the screen (radians) lie along one
/// line.
const ALONG_ONE_LINE: f32 = 0.04;

/// What is hard to read from a viewpoint, and where to look from instead.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewReport {
    /// One phrase per problem: "z′ and z lie within 4 px of each other at t = 5.9 s".
    pub problems: Vec<String>,
    /// A better azimuth and elevation (degrees), when one was searched for.
    pub suggestion: Option<(f64, f64)>,
}

/// The labelled tips and the drawn arcs of one instant, in space.
struct Instant_ {
    t: f64,
    tips: Vec<(String, DVec3)>,
    /// (name, unit normal of its plane).
    arcs: Vec<(&'static str, DVec3)>,
}

/// The instants from `start` to `end` looked at (one, for a still).
fn sample(figure: &Figure, motion: &Motion, (start, end): (f64, f64)) -> Vec<Instant_> {
    let count = if end > start { SAMPLES } else { 1 };
    let times: Vec<f64> = (0..count)
        .map(|k| start + (end - start) * k as f64 / (count.max(2) - 1) as f64)
        .collect();
    sample_at(figure, motion, &times)
}

/// The instants at `times`.
fn sample_at(figure: &Figure, motion: &Motion, times: &[f64]) -> Vec<Instant_> {
    // Directions only: a curve's or a surface's label marks a thing, not a direction.
    let things = figure.labels_of_things();
    times
        .iter()
        .map(|&t| {
            let frame = figure.frame(motion, t);
            let tips = frame
                .labels
                .iter()
                .filter(|l| !things.contains(&l.text))
                .map(|l| (l.text.clone(), l.anchor.as_dvec3()))
                .collect();
            Instant_ {
                t,
                tips,
                arcs: figure.arc_normals(motion, t),
            }
        })
        .collect()
}

/// How readable `figure`'s view is over `instants`: each instant's problems, by what they are,
/// and a readability value per instant.
/// One thing hard to read.
#[derive(Debug, Clone, PartialEq)]
enum Problem {
    OnTop(String, String),
    OneLine(String, String),
    EdgeOn(&'static str),
}

struct Score {
    /// (problem, instants it occurs at, first time).
    problems: Vec<(Problem, usize, f64)>,
    instants: usize,
    /// The instants with any problem at all.
    troubled: usize,
    /// The mean over the instants of each one's readability (higher is better).
    value: f64,
}

fn score(figure: &Figure, instants: &[Instant_]) -> Score {
    let frame = figure.frame_skeleton();
    let screen = Screen::new(&frame, figure.aspect() as f32);
    let toward_eye = (frame.camera.eye - frame.camera.target)
        .normalize()
        .as_dvec3();
    let origin = screen.project(glam::Vec3::ZERO);
    let mut problems: Vec<(Problem, usize, f64)> = Vec::new();
    let mut troubled = 0;
    let mut total = 0.0;
    for instant in instants {
        let mut here = false;
        let mut note = |what: Problem, t: f64| {
            here = true;
            match problems.iter_mut().find(|p| p.0 == what) {
                Some(p) => p.1 += 1,
                None => problems.push((what, 1, t)),
            }
        };
        let points: Vec<Option<Vec2>> = instant
            .tips
            .iter()
            .map(|(_, p)| screen.project(p.as_vec3()))
            .collect();
        // Up to 40 px apart, 0.25 rad apart on the screen, |n·d| up to 0.4 count.
        let (mut apart, mut spread, mut open) = (1.0f64, 1.0f64, 1.0f64);
        for i in 0..instant.tips.len() {
            for j in i + 1..instant.tips.len() {
                let (a, b) = (&instant.tips[i], &instant.tips[j]);
                // Nearly one direction in space: no viewpoint tells them apart.
                if a.1.angle_between(b.1) < SAME_DIRECTION || a.0 == b.0 {
                    continue;
                }
                let (Some(pa), Some(pb)) = (points[i], points[j]) else {
                    continue;
                };
                let d = (pa - pb).length();
                apart = apart.min(d as f64 / 40.0);
                if d < CLOSE_PX {
                    note(Problem::OnTop(a.0.clone(), b.0.clone()), instant.t);
                }
                // Both drawn from the origin: along one screen line?
                if let Some(o) = origin
                    && (pa - o).length() > 20.0
                    && (pb - o).length() > 20.0
                {
                    let angle = (pa - o).angle_to(pb - o).abs();
                    spread = spread.min(angle as f64 / 0.25);
                    if angle < ALONG_ONE_LINE && d >= CLOSE_PX {
                        note(Problem::OneLine(a.0.clone(), b.0.clone()), instant.t);
                    }
                }
            }
        }
        for (name, normal) in &instant.arcs {
            let facing = normal.dot(toward_eye).abs();
            open = open.min(facing / 0.4);
            if facing < EDGE_ON {
                note(Problem::EdgeOn(name), instant.t);
            }
        }
        troubled += usize::from(here);
        let (apart, spread, open) = (apart.min(1.0), spread.min(1.0), open.min(1.0));
        total += apart.min(spread).min(open) + 0.25 * (apart + spread + open);
    }
    Score {
        problems,
        instants: instants.len(),
        troubled,
        value: total / instants.len().max(1) as f64,
    }
}

/// Problems at a fifth of the instants or more are the view's; rarer ones are moments that
/// any view of a turning body passes through.
const PERSISTENT: f64 = 0.2;

impl Score {
    /// The persistent problems in words: arcs seen edge-on, then the directions drawn along
    /// one line (grouped: "z, z′ and θ"), then tips on top of each other.
    fn problems(&self) -> Vec<String> {
        let persistent: Vec<&(Problem, usize, f64)> = self
            .problems
            .iter()
            .filter(|(_, n, _)| *n as f64 >= PERSISTENT * self.instants as f64)
            .collect();
        let when = |n: usize, t: f64| {
            if self.instants == 1 {
                String::new()
            } else {
                let share = 100.0 * n as f64 / self.instants as f64;
                format!(" ({share:.0} % of the motion, from t = {t:.1} s)")
            }
        };
        let mut out = Vec::new();
        for (p, n, t) in &persistent {
            if let Problem::EdgeOn(name) = p {
                out.push(format!("the {name} arc is seen edge-on{}", when(*n, *t)));
            }
        }
        // Directions along one line, in groups that share a line.
        let mut groups: Vec<(Vec<String>, usize, f64)> = Vec::new();
        for (p, n, t) in &persistent {
            if let Problem::OneLine(a, b) = p {
                match groups
                    .iter_mut()
                    .find(|g| g.0.contains(a) || g.0.contains(b))
                {
                    Some(g) => {
                        for name in [a, b] {
                            if !g.0.contains(name) {
                                g.0.push(name.clone());
                            }
                        }
                        g.1 = g.1.max(*n);
                        g.2 = g.2.min(*t);
                    }
                    None => groups.push((vec![a.clone(), b.clone()], *n, *t)),
                }
            }
        }
        for (names, n, t) in groups {
            let (last, rest) = names.split_last().expect("two at least");
            out.push(format!(
                "{} and {last} are drawn along one line{}",
                rest.join(", "),
                when(n, t)
            ));
        }
        for (p, n, t) in &persistent {
            if let Problem::OnTop(a, b) = p {
                out.push(format!(
                    "{a} and {b} lie on top of each other{}",
                    when(*n, *t)
                ));
            }
        }
        out
    }

    fn value(&self) -> f64 {
        self.value
    }
}

impl Figure {
    /// What is hard to read from this figure's view between the times `span` (seconds; one
    /// instant for a still), with a better view when there are problems (and the camera is
    /// not placed by `figure.eye`).
    pub fn view_report(&self, motion: &Motion, span: (f64, f64)) -> ViewReport {
        // Side-by-side views: each is read in its own place, as its own camera sees it (one
        // view's x′ beside another's y′ is not a problem).
        if self.view_parts().next().is_some() {
            let problems = self
                .view_parts()
                .flat_map(|(figure, motion, caption)| {
                    let report = figure.view_report(motion, span);
                    report.problems.into_iter().map(move |p| match caption {
                        "" => p,
                        caption => format!("{p} in \"{caption}\""),
                    })
                })
                .collect();
            return ViewReport {
                problems,
                suggestion: None,
            };
        }
        let instants = sample(self, motion, span);
        let problems = score(self, &instants).problems();
        let suggestion = (!problems.is_empty() && self.spec().eye.is_none())
            .then(|| best_view(self, &instants))
            .flatten();
        ViewReport {
            problems,
            suggestion,
        }
    }

    /// The most readable azimuth and elevation between the times `span` (degrees; one
    /// instant for a still), near the figure's own when that is as good. Over a motion the
    /// instants looked at include its quarters, where a figure is most often stilled.
    pub fn auto_view(&self, motion: &Motion, span: (f64, f64)) -> (f64, f64) {
        let (start, end) = span;
        let mut instants = sample(self, motion, span);
        if end > start {
            let quarters = [0.25, 0.5, 0.75].map(|q| start + q * (end - start));
            instants.extend(sample_at(self, motion, &quarters));
        }
        best_view(self, &instants).unwrap_or((self.spec().azimuth_deg, self.spec().elevation_deg))
    }
}

/// A grid search over azimuth (every 10°) and elevation (−10° … 60°, every 5°): the view
/// with the fewest instants that have any problem (a pair of directions on one line, body
/// axis on space axis included, or an arc edge-on), then the most readable, preferring views
/// near the default (28°, 20°) among equally readable ones.
fn best_view(figure: &Figure, instants: &[Instant_]) -> Option<(f64, f64)> {
    let mut best: Option<(usize, f64, f64, f64)> = None;
    for az in (0..36).map(|k| k as f64 * 10.0) {
        for el in (0..15).map(|k| -10.0 + k as f64 * 5.0) {
            let mut spec = figure.spec().clone();
            spec.azimuth_deg = az;
            spec.elevation_deg = el;
            let candidate =
                figure.with_camera(camera_for(&spec, figure.space_axis(), figure.aspect()));
            let near_default = {
                let daz = ((az - 28.0 + 540.0) % 360.0 - 180.0).abs() / 180.0;
                let del = (el - 20.0).abs() / 70.0;
                0.05 * (daz + del)
            };
            let score = score(&candidate, instants);
            let value = score.value() - near_default;
            if best.is_none_or(|b| score.troubled < b.0 || (score.troubled == b.0 && value > b.1)) {
                best = Some((score.troubled, value, az, el));
            }
        }
    }
    best.map(|(_, _, az, el)| (az, el))
}
