//! Time series beside the view (`[figure.panels]`) and alone (`rotviz plot`): ω in body axes,
//! the energy and |L| over their starting values, the Euler angles, the Euler parameters. Drawn
//! as flat lines and text in the same [`Frame`], so the raster and vector backends both draw
//! them: axes, ticks, tick labels, a title with a legend, the curve traced so far over the
//! whole curve faint, and a cursor at the frame's time.

use super::REFERENCE_HEIGHT;
use glam::Vec3;

use super::GimbalAngles;
use super::frame::{Caption, Color, Dash, Hidden, Line, Typeface};
use crate::dynamics::Motion;
use crate::rotation::{Convention, EulerParameters, Gimbal};
use crate::scene::{PanelPosition, PanelSpec, Series};

/// Font size of tick labels and legends, pixels at 720 lines.
const TEXT: f32 = 14.0;
/// Font size of a panel's title.
const TITLE: f32 = 16.0;

/// The colours the panels draw in: the theme's axis hues, ink, L's colour, and whether
/// curves must be told apart by dashes (the print theme's greys).
#[derive(Debug, Clone, Copy)]
pub(crate) struct PanelColors {
    pub axes: [Color; 3],
    pub ink: Color,
    pub momentum: Color,
    pub dashed: bool,
}

#[derive(Debug, Clone)]
struct Curve {
    name: String,
    color: Color,
    values: Vec<f64>,
}

#[derive(Debug, Clone)]
struct Plot {
    title: &'static str,
    curves: Vec<Curve>,
    /// The value axis: from, to, and the ticks between (inclusive).
    low: f64,
    high: f64,
    ticks: Vec<f64>,
    decimals: usize,
}

/// The sampled series of a run, ready to draw at any instant.
#[derive(Debug, Clone)]
pub(crate) struct Panels {
    position: PanelPosition,
    size: f64,
    times: Vec<f64>,
    plots: Vec<Plot>,
    colors: PanelColors,
    time_ticks: Vec<f64>,
    time_decimals: usize,
}

/// A rectangle in pixels at 720 lines: left, top, right, bottom.
type Area = [f32; 4];

impl Panels {
    /// Samples the series of `spec` for `motion` over [0, duration]; the gimbal's rates in
    /// the angles of `gimbal` (the scene's `[figure.gimbal]`), else z-x-z.
    pub fn new(
        spec: &PanelSpec,
        motion: &Motion,
        duration: f64,
        is_heavy_top: bool,
        colors: PanelColors,
        gimbal: Option<&GimbalAngles>,
    ) -> Self {
        // Enough samples that a curve looks smooth and that the Euler parameters, whose sign
        // is carried from sample to sample, never jump by a half-turn between two.
        let count = ((duration * 60.0).ceil() as usize).clamp(240, 4000);
        let times: Vec<f64> = (0..=count)
            .map(|k| duration * k as f64 / count as f64)
            .collect();
        let states: Vec<_> = times.iter().map(|&t| motion.state(t)).collect();
        let rates = spec.series.contains(&Series::EulerRates).then(|| {
            let textbook;
            let angles = match gimbal {
                Some(angles) => angles,
                None => {
                    textbook =
                        GimbalAngles::new(Gimbal::new(Convention::TEXTBOOK), motion, duration);
                    &textbook
                }
            };
            GimbalRates::new(angles, motion, &states)
        });
        let plots = spec
            .series
            .iter()
            .map(|s| {
                let torqued = matches!(motion, Motion::RigidBody(_));
                let sampled = Sampled {
                    states: &states,
                    rates: rates.as_ref(),
                };
                plot_of(*s, &sampled, is_heavy_top || torqued, torqued, &colors)
            })
            .collect();
        let (time_ticks, time_decimals) = nice_ticks(0.0, duration.max(1e-9), 5);
        Panels {
            position: spec.position,
            size: spec.size,
            times,
            plots,
            colors,
            time_ticks: time_ticks
                .into_iter()
                .filter(|&t| t <= duration * (1.0 + 1e-9))
                .collect(),
            time_decimals,
        }
    }

