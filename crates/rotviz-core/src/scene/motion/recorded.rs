//! `type = "recorded"`: orientations from a log file beside the scene (CSV, TUM, EuRoC) or
//! written inline (`samples`), interpolated between the samples (`dynamics::recorded`).
//!
//! The data's rotation R takes body components to space components (`maps = "body_to_space"`,
//! as PX4, ROS, TUM and EuRoC write it) or the other way (`"space_to_body"`); the chapter's A
//! is Rᵀ. Euler-angle columns give A by their convention, as `rotviz convert` reads them.

use std::sync::Arc;

use glam::{DMat3, DQuat, DVec3};
use serde::Deserialize;

use super::{Reading, Triple};
use crate::dynamics::{Interpolation, Recording};
use crate::rotation::{Convention, EulerAngles};
use crate::scene::log_file::{self, Columns, LogError, LogFormat};
use crate::scene::spanned::S;
use crate::scene::{MotionSpec, SceneError};
use crate::text::short_number;

/// Which way the data's rotation maps components.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub(crate) enum Maps {
    /// x_space = R·x_body (PX4, ROS, TUM, EuRoC, scipy's `Rotation` of a body's attitude).
    #[default]
    BodyToSpace,
    /// x_body = R·x_space (the chapter's A itself).
    SpaceToBody,
}

/// The unit of the time column (or of `samples`' first number).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub(crate) enum TimeUnit {
    /// Seconds.
    #[default]
    S,
    /// Milliseconds.
    Ms,
    /// Microseconds (PX4's).
    Us,
    /// Nanoseconds (EuRoC's, ROS's).
    Ns,
}

impl TimeUnit {
    fn seconds(self) -> f64 {
        match self {
            TimeUnit::S => 1.0,
            TimeUnit::Ms => 1e-3,
            TimeUnit::Us => 1e-6,
            TimeUnit::Ns => 1e-9,
        }
    }
}

/// The unit of Euler-angle columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub(crate) enum AngleUnit {
    /// Radians.
    #[default]
    Rad,
    /// Degrees.
    Deg,
}

/// What a gap longer than `max_gap` is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub(crate) enum Gaps {
    /// An error: the log is missing data.
    #[default]
    Error,
    /// The last sample before it held across it.
    Hold,
}

/// The keys only a CSV file's columns take.
const COLUMN_KEYS: [&str; 8] = [
    "time",
    "rate",
    "time_unit",
    "quaternion",
    "euler",
    "euler_convention",
    "angle_unit",
    "matrix",
];

/// A quaternion's norm may be off by this much (then it is normalised); more is an error.
const NORM_TOLERANCE: f64 = 1e-3;
/// How far a matrix may be from a rotation (largest entry of RᵀR − I).
const ORTHOGONAL_TOLERANCE: f64 = 1e-6;

/// The orientation samples, before the time window and the interpolation.
struct Samples {
    /// Data seconds.
    times: Vec<f64>,
    /// R, body to space.
    rotations: Vec<DQuat>,
    omega: Option<Vec<DVec3>>,
    /// Where each sample was read: its line of the file, or (inline) its row from 1.
    places: Vec<u64>,
    /// What `places` count: "line" or "`samples` row".
    place_word: &'static str,
}

