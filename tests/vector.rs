//! The vector backend (SVG, PDF) against the raster renderer: two independent drawings of the
//! same Frame. Each golden case's SVG is rasterised with resvg and compared with the wgpu golden
//! image by `rotviz diff`'s code, and the geometry alone with a live wgpu drawing at a larger
//! size, where a wrong clip must fail.
//!
//! On a failure the rasterised SVG and the three-panel diff go to `target/vector-diffs/`.

use crate::common;

use std::path::Path;

use crate::common::golden_cases::{SIZE, cases, frame_of};
use crate::common::{rotviz, scratch};
use image::RgbaImage;
use rotviz_core::figure::{Frame, Hidden};
use rotviz_diff::{Comparison, Tolerance, compare, diff_image};
use rotviz_vector::{frame_svg, parse_svg, svg_text_to_paths, svg_to_pdf};

/// How close the SVG must be to the golden image. The geometry is the same to a hundredth of a
/// pixel;
/// what differs is how each rasteriser covers an edge (wgpu's per-fragment distance versus
/// tiny-skia's analytic coverage), that wgpu blends lines in linear light and SVG in sRGB,
/// glyph rendering (swash hinting versus resvg's outlines) and the raster renderer's rounding
/// of text to whole pixels. Those leave a mean FLIP error of 0.004–0.012 at 320×180 and up to
/// ~2 % of pixels above FLIP 0.2, at glyph and thin-line edges. The limit sits above that; the
/// sharper test of the clip is the geometry comparison below, at a size where lines are wide.
/// wgpu blends anti-aliased edges in linear light, SVG renderers in sRGB: on a light
/// background the difference is slight; light lines on the dark theme's slate come out a
/// little bolder in wgpu, and the black lines of the print theme differ more at their edges.
/// Those cases get their own, measured, allowance where they need it (the dark theme in the
/// whole-figure comparison, the print theme in the geometry one); a wrong clip must still fail.
fn cross_tolerance(case: &str) -> Tolerance {
    // Measured: dark, light-on-dark anti-aliasing differs between linear-light and sRGB
    // blending; curved surfaces, wgpu shades them smoothly and SVG fills each once in one tone
    // (2 606–3 862 px over 0.2 at 320×180).
    // rotating-frame: a half-transparent trail over a translucent plate, and a line of text
    // (2 123 px); finite-rotations-do-not-commute: two figures and three lines of text
    // (2 279 px); book-toss: three figures and three captions (1 517 px); the bodies of
    // cylinders, shaded smoothly in wgpu and in one tone in SVG: kovalevskaya-top (2 068 px),
    // dzhanibekov and gyroscope (under 1 440); gyroscope-in-gimbals, a disc in three rings of
    // two edges each (FLIP mean 0.0237).
    let curved = matches!(
        case,
        "poinsot"
            | "body-space-cones"
            | "body-space-cones-oblate"
            | "rotating-frame"
            | "finite-rotations-do-not-commute"
            | "book-toss"
            | "kovalevskaya-top"
            | "dzhanibekov"
            | "gyroscope"
            | "gyroscope-in-gimbals"
    );
    // Panels: many thin lines and small text, where linear-light and sRGB anti-aliasing differ
    // most (FLIP mean 0.043 and 0.053, 3 729 and 5 397 px over 0.2, at 320×180 where the text
    // is at its 8-pixel least); their geometry, text removed, passes the tight test below
    // unchanged. satellite-spin-up: 4 023 px; the gimbal presets' rates panels, gimbal-lock
    // 4 492 px (two panels) and aircraft-gimbal 3 527 px.
    let panels = matches!(
        case,
        "spinor-turn" | "panels-below" | "satellite-spin-up" | "gimbal-lock" | "aircraft-gimbal"
    );
    let k: f64 = if panels {
        8.0
    } else if case == "theme-dark" || curved {
        3.0
    } else {
        1.0
    };
    Tolerance {
        flip_mean: 0.02 * k.sqrt(),
        flip_pixels: Some((SIZE[0] as f64 * SIZE[1] as f64 * 0.025 * k) as u64),
        ..Tolerance::default()
    }
}

