//! Recorded motion's files: the columns of a CSV log (by name, from its header), a TUM
//! trajectory (`t tx ty tz qx qy qz qw`, whitespace, `#` comments) and an EuRoC ground truth
//! (`#timestamp [ns], p_RS_R_x, p_RS_R_y, p_RS_R_z, q_RS_w, q_RS_x, q_RS_y, q_RS_z, …`).
//!
//! Only the columns asked for are parsed, each cell at most once; an error names the line
//! (1-based, as an editor shows it) and the column by name and number.

/// A file's format (`format` in `[motion]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum LogFormat {
    /// Comma-, semicolon- or tab-separated values with a header row naming the columns.
    Csv,
    /// TUM RGB-D: `timestamp tx ty tz qx qy qz qw` a line, seconds, camera to world.
    Tum,
    /// EuRoC MAV ground truth: nanoseconds, position, then `qw qx qy qz`, body to world.
    Euroc,
    /// PX4 ULog: a message's microsecond timestamps and its `q[0..3]`, body (FRD) to NED.
    Ulog,
    /// ROS 2 MCAP: a topic of poses, odometry or IMU messages, CDR-encoded.
    Mcap,
    /// CCSDS Attitude Ephemeris Message (KVN): quaternion segments, directions by metadata.
    Aem,
}

impl LogFormat {
    /// The format a file's name says: `.csv` (EuRoC's where the header starts `#timestamp`),
    /// `.tum` or `.txt` (TUM), `.ulg` (ULog), `.mcap` (MCAP), `.aem` (CCSDS AEM).
    pub(super) fn from_name(path: &std::path::Path, head: &str) -> Option<LogFormat> {
        let extension = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())?;
        match extension.as_str() {
            "csv" if head.trim_start().starts_with("#timestamp") => Some(LogFormat::Euroc),
            "csv" => Some(LogFormat::Csv),
            "tum" | "txt" => Some(LogFormat::Tum),
            "ulg" => Some(LogFormat::Ulog),
            "mcap" => Some(LogFormat::Mcap),
            "aem" => Some(LogFormat::Aem),
            _ => None,
        }
    }

    /// The `format` key's value.
    pub(super) fn name(self) -> &'static str {
        match self {
            LogFormat::Csv => "csv",
            LogFormat::Tum => "tum",
            LogFormat::Euroc => "euroc",
            LogFormat::Ulog => "ulog",
            LogFormat::Mcap => "mcap",
            LogFormat::Aem => "aem",
        }
    }
}

/// What went wrong where in a file.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct LogError {
    /// 1-based line, where one is to blame.
    pub(super) line: Option<u64>,
    pub(super) message: String,
}

impl LogError {
    fn at(line: u64, message: impl Into<String>) -> LogError {
        LogError {
            line: Some(line),
            message: message.into(),
        }
    }

    fn whole(message: impl Into<String>) -> LogError {
        LogError {
            line: None,
            message: message.into(),
        }
    }
}

/// Columns of numbers, one `Vec` per column asked for, and each row's line. The first column
/// is the time: where its cells are whole numbers they are kept as offsets from the first.
#[derive(Debug, Default)]
pub(super) struct Columns {
    pub(super) values: Vec<Vec<f64>>,
    pub(super) lines: Vec<u64>,
    first_time: Option<i128>,
}

impl Columns {
    fn new(count: usize) -> Columns {
        Columns {
            values: vec![Vec::new(); count],
            lines: Vec::new(),
            first_time: None,
        }
    }

    pub(super) fn rows(&self) -> usize {
        self.lines.len()
    }
}

/// A number from a cell, finite.
fn number(cell: &str, line: u64, column: &str, index: usize) -> Result<f64, LogError> {
    let cell = cell.trim();
    let value: f64 = cell.parse().map_err(|_| {
        LogError::at(
            line,
            format!(
                "`{column}` (column {}) is not a number: {:?}",
                index + 1,
                crate::text::clip(cell, 40)
            ),
        )
    })?;
    if !value.is_finite() {
        return Err(LogError::at(
            line,
            format!("`{column}` (column {}) is {value}", index + 1),
        ));
    }
    Ok(value)
}

/// The header's names of a CSV text, and its delimiter (the first of `,` `;` tab in the
/// header line).
pub(super) fn csv_header(text: &str) -> Result<(Vec<String>, u8), LogError> {
    let first = text.lines().next().unwrap_or("");
    let delimiter = [b',', b';', b'\t']
        .into_iter()
        .find(|d| first.as_bytes().contains(d))
        .unwrap_or(b',');
    let mut reader = csv_reader(text, delimiter);
    let header = reader
        .headers()
        .map_err(|e| LogError::whole(format!("cannot read the header row: {e}")))?;
    let names: Vec<String> = header
        .iter()
        .map(|name| name.trim().trim_start_matches('#').trim().to_string())
        .collect();
    if names.iter().all(String::is_empty) {
        return Err(LogError::whole(
            "the file is empty: a CSV log starts with a header row naming its columns",
        ));
    }
    Ok((names, delimiter))
}

