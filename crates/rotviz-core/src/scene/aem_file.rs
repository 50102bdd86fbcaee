//! CCSDS Attitude Ephemeris Messages (AEM, CCSDS 504.0-B, the KVN text form): the quaternion
//! segments of a spacecraft's attitude file, read as R, body to space.
//!
//! Each segment's metadata names its frames (`REF_FRAME_A`, `REF_FRAME_B`) and the way the
//! quaternion turns (`ATTITUDE_DIR` A2B or B2A); the body frame is the one named `SC_BODY…`
//! (else frame B). A quaternion from the inertial frame to the body (Q1, Q2, Q3 the vector part,
//! QC the scalar) turns the inertial axes onto the body's: taken as x, y, z, w it is R, with
//! x_space = R·x_body (the attitude matrix of the ADM's quaternion is Rᵀ, the chapter's A).
//! The other way round it is Rᵀ. `QUATERNION_TYPE = FIRST` puts QC first (AEM 1.0).

use super::log_file::LogError;

/// The samples: seconds from the first epoch, and R as w, x, y, z.
#[derive(Debug, Default)]
pub(super) struct AemSamples {
    pub(super) seconds: Vec<f64>,
    pub(super) quaternions: Vec<[f64; 4]>,
    pub(super) lines: Vec<u64>,
}

/// Days since 2000-01-01 and seconds into the day of an epoch `YYYY-MM-DDThh:mm:ss[.fff]` or
/// `YYYY-DDDThh:mm:ss[.fff]` (day of year), leap seconds not counted. Kept apart, so that
/// differences of epochs keep the file's decimals (seconds since 2000 as one f64 would round
/// them to 10⁻⁷ s).
fn epoch(text: &str) -> Option<(i64, f64)> {
    let (date, time) = text.split_once('T')?;
    let mut parts = date.split('-');
    let year: i64 = parts.next()?.parse().ok()?;
    let second: &str = parts.next()?;
    let day_of_year = match parts.next() {
        Some(day) => {
            let (month, day): (i64, i64) = (second.parse().ok()?, day.parse().ok()?);
            if !(1..=12).contains(&month) || !(1..=31).contains(&day) {
                return None;
            }
            let leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
            const BEFORE: [i64; 12] = [0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334];
            BEFORE[month as usize - 1] + day + i64::from(leap && month > 2)
        }
        None => second.parse().ok().filter(|d| (1..=366).contains(d))?,
    };
    let mut clock = time.trim_end_matches('Z').split(':');
    let hours: i64 = clock.next()?.parse().ok()?;
    let minutes: i64 = clock.next()?.parse().ok()?;
    let seconds: f64 = clock.next()?.parse().ok()?;
    if clock.next().is_some()
        || !(0..24).contains(&hours)
        || !(0..60).contains(&minutes)
        || !(0.0..61.0).contains(&seconds)
    {
        return None;
    }
    // Days from 2000-01-01 to the start of `year`.
    let y = year - 1;
    let days_before = |y: i64| y * 365 + y.div_euclid(4) - y.div_euclid(100) + y.div_euclid(400);
    let days = days_before(y) - days_before(1999) + day_of_year - 1;
    Some((days, ((hours * 60 + minutes) * 60) as f64 + seconds))
}

/// Seconds since 2000-01-01T00:00:00 (for the tests of `epoch`).
#[cfg(test)]
fn epoch_seconds(text: &str) -> Option<f64> {
    epoch(text).map(|(days, seconds)| days as f64 * 86400.0 + seconds)
}

fn at(line: u64, message: impl Into<String>) -> LogError {
    LogError {
        line: Some(line),
        message: message.into(),
    }
}

/// One segment's metadata, as far as the reading needs it.
#[derive(Default)]
struct Meta {
    frame_a: String,
    frame_b: String,
    direction: String,
    attitude_type: String,
    scalar_first: bool,
}

impl Meta {
    /// Whether the quaternion as written, taken as x, y, z, w, is R (body to space).
    fn body_to_space(&self, line: u64) -> Result<bool, LogError> {
        let body_is_a = self.frame_a.starts_with("SC_BODY") && !self.frame_b.starts_with("SC_BODY");
        match (self.direction.as_str(), body_is_a) {
            ("A2B", false) | ("B2A", true) => Ok(true),
            ("A2B", true) | ("B2A", false) => Ok(false),
            (other, _) => Err(at(
                line,
                format!("ATTITUDE_DIR is A2B or B2A, got {other:?}"),
            )),
        }
    }
}

