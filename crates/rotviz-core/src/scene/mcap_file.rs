//! ROS 2 recordings in MCAP (Foxglove's mcap crate reads the container, zstd chunks
//! included): one topic's orientations from CDR-encoded `geometry_msgs/msg/PoseStamped`,
//! `PoseWithCovarianceStamped`, `nav_msgs/msg/Odometry` (with its twist's angular velocity as
//! ω) or `sensor_msgs/msg/Imu` (with its angular_velocity as ω), at their header stamps.
//!
//! CDR (the OMG's Common Data Representation, as ROS 2 writes it): a 4-byte encapsulation
//! header saying the byte order, then each field aligned to its size from there.

use super::log_file::LogError;

/// One topic's samples: header stamps (ns), quaternions w, x, y, z, and ω where the message
/// type carries it.
#[derive(Debug, Default)]
pub(super) struct McapSamples {
    pub(super) nanos: Vec<u64>,
    pub(super) quaternions: Vec<[f64; 4]>,
    pub(super) omega: Option<Vec<[f64; 3]>>,
}

/// The message types read, and whether each carries ω.
const TYPES: [(&str, bool); 4] = [
    ("geometry_msgs/msg/PoseStamped", false),
    ("geometry_msgs/msg/PoseWithCovarianceStamped", false),
    ("nav_msgs/msg/Odometry", true),
    ("sensor_msgs/msg/Imu", true),
];

fn whole(message: impl Into<String>) -> LogError {
    LogError {
        line: None,
        message: message.into(),
    }
}

/// A CDR reader over one message's bytes.
struct Cdr<'a> {
    data: &'a [u8],
    at: usize,
    little: bool,
}

