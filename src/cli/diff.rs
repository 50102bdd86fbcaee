//! `rotviz diff`: two PNG files or folders of frames compared, with reports and exit codes.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use super::{emit, note};

#[derive(Args)]
#[command(
    after_help = "Exit status: 0 within tolerance, 1 different (a size mismatch or a frame missing on \
either side counts as different), 2 bad input (unreadable, not a PNG).\n\n\
Default tolerance: fail when more than max(8, 0.02% of the pixels) exceed FLIP 0.2, or the FLIP mean \
exceeds 0.02. EXPECTED/diff.toml (or --config) can mask regions and set tolerances per file name.\n\n\
Examples:\n  rotviz diff expected.png actual.png --out diff.png\n  \
rotviz diff tests/golden out/run --report diff-report --junit diff-report/junit.xml\n  \
rotviz diff tests/reference-frames out/ci --accept"
)]
pub struct DiffArgs {
    /// Expected: a PNG file or a directory of PNG frames
    pub expected: PathBuf,
    /// Actual: a PNG file or a directory (frames are paired by file name)
    pub actual: PathBuf,
    /// Fail when the mean FLIP error exceeds this
    #[arg(long, default_value_t = 0.02, value_name = "X")]
    pub flip_mean: f64,
    /// The FLIP error above which a pixel counts as visibly different
    #[arg(long, default_value_t = 0.2, value_name = "L")]
    pub flip_level: f64,
    /// Fail when more pixels than this exceed --flip-level (default max(8, 0.02% of pixels))
    #[arg(long, value_name = "N")]
    pub flip_pixels: Option<u64>,
    /// Per-channel difference (0–255) above which a pixel counts in the channel metrics
    #[arg(long, default_value_t = 16, value_name = "T")]
    pub threshold: u8,
    /// Fail on any difference at all
    #[arg(long)]
    pub exact: bool,
    /// Print the metrics as JSON
    #[arg(long)]
    pub json: bool,
    /// Write a diff image (expected | FLIP heatmap | actual); for files only
    #[arg(long, value_name = "PATH")]
    pub out: Option<PathBuf>,
    /// Write DIR/index.html (directories): failures first with a slider, blink, heatmap and
    /// zoom; passing pairs one line each; images in DIR/img/
    #[arg(long, value_name = "DIR")]
    pub report: Option<PathBuf>,
    /// With --report: thumbnails of the passing pairs too
    #[arg(long, requires = "report")]
    pub report_all: bool,
    /// With --report: embed the images in index.html (one file to pass around)
    #[arg(long, requires = "report")]
    pub self_contained: bool,
    /// Write JUnit XML: one test case per frame pair (GitLab, Jenkins, GitHub reporters)
    #[arg(long, value_name = "FILE")]
    pub junit: Option<PathBuf>,
    /// Write a Markdown summary (e.g. to $GITHUB_STEP_SUMMARY): the worst ten, linked into
    /// the report
    #[arg(long, value_name = "FILE")]
    pub summary: Option<PathBuf>,
    /// Masks and per-file tolerances (default: EXPECTED/diff.toml when it exists)
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Copy the differing (and new) actual frames over the expected ones, saying each;
    /// refused under CI=true without --force
    #[arg(long)]
    pub accept: bool,
    /// Let --accept run under CI=true
    #[arg(long, requires = "accept")]
    pub force: bool,
    /// Refuse images of more pixels than this (checked from the PNG header, before decoding)
    #[arg(long, value_name = "N", default_value_t = rotviz_diff::DEFAULT_MAX_PIXELS)]
    pub max_pixels: u64,
}

/// Compares, writes what was asked, and says by the exit status whether the two agree (0),
/// differ (1), or could not be compared (2).
pub fn run(args: DiffArgs) -> ExitCode {
    let request = rotviz_diff::DiffRequest {
        expected: args.expected,
        actual: args.actual,
        tolerance: rotviz_diff::Tolerance {
            flip_mean: args.flip_mean,
            flip_level: args.flip_level,
            flip_pixels: args.flip_pixels,
            channel_threshold: args.threshold,
            exact: args.exact,
        },
        max_pixels: args.max_pixels,
        json: args.json,
        out: args.out,
        report: args.report,
        report_all: args.report_all,
        self_contained: args.self_contained,
        junit: args.junit,
        summary: args.summary,
        config: args.config,
        accept: args.accept,
        force: args.force,
        in_ci: std::env::var("CI").is_ok_and(|v| v == "true" || v == "1"),
    };
    let flag = |option: &str| format!("--{}", option.replace('_', "-"));
    let outcome = rotviz_diff::run(&request)
        .map_err(|e| e.worded(&flag))
        .and_then(|outcome| {
            for line in &outcome.notes {
                note(&format!("rotviz: {line}"));
            }
            emit(&outcome.stdout).map(|()| outcome.passed)
        });
    match outcome {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(message) => {
            note(&format!("rotviz: {message}"));
            ExitCode::from(2)
        }
    }
}
