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
    // A file whose last chunk is compressed and cut short is read up to that chunk: the
    // messages in it are lost, as the mcap crate inflates a cut chunk its own way.
    let bytes = match check_lengths(bytes).map_err(whole)? {
        Some(end) => &bytes[..end],
        None => bytes,
    };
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

/// MCAP's magic, at both ends of a file.
const MAGIC: &[u8] = b"\x89MCAP0\r\n";

/// A record's fields as the guard below walks them: fixed bytes, a string or byte array with a
/// u32 or u64 length before it, a map (u32 byte length) of strings or of fixed-size entries,
/// and the record's rest.
#[derive(Clone, Copy)]
enum Field {
    Fixed(usize),
    Str,
    Bytes4,
    Bytes8,
    StrMap,
    Map,
    Rest,
}

/// Every length a record of `opcode` declares fits in the record (the MCAP spec's layouts);
/// a chunk's records are walked too. The mcap crate reserves a string's or array's declared
/// length before reading it, so a 2 KB file declaring a 1 GB schema name asked the allocator
/// for 1 GB (found by fuzzing): the lengths are checked here first. `body` is what the file
/// holds of the record, `declared` its length: a file cut short (a recording stopped
/// mid-write) is read as far as it goes, and so is checked as far as it goes.
fn check_record(opcode: u8, body: &[u8], declared: u64, depth: u8) -> Result<bool, String> {
    use Field::*;
    let layout: &[Field] = match opcode {
        0x01 => &[Str, Str],
        0x03 => &[Fixed(2), Str, Str, Bytes4],
        0x04 => &[Fixed(4), Str, Str, StrMap],
        0x06 => &[Fixed(28), Str, Bytes8],
        0x07 => &[Fixed(2), Map],
        0x08 => &[Fixed(32), Map, Fixed(8), Str, Fixed(16)],
        0x09 => &[Fixed(16), Str, Str, Bytes8, Fixed(4)],
        0x0A => &[Fixed(40), Str, Str],
        0x0B => &[Fixed(42), Map],
        0x0C => &[Str, StrMap],
        0x0D => &[Fixed(16), Str],
        _ => &[Rest],
    };
    let past = |n: u64| {
        format!(
            "the file is damaged: a record (opcode 0x{opcode:02x}) declares a field of {n} bytes, past the record's end"
        )
    };
    // The next `n` bytes (positions in the record): within the declared record, else an error.
    let mut at = 0u64;
    let mut take = |n: u64| -> Result<std::ops::Range<u64>, String> {
        let end = at
            .checked_add(n)
            .filter(|&e| e <= declared)
            .ok_or_else(|| past(n))?;
        let range = at..end;
        at = end;
        Ok(range)
    };
    // What the file holds of a range: all of it, or `None` where the file ends first (nothing
    // more to check).
    let whole = |r: &std::ops::Range<u64>| {
        (r.end <= body.len() as u64).then_some(r.start as usize..r.end as usize)
    };
    let little = |range: std::ops::Range<usize>| -> u64 {
        body[range]
            .iter()
            .rev()
            .fold(0u64, |v, &b| v << 8 | u64::from(b))
    };
    let mut compression = String::new();
    for field in layout {
        let inner = match *field {
            Fixed(n) => match whole(&take(n as u64)?) {
                Some(_) => continue,
                None => return Ok(false),
            },
            Str | Bytes4 | StrMap | Map => match whole(&take(4)?) {
                Some(prefix) => take(little(prefix))?,
                None => return Ok(false),
            },
            Bytes8 => match whole(&take(8)?) {
                Some(prefix) => {
                    let records = take(little(prefix))?;
                    // A chunk's records: what the file holds of them, and their length.
                    if opcode == 0x06 && depth == 0 {
                        let held = body.len() as u64;
                        let part =
                            &body[records.start.min(held) as usize..records.end.min(held) as usize];
                        return check_chunk(
                            &compression,
                            part,
                            records.end - records.start,
                            little(16..24),
                        );
                    }
                    continue;
                }
                None => return Ok(false),
            },
            Rest => return Ok(false),
        };
        let Some(inner) = whole(&inner) else {
            return Ok(false);
        };
        match field {
            StrMap => check_strings(&body[inner], opcode)?,
            Str if opcode == 0x06 => {
                compression = String::from_utf8_lossy(&body[inner]).into_owned();
            }
            _ => {}
        }
    }
    Ok(false)
}