impl<'a> Cdr<'a> {
    fn new(data: &'a [u8]) -> Option<Cdr<'a>> {
        // 0x00 0x00: big-endian CDR; 0x00 0x01: little-endian.
        let little = match data.get(..2)? {
            [0, 0] => false,
            [0, 1] => true,
            _ => return None,
        };
        Some(Cdr {
            data,
            at: 4,
            little,
        })
    }

    fn take<const N: usize>(&mut self) -> Option<[u8; N]> {
        // Aligned to the value's size, counted from after the encapsulation header.
        let pad = (N - (self.at - 4) % N) % N;
        let start = self.at + pad;
        let bytes: [u8; N] = self.data.get(start..start + N)?.try_into().ok()?;
        self.at = start + N;
        Some(if self.little {
            bytes
        } else {
            let mut b = bytes;
            b.reverse();
            b
        })
    }

    fn u32(&mut self) -> Option<u32> {
        self.take::<4>().map(u32::from_le_bytes)
    }

    fn f64(&mut self) -> Option<f64> {
        self.take::<8>().map(f64::from_le_bytes)
    }

    fn skip_string(&mut self) -> Option<()> {
        let length = self.u32()? as usize;
        self.at = self
            .at
            .checked_add(length)
            .filter(|&end| end <= self.data.len())?;
        Some(())
    }

    fn f64s<const N: usize>(&mut self) -> Option<[f64; N]> {
        let mut out = [0.0; N];
        for v in &mut out {
            *v = self.f64()?;
        }
        Some(out)
    }

    /// A std_msgs/Header: its stamp in nanoseconds (the frame_id skipped).
    fn header(&mut self) -> Option<u64> {
        let sec = self.u32()? as i32;
        let nanosec = self.u32()?;
        self.skip_string()?;
        let nanos = sec as i64 * 1_000_000_000 + nanosec as i64;
        u64::try_from(nanos).ok()
    }
}

/// Time, x, y, z, w and ω (where carried) of one message of `kind`.
fn decode(kind: &str, data: &[u8]) -> Option<(u64, [f64; 4], Option<[f64; 3]>)> {
    let mut c = Cdr::new(data)?;
    let stamp = c.header()?;
    let (q, omega) = match kind {
        "geometry_msgs/msg/PoseStamped" | "geometry_msgs/msg/PoseWithCovarianceStamped" => {
            let _position = c.f64s::<3>()?;
            (c.f64s::<4>()?, None)
        }
        "nav_msgs/msg/Odometry" => {
            c.skip_string()?; // child_frame_id
            let _position = c.f64s::<3>()?;
            let q = c.f64s::<4>()?;
            let _covariance = c.f64s::<36>()?;
            let _linear = c.f64s::<3>()?;
            (q, Some(c.f64s::<3>()?))
        }
        "sensor_msgs/msg/Imu" => {
            let q = c.f64s::<4>()?;
            let _covariance = c.f64s::<9>()?;
            (q, Some(c.f64s::<3>()?))
        }
        _ => return None,
    };
    let [x, y, z, w] = q;
    Some((stamp, [w, x, y, z], omega))
}

/// `topic`'s samples from an MCAP file's bytes, at most `max_rows`.
pub(super) fn read(
    bytes: &[u8],
    topic: Option<&str>,
    max_rows: u64,
) -> Result<McapSamples, LogError> {
    let stream =
        mcap::MessageStream::new(bytes).map_err(|e| whole(format!("not an MCAP file: {e}")))?;
    let mut out = McapSamples::default();
    let mut topics = std::collections::BTreeMap::<String, String>::new();
    let mut chosen: Option<(String, String)> = None;
    for (read, message) in stream.enumerate() {
        let message = message.map_err(|e| {
            whole(format!(
                "the file is cut short or damaged after {read} messages: {e}"
            ))
        })?;
        let channel = &message.channel;
        let kind = channel.schema.as_ref().map_or("", |s| s.name.as_str());
        let known = topics
            .entry(channel.topic.clone())
            .or_insert_with(|| kind.to_string());
        // One topic written with two types (two channels of one name) is two streams.
        if *known != kind {
            return Err(whole(format!(
                "topic `{}` is written with two types, {known} and {kind}: it is not one stream to draw",
                channel.topic
            )));
        }
        let wanted = match (&chosen, topic) {
            (Some((t, _)), _) => *t == channel.topic,
            (None, Some(t)) => t == channel.topic,
            // Without a topic, the first whose type is one of ours.
            (None, None) => TYPES.iter().any(|(name, _)| *name == kind),
        };
        if !wanted {
            continue;
        }
        if chosen.is_none() {
            if !TYPES.iter().any(|(name, _)| *name == kind) || channel.message_encoding != "cdr" {
                return Err(whole(format!(
                    "topic `{}` is {kind} in {}; rotviz reads CDR-encoded {}",
                    channel.topic,
                    channel.message_encoding,
                    TYPES.map(|(n, _)| n).join(", ")
                )));
            }
            chosen = Some((channel.topic.clone(), kind.to_string()));
        }
        if out.nanos.len() as u64 >= max_rows {
            return Err(whole(format!(
                "more than {max_rows} samples; raise `output.max_samples` to read them all"
            )));
        }
        let (stamp, q, omega) = decode(kind, &message.data).ok_or_else(|| {
            whole(format!(
                "message {} of `{}` is not a whole {kind}",
                out.nanos.len() + 1,
                channel.topic
            ))
        })?;
        out.nanos.push(stamp);
        out.quaternions.push(q);
        if let Some(w) = omega {
            out.omega.get_or_insert_with(Vec::new).push(w);
        }
    }
    if out.nanos.is_empty() {
        let listed: Vec<String> = topics.iter().map(|(t, k)| format!("`{t}` ({k})")).collect();
        let what = topic.map_or("no topic of a type rotviz reads".to_string(), |t| {
            format!("no topic `{t}`")
        });
        return Err(whole(format!(
            "{what}; the file holds {}",
            if listed.is_empty() {
                "no messages".into()
            } else {
                listed.join(", ")
            }
        )));
    }
    Ok(out)
}
