//! The CPU backend (the vector drawing filled by tiny-skia) against the wgpu renderer on the
//! default adapter: every golden case drawn by both at 1280×720, where a lecturer looks at
//! them, must agree to a mean FLIP error of 0.01; the CPU's bytes are the same run after run
//! and thread after thread; the command line draws with it.
//!
//! On a failure both images and the three-panel diff go to `target/cpu-diffs/`.

use std::path::Path;
use std::process::Command;

use image::RgbaImage;
use rotviz_diff::{Tolerance, compare, diff_image};

use crate::common::golden_cases::{cases, frame_of};
use crate::common::scratch;

const SIZE: [u32; 2] = [1280, 720];

fn rgba(image: rotviz_core::image::Image) -> RgbaImage {
    RgbaImage::from_raw(image.width, image.height, image.pixels).unwrap()
}

/// Measured at 1280×720 (lavapipe): FLIP mean 0.001–0.006 for the figures of lines and flat
/// faces. What differs is how an edge is covered (tiny-skia's analytic coverage against the
/// GPU's per-fragment distance), that the GPU blends translucent lines (the hidden, faded
/// ones) in linear light and tiny-skia in sRGB, and glyphs (swash's hinted masks against
/// usvg's outlines). Curved surfaces are shaded smoothly by the GPU and in one tone here.
const FLIP_MEAN: f64 = 0.01;

