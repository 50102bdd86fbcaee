//! `rotviz diff` on files and directories: exit codes, JSON, diff images and the HTML report.

use crate::common::{rotviz, scratch};

use std::path::Path;

use image::{Rgba, RgbaImage};

/// A white image with a dark bar whose position and colour can be changed.
fn picture(w: u32, h: u32, bar_x: u32, color: [u8; 4]) -> RgbaImage {
    let mut img = RgbaImage::from_pixel(w, h, Rgba([255, 255, 255, 255]));
    for y in 10..h - 10 {
        for x in bar_x..bar_x + 6 {
            img.put_pixel(x, y, Rgba(color));
        }
    }
    img
}

/// A scratch folder with empty `expected/` and `actual/` inside.
fn two_dirs(name: &str) -> (std::path::PathBuf, std::path::PathBuf, std::path::PathBuf) {
    let root = scratch(name);
    let (expected, actual) = (root.join("expected"), root.join("actual"));
    std::fs::create_dir_all(&expected).unwrap();
    std::fs::create_dir_all(&actual).unwrap();
    (root, expected, actual)
}

fn save(dir: &Path, name: &str, img: &RgbaImage) -> String {
    let path = dir.join(name);
    img.save(&path).unwrap();
    path.to_str().unwrap().to_string()
}