    /// The panels' part of an image `width` pixels wide at 720 lines (720 · aspect).
    pub fn area(&self, width: f32) -> Area {
        let f = self.size as f32;
        match self.position {
            PanelPosition::Right => [width * (1.0 - f), 0.0, width, REFERENCE_HEIGHT],
            PanelPosition::Below => [0.0, REFERENCE_HEIGHT * (1.0 - f), width, REFERENCE_HEIGHT],
        }
    }

    /// Draws the panels into `area` at time t (each curve traced to t and a cursor there), or
    /// whole where t is `None`: lines into `overlay`, text into `captions`.
    #[allow(clippy::too_many_arguments)]
    pub fn draw(
        &self,
        t: Option<f64>,
        area: Area,
        height: u32,
        typeface: Typeface,
        overlay: &mut Vec<Line>,
        captions: &mut Vec<Caption>,
    ) {
        let n = self.plots.len() as f32;
        let stacked = self.stacked();
        let [x0, y0, x1, y1] = area;
        for (i, plot) in self.plots.iter().enumerate() {
            let k = i as f32;
            let cell = if stacked {
                let h = (y1 - y0) / n;
                [x0, y0 + k * h, x1, y0 + (k + 1.0) * h]
            } else {
                let w = (x1 - x0) / n;
                [x0 + k * w, y0, x0 + (k + 1.0) * w, y1]
            };
            let last = !stacked || i + 1 == self.plots.len();
            self.draw_plot(plot, t, cell, height, last, typeface, overlay, captions);
        }
    }

    /// Stacked (one above another) beside the view, side by side below it.
    fn stacked(&self) -> bool {
        self.position == PanelPosition::Right
    }

    #[allow(clippy::too_many_arguments)]
    fn draw_plot(
        &self,
        plot: &Plot,
        t: Option<f64>,
        cell: Area,
        height: u32,
        bottom: bool,
        typeface: Typeface,
        overlay: &mut Vec<Line>,
        captions: &mut Vec<Caption>,
    ) {
        // Small images draw text at no less than 8 pixels: the layout grows with it.
        let k = (8.0 / (TEXT * height as f32 / REFERENCE_HEIGHT)).max(1.0);
        let text_size = TEXT * k;
        let [cx0, cy0, cx1, cy1] = cell;
        let tick_width = plot
            .ticks
            .iter()
            .map(|v| text_width(&format_tick(*v, plot.decimals), typeface, text_size))
            .fold(0.0f32, f32::max);
        // The legend goes on the title's line where it fits, else on the line beneath.
        let title_width = text_width(plot.title, typeface, TITLE * k);
        let legend_width: f32 = plot
            .curves
            .iter()
            .map(|c| (21.0 + 16.0) * k + text_width(&c.name, typeface, text_size))
            .sum();
        let left = cx0 + tick_width + 18.0 * k;
        let right = cx1 - 28.0 * k;
        let one_line = title_width + 20.0 * k + legend_width <= right - left;
        let rect = [
            left,
            cy0 + k * if one_line { 30.0 } else { 48.0 },
            right,
            cy1 - k * if bottom { 50.0 } else { 34.0 },
        ];
        let [px0, py0, px1, py1] = rect;
        if px1 - px0 < 20.0 || py1 - py0 < 20.0 {
            return;
        }
        let mut painter = PlotPainter {
            panels: self,
            plot,
            k,
            text_size,
            typeface,
            rect,
            duration: *self.times.last().unwrap_or(&1.0),
            overlay,
            captions,
        };
        let ink = self.colors.ink;
        painter.text(plot.title.into(), px0, cy0 + 6.0 * k, TITLE * k, ink);
        let legend_at = if one_line {
            [px0 + title_width + 20.0 * k, cy0 + 16.0 * k]
        } else {
            [px0, cy0 + 34.0 * k]
        };
        painter.legend(legend_at);
        painter.axes(bottom);
        painter.curves(t);
    }

