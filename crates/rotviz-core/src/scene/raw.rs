//! The scene file as written, with the span of every value, and its validation.

use glam::DVec3;
use serde::Deserialize;

use super::figure_spec::{FigureSpec, RawFigure};
use super::{
    Body, Limits, MAX_IMAGE_SIDE, MotionSpec, Output, Scene, SceneError, Shape, is_folder_name,
    resolve_moments, suggest,
};

use super::array::Array;
use super::spanned::{Context, S, clip, line_col};

#[derive(Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(rename = "Scene")]
struct RawScene {
    name: Option<S<String>>,
    // Not spanned: toml's spans fail on a table that only `[[body.part]]` opens.
    body: super::body::RawBody,
    motion: S<super::motion::RawMotion>,
    output: Option<S<RawOutput>>,
    // Not spanned: toml's spans fail on a table that only `[figure.style]` opens.
    figure: Option<RawFigure>,
}

#[derive(Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(rename = "Output")]
struct RawOutput {
    fps: Option<S<f64>>,
    size: Option<S<Array<u32, 2>>>,
    max_frames: Option<S<u64>>,
    max_pixels: Option<S<u64>>,
    max_steps: Option<S<u64>>,
    max_trail_samples: Option<S<u64>>,
    max_samples: Option<S<u64>>,
    max_log_bytes: Option<S<u64>>,
    crop: Option<S<String>>,
    crop_margin: Option<S<f64>>,
}

/// Longest scene `name`: with a frame's or a sidecar's suffix it stays a legal file name.
const MAX_NAME_CHARS: usize = 100;

/// Each line of `source` without its indentation, with the byte offset where that starts.
fn indented_lines(source: &str) -> impl Iterator<Item = (usize, &str)> {
    source.split_inclusive('\n').scan(0, |offset, line| {
        let trimmed = line.trim_start();
        let start = *offset + (line.len() - trimmed.len());
        *offset += line.len();
        Some((start, trimmed))
    })
}

/// serde's and the TOML parser's messages in the words of a scene file: "a number", not "f64";
/// "an array", not "a sequence"; what a string left open is missing.
fn in_toml_words(message: &str) -> String {
    const WORDS: [(&str, &str); 13] = [
        ("expected f64", "expected a number"),
        ("expected f32", "expected a number"),
        ("expected u64", "expected a whole number, 0 or more"),
        (
            "expected u32",
            "expected a whole number from 0 to 4294967295",
        ),
        ("expected usize", "expected a whole number, 0 or more"),
        ("expected i64", "expected a whole number"),
        ("expected a sequence", "expected an array"),
        ("expected a map", "expected a table"),
        (
            "expected a tuple of size 2",
            "expected a pair, e.g. [\"x\", 90.0]",
        ),
        ("invalid type: sequence", "invalid type: array"),
        ("invalid type: map", "invalid type: table"),
        ("invalid type: floating point", "invalid type: number"),
        (
            "invalid basic string",
            "a string left open: its closing quote (\") is missing on this line",
        ),
    ];
    let mut message = message.to_string();
    for (rust, toml) in WORDS {
        message = message.replace(rust, toml);
    }
    // serde names the table's Rust type ("expected struct RawStyle with 28 elements").
    if let Some(at) = message.find("expected struct ") {
        message.replace_range(at.., "expected a table");
    }
    message
}

/// The keys a scene writes as lists of tables (`[[body.part]]`, …); a test keeps this the
/// schema's list.
const LISTS_OF_TABLES: [&str; 6] = [
    "body.part",
    "motion.impulse",
    "figure.vector",
    "figure.point",
    "figure.text",
    "figure.views",
];

/// For a `[[a.b]]` header whose key is not a list of tables (toml's "wanted string or table"):
/// what is wrong, and the list of tables meant where one is named alike (`[[figure.view]]` for
/// `[[figure.views]]`).
fn wrong_array_of_tables(source: &str, offset: usize) -> Option<String> {
    let line = source.get(offset..)?.lines().next()?.trim();
    let path = line.strip_prefix("[[")?.split("]]").next()?.trim();
    let (parent, key) = path.rsplit_once('.').unwrap_or(("", path));
    // The parent table's keys that are lists of tables.
    let lists: Vec<&str> = LISTS_OF_TABLES
        .iter()
        .filter_map(|list| list.strip_prefix(parent)?.strip_prefix('.'))
        .collect();
    let mut message = format!("`[[{path}]]` opens a list of tables, and `{path}` is not one");
    let best = lists
        .iter()
        .map(|name| (strsim::jaro_winkler(key, name), *name))
        .max_by(|a, b| a.0.total_cmp(&b.0));
    if let Some((score, name)) = best
        && score > 0.7
    {
        let meant = if parent.is_empty() {
            name.to_string()
        } else {
            format!("{parent}.{name}")
        };
        message.push_str(&format!("; did you mean `[[{meant}]]`?"));
    }
    Some(message)
}