#[test]
fn files_same_different_and_mismatched() {
    let dir = scratch("files");
    let a = save(&dir, "a.png", &picture(120, 80, 40, [30, 30, 30, 255]));
    let same = save(&dir, "same.png", &picture(120, 80, 40, [30, 30, 30, 255]));
    let moved = save(&dir, "moved.png", &picture(120, 80, 46, [30, 30, 30, 255]));
    let small = save(&dir, "small.png", &picture(100, 80, 40, [30, 30, 30, 255]));
    let (code, stdout, _) = rotviz(&["diff", &a, &same]);
    assert_eq!(code, 0, "{stdout}");
    assert!(stdout.contains("same within tolerance"));
    let diff_png = dir.join("diff.png");
    let (code, stdout, _) = rotviz(&[
        "diff",
        &a,
        &moved,
        "--out",
        diff_png.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 1, "{stdout}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["passed"], false);
    assert!(v["metrics"]["flip_pixels_over_level"].as_u64().unwrap() > 100);
    assert_eq!(v["metrics"]["max_channel_difference"], 225);
    let three = image::open(&diff_png).unwrap();
    assert_eq!(
        (three.width(), three.height()),
        (360, 80),
        "expected | heatmap | actual"
    );
    let (code, stdout, _) = rotviz(&["diff", &a, &small]);
    assert_eq!(code, 1);
    assert!(
        stdout.contains("sizes differ: expected 120×80, actual 100×80"),
        "{stdout}"
    );
    // Loose enough thresholds let the moved bar pass; --exact fails even 1 LSB.
    let (code, _, _) = rotviz(&[
        "diff",
        &a,
        &moved,
        "--flip-mean",
        "1",
        "--flip-pixels",
        "100000",
    ]);
    assert_eq!(code, 0);
    let lsb = save(&dir, "lsb.png", &picture(120, 80, 40, [31, 30, 30, 255]));
    assert_eq!(rotviz(&["diff", &a, &lsb]).0, 0);
    assert_eq!(rotviz(&["diff", &a, &lsb, "--exact"]).0, 1);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_exits_2() {
    let dir = scratch("bad");
    let a = save(&dir, "a.png", &picture(50, 40, 10, [0, 0, 0, 255]));
    std::fs::write(dir.join("text.png"), "not a png").unwrap();
    let text = dir.join("text.png").to_str().unwrap().to_string();
    for args in [
        vec!["diff", a.as_str(), text.as_str()],
        vec!["diff", a.as_str(), "/nonexistent.png"],
        vec!["diff", a.as_str(), dir.to_str().unwrap()],
        vec!["diff", a.as_str()],
    ] {
        let (code, _, stderr) = rotviz(&args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(
            stderr.starts_with("rotviz: ") && !stderr.contains("panicked"),
            "{stderr}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn directories_pair_frames_and_report_worst_first() {
    let (root, expected, actual) = two_dirs("dirs");
    for k in 0..4 {
        let name = format!("frame_{k:05}.png");
        save(&expected, &name, &picture(80, 60, 20, [0, 0, 0, 255]));
        if k != 3 {
            // Frame 2 differs; frame 3 is missing in actual.
            let x = if k == 2 { 40 } else { 20 };
            save(&actual, &name, &picture(80, 60, x, [0, 0, 0, 255]));
        }
    }
    save(
        &actual,
        "frame_00009.png",
        &picture(80, 60, 20, [0, 0, 0, 255]),
    );
    let report = root.join("report");
    let (code, stdout, stderr) = rotviz(&[
        "diff",
        expected.to_str().unwrap(),
        actual.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 1, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let pairs = v["pairs"].as_array().unwrap();
    assert_eq!(pairs.len(), 5);
    // Missing frames first, then the differing one, then the equal ones.
    let order: Vec<&str> = pairs.iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(
        &order[..3],
        ["frame_00003.png", "frame_00009.png", "frame_00002.png"]
    );
    assert_eq!(pairs[0]["missing"], "actual");
    assert_eq!(pairs[1]["missing"], "expected");
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert!(html.contains("3 of 5 pairs differ"));
    assert!(
        !html.contains("data:image/png;base64,"),
        "images are files beside the page by default"
    );
    assert!(report.join("img").read_dir().unwrap().count() > 0);
    assert!(
        html.find("frame_00002.png").unwrap() < html.find("frame_00000.png").unwrap(),
        "worst first"
    );
    // The same directories pass against themselves.
    let (code, stdout, _) = rotviz(&[
        "diff",
        expected.to_str().unwrap(),
        expected.to_str().unwrap(),
    ]);
    assert_eq!(code, 0);
    assert!(stdout.contains("0 of 4 frame pairs differ"));
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn empty_sides_and_misplaced_options_are_errors() {
    let dir = scratch("empty-sides");
    let (left, right) = (dir.join("left"), dir.join("right"));
    std::fs::create_dir_all(&left).unwrap();
    std::fs::create_dir_all(&right).unwrap();
    let (l, r) = (left.to_str().unwrap(), right.to_str().unwrap());
    // Two empty folders: a broken render step must not pass as "0 of 0 differ".
    let (code, stdout, stderr) = rotviz(&["diff", l, r]);
    assert_eq!(code, 2, "{stdout}{stderr}");
    assert!(stderr.contains("no PNG files"), "{stderr}");
    // One empty side.
    save(
        &left,
        "frame_00000.png",
        &picture(60, 40, 20, [0, 0, 0, 255]),
    );
    let (code, _, stderr) = rotviz(&["diff", l, r]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains(r), "{stderr}");
    // --report is for folders.
    let a = save(&dir, "a.png", &picture(60, 40, 20, [0, 0, 0, 255]));
    let report = dir.join("report");
    let (code, _, stderr) = rotviz(&["diff", &a, &a, "--report", report.to_str().unwrap()]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("--report"), "{stderr}");
    assert!(!report.exists());
    // --out over an input would destroy the reference.
    let before = std::fs::read(&a).unwrap();
    let (code, _, stderr) = rotviz(&["diff", &a, &a, "--out", &a]);
    assert_eq!(code, 2, "{stderr}");
    assert_eq!(std::fs::read(&a).unwrap(), before);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn exact_compares_16_bit_images_at_16_bits() {
    let dir = scratch("sixteen");
    let make = |value: u16| {
        let img: image::ImageBuffer<image::Rgba<u16>, Vec<u16>> =
            image::ImageBuffer::from_pixel(32, 16, image::Rgba([value, 20_000, 40_000, 65_535]));
        img
    };
    // 1000 and 1001 are the same at 8 bits (both 4), not at 16.
    let (a, b) = (dir.join("a.png"), dir.join("b.png"));
    make(1000).save(&a).unwrap();
    make(1001).save(&b).unwrap();
    let (a, b) = (a.to_str().unwrap(), b.to_str().unwrap());
    let (code, stdout, _) = rotviz(&["diff", a, b]);
    assert_eq!(code, 0, "within tolerance: {stdout}");
    let (code, stdout, _) = rotviz(&["diff", a, b, "--exact"]);
    assert_eq!(code, 1, "{stdout}");
    assert!(stdout.contains("16 bits"), "{stdout}");
    let (code, stdout, _) = rotviz(&["diff", a, a, "--exact"]);
    assert_eq!(code, 0, "{stdout}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A PNG whose header claims 20000×20000 (a few bytes on disk; 1.6 GB decoded).
fn huge_png_header() -> Vec<u8> {
    fn crc32(bytes: &[u8]) -> u32 {
        let mut crc = 0xffff_ffffu32;
        for &b in bytes {
            crc ^= b as u32;
            for _ in 0..8 {
                crc = if crc & 1 == 1 {
                    (crc >> 1) ^ 0xedb8_8320
                } else {
                    crc >> 1
                };
            }
        }
        !crc
    }
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut chunk = |kind: &[u8], data: &[u8]| {
        png.extend_from_slice(&(data.len() as u32).to_be_bytes());
        let mut body = kind.to_vec();
        body.extend_from_slice(data);
        png.extend_from_slice(&body);
        png.extend_from_slice(&crc32(&body).to_be_bytes());
    };
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(&20_000u32.to_be_bytes());
    ihdr.extend_from_slice(&20_000u32.to_be_bytes());
    ihdr.extend_from_slice(&[8, 6, 0, 0, 0]);
    chunk(b"IHDR", &ihdr);
    // A zlib stream of nothing much: the decoder must never get this far.
    chunk(b"IDAT", &[0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01]);
    chunk(b"IEND", &[]);
    png
}

#[test]
fn huge_images_are_refused_before_decoding() {
    let dir = scratch("huge");
    let path = dir.join("huge.png");
    std::fs::write(&path, huge_png_header()).unwrap();
    let p = path.to_str().unwrap();
    let out = std::process::Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 204800; exec \"$0\" diff \"$1\" \"$1\"")
        .arg(env!("CARGO_BIN_EXE_rotviz"))
        .arg(p)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("20000×20000") && stderr.contains("--max-pixels"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The report, JUnit and Markdown of a run with two failures of different size, one pass, a
/// new and a missing frame: parsed, not grepped.
#[test]
fn report_junit_and_summary_parse_and_agree() {
    let (root, expected, actual) = two_dirs("formats");
    let bar = [0, 0, 0, 255];
    for (name, x) in [
        ("a.png", 20),
        ("big.png", 20),
        ("small.png", 20),
        ("gone.png", 20),
    ] {
        save(&expected, name, &picture(80, 60, x, bar));
    }
    save(&actual, "a.png", &picture(80, 60, 20, bar));
    // "small" moves the bar a little, "big" a lot: big has more pixels over the level.
    save(&actual, "small.png", &picture(80, 60, 23, bar));
    save(&actual, "big.png", &picture(80, 60, 50, bar));
    save(&actual, "new.png", &picture(80, 60, 20, bar));
    let (report, junit, summary) = (
        root.join("report"),
        root.join("report/junit.xml"),
        root.join("report/summary.md"),
    );
    let (code, stdout, stderr) = rotviz(&[
        "diff",
        expected.to_str().unwrap(),
        actual.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
        "--junit",
        junit.to_str().unwrap(),
        "--summary",
        summary.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{stderr}");
    // Text: each failure once, worst first within its kind, then the count.
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), 5, "{stdout}");
    assert!(lines[0].starts_with("gone.png") || lines[0].starts_with("new.png"));
    let big = lines.iter().position(|l| l.starts_with("big.png")).unwrap();
    let small = lines
        .iter()
        .position(|l| l.starts_with("small.png"))
        .unwrap();
    assert!(big < small, "more pixels over the level first: {stdout}");
    assert_eq!(lines[4], "4 of 5 frame pairs differ");

    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    let doc = roxmltree::Document::parse_with_options(
        &html,
        roxmltree::ParsingOptions {
            allow_dtd: true,
            ..Default::default()
        },
    )
    .expect("the report is well-formed");
    let with_class = |class: &str| {
        doc.descendants()
            .filter(|n| {
                n.attribute("class")
                    .is_some_and(|c| c.split(' ').any(|c| c == class))
            })
            .collect::<Vec<_>>()
    };
    let pairs = with_class("pair");
    assert_eq!(pairs.len(), 4, "one article per failing pair");
    let ids: Vec<&str> = pairs.iter().map(|n| n.attribute("id").unwrap()).collect();
    assert!(
        ids.iter().position(|i| *i == "pair-big.png")
            < ids.iter().position(|i| *i == "pair-small.png")
    );
    // Every image of the page is a file beside it, lazy-loaded.
    let images: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("img"))
        .collect();
    assert!(images.len() >= 8);
    for img in &images {
        let src = img.attribute("src").unwrap();
        assert!(report.join(src).is_file(), "{src}");
        assert_eq!(img.attribute("loading"), Some("lazy"));
    }
    // The big and small pairs have slider, blink, zoom, heatmap and boost.
    let big_pair = pairs
        .iter()
        .find(|n| n.attribute("id") == Some("pair-big.png"))
        .unwrap();
    let modes: Vec<&str> = big_pair
        .descendants()
        .filter(|n| n.has_tag_name("option"))
        .filter_map(|n| n.attribute("value"))
        .collect();
    for wanted in ["side", "slider", "blink", "heat", "fit", "1", "8"] {
        assert!(modes.contains(&wanted), "{wanted} in {modes:?}");
    }
    assert!(
        big_pair
            .descendants()
            .any(|n| n.attribute("class") == Some("heat"))
    );
    assert!(
        big_pair
            .descendants()
            .any(|n| n.attribute("class") == Some("boost"))
    );
    assert_eq!(with_class("legend").len(), 2);
    // Passing pairs: one line each, no picture.
    let passing = doc
        .descendants()
        .find(|n| n.attribute("id") == Some("passing"))
        .unwrap();
    assert_eq!(
        passing
            .descendants()
            .filter(|n| n.has_tag_name("li"))
            .count(),
        1
    );
    assert!(!passing.descendants().any(|n| n.has_tag_name("img")));

    let xml = std::fs::read_to_string(&junit).unwrap();
    let junit_doc = roxmltree::Document::parse(&xml).expect("JUnit XML parses");
    let suite = junit_doc
        .descendants()
        .find(|n| n.has_tag_name("testsuite"))
        .unwrap();
    assert_eq!(suite.attribute("tests"), Some("5"));
    assert_eq!(suite.attribute("failures"), Some("4"));
    let cases: Vec<_> = suite
        .children()
        .filter(|n| n.has_tag_name("testcase"))
        .collect();
    assert_eq!(cases.len(), 5);
    let failure = |name: &str| {
        cases
            .iter()
            .find(|c| c.attribute("name") == Some(name))
            .unwrap()
            .children()
            .find(|n| n.has_tag_name("failure"))
    };
    assert!(failure("a.png").is_none());
    let f = failure("big.png").unwrap();
    assert_eq!(f.attribute("type"), Some("flip_pixels"));
    assert!(f.text().unwrap().contains("allowed"));
    assert_eq!(
        failure("gone.png").unwrap().attribute("type"),
        Some("missing")
    );

    let md = std::fs::read_to_string(&summary).unwrap();
    assert!(md.starts_with("### ❌ rotviz diff: 4 of 5 frame pairs differ"));
    let rows: Vec<&str> = md.lines().filter(|l| l.starts_with("| [`")).collect();
    assert_eq!(rows.len(), 4, "{md}");
    // Its links point at the report's anchors.
    for row in rows {
        let anchor = row
            .split("index.html#")
            .nth(1)
            .unwrap()
            .split(')')
            .next()
            .unwrap();
        assert!(ids.contains(&anchor), "{anchor}");
    }

    // --self-contained: one file, no img/ beside it.
    let alone = root.join("alone");
    let (code, _, _) = rotviz(&[
        "diff",
        expected.to_str().unwrap(),
        actual.to_str().unwrap(),
        "--report",
        alone.to_str().unwrap(),
        "--self-contained",
    ]);
    assert_eq!(code, 1);
    let page = std::fs::read_to_string(alone.join("index.html")).unwrap();
    assert!(page.contains("data:image/png;base64,"));
    assert!(!alone.join("img").exists());
    // --report-all shows the passing pair's thumbnail.
    let all = root.join("all");
    rotviz(&[
        "diff",
        expected.to_str().unwrap(),
        actual.to_str().unwrap(),
        "--report",
        all.to_str().unwrap(),
        "--report-all",
    ]);
    assert!(
        std::fs::read_to_string(all.join("index.html"))
            .unwrap()
            .contains("class=\"thumb\"")
    );
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn json_echoes_the_tolerance_applied() {
    let dir = scratch("echo");
    let a = save(&dir, "a.png", &picture(80, 60, 20, [0, 0, 0, 255]));
    let b = save(&dir, "b.png", &picture(80, 60, 26, [0, 0, 0, 255]));
    let (_, stdout, _) = rotviz(&["diff", &a, &b, "--json"]);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["tolerance"]["flip_level"], serde_json::json!(0.2));
    assert_eq!(v["tolerance"]["flip_pixels"], serde_json::Value::Null);
    assert_eq!(
        v["metrics"]["flip_pixels_allowed"], 8,
        "max(8, 0.02 % of 4800)"
    );
    assert_eq!(v["metrics"]["failed"], "flip_pixels");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn accept_replaces_differing_references_and_never_silently_in_ci() {
    let (root, expected, actual) = two_dirs("accept");
    let bar = [0, 0, 0, 255];
    save(&expected, "same.png", &picture(80, 60, 20, bar));
    save(&actual, "same.png", &picture(80, 60, 20, bar));
    save(&expected, "moved.png", &picture(80, 60, 20, bar));
    save(&actual, "moved.png", &picture(80, 60, 40, bar));
    save(&actual, "new.png", &picture(80, 60, 30, bar));
    save(&expected, "old.png", &picture(80, 60, 30, bar));
    let (e, a) = (expected.to_str().unwrap(), actual.to_str().unwrap());
    let ci = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_rotviz"))
            .args(args)
            .env("CI", "true")
            .output()
            .unwrap();
        (
            out.status.code().unwrap(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let (code, stderr) = ci(&["diff", e, a, "--accept"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("--force"), "{stderr}");
    let before = std::fs::read(expected.join("moved.png")).unwrap();
    assert_eq!(std::fs::read(expected.join("moved.png")).unwrap(), before);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rotviz"))
        .args(["diff", e, a, "--accept"])
        .env_remove("CI")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "the run itself still differed");
    assert!(
        stderr.contains("replaced") && stderr.contains("moved.png"),
        "{stderr}"
    );
    assert!(
        stderr.contains("added") && stderr.contains("new.png"),
        "{stderr}"
    );
    assert_eq!(
        std::fs::read(expected.join("moved.png")).unwrap(),
        std::fs::read(actual.join("moved.png")).unwrap()
    );
    assert!(
        expected.join("old.png").exists(),
        "accepting never deletes a reference"
    );
    // Now only old.png (missing in actual) differs.
    let (code, stdout, _) = rotviz(&["diff", e, a]);
    assert_eq!(code, 1);
    assert!(stdout.contains("1 of 4 frame pairs differ"), "{stdout}");
    // Forced under CI.
    std::fs::remove_file(expected.join("old.png")).unwrap();
    save(&actual, "moved.png", &picture(80, 60, 50, bar));
    let (code, stderr) = ci(&["diff", e, a, "--accept", "--force"]);
    assert_eq!(code, 1, "{stderr}");
    assert_eq!(rotviz(&["diff", e, a]).0, 0);
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn masks_and_per_file_tolerances_from_diff_toml() {
    let (root, expected, actual) = two_dirs("masks");
    let bar = [0, 0, 0, 255];
    // The bar moves in "clock.png" (masked) and in "loose.png" (a looser tolerance).
    save(&expected, "clock.png", &picture(80, 60, 20, bar));
    save(&actual, "clock.png", &picture(80, 60, 40, bar));
    save(&expected, "loose.png", &picture(80, 60, 20, bar));
    save(&actual, "loose.png", &picture(80, 60, 22, bar));
    let (e, a) = (expected.to_str().unwrap(), actual.to_str().unwrap());
    let (code, _, _) = rotviz(&["diff", e, a]);
    assert_eq!(code, 1, "both differ without a diff.toml");
    std::fs::write(
        expected.join("diff.toml"),
        "[[mask]]\nfiles = \"clock*\"\nrect = [15, 0, 35, 60]\n\n\
         [[tolerance]]\nfiles = \"loose.png\"\nflip_pixels = 1000\nflip_mean = 0.5\n",
    )
    .unwrap();
    let (code, stdout, stderr) = rotviz(&["diff", e, a, "--json"]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let pair = |name: &str| {
        v["pairs"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["name"] == name)
            .unwrap()
            .clone()
    };
    assert_eq!(pair("clock.png")["metrics"]["masked_pixels"], 35 * 60);
    assert_eq!(pair("loose.png")["tolerance"]["flip_pixels"], 1000);
    // A mask that misses the change does not hide it; a bad diff.toml is an error.
    std::fs::write(
        expected.join("diff.toml"),
        "[[mask]]\nrect = [0, 0, 5, 5]\n",
    )
    .unwrap();
    assert_eq!(rotviz(&["diff", e, a]).0, 1);
    std::fs::write(expected.join("diff.toml"), "[[mask]]\nrect = [0, 0]\n").unwrap();
    let (code, _, stderr) = rotviz(&["diff", e, a]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("diff.toml"), "{stderr}");
    std::fs::remove_dir_all(&root).unwrap();
}

/// The report in a real browser: the page's script runs (it sizes every image for the zoom:
/// "fit", so that a 480×270 pair's three panels sit side by side in a laptop's 1280-px window)
/// and a screenshot shows the boosted heatmap. Needs `chromium`, which `.ci/run` installs (as
/// for tests/browser.rs).
#[test]
fn the_report_works_in_a_browser() {
    let (root, expected, actual) = two_dirs("browser");
    save(&expected, "f.png", &picture(480, 270, 40, [0, 0, 0, 255]));
    save(&actual, "f.png", &picture(480, 270, 48, [0, 0, 0, 255]));
    let report = root.join("report");
    rotviz(&[
        "diff",
        expected.to_str().unwrap(),
        actual.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ]);
    let page = format!("file://{}", report.join("index.html").display());
    let chromium = |extra: &[&str]| {
        std::process::Command::new("chromium")
            .args([
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--disable-quic",
                "--no-first-run",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-sync",
                "--window-size=1280,900",
            ])
            .arg(format!(
                "--user-data-dir={}",
                root.join("profile").display()
            ))
            .args(extra)
            .arg(&page)
            .output()
            .expect("chromium runs")
    };
    let dom = String::from_utf8_lossy(&chromium(&["--dump-dom"]).stdout).into_owned();
    // The script set each panel's width: three of them and their gaps within the window.
    let widths: Vec<u32> = dom
        .split("style=\"width: ")
        .skip(1)
        .filter_map(|rest| rest.split("px").next()?.parse().ok())
        .collect();
    assert_eq!(widths.len(), 3, "the script did not run: {dom}");
    assert!(
        widths.iter().all(|&w| (300..=420).contains(&w)),
        "{widths:?}"
    );
    assert!(widths.iter().sum::<u32>() + 12 < 1280 - 60, "{widths:?}");
    let shot = root.join("shot.png");
    chromium(&[&format!("--screenshot={}", shot.display())]);
    let image = image::open(&shot).unwrap().to_rgba8();
    // The heatmap is shown beside the two images (about 390 × 220 px, nearly all of it
    // magma's near-black), and the moved bar glows in it (magenta edges around the
    // boosted-to-white bars).
    let dark = image
        .pixels()
        .filter(|p| p[0] < 12 && p[1] < 12 && (4..24).contains(&p[2]))
        .count();
    let glow = image
        .pixels()
        .filter(|p| p[0] > 180 && p[2] > 180 && p[1] < 140)
        .count();
    assert!(dark > 60_000, "the heatmap is not shown large ({dark} px)");
    assert!(
        glow > 100,
        "the heatmap does not show the change ({glow} px)"
    );
    std::fs::remove_dir_all(&root).unwrap();
}
