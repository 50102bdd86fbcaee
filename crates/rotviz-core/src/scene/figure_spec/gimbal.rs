//! `[figure.gimbal]`: the body in three rings that turn by a convention's angles.

use serde::Deserialize;

use super::{Array, FigureError, MAX_LENGTH, bad};
use crate::rotation::Convention;

/// `[figure.gimbal]` as written.
#[derive(Debug, Clone, Default, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(rename = "Gimbal")]
pub(crate) struct RawGimbal {
    pub show: Option<bool>,
    pub convention: Option<String>,
    pub radii: Option<Array<f64, 3>>,
    pub width: Option<f64>,
    pub labels: Option<bool>,
    pub lock_warning_deg: Option<f64>,
}

/// `[figure.gimbal]`, checked.
#[derive(Debug, Clone, PartialEq)]
pub struct GimbalSpec {
    /// The rotation sequence the rings turn through (default the book's z-x-z).
    pub convention: Convention,
    /// The rings' middle radii, outer first; `None`: nested just outside the body.
    pub radii: Option<[f64; 3]>,
    /// Each ring's width across its band; `None`: a tenth of the body's reach.
    pub width: Option<f64>,
    /// Each ring labelled with the angle it turns by.
    pub labels: bool,
    /// Within this many degrees of gimbal lock the aligned axles are highlighted.
    pub lock_warning_deg: f64,
}

pub(super) fn resolve_gimbal(raw: Option<RawGimbal>) -> Result<Option<GimbalSpec>, FigureError> {
    let Some(raw) = raw else { return Ok(None) };
    if raw.show == Some(false) {
        return Ok(None);
    }
    let convention = match &raw.convention {
        None => Convention::TEXTBOOK,
        Some(text) => text.parse().map_err(|e| {
            bad(
                "gimbal.convention",
                format!("`figure.gimbal.convention`: {e}"),
            )
        })?,
    };
    let number = |v: f64| crate::text::short_number(v);
    let width = raw.width;
    if let Some(w) = width
        && !(w.is_finite() && w > 0.0 && w <= MAX_LENGTH)
    {
        return Err(bad(
            "gimbal.width",
            format!(
                "`figure.gimbal.width` must be positive and at most {MAX_LENGTH:e}, got {}",
                number(w)
            ),
        ));
    }
    let radii = raw.radii.map(|r| r.0);
    if let Some(r) = radii {
        if r.iter()
            .any(|v| !(v.is_finite() && *v > 0.0 && *v <= MAX_LENGTH))
        {
            return Err(bad(
                "gimbal.radii",
                format!(
                    "`figure.gimbal.radii` must be positive and at most {MAX_LENGTH:e}, got {r:?}"
                ),
            ));
        }
        // Each ring turns inside the one outside it: the bands may not touch.
        let band = width.unwrap_or(0.0);
        if !(r[0] - r[1] > band && r[1] - r[2] > band && r[2] > 0.5 * band) {
            return Err(bad(
                "gimbal.radii",
                format!(
                    "`figure.gimbal.radii` are the rings' middle radii, outer first: each must be smaller than the one before by more than the width ({}), got {r:?}",
                    number(band)
                ),
            ));
        }
    }
    let lock_warning_deg = raw.lock_warning_deg.unwrap_or(10.0);
    if !(lock_warning_deg.is_finite() && (0.0..=45.0).contains(&lock_warning_deg)) {
        return Err(bad(
            "gimbal.lock_warning_deg",
            format!(
                "`figure.gimbal.lock_warning_deg` is how near gimbal lock the warning shows, 0 to 45 degrees; got {}",
                number(lock_warning_deg)
            ),
        ));
    }
    Ok(Some(GimbalSpec {
        convention,
        radii,
        width,
        labels: raw.labels.unwrap_or(true),
        lock_warning_deg,
    }))
}