/// The dotted key whose value starts at `offset` on a `key = value` line (`figure.background`,
/// `figure.style.omega.color`), if the value starts on the key's line.
fn value_key(source: &str, offset: usize) -> Option<String> {
    let line_start = source.get(..offset)?.rfind('\n').map_or(0, |i| i + 1);
    let (key, _) = source[line_start..offset].split_once('=')?;
    let key = key.trim();
    if key.is_empty() {
        return None;
    }
    let table = source[..line_start].lines().rev().find_map(|line| {
        let line = line.trim_start();
        let name = line.strip_prefix("[[").or_else(|| line.strip_prefix('['))?;
        Some(name.split(']').next().unwrap_or(name).trim())
    });
    Some(match table {
        Some(table) => format!("{table}.{key}"),
        None => key.to_string(),
    })
}

/// Where the `[NAME]` table (or the first `[NAME.…]` or `[[NAME.…]]` one) starts, 0 if
/// nowhere.
fn table_start(source: &str, name: &str) -> usize {
    let (plain, sub, array) = (
        format!("[{name}]"),
        format!("[{name}."),
        format!("[[{name}."),
    );
    indented_lines(source)
        .find(|(_, line)| {
            line.starts_with(&plain) || line.starts_with(&sub) || line.starts_with(&array)
        })
        .map_or(0, |(offset, _)| offset)
}

/// Where the `[figure]` table (or the first `[figure.…]` one) starts, 0 if nowhere.
fn figure_table_start(source: &str) -> usize {
    indented_lines(source)
        .find(|(_, line)| line.starts_with("[figure]") || line.starts_with("[figure."))
        .map_or(0, |(offset, _)| offset)
}

/// The byte offset of `key = …` in the table that starts at `table_start`, if it is written
/// there on a line of its own.
fn key_offset(source: &str, table_start: usize, key: &str) -> Option<usize> {
    let mut offset = table_start;
    for line in source.get(table_start..)?.split_inclusive('\n') {
        let trimmed = line.trim_start();
        if offset > table_start && trimmed.starts_with('[') {
            return None;
        }
        if let Some(rest) = trimmed.strip_prefix(key)
            && rest.trim_start().starts_with('=')
        {
            return Some(offset + (line.len() - trimmed.len()));
        }
        offset += line.len();
    }
    None
}

/// The byte offset of a key a figure message names: `zoom` in `[figure]`; `panels.size` in
/// `[figure.panels]`; `style.body_z.width` in `[figure.style.body_z]`; `vector[3].direction`
/// in the fourth `[[figure.vector]]` table (or, for vectors written inline, the `vector = …`
/// line of `[figure]`); `vector` alone at its first table.
fn figure_key_offset(source: &str, figure_start: usize, path: &str) -> Option<usize> {
    let name_end = path.find(['[', '.']).unwrap_or(path.len());
    let (name, rest) = path.split_at(name_end);
    // The offsets of the lines that are exactly `header` (a comment may follow).
    let header_offsets = |header: &str| -> Vec<usize> {
        indented_lines(source)
            .filter(|(_, line)| {
                line.strip_prefix(header).is_some_and(|after| {
                    let after = after.trim_start();
                    after.is_empty() || after.starts_with('#')
                })
            })
            .map(|(offset, _)| offset)
            .collect()
    };
    let in_figure = || key_offset(source, figure_start, name);
    if let Some(indexed) = rest.strip_prefix('[') {
        let (index, key) = indexed.split_once(']')?;
        let index: usize = index.parse().ok()?;
        let key = key.strip_prefix('.').unwrap_or("");
        let headers = header_offsets(&format!("[[figure.{name}]]"));
        return match headers.get(index) {
            Some(&start) if key.is_empty() => Some(start),
            Some(&start) => key_offset(source, start, key).or(Some(start)),
            None => in_figure(),
        };
    }
    if rest.starts_with('.') {
        // `style.body_z.width`: the key `width` in `[figure.style.body_z]`.
        let (table, key) = path.rsplit_once('.')?;
        if let Some(&start) = header_offsets(&format!("[figure.{table}]")).first() {
            return key_offset(source, start, key).or(Some(start));
        }
        return in_figure();
    }
    in_figure().or_else(|| {
        header_offsets(&format!("[[figure.{name}]]"))
            .first()
            .copied()
    })
}

