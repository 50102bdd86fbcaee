//! PX4 ULog flight logs (the px4-ulog crate reads the container): a message's timestamps and
//! its quaternion `q[0..3]` (w, x, y, z; FRD body to NED), and the body rates of
//! `vehicle_angular_velocity` (`xyz[0..2]`, rad/s) where the log has them.
//!
//! The format: <https://docs.px4.io/main/en/dev_log/ulog_file_format.html>.

use super::log_file::LogError;

/// The samples of one message: time (µs) and w, x, y, z, with ω (body, rad/s) at each time
/// where the log records the angular velocity.
#[derive(Debug, Default)]
pub(super) struct UlogSamples {
    pub(super) micros: Vec<u64>,
    pub(super) quaternions: Vec<[f64; 4]>,
    pub(super) omega: Option<Vec<[f64; 3]>>,
}

/// The message names a log holds, for an error that lists them.
type Names = std::collections::BTreeSet<String>;

/// Where the records stop making a whole file: the offset of the first record that runs past
/// the end, if one does (a log cut short by power loss).
fn cut_at(bytes: &[u8]) -> Option<usize> {
    let mut at = 16;
    while at + 3 <= bytes.len() {
        let size = u16::from_le_bytes([bytes[at], bytes[at + 1]]) as usize;
        if at + 3 + size > bytes.len() {
            return Some(at);
        }
        at += 3 + size;
    }
    (at != bytes.len()).then_some(at)
}

/// Reads `topic`'s samples (instance 0) from a ULog file's bytes, at most `max_rows`.
pub(super) fn read(bytes: &[u8], topic: &str, max_rows: u64) -> Result<UlogSamples, LogError> {
    const MAGIC: [u8; 7] = [0x55, 0x4c, 0x6f, 0x67, 0x01, 0x12, 0x35];
    if bytes.len() < 16 || bytes[..7] != MAGIC {
        return Err(whole(
            "not a ULog file (it does not start with ULog's header)",
        ));
    }
    if let Some(at) = cut_at(bytes) {
        return Err(whole(format!(
            "the file is cut short: its record at byte {at} runs past the end ({} bytes); read {at} bytes of it",
            bytes.len()
        )));
    }
    // The container's reader indexes records by their declared sizes; a record shorter than
    // its kind must not take the process down with it.
    std::panic::catch_unwind(|| parse(bytes, topic, max_rows)).unwrap_or_else(|_| {
        Err(whole(
            "a record of the file is malformed (shorter than its kind)",
        ))
    })
}

fn whole(message: impl Into<String>) -> LogError {
    LogError {
        line: None,
        message: message.into(),
    }
}

fn parse(bytes: &[u8], topic: &str, max_rows: u64) -> Result<UlogSamples, LogError> {
    use px4_ulog::stream_parser::LogParser;
    let mut out = UlogSamples::default();
    let mut rates: Vec<(u64, [f64; 3])> = Vec::new();
    let mut names = Names::new();
    let mut problem: Option<String> = None;
    let mut callback = |msg: &px4_ulog::stream_parser::DataMessage| {
        let format = msg.flattened_format;
        let name = format.message_name();
        if !names.contains(name) {
            names.insert(name.to_string());
        }
        if problem.is_some() || msg.multi_id.value() != 0 {
            return;
        }
        let Some(stamp) = &format.timestamp_field else {
            return;
        };
        let float = |field: &str| {
            format
                .get_field_parser::<f32>(field)
                .map(|p| p.parse(msg.data) as f64)
        };
        if name == topic {
            if out.micros.len() as u64 >= max_rows {
                problem = Some(format!(
                    "more than {max_rows} samples; raise `output.max_samples` to read them all"
                ));
                return;
            }
            match (float("q[0]"), float("q[1]"), float("q[2]"), float("q[3]")) {
                (Ok(w), Ok(x), Ok(y), Ok(z)) => {
                    out.micros.push(stamp.parse_timestamp(msg.data));
                    out.quaternions.push([w, x, y, z]);
                }
                _ => {
                    problem = Some(format!(
                        "`{topic}` has no float quaternion q[0], q[1], q[2], q[3]; its fields are {}",
                        format
                            .field_iter()
                            .map(|f| format!("`{}`", f.flattened_field_name))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ));
                }
            }
        } else if name == "vehicle_angular_velocity"
            && let (Ok(x), Ok(y), Ok(z)) = (float("xyz[0]"), float("xyz[1]"), float("xyz[2]"))
        {
            rates.push((stamp.parse_timestamp(msg.data), [x, y, z]));
        }
    };
    let mut parser = LogParser::default();
    parser.set_data_message_callback(&mut callback);
    parser
        .consume_bytes(bytes)
        .map_err(|e| whole(format!("not a readable ULog file: {}", e.description)))?;
    drop(parser);
    if let Some(problem) = problem {
        return Err(whole(problem));
    }
    if out.micros.is_empty() {
        let listed: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
        return Err(whole(format!(
            "no `{topic}` messages; the log holds {}",
            if listed.is_empty() {
                "no data messages".into()
            } else {
                listed.join(", ")
            }
        )));
    }
    if rates.len() >= 2 {
        out.omega = Some(out.micros.iter().map(|&t| rate_at(&rates, t)).collect());
    }
    Ok(out)
}

/// The angular velocity at `t`: linear between the samples beside it, the end ones held.
fn rate_at(rates: &[(u64, [f64; 3])], t: u64) -> [f64; 3] {
    let next = rates.partition_point(|&(s, _)| s <= t);
    if next == 0 {
        return rates[0].1;
    }
    if next == rates.len() {
        return rates[rates.len() - 1].1;
    }
    let ((t0, a), (t1, b)) = (rates[next - 1], rates[next]);
    let h = (t - t0) as f64 / (t1 - t0).max(1) as f64;
    std::array::from_fn(|k| a[k] + (b[k] - a[k]) * h)
}