fn rasterise(svg: &str) -> RgbaImage {
    let tree = parse_svg(svg).expect("rotviz's SVG parses");
    let size = tree.size().to_int_size();
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height()).unwrap();
    resvg::render(&tree, Default::default(), &mut pixmap.as_mut());
    let mut image = RgbaImage::new(size.width(), size.height());
    for (out, p) in image.pixels_mut().zip(pixmap.pixels()) {
        let c = p.demultiply();
        *out = image::Rgba([c.red(), c.green(), c.blue(), c.alpha()]);
    }
    image
}

fn golden(name: &str) -> RgbaImage {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/golden/{name}.png"));
    image::open(&path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgba8()
}

fn keep_failure(name: &str, expected: &RgbaImage, actual: &RgbaImage, c: &Comparison) -> String {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/vector-diffs");
    std::fs::create_dir_all(&dir).unwrap();
    actual.save(dir.join(format!("{name}-svg.png"))).unwrap();
    diff_image(expected, actual, c)
        .save(dir.join(format!("{name}-diff.png")))
        .unwrap();
    dir.join(format!("{name}-diff.png")).display().to_string()
}

#[test]
fn every_golden_case_drawn_as_svg_matches_the_wgpu_image() {
    let mut failures = Vec::new();
    let mut worst = (0.0f64, "");
    for case in cases() {
        let (frame, _, _) = frame_of(&case);
        let actual = rasterise(&frame_svg(&frame, SIZE[0], SIZE[1]));
        let expected = golden(case.name);
        let c = compare(&expected, &actual, &cross_tolerance(case.name));
        if c.metrics.flip_mean > worst.0 {
            worst = (c.metrics.flip_mean, case.name);
        }
        if std::env::var_os("ROTVIZ_VECTOR_DUMP").is_some() {
            let at = keep_failure(case.name, &expected, &actual, &c);
            eprintln!(
                "{}: FLIP mean {:.4}, {} px over level ({at})",
                case.name, c.metrics.flip_mean, c.metrics.flip_pixels_over_level
            );
        }
        if !c.metrics.passed {
            let at = keep_failure(case.name, &expected, &actual, &c);
            failures.push(format!(
                "{}: {} (see {at})",
                case.name,
                c.metrics.reason.as_deref().unwrap_or("differs")
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    eprintln!("worst FLIP mean {:.4} ({})", worst.0, worst.1);
}

/// Hidden parts drawn as if visible: what a wrong clip would draw.
fn with_hidden_drawn_solid(mut frame: Frame) -> Frame {
    for line in &mut frame.lines {
        line.hidden = Hidden::Shown;
    }
    frame
}

/// The frame without text: the geometry alone.
fn without_text(mut frame: Frame) -> Frame {
    frame.labels.clear();
    frame.captions.clear();
    frame
}

/// The size of the geometry comparison: large enough that lines are several pixels wide, so
/// that the rasterisers' edge and gamma differences are a thin fringe and a dash drawn solid
/// is plain to see.
const GEOMETRY_SIZE: [u32; 2] = [960, 540];

/// For the geometry alone, pixels visibly different (FLIP above 0.4) must be rare. Measured
/// over the golden cases on lavapipe and llvmpipe: 0–110 such pixels of 518 400 for the right
/// clip (ex14's translucent trail, whose segments overlap in the raster drawing), 310–2500 for
/// hidden parts drawn solid. The limit, 0.04 % (207 pixels), sits between the two.
/// Translucent curved surfaces (ellipsoid, cones) made fully transparent: they still hide what
/// is behind them, in both backends, but their fills (shaded smoothly in wgpu, filled once in
/// SVG) do not hide differences in the lines, which are what this test is about. Opaque curved
/// parts of a body (cylinders) are made black instead, which no shading changes: their outlines
/// lie on them, where a fully transparent surface and the depth test disagree about what is in
/// front. Casings are left out of a figure with curved parts: wgpu depth-tests a casing
/// across its whole width, the SVG clips it along its line, and where a line leaves a curved
/// silhouette the two differ by a casing's width (the whole-figure comparison keeps them).
fn clear_curved_surfaces(mut frame: Frame) -> Frame {
    if frame.meshes.iter().any(|m| !m.vertex_normals.is_empty()) {
        frame.casings.clear();
    }
    for mesh in &mut frame.meshes {
        if mesh.vertex_normals.is_empty() {
            continue;
        }
        if mesh.color.0[3] < 1.0 {
            mesh.color = mesh.color.with_alpha(0.0);
        } else {
            mesh.color = rotviz_core::figure::Color([0.0, 0.0, 0.0, 1.0]);
        }
    }
    frame
}

fn geometry_tolerance(case: &str) -> Tolerance {
    let k: f64 = if case == "theme-print" { 2.5 } else { 1.0 };
    Tolerance {
        flip_mean: 0.02,
        flip_level: 0.4,
        flip_pixels: Some((GEOMETRY_SIZE[0] as f64 * GEOMETRY_SIZE[1] as f64 * 4e-4 * k) as u64),
        ..Tolerance::default()
    }
}

/// The geometry of every golden case drawn live by wgpu and by the vector backend at
/// 960×540 agrees at the tight tolerance, and the same SVG with a wrong clip (hidden parts
/// drawn solid) fails it wherever the figure has hidden parts.
#[test]
fn the_clip_matches_the_depth_test_and_a_wrong_clip_fails() {
    let backend = rotviz_raster::Backend::from_env().unwrap();
    let mut renderer = rotviz_raster::Renderer::new(backend, None).unwrap_or_else(|e| {
        panic!("this test draws the wgpu side live and needs an adapter: {e}. It never skips.")
    });
    let [w, h] = GEOMETRY_SIZE;
    let mut failures = Vec::new();
    let mut wrong_checked = 0;
    for case in cases() {
        let name = case.name;
        let (frame, _, _) = frame_of(&case);
        // Opaque curved parts are blackened below, and a hidden line drawn solid over black
        // differs from its dashes by too few pixels to tell: the wrong clip is tried on the
        // other cases (the flat parts and the non-convex mesh among them).
        let blackened = frame
            .meshes
            .iter()
            .any(|m| !m.vertex_normals.is_empty() && m.color.0[3] >= 1.0);
        let frame = clear_curved_surfaces(without_text(frame));
        let raster = renderer.render(&frame, w, h).unwrap();
        let raster = RgbaImage::from_raw(raster.width, raster.height, raster.pixels).unwrap();
        let right_svg = frame_svg(&frame, w, h);
        let right = rasterise(&right_svg);
        let c = compare(&raster, &right, &geometry_tolerance(name));
        if !c.metrics.passed {
            let at = keep_failure(&format!("{name}-geometry"), &raster, &right, &c);
            failures.push(format!(
                "{name}: {} (see {at})",
                c.metrics.reason.as_deref().unwrap_or("differs")
            ));
        }
        if blackened || !right_svg.contains(r#"class="lines hidden""#) {
            // Nothing of this figure is hidden (no box, or nothing behind it).
            continue;
        }
        let wrong_svg = frame_svg(&with_hidden_drawn_solid(frame), w, h);
        wrong_checked += 1;
        let c = compare(&raster, &rasterise(&wrong_svg), &geometry_tolerance(name));
        if c.metrics.passed {
            failures.push(format!(
                "{name}: hidden parts drawn solid passed ({} pixels over FLIP 0.4)",
                c.metrics.flip_pixels_over_level
            ));
        }
    }
    assert!(
        wrong_checked >= 15,
        "only {wrong_checked} cases have hidden parts"
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_svg_is_xml_with_real_text() {
    let case = cases()
        .into_iter()
        .find(|c| c.name == "euler-sweep-final")
        .unwrap();
    let (frame, _, _) = frame_of(&case);
    let svg = frame_svg(&frame, 1280, 720);
    let doc = roxmltree::Document::parse(&svg).expect("well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    assert_eq!(root.attribute("width"), Some("1280"));
    assert_eq!(root.attribute("viewBox"), Some("0 0 1280 720"));
    let texts: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").to_string())
        .collect();
    for wanted in ["φ", "θ", "ψ", "x′", "z′", "N"] {
        assert!(
            texts.iter().any(|t| t.contains(wanted)),
            "no {wanted:?} among {texts:?}"
        );
    }
    // Hidden edges are dashed paths; the faces are filled polygons.
    let paths = || doc.descendants().filter(|n| n.has_tag_name("path"));
    assert!(paths().any(|p| p.attribute("stroke-dasharray").is_some()));
    assert!(
        paths()
            .filter(|p| p.attribute("d").is_some_and(|d| d.ends_with('Z')))
            .count()
            >= 3
    );
}

#[test]
fn the_same_scene_gives_the_same_bytes() {
    let case = cases().into_iter().find(|c| c.name == "heavy-top").unwrap();
    let (a, _, _) = frame_of(&case);
    let (b, _, _) = frame_of(&case);
    let (svg_a, svg_b) = (frame_svg(&a, 1280, 720), frame_svg(&b, 1280, 720));
    assert_eq!(svg_a, svg_b);
    // svg2pdf orders resources by hash; rotviz sorts them (each conversion hashes afresh).
    for _ in 0..5 {
        let (pdf_a, pdf_b) = (
            svg_to_pdf(&svg_a, false).unwrap(),
            svg_to_pdf(&svg_b, false).unwrap(),
        );
        assert!(pdf_a == pdf_b, "the PDFs differ");
    }
}

#[test]
fn the_pdf_opens_at_the_figures_size_and_embeds_its_font() {
    let case = cases()
        .into_iter()
        .find(|c| c.name == "euler-sweep-final")
        .unwrap();
    let (frame, _, _) = frame_of(&case);
    let svg = frame_svg(&frame, 1280, 720);
    let pdf = lopdf::Document::load_mem(&svg_to_pdf(&svg, false).unwrap()).expect("PDF opens");
    let media = common::pdf_media_box(&pdf);
    // 1280×720 px at 96 dpi: 960×540 pt, 16:9.
    assert_eq!(media, vec![0.0, 0.0, 960.0, 540.0]);
    let fonts = embedded_fonts(&pdf);
    assert!(
        fonts.iter().any(|f| f.contains("DejaVuSans")),
        "embedded fonts: {fonts:?}"
    );
    // Outlines instead: no font at all.
    let outlined = lopdf::Document::load_mem(&svg_to_pdf(&svg, true).unwrap()).unwrap();
    assert!(embedded_fonts(&outlined).is_empty());
}

#[test]
fn a_serif_figure_is_serif_in_the_svg_and_the_pdf() {
    let case = cases()
        .into_iter()
        .find(|c| c.name == "serif-labels")
        .unwrap();
    let (frame, _, _) = frame_of(&case);
    let svg = frame_svg(&frame, 1280, 720);
    assert!(
        svg.contains("font-family=\"'DejaVu Serif', serif\""),
        "{}",
        &svg[..400]
    );
    let pdf = lopdf::Document::load_mem(&svg_to_pdf(&svg, false).unwrap()).unwrap();
    let fonts = embedded_fonts(&pdf);
    assert!(
        fonts.iter().all(|f| f.contains("DejaVuSerif")) && !fonts.is_empty(),
        "embedded fonts: {fonts:?}"
    );
}

/// The names of the fonts whose programs the PDF carries (font descriptors with a FontFile).
fn embedded_fonts(pdf: &lopdf::Document) -> Vec<String> {
    pdf.objects
        .values()
        .filter_map(|o| o.as_dict().ok())
        .filter(|d| {
            d.get(b"Type").and_then(|t| t.as_name()).ok() == Some(b"FontDescriptor".as_slice())
                && (d.has(b"FontFile2") || d.has(b"FontFile3") || d.has(b"FontFile"))
        })
        .filter_map(|d| d.get(b"FontName").and_then(|n| n.as_name()).ok())
        .map(|n| String::from_utf8_lossy(n).into_owned())
        .collect()
}

#[test]
fn text_as_paths_draws_the_same_figure_without_text() {
    let case = cases()
        .into_iter()
        .find(|c| c.name == "greek-labels-large")
        .unwrap();
    let (frame, _, _) = frame_of(&case);
    let svg = frame_svg(&frame, SIZE[0], SIZE[1]);
    let outlined = svg_text_to_paths(&svg).unwrap();
    let doc = roxmltree::Document::parse(&outlined).unwrap();
    assert!(!doc.descendants().any(|n| n.has_tag_name("text")));
    let c = compare(
        &rasterise(&svg),
        &rasterise(&outlined),
        &Tolerance::default(),
    );
    assert!(c.metrics.passed, "{:?}", c.metrics);
}

#[test]
fn cli_writes_svg_and_pdf_stills_and_sheets() {
    let dir = scratch("vector-cli");
    let svg = dir.join("fig.svg");
    let pdf = dir.join("fig.pdf");
    let sheet = dir.join("sheet.svg");
    for (out, extra) in [
        (&svg, vec!["--still", "2"]),
        (&pdf, vec!["--still", "2"]),
        (&sheet, vec!["--sheet", "3x2", "--size", "320x180"]),
    ] {
        let mut args = vec![
            "render",
            "--preset",
            "euler-sweep",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend(extra);
        let (code, _, err) = rotviz(&args);
        assert_eq!(code, 0, "{err}");
        // No graphics adapter is opened for vector output.
        assert!(!err.contains("adapter"), "{err}");
    }
    let text = std::fs::read_to_string(&svg).unwrap();
    roxmltree::Document::parse(&text).unwrap();
    let first_pdf = std::fs::read(&pdf).unwrap();
    assert!(first_pdf.starts_with(b"%PDF-"));
    // Another process makes the same bytes.
    let (code, _, err) = rotviz(&[
        "render",
        "--preset",
        "euler-sweep",
        "--still",
        "2",
        "--out",
        pdf.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        std::fs::read(&pdf).unwrap() == first_pdf,
        "a second run wrote a different PDF"
    );
    let sheet_text = std::fs::read_to_string(&sheet).unwrap();
    let doc = roxmltree::Document::parse(&sheet_text).unwrap();
    assert_eq!(doc.root_element().attribute("width"), Some("968"));
    let tiles = doc
        .descendants()
        .filter(|n| n.attribute("clip-path") == Some("url(#tile)"))
        .count();
    assert_eq!(tiles, 6);
    // Each tile carries its caption (time and angles).
    assert_eq!(sheet_text.matches("t = ").count(), 6, "{sheet_text}");

    // Standard output, by --format.
    let (code, out, err) = rotviz(&[
        "render",
        "--preset",
        "heavy-top",
        "--still",
        "1",
        "--format",
        "svg",
        "--out",
        "-",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("<svg"));
}

#[test]
fn cli_refuses_vector_output_for_a_sequence_and_misplaced_flags() {
    let dir = scratch("vector-cli-errors");
    let out = dir.join("anim.svg");
    let (code, _, err) = rotviz(&[
        "render",
        "--preset",
        "euler-sweep",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--still"), "{err}");
    let png = dir.join("f.png");
    let (code, _, err) = rotviz(&[
        "render",
        "--preset",
        "euler-sweep",
        "--still",
        "1",
        "--text-as-paths",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--text-as-paths"), "{err}");
    assert!(!out.exists() && !png.exists());
}

/// A PDF's first page drawn by hayro at `width` pixels across, on white.
fn rasterise_pdf(pdf: &[u8], width: u32) -> RgbaImage {
    use hayro::hayro_syntax::Pdf;
    let pdf = Pdf::new(pdf.to_vec()).expect("rotviz's PDF parses");
    let page = &pdf.pages()[0];
    let scale = width as f32 / page.render_dimensions().0;
    let pixmap = hayro::render(
        page,
        &hayro::RenderCache::new(),
        &Default::default(),
        &Default::default(),
        &hayro::PixmapSettings {
            x_scale: scale,
            y_scale: scale,
            bg_color: hayro::vello_cpu::color::palette::css::WHITE,
        },
    );
    let (w, h) = (u32::from(pixmap.width()), u32::from(pixmap.height()));
    let mut image = RgbaImage::new(w, h);
    for (out, p) in image.pixels_mut().zip(pixmap.data()) {
        // Opaque on white: premultiplied is the colour.
        *out = image::Rgba([p.r, p.g, p.b, 255]);
    }
    image
}

/// A label's ink in a crop of a text-only image on white: the darkness-weighted centre, the
/// box of the pixels at least a quarter dark, and the total darkness (pixels of full ink).
struct Ink {
    centre: [f64; 2],
    min: [f64; 2],
    max: [f64; 2],
    mass: f64,
}

fn ink(i: &RgbaImage, rect: [u32; 4]) -> Ink {
    let (mut mass, mut sx, mut sy) = (0.0, 0.0, 0.0);
    let (mut min, mut max) = ([f64::MAX; 2], [f64::MIN; 2]);
    for y in rect[1]..rect[1] + rect[3] {
        for x in rect[0]..rect[0] + rect[2] {
            let p = i.get_pixel(x, y).0;
            let dark = 1.0 - (f64::from(p[0]) + f64::from(p[1]) + f64::from(p[2])) / (3.0 * 255.0);
            mass += dark;
            sx += dark * f64::from(x);
            sy += dark * f64::from(y);
            if dark >= 0.25 {
                min = [min[0].min(f64::from(x)), min[1].min(f64::from(y))];
                max = [max[0].max(f64::from(x)), max[1].max(f64::from(y))];
            }
        }
    }
    Ink {
        centre: [sx / mass.max(1e-9), sy / mass.max(1e-9)],
        min,
        max,
        mass,
    }
}

/// Math labels are outlines laid out once in the core: the wgpu image, the SVG (rasterised by
/// resvg) and the PDF made from it (rasterised by hayro) must put each label's ink in the same
/// place at the same size. Drawn alone (no lines, no body) so that a crop holds the label only.
/// Drawn a pixel and a half off, or 10 % large, in the vector output, it fails.
#[test]
fn math_labels_render_alike_in_png_svg_and_pdf() {
    let scene = rotviz_core::scene::Scene::from_path(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/math-labels.toml"),
    )
    .unwrap();
    let motion = scene.build_motion().unwrap();
    let mut frame = rotviz_core::figure::Figure::new(&scene, &motion).frame(&motion, 2.0);
    frame.meshes.clear();
    frame.lines.clear();
    frame.overlay.clear();
    let (w, h) = (1280, 720);
    let backend = rotviz_raster::Backend::from_env().unwrap();
    let mut renderer = rotviz_raster::Renderer::new(backend, None).unwrap_or_else(|e| {
        panic!("this test draws the wgpu side live and needs an adapter: {e}. It never skips.")
    });
    let raster = renderer.render(&frame, w, h).unwrap();
    let png = RgbaImage::from_raw(raster.width, raster.height, raster.pixels).unwrap();
    let svg_of = |frame: &Frame| frame_svg(frame, w, h);
    let svg = rasterise(&svg_of(&frame));
    let pdf = rasterise_pdf(&svg_to_pdf(&svg_of(&frame), false).unwrap(), w);
    assert_eq!(pdf.dimensions(), (w, h));
    if std::env::var_os("ROTVIZ_VECTOR_DUMP").is_some() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/vector-diffs");
        std::fs::create_dir_all(&dir).unwrap();
        for (name, i) in [("png", &png), ("svg", &svg), ("pdf", &pdf)] {
            i.save(dir.join(format!("math-labels-{name}.png"))).unwrap();
        }
    }
    // Each label's box (the layout's, at 720 lines: pixels here), with room for its ink.
    let is_math = |text: &str| matches!(rotviz_core::figure::math_text(text), Some(Ok(_)));
    let rects = |frame: &Frame| -> Vec<(String, [u32; 4])> {
        frame
            .labels
            .iter()
            .zip(rotviz_core::figure::test_support::label_rects(
                frame,
                w as f32 / h as f32,
            ))
            .filter_map(|(l, r)| {
                let r = r?.inflate(6.0);
                let (x0, y0) = (r.min.x.max(0.0) as u32, r.min.y.max(0.0) as u32);
                let (x1, y1) = ((r.max.x as u32).min(w), (r.max.y as u32).min(h));
                Some((l.text.clone(), [x0, y0, x1 - x0, y1 - y0]))
            })
            .collect()
    };
    // The figure is set in the math face: every label is math.
    let labels = rects(&frame);
    assert!(
        labels.len() >= 12 && labels.iter().all(|(t, _)| is_math(t)),
        "labels drawn: {labels:?}"
    );
    let mut report = Vec::new();
    let mut failures = Vec::new();
    // How much heavier each vector rasteriser draws a label than wgpu.
    let mut math_weight = [f64::MAX, f64::MIN];
    for (text, rect) in &labels {
        let ours = ink(&png, *rect);
        assert!(
            ours.mass >= 10.0,
            "{text}: only {:.1} pixels of ink in the PNG",
            ours.mass
        );
        for (name, other) in [("SVG", &svg), ("PDF", &pdf)] {
            let theirs = ink(other, *rect);
            let off = (0..2)
                .map(|k| (theirs.centre[k] - ours.centre[k]).abs())
                .fold(0.0, f64::max);
            let edges = (0..2)
                .flat_map(|k| {
                    [
                        (theirs.min[k] - ours.min[k]).abs(),
                        (theirs.max[k] - ours.max[k]).abs(),
                    ]
                })
                .fold(0.0, f64::max);
            let weight = theirs.mass / ours.mass;
            math_weight = [math_weight[0].min(weight), math_weight[1].max(weight)];
            report.push(format!(
                "{text} {name}: centre {off:.2} px off, edges within {edges} px, weight {weight:.2}"
            ));
            if off > 0.5 || edges > 1.0 {
                failures.push(format!(
                    "{text} in the {name}: centre {off:.2} px off, edges {edges} px"
                ));
            }
        }
    }
    report.push(format!(
        "weight (vector / wgpu): {:.2}–{:.2}",
        math_weight[0], math_weight[1]
    ));
    println!("{}", report.join("\n"));
    assert!(
        failures.is_empty(),
        "{}\n{}",
        failures.join("\n"),
        report.join("\n")
    );
    // The vector rasterisers blend edges in sRGB, wgpu in linear light: dark ink on white
    // comes out heavier in them (measured 1.15–1.30 for math; DejaVu labels 0.99–1.18).
    assert!(
        math_weight[0] >= 0.8 && math_weight[1] <= 1.4,
        "a label's weight strays:\n{}",
        report.join("\n")
    );

    // The same check catches math drawn off its place or its size in the vector output.
    for (how, right, scale) in [("1.5 px to the right", 1.5, 1.0), ("10 % large", 0.0, 1.1)] {
        let mut wrong = frame.clone();
        for l in &mut wrong.labels {
            if is_math(&l.text) {
                l.offset[0] += right;
                l.size *= scale;
            }
        }
        let svg = rasterise(&svg_of(&wrong));
        let caught = labels.iter().filter(|(t, _)| is_math(t)).any(|(_, rect)| {
            let (ours, theirs) = (ink(&png, *rect), ink(&svg, *rect));
            (0..2).any(|k| {
                (theirs.centre[k] - ours.centre[k]).abs() > 0.5
                    || (theirs.min[k] - ours.min[k]).abs() > 1.0
                    || (theirs.max[k] - ours.max[k]).abs() > 1.0
            })
        });
        assert!(caught, "math {how} passed");
    }
}
