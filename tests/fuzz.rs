//! Fuzzing by property: random scene files (built from the format's own keys with hostile
//! values, and byte-level mutations of the presets) and random `convert` input never panic;
//! what is accepted builds and draws within its limits.

use crate::common;

use proptest::prelude::*;
use rotviz_core::convert::{RotationInput, summarize};
use rotviz_core::rotation::{Convention, EulerAngles};
use rotviz_core::scene::Scene;

/// Values a careless or hostile user writes.
fn value() -> impl Strategy<Value = String> {
    let tokens = prop::sample::select(vec![
        "0",
        "-0.0",
        "1",
        "-1",
        "2.5",
        "1e308",
        "-1e308",
        "1e-308",
        "5e-324",
        "nan",
        "inf",
        "-inf",
        "1e20",
        "1e12",
        "1e6",
        "1e-7",
        "123456789012",
        "-9999999999",
        "true",
        "\"\"",
        "\"x\"",
        "\"#ffffff\"",
        "\"transparent\"",
        "\"perspective\"",
        "\"dashed\"",
        "\"smoothstep\"",
        "[]",
        "{}",
        "[1, 2]",
        "[1, 2, 3]",
        "[1, 2, 3, 4]",
        "[0, 0, 10]",
        "[1e39, 1, 1]",
        "[\"a\", 1, 2]",
        "[[1], 2, 3]",
        "18446744073709551615",
        "4294967296",
    ]);
    prop_oneof![
        4 => tokens.prop_map(String::from),
        2 => any::<f64>().prop_map(|v| format!("{v:?}")),
        1 => (-1e9..1e9f64).prop_map(|v| format!("{v}")),
        1 => prop::collection::vec(-1e3..1e3f64, 0..5)
            .prop_map(|v| format!("{v:?}")),
        1 => prop::collection::vec(0u32..40_000, 0..4).prop_map(|v| format!("{v:?}")),
    ]
}

const BODY_KEYS: &[&str] = &["half_extents", "mass", "inertia", "density"];
const MOTION_KEYS: &[&str] = &[
    "type",
    "euler",
    "euler_deg",
    "omega",
    "euler_rates",
    "duration",
    "gravity",
    "com_distance",
    "euler_target",
    "euler_deg_target",
    "easing",
];
const OUTPUT_KEYS: &[&str] = &["fps", "size", "max_frames", "max_pixels", "max_steps"];
const FIGURE_KEYS: &[&str] = &[
    "camera",
    "azimuth_deg",
    "elevation_deg",
    "distance",
    "fov_deg",
    "eye",
    "target",
    "zoom",
    "background",
    "msaa",
    "box",
    "box_color",
    "box_opacity",
    "edges",
    "trail",
    "trail_duration",
    "labels",
    "label_size",
    "line_width",
    "hidden",
    "angle_arcs",
    "euler_axis",
];
const TYPES: &[&str] = &[
    "\"torque_free\"",
    "\"heavy_top\"",
    "\"euler_sweep\"",
    "\"euler_rates\"",
    "\"euler_theorem\"",
    "\"bouncy\"",
];