// Cells are trimmed where they are read (only the columns asked for): trimming whole records
// took a tenth of the time on a 600 000-row log.
fn csv_reader(text: &str, delimiter: u8) -> csv::Reader<&[u8]> {
    csv::ReaderBuilder::new()
        .delimiter(delimiter)
        .has_headers(true)
        .from_reader(text.as_bytes())
}

/// The columns at `indices` (named `names`) of every row after the header, as numbers; at
/// most `max_rows` rows. With `time_first`, the first is the time.
pub(super) fn csv_columns(
    text: &str,
    delimiter: u8,
    names: &[&str],
    indices: &[usize],
    time_first: bool,
    max_rows: u64,
) -> Result<Columns, LogError> {
    let mut reader = csv_reader(text, delimiter);
    let mut out = Columns::new(indices.len());
    // Room for every row at once, from the length of the first: no doubling of big columns.
    let first = text.lines().nth(1).map_or(1, |l| l.len() + 1);
    let rows = (text.len() / first).min(max_rows as usize);
    for column in &mut out.values {
        column.reserve(rows);
    }
    out.lines.reserve(rows);
    let mut record = csv::ByteRecord::new();
    loop {
        let more = reader.read_byte_record(&mut record).map_err(|e| {
            let line = e.position().map_or(0, |p| p.line());
            match e.kind() {
                csv::ErrorKind::UnequalLengths {
                    expected_len, len, ..
                } => LogError::at(
                    line,
                    format!("{len} columns, where the header has {expected_len}"),
                ),
                csv::ErrorKind::Utf8 { .. } => LogError::at(line, "not UTF-8 text"),
                _ => LogError::at(line, e.to_string()),
            }
        })?;
        if !more {
            break;
        }
        let line = record.position().map_or(0, |p| p.line());
        // A blank last line (or a lone delimiter) is not a row.
        if record.iter().all(|cell| cell.trim_ascii().is_empty()) {
            continue;
        }
        if out.rows() as u64 >= max_rows {
            return Err(too_many_rows(line, max_rows));
        }
        for (slot, (&index, name)) in indices.iter().zip(names).enumerate() {
            let cell = record.get(index).unwrap_or(b"");
            let cell = std::str::from_utf8(cell).map_err(|_| {
                LogError::at(
                    line,
                    format!("`{name}` (column {}) is not UTF-8 text", index + 1),
                )
            })?;
            let value = match (slot == 0 && time_first, cell.trim().parse::<i128>()) {
                // Whole-number times (EuRoC's nanoseconds since 1970, ~1.4e18) are kept
                // exact as offsets from the first row's, where an f64 would round them to
                // 256 ns.
                (true, Ok(whole)) => {
                    let first = *out.first_time.get_or_insert(whole);
                    (whole - first) as f64
                }
                _ => number(cell, line, name, index)?,
            };
            out.values[slot].push(value);
        }
        out.lines.push(line);
    }
    Ok(out)
}

fn too_many_rows(line: u64, max_rows: u64) -> LogError {
    LogError::at(
        line,
        format!(
            "more than {max_rows} samples; raise `output.max_samples` to read them all, or cut the log"
        ),
    )
}

/// TUM's columns: `t tx ty tz qx qy qz qw`; returned as t, qw, qx, qy, qz.
pub(super) fn tum_columns(text: &str, max_rows: u64) -> Result<Columns, LogError> {
    const NAMES: [&str; 8] = ["timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"];
    let mut out = Columns::new(5);
    for (number_from_0, line_text) in text.lines().enumerate() {
        let line = number_from_0 as u64 + 1;
        let trimmed = line_text.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = trimmed
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|c| !c.is_empty())
            .collect();
        if cells.len() != 8 {
            return Err(LogError::at(
                line,
                format!(
                    "{} values, where a TUM line has 8: timestamp tx ty tz qx qy qz qw",
                    cells.len()
                ),
            ));
        }
        if out.rows() as u64 >= max_rows {
            return Err(too_many_rows(line, max_rows));
        }
        for (slot, index) in [0, 7, 4, 5, 6].into_iter().enumerate() {
            out.values[slot].push(number(cells[index], line, NAMES[index], index)?);
        }
        out.lines.push(line);
    }
    Ok(out)
}

