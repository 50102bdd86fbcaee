//! Scene files: the documented examples parse, and every kind of bad input is an error that
//! names file:line:col, never a panic.

use rotviz_core::scene::{Color, MotionSpec, Scene, presets};

const GOOD: &str = r#"
name = "ex14-symmetric-box"
[body]
half_extents = [1.0, 1.0, 0.5]
mass = 3.0
[motion]
type = "torque_free"
euler = [0.0, 0.3, 0.0]
omega = [0.6, -0.2, 2.0]
duration = 10.0
[output]
fps = 30.0
size = [1280, 720]
"#;

fn parse(src: &str) -> Result<Scene, String> {
    Scene::parse(src, "test.toml", "test").map_err(|e| e.to_string())
}

fn error(src: &str) -> String {
    match parse(src) {
        Ok(_) => panic!("accepted:\n{src}"),
        Err(e) => e,
    }
}

#[test]
fn the_issue_example_parses() {
    let s = parse(GOOD).unwrap();
    assert_eq!(s.name, "ex14-symmetric-box");
    assert_eq!(s.frame_count, 301); // 0, 1/30, … 10 s: both ends
    assert_eq!(s.output.size, [1280, 720]);
    assert!((s.body.moments.x - 1.25).abs() < 1e-15 && (s.body.moments.z - 2.0).abs() < 1e-15);
    assert!(matches!(s.motion, MotionSpec::TorqueFree { .. }));
    assert_eq!(s.frame_time(3), 0.1);
}

#[test]
fn every_preset_and_shipped_scene_parses_and_builds() {
    for p in presets() {
        let s = rotviz_core::scene::preset(p.name).unwrap();
        s.build_motion().unwrap();
        assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    }
    for entry in std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes")).unwrap() {
        let path = entry.unwrap().path();
        let s = Scene::from_path(&path).unwrap_or_else(|e| panic!("{e}"));
        s.build_motion().unwrap();
        assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    }
}

#[test]
fn fractional_frame_rates_round_the_frame_count() {
    let s = parse(&GOOD.replace("fps = 30.0", "fps = 29.97")).unwrap();
    assert_eq!(s.frame_count, 301); // round(299.7) + 1
    assert!((s.frame_time(1) - 1.0 / 29.97).abs() < 1e-18);
    // 300 / 29.97 s is past the end: the last frame is the end of the motion.
    assert_eq!(s.frame_time(300), 10.0);
}

#[test]
fn unknown_keys_are_errors_with_a_suggestion_and_position() {
    let e = error(&GOOD.replace("omega = [", "omgea = ["));
    assert!(e.starts_with("test.toml:9:"), "{e}");
    assert!(
        e.contains("unknown field `omgea`") && e.contains("did you mean `omega`?"),
        "{e}"
    );
    let e = error(&GOOD.replace("mass = 3.0", "mass = 3.0\ndensity = 1.0"));
    assert!(e.contains("a box body takes `mass`"), "{e}");
    let e = error(&GOOD.replace("mass = 3.0", "mass = 3.0\ndensty = 1.0"));
    assert!(e.contains("did you mean `density`?"), "{e}");
    let e = error(&GOOD.replace("torque_free", "torque_fre"));
    assert!(
        e.contains("did you mean `torque_free`?") && e.starts_with("test.toml:7:"),
        "{e}"
    );
    let e = error(&GOOD.replace("[output]", "[outptu]"));
    assert!(e.contains("did you mean `output`?"), "{e}");
}