pub(super) fn read(r: &Reading) -> Result<(MotionSpec, f64), SceneError> {
    let m = r.m;
    let cx = r.cx;
    if let Some(d) = &m.duration {
        return Err(cx.spanned(
            d,
            "a recorded motion lasts as long as its samples (at `speed`); cut it with `start` and `end`, seconds of data",
        ));
    }
    let samples = match (&m.file, &m.samples) {
        (Some(_), Some(s)) => return Err(cx.spanned(s, "give `file` or `samples`, not both")),
        (None, None) => {
            return Err(r.missing(
                "a recorded motion needs `file` (a log beside the scene file) or `samples` = [[t, w, x, y, z], …]",
            ));
        }
        (None, Some(s)) => inline(r, s)?,
        (Some(file), None) => from_file(r, file)?,
    };
    let (start, end, speed) = window(r)?;
    let first = *samples
        .times
        .first()
        .ok_or_else(|| r.missing("the log holds no samples"))?;
    let keep: Vec<usize> = (0..samples.times.len())
        .filter(|&i| {
            let since = samples.times[i] - first;
            since >= start && end.is_none_or(|end| since <= end)
        })
        .collect();
    let pick = |v: &[f64]| keep.iter().map(|&i| v[i]).collect::<Vec<_>>();
    let times = pick(&samples.times);
    let rotations: Vec<DQuat> = keep.iter().map(|&i| samples.rotations[i]).collect();
    let omega: Option<Vec<DVec3>> = samples
        .omega
        .as_ref()
        .map(|w| keep.iter().map(|&i| w[i]).collect());
    let max_gap = match &m.max_gap {
        Some(g) => cx.positive("max_gap", g)?,
        None => 1.0,
    };
    let hold_gaps = m.gaps.as_ref().is_some_and(|g| *g.get_ref() == Gaps::Hold);
    let interpolation = m
        .interpolation
        .as_ref()
        .map_or(Interpolation::default(), |i| *i.get_ref());
    let at = m.file.as_ref().map_or_else(
        || m.samples.as_ref().map_or(r.table, |s| s.span().start),
        |f| f.span().start,
    );
    let recording = Recording::new(
        &times,
        &rotations,
        omega.as_deref(),
        interpolation,
        speed,
        max_gap,
        hold_gaps,
    )
    .map_err(|e| {
        let place = keep
            .get(e.index)
            .map(|&i| format!("{} {}: ", samples.place_word, samples.places[i]))
            .unwrap_or_default();
        let window = if keep.len() < samples.times.len() {
            " (of the samples kept by `start` and `end`)"
        } else {
            ""
        };
        cx.at(at, format!("{place}{}{window}", e.message))
    })?;
    let duration = recording.duration();
    if !duration.is_finite() {
        let at = m.speed.as_ref().map_or(at, |s| s.span().start);
        return Err(cx.at(
            at,
            format!(
                "at `speed` = {}, the samples would last longer than any film",
                short_number(speed)
            ),
        ));
    }
    Ok((MotionSpec::Recorded(Arc::new(recording)), duration))
}

/// `start`, `end` (seconds of data after the first sample) and `speed`.
fn window(r: &Reading) -> Result<(f64, Option<f64>, f64), SceneError> {
    let m = r.m;
    let cx = r.cx;
    let start = match &m.start {
        Some(s) if !(s.get_ref().is_finite() && *s.get_ref() >= 0.0) => {
            return Err(cx.spanned(
                s,
                format!(
                    "`start` is seconds of data to skip, 0 or more, got {}",
                    short_number(*s.get_ref())
                ),
            ));
        }
        Some(s) => *s.get_ref(),
        None => 0.0,
    };
    let end = match &m.end {
        Some(e) if !(e.get_ref().is_finite() && *e.get_ref() > start) => {
            return Err(cx.spanned(
                e,
                format!(
                    "`end` must be a number of seconds after `start` ({}), got {}",
                    short_number(start),
                    short_number(*e.get_ref())
                ),
            ));
        }
        Some(e) => Some(*e.get_ref()),
        None => None,
    };
    let speed = match &m.speed {
        Some(s) => cx.positive("speed", s)?,
        None => 1.0,
    };
    Ok((start, end, speed))
}

