//! Time series: `[figure.panels]` beside the view and `rotviz plot` on its own, in PNG, SVG and
//! PDF, read back by their decoders.

use crate::common::{rotviz, scratch};
use rotviz_core::figure::Figure;
use rotviz_core::scene::Scene;

const EX14: &str = "[body]\nhalf_extents = [1.0, 1.0, 0.5]\nmass = 3.0\n[motion]\n\
type = \"torque_free\"\neuler = [0.0, 0.3, 0.0]\nomega = [0.6, -0.2, 2.0]\nduration = 10.0\n";

#[test]
fn plot_writes_png_svg_and_pdf_of_the_series_asked_for() {
    let dir = scratch("plots");
    let png = dir.join("racket.png");
    let (code, _, err) = rotviz(&[
        "plot",
        "--preset",
        "tennis-racket",
        "--series",
        "omega,energy,euler_parameters",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let image = image::open(&png).unwrap().to_rgba8();
    // 1280 wide and 250 a series by default.
    assert_eq!(image.dimensions(), (1280, 750));
    let inked = image.pixels().filter(|p| p.0[0] < 128).count();
    assert!(
        inked > 2000,
        "the plot draws something: {inked} dark pixels"
    );

    let svg = dir.join("top.svg");
    let (code, _, err) = rotviz(&[
        "plot",
        "--preset",
        "heavy-top",
        "--series",
        "euler,energy",
        "--size",
        "1000x600",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("well-formed SVG");
    let words: String = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .collect::<Vec<_>>()
        .join(" ");
    assert!(words.contains("Euler angles (degrees)"), "{words}");
    // The heavy top's energy is kinetic plus potential: E, and |L| beside it.
    assert!(
        words.contains("E/E₀") && words.contains("|L|/|L|₀"),
        "{words}"
    );
    assert!(
        !words.contains("ω in body axes"),
        "only the series asked for"
    );
    assert_eq!(
        doc.root_element().attribute("width"),
        Some("1000"),
        "--size"
    );
    assert!(
        doc.descendants()
            .any(|n| n.attribute("class") == Some("overlay"))
    );

    let pdf = dir.join("ex14.pdf");
    let (code, _, err) = rotviz(&[
        "plot",
        "--preset",
        "ex14-symmetric-box",
        "--out",
        pdf.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.is_empty(), "--quiet: {err}");
    let doc = lopdf::Document::load(&pdf).unwrap();
    assert_eq!(doc.get_pages().len(), 1);
}

#[test]
fn plot_refuses_what_it_cannot_draw() {
    let dir = scratch("plots-refused");
    let out = |name: &str| dir.join(name).to_str().unwrap().to_string();
    for (args, needle) in [
        (
            vec!["--preset", "heavy-top", "--out", &out("a.gif")],
            "png, svg or pdf",
        ),
        (
            vec![
                "--preset",
                "heavy-top",
                "--series",
                "omega,spin",
                "--out",
                &out("a.png"),
            ],
            "no series \"spin\"",
        ),
        (
            vec![
                "--preset",
                "heavy-top",
                "--series",
                "omega,omega",
                "--out",
                &out("a.png"),
            ],
            "twice",
        ),
        (vec!["--preset", "heavy-top", "--out", "-"], "--format"),
        (
            vec!["--preset", "nope", "--out", &out("a.svg")],
            "no such preset",
        ),
    ] {
        let mut all = vec!["plot"];
        all.extend(args.iter().copied());
        let (code, _, err) = rotviz(&all);
        assert_eq!(code, 2, "{all:?}: {err}");
        assert!(err.contains(needle), "{all:?}: {err}");
    }
    assert!(
        std::fs::read_dir(&dir).map_or(true, |d| d.count() == 0),
        "nothing written"
    );
}

#[test]
fn panels_leave_the_view_its_own_part_of_the_image() {
    for (position, size) in [("right", 0.4), ("below", 0.36)] {
        let src = format!("{EX14}[figure.panels]\nposition = \"{position}\"\nsize = {size}\n");
        let scene = Scene::parse(&src, "t", "t").unwrap();
        let motion = scene.build_motion().unwrap();
        let figure = Figure::new(&scene, &motion);
        let aspect = 1280.0 / 720.0;
        for t in [0.0, 4.0, 9.0] {
            let frame = figure.frame(&motion, t);
            assert!(!frame.overlay.is_empty() && !frame.captions.is_empty());
            let view_proj = frame.view_projection(aspect);
            let [left, top, right, bottom] = frame.camera.window;
            // Every point of the 3D figure lands in the view's window (in NDC).
            for p in frame.lines.iter().flat_map(|l| &l.points) {
                let c = view_proj * p.extend(1.0);
                let (x, y) = (0.5 + 0.5 * c.x / c.w, 0.5 - 0.5 * c.y / c.w);
                assert!(
                    (left - 0.01..=right + 0.01).contains(&x)
                        && (top - 0.01..=bottom + 0.01).contains(&y),
                    "{position}: ({x}, {y}) outside {:?}",
                    frame.camera.window
                );
            }
            // And every label's box too: the layout keeps labels off the panels.
            for rect in rotviz_core::figure::test_support::label_rects(&frame, aspect)
                .into_iter()
                .flatten()
            {
                let (w, h) = (720.0 * aspect, 720.0);
                assert!(rect.min.x >= left * w && rect.max.x <= right * w + 0.5);
                assert!(rect.min.y >= top * h && rect.max.y <= bottom * h + 0.5);
            }
            // The panels' lines stay in their part.
            for p in frame.overlay.iter().flat_map(|l| &l.points) {
                let inside = match position {
                    "right" => p.x >= (1.0 - size as f32) * 1280.0 && p.x <= 1280.0,
                    _ => p.y >= (1.0 - size as f32) * 720.0 && p.y <= 720.0,
                };
                assert!(inside, "{position}: overlay point {p}");
            }
        }
    }
}

#[test]
fn panel_mistakes_are_named() {
    for (panels, needle) in [
        ("series = []", "at least one series"),
        ("series = [\"omega\", \"torque\"]", "no series \"torque\""),
        ("size = 0.9", "figure.panels.size"),
        ("position = \"left\"", "left"),
    ] {
        let src = format!("{EX14}[figure.panels]\n{panels}\n");
        let e = Scene::parse(&src, "t.toml", "t").unwrap_err().to_string();
        assert!(e.contains(needle), "{panels}: {e}");
    }
}
