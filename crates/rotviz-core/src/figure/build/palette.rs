//! The themes' colours (Okabe–Ito, colour-blind safe), widths and dashes, and how one element
//! is drawn once the scene's overrides are applied.

use crate::figure::frame::*;
use crate::scene::{Element, Theme};

// Okabe–Ito colours (colour-blind safe); each body axis echoes its space axis in hue.
pub(super) const X_HUE: [f32; 3] = [0.835, 0.369, 0.0];
pub(super) const Y_HUE: [f32; 3] = [0.0, 0.620, 0.451];
pub(super) const Z_HUE: [f32; 3] = [0.0, 0.447, 0.698];
pub(super) const NODES: [f32; 3] = [0.800, 0.475, 0.655];
pub(super) const OMEGA: [f32; 3] = [0.902, 0.624, 0.0];
pub(super) const MOMENTUM: [f32; 3] = [0.337, 0.706, 0.914];
pub(super) const INK: [f32; 3] = [0.2, 0.2, 0.2];
pub(super) const YELLOW: [f32; 3] = [0.941, 0.894, 0.259];
/// Gimbal lock's warning red (Okabe–Ito's vermilion is x's; this is redder and darker).
pub(super) const LOCK: [f32; 3] = [0.78, 0.10, 0.12];
/// The herpolhode's violet, apart from every axis hue.
pub(super) const POLHODE_TRACE: [f32; 3] = [0.40, 0.27, 0.66];

// Label placement order: the motion's vectors first, then the axes, arcs and lines.
pub(super) const VECTOR: u8 = 0;
pub(super) const BODY_AXIS: u8 = 1;
pub(super) const SPACE_AXIS: u8 = 2;
pub(super) const ARC: u8 = 3;
pub(super) const LINE: u8 = 4;
pub(super) const NOTE: u8 = 5;
pub(super) const INTERMEDIATE: u8 = 6;

/// The theme's colours, widths (pixels at 720p) and dashes for each element.
pub(super) struct Palette {
    pub(super) ink: Color,
    /// How hidden parts are dashed (`hidden = "dashed"`): a pattern no element of the theme
    /// uses, so that "hidden" reads as nothing else.
    pub(super) hidden_dash: Dash,
    pub(super) element: fn(Element) -> (Color, f32, Option<Dash>),
}