/// `samples = [[t, w, x, y, z], …]` (or with ω: `[t, w, x, y, z, ωx, ωy, ωz]`).
fn inline(r: &Reading, rows: &S<Vec<Vec<f64>>>) -> Result<Samples, SceneError> {
    let m = r.m;
    let cx = r.cx;
    if let Some((key, at)) = m.given().into_iter().find(|(key, _)| {
        ["format", "omega", "topic"].contains(key)
            || (COLUMN_KEYS.contains(key) && *key != "time_unit")
    }) {
        return Err(cx.at(
            at,
            format!("`{key}` names a log file's columns; inline `samples` are [t, w, x, y, z] rows (with ωx, ωy, ωz after them for measured rates)"),
        ));
    }
    let unit = time_unit(r);
    let width = rows.get_ref().first().map_or(5, Vec::len);
    let mut out = Samples {
        times: Vec::new(),
        rotations: Vec::new(),
        omega: (width == 8).then(Vec::new),
        places: Vec::new(),
        place_word: "`samples` row",
    };
    if rows.get_ref().len() as u64 > r.limits.max_samples {
        return Err(cx.spanned(
            rows,
            format!(
                "more than {} samples; raise `output.max_samples`",
                r.limits.max_samples
            ),
        ));
    }
    for (i, row) in rows.get_ref().iter().enumerate() {
        let place = format!("`samples` row {}", i + 1);
        if row.len() != width || !(width == 5 || width == 8) {
            return Err(cx.spanned(
                rows,
                format!("{place} has {} numbers, where each row is [t, w, x, y, z] (5), or with measured ωx, ωy, ωz after them (8), all rows alike", row.len()),
            ));
        }
        if let Some(v) = row.iter().find(|v| !v.is_finite()) {
            return Err(cx.spanned(
                rows,
                format!("{place}: {} is not a finite number", short_number(*v)),
            ));
        }
        out.times.push(row[0] * unit);
        let q = unit_quaternion([row[1], row[2], row[3], row[4]])
            .map_err(|e| cx.spanned(rows, format!("{place}: {e}")))?;
        out.rotations.push(oriented(r, q));
        if let Some(w) = &mut out.omega {
            w.push(DVec3::new(row[5], row[6], row[7]));
        }
        out.places.push(i as u64 + 1);
    }
    Ok(out)
}

fn time_unit(r: &Reading) -> f64 {
    r.m.time_unit
        .as_ref()
        .map_or(TimeUnit::S, |u| *u.get_ref())
        .seconds()
}

/// R from a quaternion as `maps` says the data has it.
fn oriented(r: &Reading, q: DQuat) -> DQuat {
    match r.m.maps.as_ref().map_or(Maps::default(), |m| *m.get_ref()) {
        Maps::BodyToSpace => q,
        Maps::SpaceToBody => q.conjugate(),
    }
}

/// A quaternion w, x, y, z of norm within [`NORM_TOLERANCE`] of 1, normalised.
fn unit_quaternion([w, x, y, z]: [f64; 4]) -> Result<DQuat, String> {
    let q = DQuat::from_xyzw(x, y, z, w);
    let norm = q.length();
    if (norm - 1.0).abs() > NORM_TOLERANCE {
        return Err(format!(
            "the quaternion [{w}, {x}, {y}, {z}] (w, x, y, z) has norm {norm}, not 1 (within {NORM_TOLERANCE})"
        ));
    }
    Ok(q / norm)
}

