//! Small text helpers every writer shares: XML escaping, the characters safe in a file
//! name, and numbers and users' text as messages show them. Below the scene, so that scenes,
//! drawings, reports and the service all take them from here.

/// Text for XML (and HTML) content and attributes: `& < > "` escaped, and control characters,
/// which XML 1.0 does not allow, dropped (tabs and line breaks kept).
pub fn escape_xml(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\t' | '\n' | '\r' => out.push(c),
            c if c.is_control() => {}
            c => out.push(c),
        }
    }
    out
}

/// A number as a message shows it: short (`1e308`, `2.5e-9`, `0.25`, `1280`), never the
/// hundreds of digits `{}` gives a huge `f64`.
pub fn short_number(v: f64) -> String {
    let a = v.abs();
    if v.is_finite() && a != 0.0 && !(1e-4..1e9).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Text a user gave, as a message echoes it: at most `max` characters, control characters
/// shown as `?`, and where cut, how long the whole was (a 50 MB value must not come back whole).
pub fn clip(text: &str, max: usize) -> String {
    let mut out: String = text
        .chars()
        .take(max)
        .map(|c| if c.is_control() { '?' } else { c })
        .collect();
    let length = text.chars().count();
    if length > max {
        out.push_str(&format!(
            "… ({length} characters, {} bytes in all)",
            text.len()
        ));
    }
    out
}

/// `name` with every character but ASCII letters, digits, `-`, `_` and `.` replaced by `_`:
/// safe in a file name, a URL and an HTML id.
pub fn safe_chars(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// A printed length — `8cm`, `80mm`, `3.15in`, `226.8pt` — in PostScript points (1/72 in),
/// whatever its size: the reading of the text alone (the range is the caller's rule: a
/// still's width is checked by the pipeline's plan).
pub fn parse_length(text: &str) -> Result<f64, String> {
    let text = text.trim();
    let units = [
        ("mm", 72.0 / 25.4),
        ("cm", 72.0 / 2.54),
        ("in", 72.0),
        ("pt", 1.0),
    ];
    let not_a_length =
        || format!("{text:?} is not a length: a number with mm, cm, in or pt, e.g. 8cm");
    let (number, per_unit) = units
        .iter()
        .find_map(|(unit, per)| text.strip_suffix(unit).map(|n| (n.trim(), *per)))
        .ok_or_else(not_a_length)?;
    let v: f64 = number.parse().map_err(|_| not_a_length())?;
    if v.is_finite() {
        Ok(v * per_unit)
    } else {
        Err(not_a_length())
    }
}

/// The font files of the figure's typefaces by their place in `Typeface::ALL` (DejaVu Sans,
/// DejaVu Serif, STIX Two Math), embedded in the binary. In the browser viewer (wasm32) they
/// are not in the module: its page gives them (`provide_font_file`, there only); one not
/// given is empty.
pub fn font_file(index: usize) -> &'static [u8] {
    #[cfg(not(target_arch = "wasm32"))]
    match index {
        0 => dejavu::sans::regular(),
        1 => dejavu::serif::regular(),
        _ => latex_rust::STIX_TWO_MATH_OTF,
    }
    #[cfg(target_arch = "wasm32")]
    PROVIDED
        .get(index)
        .and_then(|f| f.get().copied())
        .unwrap_or(&[])
}

/// The files given to the browser viewer, by face.
#[cfg(target_arch = "wasm32")]
static PROVIDED: [std::sync::OnceLock<&'static [u8]>; 3] =
    [const { std::sync::OnceLock::new() }; 3];

/// Gives the viewer face `index`'s font file, once; a second gift is ignored.
#[cfg(target_arch = "wasm32")]
pub fn provide_font_file(index: usize, data: Vec<u8>) {
    if let Some(slot) = PROVIDED.get(index) {
        let _ = slot.set(Box::leak(data.into_boxed_slice()));
    }
}

#[cfg(test)]
mod tests {
    use super::{parse_length, short_number};

    #[test]
    fn long_text_is_clipped_with_its_length() {
        assert_eq!(super::clip("short", 10), "short");
        assert_eq!(super::clip("a\u{7}b", 10), "a?b");
        assert_eq!(super::clip("ééé", 2), "éé… (3 characters, 6 bytes in all)");
    }

    #[test]
    fn numbers_in_messages_are_short() {
        assert_eq!(short_number(1e308), "1e308");
        assert_eq!(short_number(-2.5e-9), "-2.5e-9");
        assert_eq!(short_number(0.25), "0.25");
        assert_eq!(short_number(1280.0), "1280");
        assert_eq!(short_number(0.0), "0");
        assert_eq!(short_number(f64::NAN), "NaN");
        assert!(short_number(f64::MAX).len() < 30);
    }

    #[test]
    fn lengths_are_read_in_their_units() {
        let close = |text: &str, pt: f64| {
            let v = parse_length(text).unwrap();
            assert!((v - pt).abs() < 1e-9, "{text}: {v} pt, not {pt}");
        };
        close("8cm", 226.771_653_543_307_1);
        close("80 mm", 226.771_653_543_307_1);
        close("1in", 72.0);
        close("100pt", 100.0);
        for bad in ["8", "cm", "2m", "NaNpt", "infin"] {
            assert!(parse_length(bad).is_err(), "{bad}");
        }
        // Signs and sizes are read; the plan rules them.
        assert_eq!(parse_length("-1cm").map(f64::signum), Ok(-1.0));
    }
}
