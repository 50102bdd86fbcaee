//! Every numeric key of the scene format at the values a hostile or careless user writes
//! (±1e30, 0, −1, NaN, the largest integers): each is refused at parse time with a message at
//! its key's line, or it is drawn — as a PNG by the adapter and as an SVG — without a panic.
//! A new numeric key belongs in `CASES`.

use rotviz::{Adapter, Backend, Format, Pipeline, RenderRequest, Scene, Sink};

/// A key's place and shape: `table` (`figure`, `figure.panels`, `[[figure.vector]]`…), `key`,
/// and how many numbers it holds (0: one number; n: an array of n, each set to the value).
struct Case {
    motion: &'static str,
    table: &'static str,
    key: &'static str,
    numbers: usize,
}

const fn case(motion: &'static str, table: &'static str, key: &'static str, n: usize) -> Case {
    Case {
        motion,
        table,
        key,
        numbers: n,
    }
}

const TF: &str = "torque_free";
const TOP: &str = "heavy_top";
const SWEEP: &str = "euler_sweep";
const RATES: &str = "euler_rates";
const ROT: &str = "rotations";
const RB: &str = "rigid_body";

const CASES: &[Case] = &[
    case(TF, "body", "half_extents", 3),
    case(TF, "body", "mass", 0),
    case(TF, "body", "density", 0),
    case(TF, "body", "inertia", 3),
    case(TF, "motion", "euler", 3),
    case(TF, "motion", "euler_deg", 3),
    case(TF, "motion", "omega", 3),
    case(TF, "motion", "duration", 0),
    case(RATES, "motion", "euler_rates", 3),
    case(TOP, "motion", "gravity", 0),
    case(TOP, "motion", "com_distance", 0),
    case(TOP, "motion", "omega", 3),
    case(SWEEP, "motion", "euler_target", 3),
    case(SWEEP, "motion", "euler_deg_target", 3),
    case(TF, "output", "fps", 0),
    case(TF, "output", "size", 2),
    case(TF, "output", "max_frames", 0),
    case(TF, "output", "max_pixels", 0),
    case(TF, "output", "max_steps", 0),
    case(TF, "output", "max_trail_samples", 0),
    case(TF, "figure", "azimuth_deg", 0),
    case(TF, "figure", "elevation_deg", 0),
    case(TF, "figure", "distance", 0),
    case(TF, "figure", "fov_deg", 0),
    case(TF, "figure", "eye", 3),
    case(TF, "figure", "target", 3),
    case(TF, "figure", "zoom", 0),
    case(TF, "figure", "msaa", 0),
    case(TF, "figure", "box_opacity", 0),
    case(TF, "figure", "trail_duration", 0),
    case(TF, "figure", "label_size", 0),
    case(TF, "figure", "line_width", 0),
    case(ROT, "figure", "views_per_row", 0),
    case(TF, "[[figure.vector]]", "direction", 3),
    case(TF, "[[figure.vector]]", "length", 0),
    case(TF, "[[figure.point]]", "position", 3),
    case(TF, "[[figure.text]]", "position", 2),
    case(TF, "[[figure.text]]", "size", 0),
    case(TF, "figure.panels", "size", 0),
    case(RATES, "figure.moving_point", "start", 3),
    case(RATES, "figure.moving_point", "velocity", 3),
    case(TF, "figure.style.body_z", "width", 0),
    case(TF, "figure.style.body_z", "label_size", 0),
    case(ROT, "[[figure.views]]", "azimuth_deg", 0),
    case(ROT, "[[figure.views]]", "elevation_deg", 0),
    case(TF, "[[figure.views]]", "omega", 3),
    case(RB, "motion", "omega", 3),
    case(RB, "motion", "torque", 3),
    case(RB, "motion", "pivot", 3),
    case(RB, "motion", "gravity", 0),
    case(RB, "motion", "damping", 0),
    case(RB, "[[motion.impulse]]", "at", 0),
    case(RB, "[[motion.impulse]]", "angular_impulse", 3),
];

const VALUES: &[&str] = &[
    "1e30",
    "-1e30",
    "0",
    "-1",
    "nan",
    "inf",
    "9223372036854775807",
    "-9223372036854775808",
];

/// The lines of a small scene of `motion`, each table with the keys it needs.
fn tables(motion: &str) -> Vec<(String, Vec<(String, String)>)> {
    let t = |name: &str, keys: &[(&str, &str)]| {
        (
            name.to_string(),
            keys.iter()
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect(),
        )
    };
    let motion_keys: Vec<(&str, &str)> = match motion {
        TF => vec![("euler", "[0.0, 0.3, 0.0]"), ("omega", "[0.6, -0.2, 2.0]")],
        TOP => vec![
            ("euler_deg", "[0.0, 30.0, 0.0]"),
            ("omega", "[0.0, 0.0, 25.0]"),
            ("gravity", "9.81"),
            ("com_distance", "0.6"),
        ],
        SWEEP => vec![("euler_deg_target", "[60.0, 40.0, 75.0]")],
        RATES => vec![
            ("euler_deg", "[0.0, 25.0, 0.0]"),
            ("euler_rates", "[0.8, 0.0, 3.0]"),
        ],
        ROT => vec![("steps", "[[\"x\", 90.0], [\"y\", 90.0]]")],
        RB => vec![
            ("omega", "[0.1, 0.2, 3.0]"),
            ("torque", "[0.0, 0.0, 0.5]"),
            ("pivot", "[0.0, 0.0, -0.5]"),
            ("damping", "0.1"),
        ],
        other => panic!("no base scene for {other}"),
    };
    let mut motion_table = vec![("type", format!("\"{motion}\""))];
    motion_table.extend(motion_keys.iter().map(|(k, v)| (*k, v.to_string())));
    motion_table.push(("duration", "2.0".into()));
    vec![
        t(
            "body",
            &[("half_extents", "[1.0, 0.6, 0.3]"), ("mass", "1.0")],
        ),
        (
            "motion".into(),
            motion_table
                .into_iter()
                .map(|(k, v)| (k.to_string(), v))
                .collect(),
        ),
        t("output", &[("fps", "2.0"), ("size", "[64, 36]")]),
        t("figure", &[]),
    ]
}

