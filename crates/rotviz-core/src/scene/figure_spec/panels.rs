//! `[figure.panels]`: time series beside the view, and the series a plot draws.

use serde::Deserialize;

use super::{FigureError, bad};

/// `[figure.panels]` as written.
#[derive(Debug, Clone, Default, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(rename = "Panels")]
pub(crate) struct RawPanels {
    pub series: Option<Vec<String>>,
    pub position: Option<PanelPosition>,
    pub size: Option<f64>,
}

/// Where the panels go beside the view.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum PanelPosition {
    #[default]
    /// To the right of the view.
    Right,
    /// Below the view.
    Below,
}

/// One time series a panel plots against t.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Series {
    /// ω₁, ω₂, ω₃: ω in body axes.
    Omega,
    /// The energy and |L|, each over its value at t = 0 (flat where conserved).
    Energy,
    /// φ, θ, ψ in degrees, unwrapped.
    Euler,
    /// e₀ … e₃, continuous along the motion (so a turn of 2π changes their sign).
    EulerParameters,
    /// The Cayley–Klein α = e₀ + i e₃ and β = e₂ + i e₁, as real and imaginary parts, carried
    /// along like the Euler parameters.
    CayleyKlein,
    /// The rates of the gimbal's angles (`[figure.gimbal]`'s convention, else z-x-z) beside
    /// |ω|: near gimbal lock they grow as 1/sin θ while |ω| does not.
    EulerRates,
}

impl Series {
    /// Every series, in the order the docs list them.
    pub const ALL: [Series; 6] = [
        Series::Omega,
        Series::Energy,
        Series::Euler,
        Series::EulerParameters,
        Series::CayleyKlein,
        Series::EulerRates,
    ];

    /// The name in `series = [...]` and `--series`.
    pub fn name(self) -> &'static str {
        match self {
            Series::Omega => "omega",
            Series::Energy => "energy",
            Series::Euler => "euler",
            Series::EulerParameters => "euler_parameters",
            Series::CayleyKlein => "cayley_klein",
            Series::EulerRates => "euler_rates",
        }
    }

    /// A list of series names, checked: known, at least one, none twice.
    pub fn parse_list(names: &[String]) -> Result<Vec<Series>, String> {
        let mut out = Vec::new();
        for name in names {
            let Some(s) = Series::ALL.into_iter().find(|s| s.name() == name.trim()) else {
                let known: Vec<&str> = Series::ALL.iter().map(|s| s.name()).collect();
                return Err(format!(
                    "no series {name:?}; there are: {}",
                    known.join(", ")
                ));
            };
            if out.contains(&s) {
                return Err(format!("series {name:?} is listed twice"));
            }
            out.push(s);
        }
        if out.is_empty() {
            return Err("name at least one series".into());
        }
        Ok(out)
    }
}

/// `[figure.panels]`, checked.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelSpec {
    /// The series, one panel each.
    pub series: Vec<Series>,
    /// Where the panels stand.
    pub position: PanelPosition,
    /// The panels' share of the image's width (right) or height (below).
    pub size: f64,
}

impl PanelSpec {
    /// The part of the image left to the 3D view (see `Camera::window`).
    pub fn view_window(&self) -> [f32; 4] {
        let f = self.size as f32;
        match self.position {
            PanelPosition::Right => [0.0, 0.0, 1.0 - f, 1.0],
            PanelPosition::Below => [0.0, 0.0, 1.0, 1.0 - f],
        }
    }
}

pub(super) fn resolve_panels(raw: Option<RawPanels>) -> Result<Option<PanelSpec>, FigureError> {
    let Some(raw) = raw else { return Ok(None) };
    let series = match &raw.series {
        Some(names) => Series::parse_list(names)
            .map_err(|e| bad("panels.series", format!("`figure.panels.series`: {e}")))?,
        None => vec![Series::Omega, Series::Energy],
    };
    let position = raw.position.unwrap_or_default();
    let size = raw.size.unwrap_or(match position {
        PanelPosition::Right => 0.4,
        PanelPosition::Below => 0.36,
    });
    if !(size.is_finite() && (0.15..=0.7).contains(&size)) {
        return Err(bad(
            "panels.size",
            format!(
                "`figure.panels.size` is the panels' share of the image, from 0.15 to 0.7; got {}",
                crate::text::short_number(size)
            ),
        ));
    }
    Ok(Some(PanelSpec {
        series,
        position,
        size,
    }))
}
