//! `.tex` output: an animation for LaTeX's `animate` package and Beamer steps. The files are
//! checked as written (pages, boxes, fonts, the timeline, the snippet); with TeX Live
//! installed, an ignored test compiles a Beamer deck with both and compares its poster, drawn
//! by poppler, with the still.

use std::path::Path;

use crate::common::{pdf_media_boxes as boxes, rotviz, scratch};

fn pages(pdf: &Path) -> lopdf::Document {
    lopdf::Document::load(pdf).unwrap_or_else(|e| panic!("{}: {e}", pdf.display()))
}

/// The fonts each page's drawing uses (its form XObject's resources), in page order.
fn fonts_per_page(pdf: &lopdf::Document) -> Vec<usize> {
    pdf.get_pages()
        .values()
        .map(|&id| {
            let page = pdf.get_dictionary(id).unwrap();
            let resources = page.get(b"Resources").unwrap().as_dict().unwrap();
            let xobjects = resources.get(b"XObject").unwrap().as_dict().unwrap();
            xobjects
                .iter()
                .map(|(_, r)| {
                    let form = pdf.get_object(r.as_reference().unwrap()).unwrap();
                    let dict = &form.as_stream().unwrap().dict;
                    dict.get(b"Resources")
                        .ok()
                        .and_then(|r| r.as_dict().ok())
                        .and_then(|r| r.get(b"Font").ok())
                        .and_then(|f| f.as_dict().ok())
                        .map_or(0, |f| f.len())
                })
                .sum()
        })
        .collect()
}

#[test]
fn an_animation_is_a_snippet_a_page_per_frame_and_its_fixed_layers() {
    let dir = scratch("latex-animation");
    let snippet = dir.join("sweep.tex");
    let (code, _, err) = rotviz(&[
        "render",
        "--preset",
        "euler-sweep",
        "--frames",
        "12",
        "--size",
        "640x360",
        "--controls",
        "--poster",
        "1",
        "--out",
        snippet.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&snippet).unwrap();
    // 12 frames over 4 s: frame 3 (t = 1.09 s) is the nearest to 1 s.
    let stem = dir.join("sweep").display().to_string();
    // 12 frames spanning 4 s are 2.75 a second.
    assert!(
        text.contains(&format!(
            "\\animategraphics[poster=3,controls,loop,timeline={stem}.timeline]{{2.75}}{{{stem}-frames}}{{}}{{}}"
        )),
        "{text}"
    );
    assert!(text.contains("\\usepackage{animate}"), "{text}");
    let timeline = std::fs::read_to_string(dir.join("sweep.timeline")).unwrap();
    let lines: Vec<&str> = timeline.lines().collect();
    assert_eq!(lines.len(), 12, "{timeline}");
    // The page beneath (transparency 0) and the one above (1) stay for the whole timeline;
    // frame k is page k + 2; the sweep's hold of 1 s slows the last frame to 1/(1/2.75 + 1).
    assert_eq!(lines[0], ":2.75:0x0;2;1x0");
    assert_eq!(lines[1], "::;3;");
    assert_eq!(lines[11], ":0.733:;13;");
    let pdf = pages(&dir.join("sweep-frames.pdf"));
    let boxes = boxes(&pdf);
    assert_eq!(boxes.len(), 14);
    assert!(
        boxes.iter().all(|b| *b == [0.0, 0.0, 480.0, 270.0]),
        "{boxes:?}"
    );
    // Frames carry their text as outlines; the fixed labels are text, their font embedded
    // once.
    let fonts = fonts_per_page(&pdf);
    assert!(fonts[2..].iter().all(|&n| n == 0), "{fonts:?}");
    assert_eq!(fonts[..2].iter().sum::<usize>(), 1, "{fonts:?}");
    let facts: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("sweep.tex.json")).unwrap())
            .unwrap();
    assert_eq!(facts["format"], "tex");
    assert_eq!(facts["frame_count"], 12);
    assert_eq!(
        facts["bytes"],
        std::fs::metadata(dir.join("sweep-frames.pdf"))
            .unwrap()
            .len()
    );
}