/// The samples of the log file `file`, beside the scene file.
fn from_file(r: &Reading, file: &S<String>) -> Result<Samples, SceneError> {
    use std::io::Read;
    let cx = r.cx;
    let Some(folder) = cx.folder else {
        return Err(cx.spanned(file, "a log is read from a file beside the scene file; this scene has none (a preset, text, or a scene sent to `rotviz serve`, which reads no files of its own): write the samples inline, `samples = [[t, w, x, y, z], …]`"));
    };
    let path = folder.join(file.get_ref());
    let fail = |message: String| cx.spanned(file, format!("{}: {message}", path.display()));
    let limit = r.limits.max_log_bytes;
    let handle =
        std::fs::File::open(&path).map_err(|e| fail(format!("cannot read the log: {e}")))?;
    // The whole file at once, not by doubling (a log is tens of megabytes).
    let size = handle.metadata().map_or(0, |m| m.len()).min(limit) as usize;
    let mut bytes = Vec::with_capacity(size + 1);
    handle
        .take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| fail(format!("cannot read the log: {e}")))?;
    if bytes.len() as u64 > limit {
        return Err(fail(format!(
            "larger than {limit} bytes; raise `output.max_log_bytes` to read it"
        )));
    }
    let format = match &r.m.format {
        Some(f) => *f.get_ref(),
        None => {
            let head = String::from_utf8_lossy(&bytes[..bytes.len().min(256)]);
            LogFormat::from_name(&path, &head).ok_or_else(|| {
                fail("say its `format` (csv, tum, euroc or ulog): the name's extension does not (.csv is CSV, or EuRoC where its header starts `#timestamp`; .tum and .txt are TUM; .ulg is ULog)".into())
            })?
        }
    };
    // Only the formats of several messages name one of them.
    let several = matches!(format, LogFormat::Ulog | LogFormat::Mcap);
    if let (Some(topic), false) = (&r.m.topic, several) {
        return Err(cx.spanned(
            topic,
            format!(
                "`topic` names a ULog message or an MCAP topic; format {} has one stream",
                format.name()
            ),
        ));
    }
    let topic = r.m.topic.as_ref().map(|t| t.get_ref().as_str());
    if format == LogFormat::Ulog {
        refuse_column_keys(r, format)?;
        return from_ulog(r, &bytes, topic.unwrap_or("vehicle_attitude"), &fail);
    }
    if format == LogFormat::Mcap {
        refuse_column_keys(r, format)?;
        return from_mcap(r, &bytes, topic, &fail);
    }
    let text = String::from_utf8(bytes).map_err(|e| {
        fail(format!(
            "not UTF-8 text (byte {})",
            e.utf8_error().valid_up_to()
        ))
    })?;
    let at_line = |e: LogError| match e.line {
        Some(line) => fail(format!("line {line}: {}", e.message)),
        None => fail(e.message),
    };
    let max = r.limits.max_samples;
    match format {
        LogFormat::Csv => from_csv(r, &text, &fail),
        LogFormat::Ulog | LogFormat::Mcap => unreachable!("read from its bytes above"),
        LogFormat::Aem => {
            refuse_column_keys(r, format)?;
            if let Some(maps) = &r.m.maps {
                return Err(cx.spanned(maps, "`maps` does not apply to an AEM: each segment's REF_FRAME_A, REF_FRAME_B and ATTITUDE_DIR say which way its quaternions turn"));
            }
            let log = crate::scene::aem_file::read(&text, max).map_err(at_line)?;
            let mut rotations = Vec::with_capacity(log.seconds.len());
            for (q, &line) in log.quaternions.iter().zip(&log.lines) {
                let q = unit_quaternion(*q).map_err(|message| {
                    at_line(LogError {
                        line: Some(line),
                        message,
                    })
                })?;
                rotations.push(q);
            }
            Ok(Samples {
                times: log.seconds,
                rotations,
                omega: None,
                places: log.lines,
                place_word: "line",
            })
        }
        LogFormat::Tum | LogFormat::Euroc => {
            refuse_column_keys(r, format)?;
            let (columns, unit) = if format == LogFormat::Tum {
                (log_file::tum_columns(&text, max).map_err(at_line)?, 1.0)
            } else {
                (log_file::euroc_columns(&text, max).map_err(at_line)?, 1e-9)
            };
            quaternion_samples(r, &columns, unit, None, &fail, &at_line)
        }
    }
}

/// A CSV key given for a format whose columns are fixed is an error at its line.
fn refuse_column_keys(r: &Reading, format: LogFormat) -> Result<(), SceneError> {
    match r
        .m
        .given()
        .into_iter()
        .find(|(key, _)| COLUMN_KEYS.contains(key) || *key == "omega")
    {
        Some((key, at)) => Err(r.cx.at(
            at,
            format!(
                "`{key}` does not apply to format {}: its columns, units and conventions are fixed (docs/scene-format.md)",
                format.name()
            ),
        )),
        None => Ok(()),
    }
}