#[test]
fn bad_values_name_their_line() {
    let cases = [
        (
            GOOD.replace("mass = 3.0", "mass = -3.0"),
            "test.toml:5:",
            "mass",
        ),
        (
            GOOD.replace("mass = 3.0", "mass = nan"),
            "test.toml:5:",
            "mass",
        ),
        (
            GOOD.replace("[1.0, 1.0, 0.5]", "[1.0, 0.0, 0.5]"),
            "test.toml:4:",
            "half_extents",
        ),
        (
            GOOD.replace("omega = [0.6, -0.2, 2.0]", "omega = [0.6, inf, 2.0]"),
            "test.toml:9:",
            "omega",
        ),
        (
            GOOD.replace("fps = 30.0", "fps = 0.0"),
            "test.toml:12:",
            "fps",
        ),
        (
            GOOD.replace("size = [1280, 720]", "size = [0, 720]"),
            "test.toml:13:",
            "size",
        ),
        (
            GOOD.replace("size = [1280, 720]", "size = [1280, -720]"),
            "test.toml:13:",
            "expected a whole number from 0 to 4294967295",
        ),
        (
            GOOD.replace("duration = 10.0", "duration = -1.0"),
            "test.toml:10:",
            "duration",
        ),
        (
            GOOD.replace("mass = 3.0", "mass = 3.0\ninertia = [1.0, 1.0, 2.5]"),
            "test.toml:6:",
            "triangle",
        ),
        (
            GOOD.replace("mass = 3.0", "mass = 3.0\ninertia = [1.0, 0.0, 1.0]"),
            "test.toml:6:",
            "positive",
        ),
        (
            GOOD.replace(
                "euler = [0.0, 0.3, 0.0]",
                "euler = [0.0, 0.3, 0.0]\neuler_deg = [0, 1, 0]",
            ),
            "test.toml:9:",
            "not both",
        ),
        (
            GOOD.replace(
                "omega = [0.6, -0.2, 2.0]",
                "omega = [0.6, -0.2, 2.0]\neuler_rates = [1, 0, 0]",
            ),
            "test.toml:10:",
            "not both",
        ),
        (
            GOOD.replace("duration = 10.0", "duration = 10.0\ngravity = 9.81"),
            "test.toml:11:",
            "does not apply",
        ),
        (
            GOOD.replace("mass = 3.0", "mass = \"heavy\""),
            "test.toml:5:",
            "expected a number",
        ),
        (
            GOOD.replace("euler = [0.0, 0.3, 0.0]", "euler = [0.0, 0.3]"),
            "test.toml:8:",
            "expected an array of 3 numbers, got 2",
        ),
        (
            GOOD.replace("name = \"ex14-symmetric-box\"", "name = \"../x\""),
            "test.toml:2:",
            "name",
        ),
        (
            "[body\n".to_string(),
            "test.toml:1:",
            "invalid table header",
        ),
    ];
    for (src, position, needle) in cases {
        assert!(
            !needle.is_empty(),
            "every case names what its message must say"
        );
        let e = error(&src);
        assert!(e.starts_with(position), "expected {position}: {e}");
        assert!(e.contains(needle), "expected {needle:?} in {e}");
        assert_eq!(e.lines().count(), 1, "{e}");
    }
}

/// A long run needs an explicit limit when it is planned; a still of the same scene is one
/// frame, and is not refused for the frames the whole run would have.
#[test]
fn long_runs_need_an_explicit_limit() {
    use rotviz::{Pipeline, Refusal, RenderRequest};
    let plan = |src: &str, request: RenderRequest| {
        let pipeline = Pipeline::new(parse(src).unwrap());
        match pipeline.plan(&request, None) {
            Ok(_) => Ok(()),
            Err(e) if e.refusal() == Refusal::OverBudget => Err(e.to_string()),
            Err(e) => panic!("not over budget: {e}"),
        }
    };
    let long = GOOD.replace("duration = 10.0", "duration = 40000.0");
    let e = plan(&long, RenderRequest::default()).unwrap_err();
    assert!(e.contains("max_frames"), "{e}");
    assert!(e.starts_with("test.toml:"), "at the duration's line: {e}");
    let still = RenderRequest {
        still: Some(1.0),
        ..Default::default()
    };
    plan(&long, still).expect("a still is one frame");
    let more_frames = long.replace(
        "size = [1280, 720]",
        "size = [1280, 720]\nmax_frames = 2000000",
    );
    // 1.2 million 720p frames are also over the pixel budget, which has its own key.
    let e = plan(&more_frames, RenderRequest::default()).unwrap_err();
    assert!(e.contains("output.max_pixels"), "{e}");
    let allowed = more_frames.replace(
        "max_frames = 2000000",
        "max_frames = 2000000\nmax_pixels = 2000000000000",
    );
    assert_eq!(parse(&allowed).unwrap().frame_count, 1_200_001);
    plan(&allowed, RenderRequest::default()).expect("allowed explicitly");
}