/// The scene with `case`'s key set to `value` (in every element of an array).
fn scene_text(case: &Case, value: &str) -> String {
    let written = if case.numbers == 0 {
        value.to_string()
    } else {
        format!("[{}]", vec![value; case.numbers].join(", "))
    };
    let mut tables = tables(case.motion);
    // What a sub-table needs beside the key under test.
    let companions: &[(&str, &str)] = match case.table {
        "[[figure.vector]]" => &[("direction", "[1.0, 0.0, 0.0]")],
        "[[figure.point]]" => &[("position", "[1.0, 0.0, 0.0]")],
        "[[figure.text]]" => &[("text", "\"note\""), ("position", "[10.0, 10.0]")],
        "figure.panels" => &[("series", "[\"omega\"]")],
        "figure.moving_point" => &[
            ("start", "[0.5, 0.0, 0.0]"),
            ("velocity", "[0.1, 0.0, 0.0]"),
        ],
        "[[figure.views]]" if case.motion == ROT => &[("steps", "[[\"y\", 90.0]]")],
        "[[figure.views]]" => &[("omega", "[0.0, 1.0, 0.0]")],
        "[[motion.impulse]]" => &[("at", "1.0"), ("angular_impulse", "[0.1, 0.0, 0.0]")],
        _ => &[],
    };
    let name = case.table.to_string();
    if !tables.iter().any(|(n, _)| *n == name) {
        let keys = companions
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        tables.push((name.clone(), keys));
    }
    let table = tables.iter_mut().find(|(n, _)| *n == name).unwrap();
    // Keys that exclude each other: the one under test replaces its partner.
    let partner = match case.key {
        "euler" => "euler_deg",
        "euler_deg" => "euler",
        "euler_target" => "euler_deg_target",
        "euler_deg_target" => "euler_target",
        "omega" => "euler_rates",
        "euler_rates" => "omega",
        _ => "",
    };
    table.1.retain(|(k, _)| k != partner);
    match table.1.iter_mut().find(|(k, _)| k == case.key) {
        Some(slot) => slot.1 = written,
        None => table.1.push((case.key.to_string(), written)),
    }
    let mut text = String::new();
    for (name, keys) in &tables {
        if name.starts_with("[[") {
            text += &format!("{name}\n");
        } else {
            text += &format!("[{name}]\n");
        }
        for (k, v) in keys {
            text += &format!("{k} = {v}\n");
        }
    }
    text
}

#[test]
fn every_numeric_key_at_extreme_values_is_refused_at_its_line_or_drawn() {
    // The views case needs a second view to be a views figure at all; the base scenes are
    // checked to parse first, so that every refusal below is the value's.
    for case in CASES {
        let base = scene_text(case, "1");
        if let Err(e) = Scene::parse(&base, "keys.toml", "keys") {
            // 1 is itself out of range for a few keys (a 1-pixel image side is not).
            assert!(
                e.position.is_some(),
                "{}.{} = 1: {e} has no line",
                case.table,
                case.key
            );
        }
    }
    let mut adapter = Adapter::open(Backend::from_env().unwrap(), None).expect("an adapter");
    let (mut refused, mut drawn) = (0, 0);
    for case in CASES {
        for value in VALUES {
            let text = scene_text(case, value);
            let what = format!("{} {} = {value}", case.table, case.key);
            let scene = match Scene::parse(&text, "keys.toml", "keys") {
                Ok(scene) => scene,
                Err(e) => {
                    refused += 1;
                    let (line, _) = e
                        .position
                        .unwrap_or_else(|| panic!("{what}: {e} has no line"));
                    // The key's line inside its table.
                    let header = if case.table.starts_with("[[") {
                        case.table.to_string()
                    } else {
                        format!("[{}]", case.table)
                    };
                    let lines: Vec<&str> = text.lines().collect();
                    let table_line = lines.iter().position(|l| *l == header).unwrap();
                    let key_line = lines[table_line..]
                        .iter()
                        .position(|l| l.starts_with(&format!("{} = ", case.key)))
                        .map(|i| table_line + i + 1);
                    // At the key itself, or (limits, work) at what asks for the work.
                    assert!(
                        Some(line) == key_line || e.message.contains("max_"),
                        "{what}: at line {line}, the key is at {key_line:?}: {e}\n{text}"
                    );
                    assert!(e.message.len() < 400, "{what}: {e}");
                    continue;
                }
            };
            let pipeline = Pipeline::new(scene);
            let still = RenderRequest {
                still: Some(0.0),
                size: Some([64, 36]),
                ..Default::default()
            };
            let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                for format in [Format::Png, Format::Svg] {
                    let Ok(plan) = pipeline.plan(&still, Some(format)) else {
                        continue;
                    };
                    let _ = pipeline.render(&plan, &Sink::Memory, Some(&mut adapter));
                }
            }));
            assert!(outcome.is_ok(), "{what} panicked:\n{text}");
            drawn += 1;
        }
    }
    assert!(
        refused > 100 && drawn > 20,
        "{refused} refused, {drawn} drawn"
    );
}