    /// Curves after the first are dashed where colour cannot tell them apart.
    fn dash(&self, j: usize) -> Option<Dash> {
        let patterns = [
            None,
            Some(Dash { on: 8.0, off: 4.0 }),
            Some(Dash { on: 2.5, off: 3.5 }),
            Some(Dash { on: 10.0, off: 3.0 }),
        ];
        if self.colors.dashed {
            patterns[j % patterns.len()]
        } else {
            None
        }
    }
}

/// The series' title, its curves over the states, and the least span of values its axis
/// shows (so that a constant reads as constant, not as noise magnified).
fn series_curves(
    series: Series,
    sampled: &Sampled,
    is_heavy_top: bool,
    torqued: bool,
    colors: &PanelColors,
) -> (&'static str, Vec<Curve>, f64) {
    let states = sampled.states;
    let [x, y, z] = colors.axes;
    let curve = |name: &str, color: Color, values: Vec<f64>| Curve {
        name: name.into(),
        color,
        values,
    };
    match series {
        Series::Omega => {
            let of = |i: usize| states.iter().map(|s| s.omega[i]).collect::<Vec<_>>();
            (
                "ω in body axes (rad/s)",
                vec![
                    curve("ω₁", x, of(0)),
                    curve("ω₂", y, of(1)),
                    curve("ω₃", z, of(2)),
                ],
                1e-3,
            )
        }
        Series::Energy => {
            let energy: Vec<f64> = states.iter().map(|s| s.energy).collect();
            let momentum: Vec<f64> = states.iter().map(|s| s.angular_momentum.length()).collect();
            let (e, mut e_name) = relative(&energy, if is_heavy_top { "E" } else { "T" });
            let (l, mut l_name) = relative(&momentum, "|L|");
            if torqued {
                // Torques change both: a "drift" would read as the integrator's error.
                for name in [&mut e_name, &mut l_name] {
                    *name = name.replace("  drift ", "  change ");
                }
            }
            (
                if torqued {
                    "E and |L| (torques act)"
                } else {
                    "conserved quantities"
                },
                vec![
                    curve(&e_name, colors.ink, e),
                    curve(&l_name, colors.momentum, l),
                ],
                0.1,
            )
        }
        Series::Euler => {
            let angle = |i: usize, unwrap: bool| {
                let mut out: Vec<f64> = Vec::with_capacity(states.len());
                for s in states {
                    let mut v = s.euler.to_array()[i].to_degrees();
                    if unwrap && let Some(&last) = out.last() {
                        v += 360.0 * ((last - v) / 360.0).round();
                    }
                    out.push(v);
                }
                out
            };
            (
                "Euler angles (degrees)",
                vec![
                    curve("φ", z, angle(0, true)),
                    curve("θ", x, angle(1, false)),
                    curve("ψ", y, angle(2, true)),
                ],
                10.0,
            )
        }
        Series::EulerParameters => {
            let e = carried_parameters(states);
            let of = |i: usize| e.iter().map(|e| e[i]).collect::<Vec<_>>();
            (
                "Euler parameters",
                vec![
                    curve("e₀", colors.ink, of(0)),
                    curve("e₁", x, of(1)),
                    curve("e₂", y, of(2)),
                    curve("e₃", z, of(3)),
                ],
                0.2,
            )
        }
        Series::CayleyKlein => {
            let ck: Vec<_> = carried_parameters(states)
                .into_iter()
                .map(|[e0, e1, e2, e3]| {
                    crate::rotation::CayleyKlein::from_euler_parameters(EulerParameters {
                        e0,
                        e1,
                        e2,
                        e3,
                    })
                })
                .collect();
            let of = |f: fn(&crate::rotation::CayleyKlein) -> f64| ck.iter().map(f).collect();
            (
                "Cayley–Klein α, β",
                vec![
                    curve("Re α", colors.ink, of(|c| c.alpha.re)),
                    curve("Im α", z, of(|c| c.alpha.im)),
                    curve("Re β", y, of(|c| c.beta.re)),
                    curve("Im β", x, of(|c| c.beta.im)),
                ],
                0.2,
            )
        }
        Series::EulerRates => rates_curves(sampled, colors),
    }
}