#[test]
fn motion_types_need_their_keys() {
    let sweep = "[body]\nhalf_extents = [1, 1, 1]\nmass = 1\n[motion]\ntype = \"euler_sweep\"\nduration = 3\n";
    assert!(error(sweep).contains("euler_target"));
    let ok = parse(&format!(
        "{sweep}euler_deg_target = [60, 40, 75]\neasing = \"cosine\"\n"
    ))
    .unwrap();
    assert!(matches!(ok.motion, MotionSpec::EulerSweep { .. }));
    let e = error(&format!(
        "{sweep}euler_deg_target = [60, 40, 75]\neasing = \"bouncy\"\n"
    ));
    assert!(e.contains("bouncy"), "{e}");
    let top = "[body]\nhalf_extents = [1, 1, 1]\nmass = 1\n[motion]\ntype = \"heavy_top\"\nduration = 3\nomega = [0, 0, 10]\n";
    assert!(error(top).contains("com_distance"));
    assert!(parse(&format!("{top}com_distance = 0.5\n")).is_ok());
    let rates = "[body]\nhalf_extents = [1, 1, 1]\nmass = 1\n[motion]\ntype = \"euler_rates\"\nduration = 3\n";
    assert!(error(rates).contains("euler_rates"));
    assert!(
        parse(&format!(
            "{rates}euler_rates = [0.5, 0, 2]\neuler_deg = [0, 20, 0]\n"
        ))
        .is_ok()
    );
    // Finite rotations in turn, and views of several of them side by side.
    let turns = "[body]\nhalf_extents = [1, 1, 1]\nmass = 1\n[motion]\ntype = \"rotations\"\nduration = 3\n";
    assert!(error(turns).contains("needs `steps`"));
    let ok = parse(&format!(
        "{turns}steps = [[\"x\", 90.0], [\"y′\", -45.0], [\"z'\", 10.0]]\neasing = \"linear\"\n"
    ))
    .unwrap();
    let MotionSpec::Rotations { steps, .. } = &ok.motion else {
        panic!("{:?}", ok.motion)
    };
    assert_eq!(steps.len(), 3);
    assert!(!steps[0].body && steps[1].body && steps[2].body);
    assert!((steps[1].angle + 45f64.to_radians()).abs() < 1e-15);
    for (extra, needle) in [
        ("steps = [[\"w\", 90.0]]", "x, y or z"),
        ("steps = []", "1 to 64"),
        ("steps = [[\"x\", 1e9]]", "at most 36000"),
        (
            "steps = [[\"x\", 90.0]]\nomega = [1, 0, 0]",
            "`omega` does not apply",
        ),
        (
            "steps = [[\"x\", 90.0]]\n[[figure.views]]\nsteps = [[\"q\", 1.0]]",
            "figure.views[0].steps",
        ),
        (
            "steps = [[\"x\", 90.0]]\n[figure]\nviews_per_row = 2",
            "there are none",
        ),
    ] {
        let e = error(&format!("{turns}{extra}\n"));
        assert!(e.contains(needle), "{extra}: {e}");
    }
    let e = error(&format!(
        "{sweep}euler_deg_target = [60, 40, 75]\nsteps = [[\"x\", 90.0]]\n"
    ));
    assert!(e.contains("`steps` does not apply"), "{e}");
    let e = error(&format!(
        "{sweep}euler_deg_target = [60, 40, 75]\n[[figure.views]]\ncaption = \"a\"\n"
    ));
    assert!(e.contains("does not apply to euler_sweep"), "{e}");
    // Spins side by side take their own ω, not steps.
    let e = error(&format!(
        "{GOOD}[[figure.views]]\nsteps = [[\"x\", 90.0]]\n"
    ));
    assert!(e.contains("for torque_free give `omega`"), "{e}");
    let two = parse(&format!(
        "{turns}steps = [[\"x\", 90.0]]\n[figure]\nviews_per_row = 1\n[[figure.views]]\ncaption = \"a\"\n[[figure.views]]\nsteps = [[\"y\", 90.0]]\n"
    ))
    .unwrap();
    assert_eq!(two.figure.views.len(), 2);
    assert_eq!(two.figure.views_per_row, 1);
}