/// The samples of a ULog's message `topic`: microseconds, q = w, x, y, z (FRD body to NED),
/// and `vehicle_angular_velocity` as the measured ω where the log has it.
fn from_ulog(
    r: &Reading,
    bytes: &[u8],
    topic: &str,
    fail: &dyn Fn(String) -> SceneError,
) -> Result<Samples, SceneError> {
    let log = crate::scene::ulog_file::read(bytes, topic, r.limits.max_samples)
        .map_err(|e| fail(e.message))?;
    stamped(
        r,
        &log.micros,
        1e-6,
        &log.quaternions,
        log.omega,
        "sample",
        fail,
    )
}

/// Samples at whole-number stamps (`tick` seconds each; kept exact as offsets from the
/// first), quaternions w, x, y, z, and the measured ω where the file has it; `word` names a
/// sample in errors.
fn stamped(
    r: &Reading,
    stamps: &[u64],
    tick: f64,
    quaternions: &[[f64; 4]],
    omega: Option<Vec<[f64; 3]>>,
    word: &'static str,
    fail: &dyn Fn(String) -> SceneError,
) -> Result<Samples, SceneError> {
    let first = stamps[0];
    let mut rotations = Vec::with_capacity(stamps.len());
    for (i, q) in quaternions.iter().enumerate() {
        let q = unit_quaternion(*q).map_err(|e| fail(format!("{word} {}: {e}", i + 1)))?;
        rotations.push(oriented(r, q));
    }
    Ok(Samples {
        times: stamps
            .iter()
            .map(|&s| s.wrapping_sub(first) as f64 * tick)
            .collect(),
        rotations,
        omega: omega.map(|w| w.into_iter().map(DVec3::from_array).collect()),
        places: (1..=stamps.len() as u64).collect(),
        place_word: word,
    })
}

/// The samples of an MCAP file's topic (the first of a type rotviz reads where none is named):
/// header stamps (ns), quaternions (x, y, z, w in the message; body to the header's frame),
/// and the angular velocity of odometry and IMU messages as the measured ω.
#[cfg(not(target_arch = "wasm32"))]
fn from_mcap(
    r: &Reading,
    bytes: &[u8],
    topic: Option<&str>,
    fail: &dyn Fn(String) -> SceneError,
) -> Result<Samples, SceneError> {
    let log = crate::scene::mcap_file::read(bytes, topic, r.limits.max_samples)
        .map_err(|e| fail(e.message))?;
    stamped(
        r,
        &log.nanos,
        1e-9,
        &log.quaternions,
        log.omega,
        "message",
        fail,
    )
}

#[cfg(target_arch = "wasm32")]
fn from_mcap(
    _: &Reading,
    _: &[u8],
    _: Option<&str>,
    fail: &dyn Fn(String) -> SceneError,
) -> Result<Samples, SceneError> {
    Err(fail("MCAP files are not read in the browser".into()))
}

/// Samples from columns t, w, x, y, z (and ωx, ωy, ωz at `omega`).
fn quaternion_samples(
    r: &Reading,
    columns: &Columns,
    unit: f64,
    omega: Option<usize>,
    fail: &dyn Fn(String) -> SceneError,
    at_line: &dyn Fn(LogError) -> SceneError,
) -> Result<Samples, SceneError> {
    let v = &columns.values;
    let mut out = Samples {
        times: v[0].iter().map(|t| t * unit).collect(),
        rotations: Vec::with_capacity(columns.rows()),
        omega: omega.map(|_| Vec::with_capacity(columns.rows())),
        places: columns.lines.clone(),
        place_word: "line",
    };
    for (i, &line) in columns.lines.iter().enumerate() {
        let q = unit_quaternion([v[1][i], v[2][i], v[3][i], v[4][i]]).map_err(|message| {
            at_line(LogError {
                line: Some(line),
                message,
            })
        })?;
        out.rotations.push(oriented(r, q));
        if let (Some(w), Some(at)) = (&mut out.omega, omega) {
            w.push(DVec3::new(v[at][i], v[at + 1][i], v[at + 2][i]));
        }
    }
    if out.times.is_empty() {
        return Err(fail("the log holds no samples".into()));
    }
    Ok(out)
}

