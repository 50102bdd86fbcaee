//! Golden images: every preset at characteristic frames and focused cases, rendered to memory
//! and compared with `tests/golden/<case>.png` by the same code as `rotviz diff`.
//!
//! On a failure the actual image, the three-panel diff and the metrics go to
//! `target/golden-diffs/<case>-<backend>-*`. Bless intended changes with
//! `ROTVIZ_BLESS=1 cargo test --test tests -- golden::` (rewrites failing references) or
//! `ROTVIZ_BLESS=force` (all). A missing reference fails; it is made only when blessing, and
//! never under `CI=true`. Without an adapter the tests fail; they never skip.

use std::path::{Path, PathBuf};

use image::RgbaImage;
use rotviz_core::figure::{Figure, Frame};
use rotviz_core::scene::Scene;
use rotviz_diff::{Tolerance, compare, diff_image};
use rotviz_raster::{Backend, Renderer};

use crate::common::golden_cases::{Case, SIZE, SWEEP, Source, cases, frame_of};

fn renderer(backend: Backend) -> Renderer {
    Renderer::new(backend, None).unwrap_or_else(|e| {
        panic!("golden tests need a graphics adapter ({backend:?}): {e}. They are never skipped.")
    })
}

fn draw(renderer: &mut Renderer, frame: &Frame) -> RgbaImage {
    let image = renderer.render(frame, SIZE[0], SIZE[1]).unwrap();
    RgbaImage::from_raw(image.width, image.height, image.pixels).unwrap()
}

/// Writes a reference whole, through a temporary file and a rename, so that a test reading the
/// references meanwhile (`references_are_small`) never sees one half written.
fn bless(image: &RgbaImage, reference: &Path) {
    let partial = reference.with_extension("png.partial");
    image
        .save_with_format(&partial, image::ImageFormat::Png)
        .unwrap();
    std::fs::rename(&partial, reference).unwrap();
}

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

fn diffs_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("target/golden-diffs")
}

#[derive(PartialEq)]
enum Bless {
    No,
    Failing,
    All,
}

fn bless_mode() -> Bless {
    let ci = std::env::var("CI").is_ok_and(|v| v == "true" || v == "1");
    let mode = parse_bless(&std::env::var("ROTVIZ_BLESS").unwrap_or_default());
    if ci && mode != Bless::No {
        panic!(
            "ROTVIZ_BLESS is refused under CI=true: references are blessed by a person, not by CI"
        );
    }
    mode
}

/// `1`/`true`/`yes` bless failing references, `force` all of them, empty/`0`/`false`/`no` none;
/// anything else is a mistake to be told about, not a reason to bless.
fn parse_bless(value: &str) -> Bless {
    match value.to_ascii_lowercase().as_str() {
        "force" => Bless::All,
        "1" | "true" | "yes" => Bless::Failing,
        "" | "0" | "false" | "no" => Bless::No,
        other => panic!("ROTVIZ_BLESS={other:?}: use 1 (bless failing references), force, or 0"),
    }
}

#[test]
fn bless_switch_says_no_when_it_means_no() {
    assert!(parse_bless("false") == Bless::No);
    assert!(parse_bless("0") == Bless::No);
    assert!(parse_bless("") == Bless::No);
    assert!(parse_bless("TRUE") == Bless::Failing);
    assert!(parse_bless("force") == Bless::All);
    assert!(std::panic::catch_unwind(|| parse_bless("maybe")).is_err());
}