/// The gimbal's rates beside |ω|. Near gimbal lock the rates grow without bound: the axis
/// shows up to three times the largest |ω|, and a rate beyond runs along its edge.
fn rates_curves(sampled: &Sampled, colors: &PanelColors) -> (&'static str, Vec<Curve>, f64) {
    let [x, y, z] = colors.axes;
    let rates = sampled
        .rates
        .expect("the rates are sampled where the series is asked for");
    let omega: Vec<f64> = sampled.states.iter().map(|s| s.omega.length()).collect();
    let cap = 3.0 * omega.iter().fold(0.0f64, |m, w| m.max(*w)).max(1e-6);
    let of =
        |i: usize| -> Vec<f64> { rates.values.iter().map(|r| r[i].clamp(-cap, cap)).collect() };
    let curve = |name: &str, color: Color, values: Vec<f64>| Curve {
        name: name.into(),
        color,
        values,
    };
    let [a, b, c] = rates.names;
    (
        "angle rates, |ω| (rad/s)",
        vec![
            curve(a, z, of(0)),
            curve(b, x, of(1)),
            curve(c, y, of(2)),
            curve("|ω|", colors.ink, omega),
        ],
        0.1,
    )
}

/// What the panels sample once: the states, and the gimbal's rates where a panel shows them.
struct Sampled<'a> {
    states: &'a [crate::dynamics::State],
    rates: Option<&'a GimbalRates>,
}

/// The rates of the gimbal's angles at each sample, and their names.
#[derive(Debug, Clone)]
struct GimbalRates {
    names: [&'static str; 3],
    values: Vec<[f64; 3]>,
}

impl GimbalRates {
    /// From ω and the angles (ω = α̇₁ a₁ + α̇₂ a₂ + α̇₃ a₃ over the axles, solved); at gimbal
    /// lock itself, where that has no single answer, the angles' own rate between the samples
    /// either side (they run on continuously there).
    fn new(angles: &GimbalAngles, motion: &Motion, states: &[crate::dynamics::State]) -> Self {
        let gimbal = angles.gimbal();
        let at: Vec<_> = states
            .iter()
            .map(|s| angles.at(motion, s.t, s.orientation))
            .collect();
        let values = states
            .iter()
            .enumerate()
            .map(|(k, s)| {
                let omega_space = s.orientation.transpose() * s.omega;
                match gimbal.rates(at[k], omega_space) {
                    Some(r) if gimbal.from_lock(at[k]) > 1e-9 => r.to_array(),
                    _ => {
                        let (i, j) = (k.saturating_sub(1), (k + 1).min(states.len() - 1));
                        let dt = states[j].t - states[i].t;
                        let (a, b) = (at[i].to_array(), at[j].to_array());
                        std::array::from_fn(|n| if dt > 0.0 { (b[n] - a[n]) / dt } else { 0.0 })
                    }
                }
            })
            .collect();
        let [a, b, c] = gimbal.angle_names();
        // The title says these are rates: yaw, pitch and roll keep their names.
        let dotted = |name: &'static str| match name {
            "φ" => "φ̇",
            "θ" => "θ̇",
            "ψ" => "ψ̇",
            other => other,
        };
        GimbalRates {
            names: [dotted(a), dotted(b), dotted(c)],
            values,
        }
    }
}

/// The value axis's range: the curves' with a little room, at least `least_span` wide; ±1.1
/// for the parameters bounded by 1.
fn value_range(series: Series, curves: &[Curve], least_span: f64) -> (f64, f64) {
    let (mut low, mut high) = curves
        .iter()
        .flat_map(|c| c.values.iter().copied())
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !(low.is_finite() && high.is_finite()) {
        (low, high) = (-1.0, 1.0);
    }
    if high - low < least_span {
        let mid = 0.5 * (low + high);
        (low, high) = (mid - 0.5 * least_span, mid + 0.5 * least_span);
    } else {
        // A little room, so that no curve runs along the frame.
        let pad = 0.04 * (high - low);
        (low, high) = (low - pad, high + pad);
    }
    if matches!(series, Series::EulerParameters | Series::CayleyKlein) {
        // Bounded by 1 in size: the same axis for every motion.
        (low, high) = (-1.1, 1.1);
    }
    (low, high)
}