pub(super) fn palette(theme: Theme) -> Palette {
    match theme {
        Theme::Light => Palette {
            ink: rgb(INK),
            hidden_dash: Dash { on: 6.0, off: 5.0 },
            element: |e| {
                let (c, w) = match e {
                    Element::SpaceX => (darker(X_HUE), 2.2),
                    Element::SpaceY => (darker(Y_HUE), 2.2),
                    Element::SpaceZ => (darker(Z_HUE), 2.2),
                    Element::BodyX => (rgb(X_HUE), 3.4),
                    Element::BodyY => (rgb(Y_HUE), 3.4),
                    Element::BodyZ => (rgb(Z_HUE), 3.4),
                    Element::LineOfNodes => (rgb(NODES), 2.2),
                    Element::Omega => (rgb(OMEGA), 3.0),
                    Element::AngularMomentum => (rgb(MOMENTUM), 3.0),
                    Element::Phi | Element::Theta | Element::Psi => (rgb(INK), 1.8),
                    Element::EulerAxis | Element::Chi => (rgb(INK), 2.2),
                    Element::Trail => (rgb(Z_HUE).with_alpha(0.55), 2.0),
                    Element::Edges => (Color([0.25, 0.25, 0.25, 1.0]), 1.6),
                    Element::Intermediate => (Color([0.45, 0.45, 0.45, 0.7]), 1.3),
                    // Surfaces moving with the body in the box's sand; those fixed in space
                    // in L's sky blue or grey.
                    Element::Ellipsoid | Element::BodyCone => {
                        (Color([0.85, 0.74, 0.52, 0.42]), 0.0)
                    }
                    Element::SpaceCone => (paler(MOMENTUM, 0.35).with_alpha(0.42), 0.0),
                    Element::InvariablePlane => (Color([0.55, 0.58, 0.62, 0.35]), 0.0),
                    Element::Polhode => (rgb(NODES), 2.6),
                    Element::Herpolhode => (rgb(POLHODE_TRACE), 2.6),
                    Element::Position => (rgb(INK), 2.6),
                    Element::BodyRate => (rgb(Y_HUE), 2.8),
                    Element::Transport => (rgb(OMEGA), 2.8),
                    Element::SpaceRate => (rgb(POLHODE_TRACE), 3.2),
                    Element::Ring1 => (rgb(MOMENTUM), 1.5),
                    Element::Ring2 => (rgb(NODES), 1.5),
                    Element::Ring3 => (rgb(Y_HUE), 1.5),
                    Element::GimbalLock => (rgb(LOCK), 3.2),
                };
                (c, w, None)
            },
        },
        // Lighter shades of the same hues on a dark slate; space axes paler than body axes.
        Theme::Dark => Palette {
            ink: Color([0.90, 0.90, 0.90, 1.0]),
            hidden_dash: Dash { on: 6.0, off: 5.0 },
            element: |e| {
                let (c, w) = match e {
                    Element::SpaceX => (paler(X_HUE, 0.45), 2.2),
                    Element::SpaceY => (paler(Y_HUE, 0.45), 2.2),
                    Element::SpaceZ => (paler(Z_HUE, 0.45), 2.2),
                    Element::BodyX => (paler(X_HUE, 0.15), 3.4),
                    Element::BodyY => (paler(Y_HUE, 0.15), 3.4),
                    Element::BodyZ => (paler(Z_HUE, 0.25), 3.4),
                    Element::LineOfNodes => (paler(NODES, 0.3), 2.2),
                    Element::Omega => (paler(OMEGA, 0.1), 3.0),
                    // Yellow rather than sky blue: on the slate, three blues (z, z′, L) would
                    // not tell apart.
                    Element::AngularMomentum => (paler(YELLOW, 0.1), 3.0),
                    Element::Phi | Element::Theta | Element::Psi => {
                        (Color([0.90, 0.90, 0.90, 1.0]), 1.8)
                    }
                    Element::EulerAxis | Element::Chi => (Color([0.90, 0.90, 0.90, 1.0]), 2.2),
                    Element::Trail => (paler(Z_HUE, 0.35).with_alpha(0.65), 2.0),
                    Element::Edges => (Color([0.80, 0.82, 0.86, 1.0]), 1.6),
                    Element::Intermediate => (Color([0.65, 0.65, 0.65, 0.8]), 1.3),
                    Element::Ellipsoid | Element::BodyCone => {
                        (Color([0.62, 0.56, 0.44, 0.45]), 0.0)
                    }
                    Element::SpaceCone => (paler(MOMENTUM, 0.1).with_alpha(0.38), 0.0),
                    Element::InvariablePlane => (Color([0.60, 0.64, 0.70, 0.30]), 0.0),
                    Element::Polhode => (paler(NODES, 0.2), 2.6),
                    Element::Herpolhode => (paler(POLHODE_TRACE, 0.45), 2.6),
                    Element::Position => (Color([0.90, 0.90, 0.90, 1.0]), 2.6),
                    Element::BodyRate => (paler(Y_HUE, 0.15), 2.8),
                    Element::Transport => (paler(OMEGA, 0.1), 2.8),
                    Element::SpaceRate => (paler(POLHODE_TRACE, 0.45), 3.2),
                    Element::Ring1 => (paler(MOMENTUM, 0.2), 1.5),
                    Element::Ring2 => (paler(NODES, 0.3), 1.5),
                    Element::Ring3 => (paler(Y_HUE, 0.3), 1.5),
                    Element::GimbalLock => (paler(LOCK, 0.3), 3.2),
                };
                (c, w, None)
            },
        },
        // Black and greys: told apart by weight and dash, as in a printed book.
        // Hidden parts dotted: the theme's dashes tell N, ω and L apart.
        Theme::Print => Palette {
            ink: Color([0.1, 0.1, 0.1, 1.0]),
            hidden_dash: Dash { on: 1.5, off: 3.5 },
            element: print_element,
        },
    }
}

/// The print theme's look of each element: greys, told apart by weight and dash.
fn print_element(e: Element) -> (Color, f32, Option<Dash>) {
    let grey = |g: f32| Color([g, g, g, 1.0]);
    let dash = |on: f32, off: f32| Some(Dash { on, off });
    match e {
        Element::SpaceX | Element::SpaceY | Element::SpaceZ => (grey(0.0), 1.8, None),
        Element::BodyX | Element::BodyY | Element::BodyZ => (grey(0.3), 3.4, None),
        Element::LineOfNodes => (grey(0.35), 2.0, dash(10.0, 6.0)),
        Element::Omega => (grey(0.1), 3.0, dash(12.0, 5.0)),
        Element::AngularMomentum => (grey(0.1), 3.0, dash(4.0, 4.0)),
        Element::Phi | Element::Theta | Element::Psi => (grey(0.1), 1.8, None),
        Element::EulerAxis | Element::Chi => (grey(0.1), 2.2, None),
        Element::Trail => (grey(0.55), 1.6, None),
        Element::Edges => (grey(0.15), 1.6, None),
        Element::Intermediate => (grey(0.55).with_alpha(0.8), 1.3, None),
        Element::Ellipsoid | Element::BodyCone => (grey(0.75).with_alpha(0.45), 0.0, None),
        Element::SpaceCone => (grey(0.55).with_alpha(0.4), 0.0, None),
        Element::InvariablePlane => (grey(0.85).with_alpha(0.6), 0.0, None),
        Element::Polhode => (grey(0.1), 2.4, None),
        // Solid and lighter: a dash would read as "hidden".
        Element::Herpolhode => (grey(0.45), 1.5, None),
        Element::Position => (grey(0.1), 2.4, None),
        Element::BodyRate => (grey(0.35), 2.6, dash(8.0, 4.0)),
        Element::Transport => (grey(0.35), 2.6, dash(3.0, 3.0)),
        Element::SpaceRate => (grey(0.0), 3.2, None),
        Element::Ring1 | Element::Ring2 | Element::Ring3 => (grey(0.2), 1.5, None),
        Element::GimbalLock => (grey(0.0), 3.4, dash(14.0, 4.0)),
    }
}

