//! `rotviz render --out figure.html`: one self-contained page, checked as a file everywhere and,
//! where Chromium is installed (CI installs it; a fresh machine need not), opened from
//! `file://` in headless Chromium with the network shut and compared with the CLI's still at
//! the same time and view.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::{rotviz, scratch};
use base64::Engine;
use rotviz_diff::{Tolerance, compare};

fn which(name: &str) -> Option<PathBuf> {
    std::env::split_paths(&std::env::var_os("PATH")?)
        .map(|d| d.join(name))
        .find(|p| p.is_file())
}

fn chromium() -> Option<PathBuf> {
    which("chromium").or_else(|| which("chromium-browser"))
}

/// Headless Chromium at 1280×720 with no GPU and no network (only this machine's own server).
const CHROMIUM: [&str; 7] = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--hide-scrollbars",
    "--no-first-run",
    "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1",
    "--window-size=1280,720",
];

/// `rotviz render --preset euler-sweep --out DIR/sweep.html`: the page's path.
fn sweep_page(dir: &Path) -> PathBuf {
    let page = dir.join("sweep.html");
    let (code, _, stderr) = rotviz(&[
        "render",
        "--preset",
        "euler-sweep",
        "--out",
        page.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    page
}

/// Headless Chromium on `page#fragment` at 1280×720, no network, no GPU: `--screenshot` writes
/// `shot`, or `--dump-dom` returns the DOM once the page's script has run.
fn headless(browser: &Path, page: &Path, fragment: &str, shot: Option<&Path>) -> String {
    // Chromium's virtual time runs ahead of a wasm module still compiling on a loaded machine
    // (seen with both cores busy): a page dumped before its viewer started is loaded again.
    for _ in 0..2 {
        let dom = headless_once(browser, page, fragment, shot);
        if shot.is_some() || attribute(&dom, "ready").as_deref() != Some("0") {
            return dom;
        }
    }
    headless_once(browser, page, fragment, shot)
}

fn headless_once(browser: &Path, page: &Path, fragment: &str, shot: Option<&Path>) -> String {
    let mut command = Command::new(browser);
    command.args(CHROMIUM).arg("--virtual-time-budget=15000");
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
    let page = sweep_page(&dir);
    let html = std::fs::read_to_string(&page).unwrap();
    // One file, within the budget, that fetches nothing.
    // Issue 41's budget: the module carries no fonts, the page only the sweep's one face.
    assert!(html.len() <= 2_000_000, "{} bytes", html.len());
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
    let carried = html
        .split("const ROTVIZ_WASM = \"")
        .nth(1)
        .and_then(|s| s.split('"').next())
        .unwrap();
    let deflated = base64::engine::general_purpose::STANDARD
        .decode(carried)
        .unwrap();
    let sans = rotviz_core::figure::Typeface::Sans.data();
    assert!(
        deflated.len() < (bundle.len() + sans.len()) * 6 / 10,
        "{} of {} bytes",
        deflated.len(),
        bundle.len() + sans.len()
    );
    // One deflated stream: the committed bundle, then DejaVu Sans alone (the sweep's one face,
    // the file the command line draws with).
    let inflated = miniz_oxide::inflate::decompress_to_vec_zlib(&deflated).unwrap();
    assert!(inflated[..bundle.len()] == bundle[..]);
    assert!(html.contains(&format!("const ROTVIZ_WASM_LENGTH = {};", bundle.len())));
    assert!(html.contains(&format!("const ROTVIZ_FONTS = [[0, {}]];", sans.len())));
    assert!(inflated[bundle.len()..] == sans[..]);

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
        dom.chars().take(2000).collect::<String>()
    );
    assert_eq!(attribute(&dom, "error"), None);
    assert_eq!(attribute(&dom, "t").as_deref(), Some("3"));
    assert_eq!(attribute(&dom, "azimuth").as_deref(), Some("120"));
    assert_eq!(attribute(&dom, "elevation").as_deref(), Some("10"));
    let first_frame: f64 = attribute(&dom, "first-frame-ms").unwrap().parse().unwrap();
    println!("first frame {first_frame} ms after the script started");

    // The picture of the page in the README (docs/images/make.sh copies it from here).
    let picture = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/browser-page.png");
    headless(&browser, &page, "t=2", Some(&picture));
    assert_eq!(png(&picture).dimensions(), (1280, 720));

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
    for flag in ["--auto-view", "--resume"] {
        let (code, _, stderr) = rotviz(&[
            "render",
            "--preset",
            "euler-sweep",
            flag,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{stderr}");
        assert!(stderr.contains(flag) && stderr.contains("HTML"), "{stderr}");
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

/// Headless Chromium driven over the DevTools protocol on `--remote-debugging-pipe` (commands
/// on its fd 3, answers and events on fd 4, each JSON ending in a NUL), one page attached.
struct DevTools {
    child: std::process::Child,
    to: std::fs::File,
    from: std::io::BufReader<std::fs::File>,
    next: u64,
    session: Option<String>,
    /// Exceptions and console errors the page raised.
    errors: Vec<String>,
}

impl DevTools {
    fn open(browser: &Path, url: &str, home: &Path) -> DevTools {
        use std::os::fd::FromRawFd;
        use std::os::unix::process::CommandExt;
        let pipe = || {
            let mut fds = [0; 2];
            // SAFETY: fds has room for the two descriptors pipe2 writes.
            assert_eq!(unsafe { libc::pipe2(fds.as_mut_ptr(), libc::O_CLOEXEC) }, 0);
            fds
        };
        let (commands, answers) = (pipe(), pipe());
        let mut command = Command::new(browser);
        command
            .args(CHROMIUM)
            .args(["--remote-debugging-pipe", "about:blank"])
            .env("HOME", home)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null());
        let (read_commands, write_answers) = (commands[0], answers[1]);
        // SAFETY: between fork and exec only fcntl and dup2 run, which are async-signal-safe.
        // Both ends are first copied above 10, so that neither is 3 or 4 already (dup2 onto
        // itself would keep close-on-exec) nor overwritten by the other's dup2; dup2 clears
        // close-on-exec on its copy, so Chromium keeps fds 3 and 4.
        unsafe {
            command.pre_exec(move || {
                let high_read = libc::fcntl(read_commands, libc::F_DUPFD_CLOEXEC, 10);
                let high_write = libc::fcntl(write_answers, libc::F_DUPFD_CLOEXEC, 10);
                if high_read < 0
                    || high_write < 0
                    || libc::dup2(high_read, 3) < 0
                    || libc::dup2(high_write, 4) < 0
                {
                    return Err(std::io::Error::last_os_error());
                }
                Ok(())
            });
        }
        let child = command.spawn().expect("chromium starts");
        // SAFETY: the parent's ends, owned from here on; the child's ends are closed here.
        let (to, from) = unsafe {
            libc::close(read_commands);
            libc::close(write_answers);
            (
                std::fs::File::from_raw_fd(commands[1]),
                std::fs::File::from_raw_fd(answers[0]),
            )
        };
        let mut tools = DevTools {
            child,
            to,
            from: std::io::BufReader::new(from),
            next: 0,
            session: None,
            errors: Vec::new(),
        };
        let target = tools.call(
            "Target.createTarget",
            serde_json::json!({ "url": "about:blank" }),
        );
        let target = target["targetId"].as_str().unwrap().to_string();
        let attached = tools.call(
            "Target.attachToTarget",
            serde_json::json!({ "targetId": target, "flatten": true }),
        );
        tools.session = Some(attached["sessionId"].as_str().unwrap().to_string());
        tools.call("Runtime.enable", serde_json::json!({}));
        tools.call("Page.enable", serde_json::json!({}));
        tools.call(
            "Emulation.setDeviceMetricsOverride",
            serde_json::json!({ "width": 1280, "height": 720, "deviceScaleFactor": 1, "mobile": false }),
        );
        tools.call("Page.navigate", serde_json::json!({ "url": url }));
        tools.wait_until("document.getElementById('rotviz')?.dataset.ready === '1' || !!document.getElementById('rotviz')?.dataset.error");
        tools
    }

    /// Sends a command to the page's session and returns its result, keeping the events.
    fn call(&mut self, method: &str, params: serde_json::Value) -> serde_json::Value {
        use std::io::{BufRead, Write};
        self.next += 1;
        let mut message =
            serde_json::json!({ "id": self.next, "method": method, "params": params });
        if let Some(session) = &self.session {
            message["sessionId"] = session.clone().into();
        }
        let mut bytes = serde_json::to_vec(&message).unwrap();
        bytes.push(0);
        self.to.write_all(&bytes).unwrap();
        loop {
            let mut answer = Vec::new();
            let n = self.from.read_until(0, &mut answer).unwrap();
            assert!(n > 0, "chromium closed its pipe during {method}");
            answer.pop();
            let answer: serde_json::Value = serde_json::from_slice(&answer).unwrap();
            match answer["method"].as_str() {
                Some("Runtime.exceptionThrown") => self
                    .errors
                    .push(answer["params"]["exceptionDetails"].to_string()),
                Some("Runtime.consoleAPICalled") if answer["params"]["type"] == "error" => {
                    self.errors.push(answer["params"]["args"].to_string())
                }
                _ => {}
            }
            if answer["id"] == self.next {
                assert!(answer["error"].is_null(), "{method}: {}", answer["error"]);
                return answer["result"].clone();
            }
        }
    }

    /// Evaluates `expression` in the page (awaiting a promise): its value.
    fn eval(&mut self, expression: &str) -> serde_json::Value {
        let r = self.call(
            "Runtime.evaluate",
            serde_json::json!({ "expression": expression, "awaitPromise": true, "returnByValue": true }),
        );
        assert!(
            r["exceptionDetails"].is_null(),
            "{expression}: {}",
            r["exceptionDetails"]
        );
        r["result"]["value"].clone()
    }

    fn wait_until(&mut self, condition: &str) {
        let start = std::time::Instant::now();
        while self.eval(&format!("!!({condition})")) != true {
            assert!(
                start.elapsed().as_secs() < 30,
                "waited 30 s for {condition}"
            );
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
    }

    fn state(&mut self) -> serde_json::Value {
        self.eval("rotviz.state()")
    }

    fn mouse(&mut self, kind: &str, x: f64, y: f64) {
        self.call(
            "Input.dispatchMouseEvent",
            serde_json::json!({ "type": kind, "x": x, "y": y, "button": "left", "buttons": if kind == "mouseReleased" { 0 } else { 1 }, "clickCount": 1 }),
        );
    }

    fn key(&mut self, key: &str, code: &str) {
        for kind in ["keyDown", "keyUp"] {
            self.call(
                "Input.dispatchKeyEvent",
                serde_json::json!({ "type": kind, "key": key, "code": code }),
            );
        }
    }

    fn screenshot(&mut self) -> image::RgbaImage {
        let shot = self.call(
            "Page.captureScreenshot",
            serde_json::json!({ "format": "png" }),
        );
        let bytes = base64::engine::general_purpose::STANDARD
            .decode(shot["data"].as_str().unwrap())
            .unwrap();
        image::load_from_memory(&bytes).unwrap().to_rgba8()
    }
}

impl Drop for DevTools {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Orbit, zoom, scrub, play, keys and save, through the page's own events in a real Chromium;
/// and how fast it orbits at 1280×720 (reported, not asserted).
#[test]
fn the_page_orbits_zooms_scrubs_plays_and_saves_in_chromium() {
    let Some(browser) = chromium() else {
        println!("Chromium is not installed: the page's controls were not exercised (CI does)");
        return;
    };
    let dir = scratch("html-controls");
    let page = sweep_page(&dir);
    let started = std::time::Instant::now();
    let mut tools = DevTools::open(&browser, &format!("file://{}#t=3", page.display()), &dir);
    let opened = started.elapsed().as_secs_f64();
    let first_frame: f64 = tools
        .eval("Number(document.getElementById('rotviz').dataset.firstFrameMs)")
        .as_f64()
        .unwrap();
    println!(
        "browser started and page drawn in {opened:.2} s; first frame {first_frame} ms after the script began"
    );
    assert_eq!(tools.eval("rotviz.backend"), "svg");
    let home = tools.state();
    assert_eq!(home["t"], 3.0);
    assert_eq!(
        (home["azimuth"].as_f64(), home["elevation"].as_f64()),
        (Some(38.0), Some(25.0))
    );

    // Drag right: the azimuth falls (the figure turns with the hand); drag down: it tilts up.
    tools.mouse("mousePressed", 640.0, 300.0);
    for x in [660.0, 690.0, 740.0] {
        tools.mouse("mouseMoved", x, 300.0);
    }
    tools.mouse("mouseReleased", 740.0, 300.0);
    let dragged = tools.state();
    let turned = dragged["azimuth"].as_f64().unwrap() - 38.0;
    assert!((turned + 40.0).abs() < 1e-6, "azimuth moved by {turned}");
    tools.mouse("mousePressed", 640.0, 300.0);
    tools.mouse("mouseMoved", 640.0, 350.0);
    tools.mouse("mouseReleased", 640.0, 350.0);
    assert!(tools.state()["elevation"].as_f64().unwrap() > 25.0 + 14.0);
    // The drawing followed: the drag's view is the CLI's figure from there.
    tools.wait_until("true");
    let shot = tools.screenshot();
    let (az, el) = (
        tools.state()["azimuth"].as_f64().unwrap(),
        tools.state()["elevation"].as_f64().unwrap(),
    );
    let scene = dir.join("view.toml");
    let preset = rotviz::presets()
        .iter()
        .find(|p| p.name == "euler-sweep")
        .unwrap();
    std::fs::write(
        &scene,
        preset
            .source
            .replace("azimuth_deg = 38.0", &format!("azimuth_deg = {az:?}"))
            .replace("elevation_deg = 25.0", &format!("elevation_deg = {el:?}")),
    )
    .unwrap();
    let still = dir.join("still.png");
    let (code, _, stderr) = rotviz(&[
        "render",
        scene.to_str().unwrap(),
        "--still",
        "3",
        "--quiet",
        "--out",
        still.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    // The controls bar covers the bottom of the page: compared above it.
    let crop = |i: &image::RgbaImage| image::imageops::crop_imm(i, 0, 40, 1280, 600).to_image();
    let c = compare(
        &crop(&png(&still)),
        &crop(&shot),
        &Tolerance {
            flip_mean: 0.05,
            flip_pixels: Some(u64::MAX),
            ..Tolerance::default()
        },
    );
    println!(
        "after dragging to {az}°/{el}°: FLIP mean {:.4} against the CLI still",
        c.metrics.flip_mean
    );
    assert!(c.metrics.passed, "{:?}", c.metrics.reason);

    // Wheel in: zoom grows. Reset: the scene's view.
    tools.call("Input.dispatchMouseEvent", serde_json::json!({ "type": "mouseWheel", "x": 640, "y": 300, "deltaX": 0, "deltaY": -300 }));
    assert!(tools.state()["zoom"].as_f64().unwrap() > 1.3);
    tools.eval("document.getElementById('reset').click()");
    let reset = tools.state();
    assert_eq!(
        (
            reset["azimuth"].as_f64(),
            reset["elevation"].as_f64(),
            reset["zoom"].as_f64()
        ),
        (Some(38.0), Some(25.0), Some(1.0))
    );

    // The slider scrubs; arrow keys step a frame; space plays and pauses.
    tools.eval("(() => { const s = document.getElementById('time'); s.value = '250'; s.dispatchEvent(new Event('input')); })()");
    assert!((tools.state()["t"].as_f64().unwrap() - 1.0).abs() < 1e-9);
    tools.key("ArrowRight", "ArrowRight");
    assert!((tools.state()["t"].as_f64().unwrap() - (1.0 + 1.0 / 30.0)).abs() < 1e-9);
    tools.key(" ", "Space");
    assert_eq!(tools.state()["playing"], true);
    std::thread::sleep(std::time::Duration::from_millis(400));
    tools.key(" ", "Space");
    let played = tools.state();
    assert_eq!(played["playing"], false);
    assert!(
        played["t"].as_f64().unwrap() > 1.0 + 1.0 / 30.0 + 0.1,
        "{played}"
    );

    // The API the docs give, and "save PNG"'s image: the view as drawn.
    tools.eval("rotviz.view(120, 10); rotviz.seek(1.5)");
    tools.wait_until("document.getElementById('rotviz').dataset.azimuth === '120'");
    let saved = tools.eval("rotviz.png()");
    let saved = image::load_from_memory(
        &base64::engine::general_purpose::STANDARD
            .decode(saved.as_str().unwrap())
            .unwrap(),
    )
    .unwrap()
    .to_rgba8();
    assert_eq!(saved.dimensions(), (1280, 720));
    let shot = tools.screenshot();
    let c = compare(
        &crop(&saved),
        &crop(&shot),
        &Tolerance {
            flip_mean: 0.02,
            flip_pixels: Some(u64::MAX),
            ..Tolerance::default()
        },
    );
    assert!(
        c.metrics.passed,
        "the saved PNG is not the view: {:?}",
        c.metrics.reason
    );

    let fps = tools.eval("rotviz.orbitFps(60)").as_f64().unwrap();
    println!("orbiting at 1280×720: {fps:.1} frames/s");
    assert!(
        tools.errors.is_empty(),
        "the page raised: {:?}",
        tools.errors
    );
}

/// `rotviz serve`'s playground in Chromium: the viewer draws the preset, a broken key is its
/// error at its line as the CLI reports it (the figure kept), the fix draws again, and an MP4
/// exported from the page is the service's render of the editor's scene.
#[test]
fn the_playground_edits_previews_shows_errors_at_their_line_and_exports() {
    let Some(browser) = chromium() else {
        println!("Chromium is not installed: the playground was not opened (CI does)");
        return;
    };
    use std::io::BufRead;
    let mut server = Command::new(env!("CARGO_BIN_EXE_rotviz"))
        .args(["serve", "--listen", "127.0.0.1:0"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = std::io::BufReader::new(server.stderr.take().unwrap()).lines();
    let base = lines
        .by_ref()
        .find_map(|l| {
            l.ok()?
                .strip_prefix("rotviz: listening on ")
                .map(|r| r.split_whitespace().next().unwrap().to_string())
        })
        .expect("the server says where it listens");
    std::thread::spawn(move || lines.for_each(drop));
    let dir = scratch("playground");
    let mut tools = DevTools::open(&browser, &format!("{base}/#preset=heavy-top"), &dir);
    tools.wait_until("document.body.dataset.playground === '1'");
    let editor = tools.eval("document.getElementById('editor').value");
    let preset = rotviz::presets()
        .iter()
        .find(|p| p.name == "heavy-top")
        .unwrap();
    assert_eq!(editor.as_str(), Some(preset.source));
    assert!(tools.eval("document.querySelector('#figure svg') !== null") == true);

    // A small scene typed in; then a key misspelt at its fourth line.
    let small = "name = \"small\"\n[body]\nhalf_extents = [1.0, 0.6, 0.3]\nmass = 1.0\n[motion]\ntype = \"euler_sweep\"\neuler_deg_target = [60.0, 40.0, 75.0]\nduration = 1.0\n[output]\nfps = 6.0\nsize = [320, 180]\n";
    let typed = |tools: &mut DevTools, text: &str| {
        tools.eval(&format!(
            "(() => {{ const e = document.getElementById('editor'); e.focus(); e.value = {}; e.dispatchEvent(new Event('input')); }})()",
            serde_json::to_string(text).unwrap()
        ));
    };
    typed(&mut tools, small);
    tools.wait_until("document.getElementById('rotviz').dataset.t !== undefined && (document.body.dataset.problem ?? '') === '' && document.querySelector('#figure svg')?.getAttribute('width') !== null");
    let broken = small.replace("mass = 1.0", "mas = 1.0");
    typed(&mut tools, &broken);
    tools.wait_until("(document.body.dataset.problem ?? '') !== ''");
    let problem = tools
        .eval("document.body.dataset.problem")
        .as_str()
        .unwrap()
        .to_string();
    // As the CLI says it, at the same line and column.
    let file = dir.join("broken.toml");
    std::fs::write(&file, &broken).unwrap();
    let (code, _, cli) = rotviz(&[
        "render",
        file.to_str().unwrap(),
        "--still",
        "0",
        "--out",
        dir.join("x.png").to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    let at = |said: &str| {
        said.split(':')
            .nth(1)
            .zip(said.split(':').nth(2))
            .map(|(l, c)| (l.trim().to_string(), c.trim().to_string()))
    };
    assert!(problem.starts_with("scene:4:"), "{problem}");
    assert_eq!(
        at(&problem),
        at(cli.trim_start_matches("rotviz: ")),
        "{problem} / {cli}"
    );
    assert!(problem.contains("mas"), "{problem}");
    // The line is selected in the editor, and the figure drawn before stays.
    let selected = tools.eval("(() => { const e = document.getElementById('editor'); return e.value.slice(e.selectionStart, e.selectionEnd); })()");
    assert_eq!(selected.as_str(), Some("mas = 1.0"));
    assert!(tools.eval("document.querySelector('#figure svg') !== null") == true);
    typed(&mut tools, small);
    tools.wait_until("(document.body.dataset.problem ?? '') === ''");

    // Export: the page's MP4 is the service's render of the editor's scene.
    let exported = tools.eval("playground.export('mp4')");
    let exported = base64::engine::general_purpose::STANDARD
        .decode(exported.as_str().unwrap())
        .unwrap();
    assert_eq!(&exported[4..8], b"ftyp", "an MP4");
    let direct = ureq::Agent::config_builder()
        .http_status_as_error(false)
        .build()
        .new_agent()
        .post(format!("{base}/v1/render?format=mp4"))
        .header("Content-Type", "application/toml")
        .send(small)
        .unwrap()
        .body_mut()
        .with_config()
        .limit(64 << 20)
        .read_to_vec()
        .unwrap();
    assert!(
        exported == direct,
        "the page's export differs from the service's render"
    );
    // And it decodes: H.264 at the scene's size, every sample a picture.
    let mut reader = mp4::Mp4Reader::read_header(
        std::io::Cursor::new(exported.clone()),
        exported.len() as u64,
    )
    .unwrap();
    let (&id, track) = reader.tracks().iter().next().unwrap();
    assert_eq!(track.media_type().unwrap(), mp4::MediaType::H264);
    assert_eq!((track.width(), track.height()), (320, 180));
    let samples = track.sample_count();
    let start_code = |nal: &[u8], out: &mut Vec<u8>| {
        out.extend_from_slice(&[0, 0, 0, 1]);
        out.extend_from_slice(nal);
    };
    let mut packet = Vec::new();
    start_code(track.sequence_parameter_set().unwrap(), &mut packet);
    start_code(track.picture_parameter_set().unwrap(), &mut packet);
    let mut decoder = openh264::decoder::Decoder::new().unwrap();
    let mut pictures = 0;
    for sample_id in 1..=samples {
        let sample = reader.read_sample(id, sample_id).unwrap().unwrap();
        let data = &sample.bytes[..];
        let mut at = 0;
        while at + 4 <= data.len() {
            let n = u32::from_be_bytes(data[at..at + 4].try_into().unwrap()) as usize;
            start_code(&data[at + 4..at + 4 + n], &mut packet);
            at += 4 + n;
        }
        if decoder.decode(&packet).unwrap().is_some() {
            pictures += 1;
        }
        packet.clear();
    }
    assert!(
        samples >= 6 && pictures == samples,
        "{pictures} of {samples} samples decoded"
    );
    let still = tools.eval("playground.export('png')");
    let still = base64::engine::general_purpose::STANDARD
        .decode(still.as_str().unwrap())
        .unwrap();
    assert_eq!(image::load_from_memory(&still).unwrap().width(), 320);
    assert!(
        tools.errors.is_empty(),
        "the page raised: {:?}",
        tools.errors
    );
    let _ = server.kill();
    let _ = server.wait();
}

/// A recorded motion with its samples inline makes a page like any scene: the browser's
/// viewer (the same core, in wasm) reads the samples and draws the instant asked.
#[test]
fn a_page_of_a_recorded_motion_carries_its_samples_and_draws() {
    let dir = scratch("html-recorded");
    let scene = dir.join("inline.toml");
    std::fs::write(
        &scene,
        "[body]\nhalf_extents = [0.6, 0.4, 0.15]\nmass = 1.0\n[motion]\ntype = \"recorded\"\nsamples = [[0.0, 1.0, 0.0, 0.0, 0.0], [1.0, 0.92388, 0.0, 0.0, 0.38268], [2.0, 0.70711, 0.0, 0.0, 0.70711]]\n",
    )
    .unwrap();
    let page = dir.join("inline.html");
    let (code, _, err) = rotviz(&[
        "render",
        scene.to_str().unwrap(),
        "--out",
        page.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let browser = chromium().expect("Chromium opens the page (.ci/run installs it)");
    let dom = headless(&browser, &page, "t=1.5", None);
    assert_eq!(
        attribute(&dom, "ready").as_deref(),
        Some("1"),
        "{}",
        dom.chars().take(2000).collect::<String>()
    );
    assert_eq!(attribute(&dom, "error"), None);
    assert_eq!(attribute(&dom, "t").as_deref(), Some("1.5"));
}

/// Pages of a site that share one viewer (`--viewer FILE`): the file is written once beside
/// them, each page is a few kilobytes and names it, and each draws in Chromium.
#[test]
fn pages_can_share_one_viewer_file() {
    let dir = scratch("html-shared");
    let site = dir.join("site");
    let page = |name: &str, preset: &str| {
        let out = site.join(format!("{name}.html"));
        let (code, _, err) = rotviz(&[
            "render",
            "--preset",
            preset,
            "--out",
            out.to_str().unwrap(),
            "--viewer",
            "assets/rotviz-viewer.js",
        ]);
        assert_eq!(code, 0, "{err}");
        (out, err)
    };
    let (a, said_a) = page("a", "euler-sweep");
    let shared = site.join("assets/rotviz-viewer.js");
    let written = std::fs::metadata(&shared).unwrap().modified().unwrap();
    let (b, said_b) = page("b", "gimbal-lock");
    // Written for the first page only: the second found the same file there.
    assert!(
        said_a.contains("rotviz-viewer.js (") && !said_b.contains("the viewer its pages share")
    );
    assert_eq!(
        std::fs::metadata(&shared).unwrap().modified().unwrap(),
        written
    );
    let script = std::fs::read_to_string(&shared).unwrap();
    assert!(
        script.contains("const ROTVIZ_WASM = \"") && script.contains("const ROTVIZ_FONTS = [[0, ")
    );
    for p in [&a, &b] {
        let html = std::fs::read_to_string(p).unwrap();
        assert!(html.len() < 100_000, "{} bytes", html.len());
        assert!(html.contains("<script src=\"assets/rotviz-viewer.js\"></script>"));
        assert!(!html.contains("const ROTVIZ_WASM"));
    }
    // A flag for pages only, and a file beside the page.
    for args in [
        &["--out", "x.mp4", "--viewer", "v.js"][..],
        &["--out", "-", "--format", "html", "--viewer", "v.js"][..],
    ] {
        let mut all = vec!["render", "--preset", "euler-sweep"];
        all.extend_from_slice(args);
        let (code, _, err) = rotviz(&all);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains("--viewer"), "{err}");
    }
    let browser = chromium().expect("Chromium opens the pages (.ci/run installs it)");
    for p in [&a, &b] {
        let dom = headless(&browser, p, "t=1", None);
        assert_eq!(
            attribute(&dom, "ready").as_deref(),
            Some("1"),
            "{}",
            p.display()
        );
        assert_eq!(attribute(&dom, "error"), None);
    }
}