/// Line and column of `output.KEY` in `source`, else of the motion's `duration`.
pub(super) fn limit_position(source: &str, key: &str) -> Option<(usize, usize)> {
    let table = |header: &str| {
        indented_lines(source)
            .find(|(_, line)| line.starts_with(header))
            .map(|(offset, _)| offset)
    };
    let at = |header: &str, key: &str| table(header).and_then(|t| key_offset(source, t, key));
    at("[output]", key)
        .or_else(|| at("[motion]", "duration"))
        .map(|offset| line_col(source, offset))
}

/// Line and column of `KEY = …` in `source`'s `[figure]` table, where it is written there.
pub(super) fn figure_key_position(source: &str, key: &str) -> Option<(usize, usize)> {
    let (start, _) = indented_lines(source).find(|(_, line)| line.starts_with("[figure]"))?;
    key_offset(source, start, key).map(|offset| line_col(source, offset))
}

/// The JSON Schema of `RawScene`: every key the reader takes, with its type.
pub(super) fn schema() -> schemars::Schema {
    let settings = schemars::generate::SchemaSettings::draft2020_12()
        .with_transform(schemars::transform::RecursiveTransform(without_null));
    let mut schema = settings.into_generator().into_root_schema_for::<RawScene>();
    // Which keys each motion type takes (the reader refuses the others).
    let by_type: Vec<serde_json::Value> = super::MotionKind::ALL
        .iter()
        .map(|kind| {
            // A recorded motion lasts as long as its samples.
            let mut keys = vec!["type"];
            if *kind != super::MotionKind::Recorded {
                keys.push("duration");
            }
            keys.extend(kind.keys());
            serde_json::json!({
                "if": { "properties": { "type": { "const": kind.name() } } },
                "then": { "propertyNames": { "enum": keys } },
            })
        })
        .collect();
    if let Some(motion) = schema
        .get_mut("$defs")
        .and_then(|defs| defs.get_mut("Motion"))
        .and_then(|m| m.as_object_mut())
    {
        motion.insert("allOf".into(), by_type.into());
    }
    schema.insert("title".into(), "rotviz scene".into());
    schema.insert(
        "description".into(),
        "A rotviz scene file: the body, its motion, the output and the figure (docs/scene-format.md).".into(),
    );
    schema
}

/// TOML has no null (a key left out is how a value is not given), so an optional key's schema
/// is its value's alone.
fn without_null(schema: &mut schemars::Schema) {
    let Some(object) = schema.as_object_mut() else {
        return;
    };
    if let Some(serde_json::Value::Array(types)) = object.get_mut("type") {
        types.retain(|t| t != "null");
        if let [only] = types.as_slice() {
            let only = only.clone();
            object.insert("type".into(), only);
        }
    }
    let null = serde_json::json!({ "type": "null" });
    if let Some(serde_json::Value::Array(choices)) = object.get_mut("anyOf") {
        choices.retain(|c| *c != null);
        if let [serde_json::Value::Object(only)] = choices.as_slice() {
            let only = only.clone();
            object.remove("anyOf");
            object.extend(only);
        }
    }
}