#[test]
fn a_blown_up_simulation_is_an_error() {
    // Numbers that overflow: ω of 1e200 rad/s.
    let src = GOOD.replace("omega = [0.6, -0.2, 2.0]", "omega = [1e200, 1e200, 1e200]");
    let scene = parse(&src).unwrap();
    let e = scene.build_motion().unwrap_err().to_string();
    assert!(e.contains("blew up"), "{e}");
}

/// The examples in docs/scene-format.md are real scenes.
#[test]
fn documented_examples_parse() {
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/scene-format.md"))
        .unwrap();
    let blocks: Vec<&str> = doc
        .split("```toml")
        .skip(1)
        .map(|b| b.split("```").next().unwrap())
        .collect();
    assert!(blocks.len() >= 5);
    for block in blocks {
        let scene = parse(block).unwrap_or_else(|e| panic!("{e}\n{block}"));
        scene.build_motion().unwrap();
    }
}

#[test]
fn figure_errors_name_the_key_line() {
    let base = format!("{GOOD}[figure]\nlabels = true\n");
    let cases = [
        (
            format!("{base}zoom = -1.0\n"),
            "test.toml:16:",
            "figure.zoom",
        ),
        (format!("{base}msaa = 3\n"), "test.toml:16:", "figure.msaa"),
        (
            format!("{base}background = \"blue\"\n"),
            "test.toml:16:",
            "figure.background",
        ),
        (
            format!("{base}hidden = \"dotted\"\n"),
            "test.toml:16:",
            "dotted",
        ),
        (
            format!("{base}camra = \"perspective\"\n"),
            "test.toml:16:",
            "did you mean `camera`?",
        ),
        (
            format!("{base}elevation_deg = 90.0\n"),
            "test.toml:16:",
            "elevation_deg",
        ),
    ];
    for (src, position, needle) in cases {
        let e = error(&src);
        assert!(
            e.starts_with(position) && e.contains(needle),
            "expected {position} … {needle}: {e}"
        );
    }
    // The constructions of torque-free motion: on that motion only, the cones on a symmetric
    // body only (GOOD's box is symmetric; a third edge makes it not).
    assert!(parse(&format!("{base}cones = true\npoinsot = true\n")).is_ok());
    let asymmetric = base.replace("[1.0, 1.0, 0.5]", "[1.0, 0.8, 0.5]");
    let top = base.replace(
        "type = \"torque_free\"",
        "type = \"heavy_top\"\ngravity = 9.81\ncom_distance = 1.0",
    );
    let cases = [
        (
            format!("{asymmetric}cones = true\n"),
            "test.toml:16:",
            "needs a symmetric body",
        ),
        (
            format!("{top}poinsot = true\n"),
            "test.toml:18:",
            "`figure.poinsot` draws a construction of torque-free motion",
        ),
    ];
    for (src, position, needle) in cases {
        let e = error(&src);
        assert!(
            e.starts_with(position) && e.contains(needle),
            "expected {position} … {needle}: {e}"
        );
    }
    let ok = parse(&format!(
        "{base}camera = \"perspective\"\nbackground = \"transparent\"\nmsaa = 4\n"
    ))
    .unwrap();
    assert_eq!(ok.figure.msaa, Some(4));
    assert!(
        ok.figure.omega && ok.figure.trail,
        "dynamic scenes show ω and the trail by default"
    );
}

#[test]
fn degrees_in_the_radians_key_and_keys_of_other_motions_are_errors() {
    let sweep = "[body]\nhalf_extents = [1, 0.6, 0.3]\nmass = 1\n[motion]\ntype = \"euler_sweep\"\nduration = 4\n";
    let e = error(&format!("{sweep}euler_target = [60, 40, 75]\n"));
    assert!(
        e.starts_with("test.toml:7:") && e.contains("euler_deg_target"),
        "{e}"
    );
    // Radians within range, and degrees in the degrees key, are fine.
    parse(&format!("{sweep}euler_target = [1.0, 0.7, 1.3]\n")).unwrap();
    parse(&format!("{sweep}euler_deg_target = [60, 40, 75]\n")).unwrap();
    let e = error(&format!(
        "{sweep}euler_deg_target = [60, 40, 75]\n[figure]\neuler_axis = true\n"
    ));
    assert!(
        e.starts_with("test.toml:9:") && e.contains("euler_theorem"),
        "{e}"
    );
    let theorem = sweep.replace("euler_sweep", "euler_theorem");
    parse(&format!(
        "{theorem}euler_deg_target = [60, 40, 75]\n[figure]\neuler_axis = true\n"
    ))
    .unwrap();
}