#[test]
fn golden_images() {
    let mode = bless_mode();
    let mut r = renderer(Backend::from_env().unwrap());
    let backend = r.backend_name();
    let mut failures = Vec::new();
    for case in cases() {
        let (frame, _, _) = frame_of(&case);
        let actual = draw(&mut r, &frame);
        let reference = golden_dir().join(format!("{}.png", case.name));
        if mode == Bless::All {
            bless(&actual, &reference);
            continue;
        }
        let expected = match image::open(&reference) {
            Ok(img) => img.to_rgba8(),
            Err(_) if mode == Bless::Failing => {
                bless(&actual, &reference);
                continue;
            }
            Err(e) => {
                failures.push(format!(
                    "{}: no reference at {} ({e}); make it with ROTVIZ_BLESS=1 cargo test --test tests -- golden::, then look at it",
                    case.name,
                    reference.display()
                ));
                continue;
            }
        };
        let comparison = compare(&expected, &actual, &Tolerance::default());
        if comparison.metrics.passed {
            continue;
        }
        if mode == Bless::Failing {
            bless(&actual, &reference);
            continue;
        }
        std::fs::create_dir_all(diffs_dir()).unwrap();
        let named = |what: &str| diffs_dir().join(format!("{}-{backend}-{what}", case.name));
        actual.save(named("actual.png")).unwrap();
        diff_image(&expected, &actual, &comparison)
            .save(named("diff.png"))
            .unwrap();
        let metrics = serde_json::json!({ "case": case.name, "adapter": r.adapter_description(), "metrics": comparison.metrics });
        std::fs::write(named("metrics.json"), metrics.to_string()).unwrap();
        failures.push(format!(
            "{}: {} on {}. Inspect {} (expected | FLIP error | actual); if the change is intended, \
             bless with ROTVIZ_BLESS=1 cargo test --test tests -- golden::",
            case.name,
            comparison.metrics.reason.as_deref().unwrap_or("differs"),
            r.adapter_description(),
            named("diff.png").display()
        ));
    }
    assert!(
        failures.is_empty(),
        "{} golden image(s) differ:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The references stay small (they live in the repository).
#[test]
fn references_are_small() {
    let mut total = 0;
    for case in cases() {
        let path = golden_dir().join(format!("{}.png", case.name));
        let meta = std::fs::metadata(&path)
            .unwrap_or_else(|e| panic!("{}: no reference ({e})", path.display()));
        assert!(
            meta.len() > 1000,
            "{} is too small to be a figure",
            path.display()
        );
        total += meta.len();
    }
    assert!(total < 1024 * 1024, "golden images take {total} bytes");
}

/// The tolerance must bite: a 1° change of θ, a missing label, a changed colour and a lost dash
/// all fail the comparison that the golden suite uses.
#[test]
fn perturbed_renders_fail_the_comparison() {
    let mut r = renderer(Backend::from_env().unwrap());
    let base_case = Case {
        name: "perturb",
        scene: Source::Preset("euler-sweep"),
        t: 3.99,
    };
    let (frame, _, _) = frame_of(&base_case);
    let base = draw(&mut r, &frame);
    let tolerance = Tolerance::default();
    // Itself: identical.
    assert!(
        compare(&base, &draw(&mut r, &frame), &tolerance)
            .metrics
            .passed
    );

    let mut perturbed: Vec<(&str, Frame)> = Vec::new();
    // θ one degree more.
    let tilted = SWEEP.replace("[60.0, 40.0, 75.0]", "[60.0, 41.0, 75.0]");
    let scene = {
        let mut s = Scene::parse(&tilted, "t", "t").unwrap();
        s.output.size = SIZE;
        s
    };
    let motion = scene.build_motion().unwrap();
    perturbed.push(("θ + 1°", Figure::new(&scene, &motion).frame(&motion, 3.99)));
    // A label removed.
    let mut f = frame.clone();
    let before = f.labels.len();
    f.labels.retain(|l| l.text != "θ");
    assert_eq!(f.labels.len(), before - 1);
    perturbed.push(("label θ removed", f));
    // A colour changed: the body x′ axis drawn in the y′ hue.
    let mut f = frame.clone();
    let x_body = f
        .lines
        .iter_mut()
        .find(|l| l.arrow.is_some() && l.width > 3.0)
        .unwrap();
    x_body.color = rotviz_core::figure::Color([0.0, 0.620, 0.451, 1.0]);
    perturbed.push(("x′ colour changed", f));
    // A lost dash: the line of nodes drawn solid.
    let mut f = frame.clone();
    let nodes = f.lines.iter_mut().find(|l| l.dash.is_some()).unwrap();
    nodes.dash = None;
    perturbed.push(("line of nodes not dashed", f));

    for (what, frame) in perturbed {
        let m = compare(&base, &draw(&mut r, &frame), &tolerance).metrics;
        println!(
            "{what}: FLIP mean {:.5}, max {:.3}, {} px over {}",
            m.flip_mean, m.flip_max, m.flip_pixels_over_level, tolerance.flip_level
        );

        assert!(!m.passed, "{what} passed the tolerance: {m:?}");
    }
}

/// llvmpipe (GL) and lavapipe (Vulkan) both pass against each other with the default tolerance.
/// It needs both drivers, which a fresh machine lacks until `.ci/run` installs lavapipe; CI runs
/// it explicitly (`cargo test --test tests -- --ignored golden::`), and it fails if either is missing.
#[test]
#[ignore = "needs both llvmpipe (GL) and lavapipe (Vulkan); .ci/run installs them and runs it"]
fn software_backends_agree_within_tolerance() {
    let mut gl = renderer(Backend::Gl);
    let mut vk = renderer(Backend::Vulkan);
    let mut worst = (0.0f64, 0u64, 0u8);
    for case in cases() {
        let (frame, _, _) = frame_of(&case);
        let m = compare(
            &draw(&mut gl, &frame),
            &draw(&mut vk, &frame),
            &Tolerance::default(),
        )
        .metrics;
        worst = (
            worst.0.max(m.flip_mean),
            worst.1.max(m.flip_pixels_over_level),
            worst.2.max(m.max_channel_difference),
        );
        assert!(
            m.passed,
            "{} differs between {} and {}: {m:?}",
            case.name,
            gl.adapter_description(),
            vk.adapter_description()
        );
    }
    println!(
        "GL vs Vulkan: worst FLIP mean {:.6}, worst pixels over level {}, largest channel difference {}",
        worst.0, worst.1, worst.2
    );
}