fn plot_of(
    series: Series,
    sampled: &Sampled,
    is_heavy_top: bool,
    torqued: bool,
    colors: &PanelColors,
) -> Plot {
    let (title, curves, least_span) = series_curves(series, sampled, is_heavy_top, torqued, colors);
    let (low, high) = value_range(series, &curves, least_span);
    let (ticks, decimals) = nice_ticks(low, high, 4);
    let span = high - low;
    let ticks = ticks
        .into_iter()
        .filter(|v| (low - 1e-9 * span..=high + 1e-9 * span).contains(v))
        .collect();
    Plot {
        title,
        curves,
        low,
        high,
        ticks,
        decimals,
    }
}

/// The Euler parameters of each state, each on the side of the double cover the one before is
/// on: the path the motion traces in SU(2), so that a turn of 2π ends at −1.
fn carried_parameters(states: &[crate::dynamics::State]) -> Vec<[f64; 4]> {
    let mut params: Vec<[f64; 4]> = Vec::with_capacity(states.len());
    for s in states {
        let mut e = EulerParameters::from_matrix(s.orientation).to_array();
        match params.last() {
            Some(last) if dot4(last, &e) < 0.0 => e = e.map(|c| -c),
            None if e[0] < 0.0 => e = e.map(|c| -c),
            _ => {}
        }
        params.push(e);
    }
    params
}

fn dot4(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Values over their value at t = 0 (over their largest where that is 0), named so, with the
/// largest relative drift from 1 in the name.
fn relative(values: &[f64], name: &str) -> (Vec<f64>, String) {
    let first = values.first().copied().unwrap_or(0.0);
    let largest = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let (reference, over) = if first.abs() > 1e-12 * largest {
        (first, format!("{name}/{name}₀"))
    } else {
        (largest.max(f64::MIN_POSITIVE), format!("{name}/max"))
    };
    let out: Vec<f64> = values.iter().map(|v| v / reference).collect();
    let drift = out.iter().fold(0.0f64, |m, v| m.max((v - 1.0).abs()));
    let drift = if drift == 0.0 {
        "0".to_string()
    } else {
        format!("{drift:.1e}")
    };
    (out, format!("{over}  drift {drift}"))
}

/// About `count` round ticks covering [low, high], and the decimals they need.
fn nice_ticks(low: f64, high: f64, count: usize) -> (Vec<f64>, usize) {
    let span = (high - low).max(1e-300);
    let raw = span / count.max(1) as f64;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|s| *s >= raw * (1.0 - 1e-9))
        .unwrap_or(10.0 * magnitude);
    let first = (low / step + 1e-9).floor() * step;
    let mut ticks = Vec::new();
    let mut k = 0;
    loop {
        let v = first + step * k as f64;
        ticks.push(if v.abs() < step * 1e-9 { 0.0 } else { v });
        if v >= high - step * 1e-9 || k > 50 {
            break;
        }
        k += 1;
    }
    // 2.5 × 10ᵏ needs one digit more than its magnitude.
    let decimals =
        -(step.log10().floor() as i32) + i32::from((step / magnitude - 2.5).abs() < 1e-9);
    (ticks, decimals.clamp(0, 12) as usize)
}

fn format_tick(v: f64, decimals: usize) -> String {
    // A typographic minus, as in print.
    format!("{v:.decimals$}").replace('-', "−")
}

/// A line of text's width in pixels at `size`.
fn text_width(text: &str, typeface: Typeface, size: f32) -> f32 {
    super::layout::text_advance(text, typeface) * size
}