pub(super) fn parse(
    source: &str,
    origin: &str,
    default_name: &str,
    folder: Option<&std::path::Path>,
    caps: Option<&Limits>,
) -> Result<Scene, SceneError> {
    let cx = Context {
        source,
        origin,
        folder,
        warnings: Default::default(),
    };
    let raw: RawScene = toml::from_str(source).map_err(|e| {
        let mut message = in_toml_words(&suggest(e.message()));
        let not_a_list = e.message().starts_with("wanted string or table");
        if let Some(header) = e
            .span()
            .filter(|_| not_a_list)
            .and_then(|span| wrong_array_of_tables(source, span.start))
        {
            message = header;
        }
        match e.span() {
            // A value the types refuse (a colour, a number out of its type) is named by its key.
            Some(span) => match value_key(source, span.start) {
                Some(key) => cx.at(span.start, format!("`{key}`: {message}")),
                None => cx.at(span.start, message),
            },
            None => SceneError {
                over_budget: false,
                origin: origin.into(),
                position: None,
                message: clip(message),
            },
        }
    })?;
    let name = read_name(&cx, &raw.name, default_name)?;
    let at = |offset: usize, message: String| cx.at(offset, message);
    let model = super::body::Reader {
        at: &at,
        folder: cx.folder,
    }
    .read(&raw.body, table_start(source, "body"))?;
    // The output's limits first: they bound the log a recorded motion reads.
    let (output, limits, limit_offsets) =
        read_output(&cx, raw.output.as_ref().map(|o| o.get_ref()))?;
    let limits = match caps {
        Some(caps) => limits.within(caps),
        None => limits,
    };
    let (motion, duration) = super::motion::read(&cx, &raw.motion, model.is_box(), limits)?;
    let body = settle_body(&cx, model, &motion)?;
    let figure = read_figure(&cx, raw.figure, motion.kind(), &body)?;
    let scene = Scene {
        name,
        figure,
        body,
        motion,
        duration,
        frame_count: super::FrameTimes::at_fps(duration, output.fps).count,
        output,
        limits,
        source: source.to_string(),
        origin: origin.to_string(),
        warnings: cx.warnings.take(),
    };
    // The work the scene asks for, before any of it is done or allocated.
    scene.check_work().map_err(|over| {
        // At the limit's key if the scene sets it, else at what asks for the work.
        let asker = match over.key {
            "max_trail_samples" => key_offset(source, figure_table_start(source), "trail_duration"),
            _ => None,
        };
        let offset = limit_offsets
            .iter()
            .find(|(key, _)| *key == over.key)
            .map(|(_, offset)| *offset)
            .or(asker)
            .or(raw
                .motion
                .get_ref()
                .duration
                .as_ref()
                .map(|d| d.span().start))
            .unwrap_or(raw.motion.span().start);
        SceneError {
            over_budget: true,
            ..cx.at(offset, over.message)
        }
    })?;
    Ok(scene)
}

/// `name`, checked as the output folder's name; the file's stem if not given.
fn read_name(cx: &Context, name: &Option<S<String>>, default: &str) -> Result<String, SceneError> {
    let Some(n) = name else {
        return Ok(default.to_string());
    };
    if !is_folder_name(n.get_ref()) {
        return Err(cx.spanned(
            n,
            "`name` names the output folder: use letters, digits, '-', '_' and '.' only",
        ));
    }
    // A file name has at most 255 bytes, and the name becomes files' names with suffixes; a
    // longer name would fail only when the first file is written.
    let length = n.get_ref().len();
    if length > MAX_NAME_CHARS {
        return Err(cx.spanned(
            n,
            format!(
                "`name` is {length} characters; at most {MAX_NAME_CHARS} (it names the output folder and files)"
            ),
        ));
    }
    Ok(n.get_ref().clone())
}

/// The body about the point it turns about: the heavy top's below the box, the rigid body's
/// pivot, else the centre of mass.
fn settle_body(
    cx: &Context,
    model: super::body::BodyModel,
    motion: &MotionSpec,
) -> Result<Body, SceneError> {
    let com = match motion {
        MotionSpec::HeavyTop { com_distance, .. } => Some(*com_distance),
        _ => None,
    };
    let fixed_point = match (motion, com) {
        (_, Some(l)) => DVec3::new(0.0, 0.0, -l),
        (MotionSpec::RigidBody { pivot: Some(p), .. }, _) => *p,
        _ => model.props.center_of_mass,
    };
    let (mass, half_extents, given_moments) =
        (model.props.mass, model.half_extents, model.given_moments);
    let (shape, inertia, center_of_mass) = model.about(fixed_point).map_err(|(at, m)| {
        let at = if at == 0 {
            table_start(cx.source, "body")
        } else {
            at
        };
        cx.at(at, m)
    })?;
    let (shape, moments) = match shape {
        // The box keeps its own axes and its moments in closed form (as before parts).
        Shape::Box => (
            Shape::Box,
            resolve_moments(mass, half_extents, given_moments, None),
        ),
        _ if com.is_some() => (
            Shape::Box,
            resolve_moments(mass, half_extents, given_moments, com),
        ),
        other => (other, inertia.frame.moments),
    };
    Ok(Body {
        half_extents,
        mass,
        moments,
        shape,
        inertia,
        center_of_mass,
    })
}