#[test]
fn beamer_steps_are_a_page_each_in_one_box_and_overlays() {
    let dir = scratch("latex-steps");
    let snippet = dir.join("steps.tex");
    let (code, _, err) = rotviz(&[
        "render",
        "--preset",
        "heavy-top",
        "--steps",
        "0,1.5,3",
        "--width",
        "8cm",
        "--out",
        snippet.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&snippet).unwrap();
    let stem = dir.join("steps-frames").display().to_string();
    for k in 1..=3 {
        assert!(
            text.contains(&format!("\\includegraphics<{k}>[page={k}]{{{stem}}}%")),
            "{text}"
        );
    }
    assert!(!dir.join("steps.timeline").exists());
    let boxes = boxes(&pages(&dir.join("steps-frames.pdf")));
    assert_eq!(boxes.len(), 3);
    // 8 cm is 226.77 pt; the scene's 16:9.
    let b = &boxes[0];
    assert!(
        (b[2] - 226.77).abs() < 0.01 && (b[3] - 127.56).abs() < 0.01,
        "{b:?}"
    );
    assert!(boxes.iter().all(|x| x == b), "{boxes:?}");
}

#[test]
fn bad_tex_requests_are_refused_by_flag_and_write_nothing() {
    let dir = scratch("latex-refusals");
    let out = dir.join("x.tex");
    let out = out.to_str().unwrap();
    let cases: &[(&[&str], &[&str])] = &[
        (&["--poster", "9"], &["--poster 9", "0 to 4 s"]),
        (&["--steps", "0,9"], &["--steps", "9 is not within"]),
        (
            &["--steps", "0,1", "--frames", "3"],
            &["--steps", "--frames"],
        ),
        (&["--steps", "0,x"], &["--steps", "list of times"]),
        (&["--still", "1"], &["--still", "animation"]),
        (&["--loop", "3"], &["--loop 3", "once"]),
        (&["--frames", "0"], &["--frames"]),
    ];
    for (flags, words) in cases {
        let mut args = vec!["render", "--preset", "euler-sweep", "--out", out];
        args.extend_from_slice(flags);
        let (code, _, err) = rotviz(&args);
        assert_eq!(code, 2, "{flags:?}: {err}");
        for w in *words {
            assert!(err.contains(w), "{flags:?}: {err}");
        }
        assert!(
            std::fs::read_dir(&dir).unwrap().next().is_none(),
            "{flags:?} wrote files"
        );
    }
    // The .tex knobs elsewhere change nothing, and say so.
    let png = dir.join("x.png");
    let (code, _, err) = rotviz(&[
        "render",
        "--preset",
        "euler-sweep",
        "--still",
        "1",
        "--poster",
        "1",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--poster is for .tex"), "{err}");
    // A name TeX would read otherwise.
    let spaced = dir.join("my sweep.tex");
    let (code, _, err) = rotviz(&[
        "render",
        "--preset",
        "euler-sweep",
        "--frames",
        "3",
        "--out",
        spaced.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("LaTeX reads file names"), "{err}");
    assert!(std::fs::read_dir(&dir).unwrap().next().is_none());
}

fn tex_installed() -> bool {
    std::process::Command::new("kpsewhich")
        .arg("animate.sty")
        .output()
        .is_ok_and(|o| o.status.success() && !o.stdout.is_empty())
}

fn pdflatex(dir: &Path, name: &str) {
    // Twice: Beamer's navigation settles on the second run.
    for _ in 0..2 {
        let out = std::process::Command::new("pdflatex")
            .args(["-interaction=nonstopmode", "-halt-on-error", name])
            .current_dir(dir)
            .output()
            .expect("pdflatex runs");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stdout)
        );
    }
}

/// The documents the docs show, compiled: a Beamer slide with the animation and one with the
/// steps; the animation holds a widget per frame, and its poster, drawn by poppler as a viewer
/// without JavaScript shows it, is the still at that time.
#[test]
#[ignore = "needs pdflatex, animate.sty and pdftoppm (apt-get install texlive-latex-extra poppler-utils): cargo test -- --ignored latex"]
fn a_beamer_deck_compiles_with_the_animation_and_the_steps_and_shows_the_poster() {
    assert!(
        tex_installed(),
        "TeX Live with animate.sty is not installed"
    );
    let dir = scratch("latex-deck");
    let render = |flags: &[&str]| {
        let mut args = vec![
            "render",
            "--preset",
            "euler-sweep",
            "--size",
            "640x360",
            "--width",
            "10cm",
        ];
        args.extend_from_slice(flags);
        let (code, _, err) = rotviz(&args);
        assert_eq!(code, 0, "{err}");
    };
    render(&[
        "--frames",
        "24",
        "--poster",
        "2.1",
        "--controls",
        "--out",
        dir.join("sweep.tex").to_str().unwrap(),
    ]);
    render(&[
        "--steps",
        "0,1.5,3",
        "--out",
        dir.join("steps.tex").to_str().unwrap(),
    ]);
    // The same animation without its control bar, for a page that is the poster alone.
    render(&[
        "--frames",
        "24",
        "--poster",
        "2.1",
        "--out",
        dir.join("bare.tex").to_str().unwrap(),
    ]);
    std::fs::write(dir.join("deck.tex"), include_str!("../docs/latex/deck.tex")).unwrap();
    pdflatex(&dir, "deck.tex");
    let deck = std::fs::read(dir.join("deck.pdf")).unwrap();
    let doc = lopdf::Document::load_mem(&deck).unwrap();
    // The animation's slide and the three steps' overlays.
    assert_eq!(doc.get_pages().len(), 4);
    // animate names frame k's widget "0.k" (pdfTeX packs them in object streams).
    let widgets = doc
        .objects
        .values()
        .filter_map(|o| o.as_dict().ok())
        .filter_map(|d| d.get(b"T").ok()?.as_str().ok())
        .filter(|t| {
            std::str::from_utf8(t)
                .ok()
                .and_then(|t| t.strip_prefix("0."))
                .is_some_and(|k| k.parse::<u32>().is_ok())
        })
        .count();
    assert_eq!(widgets, 24);
    // The poster alone on a page of its own size, drawn by poppler, against the still.
    std::fs::write(
        dir.join("poster.tex"),
        "\\documentclass[border=0pt]{standalone}\n\\usepackage{graphicx}\n\\usepackage{animate}\n\\begin{document}\n\\input{bare}\n\\end{document}\n",
    )
    .unwrap();
    pdflatex(&dir, "poster.tex");
    let out = std::process::Command::new("pdftoppm")
        .args([
            "-scale-to-x",
            "640",
            "-scale-to-y",
            "360",
            "-png",
            "-singlefile",
        ])
        .args(["poster.pdf", "poster"])
        .current_dir(&dir)
        .output()
        .expect("pdftoppm runs");
    assert!(out.status.success());
    let poster = image::open(dir.join("poster.png")).unwrap().to_rgba8();
    assert_eq!(poster.dimensions(), (640, 360));
    let still = dir.join("still.png");
    // 24 frames over 4 s: frame 12 is at 2.09 s.
    let t = format!("{}", 12.0 * 4.0 / 23.0);
    let (code, _, err) = rotviz(&[
        "render",
        "--preset",
        "euler-sweep",
        "--size",
        "640x360",
        "--still",
        &t,
        "--out",
        still.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let still = image::open(&still).unwrap().to_rgba8();
    let tolerance = rotviz_diff::Tolerance {
        flip_mean: 0.02,
        flip_pixels: Some(640 * 360 / 40),
        ..Default::default()
    };
    let c = rotviz_diff::compare(&still, &poster, &tolerance);
    eprintln!(
        "poster against the still: FLIP mean {:.4}, {} px over level",
        c.metrics.flip_mean, c.metrics.flip_pixels_over_level
    );
    assert!(c.metrics.passed, "{:?}", c.metrics.reason);
}