/// A chunk's records (`held` of `declared` bytes; `inflated` once uncompressed), walked as the
/// file's are. A chunk cut short is inflated as far as it goes.
fn check_chunk(
    compression: &str,
    held: &[u8],
    declared: u64,
    inflated: u64,
) -> Result<bool, String> {
    let whole = held.len() as u64 == declared;
    match compression {
        "" => check_records(held, declared, 1).map(|_| false),
        // Cut short: the reader is given the file up to this chunk (`read`).
        "zstd" if !whole => Ok(true),
        "zstd" => {
            use std::io::Read;
            // At most the chunk's own uncompressed size, and no more than 1 GiB.
            let limit = inflated.min(1 << 30);
            let mut out = Vec::new();
            zstd::stream::read::Decoder::new(held)
                .map_err(|e| e.to_string())?
                .take(limit)
                .read_to_end(&mut out)
                .map_err(|e| format!("the file is damaged: a chunk does not inflate: {e}"))?;
            check_records(&out, out.len() as u64, 1).map(|_| false)
        }
        other => Err(format!("chunks compressed by `{other}` are not read")),
    }
}

/// A map of string pairs: each string's length within the map.
fn check_strings(map: &[u8], opcode: u8) -> Result<(), String> {
    let mut at = 0usize;
    while at < map.len() {
        let Some(prefix) = map.get(at..at + 4) else {
            return Err(format!(
                "the file is damaged: a map in a record (opcode 0x{opcode:02x}) ends inside an entry"
            ));
        };
        let n = u32::from_le_bytes(prefix.try_into().expect("4 bytes")) as usize;
        at = at
            .checked_add(4 + n)
            .filter(|&e| e <= map.len())
            .ok_or_else(|| {
                format!(
                    "the file is damaged: a string in a record (opcode 0x{opcode:02x}) runs past its map"
                )
            })?;
    }
    Ok(())
}

/// The records in `bytes` (opcode, u64 length, body), each checked: `bytes` is what the file
/// holds of `declared` bytes of records (the whole file after its magic, or a chunk's).
fn check_records(bytes: &[u8], declared: u64, depth: u8) -> Result<Option<usize>, String> {
    let mut at = 0usize;
    while at < bytes.len() {
        if depth == 0 && bytes.len() - at == MAGIC.len() && bytes[at..] == *MAGIC {
            // The closing magic.
            break;
        }
        let Some(head) = bytes.get(at..at + 9) else {
            if (bytes.len() as u64) < declared {
                // Cut inside a record's header: the reader stops there.
                return Ok(None);
            }
            // A whole chunk ending inside a record's header: the mcap crate read the header
            // on past the chunk and its count of the chunk's bytes left overflowed (found by
            // fuzzing).
            return Err("the file is damaged: a chunk ends inside a record's header".into());
        };
        let opcode = head[0];
        let n = u64::from_le_bytes(head[1..9].try_into().expect("8 bytes"));
        let start = at + 9;
        let end = (start as u64).checked_add(n).filter(|&e| e <= declared).ok_or_else(|| {
            format!(
                "the file is cut short or damaged: a record (opcode 0x{opcode:02x}) declares {n} bytes, more than there are"
            )
        })?;
        let held = &bytes[start.min(bytes.len())..(end.min(bytes.len() as u64)) as usize];
        if check_record(opcode, held, n, depth)? {
            // A compressed chunk cut short: the part to read ends where it starts.
            return Ok(Some(at));
        }
        at = end.min(bytes.len() as u64) as usize;
    }
    Ok(None)
}