#[test]
fn every_golden_case_drawn_on_the_cpu_matches_the_gpu_drawing() {
    let mut gpu = rotviz_raster::Renderer::new(rotviz_raster::Backend::from_env().unwrap(), None)
        .expect("an adapter (these tests never skip)");
    let mut cpu = rotviz_cpu::Renderer::new();
    let tolerance = Tolerance {
        flip_mean: FLIP_MEAN,
        // The mean is the criterion; anti-aliased edges may differ pixel by pixel.
        flip_pixels: Some(u64::MAX),
        ..Tolerance::default()
    };
    let (mut failures, mut means) = (Vec::new(), Vec::new());
    for case in cases() {
        let (frame, _, _) = frame_of(&case);
        let expected = rgba(gpu.render(&frame, SIZE[0], SIZE[1]).unwrap());
        let actual = rgba(cpu.render(&frame, SIZE[0], SIZE[1]));
        let c = compare(&expected, &actual, &tolerance);
        means.push((c.metrics.flip_mean, case.name));
        if !c.metrics.passed || std::env::var_os("ROTVIZ_CPU_DUMP").is_some() {
            let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/cpu-diffs");
            std::fs::create_dir_all(&dir).unwrap();
            actual
                .save(dir.join(format!("{}-cpu.png", case.name)))
                .unwrap();
            expected
                .save(dir.join(format!("{}-gpu.png", case.name)))
                .unwrap();
            diff_image(&expected, &actual, &c)
                .save(dir.join(format!("{}-diff.png", case.name)))
                .unwrap();
        }
        if !c.metrics.passed {
            failures.push(format!(
                "{}: FLIP mean {:.4}",
                case.name, c.metrics.flip_mean
            ));
        }
    }
    means.sort_by(|a, b| a.0.total_cmp(&b.0));
    eprintln!(
        "CPU against GPU, FLIP mean over {} cases: {:.4} ({}) to {:.4} ({}), median {:.4}",
        means.len(),
        means[0].0,
        means[0].1,
        means[means.len() - 1].0,
        means[means.len() - 1].1,
        means[means.len() / 2].0
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Every preset in every theme, halfway through its motion (640×360: the whole product is 51
/// figures), to the same bound: the golden cases above hold the themes on the sweep only.
/// Measured (lavapipe): worst FLIP mean 0.0051 (the Poinsot construction, light).
#[test]
fn every_preset_in_every_theme_drawn_on_the_cpu_matches_the_gpu_drawing() {
    use rotviz_core::scene::Theme;
    let mut gpu = rotviz_raster::Renderer::new(rotviz_raster::Backend::from_env().unwrap(), None)
        .expect("an adapter (these tests never skip)");
    let mut cpu = rotviz_cpu::Renderer::new();
    let tolerance = Tolerance {
        flip_mean: FLIP_MEAN,
        flip_pixels: Some(u64::MAX),
        ..Tolerance::default()
    };
    let (mut failures, mut worst) = (Vec::new(), (0.0, String::new()));
    for preset in rotviz_core::scene::presets() {
        for theme in [Theme::Light, Theme::Dark, Theme::Print] {
            let mut scene = rotviz_core::scene::preset(preset.name).unwrap();
            scene.figure.style.theme = theme;
            scene.figure.background = theme.background();
            let motion = scene.build_motion().unwrap();
            let figure = rotviz_core::figure::Figure::new(&scene, &motion);
            let frame = figure.frame(&motion, scene.duration / 2.0);
            let expected = rgba(gpu.render(&frame, 640, 360).unwrap());
            let actual = rgba(cpu.render(&frame, 640, 360));
            let m = compare(&expected, &actual, &tolerance).metrics;
            let name = format!("{} {theme:?}", preset.name);
            if m.flip_mean > worst.0 {
                worst = (m.flip_mean, name.clone());
            }
            if !m.passed {
                failures.push(format!("{name}: FLIP mean {:.4}", m.flip_mean));
            }
        }
    }
    eprintln!(
        "CPU against GPU, every preset and theme: worst FLIP mean {:.4} ({})",
        worst.0, worst.1
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_cpu_draws_the_same_bytes_again_and_on_another_thread() {
    let all = cases();
    let frames: Vec<_> = all.iter().map(|c| frame_of(c).0).collect();
    let draw_all = || {
        let mut cpu = rotviz_cpu::Renderer::new();
        frames
            .iter()
            .map(|f| cpu.render(f, 640, 360).pixels)
            .collect::<Vec<_>>()
    };
    let here = draw_all();
    let there = std::thread::scope(|s| s.spawn(draw_all).join().unwrap());
    for ((case, a), b) in all.iter().zip(&here).zip(&there) {
        assert!(a == b, "{}: two drawings differ", case.name);
    }
}

#[test]
fn the_command_line_draws_on_the_cpu_and_says_so() {
    let dir = scratch("cpu-sequence");
    let run = |backend_flag: bool, out: &Path| {
        let mut command = Command::new(env!("CARGO_BIN_EXE_rotviz"));
        command.args([
            "render",
            "--preset",
            "euler-sweep",
            "--frames",
            "40",
            "--quiet",
        ]);
        if backend_flag {
            command.args(["--backend", "cpu"]);
        } else {
            command.env("ROTVIZ_BACKEND", "cpu");
        }
        // No graphics adapter can open: the CPU needs none.
        let status = command
            .arg("--out")
            .arg(out)
            .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
            .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
            .env("LIBGL_DRIVERS_PATH", "/nonexistent")
            .status()
            .unwrap();
        assert!(status.success());
        let manifest: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("manifest.json")).unwrap()).unwrap();
        manifest
    };
    let by_flag = run(true, &dir.join("flag"));
    let by_env = run(false, &dir.join("env"));
    assert_eq!(by_flag["backend"], "cpu", "{by_flag}");
    assert!(
        by_flag["adapter"].as_str().unwrap().contains("tiny-skia"),
        "{by_flag}"
    );
    // Drawn on two threads (40 frames is past the second drawer's threshold) and in order
    // alike: frame by frame the same bytes.
    assert_eq!(by_flag["frames"], by_env["frames"]);
    let frame = image::open(dir.join("flag/frame_00020.png"))
        .unwrap()
        .to_rgba8();
    assert_eq!(frame.dimensions(), (1280, 720));

    let out = Command::new(env!("CARGO_BIN_EXE_rotviz"))
        .args(["render", "--preset", "euler-sweep", "--backend", "tpu"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("auto, vulkan, gl or cpu"), "{stderr}");
}