/// One plot being drawn: its scale `k` (text grows on small images), the plotting rectangle
/// and where its lines and captions go.
struct PlotPainter<'a> {
    panels: &'a Panels,
    plot: &'a Plot,
    k: f32,
    text_size: f32,
    typeface: Typeface,
    /// The plotting area, [x0, y0, x1, y1] in pixels.
    rect: Area,
    /// The time the plot's x axis ends at.
    duration: f64,
    overlay: &'a mut Vec<Line>,
    captions: &'a mut Vec<Caption>,
}

impl PlotPainter<'_> {
    fn x_of(&self, time: f64) -> f32 {
        let [px0, _, px1, _] = self.rect;
        px0 + (px1 - px0) * (time / self.duration.max(1e-12)) as f32
    }

    fn y_of(&self, v: f64) -> f32 {
        let [_, py0, _, py1] = self.rect;
        let f = ((v - self.plot.low) / (self.plot.high - self.plot.low)).clamp(0.0, 1.0) as f32;
        py1 - (py1 - py0) * f
    }

    /// A flat line through `points` (pixels).
    fn line(&mut self, points: Vec<[f32; 2]>, color: Color, width: f32, dash: Option<Dash>) {
        self.overlay.push(Line {
            points: points
                .into_iter()
                .map(|[x, y]| Vec3::new(x, y, 0.0))
                .collect(),
            color,
            width,
            dash,
            hidden: Hidden::Shown,
            arrow: None,
        });
    }

    fn text(&mut self, text: String, x: f32, y: f32, size: f32, color: Color) {
        self.captions.push(Caption {
            text,
            position: [x, y],
            color,
            size,
        });
    }

    /// Each curve's swatch and name, in a row from `at`.
    fn legend(&mut self, at: [f32; 2]) {
        let (k, text_size) = (self.k, self.text_size);
        let [mut x, y] = at;
        for (j, curve) in self.plot.curves.iter().enumerate() {
            let dash = self.panels.dash(j);
            self.line(vec![[x, y], [x + 16.0 * k, y]], curve.color, 2.4, dash);
            self.text(
                curve.name.clone(),
                x + 21.0 * k,
                y - 9.0 * k,
                text_size,
                curve.color,
            );
            x += (21.0 + 16.0) * k + text_width(&curve.name, self.typeface, text_size);
        }
    }

    /// Grid lines at the value ticks, the time ticks (and, on the bottom plot, the unit), then
    /// the frame.
    fn axes(&mut self, bottom: bool) {
        let (k, text_size, typeface) = (self.k, self.text_size, self.typeface);
        let [px0, py0, px1, py1] = self.rect;
        let ink = self.panels.colors.ink;
        for &v in &self.plot.ticks {
            let y = self.y_of(v);
            self.line(vec![[px0, y], [px1, y]], ink.with_alpha(0.12), 1.0, None);
            self.line(vec![[px0 - 5.0 * k, y], [px0, y]], ink, 1.2, None);
            let label = format_tick(v, self.plot.decimals);
            let w = text_width(&label, typeface, text_size);
            self.text(label, px0 - 8.0 * k - w, y - 9.0 * k, text_size, ink);
        }
        for &time in &self.panels.time_ticks {
            let x = self.x_of(time);
            self.line(vec![[x, py1], [x, py1 + 5.0 * k]], ink, 1.2, None);
            let label = format_tick(time, self.panels.time_decimals);
            let w = text_width(&label, typeface, text_size);
            self.text(label, x - 0.5 * w, py1 + 8.0 * k, text_size, ink);
        }
        if bottom {
            let unit = "t / s";
            let w = text_width(unit, typeface, text_size);
            self.text(unit.into(), px1 - w, py1 + 26.0 * k, text_size, ink);
        }
        self.line(
            vec![[px0, py0], [px1, py0], [px1, py1], [px0, py1], [px0, py0]],
            ink,
            1.2,
            None,
        );
    }

    /// Each curve whole and faint, then traced to `t` with a cursor there; without `t`, each
    /// curve whole.
    fn curves(&mut self, t: Option<f64>) {
        let (t, cursor) = match t {
            Some(t) => (t, true),
            None => (self.duration, false),
        };
        let times = &self.panels.times;
        let traced = times.partition_point(|&s| s <= t);
        for (j, curve) in self.plot.curves.iter().enumerate() {
            let points = |upto: usize| -> Vec<[f32; 2]> {
                times[..upto]
                    .iter()
                    .zip(&curve.values)
                    .map(|(&s, &v)| [self.x_of(s), self.y_of(v)])
                    .collect()
            };
            let dash = self.panels.dash(j);
            let all = cursor.then(|| points(times.len()));
            let mut now = points(traced);
            if traced < times.len() && traced > 0 {
                // The last piece ends at t exactly.
                let (a, b) = (traced - 1, traced);
                let f = (t - times[a]) / (times[b] - times[a]);
                let v = curve.values[a] + (curve.values[b] - curve.values[a]) * f;
                now.push([self.x_of(t), self.y_of(v)]);
            }
            if let Some(all) = all {
                self.line(all, curve.color.with_alpha(0.28), 1.6, dash);
            }
            if now.len() >= 2 {
                self.line(now, curve.color, 2.4, dash);
            }
        }
        if cursor {
            let [_, py0, _, py1] = self.rect;
            let x = self.x_of(t.clamp(0.0, self.duration));
            let ink = self.panels.colors.ink;
            self.line(vec![[x, py0], [x, py1]], ink.with_alpha(0.55), 1.2, None);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        let (t, d) = nice_ticks(0.0, 10.0, 5);
        assert_eq!(t, vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!(d, 0);
        let (t, d) = nice_ticks(-0.93, 0.97, 4);
        assert_eq!(d, 1);
        assert!(t[0] <= -0.93 && *t.last().unwrap() >= 0.97);
        assert!(t.contains(&0.0));
        let (_, d) = nice_ticks(0.95, 1.05, 4);
        assert_eq!(d, 3, "steps of 0.025");
        assert_eq!(format_tick(-0.5, 1), "−0.5");
    }

    fn colors() -> PanelColors {
        PanelColors {
            axes: [Color::WHITE; 3],
            ink: Color::WHITE,
            momentum: Color::WHITE,
            dashed: false,
        }
    }

    fn panels_of(preset: &str, series: &[Series]) -> (Panels, crate::scene::Scene) {
        let scene = crate::scene::preset(preset).unwrap();
        let motion = scene.build_motion().unwrap();
        let spec = PanelSpec {
            series: series.to_vec(),
            position: PanelPosition::Right,
            size: 0.4,
        };
        let p = Panels::new(&spec, &motion, scene.duration, false, colors(), None);
        (p, scene)
    }

    /// The chapter's Cayley–Klein point: a turn of 2π brings the box back but changes the sign
    /// of every Euler parameter; 4π brings both back.
    #[test]
    fn the_euler_parameters_change_sign_over_one_turn_and_return_over_two() {
        let (p, scene) = panels_of("spinor-turn", &[Series::EulerParameters]);
        let motion = scene.build_motion().unwrap();
        let at = |t: f64| {
            let k = p.times.iter().position(|&s| (s - t).abs() < 1e-9).unwrap();
            p.plots[0]
                .curves
                .iter()
                .map(|c| c.values[k])
                .collect::<Vec<_>>()
        };
        let identity = |t: f64| {
            let d = motion.orientation(t) - glam::DMat3::IDENTITY;
            [d.x_axis, d.y_axis, d.z_axis]
                .iter()
                .map(|c| c.abs().max_element())
                .fold(0.0, f64::max)
        };
        assert!(
            identity(4.0) < 1e-12 && identity(8.0) < 1e-12,
            "the box is back"
        );
        let (start, one, two) = (at(0.0), at(4.0), at(8.0));
        assert!((start[0] - 1.0).abs() < 1e-12);
        assert!((one[0] + 1.0).abs() < 1e-12, "e₀ at 2π: {one:?}");
        assert!((two[0] - 1.0).abs() < 1e-12, "e₀ at 4π: {two:?}");
        // e₀ = cos(χ/2) all along.
        for (k, &t) in p.times.iter().enumerate() {
            let chi = std::f64::consts::FRAC_PI_2 * t;
            assert!((p.plots[0].curves[0].values[k] - (0.5 * chi).cos()).abs() < 1e-12);
        }
        // The Cayley–Klein α = e₀ + i e₃ goes round the unit circle once in 4π: −1 at 2π.
        let (ck, _) = panels_of("spinor-turn", &[Series::CayleyKlein]);
        let k = |t: f64| ck.times.iter().position(|&s| (s - t).abs() < 1e-9).unwrap();
        let alpha = |t: f64| {
            (
                ck.plots[0].curves[0].values[k(t)],
                ck.plots[0].curves[1].values[k(t)],
            )
        };
        let (re, im) = alpha(4.0);
        assert!(
            (re + 1.0).abs() < 1e-12 && im.abs() < 1e-12,
            "α at 2π: {re} {im}"
        );
        let (re, im) = alpha(2.0);
        assert!(
            re.abs() < 1e-12 && (im.abs() - 1.0).abs() < 1e-12,
            "α at π: {re} {im}"
        );
        // β = 0 for a turn about z.
        assert!(
            ck.plots[0].curves[2..]
                .iter()
                .all(|c| c.values.iter().all(|v| v.abs() < 1e-12))
        );
    }

    #[test]
    fn torque_free_motion_conserves_energy_and_momentum_to_rounding_in_the_plot() {
        for preset in ["ex14-symmetric-box", "tennis-racket", "poinsot"] {
            let (p, _) = panels_of(preset, &[Series::Energy]);
            for curve in &p.plots[0].curves {
                let drift = curve
                    .values
                    .iter()
                    .fold(0.0f64, |m, v| m.max((v - 1.0).abs()));
                assert!(drift < 1e-13, "{preset}: {} drifts {drift:e}", curve.name);
            }
        }
    }

    #[test]
    fn the_gimbal_rates_are_the_angles_own_rates() {
        // ω solved on the axles against finite differences of the angles the rings show, in
        // both presets' conventions, away from the lock (where the differences cannot follow).
        for name in ["gimbal-lock", "aircraft-gimbal"] {
            let scene = crate::scene::preset(name).unwrap();
            let motion = scene.build_motion().unwrap();
            let convention = scene.figure.gimbal.as_ref().unwrap().convention;
            let angles = GimbalAngles::new(Gimbal::new(convention), &motion, scene.duration);
            let states: Vec<_> = (0..=400)
                .map(|k| motion.state(scene.duration * (0.05 + 0.9 * k as f64 / 400.0)))
                .collect();
            let rates = GimbalRates::new(&angles, &motion, &states);
            let mut checked = 0;
            for (s, r) in states.iter().zip(&rates.values) {
                let a = angles.at(&motion, s.t, s.orientation);
                if angles.gimbal().from_lock(a) < 0.2 {
                    continue;
                }
                let h = 1e-5;
                let at = |t: f64| angles.at(&motion, t, motion.orientation(t)).to_array();
                let (before, after) = (at(s.t - h), at(s.t + h));
                for i in 0..3 {
                    let difference = (after[i] - before[i]) / (2.0 * h);
                    assert!(
                        (difference - r[i]).abs() < 1e-5 * (1.0 + r[i].abs()),
                        "{name} at {}: {difference} vs {}",
                        s.t,
                        r[i]
                    );
                }
                checked += 1;
            }
            assert!(checked > 200, "{name}: {checked}");
        }
    }

    #[test]
    fn relative_values_name_their_drift() {
        let (v, name) = relative(&[2.0, 2.0, 2.002], "T");
        assert_eq!(v, vec![1.0, 1.0, 1.001]);
        assert!(
            name.starts_with("T/T₀") && name.ends_with("1.0e-3"),
            "{name}"
        );
        let (v, name) = relative(&[0.0, 1.0, 4.0], "T");
        assert_eq!(v, vec![0.0, 0.25, 1.0]);
        assert!(name.starts_with("T/max"), "{name}");
    }
}
