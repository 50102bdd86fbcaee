//! The renderer end to end, on whatever adapter this machine has (llvmpipe or lavapipe without
//! a GPU). These tests fail, never skip, when no adapter can be found.

use crate::common;
use crate::common::{rotviz, scratch};

use std::process::Command;

use rotviz::{Adapter, Image, Pipeline, preset, presets};

fn adapter() -> Adapter {
    Adapter::from_env(None).unwrap_or_else(|e| panic!("no adapter: {e}"))
}

/// Share of pixels that differ from the background colour of the corner.
fn ink(image: &Image) -> f64 {
    let bg = &image.pixels[..4];
    let differing = image.pixels.chunks_exact(4).filter(|p| p != &bg).count();
    differing as f64 / (image.width * image.height) as f64
}

#[test]
fn every_preset_renders_something_and_deterministically() {
    let mut r = adapter();
    for p in presets() {
        let pipeline = Pipeline::new(preset(p.name).unwrap());
        for t in [0.0, 0.5, 0.99].map(|f| f * pipeline.scene().duration) {
            let a = common::still_image(&pipeline, t, [320, 180], &mut r).unwrap();
            let b = common::still_image(&pipeline, t, [320, 180], &mut r).unwrap();
            assert_eq!(a, b, "{} at t={t} differs between two renders", p.name);
            assert_eq!(a.pixels.len(), 320 * 180 * 4);
            let share = ink(&a);
            assert!(
                share > 0.03 && share < 0.6,
                "{} at t={t}: {share} of the image is drawn",
                p.name
            );
        }
    }
}

#[test]
fn hidden_lines_are_dashed_not_lost() {
    // With the box drawn, the space axes inside it show as dashes; without hidden lines
    // ("omitted") those pixels vanish, so the two images differ.
    // Its `[figure]` table comes last: keys added at the end belong to it.
    let src = include_str!("../scenes/euler-sweep.toml");
    let mut r = adapter();
    let render = |extra: &str, r: &mut Adapter| {
        let scene =
            rotviz_core::scene::Scene::parse(&format!("{src}\n{extra}\n"), "t.toml", "t").unwrap();
        common::still_image(&Pipeline::new(scene), 2.0, [480, 270], r).unwrap()
    };
    let dashed = render("hidden = \"dashed\"", &mut r);
    let omitted = render("hidden = \"omitted\"", &mut r);
    let changed = dashed
        .pixels
        .chunks_exact(4)
        .zip(omitted.pixels.chunks_exact(4))
        .filter(|(a, b)| a != b)
        .count();
    assert!(changed > 200, "only {changed} pixels differ");
    let transparent = render("background = \"transparent\"", &mut r);
    assert_eq!(transparent.pixels[3], 0, "corner should be transparent");
    assert!(transparent.pixels.chunks_exact(4).any(|p| p[3] == 255));
}

/// Renders six 160×90 frames of the Euler sweep into `out`, quietly.
fn small_sweep(out: &str, extra: &[&str]) -> (i32, String, String) {
    let mut args = vec![
        "render",
        "--preset",
        "euler-sweep",
        "--frames",
        "6",
        "--size",
        "160x90",
        "--out",
        out,
        "--quiet",
    ];
    args.extend_from_slice(extra);
    rotviz(&args)
}