/// EuRoC's columns: time (ns), p x y z, then q w x y z; returned as t, qw, qx, qy, qz.
pub(super) fn euroc_columns(text: &str, max_rows: u64) -> Result<Columns, LogError> {
    let (names, delimiter) = csv_header(text)?;
    if names.len() < 8 {
        return Err(LogError::at(
            1,
            format!(
                "{} columns, where EuRoC's ground truth has at least 8: #timestamp [ns], p_RS_R_x, p_RS_R_y, p_RS_R_z, q_RS_w, q_RS_x, q_RS_y, q_RS_z",
                names.len()
            ),
        ));
    }
    let wanted: Vec<&str> = [0, 4, 5, 6, 7].iter().map(|&i| names[i].as_str()).collect();
    csv_columns(text, delimiter, &wanted, &[0, 4, 5, 6, 7], true, max_rows)
}

/// The column of `name` in `names`, or an error listing them with the nearest.
pub(super) fn find_column(names: &[String], name: &str) -> Result<usize, String> {
    if let Some(i) = names.iter().position(|n| n == name) {
        return Ok(i);
    }
    let nearest = names
        .iter()
        .map(|n| {
            let score =
                strsim::normalized_damerau_levenshtein(&n.to_lowercase(), &name.to_lowercase());
            (score, n)
        })
        .filter(|(score, _)| *score > 0.5)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, n)| format!(" (did you mean `{n}`?)"))
        .unwrap_or_default();
    Err(format!(
        "no column `{name}`{nearest}; the file's columns are {}",
        listed(names)
    ))
}

/// A file's column names for a message: the first 40, in backticks.
pub(super) fn listed(names: &[String]) -> String {
    let shown: Vec<String> = names.iter().take(40).map(|n| format!("`{n}`")).collect();
    let more = if names.len() > 40 { ", …" } else { "" };
    format!("{}{more}", shown.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_columns_by_name_with_their_lines_and_errors() {
        let text = "t,qw,qx,qy,qz,mode\n0,1,0,0,0,hover\n0.5, 0.9 ,0.1,0,0,flip\n\n";
        let (names, d) = csv_header(text).unwrap();
        assert_eq!(names, ["t", "qw", "qx", "qy", "qz", "mode"]);
        let cols = csv_columns(text, d, &["t", "qw"], &[0, 1], true, 100).unwrap();
        assert_eq!(cols.values, [vec![0.0, 0.5], vec![1.0, 0.9]]);
        assert_eq!(cols.lines, [2, 3]);
        let bad = "t;qw\n0;1\n1;x\n";
        let (_, d) = csv_header(bad).unwrap();
        assert_eq!(d, b';');
        let e = csv_columns(bad, d, &["t", "qw"], &[0, 1], true, 100).unwrap_err();
        assert_eq!(e.line, Some(3));
        assert!(
            e.message.contains("`qw` (column 2) is not a number: \"x\""),
            "{}",
            e.message
        );
        let nan = csv_columns("t,qw\n0,NaN\n", b',', &["qw"], &[1], false, 100).unwrap_err();
        assert_eq!(
            (nan.line, nan.message.as_str()),
            (Some(2), "`qw` (column 2) is NaN")
        );
        let short = csv_columns("t,qw\n0,1\n1\n", b',', &["qw"], &[1], false, 100).unwrap_err();
        assert_eq!(short.line, Some(3));
        assert!(
            short.message.contains("1 columns, where the header has 2"),
            "{}",
            short.message
        );
        let many = csv_columns("t\n0\n1\n2\n", b',', &["t"], &[0], true, 2).unwrap_err();
        assert_eq!(many.line, Some(4));
        let e = find_column(&names, "q_w").unwrap_err();
        assert!(
            e.contains("did you mean `qw`") && e.contains("`mode`"),
            "{e}"
        );
    }

    #[test]
    fn tum_and_euroc_fix_their_own_columns() {
        let tum =
            "# timestamp tx ty tz qx qy qz qw\n1.0 0 0 0 0.1 0.2 0.3 0.9\n\n1.5 0 0 0 0 0 0 1\n";
        let cols = tum_columns(tum, 10).unwrap();
        assert_eq!(cols.values[0], [1.0, 1.5]);
        assert_eq!(cols.values[1], [0.9, 1.0]);
        assert_eq!(cols.values[2], [0.1, 0.0]);
        assert_eq!(cols.lines, [2, 4]);
        let e = tum_columns("1 2 3\n", 10).unwrap_err();
        assert_eq!(e.line, Some(1));
        let euroc = "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []\n1403636579758555392,4.6,-1.8,0.8,0.53,-0.15,-0.83,-0.08\n";
        let cols = euroc_columns(euroc, 10).unwrap();
        assert_eq!(cols.values[0], [0.0]);
        assert_eq!(cols.values[1], [0.53]);
        assert_eq!(cols.values[4], [-0.08]);
        assert_eq!(
            LogFormat::from_name(std::path::Path::new("data.csv"), euroc),
            Some(LogFormat::Euroc)
        );
    }
}