/// Names of `count` columns given as a key's strings.
fn column_names<'a>(
    r: &Reading,
    key: &str,
    value: &'a S<Triple>,
    count: usize,
) -> Result<Vec<&'a str>, SceneError> {
    match value.get_ref() {
        Triple::Columns(names) if names.len() == count => {
            Ok(names.iter().map(String::as_str).collect())
        }
        Triple::Columns(names) => Err(r.cx.spanned(
            value,
            format!("`{key}` names {count} columns, got {}", names.len()),
        )),
        Triple::Numbers(_) => Err(r.cx.spanned(
            value,
            format!("`{key}` of a recorded motion names the file's columns (strings), not numbers"),
        )),
    }
}

/// Which of a CSV log's columns hold the orientation, and as what: one of `quaternion`,
/// `euler` and `matrix` (`qw`, `qx`, `qy`, `qz` by default, where the file has them).
fn orientation_columns<'a>(
    r: &'a Reading,
    names: &[String],
    fail: &dyn Fn(String) -> SceneError,
) -> Result<Kind<'a>, SceneError> {
    let m = r.m;
    let cx = r.cx;
    let given = [
        m.quaternion.is_some(),
        m.euler.is_some(),
        m.matrix.is_some(),
    ];
    if given.iter().filter(|g| **g).count() > 1 {
        let at = [
            m.quaternion.as_ref().map(|q| q.span().start),
            m.euler.as_ref().map(|e| e.span().start),
            m.matrix.as_ref().map(|x| x.span().start),
        ]
        .into_iter()
        .flatten()
        .max()
        .unwrap_or(r.table);
        return Err(cx.at(at, "give one of `quaternion`, `euler` and `matrix`"));
    }
    let default_quaternion = ["qw", "qx", "qy", "qz"];
    let kind = if let Some(q) = &m.quaternion {
        let names = q.get_ref();
        if names.len() != 4 {
            return Err(cx.spanned(
                q,
                format!(
                    "`quaternion` names 4 columns, w, x, y, z in that order, got {}",
                    names.len()
                ),
            ));
        }
        Kind::Quaternion(names.iter().map(String::as_str).collect())
    } else if let Some(e) = &m.euler {
        Kind::Euler(column_names(r, "euler", e, 3)?)
    } else if let Some(x) = &m.matrix {
        let names = x.get_ref();
        if names.len() != 9 {
            return Err(cx.spanned(
                x,
                format!("`matrix` names 9 columns, row by row, got {}", names.len()),
            ));
        }
        Kind::Matrix(names.iter().map(String::as_str).collect())
    } else if default_quaternion
        .iter()
        .all(|q| names.iter().any(|n| n == q))
    {
        Kind::Quaternion(default_quaternion.to_vec())
    } else {
        return Err(fail(format!(
            "name the orientation's columns: `quaternion = [\"w\", \"x\", \"y\", \"z\"]` (in that order), `euler = [...]` or `matrix = [...]`; the columns are {}",
            log_file::listed(names)
        )));
    };
    if !matches!(kind, Kind::Euler(_)) {
        for (key, value) in [
            (
                "euler_convention",
                m.euler_convention.as_ref().map(|v| v.span().start),
            ),
            ("angle_unit", m.angle_unit.as_ref().map(|v| v.span().start)),
        ] {
            if let Some(at) = value {
                return Err(cx.at(at, format!("`{key}` is for Euler-angle columns (`euler`)")));
            }
        }
    } else if let Some(maps) = &m.maps {
        return Err(cx.spanned(maps, "`maps` does not apply to Euler angles: their convention says what they give (`euler_convention`, as `rotviz convert` reads it)"));
    }
    Ok(kind)
}

