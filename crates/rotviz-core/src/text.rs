//! Small text helpers every writer shares: XML escaping, the characters safe in a file
//! name, and numbers as messages show them. Below the scene, so that scenes, drawings and reports all take them from here.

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

#[cfg(test)]
mod tests {
    use super::short_number;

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
}
