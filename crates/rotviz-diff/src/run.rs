//! `rotviz diff` as one call: compare, write what was asked for (diff image, HTML report,
//! JUnit, Markdown), accept intended changes, and say what to print.

use std::path::{Path, PathBuf};

use super::config::{CONFIG_FILE, DiffConfig};
use super::report::{ReportImages, accept, compare_dirs, compare_files, encode};
use super::{Tolerance, diff_image, formats, html};

/// Everything `rotviz diff` was asked to do.
#[derive(Debug, Clone, Default)]
pub struct DiffRequest {
    /// The reference: a PNG file or a folder of them.
    pub expected: PathBuf,
    /// What was made: a PNG file or a folder of them, as `expected` is.
    pub actual: PathBuf,
    /// How far apart the two may be.
    pub tolerance: Tolerance,
    /// The largest image read, pixels (a guard against decompression bombs).
    pub max_pixels: u64,
    /// Print JSON rather than text.
    pub json: bool,
    /// A three-panel diff image (two files).
    pub out: Option<PathBuf>,
    /// An HTML report folder (two directories).
    pub report: Option<PathBuf>,
    /// Passing pairs' thumbnails in the report too.
    pub report_all: bool,
    /// Images embedded in `index.html` rather than beside it.
    pub self_contained: bool,
    /// A JUnit XML report to write, a test case per pair.
    pub junit: Option<PathBuf>,
    /// A one-line-per-pair summary to write (Markdown), for CI job summaries.
    pub summary: Option<PathBuf>,
    /// `diff.toml`; by default the one in the expected directory, if any.
    pub config: Option<PathBuf>,
    /// Copy differing actual frames over the expected ones.
    pub accept: bool,
    /// Accept even under CI=true.
    pub force: bool,
    /// Whether this runs in CI (CI=true), where accepting is refused unless forced.
    pub in_ci: bool,
}

/// What came of it: whether everything was within tolerance, and what to print.
/// Why a comparison cannot be run (exit 2): the rule broken, with `{0}`, `{1}`, … for the
/// options it names ([`worded`](Self::worded) spells them as the caller's front does:
/// `--flip-mean` on the command line).
#[derive(Debug, Clone, PartialEq)]
pub struct DiffError {
    options: Vec<&'static str>,
    rule: String,
}

impl DiffError {
    fn of(options: &[&'static str], rule: &str) -> Self {
        Self {
            options: options.to_vec(),
            rule: rule.into(),
        }
    }

    /// The options the rule is about, by their field names (`flip_mean`).
    pub fn options(&self) -> &[&'static str] {
        &self.options
    }

    /// The message, each option spelt by `spell`.
    pub fn worded(&self, spell: &dyn Fn(&str) -> String) -> String {
        let mut text = self.rule.clone();
        for (i, option) in self.options.iter().enumerate() {
            text = text.replace(&format!("{{{i}}}"), &spell(option));
        }
        text
    }
}

impl std::fmt::Display for DiffError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.worded(&|o| o.to_string()))
    }
}

impl std::error::Error for DiffError {}

/// An input that cannot be compared; one over the pixel limit names the option to raise.
impl From<crate::report::InputError> for DiffError {
    fn from(e: crate::report::InputError) -> Self {
        match e {
            crate::report::InputError::TooLarge { .. } => Self {
                options: vec!["max_pixels"],
                rule: format!("{e}; raise {{0}} to compare it"),
            },
            other => other.to_string().into(),
        }
    }
}

/// A message without options to name: a file that cannot be read, a bad config.
impl From<String> for DiffError {
    fn from(rule: String) -> Self {
        Self {
            options: Vec::new(),
            rule,
        }
    }
}

#[derive(Debug, Clone)]
/// What a comparison found, and what to print.
pub struct DiffOutcome {
    /// Whether every pair is the same within its tolerance.
    pub passed: bool,
    /// The report for standard output (text or JSON).
    pub stdout: String,
    /// Lines for standard error (what --accept did).
    pub notes: Vec<String>,
}

fn write_file(path: &Path, bytes: &[u8]) -> Result<(), String> {
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent)
            .map_err(|e| format!("cannot create {}: {e}", parent.display()))?;
    }
    rotviz_output::write_atomically(path, |f| f.write_all(bytes))
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Runs the comparison. `Err` is bad input (exit 2); a difference is `passed: false`.
pub fn run(request: &DiffRequest) -> Result<DiffOutcome, DiffError> {
    let r = request;
    check(r)?;
    let a = &r.expected;
    let config_path = r.config.clone().or_else(|| {
        let beside = if a.is_dir() {
            a.join(CONFIG_FILE)
        } else {
            a.parent().unwrap_or(Path::new(".")).join(CONFIG_FILE)
        };
        beside.is_file().then_some(beside)
    });
    let config = match &config_path {
        Some(p) => DiffConfig::read(p)?,
        None => DiffConfig::default(),
    };
    if a.is_dir() {
        run_dirs(r, &config, config_path.as_deref())
    } else {
        run_files(r, &config)
    }
}