#[test]
fn figure_styles_parse_and_their_mistakes_are_named() {
    use rotviz_core::scene::{Element, Theme};
    // `[figure.style]` opens the figure table on its own, without a `[figure]` header.
    let scene = parse(&format!(
        "{GOOD}\n[figure.style]\ntheme = \"dark\"\n[figure.style.body_z]\nlabel = \"e₃\"\ncolor = \"#112233\"\nwidth = 4.5\n[figure.style.omega]\nlabel = \"\"\n"
    ))
    .unwrap();
    let style = &scene.figure.style;
    assert_eq!(style.theme, Theme::Dark);
    let z = style.element(Element::BodyZ).unwrap();
    assert_eq!(
        (z.label.as_deref(), z.color, z.width),
        (Some("e₃"), Color::from_hex("#112233"), Some(4.5))
    );
    assert_eq!(
        style.element(Element::Omega).unwrap().label.as_deref(),
        Some("")
    );
    // The dark theme's own background and box, unless the scene sets them.
    assert_eq!(Some(scene.figure.background), Color::from_hex("#17191e"));
    let set = parse(&format!(
        "{GOOD}\n[figure]\nbackground = \"#000000\"\n[figure.style]\ntheme = \"print\"\n"
    ))
    .unwrap();
    assert_eq!(Some(set.figure.background), Color::from_hex("#000000"));

    let serif = parse(&format!("{GOOD}\n[figure]\nfont = \"serif\"\n")).unwrap();
    assert_eq!(serif.figure.typeface, rotviz_core::figure::Typeface::Serif);
    let e = error(&format!("{GOOD}\n[figure]\nfont = \"/etc/passwd\"\n"));
    assert!(e.contains("figure.font") && e.contains("serif"), "{e}");
    let e = error(&format!("{GOOD}\n[figure.style]\ntheme = \"neon\"\n"));
    assert!(e.contains("neon") && e.contains("light"), "{e}");
    let e = error(&format!("{GOOD}\n[figure.style.omgea]\nlabel = \"w\"\n"));
    assert!(e.contains("omega"), "{e}");
    let e = error(&format!(
        "{GOOD}\n[figure.style.omega]\ncolour = \"#ffffff\"\n"
    ));
    assert!(e.contains("colour") && e.contains("color"), "{e}");
    let e = error(&format!("{GOOD}\n[figure.style.omega]\ncolor = \"red\"\n"));
    assert!(
        e.contains("figure.style.omega.color") && e.contains("#rrggbb"),
        "{e}"
    );
    let e = error(&format!("{GOOD}\n[figure.style.space_x]\nwidth = -1.0\n"));
    assert!(e.contains("figure.style.space_x.width"), "{e}");
    let e = error(&format!("{GOOD}\n[figure.style.trail]\nlabel_size = 1e9\n"));
    assert!(e.contains("label_size"), "{e}");
}

#[test]
fn annotations_are_checked() {
    for (extra, says) in [
        (
            "[[figure.vector]]\ndirection = [0.0, 0.0, 0.0]\n",
            "figure.vector[0].direction",
        ),
        ("[[figure.vector]]\ndirection = [1.0, 0.0]\n", "3 numbers"),
        (
            "[[figure.vector]]\ndirection = [1.0, 0.0, 0.0]\nlength = 0.0\n",
            "length",
        ),
        (
            "[[figure.vector]]\ndirection = [1.0, 0.0, 0.0]\nframe = \"world\"\n",
            "world",
        ),
        (
            "[[figure.point]]\nposition = [1e9, 0.0, 0.0]\n",
            "figure.point[0].position",
        ),
        (
            "[[figure.text]]\ntext = \"a\"\nposition = [1.0, 2.0]\nsize = -3.0\n",
            "size",
        ),
        ("[figure]\ntrail_of = \"w′\"\n", "trail_of"),
    ] {
        let e = error(&format!("{GOOD}\n{extra}"));
        assert!(e.contains(says), "{extra}: {e}");
    }
    let ok = parse(&format!(
        "{GOOD}\n[figure]\ntrail_of = [0.0, 1.0, 0.0]\n[[figure.vector]]\ndirection = [1.0, 1.0, 0.0]\nframe = \"body\"\n"
    ))
    .unwrap();
    assert_eq!(ok.figure.vectors.len(), 1);
}

