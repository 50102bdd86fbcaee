//! Label layout: in every preset and the crowded views users met, no label overlaps another
//! label or a drawn line, and labels do not jump about from frame to frame.

use crate::common;

use glam::Vec2;
use rotviz_core::figure::test_support::{label_rects, memory_keys, screen_segments};
use rotviz_core::figure::{Figure, Frame, FrameSequence, Label, ScreenRect};
use rotviz_core::scene::{Scene, preset, presets};

const EDGE_ON_VIEW: &str = r#"
name = "edge-on"
[body]
half_extents = [1.0, 0.7, 0.4]
mass = 1.0
[motion]
type = "euler_sweep"
euler_deg_target = [30.0, 60.0, 45.0]
duration = 6.0
[figure]
azimuth_deg = 120.0
elevation_deg = 30.0
"#;

/// Scenes whose default or chosen views once crowded their labels.
const CROWDED: [(&str, &str); 3] = [
    (
        "heavy top in perspective",
        r#"
name = "top-perspective"
[body]
half_extents = [0.5, 0.5, 0.2]
mass = 1.0
[motion]
type = "heavy_top"
euler_deg = [0.0, 30.0, 0.0]
omega = [0.0, 0.0, 25.0]
gravity = 9.81
com_distance = 0.6
duration = 8.0
[figure]
camera = "perspective"
"#,
    ),
    ("a sweep seen edge-on", EDGE_ON_VIEW),
    (
        "intermediate axes",
        r#"
name = "intermediate"
[body]
half_extents = [1.0, 0.7, 0.4]
mass = 1.0
[motion]
type = "euler_sweep"
euler_deg_target = [60.0, 40.0, 75.0]
duration = 6.0
[figure]
intermediate_axes = true
"#,
    ),
];

fn scenes() -> Vec<(String, Scene)> {
    let mut out: Vec<(String, Scene)> = presets()
        .iter()
        .map(|p| (p.name.to_string(), preset(p.name).unwrap()))
        .collect();
    for (name, text) in CROWDED {
        out.push((name.into(), Scene::parse(text, name, "crowded").unwrap()));
    }
    out
}

fn frames(scene: &Scene, count: usize) -> Vec<(f64, Frame)> {
    let motion = scene.build_motion().unwrap();
    let figure = Figure::new(scene, &motion);
    (0..count)
        .map(|k| {
            let t = scene.duration * k as f64 / (count - 1) as f64;
            (t, figure.frame(&motion, t))
        })
        .collect()
}

/// What overlaps what in one frame, in words.
fn clashes(frame: &Frame, aspect: f32) -> Vec<String> {
    let rects = label_rects(frame, aspect);
    let segments = screen_segments(frame, aspect);
    let mut out = Vec::new();
    for (i, a) in rects.iter().enumerate() {
        let Some(a) = a else { continue };
        for (j, b) in rects.iter().enumerate().skip(i + 1) {
            if let Some(b) = b
                && a.overlap_area(b) > 0.5
            {
                out.push(format!(
                    "{:?} overlaps {:?}",
                    frame.labels[i].text, frame.labels[j].text
                ));
            }
        }
        // A line may graze a box's corner; crossing the text is what reads badly.
        let crossing: f32 = segments.iter().map(|s| a.clipped_length(s.a, s.b)).sum();
        if crossing > 3.0 {
            let which: Vec<usize> = segments
                .iter()
                .filter(|s| a.clipped_length(s.a, s.b) > 0.0)
                .map(|s| s.line)
                .collect();
            out.push(format!(
                "lines {which:?} of {} cross {:?} for {crossing:.1} px",
                frame.lines.len(),
                frame.labels[i].text
            ));
        }
    }
    out
}