/// Where each limit the scene sets is written: its key and byte offset.
type LimitOffsets = Vec<(&'static str, usize)>;

/// `[output]`: frame rate, size, crop and the scene's own work limits, with where each limit
/// is written (for errors about it).
fn read_output(
    cx: &Context,
    raw: Option<&RawOutput>,
) -> Result<(Output, Limits, LimitOffsets), SceneError> {
    let mut limits = Limits::default();
    let mut limit_offsets = Vec::new();
    let Some(o) = raw else {
        let output = Output {
            fps: 30.0,
            size: [1280, 720],
            crop: None,
        };
        return Ok((output, limits, limit_offsets));
    };
    let fps = o
        .fps
        .as_ref()
        .map(|f| cx.positive("fps", f))
        .transpose()?
        .unwrap_or(30.0);
    let size = match &o.size {
        Some(s) => {
            let [w, h] = s.get_ref().0;
            if w == 0 || h == 0 || w > MAX_IMAGE_SIDE || h > MAX_IMAGE_SIDE {
                return Err(cx.spanned(
                    s,
                    format!(
                        "`size` must be between 1 and {MAX_IMAGE_SIDE} pixels a side, got {w}×{h}"
                    ),
                ));
            }
            [w, h]
        }
        None => [1280, 720],
    };
    for (key, value, slot) in [
        ("max_frames", &o.max_frames, &mut limits.max_frames),
        ("max_pixels", &o.max_pixels, &mut limits.max_pixels),
        ("max_steps", &o.max_steps, &mut limits.max_steps),
        (
            "max_trail_samples",
            &o.max_trail_samples,
            &mut limits.max_trail_samples,
        ),
        ("max_samples", &o.max_samples, &mut limits.max_samples),
        ("max_log_bytes", &o.max_log_bytes, &mut limits.max_log_bytes),
    ] {
        if let Some(v) = value {
            *slot = *v.get_ref();
            limit_offsets.push((key, v.span().start));
        }
    }
    let crop = read_crop(cx, o)?;
    Ok((Output { fps, size, crop }, limits, limit_offsets))
}

/// `crop` and `crop_margin`: the margin round a still cut to what it draws, if it is cut.
fn read_crop(cx: &Context, o: &RawOutput) -> Result<Option<f32>, SceneError> {
    let margin = match &o.crop_margin {
        Some(m) => {
            let value = *m.get_ref();
            if !(0.0..=1000.0).contains(&value) {
                return Err(cx.spanned(
                    m,
                    format!("`crop_margin` is pixels at 720 lines, 0 to 1000, got {value}"),
                ));
            }
            value as f32
        }
        None => super::DEFAULT_CROP_MARGIN,
    };
    match o.crop.as_ref().map(|c| (c, c.get_ref().as_str())) {
        None | Some((_, "none")) => match &o.crop_margin {
            // A margin round nothing cut is a mistake worth saying.
            Some(m) => Err(cx.spanned(
                m,
                "`crop_margin` is the margin of `crop = \"content\"`, which this scene does not ask",
            )),
            None => Ok(None),
        },
        Some((_, "content")) => Ok(Some(margin)),
        Some((c, other)) => Err(cx.spanned(
            c,
            format!(
                "`crop` is \"content\" (cut a still to what is drawn) or \"none\", got \"{other}\""
            ),
        )),
    }
}

/// `[figure]`, every default settled for the motion; an error points at the key it names.
fn read_figure(
    cx: &Context,
    raw: Option<RawFigure>,
    kind: super::MotionKind,
    body: &Body,
) -> Result<FigureSpec, SceneError> {
    let source = cx.source;
    let figure_start = figure_table_start(source);
    let given = raw.is_some();
    let figure = FigureSpec::resolve(raw.unwrap_or_default(), kind).map_err(|e| {
        let offset = Some(&e.key)
            .filter(|_| given)
            .and_then(|key| figure_key_offset(source, figure_start, key))
            .unwrap_or(figure_start);
        cx.at(offset, e.message)
    })?;
    if figure.cones && crate::dynamics::symmetry_axis(body.moments).is_none() {
        return Err(cx.at(
            key_offset(source, figure_start, "cones").unwrap_or(figure_start),
            format!(
                "`figure.cones` needs a symmetric body (two equal principal moments), got moments {:?}; the body cone turns about the axis of symmetry",
                body.moments.to_array()
            ),
        ));
    }
    Ok(figure)
}

#[cfg(test)]
mod tests {
    use crate::scene::Scene;

    const BOX: &str =
        "[body]\nhalf_extents = [1.0, 1.0, 1.0]\nmass = 1.0\n[motion]\ntype = \"torque_free\"\n";

    fn error(source: &str) -> String {
        Scene::parse(source, "t.toml", "t").unwrap_err().to_string()
    }

    /// A scene's messages say "a number", "a whole number", "an array", "a table": never a Rust
    /// type (issue 40, message 7).
    #[test]
    fn type_mistakes_are_worded_in_toml() {
        let cases = [
            (format!("{BOX}duration = \"4\"\n"), "6:12: `motion.duration`: invalid type: string \"4\", expected a number"),
            (format!("{BOX}duration = 1.0\n[output]\nsize = [1, \"a\"]\n"), "expected a whole number"),
            (format!("{BOX}duration = 1.0\n[output]\nmax_frames = -1\n"), "expected a whole number, 0 or more"),
            (format!("{BOX}duration = 1.0\nsteps = 3\n"), "expected an array"),
            ("[body]\nhalf_extents = [1.0, 1.0, 1.0]\nmass = 1.0\n[motion]\ntype = \"rotations\"\nduration = 1.0\nsteps = [[\"x\"]]\n".to_string(), "expected a pair"),
            (format!("{BOX}duration = 1.0\n[figure]\nstyle = []\n"), "expected a table"),
            (format!("{BOX}duration = 1.0\n[figure]\nmsaa = 2.5\n"), "invalid type: number `2.5`"),
            (format!("{BOX}duration = 1.0\n[figure]\nstyle = 3\n"), "expected a table"),
            (format!("{BOX}duration = 1.0\n[figure]\nvector = {{ direction = 3 }}\n"), "expected an array"),
        ];
        let rust = [
            "f64", "f32", "u8", "u16", "u32", "u64", "usize", "i32", "i64", "struct ", "sequence",
            "a map", "tuple", "Raw",
        ];
        for (source, needle) in cases {
            let e = error(&source);
            assert!(e.contains(needle), "expected {needle:?} in {e}");
            for word in rust {
                assert!(!e.contains(word), "{word:?} in {e}");
            }
        }
    }

    /// A string left open says what is missing (issue 40, message 6).
    #[test]
    fn a_string_left_open_says_its_quote_is_missing() {
        let e = error("name = \"euler-sweep\n[body]\nhalf_extents = [1.0, 1.0, 1.0]\n");
        assert!(e.starts_with("t.toml:1:"), "{e}");
        assert!(e.contains("closing quote"), "{e}");
    }

    /// The lists of tables the messages know are the schema's.
    #[test]
    fn the_lists_of_tables_are_the_schemas() {
        let schema = super::schema();
        let root = schema.as_value();
        let mut lists = Vec::new();
        for (table, property) in root["properties"].as_object().unwrap() {
            let def = property["$ref"].as_str().unwrap_or_default();
            let def = &root["$defs"][def.trim_start_matches("#/$defs/")];
            for (key, s) in def["properties"].as_object().into_iter().flatten() {
                if s["type"] == "array" && s["items"].get("$ref").is_some() {
                    lists.push(format!("{table}.{key}"));
                }
            }
        }
        lists.sort();
        let mut known: Vec<String> = super::LISTS_OF_TABLES.map(String::from).to_vec();
        known.sort();
        assert_eq!(lists, known);
    }

    /// `[[figure.view]]` for `[[figure.views]]` names both (issue 40, message 2).
    #[test]
    fn a_list_of_tables_under_a_wrong_key_suggests_the_list_meant() {
        let e = error(&format!(
            "{BOX}duration = 1.0\n[[figure.view]]\ncaption = \"a\"\n"
        ));
        assert!(e.starts_with("t.toml:7:1:"), "{e}");
        assert!(
            e.contains("`[[figure.view]]` opens a list of tables")
                && e.contains("did you mean `[[figure.views]]`?"),
            "{e}"
        );
        // A missing key inside a real list of tables keeps its own message.
        let e = error(&format!(
            "{BOX}duration = 1.0\n[[figure.vector]]\nlabel = \"a\"\n"
        ));
        assert!(e.contains("missing field `direction`"), "{e}");
    }
}