/// `[output] crop`: "content" with its margin, and mistakes named at their lines.
#[test]
fn crop_keys_are_read_and_mistakes_named() {
    let with = |keys: &str| {
        GOOD.replace(
            "size = [1280, 720]\n",
            &format!("size = [1280, 720]\n{keys}\n"),
        )
    };
    assert_eq!(
        parse(&with("crop = \"content\"")).unwrap().output.crop,
        Some(12.0)
    );
    assert_eq!(
        parse(&with("crop = \"content\"\ncrop_margin = 30.0"))
            .unwrap()
            .output
            .crop,
        Some(30.0)
    );
    assert_eq!(parse(&with("crop = \"none\"")).unwrap().output.crop, None);
    let e = error(&with("crop = \"contents\""));
    assert!(
        e.starts_with("test.toml:14:") && e.contains("\"content\""),
        "{e}"
    );
    let e = error(&with("crop_margin = 5.0"));
    assert!(
        e.starts_with("test.toml:14:") && e.contains("crop_margin"),
        "{e}"
    );
    let e = error(&with("crop = \"content\"\ncrop_margin = -1.0"));
    assert!(e.starts_with("test.toml:15:"), "{e}");
}

#[test]
fn math_labels_are_checked_where_they_are_written() {
    let with = |figure: &str| format!("{GOOD}[figure]\n{figure}\n");
    // Good TeX in each kind of label, and font = "tex".
    let good = with(
        "font = \"tex\"\n[figure.style.omega]\nlabel = '$\\vec\\omega$'\n\
         [[figure.vector]]\ndirection = [1.0, 0.0, 0.0]\nlabel = '$\\hat n_{1}$ axis'\n\
         [[figure.point]]\nposition = [0.0, 0.0, 1.0]\nlabel = 'costs \\$5'\n",
    );
    let scene = parse(&good).unwrap();
    assert_eq!(scene.figure.typeface, rotviz_core::figure::Typeface::Tex);
    // Bad TeX: an error at the label's line, in TeX's words.
    let e = error(&with("[figure.style.omega]\nlabel = '$\\omegaa$'"));
    assert!(
        e.starts_with("test.toml:16:") && e.contains("\\omegaa") && e.contains("style.omega"),
        "{e}"
    );
    let e = error(&with(
        "[[figure.vector]]\ndirection = [1.0, 0.0, 0.0]\nlabel = '$\\frac{1}{2$'",
    ));
    assert!(
        e.starts_with("test.toml:17:") && e.contains("unmatched"),
        "{e}"
    );
    let e = error(&with(
        "[[figure.point]]\nposition = [0.0, 0.0, 1.0]\nlabel = '$x'",
    ));
    assert!(
        e.starts_with("test.toml:17:") && e.contains("closes"),
        "{e}"
    );
    let e = error(&with("font = \"latex\""));
    assert!(e.contains("\"tex\""), "{e}");
}

/// The `[motion]` table of docs/scene-format.md names, for each key, the types that take it:
/// the same as `MotionKind::keys`, the list the reader refuses every other key by.
#[test]
fn the_documented_motion_keys_are_the_ones_each_type_takes() {
    use rotviz_core::scene::MotionKind;
    use std::collections::BTreeSet;
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/scene-format.md"))
        .unwrap();
    let table = doc
        .split("## `[motion]`")
        .nth(1)
        .and_then(|rest| rest.split("\n\n").nth(1))
        .expect("the [motion] table");
    let ticked = |cell: &str| -> Vec<String> {
        cell.split('`')
            .skip(1)
            .step_by(2)
            .map(str::to_string)
            .collect()
    };
    let mut documented = BTreeSet::new();
    for row in table.lines().skip(2) {
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        let (keys, types) = (ticked(cells[1]), cells[2]);
        let named: Vec<MotionKind> = MotionKind::ALL
            .into_iter()
            .filter(|k| ticked(types).iter().any(|t| t == k.name()))
            .collect();
        let takers: Vec<MotionKind> = if types == "all" {
            MotionKind::ALL.to_vec()
        } else if types.starts_with("all but") {
            MotionKind::ALL
                .into_iter()
                .filter(|k| !named.contains(k))
                .collect()
        } else {
            named
        };
        assert!(!takers.is_empty(), "no type named in {row:?}");
        for key in keys {
            let key = key.trim_start_matches("[[motion.").trim_end_matches("]]");
            if matches!(key, "type" | "duration") {
                continue;
            }
            for kind in &takers {
                documented.insert((kind.name(), key.to_string()));
            }
        }
    }
    let taken: BTreeSet<(&str, String)> = MotionKind::ALL
        .into_iter()
        .flat_map(|kind| {
            kind.keys()
                .iter()
                .map(move |k| (kind.name(), k.to_string()))
        })
        .collect();
    assert_eq!(documented, taken);
}