/// The request's own rules: tolerances that are numbers, inputs that exist and are of one
/// kind and are not outputs too, no acceptance under CI without `force`.
fn check(r: &DiffRequest) -> Result<(), DiffError> {
    let t = &r.tolerance;
    let valid = |x: f64| x.is_finite() && x >= 0.0;
    if !(valid(t.flip_mean) && valid(t.flip_level)) {
        return Err(DiffError::of(
            &["flip_mean", "flip_level"],
            "{0} and {1} must be non-negative numbers",
        ));
    }
    let (a, b) = (&r.expected, &r.actual);
    for p in [a, b] {
        if !p.exists() {
            return Err(format!("{}: no such file or directory", p.display()).into());
        }
        for out in [&r.out, &r.junit, &r.summary].into_iter().flatten() {
            if rotviz_output::same_file(out, p) {
                return Err(format!(
                    "{} is one of the inputs compared; refusing to overwrite it",
                    out.display()
                )
                .into());
            }
        }
    }
    if a.is_dir() != b.is_dir() {
        return Err(format!(
            "{} and {} must both be PNG files or both be directories",
            a.display(),
            b.display()
        )
        .into());
    }
    if r.accept && r.in_ci && !r.force {
        return Err(DiffError::of(
            &["accept", "force"],
            "{0} is refused under CI=true: references are accepted by a person; add {1} if this job is meant to",
        ));
    }
    Ok(())
}

/// Two PNG files: the comparison, the diff image, the CI files, acceptance, the summary.
fn run_files(r: &DiffRequest, config: &DiffConfig) -> Result<DiffOutcome, DiffError> {
    let (a, b, t) = (&r.expected, &r.actual, &r.tolerance);
    let mut notes = Vec::new();
    if r.report.is_some() {
        return Err(DiffError::of(
            &["report", "out"],
            "{0} writes a page for two directories; for two files use {1} diff.png",
        ));
    }
    let (result, comparison, e, act) =
        compare_files(a, b, t, config, r.max_pixels).map_err(DiffError::from)?;
    if let Some(path) = &r.out {
        write_file(
            path,
            &encode(&diff_image(&e.image, &act.image, &comparison)),
        )?;
    }
    let results = vec![result];
    write_ci_files(r, &results, None)?;
    if r.accept && !results[0].passed() {
        let bytes = std::fs::read(b).map_err(|e| format!("{}: {e}", b.display()))?;
        write_file(a, &bytes)?;
        notes.push(format!("replaced {}", a.display()));
    }
    let m = &comparison.metrics;
    let stdout = if r.json {
        let value = serde_json::json!({
            "passed": m.passed,
            "tolerance": results[0].tolerance,
            "metrics": m,
        });
        format!("{value}\n")
    } else {
        let verdict = match &m.reason {
            None => "same within tolerance".to_string(),
            Some(reason) => format!("differs: {reason}"),
        };
        format!(
            "{verdict}\nFLIP mean {:.5}, max {:.4}; {} pixels over FLIP {} (at most {} allowed); largest channel difference {}; {} pixels ({:.3}%) over {}\n",
            m.flip_mean,
            m.flip_max,
            m.flip_pixels_over_level,
            results[0].tolerance.flip_level,
            m.flip_pixels_allowed,
            m.max_channel_difference,
            m.pixels_over_threshold,
            100.0 * m.share_over_threshold,
            results[0].tolerance.channel_threshold
        )
    };
    Ok(DiffOutcome {
        passed: m.passed,
        stdout,
        notes,
    })
}

/// Two folders of frames: the comparison pair by pair, the report, the CI files, acceptance,
/// the summary.
fn run_dirs(
    r: &DiffRequest,
    config: &DiffConfig,
    config_path: Option<&Path>,
) -> Result<DiffOutcome, DiffError> {
    let (a, b, t) = (&r.expected, &r.actual, &r.tolerance);
    let mut notes = Vec::new();
    if r.out.is_some() {
        return Err(DiffError::of(
            &["out", "report"],
            "{0} writes one diff image and is for two files; for directories use {1} DIR",
        ));
    }
    if let Some(dir) = &r.report {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    let images = r.report.as_deref().map(|dir| ReportImages {
        dir,
        all: r.report_all,
    });
    let results = compare_dirs(a, b, t, config, images, r.max_pixels).map_err(DiffError::from)?;
    let passed = results.iter().all(|p| p.passed());
    if let Some(dir) = &r.report {
        html::write_report(dir, a, b, &results, t, r.self_contained)
            .map_err(|e| format!("cannot write the report in {}: {e}", dir.display()))?;
    }
    write_ci_files(r, &results, r.report.as_deref())?;
    if r.accept {
        notes = accept(a, b, &results).map_err(|e| format!("accepting failed: {e}"))?;
        if notes.is_empty() {
            notes.push("nothing to accept: every pair is within tolerance".into());
        }
    }
    let stdout = if r.json {
        let value = serde_json::json!({
            "passed": passed,
            "tolerance": t,
            "config": config_path.map(|p| p.display().to_string()),
            "pairs": results,
        });
        format!("{value}\n")
    } else {
        formats::text_summary(&results)
    };
    Ok(DiffOutcome {
        passed,
        stdout,
        notes,
    })
}

/// Writes the JUnit and Markdown files, if asked for.
fn write_ci_files(
    r: &DiffRequest,
    results: &[super::report::PairResult],
    report: Option<&Path>,
) -> Result<(), String> {
    if let Some(path) = &r.junit {
        let suite = format!("rotviz diff {}", r.actual.display());
        write_file(path, formats::junit(results, &suite).as_bytes())?;
    }
    if let Some(path) = &r.summary {
        // Link into the report relative to where the summary is, when both are files here.
        let link = report.map(|dir| {
            let index = dir.join("index.html");
            let base = path.parent().unwrap_or(Path::new(""));
            index
                .strip_prefix(base)
                .unwrap_or(&index)
                .display()
                .to_string()
        });
        write_file(
            path,
            formats::markdown(results, &r.tolerance, link.as_deref()).as_bytes(),
        )?;
    }
    Ok(())
}