/// What a CSV log's orientation columns hold.
enum Kind<'a> {
    Quaternion(Vec<&'a str>),
    Euler(Vec<&'a str>),
    Matrix(Vec<&'a str>),
}

/// R (body to space) at each row of a CSV log's orientation columns, from `at` on.
// Each row is read across several columns, by its index.
#[allow(clippy::needless_range_loop)]
fn rotations_of(
    r: &Reading,
    kind: &Kind,
    columns: &Columns,
    orientation_at: usize,
    at_line: &dyn Fn(LogError) -> SceneError,
) -> Result<Vec<DQuat>, SceneError> {
    let m = r.m;
    let cx = r.cx;
    let line = |i: usize| columns.lines[i];
    let row_error = |i: usize, message: String| {
        at_line(LogError {
            line: Some(line(i)),
            message,
        })
    };
    let rows = columns.rows();
    let v = &columns.values;
    let mut rotations = Vec::with_capacity(rows);
    match &kind {
        Kind::Quaternion(c) => {
            for i in 0..rows {
                let q = unit_quaternion(std::array::from_fn(|k| v[orientation_at + k][i]))
                    .map_err(|e| row_error(i, e))?;
                rotations.push(oriented(r, q));
            }
            if let Some(warning) = order_warning(&v[orientation_at..orientation_at + 4], c) {
                cx.warn(
                    m.quaternion.as_ref().map_or(r.table, |q| q.span().start),
                    warning,
                );
            }
        }
        Kind::Matrix(_) => {
            for i in 0..rows {
                let e = |k: usize| v[orientation_at + k][i];
                let given =
                    DMat3::from_cols_array(&[e(0), e(3), e(6), e(1), e(4), e(7), e(2), e(5), e(8)]);
                let off = max_entry(given.transpose() * given - DMat3::IDENTITY);
                if off > ORTHOGONAL_TOLERANCE {
                    return Err(row_error(
                        i,
                        format!("the matrix is not a rotation: RᵀR differs from I by {off:e}"),
                    ));
                }
                if given.determinant() < 0.0 {
                    return Err(row_error(
                        i,
                        "the matrix has determinant −1: a reflection, not a rotation".into(),
                    ));
                }
                let q = DQuat::from_mat3(&given).normalize();
                rotations.push(oriented(r, q));
            }
        }
        Kind::Euler(_) => {
            let convention = match &m.euler_convention {
                Some(c) => c
                    .get_ref()
                    .parse::<Convention>()
                    .map_err(|e| cx.spanned(c, format!("`euler_convention`: {e}")))?,
                None => Convention::TEXTBOOK,
            };
            let scale = match m
                .angle_unit
                .as_ref()
                .map_or(AngleUnit::Rad, |u| *u.get_ref())
            {
                AngleUnit::Rad => 1.0,
                AngleUnit::Deg => std::f64::consts::PI / 180.0,
            };
            for i in 0..rows {
                let angle = |k: usize| v[orientation_at + k][i] * scale;
                let a = convention.matrix(EulerAngles::new(angle(0), angle(1), angle(2)));
                rotations.push(DQuat::from_mat3(&a.transpose()).normalize());
            }
        }
    }
    Ok(rotations)
}

/// The samples of a CSV log, by its columns' names.
fn from_csv(
    r: &Reading,
    text: &str,
    fail: &dyn Fn(String) -> SceneError,
) -> Result<Samples, SceneError> {
    let m = r.m;
    let cx = r.cx;
    let (names, delimiter) = log_file::csv_header(text).map_err(|e| fail(e.message))?;
    let at_line = |e: LogError| match e.line {
        Some(line) => fail(format!("line {line}: {}", e.message)),
        None => fail(e.message),
    };
    // The time column, or rows at a constant rate.
    let time: Option<String> = match (&m.time, &m.rate) {
        (Some(_), Some(rate)) => return Err(cx.spanned(rate, "give `time` (a column) or `rate` (Hz), not both")),
        (Some(t), None) => Some(t.get_ref().clone()),
        (None, Some(_)) => None,
        (None, None) => Some(
            ["t", "time", "timestamp"]
                .into_iter()
                .find(|n| names.iter().any(|c| c == n))
                .ok_or_else(|| fail(format!("no time column: name it with `time = \"…\"`, or give `rate` (Hz) for rows at equal steps; the columns are {}", log_file::listed(&names))))?
                .to_string(),
        ),
    };
    let rate = m
        .rate
        .as_ref()
        .map(|rate| cx.positive("rate", rate))
        .transpose()?;
    let kind = orientation_columns(r, &names, fail)?;
    let omega = m
        .omega
        .as_ref()
        .map(|w| column_names(r, "omega", w, 3))
        .transpose()?;
    // Every column wanted, time first, then the orientation's, then ω's.
    let mut wanted: Vec<&str> = Vec::new();
    wanted.extend(time.as_deref());
    let orientation_at = wanted.len();
    match &kind {
        Kind::Quaternion(c) | Kind::Euler(c) | Kind::Matrix(c) => wanted.extend(c.iter().copied()),
    }
    let omega_at = wanted.len();
    wanted.extend(omega.iter().flatten().copied());
    let indices = wanted
        .iter()
        .map(|name| log_file::find_column(&names, name))
        .collect::<Result<Vec<_>, _>>()
        .map_err(fail)?;
    let columns = log_file::csv_columns(
        text,
        delimiter,
        &wanted,
        &indices,
        time.is_some(),
        r.limits.max_samples,
    )
    .map_err(at_line)?;
    let v = &columns.values;
    let rows = columns.rows();
    if rows == 0 {
        return Err(fail("the log holds no samples".into()));
    }
    let unit = time_unit(r);
    let times: Vec<f64> = match rate {
        Some(rate) => (0..rows).map(|i| i as f64 / rate).collect(),
        None => v[0].iter().map(|t| t * unit).collect(),
    };
    let rotations = rotations_of(r, &kind, &columns, orientation_at, &at_line)?;
    let omega = omega.map(|_| {
        (0..rows)
            .map(|i| DVec3::new(v[omega_at][i], v[omega_at + 1][i], v[omega_at + 2][i]))
            .collect()
    });
    Ok(Samples {
        times,
        rotations,
        omega,
        places: columns.lines.clone(),
        place_word: "line",
    })
}

fn max_entry(m: DMat3) -> f64 {
    m.to_cols_array()
        .iter()
        .fold(0.0, |most, v| most.max(v.abs()))
}

/// A warning where the column declared w stays near 0 while another stays near ±1: the order
/// is likely x, y, z, w (or w written last).
fn order_warning(q: &[Vec<f64>], names: &[&str]) -> Option<String> {
    let mean_abs = |c: &Vec<f64>| c.iter().map(|v| v.abs()).sum::<f64>() / c.len() as f64;
    let means: Vec<f64> = q.iter().map(mean_abs).collect();
    let (big, _) = means
        .iter()
        .enumerate()
        .skip(1)
        .max_by(|a, b| a.1.total_cmp(b.1))?;
    if means[0] < 0.1 && means[big] > 0.9 {
        // The one near ±1 first, the others in the order given.
        let mut order: Vec<&str> = names.to_vec();
        let w = order.remove(big);
        order.insert(0, w);
        return Some(format!(
            "`{}`, declared w, stays near 0 while `{}` stays near ±1: the columns are likely in another order; w first would be quaternion = [{}]",
            names[0],
            names[big],
            order
                .iter()
                .map(|n| format!("\"{n}\""))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    None
}