#[test]
fn render_writes_frames_and_a_manifest_and_resumes() {
    let dir = scratch("seq");
    let out = dir.to_str().unwrap();
    let (code, _, stderr) = small_sweep(out, &[]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.is_empty(), "quiet: {stderr}");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "frame_00000.png",
            "frame_00001.png",
            "frame_00002.png",
            "frame_00003.png",
            "frame_00004.png",
            "frame_00005.png",
            "manifest.json"
        ]
    );
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["frame_count"], 6);
    assert_eq!(manifest["complete"], true);
    assert_eq!(manifest["size"], serde_json::json!([160, 90]));
    assert!(manifest["adapter"].as_str().unwrap().len() > 3);
    let frames = manifest["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 6);
    // 6 frames spanning 4 s, both ends: every 0.8 s, the last at the end of the motion.
    assert_eq!(frames[3]["t"], 3.0 / 1.25);
    assert_eq!(frames[5]["t"], 4.0);
    assert_eq!(manifest["fps"], 1.25);
    let first = std::fs::read(dir.join("frame_00002.png")).unwrap();
    let decoded = image::load_from_memory(&first).unwrap();
    assert_eq!((decoded.width(), decoded.height()), (160, 90));

    // A damaged frame and a missing one are made again by --resume; the rest are kept.
    std::fs::write(dir.join("frame_00002.png"), b"broken").unwrap();
    std::fs::remove_file(dir.join("frame_00004.png")).unwrap();
    let kept = std::fs::metadata(dir.join("frame_00001.png"))
        .unwrap()
        .modified()
        .unwrap();
    let (code, _, stderr) = small_sweep(out, &["--resume"]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(
        std::fs::read(dir.join("frame_00002.png")).unwrap(),
        first,
        "re-rendered frame is byte-identical"
    );
    assert!(dir.join("frame_00004.png").exists());
    assert_eq!(
        std::fs::metadata(dir.join("frame_00001.png"))
            .unwrap()
            .modified()
            .unwrap(),
        kept
    );
    // No temporary files are left behind.
    assert!(
        std::fs::read_dir(&dir).unwrap().all(|e| !e
            .unwrap()
            .file_name()
            .to_string_lossy()
            .contains("partial"))
    );

    // Run to run, the same bytes.
    let again = scratch("seq2");
    let (code, _, _) = small_sweep(again.to_str().unwrap(), &[]);
    assert_eq!(code, 0);
    for k in 0..6 {
        let name = format!("frame_{k:05}.png");
        assert_eq!(
            std::fs::read(dir.join(&name)).unwrap(),
            std::fs::read(again.join(&name)).unwrap(),
            "{name}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
    std::fs::remove_dir_all(&again).unwrap();
}

#[test]
fn still_writes_one_png() {
    let dir = scratch("still");
    let path = dir.join("figure.png");
    let (code, _, stderr) = rotviz(&[
        "render",
        "--preset",
        "heavy-top",
        "--still",
        "2.5",
        "--size",
        "200x120",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stderr.contains("adapter"),
        "the adapter is named once: {stderr}"
    );
    let img = image::open(&path).unwrap();
    assert_eq!((img.width(), img.height()), (200, 120));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_render_options_exit_2() {
    let cases: &[&[&str]] = &[
        &["render", "--preset", "euler-sweep", "--size", "0x10"],
        &["render", "--preset", "euler-sweep", "--size", "big"],
        &["render", "--preset", "euler-sweep", "--frames", "0"],
        &["render", "--preset", "euler-sweep", "--fps", "-3"],
        &["render", "--preset", "euler-sweep", "--still", "99"],
        &["render", "--preset", "euler-sweep", "--backend", "metal9"],
        &["render", "--preset", "nope"],
        &["render", "/nonexistent.toml"],
    ];
    for args in cases {
        let (code, _, stderr) = rotviz(args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(
            stderr.starts_with("rotviz: ") && !stderr.contains("panicked"),
            "{args:?}: {stderr}"
        );
    }
}

#[test]
fn oversized_images_are_a_clear_error() {
    // Beyond any adapter's limit: the plan caps sides at 16384 for every front, and the
    // renderer itself refuses what its adapter cannot hold.
    let scene = preset("euler-sweep").unwrap();
    let motion = scene.build_motion().unwrap();
    let frame = rotviz_core::figure::Figure::new(&scene, &motion).frame(&motion, 0.0);
    let mut renderer =
        rotviz_raster::Renderer::new(rotviz_raster::Backend::from_env().unwrap(), Some(1)).unwrap();
    let e = renderer.render(&frame, 100_000, 10).unwrap_err();
    assert!(e.to_string().contains("texture limit"), "{e}");
    let pipeline = Pipeline::new(scene);
    let e = common::still_image(&pipeline, 0.0, [100_000, 10], &mut adapter()).unwrap_err();
    assert!(e.contains("sides 1 to 16384"), "{e}");
}

#[test]
fn no_adapter_is_exit_2_naming_what_to_install() {
    let out = Command::new(env!("CARGO_BIN_EXE_rotviz"))
        .args([
            "render",
            "--preset",
            "euler-sweep",
            "--frames",
            "1",
            "--backend",
            "vulkan",
            "--out",
        ])
        .arg(scratch("noadapter"))
        .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
        .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("no graphics adapter") && stderr.contains("mesa-vulkan-drivers"),
        "{stderr}"
    );
}

#[test]
fn an_interrupted_render_leaves_only_whole_frames() {
    let dir = scratch("interrupt");
    let out = dir.to_str().unwrap();
    let run = [
        "render",
        "--preset",
        "tennis-racket",
        "--frames",
        "400",
        "--size",
        "320x180",
        "--quiet",
        "--out",
        out,
    ];
    let mut child = Command::new(env!("CARGO_BIN_EXE_rotviz"))
        .args(run)
        .spawn()
        .unwrap();
    // Wait until some frames exist, then kill the run mid-flight.
    let start = std::time::Instant::now();
    while start.elapsed() < std::time::Duration::from_secs(60) {
        let count = std::fs::read_dir(&dir).map(|d| d.count()).unwrap_or(0);
        if count > 10 {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    // The kill must land mid-run, or this test proves nothing about interrupted runs.
    assert!(
        child.try_wait().unwrap().is_none(),
        "the run finished before it could be interrupted"
    );
    child.kill().unwrap();
    child.wait().unwrap();
    let mut pngs = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if name.ends_with(".png") {
            pngs += 1;
            let img = image::open(&path).unwrap_or_else(|e| panic!("{name} is broken: {e}"));
            assert_eq!((img.width(), img.height()), (320, 180));
        }
    }
    assert!(pngs > 0 && pngs < 400, "{pngs} frames at the kill");
    // --resume completes the run, and clears what the killed run left half-written.
    let (code, _, stderr) = rotviz(&[&run[..], &["--resume"]].concat());
    assert_eq!(code, 0, "{stderr}");
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["frames"].as_array().unwrap().len(), 400);
    assert!(std::fs::read_dir(&dir).unwrap().all(|e| {
        !e.unwrap()
            .file_name()
            .to_string_lossy()
            .ends_with(".partial")
    }));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--crop`: the PNG is the part of the whole image that holds what is drawn (pixel for
/// pixel the same drawing), nothing drawn is cut off, the margin is what was asked, and the SVG
/// and PDF show the same part.
#[test]
fn a_cropped_still_is_the_drawn_part_of_the_whole_in_png_svg_and_pdf() {
    let dir = scratch("crop");
    let render = |name: &str, extra: &[&str]| {
        let out = dir.join(name);
        let mut args = vec![
            "render",
            "--preset",
            "heavy-top",
            "--still",
            "2",
            "--size",
            "640x360",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let (code, _, stderr) = rotviz(&args);
        assert_eq!(code, 0, "{stderr}");
        out
    };
    let load = |path: &std::path::Path| image::open(path).unwrap().to_rgba8();
    let whole = load(&render("whole.png", &[]));
    let cropped = load(&render("cropped.png", &["--crop"]));
    let svg = std::fs::read_to_string(render("cropped.svg", &["--crop"])).unwrap();
    // <svg ... width="W" height="H" viewBox="X Y W H">
    let attr = |name: &str| {
        let at = svg.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
        svg[at..].split('"').next().unwrap().to_string()
    };
    let view: Vec<u32> = attr("viewBox")
        .split(' ')
        .map(|n| n.parse().unwrap())
        .collect();
    let [x, y, w, h] = [view[0], view[1], view[2], view[3]];
    assert_eq!(
        [attr("width"), attr("height")],
        [w.to_string(), h.to_string()]
    );
    assert_eq!(
        cropped.dimensions(),
        (w, h),
        "the PNG and the SVG show one part"
    );
    assert!(w < 640 && h < 360, "a {w}×{h} crop of 640×360");
    // The same drawing, pixel for pixel.
    for (cx, cy, p) in cropped.enumerate_pixels() {
        assert_eq!(p, whole.get_pixel(x + cx, y + cy), "at {cx}, {cy}");
    }
    // Nothing drawn lies outside the part.
    let background = *whole.get_pixel(0, 0);
    for (px, py, p) in whole.enumerate_pixels() {
        let inside = (x..x + w).contains(&px) && (y..y + h).contains(&py);
        assert!(
            inside || *p == background,
            "drawn at {px}, {py}, outside the crop"
        );
    }
    // The margin (12 px at 720 lines: 6 here) is what lies between the ink and each side, give
    // or take what a glyph's box holds beyond its ink.
    let drawn: Vec<(u32, u32)> = cropped
        .enumerate_pixels()
        .filter(|(_, _, p)| **p != background)
        .map(|(px, py, _)| (px, py))
        .collect();
    let left = drawn.iter().map(|p| p.0).min().unwrap();
    let right = w - 1 - drawn.iter().map(|p| p.0).max().unwrap();
    let top = drawn.iter().map(|p| p.1).min().unwrap();
    let bottom = h - 1 - drawn.iter().map(|p| p.1).max().unwrap();
    for (side, gap) in [
        ("left", left),
        ("right", right),
        ("top", top),
        ("bottom", bottom),
    ] {
        assert!((5..=14).contains(&gap), "{gap} px {side} of the ink");
    }
    // The PDF's page is that part at 96 dpi.
    let pdf =
        lopdf::Document::load_mem(&std::fs::read(render("cropped.pdf", &["--crop"])).unwrap())
            .unwrap();
    let media = common::pdf_media_box(&pdf);
    assert_eq!(media, vec![0.0, 0.0, 0.75 * w as f32, 0.75 * h as f32]);
    // Crop is for stills.
    let (code, _, stderr) = rotviz(&[
        "render",
        "--preset",
        "heavy-top",
        "--frames",
        "2",
        "--crop",
        "--out",
        dir.join("frames").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("crop"), "{stderr}");
}

/// `label_size_pt` with `--width`: a figure included at its natural size has labels of that
/// many points — measured in the PDF from its text operators (font size × text matrix ×
/// transformation), in the SVG from its font size and page, and the PNG says its resolution.
#[test]
fn labels_measure_their_points_on_a_page_of_the_width_asked() {
    let dir = scratch("points");
    let scene = dir.join("print.toml");
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/omega-components.toml"),
    )
    .unwrap();
    // Its `[figure]` table comes last: keys added at the end belong to it.
    std::fs::write(&scene, format!("{text}label_size_pt = 9.0\n")).unwrap();
    let render = |name: &str| {
        let out = dir.join(name);
        let (code, _, stderr) = rotviz(&[
            "render",
            scene.to_str().unwrap(),
            "--still",
            "2.9",
            "--crop",
            "--width",
            "8cm",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{stderr}");
        out
    };
    let eight_cm = 8.0 / 2.54 * 72.0;
    // The PDF.
    let pdf = lopdf::Document::load_mem(&std::fs::read(render("print.pdf")).unwrap()).unwrap();
    let (_, &page_id) = pdf.get_pages().iter().next().unwrap();
    let media = common::pdf_media_box(&pdf);
    assert!((media[2] as f64 - eight_cm).abs() < 0.01, "{media:?}");
    let content = lopdf::content::Content::decode(&pdf.get_page_content(page_id)).unwrap();
    let scale = |m: [f64; 6]| (m[0] * m[3] - m[1] * m[2]).abs().sqrt();
    let times = |m: [f64; 6], n: [f64; 6]| {
        // m × n, PDF's row-vector convention: [a b 0; c d 0; e f 1].
        [
            m[0] * n[0] + m[1] * n[2],
            m[0] * n[1] + m[1] * n[3],
            m[2] * n[0] + m[3] * n[2],
            m[2] * n[1] + m[3] * n[3],
            m[4] * n[0] + m[5] * n[2] + n[4],
            m[4] * n[1] + m[5] * n[3] + n[5],
        ]
    };
    let numbers = |op: &lopdf::content::Operation| -> Vec<f64> {
        op.operands
            .iter()
            .filter_map(|o| o.as_float().ok().map(f64::from))
            .collect()
    };
    let mut ctm = [1.0, 0.0, 0.0, 1.0, 0.0, 0.0];
    let mut stack = Vec::new();
    let mut text_matrix = ctm;
    let mut sizes = Vec::new();
    for op in &content.operations {
        match op.operator.as_str() {
            "q" => stack.push(ctm),
            "Q" => ctm = stack.pop().unwrap(),
            "cm" => {
                let m = numbers(op);
                ctm = times([m[0], m[1], m[2], m[3], m[4], m[5]], ctm);
            }
            "Tm" => {
                let m = numbers(op);
                text_matrix = [m[0], m[1], m[2], m[3], m[4], m[5]];
            }
            "Tf" => sizes.push(numbers(op)[0] * scale(text_matrix) * scale(ctm)),
            _ => {}
        }
    }
    assert!(sizes.len() >= 8, "{} texts", sizes.len());
    for size in &sizes {
        assert!((size - 9.0).abs() < 0.02, "a label of {size} pt in the PDF");
    }
    // The SVG: font size in view-box units, the page in points.
    let svg = std::fs::read_to_string(render("print.svg")).unwrap();
    let attr = |name: &str| {
        let at = svg.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
        svg[at..].split('"').next().unwrap().to_string()
    };
    let page_width: f64 = attr("width").strip_suffix("pt").unwrap().parse().unwrap();
    assert!((page_width - eight_cm).abs() < 0.01, "{page_width}");
    let view_width: f64 = attr("viewBox").split(' ').nth(2).unwrap().parse().unwrap();
    let font: f64 = svg
        .split("font-size=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let points = font * page_width / view_width;
    assert!((points - 9.0).abs() < 0.02, "{points} pt in the SVG");
    // The PNG: its pixels per metre make it 8 cm wide.
    let png = std::fs::File::open(render("print.png")).unwrap();
    let reader = png::Decoder::new(std::io::BufReader::new(png))
        .read_info()
        .unwrap();
    let info = reader.info();
    let dims = info.pixel_dims.expect("a pHYs chunk");
    assert_eq!(dims.unit, png::Unit::Meter);
    let printed = info.width as f64 / dims.xppu as f64;
    assert!((printed - 0.08).abs() < 1e-4, "{printed} m wide");
    // Labels too big for the page are refused before drawing.
    let tiny = dir.join("tiny.pdf");
    let (code, _, stderr) = rotviz(&[
        "render",
        scene.to_str().unwrap(),
        "--still",
        "1",
        "--width",
        "3mm",
        "--out",
        tiny.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("label_size_pt") && !tiny.exists(),
        "{stderr}"
    );
    // Width is for stills.
    let (code, _, stderr) = rotviz(&["render", "--preset", "heavy-top", "--width", "8cm"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("width"), "{stderr}");
    let (code, _, stderr) = rotviz(&[
        "render",
        "--preset",
        "heavy-top",
        "--still",
        "1",
        "--width",
        "8",
        "--out",
        "x.png",
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("mm, cm, in or pt"), "{stderr}");
}

/// WCAG 2's relative luminance and contrast ratio, for the pixels read back.
fn wcag_contrast(a: [u8; 3], b: [u8; 3]) -> f64 {
    let luminance = |c: [u8; 3]| {
        let linear = |v: u8| {
            let v = v as f64 / 255.0;
            if v <= 0.04045 {
                v / 12.92
            } else {
                ((v + 0.055) / 1.055).powf(2.4)
            }
        };
        0.2126 * linear(c[0]) + 0.7152 * linear(c[1]) + 0.0722 * linear(c[2])
    };
    let (la, lb) = (luminance(a), luminance(b));
    (la.max(lb) + 0.05) / (la.min(lb) + 0.05)
}

/// Every preset in every theme, measured on the raster at 1280×720 (¾ of its motion): each
/// label's strokes against what lies right round them (its halo, whatever it sits on), and each
/// line against what lies right beside it (the background, or over a surface its casing),
/// stand at WCAG's 4.5:1 at least.
#[test]
fn labels_and_lines_stand_at_4_5_to_1_in_every_theme_on_the_raster() {
    use rotviz_core::figure::test_support::label_rects;
    use rotviz_core::figure::{Figure, REFERENCE_HEIGHT};
    let mut r = adapter();
    let size = [1280u32, 720u32];
    let px = size[1] as f32 / REFERENCE_HEIGHT;
    let mut worst: Vec<(f64, String)> = Vec::new();
    let (mut labels_measured, mut lines_measured) = (0, 0);
    // Pieces over a surface read against their casing; pieces on or seen through one.
    let mut cased = 0;
    let mut through: Vec<f64> = Vec::new();
    for theme in ["light", "dark", "print"] {
        for p in presets() {
            let text = format!("{}\n[figure.style]\ntheme = \"{theme}\"\n", p.source);
            let scene = rotviz_core::scene::Scene::parse(&text, p.name, p.name).unwrap();
            let t = 0.75 * scene.duration;
            let motion = scene.build_motion().unwrap();
            let frame = Figure::sized(&scene, &motion, size).frame(&motion, t);
            let image = common::still_image(&Pipeline::new(scene), t, size, &mut r).unwrap();
            let pixel = |x: i64, y: i64| -> Option<[u8; 3]> {
                (x >= 0 && y >= 0 && x < size[0] as i64 && y < size[1] as i64).then(|| {
                    let i = (y as usize * size[0] as usize + x as usize) * 4;
                    [image.pixels[i], image.pixels[i + 1], image.pixels[i + 2]]
                })
            };
            let background = pixel(0, 0).unwrap();
            let rgb = |c: rotviz_core::figure::Color| {
                [c.0[0], c.0[1], c.0[2]].map(|v| (v * 255.0).round() as u8)
            };
            let far = |a: [u8; 3], b: [u8; 3]| {
                (0..3)
                    .map(|i| (a[i] as i32 - b[i] as i32).abs())
                    .max()
                    .unwrap()
            };
            // Labels: the pixels nearest the label's colour are its strokes; what lies round
            // them (2 px off, not strokes: the halo, or what it sits on) is what they are read
            // against.
            for (label, rect) in frame.labels.iter().zip(label_rects(&frame, 16.0 / 9.0)) {
                let Some(rect) = rect else { continue };
                let ink = rgb(label.color);
                let (x0, y0) = ((rect.min.x * px) as i64, (rect.min.y * px) as i64);
                let (x1, y1) = ((rect.max.x * px) as i64, (rect.max.y * px) as i64);
                let mut strokes = Vec::new();
                for y in y0..=y1 {
                    for x in x0..=x1 {
                        if let Some(c) = pixel(x, y)
                            && far(c, ink) <= 40
                        {
                            strokes.push((x, y, c));
                        }
                    }
                }
                if strokes.len() < 4 {
                    continue; // off the image or under another label's halo
                }
                let mut round: Vec<[u8; 3]> = Vec::new();
                for &(x, y, _) in &strokes {
                    for (dx, dy) in [(2, 0), (-2, 0), (0, 2), (0, -2)] {
                        if let Some(c) = pixel(x + dx, y + dy)
                            && far(c, ink) > 40
                        {
                            round.push(c);
                        }
                    }
                }
                round.sort_by_key(|c| c.iter().map(|&v| v as u32).sum::<u32>());
                let behind = round[round.len() / 2];
                let stroke = strokes
                    .iter()
                    .map(|s| s.2)
                    .max_by(|a, b| wcag_contrast(*a, behind).total_cmp(&wcag_contrast(*b, behind)))
                    .unwrap();
                let ratio = wcag_contrast(stroke, behind);
                labels_measured += 1;
                worst.push((ratio, format!("{theme} {}: label {:?}", p.name, label.text)));
            }
            // Lines: at the middle of each straight piece of an opaque line, where the
            // pixel is the line's own colour and the pixels beside it are the background.
            for line in frame.lines.iter().filter(|l| l.color.0[3] >= 0.99) {
                let colour = rgb(line.color);
                let view = frame.view_projection(16.0 / 9.0);
                let to_px = rotviz_core::figure::pixel_projector(view, size[0], size[1]);
                for pair in line.points.windows(2) {
                    let (a, b) = (to_px(pair[0]), to_px(pair[1]));
                    if (b - a).length() < 30.0 {
                        continue;
                    }
                    let mid = 0.5 * (a + b);
                    let normal = (b - a).perp().normalize();
                    // What lies well clear of the line: a surface, or the background.
                    let across = normal * (line.width * px * 0.5 + 4.0);
                    // The pixel nearest the line's colour round its middle: a thin line's
                    // centre falls between pixels.
                    let on = (-1..=1)
                        .flat_map(|dy| (-1..=1).map(move |dx| (dx, dy)))
                        .filter_map(|(dx, dy)| {
                            pixel(mid.x.round() as i64 + dx, mid.y.round() as i64 + dy)
                        })
                        .min_by_key(|c| far(*c, colour));
                    let at = |v: glam::Vec2| pixel(v.x.round() as i64, v.y.round() as i64);
                    let (Some(on), Some(left), Some(right)) =
                        (on, at(mid + across), at(mid - across))
                    else {
                        continue;
                    };
                    if far(on, colour) > 24 || left != right {
                        continue;
                    }
                    // Right beside the line, past its edge and within its casing's reach:
                    // the background there (over a surface, its casing, which is the
                    // background) is what it is read against. No background pixel there over
                    // a surface means no casing shows (the line lies on the surface, or is
                    // seen through a translucent one).
                    let reads_on_background = |side: f32| {
                        let half = line.width * px * 0.5;
                        (0..=((rotviz_core::figure::CASING * px) / 0.5) as usize).any(|k| {
                            let d = half + 0.4 + 0.5 * k as f32;
                            at(mid + normal * (side * d)) == Some(background)
                        })
                    };
                    if reads_on_background(1.0) && reads_on_background(-1.0) {
                        let ratio = wcag_contrast(on, background);
                        let over = left != background;
                        if over {
                            cased += 1;
                        } else {
                            lines_measured += 1;
                        }
                        worst.push((
                            ratio,
                            format!(
                                "{theme} {}: a line of {colour:?}{}",
                                p.name,
                                if over { " on its casing" } else { "" }
                            ),
                        ));
                    } else if left != background {
                        if std::env::var_os("ROTVIZ_LINES_THROUGH").is_some() {
                            eprintln!("through: {theme} {} {colour:?}", p.name);
                        }
                        through.push(wcag_contrast(on, left));
                    }
                }
            }
        }
    }
    worst.sort_by(|a, b| a.0.total_cmp(&b.0));
    eprintln!(
        "{labels_measured} labels and {lines_measured} line pieces; least: {:?}",
        &worst[..5.min(worst.len())]
    );
    through.sort_by(f64::total_cmp);
    if !through.is_empty() {
        eprintln!(
            "{cased} line pieces over a surface, on their casings; {} on or through a surface \
             (no casing: not held to it): least {:.2}, median {:.2}",
            through.len(),
            through[0],
            through[through.len() / 2],
        );
    }
    assert!(labels_measured > 300 && lines_measured > 150 && cased >= 15);
    let failing: Vec<&(f64, String)> = worst.iter().filter(|w| w.0 < 4.5).collect();
    assert!(failing.is_empty(), "under 4.5:1: {failing:?}");
}
