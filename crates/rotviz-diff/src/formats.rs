//! What CI systems read: a plain-text summary, JUnit XML (one test case per frame pair, for
//! GitLab, Jenkins and GitHub test reporters) and a Markdown table for a GitHub Actions step
//! summary.

use std::fmt::Write as _;

use super::Tolerance;
use super::html::{anchor, escape};
use super::report::PairResult;

/// One line per failing pair, then the count: what `rotviz diff` prints for directories.
pub(crate) fn text_summary(results: &[PairResult]) -> String {
    let mut text = String::new();
    for r in results.iter().filter(|r| !r.passed()) {
        let _ = writeln!(
            text,
            "{}: differs ({})",
            r.name,
            r.reason().unwrap_or_default()
        );
    }
    let failed = results.iter().filter(|r| !r.passed()).count();
    let _ = writeln!(text, "{failed} of {} frame pairs differ", results.len());
    text
}

/// The metrics of a pair in one line.
fn metrics_line(r: &PairResult) -> String {
    match &r.metrics {
        None => r.reason().unwrap_or_default(),
        Some(m) => format!(
            "{} px over FLIP {} (at most {} allowed); FLIP mean {:.4} (limit {}), max {:.3}; largest channel difference {}",
            m.flip_pixels_over_level,
            r.tolerance.flip_level,
            m.flip_pixels_allowed,
            m.flip_mean,
            r.tolerance.flip_mean,
            m.flip_max,
            m.max_channel_difference
        ),
    }
}

/// JUnit XML: a suite named `rotviz diff` with one test case per pair; failures carry the
/// reason as their message and the metrics as their text.
pub(crate) fn junit(results: &[PairResult], suite: &str) -> String {
    let failed = results.iter().filter(|r| !r.passed()).count();
    let mut xml = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        xml,
        "<testsuites name=\"rotviz diff\" tests=\"{}\" failures=\"{failed}\">",
        results.len()
    );
    let _ = writeln!(
        xml,
        "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{failed}\" errors=\"0\" skipped=\"0\">",
        escape(suite),
        results.len()
    );
    let mut sorted: Vec<&PairResult> = results.iter().collect();
    sorted.sort_by(|a, b| a.name.cmp(&b.name));
    for r in sorted {
        let name = escape(&r.name);
        if r.passed() {
            let _ = writeln!(
                xml,
                "    <testcase classname=\"{}\" name=\"{name}\"/>",
                escape(suite)
            );
        } else {
            let _ = writeln!(
                xml,
                "    <testcase classname=\"{}\" name=\"{name}\">\n      <failure message=\"{}\" type=\"{}\">{}</failure>\n    </testcase>",
                escape(suite),
                escape(&r.reason().unwrap_or_default()),
                r.failed().map(|c| c.name()).unwrap_or_default(),
                escape(&metrics_line(r))
            );
        }
    }
    xml.push_str("  </testsuite>\n</testsuites>\n");
    xml
}

/// A Markdown summary: the verdict, the tolerance, and the worst ten failures with links into
/// the HTML report (`report` is the report's `index.html` as the reader will reach it).
pub(crate) fn markdown(
    results: &[PairResult],
    tolerance: &Tolerance,
    report: Option<&str>,
) -> String {
    let failed: Vec<&PairResult> = results.iter().filter(|r| !r.passed()).collect();
    let mut md = String::new();
    let icon = if failed.is_empty() { "✅" } else { "❌" };
    let _ = writeln!(
        md,
        "### {icon} rotviz diff: {} of {} frame pairs differ\n",
        failed.len(),
        results.len()
    );
    let pixels = tolerance
        .flip_pixels
        .map_or_else(|| "max(8, 0.02 % of the pixels)".into(), |n| n.to_string());
    let _ = writeln!(
        md,
        "Tolerance: FLIP mean ≤ {}, pixels over FLIP {} ≤ {pixels}{}.\n",
        tolerance.flip_mean,
        tolerance.flip_level,
        if tolerance.exact { ", exact" } else { "" }
    );
    if failed.is_empty() {
        return md;
    }
    md.push_str(
        "| frame | why | px over FLIP level (allowed) | FLIP mean |\n| --- | --- | --- | --- |\n",
    );
    let cell = |s: &str| s.replace('|', "\\|");
    for r in failed.iter().take(10) {
        let name = match report {
            Some(link) => format!("[`{}`]({link}#{})", cell(&r.name), anchor(&r.name)),
            None => format!("`{}`", cell(&r.name)),
        };
        let (over, mean) = match &r.metrics {
            Some(m) => (
                format!("{} ({})", m.flip_pixels_over_level, m.flip_pixels_allowed),
                format!("{:.4}", m.flip_mean),
            ),
            None => ("–".into(), "–".into()),
        };
        let _ = writeln!(
            md,
            "| {name} | {} | {over} | {mean} |",
            cell(&r.reason().unwrap_or_default())
        );
    }
    if failed.len() > 10 {
        let _ = writeln!(md, "\n…and {} more.", failed.len() - 10);
    }
    md
}