/// Reads every quaternion segment of an AEM's text, at most `max_rows` samples.
pub(super) fn read(text: &str, max_rows: u64) -> Result<AemSamples, LogError> {
    let mut out = AemSamples::default();
    let mut meta = Meta::default();
    let mut in_meta = false;
    let mut in_data = false;
    let mut first: Option<(i64, f64)> = None;
    let mut to_space = true;
    let mut seen_header = false;
    for (index, raw) in text.lines().enumerate() {
        let line = index as u64 + 1;
        let trimmed = raw.trim();
        if trimmed.is_empty() || trimmed.starts_with("COMMENT") {
            continue;
        }
        if !seen_header {
            if !trimmed.starts_with("CCSDS_AEM_VERS") {
                return Err(at(
                    line,
                    "not a CCSDS AEM in KVN form: it starts with CCSDS_AEM_VERS = …",
                ));
            }
            seen_header = true;
            continue;
        }
        match trimmed {
            "META_START" => {
                meta = Meta::default();
                in_meta = true;
                continue;
            }
            "META_STOP" => {
                in_meta = false;
                if !meta.attitude_type.starts_with("QUATERNION") {
                    return Err(at(
                        line,
                        format!(
                            "ATTITUDE_TYPE {:?} is not read: rotviz reads the QUATERNION types (export the attitude as quaternions)",
                            meta.attitude_type
                        ),
                    ));
                }
                to_space = meta.body_to_space(line)?;
                continue;
            }
            "DATA_START" => {
                in_data = true;
                continue;
            }
            "DATA_STOP" => {
                in_data = false;
                continue;
            }
            _ => {}
        }
        if in_meta {
            let Some((key, value)) = trimmed.split_once('=') else {
                return Err(at(
                    line,
                    format!("a metadata line is KEY = value, got {trimmed:?}"),
                ));
            };
            let value = value.trim().to_string();
            match key.trim() {
                "REF_FRAME_A" | "Q_FRAME_A" => meta.frame_a = value,
                "REF_FRAME_B" | "Q_FRAME_B" => meta.frame_b = value,
                "ATTITUDE_DIR" | "Q_DIR" => meta.direction = value,
                "ATTITUDE_TYPE" => meta.attitude_type = value,
                "QUATERNION_TYPE" => meta.scalar_first = value == "FIRST",
                _ => {}
            }
            continue;
        }
        if !in_data {
            // Header keys (CREATION_DATE, ORIGINATOR, …) between the version and the segments.
            continue;
        }
        let words: Vec<&str> = trimmed.split_whitespace().collect();
        if words.len() < 5 {
            return Err(at(
                line,
                format!(
                    "{} values, where a quaternion line has an epoch and Q1 Q2 Q3 QC",
                    words.len()
                ),
            ));
        }
        let epoch = epoch(words[0]).ok_or_else(|| {
            at(
                line,
                format!(
                    "the epoch {:?} is not YYYY-MM-DDThh:mm:ss or YYYY-DDDThh:mm:ss",
                    words[0]
                ),
            )
        })?;
        let mut q = [0.0; 4];
        for (slot, word) in q.iter_mut().zip(&words[1..5]) {
            *slot = word
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| at(line, format!("{word:?} is not a finite number")))?;
        }
        // As written: Q1 Q2 Q3 QC (or QC Q1 Q2 Q3); as w, x, y, z of R.
        let [x, y, z, w] = if meta.scalar_first {
            [q[1], q[2], q[3], q[0]]
        } else {
            q
        };
        let (x, y, z) = if to_space { (x, y, z) } else { (-x, -y, -z) };
        if out.seconds.len() as u64 >= max_rows {
            return Err(at(
                line,
                format!(
                    "more than {max_rows} samples; raise `output.max_samples` to read them all"
                ),
            ));
        }
        let (day0, second0) = *first.get_or_insert(epoch);
        out.seconds
            .push((epoch.0 - day0) as f64 * 86400.0 + (epoch.1 - second0));
        out.quaternions.push([w, x, y, z]);
        out.lines.push(line);
    }
    if !seen_header {
        return Err(LogError {
            line: None,
            message: "the file is empty".into(),
        });
    }
    if out.seconds.is_empty() {
        return Err(LogError {
            line: None,
            message: "no quaternion data between DATA_START and DATA_STOP".into(),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn epochs_in_either_form_count_seconds_from_2000() {
        assert_eq!(epoch_seconds("2000-01-01T00:00:00"), Some(0.0));
        assert_eq!(
            epoch_seconds("2000-03-01T00:00:01.5"),
            Some((31.0 + 29.0) * 86400.0 + 1.5)
        );
        assert_eq!(
            epoch_seconds("2000-061T00:00:01.5"),
            epoch_seconds("2000-03-01T00:00:01.5")
        );
        assert_eq!(epoch_seconds("2001-01-01T00:00:00"), Some(366.0 * 86400.0));
        assert_eq!(epoch_seconds("1999-12-31T23:59:59"), Some(-1.0));
        assert_eq!(epoch_seconds("2000-13-01T00:00:00"), None);
        assert_eq!(epoch_seconds("yesterday"), None);
    }

    #[test]
    fn segments_read_with_their_direction_and_errors_name_the_line() {
        let aem = "CCSDS_AEM_VERS = 1.0\nCREATION_DATE = 2002-11-04T17:22:31\nORIGINATOR = X\n\nMETA_START\nREF_FRAME_A = EME2000\nREF_FRAME_B = SC_BODY_1\nATTITUDE_DIR = A2B\nTIME_SYSTEM = UTC\nATTITUDE_TYPE = QUATERNION\nQUATERNION_TYPE = LAST\nMETA_STOP\n\nDATA_START\n1996-11-28T21:29:07.255 0.6 0 0 0.8\n1996-11-28T21:29:08.255 0 0 0.6 0.8\nDATA_STOP\n";
        let read = read(aem, 10).unwrap();
        assert_eq!(read.seconds, [0.0, 1.0]);
        assert_eq!(read.quaternions[0], [0.8, 0.6, 0.0, 0.0]);
        assert_eq!(read.lines, [15, 16]);
        let b2a = aem
            .replace("A2B", "B2A")
            .replace("QUATERNION_TYPE = LAST", "QUATERNION_TYPE = FIRST");
        let read = super::read(&b2a, 10).unwrap();
        assert_eq!(read.quaternions[0], [0.6, -0.0, -0.0, -0.8]);
        let euler = aem.replace("ATTITUDE_TYPE = QUATERNION", "ATTITUDE_TYPE = EULER_ANGLE");
        let e = super::read(&euler, 10).unwrap_err();
        assert_eq!(e.line, Some(12));
        let bad = aem.replace("21:29:08.255 0 0", "21:29:08.255 0 zero");
        assert_eq!(super::read(&bad, 10).unwrap_err().line, Some(16));
    }
}