fn table(name: &'static str, keys: &'static [&'static str]) -> impl Strategy<Value = String> {
    prop::collection::vec((prop::sample::select(keys), value()), 0..8).prop_map(move |pairs| {
        let mut out = format!("[{name}]\n");
        let mut seen = std::collections::BTreeSet::new();
        for (k, v) in pairs {
            // Duplicate keys are a TOML error, tested often enough by the first one.
            if seen.insert(k) {
                out += &format!("{k} = {v}\n");
            }
        }
        out
    })
}

/// A scene of the format's own tables and keys, with random values; a plausible core is kept
/// often enough that many get past the parser into validation, motion and figure.
fn scene_text() -> impl Strategy<Value = String> {
    (
        table("body", BODY_KEYS),
        table("motion", MOTION_KEYS),
        prop::sample::select(TYPES),
        table("output", OUTPUT_KEYS),
        table("figure", FIGURE_KEYS),
        any::<bool>(),
        (0.01..5.0f64),
        (0..3usize, value()),
    )
        .prop_map(
            |(body, motion, kind, output, figure, plausible, duration, (extras, target))| {
                if plausible {
                    // The keys each motion type needs, then at most one random motion key and two
                    // random figure keys (not repeating a core key, which TOML rejects).
                    let core = match kind {
                        "\"heavy_top\"" => "com_distance = 0.5\n".to_string(),
                        "\"euler_sweep\"" | "\"euler_theorem\"" if extras == 2 => {
                            format!("euler_target = {target}\n")
                        }
                        "\"euler_sweep\"" | "\"euler_theorem\"" => {
                            "euler_deg_target = [60, 40, 75]\n".to_string()
                        }
                        "\"euler_rates\"" => "euler_rates = [1.0, 0.5, 0.2]\n".to_string(),
                        _ => String::new(),
                    };
                    let core_key = core.split(' ').next().unwrap_or("");
                    let motion_extra: String = motion
                        .lines()
                        .skip(1)
                        .filter(|l| {
                            let key = l.split(' ').next().unwrap_or("");
                            !matches!(key, "type" | "duration") && key != core_key
                        })
                        .take(extras.min(1))
                        .map(|l| format!("{l}\n"))
                        .collect();
                    let figure_extra: String = figure
                        .lines()
                        .skip(1)
                        .take(extras)
                        .map(|l| format!("{l}\n"))
                        .collect();
                    format!(
                        "[body]\nhalf_extents = [1.0, 0.6, 0.3]\nmass = 1.0\n\
                     [motion]\ntype = {kind}\nduration = {duration}\n{core}{motion_extra}\
                     [output]\nfps = 10.0\nsize = [64, 36]\nmax_steps = 20000\n\
                     [figure]\n{figure_extra}"
                    )
                } else {
                    format!("{body}{motion}{output}{figure}")
                }
            },
        )
}

/// Byte-level damage to a preset: replaced, inserted and deleted bytes.
fn mutated_preset() -> impl Strategy<Value = String> {
    let sources: Vec<String> = rotviz_core::scene::presets()
        .iter()
        .map(|p| rotviz_core::scene::preset(p.name).unwrap().source)
        .collect();
    (
        prop::sample::select(sources),
        prop::collection::vec((any::<prop::sample::Index>(), any::<u8>(), 0..3u8), 1..6),
    )
        .prop_map(|(source, edits)| {
            let mut bytes = source.into_bytes();
            for (at, byte, op) in edits {
                let i = at.index(bytes.len().max(1));
                match op {
                    0 if i < bytes.len() => bytes[i] = byte,
                    1 => bytes.insert(i.min(bytes.len()), byte),
                    _ if i < bytes.len() => {
                        bytes.remove(i);
                    }
                    _ => {}
                }
            }
            String::from_utf8_lossy(&bytes).into_owned()
        })
}

/// 10⁴ random scenes: none panics, and enough of them pass the parser (and are drawn) that
/// validation, motion and figure are really exercised.
#[test]
fn random_scenes_never_panic() {
    use proptest::test_runner::{Config, TestRunner};
    let mut runner = TestRunner::new(Config {
        cases: 10_000,
        failure_persistence: None,
        ..Config::default()
    });
    let accepted = std::cell::Cell::new(0u32);
    let drawn = std::cell::Cell::new(0u32);
    runner
        .run(&scene_text(), |text| {
            if let Ok(scene) = Scene::parse(&text, "fuzz.toml", "fuzz") {
                accepted.set(accepted.get() + 1);
                // Cheap scenes only here (parsing is the target); a smaller run draws tops.
                let top = matches!(
                    scene.motion,
                    rotviz_core::scene::MotionSpec::HeavyTop { .. }
                );
                if scene.duration <= 5.0 && !top {
                    exercise(&scene);
                    drawn.set(drawn.get() + 1);
                }
            }
            Ok(())
        })
        .unwrap();
    println!(
        "{} of 10000 accepted, {} drawn",
        accepted.get(),
        drawn.get()
    );
    assert!(accepted.get() > 500, "only {} accepted", accepted.get());
    assert!(drawn.get() > 300, "only {} drawn", drawn.get());
}

/// What an accepted scene must survive: its motion and its first and last frames.
fn exercise(scene: &Scene) {
    let Ok(motion) = scene.build_motion() else {
        return;
    };
    let figure = rotviz_core::figure::Figure::new(scene, &motion);
    for t in [0.0, scene.duration] {
        let frame = figure.frame(&motion, t);
        let points: usize = frame.lines.iter().map(|l| l.points.len()).sum();
        assert!(points < 1_000_000, "{points} line points in one frame");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 10_000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn damaged_presets_never_panic(text in mutated_preset()) {
        let _ = Scene::parse(&text, "fuzz.toml", "fuzz");
    }

    #[test]
    fn random_rotations_never_panic(
        values in prop::collection::vec(prop_oneof![
            any::<f64>(),
            prop::sample::select(vec![0.0, -0.0, 1.0, f64::NAN, f64::INFINITY, 1e308, 1e-308, 1.0 + 1e-10]),
        ], 9),
        kind in 0..3u8,
        convention in prop::sample::select(Convention::all()),
    ) {
        let input = match kind {
            0 => RotationInput::Euler(EulerAngles::new(values[0], values[1], values[2])),
            1 => RotationInput::Matrix([
                [values[0], values[1], values[2]],
                [values[3], values[4], values[5]],
                [values[6], values[7], values[8]],
            ]),
            _ => RotationInput::EulerParameters([values[0], values[1], values[2], values[3]]),
        };
        if let Ok(summary) = summarize(input, convention) {
            let _ = summary.table();
            let _ = summary.to_json();
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, failure_persistence: None, ..ProptestConfig::default() })]

    /// Heavy tops too, through motion and figure.
    #[test]
    fn accepted_scenes_build_and_draw(text in scene_text()) {
        if let Ok(scene) = Scene::parse(&text, "fuzz.toml", "fuzz") {
            exercise(&scene);
        }
    }

    /// The command line itself: random arguments to `convert` end in 0 or 2, never a panic.
    #[test]
    fn random_convert_arguments_never_panic(
        args in prop::collection::vec(prop::sample::select(vec![
            "--euler", "--matrix", "--quaternion", "--degrees", "--json", "--convention",
            "zyx-active", "xyz-extrinsic-passive", "bogus", "1", "-1", "-1.98e-10", "1e309",
            "nan", "-inf", "0", "0.5", "--", "-", "--help",
        ]), 0..12),
    ) {
        let mut all = vec!["convert"];
        all.extend(args.iter().copied());
        let (code, _, stderr) = common::rotviz(&all);
        prop_assert!(code == 0 || code == 2, "{all:?}: exit {code}: {stderr}");
        prop_assert!(!stderr.contains("panicked"), "{all:?}: {stderr}");
    }
}
