//! The knobs of a request, and why a value of one is refused: a [`RequestError`] names the
//! knob, the value and the rule, and each front (the command line's flags, the service's
//! query, Python's keywords) words it with its own spelling of the knob.

use std::fmt;

use rotviz_core::text::{clip, short_number};

/// A knob of a render, a plot or an encoding: what the command line, the service and Python
/// each map their input onto.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Knob {
    /// One frame at a time, in seconds.
    Still,
    /// A contact sheet of `COLSxROWS` tiles.
    Sheet,
    /// Frames spanning the duration.
    Frames,
    /// Frames per second.
    Fps,
    /// The image size, `WxH`.
    Size,
    /// A factor on the image size that keeps the figure.
    Scale,
    /// Seconds the last frame of an animation is held.
    Hold,
    /// Plays of an APNG or GIF.
    Loop,
    /// Video quality, 0 to 100.
    Quality,
    /// Glyph outlines instead of text in SVG and PDF.
    TextAsPaths,
    /// A still cut to what it draws, with a margin.
    Crop,
    /// A still's printed width.
    Width,
    /// Samples per pixel.
    Msaa,
    /// A plot's series.
    Series,
    /// The output's format.
    Format,
    /// Where the output goes.
    Out,
    /// Keep the intact frames of an earlier run.
    Resume,
    /// One block of a sequence's frames.
    Shard,
    /// The view chosen for readability.
    AutoView,
    /// The instant a LaTeX animation shows where it cannot play.
    Poster,
    /// A LaTeX animation's control bar.
    Controls,
    /// The instants of Beamer steps, one page each.
    Steps,
}

impl Knob {
    /// The knobs a render request takes, in the order they are listed to users.
    pub const RENDER: [Knob; 14] = [
        Knob::Format,
        Knob::Still,
        Knob::Sheet,
        Knob::Frames,
        Knob::Size,
        Knob::Fps,
        Knob::Scale,
        Knob::Hold,
        Knob::Loop,
        Knob::Quality,
        Knob::TextAsPaths,
        Knob::Msaa,
        Knob::Crop,
        Knob::Width,
    ];

    /// The knob's plain name: the service's query parameter and the default wording
    /// (`text_as_paths`).
    pub fn name(self) -> &'static str {
        match self {
            Knob::Still => "still",
            Knob::Sheet => "sheet",
            Knob::Frames => "frames",
            Knob::Fps => "fps",
            Knob::Size => "size",
            Knob::Scale => "scale",
            Knob::Hold => "hold",
            Knob::Loop => "loop",
            Knob::Quality => "quality",
            Knob::TextAsPaths => "text_as_paths",
            Knob::Crop => "crop",
            Knob::Width => "width",
            Knob::Msaa => "msaa",
            Knob::Series => "series",
            Knob::Format => "format",
            Knob::Out => "out",
            Knob::Resume => "resume",
            Knob::Shard => "shard",
            Knob::AutoView => "auto_view",
            Knob::Poster => "poster",
            Knob::Controls => "controls",
            Knob::Steps => "steps",
        }
    }

    /// The knob of a plain name ([`name`](Self::name)).
    pub fn from_name(name: &str) -> Option<Knob> {
        ALL.into_iter().find(|k| k.name() == name)
    }
}

const ALL: [Knob; 22] = [
    Knob::Still,
    Knob::Sheet,
    Knob::Frames,
    Knob::Fps,
    Knob::Size,
    Knob::Scale,
    Knob::Hold,
    Knob::Loop,
    Knob::Quality,
    Knob::TextAsPaths,
    Knob::Crop,
    Knob::Width,
    Knob::Msaa,
    Knob::Series,
    Knob::Format,
    Knob::Out,
    Knob::Resume,
    Knob::Shard,
    Knob::AutoView,
    Knob::Poster,
    Knob::Controls,
    Knob::Steps,
];

/// What kind of refusal: the front chooses its answer by it (the command line's exit 2 for
/// all; the service's 400 for `Invalid`, 422 for the others).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Refusal {
    /// A value that makes no sense, or that would change nothing here.
    Invalid,
    /// Well formed, but more work than the scene's (or the caller's) limits allow.
    OverBudget,
    /// Well formed, but over a cap the caller set (a service's largest image or run).
    OverCap,
    /// Well formed, but this build or machine cannot write it (MP4 without the feature,
    /// WebM without ffmpeg).
    Unavailable,
}