#[test]
fn no_label_overlaps_a_label_or_a_line_in_the_presets_and_crowded_views() {
    let mut failures = Vec::new();
    for (name, scene) in scenes() {
        let aspect = scene.output.size[0] as f32 / scene.output.size[1] as f32;
        for (t, frame) in frames(&scene, 10) {
            for clash in clashes(&frame, aspect) {
                failures.push(format!("{name} at t = {t:.2}: {clash}"));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Whether a label's box at `rect` would be free in `frame`: inside the image, clear of the
/// other labels and of every line, holding no other anchor and nearer its own.
fn free_in(frame: &Frame, aspect: f32, index: usize, rect: ScreenRect, anchor: Vec2) -> bool {
    let size = Vec2::new(720.0 * aspect, 720.0);
    if rect.min.x < 2.0
        || rect.min.y < 2.0
        || rect.max.x > size.x - 2.0
        || rect.max.y > size.y - 2.0
    {
        return false;
    }
    let rects = label_rects(frame, aspect);
    for (j, other) in rects.iter().enumerate() {
        let Some(other) = other else { continue };
        if j == index {
            continue;
        }
        if rect.overlap_area(&other.inflate(2.0)) > 0.0 {
            return false;
        }
        let other_anchor = 0.5 * (other.min + other.max) - Vec2::from(frame.labels[j].offset);
        if (other_anchor - anchor).length() >= 1.0
            && (rect.inflate(4.0).contains(other_anchor)
                || rect.distance(other_anchor) + 6.0 < rect.distance(anchor))
        {
            return false;
        }
    }
    // Far from its anchor, the label needs a leader line that crosses no other label.
    let centre = 0.5 * (rect.min + rect.max);
    if rect.distance(anchor) > 20.0 {
        let leader_crosses = rects.iter().enumerate().any(|(j, other)| {
            j != index && other.is_some_and(|o| o.inflate(2.0).clipped_length(anchor, centre) > 0.0)
        });
        if leader_crosses {
            return false;
        }
    }
    screen_segments(frame, aspect)
        .iter()
        .all(|s| rect.inflate(s.half_width + 3.0).clipped_length(s.a, s.b) == 0.0)
}

#[test]
fn labels_stay_put_between_consecutive_frames_unless_they_must_move() {
    // At the scenes' own 30 fps. A label moves with its anchor and the direction of its arrow
    // (the preferred spot, which a fast spin turns by tens of degrees a frame); what the
    // layout adds is its displacement from there, along and across that direction. A change
    // of that by more than 8 px is a jump; it is forced when the spot the label had would be
    // taken in the next frame (by a line, a label, the border or another anchor), or when the
    // label goes home to its preferred spot. No jump may be unforced.
    let local = |l: &Label| {
        let asked = Vec2::from(l.preferred_offset);
        let base = asked.try_normalize().unwrap_or(Vec2::new(0.0, -1.0));
        let d = Vec2::from(l.offset) - asked;
        (base, Vec2::new(d.dot(base), d.dot(base.perp())))
    };
    let (mut forced, mut unforced, mut steps) = (0usize, Vec::new(), 0usize);
    for (name, scene) in scenes() {
        let aspect = scene.output.size[0] as f32 / scene.output.size[1] as f32;
        let motion = scene.build_motion().unwrap();
        let figure = Figure::new(&scene, &motion);
        let times = scene.frame_times();
        let mut sequence = FrameSequence::new(&figure, &motion, times);
        let mut before = sequence.frame(0);
        for k in 1..times.count {
            let now = sequence.frame(k);
            let rects = label_rects(&now, aspect);
            // Labels of the same text (an axis in each of several views) told apart in order.
            let (keys_now, keys_before) = (memory_keys(&now), memory_keys(&before));
            for (i, lb) in now.labels.iter().enumerate() {
                let Some(la) = keys_before
                    .iter()
                    .position(|k| *k == keys_now[i])
                    .map(|j| &before.labels[j])
                else {
                    continue;
                };
                let Some(rect) = rects[i] else { continue };
                steps += 1;
                let ((_, was), (base, is)) = (local(la), local(lb));
                if (is - was).length() <= 8.0 {
                    continue;
                }
                let home =
                    (Vec2::from(lb.offset) - Vec2::from(lb.preferred_offset)).length() < 0.01;
                // Each block of frames starts from a short warm-up, not the whole run before.
                let restart = k % FrameSequence::BLOCK == 0;
                let anchor = 0.5 * (rect.min + rect.max) - Vec2::from(lb.offset);
                let kept = Vec2::from(lb.preferred_offset) + base * was.x + base.perp() * was.y;
                let half = 0.5 * (rect.max - rect.min);
                let kept_rect = ScreenRect::around(anchor + kept, half);
                // A spot that came within 2 px of its own anchor is no longer past it.
                let too_close = kept_rect.inflate(2.0).contains(anchor);
                if home || restart || too_close || !free_in(&now, aspect, i, kept_rect, anchor) {
                    forced += 1;
                } else {
                    unforced.push(format!(
                        "{name} frame {k} {:?}: was {was:?} is {is:?} kept {kept:?} anchor {anchor:?} offset {:?} preferred {:?} kept distance {}",
                        lb.text, lb.offset, lb.preferred_offset, kept_rect.distance(anchor)
                    ));
                }
            }
            before = now;
        }
    }
    eprintln!(
        "{forced} forced jumps in {steps} label steps ({:.2} %)",
        100.0 * forced as f64 / steps as f64
    );
    assert!(
        unforced.is_empty(),
        "unforced jumps:\n{}",
        unforced.join("\n")
    );
    // The crowded, fast scenes force some; a layout without memory forces many more.
    assert!(
        (forced as f64) < 0.08 * steps as f64,
        "{forced} forced jumps in {steps}"
    );
}

#[test]
fn a_degenerate_view_is_named_and_a_readable_one_suggested() {
    let scene = Scene::parse(EDGE_ON_VIEW, "edge-on", "edge-on").unwrap();
    let motion = scene.build_motion().unwrap();
    let figure = Figure::new(&scene, &motion);
    // The end of the sweep, where the issue saw it: z′ over z, the θ arc edge-on.
    let still = figure.view_report(&motion, (5.9, 5.9));
    let text = still.problems.join("; ");
    assert!(text.contains("θ arc is seen edge-on"), "{text}");
    assert!(
        text.contains("z, z′ and θ are drawn along one line"),
        "{text}"
    );
    let (az, el) = still.suggestion.expect("a better view");
    let better = Scene::parse(
        &EDGE_ON_VIEW
            .replace("azimuth_deg = 120.0", &format!("azimuth_deg = {az}"))
            .replace("elevation_deg = 30.0", &format!("elevation_deg = {el}")),
        "better",
        "better",
    )
    .unwrap();
    let better_figure = Figure::new(&better, &motion);
    assert!(
        better_figure
            .view_report(&motion, (5.9, 5.9))
            .problems
            .is_empty(),
        "the suggestion ({az}, {el}) is readable"
    );
    // Over the whole motion, too.
    assert!(!figure.view_report(&motion, (0.0, 6.0)).problems.is_empty());
}

#[test]
fn the_presets_views_raise_no_warning_and_auto_view_fixes_a_bad_one() {
    for p in presets() {
        let scene = preset(p.name).unwrap();
        let motion = scene.build_motion().unwrap();
        let figure = Figure::new(&scene, &motion);
        let report = figure.view_report(&motion, (0.0, scene.duration));
        assert!(
            report.problems.is_empty(),
            "{}: {:?}",
            p.name,
            report.problems
        );
        // Stilled where a lecturer stills a motion: at its quarters.
        for q in [0.25, 0.5, 0.75] {
            let t = q * scene.duration;
            let still = figure.view_report(&motion, (t, t));
            assert!(
                still.problems.is_empty(),
                "{} at t = {t}: {:?}",
                p.name,
                still.problems
            );
        }
    }
    let auto = EDGE_ON_VIEW.replace("[figure]", "[figure]\nview = \"auto\"");
    let scene = Scene::parse(&auto, "auto", "auto").unwrap();
    let motion = scene.build_motion().unwrap();
    let figure = Figure::new(&scene, &motion);
    assert_ne!(
        figure.view_angles(),
        (120.0, 30.0),
        "auto chose its own view"
    );
    let report = figure.view_report(&motion, (0.0, scene.duration));
    assert!(report.problems.is_empty(), "{:?}", report.problems);
    // For a still, the automatic view is the most readable at that instant: none of the
    // pairs the fixed view draws along one line (body axis on space axis included).
    let fixed = Scene::parse(EDGE_ON_VIEW, "fixed", "fixed").unwrap();
    for t in [1.5, 3.0, 4.5, 5.9] {
        let mut still = fixed.clone();
        still.use_auto_view_at(Some(t)).unwrap();
        let figure = Figure::new(&still, &motion);
        let report = figure.view_report(&motion, (t, t));
        assert!(
            report.problems.is_empty(),
            "auto view {:?} at t = {t}: {:?}",
            figure.view_angles(),
            report.problems
        );
    }
    // An eye placed by hand cannot be moved.
    let placed = auto.replace("[figure]", "[figure]\neye = [5.0, 1.0, 2.0]");
    let e = Scene::parse(&placed, "placed", "placed")
        .unwrap_err()
        .to_string();
    assert!(e.contains("figure.eye"), "{e}");
}

#[test]
fn the_command_line_warns_once_and_auto_view_silences_it() {
    let dir = common::scratch("view-warning");
    let scene = dir.join("edge-on.toml");
    std::fs::write(&scene, EDGE_ON_VIEW).unwrap();
    let out = dir.join("still.png");
    let run = |extra: &[&str]| {
        let mut args = vec![
            "render",
            scene.to_str().unwrap(),
            "--still",
            "5.9",
            "--size",
            "320x180",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        common::rotviz(&args)
    };
    let (code, _, err) = run(&[]);
    assert_eq!(code, 0, "{err}");
    let warnings: Vec<&str> = err
        .lines()
        .filter(|l| l.contains("rotviz: warning:"))
        .collect();
    assert_eq!(warnings.len(), 1, "{err}");
    assert!(warnings[0].contains("θ arc is seen edge-on") && warnings[0].contains("--auto-view"));
    let (code, _, err) = run(&["--auto-view"]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("rotviz: warning:"), "{err}");
    let (code, _, err) = run(&["--quiet"]);
    assert_eq!((code, err.as_str()), (0, ""));
    std::fs::write(
        &scene,
        EDGE_ON_VIEW.replace("[figure]", "[figure]\neye = [4.0, 2.0, 2.0]"),
    )
    .unwrap();
    let (code, _, err) = run(&["--auto-view"]);
    assert_eq!(code, 2);
    assert!(err.contains("figure.eye"), "{err}");
}

/// An eye placed by `figure.eye` is the view the warning names, not the azimuth and elevation
/// it overrides (issue 40, message 8).
#[test]
fn a_warning_about_a_placed_eye_names_the_eye() {
    let dir = common::scratch("eye-warning");
    let scene = dir.join("from-above.toml");
    std::fs::write(
        &scene,
        EDGE_ON_VIEW.replace("[figure]", "[figure]\neye = [0, 0, 10]"),
    )
    .unwrap();
    let out = dir.join("still.png");
    let (code, _, err) = common::rotviz(&[
        "render",
        scene.to_str().unwrap(),
        "--still",
        "5.9",
        "--size",
        "320x180",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning: from the eye at [0, 0, 10] (azimuth 0°, elevation 90°)"),
        "{err}"
    );
    assert!(!err.contains("azimuth 120°"), "{err}");
}

/// The issue's measure of the layout from any side: every preset at ¾ of its motion from a
/// grid of 12 azimuths (off the axes: 15°, 45°, … 345°) × 3 elevations (10°, 30°, 50°): no
/// label overlaps another, and at most 3 of all the labels are crossed by a line.
#[test]
fn from_a_grid_of_views_no_label_overlaps_and_few_are_crossed() {
    let (mut labels, mut overlaps, mut crossed) = (0, Vec::new(), Vec::new());
    for p in presets() {
        let base = preset(p.name).unwrap();
        let motion = base.build_motion().unwrap();
        let t = 0.75 * base.duration;
        for az in (0..12).map(|k| 15.0 + 30.0 * k as f64) {
            for el in [10.0, 30.0, 50.0] {
                let mut scene = base.clone();
                scene.figure.azimuth_deg = az;
                scene.figure.elevation_deg = el;
                let frame = Figure::new(&scene, &motion).frame(&motion, t);
                labels += frame.labels.len();
                let aspect = scene.output.size[0] as f32 / scene.output.size[1] as f32;
                for clash in clashes(&frame, aspect) {
                    let at = format!("{} from {az}°/{el}°: {clash}", p.name);
                    if clash.contains(" overlaps ") {
                        overlaps.push(at);
                    } else {
                        crossed.push(at);
                    }
                }
            }
        }
    }
    eprintln!(
        "{labels} labels from {} views: {} overlaps, {} crossed",
        presets().len() * 36,
        overlaps.len(),
        crossed.len()
    );
    assert!(overlaps.is_empty(), "{}", overlaps.join("\n"));
    assert!(crossed.len() <= 3, "{}", crossed.join("\n"));
}