/// The hue mixed with white by `amount`.
pub(super) fn paler(c: [f32; 3], amount: f32) -> Color {
    let mix = |x: f32| x + (1.0 - x) * amount;
    Color([mix(c[0]), mix(c[1]), mix(c[2]), 1.0])
}

/// How one element is drawn: its theme's look with the scene's overrides.
pub(super) struct Look {
    pub(super) color: Color,
    /// Pixels at 720p, `figure.line_width` applied.
    pub(super) width: f32,
    pub(super) dash: Option<Dash>,
    /// `None`: no label.
    pub(super) label: Option<String>,
    pub(super) label_size: f32,
    pub(super) label_color: Color,
}

pub(super) fn rgb(c: [f32; 3]) -> Color {
    Color([c[0], c[1], c[2], 1.0])
}

/// Space axes are a darker shade of the hue, so the two triads read apart.
pub(super) fn darker(c: [f32; 3]) -> Color {
    Color([c[0] * 0.62, c[1] * 0.62, c[2] * 0.62, 1.0])
}

/// WCAG 2's least contrast for text, which every label and line of a theme meets against the
/// background.
pub(super) const LEAST_CONTRAST: f32 = 4.5;

/// Aimed above [`LEAST_CONTRAST`] by this much: anti-aliasing lightens the thin strokes of
/// glyphs and lines a little on the raster.
const READABLE_MARGIN: f32 = 0.4;

/// WCAG 2's relative luminance of an sRGB colour (alpha ignored).
pub(crate) fn luminance(c: Color) -> f32 {
    let linear = |v: f32| {
        if v <= 0.04045 {
            v / 12.92
        } else {
            ((v + 0.055) / 1.055).powf(2.4)
        }
    };
    0.2126 * linear(c.0[0]) + 0.7152 * linear(c.0[1]) + 0.0722 * linear(c.0[2])
}

/// WCAG 2's contrast ratio of two colours, 1 to 21.
pub(crate) fn contrast(a: Color, b: Color) -> f32 {
    let (la, lb) = (luminance(a), luminance(b));
    (la.max(lb) + 0.05) / (la.min(lb) + 0.05)
}

/// `c` laid over the opaque `backdrop` at its own opacity: the opaque colour seen.
fn over(c: Color, backdrop: Color) -> Color {
    let a = c.0[3];
    let m = |i: usize| backdrop.0[i] + (c.0[i] - backdrop.0[i]) * a;
    Color([m(0), m(1), m(2), 1.0])
}

/// `c` mixed towards black on a light `backdrop` (towards white on a dark one) just enough
/// that, laid over the backdrop at its own opacity, it stands at [`LEAST_CONTRAST`] against
/// it: the hue stays, the shade deepens, the opacity is kept.
pub(super) fn readable(c: Color, backdrop: Color) -> Color {
    let alpha = c.0[3];
    let toward = if luminance(backdrop) > 0.18 {
        [0.0, 0.0, 0.0]
    } else {
        [1.0, 1.0, 1.0]
    };
    let mix = |k: f32| {
        let m = |i: usize| c.0[i] + (toward[i] - c.0[i]) * k;
        Color([m(0), m(1), m(2), alpha])
    };
    let seen = |m: Color| over(m, backdrop);
    // The least mix that reads, to a hundredth.
    (0..=100)
        .map(|k| mix(k as f32 / 100.0))
        .find(|m| contrast(seen(*m), backdrop) >= LEAST_CONTRAST + READABLE_MARGIN)
        .unwrap_or(mix(1.0))
}

/// A theme line's colour as drawn: opaque, in the shade it has over the backdrop at its own
/// opacity, then [`readable`].
pub(super) fn readable_line(c: Color, backdrop: Color) -> Color {
    readable(over(c, backdrop), backdrop)
}