/// Why a request cannot be run: which knobs, the value given, and the rule it breaks. The
/// rule is a sentence in which `{0}`, `{1}`, … stand for the knobs, so that each front words
/// it with its own spelling ([`worded`](Self::worded)); `Display` uses the plain names.
#[derive(Debug, Clone, PartialEq)]
pub struct RequestError {
    refusal: Refusal,
    knobs: Vec<Knob>,
    value: Option<String>,
    rule: String,
}

impl RequestError {
    /// A value of `knob` that breaks `rule` (`{0}` in it is the knob).
    pub(crate) fn invalid(knob: Knob, value: Option<String>, rule: impl Into<String>) -> Self {
        Self::of(Refusal::Invalid, vec![knob], value, rule)
    }

    pub(crate) fn of(
        refusal: Refusal,
        knobs: Vec<Knob>,
        value: Option<String>,
        rule: impl Into<String>,
    ) -> Self {
        Self {
            refusal,
            knobs,
            value,
            rule: rule.into(),
        }
    }

    /// What kind of refusal it is.
    pub fn refusal(&self) -> Refusal {
        self.refusal
    }

    /// The knobs it is about, the one to change first.
    pub fn knobs(&self) -> &[Knob] {
        &self.knobs
    }

    /// The value given, as the message shows it (clipped), where one was.
    pub fn value(&self) -> Option<&str> {
        self.value.as_deref()
    }

    /// The rule, with `{0}`, `{1}`, … for the knobs.
    pub fn rule(&self) -> &str {
        &self.rule
    }

    /// The message, each knob spelt by `spell` (`--hold` on the command line).
    pub fn worded(&self, spell: &dyn Fn(Knob) -> String) -> String {
        let mut text = self.rule.clone();
        for (i, knob) in self.knobs.iter().enumerate() {
            text = text.replace(&format!("{{{i}}}"), &spell(*knob));
        }
        text
    }
}

impl fmt::Display for RequestError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.worded(&|k| k.name().to_string()))
    }
}

impl std::error::Error for RequestError {}

/// A value read from text, as a front received it: the one reading of each knob's text,
/// shared by the command line and the service (Python passes typed values, turned to text
/// where a rule needs them read the same way).
pub(crate) fn shown(text: &str) -> String {
    clip(text, 40)
}

/// A finite number.
pub(crate) fn number(knob: Knob, text: &str, what: &str) -> Result<f64, RequestError> {
    text.trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| {
            RequestError::invalid(
                knob,
                Some(shown(text)),
                format!("{{0}} must be {what}, got {:?}", shown(text)),
            )
        })
}

/// A whole number, 0 or more.
pub(crate) fn whole(knob: Knob, text: &str) -> Result<u64, RequestError> {
    text.trim().parse::<u64>().map_err(|_| {
        RequestError::invalid(
            knob,
            Some(shown(text)),
            format!("{{0}} must be a whole number, got {:?}", shown(text)),
        )
    })
}

/// Two whole numbers `AxB` (either case of x, spaces allowed), for a size or a grid.
pub(crate) fn pair(knob: Knob, text: &str, example: &str) -> Result<[u32; 2], RequestError> {
    let parsed = text
        .to_ascii_lowercase()
        .split_once('x')
        .and_then(|(a, b)| Some([a.trim().parse::<u32>().ok()?, b.trim().parse::<u32>().ok()?]));
    parsed.ok_or_else(|| {
        RequestError::invalid(
            knob,
            Some(shown(text)),
            format!("{{0}} expected {example}, got {:?}", shown(text)),
        )
    })
}

/// A switch: empty, 1, true or yes; 0, false or no.
pub(crate) fn switch(knob: Knob, text: &str) -> Result<bool, RequestError> {
    match text.trim().to_ascii_lowercase().as_str() {
        "" | "1" | "true" | "yes" => Ok(true),
        "0" | "false" | "no" => Ok(false),
        _ => Err(RequestError::invalid(
            knob,
            Some(shown(text)),
            format!("{{0}} must be 1 or 0, got {:?}", shown(text)),
        )),
    }
}

