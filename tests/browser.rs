//! `rotviz render --out figure.html`: one self-contained page, checked as a file everywhere and,
//! where Chromium is installed (CI installs it; a fresh machine need not), opened from
//! `file://` in headless Chromium with the network shut and compared with the CLI's still at
//! the same time and view.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use base64::Engine;
use common::{rotviz, scratch};
use rotviz::diff::{Tolerance, compare};

fn which(name: &str) -> Option<PathBuf> {
    std::env::split_paths(&std::env::var_os("PATH")?)
        .map(|d| d.join(name))
        .find(|p| p.is_file())
}

fn chromium() -> Option<PathBuf> {
    which("chromium").or_else(|| which("chromium-browser"))
}

/// Headless Chromium on `page#fragment` at 1280×720, no network, no GPU: `--screenshot` writes
/// `shot`, or `--dump-dom` returns the DOM once the page's script has run.
fn headless(browser: &Path, page: &Path, fragment: &str, shot: Option<&Path>) -> String {
    let mut command = Command::new(browser);
    command.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--hide-scrollbars",
        "--no-first-run",
        "--host-resolver-rules=MAP * ~NOTFOUND",
        "--window-size=1280,720",
        "--virtual-time-budget=15000",
    ]);
    match shot {
        Some(shot) => command.arg(format!("--screenshot={}", shot.display())),
        None => command.arg("--dump-dom"),
    };
    let out = command
        .arg(format!("file://{}#{fragment}", page.display()))
        .env("HOME", page.parent().unwrap())
        .output()
        .expect("chromium runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// `data-NAME="…"` on the viewer's root element in a dumped DOM.
fn attribute(dom: &str, name: &str) -> Option<String> {
    let root = &dom[dom.find("<div id=\"rotviz\"")?..];
    let root = &root[..root.find('>')?];
    let start = root.find(&format!("data-{name}=\""))? + name.len() + 7;
    Some(root[start..start + root[start..].find('"')?].to_string())
}

fn png(path: &Path) -> image::RgbaImage {
    image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgba8()
}

#[test]
fn an_html_page_is_one_file_that_carries_the_scene_and_opens_like_the_still() {
    let dir = scratch("html");
    let page = dir.join("sweep.html");
    let (code, _, stderr) = rotviz(&[
        "render",
        "--preset",
        "euler-sweep",
        "--out",
        page.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let html = std::fs::read_to_string(&page).unwrap();
    // One file, within the budget, that fetches nothing.
    assert!(html.len() <= 6_000_000, "{} bytes", html.len());
    for outside in ["src=", "href=", "<link", "import(", "fetch("] {
        assert!(
            !html.contains(outside),
            "the page refers outside itself: {outside}"
        );
    }
    // The scene it carries is the preset's text.
    let carried = html
        .split("const ROTVIZ_SCENE = \"")
        .nth(1)
        .and_then(|s| s.split('"').next())
        .unwrap();
    let carried = base64::engine::general_purpose::STANDARD
        .decode(carried)
        .unwrap();
    let preset = rotviz::presets()
        .iter()
        .find(|p| p.name == "euler-sweep")
        .unwrap();
    assert_eq!(String::from_utf8(carried).unwrap(), preset.source);
    // The viewer inside is the committed bundle.
    let bundle = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/crates/rotviz-web/dist/rotviz-viewer.wasm"
    ))
    .unwrap();
    assert_eq!(&bundle[..4], b"\0asm");
    assert!(html.contains(&base64::engine::general_purpose::STANDARD.encode(&bundle)));

    let Some(browser) = chromium() else {
        println!("Chromium is not installed: checked the page as a file only (CI opens it)");
        return;
    };
    // The page's own report once drawn: ready, no error, the fragment's instant and view.
    let dom = headless(&browser, &page, "t=3&azimuth=120&elevation=10", None);
    assert_eq!(
        attribute(&dom, "ready").as_deref(),
        Some("1"),
        "{}",
        &dom[..dom.len().min(2000)]
    );
    assert_eq!(attribute(&dom, "error"), None);
    assert_eq!(attribute(&dom, "t").as_deref(), Some("3"));
    assert_eq!(attribute(&dom, "azimuth").as_deref(), Some("120"));
    assert_eq!(attribute(&dom, "elevation").as_deref(), Some("10"));
    let first_frame: f64 = attribute(&dom, "first-frame-ms").unwrap().parse().unwrap();
    println!("first frame {first_frame} ms after the script started");

    // The screenshot against the CLI's still at the same time and view.
    for (fragment, view) in [
        ("t=3&controls=0", None),
        (
            "t=1.5&azimuth=120&elevation=10&controls=0",
            Some((120.0, 10.0, 1.5)),
        ),
    ] {
        let shot = dir.join("shot.png");
        headless(&browser, &page, fragment, Some(&shot));
        let (scene_arg, t) = match view {
            None => (None, "3".to_string()),
            Some((az, el, t)) => {
                let scene = dir.join("view.toml");
                let text = preset
                    .source
                    .replace("azimuth_deg = 38.0", &format!("azimuth_deg = {az:.1}"))
                    .replace("elevation_deg = 25.0", &format!("elevation_deg = {el:.1}"));
                assert_ne!(
                    text, preset.source,
                    "the preset's view moved: update this test"
                );
                std::fs::write(&scene, text).unwrap();
                (Some(scene), t.to_string())
            }
        };
        let still = dir.join("still.png");
        let mut args = vec!["render".to_string()];
        match &scene_arg {
            Some(scene) => args.push(scene.display().to_string()),
            None => args.extend(["--preset".into(), "euler-sweep".into()]),
        }
        args.extend(["--still".into(), t, "--quiet".into(), "--out".into()]);
        args.push(still.display().to_string());
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, _, stderr) = rotviz(&args);
        assert_eq!(code, 0, "{stderr}");
        let c = compare(
            &png(&still),
            &png(&shot),
            &Tolerance {
                flip_mean: 0.05,
                flip_pixels: Some(u64::MAX),
                ..Tolerance::default()
            },
        );
        println!(
            "#{fragment}: FLIP mean {:.4} against the CLI still",
            c.metrics.flip_mean
        );
        assert!(c.metrics.passed, "#{fragment}: {:?}", c.metrics.reason);
        // And it is the figure at that view: another view's still differs.
        if view.is_some() {
            let (code, _, stderr) = rotviz(&[
                "render",
                "--preset",
                "euler-sweep",
                "--still",
                "1.5",
                "--quiet",
                "--out",
                still.to_str().unwrap(),
            ]);
            assert_eq!(code, 0, "{stderr}");
            let other = compare(&png(&still), &png(&shot), &Tolerance::default());
            assert!(
                other.metrics.flip_mean > 4.0 * c.metrics.flip_mean,
                "the view did not change: FLIP mean {:.4} against the scene's own view",
                other.metrics.flip_mean
            );
        }
    }
}

#[test]
fn an_html_page_refuses_what_it_cannot_carry() {
    let dir = scratch("html-refuses");
    let out = dir.join("x.html");
    // A mesh read from a file does not go with the page's text.
    let mesh = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/l-bracket/l-bracket.toml"
    );
    let (code, _, stderr) = rotviz(&["render", mesh, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("stand alone") && stderr.contains("mesh"),
        "{stderr}"
    );
    assert!(!out.exists());
    // Flags of sequences and files of frames.
    for flag in [
        ["--frames", "10"],
        ["--size", "640x360"],
        ["--sheet", "2x2"],
    ] {
        let (code, _, stderr) = rotviz(&[
            "render",
            "--preset",
            "euler-sweep",
            flag[0],
            flag[1],
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{stderr}");
        assert!(
            stderr.contains(flag[0]) && stderr.contains("HTML"),
            "{stderr}"
        );
    }
    // --format html whatever the extension; - is standard output.
    let (code, stdout, stderr) = rotviz(&[
        "render",
        "--preset",
        "heavy-top",
        "--format",
        "html",
        "--out",
        "-",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.starts_with("<!DOCTYPE html>") && stdout.contains("heavy-top — rotviz"));
}
