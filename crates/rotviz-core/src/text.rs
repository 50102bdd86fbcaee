//! Small text helpers every writer shares: XML escaping, and the characters safe in a file
//! name. Below the scene, so that scenes, drawings and reports all take them from here.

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