/// A number for a message.
pub(crate) fn num(v: f64) -> String {
    short_number(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_knob_is_found_by_its_name() {
        for knob in ALL {
            assert_eq!(Knob::from_name(knob.name()), Some(knob));
        }
        assert_eq!(Knob::from_name("stil"), None);
    }

    #[test]
    fn each_front_words_the_same_rule_with_its_own_spelling() {
        let e = RequestError::of(
            Refusal::Invalid,
            vec![Knob::Frames, Knob::Fps],
            None,
            "give {0} or {1}, not both",
        );
        assert_eq!(e.to_string(), "give frames or fps, not both");
        let flags = e.worded(&|k| format!("--{}", k.name()));
        assert_eq!(flags, "give --frames or --fps, not both");
        assert_eq!(e.knobs(), [Knob::Frames, Knob::Fps]);
    }

    #[test]
    fn text_is_read_the_same_way_for_every_front() {
        assert_eq!(pair(Knob::Size, " 320 X 180", "WxH").unwrap(), [320, 180]);
        assert!(pair(Knob::Size, "12", "WxH").is_err());
        assert_eq!(whole(Knob::Frames, "12").unwrap(), 12);
        let e = whole(Knob::Frames, "-3").unwrap_err();
        assert_eq!(e.to_string(), "frames must be a whole number, got \"-3\"");
        assert_eq!(e.value(), Some("-3"));
        assert!(number(Knob::Fps, "inf", "a number").is_err());
        assert!(switch(Knob::TextAsPaths, "").unwrap());
        assert!(switch(Knob::TextAsPaths, "maybe").is_err());
    }

    /// The lines of `code` (1-based) where a string literal holds a flag: `--` and a letter.
    /// A small lexer: strings (escapes, and strings over several lines, included), line
    /// comments and `'"'` skipped.
    fn flag_lines(code: &str) -> Vec<(usize, &str)> {
        let lines: Vec<&str> = code.lines().collect();
        let mut found = Vec::new();
        let mut in_string = false;
        for (n, line) in lines.iter().enumerate() {
            let chars: Vec<char> = line.chars().collect();
            let mut i = 0;
            let mut flagged = false;
            while i < chars.len() {
                let c = chars[i];
                if in_string {
                    match c {
                        '\\' => i += 1,
                        '"' => in_string = false,
                        '-' if chars.get(i + 1) == Some(&'-')
                            && chars.get(i + 2).is_some_and(|c| c.is_ascii_lowercase()) =>
                        {
                            flagged = true
                        }
                        _ => {}
                    }
                } else if c == '/' && chars.get(i + 1) == Some(&'/') {
                    break;
                } else if c == '\'' && chars.get(i + 1) == Some(&'"') {
                    i += 2;
                } else if c == '"' {
                    in_string = true;
                }
                i += 1;
            }
            if flagged {
                found.push((n + 1, *line));
            }
        }
        found
    }

    #[test]
    fn flags_are_found_in_strings_only() {
        let code = "let a = \"use --out\"; // --not-this\nlet b = '\"'; let c = \"a \\\" --in-b \\\n --next-line\";\n/// --doc\nlet d = x--y;";
        let lines: Vec<usize> = flag_lines(code).into_iter().map(|(n, _)| n).collect();
        assert_eq!(lines, [1, 2, 3]);
    }

    /// The knobs are spelt as flags by the binary alone: no library crate's code (tests and
    /// comments aside) holds a string that names a flag (`--` and a letter).
    #[test]
    fn no_library_crate_spells_a_flag() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let mut dirs: Vec<std::path::PathBuf> = std::fs::read_dir(root.join("crates"))
            .unwrap()
            .map(|e| e.unwrap().path().join("src"))
            .collect();
        dirs.push(root.join("python/src"));
        let mut files = Vec::new();
        while let Some(dir) = dirs.pop() {
            for entry in std::fs::read_dir(&dir).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() {
                    dirs.push(path);
                } else if path.extension().is_some_and(|e| e == "rs") {
                    files.push(path);
                }
            }
        }
        let mut found = Vec::new();
        for path in &files {
            let text = std::fs::read_to_string(path).unwrap();
            // Unit tests come last in a file; what they spell is theirs.
            let code = text.split("#[cfg(test)]\nmod tests").next().unwrap();
            for (n, line) in flag_lines(code) {
                found.push(format!("{}:{n}: {}", path.display(), line.trim()));
            }
        }
        assert!(files.len() > 50, "the crates' sources are found");
        assert!(
            found.is_empty(),
            "flags spelt below the binary:\n{}",
            found.join("\n")
        );
    }
}