/// The whole file's records, after its magic: `Some(end)` where the reader is to stop at byte
/// `end` (a compressed chunk cut short starts there).
fn check_lengths(bytes: &[u8]) -> Result<Option<usize>, String> {
    let Some(rest) = bytes.strip_prefix(MAGIC) else {
        return Err("it does not start with MCAP's magic".into());
    };
    // A file's records may run to its end, no further (a cut file's last one is read as far
    // as it goes; the reader then says it was cut).
    let declared = if rest.ends_with(MAGIC) {
        rest.len() as u64
    } else {
        u64::MAX
    };
    Ok(check_records(rest, declared, 0)?.map(|at| at + MAGIC.len()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// MCAP's framing: the magic, records (opcode, u64 length, body), the magic.
    fn file(records: &[(u8, Vec<u8>)]) -> Vec<u8> {
        let mut out = MAGIC.to_vec();
        for (opcode, body) in records {
            out.push(*opcode);
            out.extend((body.len() as u64).to_le_bytes());
            out.extend(body);
        }
        out.extend(MAGIC);
        out
    }

    /// A schema record: id, name, encoding, data.
    fn schema(name_length: u32, name: &[u8]) -> Vec<u8> {
        let mut body = 1u16.to_le_bytes().to_vec();
        body.extend(name_length.to_le_bytes());
        body.extend(name);
        body.extend([0u8; 8]);
        body
    }

    #[test]
    fn a_length_past_its_record_is_refused_before_it_is_reserved() {
        // Found by fuzzing: a 2 KB file whose schema name claimed 1 GB made the mcap crate
        // ask for 1 GB before reading it.
        let hostile = file(&[(0x03, schema(1 << 30, b"name"))]);
        let e = read(&hostile, None, 100).unwrap_err();
        assert!(
            e.message.contains("declares a field of 1073741824 bytes"),
            "{}",
            e.message
        );
        // The same inside a chunk, stored and compressed.
        let inner = file(&[(0x03, schema(1 << 30, b"name"))]);
        let records = inner[MAGIC.len()..inner.len() - MAGIC.len()].to_vec();
        for (compression, data) in [
            ("", records.clone()),
            ("zstd", zstd::encode_all(&records[..], 0).unwrap()),
        ] {
            let mut chunk = [0u8; 16].to_vec();
            chunk.extend((records.len() as u64).to_le_bytes());
            chunk.extend([0u8; 4]);
            chunk.extend((compression.len() as u32).to_le_bytes());
            chunk.extend(compression.as_bytes());
            chunk.extend((data.len() as u64).to_le_bytes());
            chunk.extend(&data);
            let e = read(&file(&[(0x06, chunk)]), None, 100).unwrap_err();
            assert!(
                e.message.contains("declares a field of"),
                "{compression}: {}",
                e.message
            );
        }
        // A record longer than the whole file.
        let mut long = file(&[(0x03, schema(4, b"name"))]);
        long[MAGIC.len() + 1..MAGIC.len() + 9].copy_from_slice(&u64::MAX.to_le_bytes());
        let e = read(&long, None, 100).unwrap_err();
        assert!(e.message.contains("more than there are"), "{}", e.message);
        // A file cut inside a chunk is checked as far as it goes (found by fuzzing: the
        // reader parses a cut chunk's records, the hostile schema among them).
        let mut chunk = [0u8; 28].to_vec();
        chunk.extend(0u32.to_le_bytes());
        chunk.extend((records.len() as u64 + 100).to_le_bytes());
        chunk.extend(&records);
        let mut cut = MAGIC.to_vec();
        cut.push(0x06);
        cut.extend((chunk.len() as u64 + 100).to_le_bytes());
        cut.extend(&chunk);
        let e = read(&cut, None, 100).unwrap_err();
        assert!(e.message.contains("declares a field of"), "{}", e.message);
        // A whole chunk whose records end inside a record's header.
        let mut chunk = [0u8; 28].to_vec();
        chunk.extend(0u32.to_le_bytes());
        chunk.extend(6u64.to_le_bytes());
        chunk.extend([0u8; 6]);
        let e = read(&file(&[(0x06, chunk)]), None, 100).unwrap_err();
        assert!(
            e.message.contains("inside a record's header"),
            "{}",
            e.message
        );
        // A compressed chunk cut short: the reader stops before it (found by fuzzing: the mcap
        // crate inflated a cut chunk into a record length of 3.5 EB).
        let zipped = zstd::encode_all(&records[..], 0).unwrap();
        let mut chunk = [0u8; 16].to_vec();
        chunk.extend((records.len() as u64).to_le_bytes());
        chunk.extend([0u8; 4]);
        chunk.extend(4u32.to_le_bytes());
        chunk.extend(b"zstd");
        chunk.extend((zipped.len() as u64).to_le_bytes());
        chunk.extend(&zipped[..zipped.len() / 2]);
        let mut cut = file(&[(0x03, schema(4, b"name"))]);
        cut.truncate(cut.len() - MAGIC.len());
        let chunk_at = cut.len();
        cut.push(0x06);
        cut.extend((chunk.len() as u64 + zipped.len() as u64 / 2).to_le_bytes());
        cut.extend(&chunk);
        assert_eq!(check_lengths(&cut), Ok(Some(chunk_at)));
        // A well-formed schema passes the check (and the file has no messages).
        let fine = file(&[(0x03, schema(4, b"name"))]);
        assert_eq!(check_lengths(&fine), Ok(None));
    }
}
