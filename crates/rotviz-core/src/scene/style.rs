//! The small value types a scene settles and a figure draws with: colours and typefaces.
//! They live with the scene (which parses them) so that the scene never imports the figure.

/// An sRGB colour with straight alpha, components in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Color(pub [f32; 4]);

/// From `"#rrggbb"` or `"#rrggbbaa"` in a scene file: a colour is read once, as the file is.
impl<'de> serde::Deserialize<'de> for Color {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = String::deserialize(deserializer)?;
        Color::from_hex(&text).ok_or_else(|| {
            serde::de::Error::custom(format!(
                "a colour is \"#rrggbb\" or \"#rrggbbaa\" (hex digits), got {text:?}"
            ))
        })
    }
}

impl schemars::JsonSchema for Color {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "Color".into()
    }

    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "description": "An sRGB colour, \"#rrggbb\" or \"#rrggbbaa\" (straight alpha).",
            "type": "string",
            "pattern": "^#([0-9a-fA-F]{6}|[0-9a-fA-F]{8})$",
        })
    }
}

impl Color {
    /// Opaque white.
    pub const WHITE: Color = Color([1.0, 1.0, 1.0, 1.0]);
    /// Nothing: zero alpha.
    pub const TRANSPARENT: Color = Color([0.0, 0.0, 0.0, 0.0]);

    /// Opaque, from 8-bit sRGB components.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Color {
        Color([r as f32 / 255.0, g as f32 / 255.0, b as f32 / 255.0, 1.0])
    }

    /// From `#rrggbb` or `#rrggbbaa`.
    pub fn from_hex(hex: &str) -> Option<Color> {
        let h = hex.strip_prefix('#')?;
        if !(h.len() == 6 || h.len() == 8) || !h.is_ascii() {
            return None;
        }
        let byte = |i: usize| {
            u8::from_str_radix(&h[i..i + 2], 16)
                .ok()
                .map(|b| b as f32 / 255.0)
        };
        let alpha = if h.len() == 8 { byte(6)? } else { 1.0 };
        Some(Color([byte(0)?, byte(2)?, byte(4)?, alpha]))
    }

    /// The same colour with alpha `alpha`.
    pub fn with_alpha(self, alpha: f32) -> Color {
        let [r, g, b, _] = self.0;
        Color([r, g, b, alpha])
    }

    /// Linear-light RGB (for shading and blending), straight alpha.
    pub fn linear(self) -> [f32; 4] {
        let f = |c: f32| {
            if c <= 0.04045 {
                c / 12.92
            } else {
                ((c + 0.055) / 1.055).powf(2.4)
            }
        };
        let [r, g, b, a] = self.0;
        [f(r), f(g), f(b), a]
    }

    /// From linear-light RGB and straight alpha (the inverse of [`linear`](Self::linear)).
    pub fn from_linear(linear: [f32; 4]) -> Color {
        let f = |c: f32| {
            let c = c.clamp(0.0, 1.0);
            if c <= 0.0031308 {
                c * 12.92
            } else {
                1.055 * c.powf(1.0 / 2.4) - 0.055
            }
        };
        let [r, g, b, a] = linear;
        Color([f(r), f(g), f(b), a])
    }

    /// 8-bit sRGB and alpha.
    pub fn to_rgba8(self) -> [u8; 4] {
        self.0.map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8)
    }
}

/// The typeface of a figure's text, embedded in the binary so that output is the same
/// everywhere: DejaVu Sans, DejaVu Serif for figures beside a serif text, or STIX Two Math's
/// letters (`tex`: the face math labels are set in, a Times-like face beside a LaTeX text).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub enum Typeface {
    #[default]
    /// DejaVu Sans.
    Sans,
    /// DejaVu Serif.
    Serif,
    /// STIX Two Math's letters, as math labels are set.
    Tex,
}

impl Typeface {
    /// The family name in the font files (and in SVG).
    pub fn family(self) -> &'static str {
        match self {
            Typeface::Sans => "DejaVu Sans",
            Typeface::Serif => "DejaVu Serif",
            Typeface::Tex => "STIX Two Math",
        }
    }

    /// The CSS generic family a viewer without the font falls back to.
    pub fn generic(self) -> &'static str {
        match self {
            Typeface::Sans => "sans-serif",
            Typeface::Serif | Typeface::Tex => "serif",
        }
    }

    /// The font file. In the browser viewer (wasm32) the files are not in the module: its
    /// page gives the faces its scene can show (`Typeface::provide`, there only), and a face
    /// not given is empty.
    pub fn data(self) -> &'static [u8] {
        crate::text::font_file(self.index())
    }

    /// Gives the face's font file, once, before any text is laid out (the browser viewer's
    /// page does, from what it carries); a second gift is ignored.
    #[cfg(target_arch = "wasm32")]
    pub fn provide(self, data: Vec<u8>) {
        crate::text::provide_font_file(self.index(), data);
    }

    /// The face's place in [`Typeface::ALL`].
    pub fn index(self) -> usize {
        match self {
            Typeface::Sans => 0,
            Typeface::Serif => 1,
            Typeface::Tex => 2,
        }
    }

    /// Every face.
    pub const ALL: [Typeface; 3] = [Typeface::Sans, Typeface::Serif, Typeface::Tex];
}