/// Every scene file shipped: the presets and the examples.
fn shipped_scene_files() -> Vec<std::path::PathBuf> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    let mut folders = vec![root.join("scenes"), root.join("examples")];
    while let Some(folder) = folders.pop() {
        for entry in std::fs::read_dir(folder).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                folders.push(path);
            } else if path.extension().is_some_and(|e| e == "toml") {
                files.push(path);
            }
        }
    }
    files.sort();
    assert!(files.len() >= 20, "{files:?}");
    files
}

/// The committed schema (the file a scene's `#:schema` line names) is the one the types give.
#[test]
fn the_committed_schema_is_the_generated_one() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/scene.schema.json");
    let committed = std::fs::read_to_string(path).unwrap();
    assert!(
        committed == rotviz_core::scene::schema(),
        "docs/scene.schema.json is stale: run `cargo run -- schema > docs/scene.schema.json`"
    );
}

/// Every key of every shipped scene is one the schema names at that place: a key the reader
/// takes that the schema lacks fails here (the values' types are checked against the schema by
/// python/tests, with the `jsonschema` package).
#[test]
fn the_schema_names_every_key_the_shipped_scenes_use() {
    let schema: serde_json::Value = serde_json::from_str(&rotviz_core::scene::schema()).unwrap();
    // Follows `$ref`s and `anyOf`s to the object schemas a value may match.
    fn objects<'a>(
        root: &'a serde_json::Value,
        s: &'a serde_json::Value,
    ) -> Vec<&'a serde_json::Value> {
        if let Some(name) = s["$ref"].as_str() {
            let name = name.trim_start_matches("#/$defs/");
            return objects(root, &root["$defs"][name]);
        }
        if let Some(choices) = s["anyOf"].as_array() {
            return choices.iter().flat_map(|c| objects(root, c)).collect();
        }
        vec![s]
    }
    fn walk(
        root: &serde_json::Value,
        s: &serde_json::Value,
        value: &toml::Value,
        at: &str,
    ) -> usize {
        let schemas = objects(root, s);
        match value {
            toml::Value::Table(table) => {
                let mut keys = 0;
                for (key, v) in table {
                    let property = schemas
                        .iter()
                        .find_map(|o| o["properties"].get(key))
                        .unwrap_or_else(|| panic!("the schema has no `{at}{key}`"));
                    keys += 1 + walk(root, property, v, &format!("{at}{key}."));
                }
                keys
            }
            toml::Value::Array(items) => items
                .iter()
                .map(|item| {
                    let each = schemas
                        .iter()
                        .find_map(|o| o.get("items"))
                        .unwrap_or(&serde_json::Value::Null);
                    if item.is_table() {
                        walk(root, each, item, at)
                    } else {
                        0
                    }
                })
                .sum(),
            _ => 0,
        }
    }
    for path in shipped_scene_files() {
        let value: toml::Value = toml::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let keys = walk(&schema, &schema, &value, "");
        assert!(keys >= 5, "{}: {keys} keys", path.display());
    }
    // A key the parser takes and the schema lacked would fail as this one does.
    let unknown: toml::Value = toml::from_str("[figure]\nzom = 2.0\n").unwrap();
    let missing = std::panic::catch_unwind(|| walk(&schema, &schema, &unknown, ""));
    assert!(missing.is_err());
}
