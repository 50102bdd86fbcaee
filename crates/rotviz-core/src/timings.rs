//! Where a run's time goes: per-stage totals, kept only when asked (`--timings` or
//! `ROTVIZ_TIMINGS=1`) and printed on stderr at the end. A stage run on several threads adds up
//! the time of every thread (PNG encode and write on the encoder threads; on lavapipe a
//! sequence's adapter init, submit and readback on two devices' threads), so it can exceed the
//! wall-clock time.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;

/// A stage of a render.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Opening the graphics adapter and device, building pipelines.
    AdapterInit,
    /// Building each frame's primitives from the motion (the physics and the figure).
    FigureBuild,
    /// Tessellating, uploading and submitting a frame's draw (a GPU backend), or drawing it
    /// whole (the CPU backend).
    Submit,
    /// Of the submit: laying out and uploading the text.
    Text,
    /// Of the submit: the queue's submit call (software adapters draw inside it).
    QueueSubmit,
    /// Waiting for the device to finish and copying the image out.
    Readback,
    /// PNG encoding (worker threads).
    Encode,
    /// Writing files atomically (worker threads).
    Write,
    /// Animation encoders (APNG, GIF, MP4, ffmpeg's pipe).
    Animation,
    /// The vector backend: SVG, and PDF from it.
    Vector,
}

const STAGES: [(Stage, &str); 10] = [
    (Stage::AdapterInit, "adapter init"),
    (Stage::FigureBuild, "figure build"),
    (Stage::Submit, "draw / GPU submit"),
    (Stage::Text, "  · text layout"),
    (Stage::QueueSubmit, "  · queue submit"),
    (Stage::Readback, "readback wait"),
    (Stage::Encode, "PNG encode"),
    (Stage::Write, "file write"),
    (Stage::Animation, "animation encode"),
    (Stage::Vector, "vector (SVG/PDF)"),
];

static ENABLED: AtomicBool = AtomicBool::new(false);
static NANOS: [AtomicU64; 10] = [const { AtomicU64::new(0) }; 10];
static COUNTS: [AtomicU64; 10] = [const { AtomicU64::new(0) }; 10];

/// Starts keeping timings (from here on, for the whole process).
pub fn enable() {
    ENABLED.store(true, Ordering::Relaxed);
}

/// Whether `ROTVIZ_TIMINGS` asks for timings (any value but empty or 0).
pub fn requested_by_env() -> bool {
    std::env::var("ROTVIZ_TIMINGS").is_ok_and(|v| !v.is_empty() && v != "0")
}

/// Whether `ROTVIZ_TIMINGS` asks for timings.
pub fn enabled() -> bool {
    ENABLED.load(Ordering::Relaxed)
}

/// Runs `f`, adding its time to `stage` when timings are kept.
pub fn time<T>(stage: Stage, f: impl FnOnce() -> T) -> T {
    if !enabled() {
        return f();
    }
    let start = Instant::now();
    let out = f();
    add(stage, start.elapsed().as_nanos() as u64);
    out
}

/// Adds a measured duration to `stage` when timings are kept.
pub fn record(stage: Stage, elapsed: std::time::Duration) {
    if enabled() {
        add(stage, elapsed.as_nanos() as u64);
    }
}

fn add(stage: Stage, nanos: u64) {
    let i = stage as usize;
    NANOS[i].fetch_add(nanos, Ordering::Relaxed);
    COUNTS[i].fetch_add(1, Ordering::Relaxed);
}

/// The totals so far: (stage name, seconds, times entered), stages never entered left out.
pub fn totals() -> Vec<(&'static str, f64, u64)> {
    STAGES
        .iter()
        .filter_map(|&(stage, name)| {
            let count = COUNTS[stage as usize].load(Ordering::Relaxed);
            let nanos = NANOS[stage as usize].load(Ordering::Relaxed);
            (count > 0).then_some((name, nanos as f64 * 1e-9, count))
        })
        .collect()
}

/// The report printed at the end of a run that took `wall` seconds.
pub fn report(wall: f64) -> String {
    let mut out = format!("rotviz timings: wall {:.1} ms\n", wall * 1e3);
    for (name, seconds, count) in totals() {
        out += &format!(
            "  {name:<18} {:>9.1} ms  {count:>6} ×  {:>8.3} ms each\n",
            seconds * 1e3,
            seconds * 1e3 / count as f64
        );
    }
    out += "  (a stage on several threads sums their time)";
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stages_add_up_only_when_enabled() {
        // The only test that touches the process-wide totals.
        time(Stage::Vector, || {
            std::thread::sleep(std::time::Duration::from_millis(2))
        });
        assert!(
            totals()
                .iter()
                .all(|(name, _, _)| *name != "vector (SVG/PDF)")
        );
        enable();
        time(Stage::Vector, || {
            std::thread::sleep(std::time::Duration::from_millis(2))
        });
        time(Stage::Vector, || ());
        let (_, seconds, count) = totals()
            .into_iter()
            .find(|(name, _, _)| *name == "vector (SVG/PDF)")
            .unwrap();
        assert_eq!(count, 2);
        assert!(seconds >= 0.002, "{seconds}");
        assert!(report(0.01).contains("vector (SVG/PDF)"));
    }
}
