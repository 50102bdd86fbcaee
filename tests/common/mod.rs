//! Helpers shared by the command-line tests.
#![allow(dead_code)] // each area uses its own subset

pub mod golden_cases;

use std::path::PathBuf;
use std::process::Command;

/// Runs the `rotviz` binary: (exit code, stdout, stderr).
pub fn rotviz(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rotviz"))
        .args(args)
        .output()
        .expect("rotviz runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).expect("utf-8 stdout"),
        String::from_utf8(out.stderr).expect("utf-8 stderr"),
    )
}

/// A fresh, empty temporary folder named for the test and this process.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rotviz-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temporary folder");
    dir
}

/// The MediaBox of a one-page PDF: [x0, y0, x1, y1] in points.
pub fn pdf_media_box(pdf: &lopdf::Document) -> Vec<f32> {
    let boxes = pdf_media_boxes(pdf);
    assert_eq!(boxes.len(), 1, "one page");
    boxes.into_iter().next().unwrap()
}

/// Every page's MediaBox, in page order: [x0, y0, x1, y1] in points.
pub fn pdf_media_boxes(pdf: &lopdf::Document) -> Vec<Vec<f32>> {
    pdf.get_pages()
        .values()
        .map(|&id| {
            let page = pdf.get_dictionary(id).unwrap();
            page.get(b"MediaBox")
                .unwrap()
                .as_array()
                .unwrap()
                .iter()
                .map(|n| n.as_float().unwrap())
                .collect()
        })
        .collect()
}

/// The still at `t` of `size` pixels, planned as any front plans it and drawn by `adapter`.
pub fn still_image(
    pipeline: &rotviz::Pipeline,
    t: f64,
    size: [u32; 2],
    adapter: &mut rotviz::Adapter,
) -> Result<rotviz::Image, String> {
    let request = rotviz::RenderRequest {
        still: Some(t),
        size: Some(size),
        ..Default::default()
    };
    let plan = pipeline
        .plan(&request, Some(rotviz::Format::Png))
        .map_err(|e| e.to_string())?;
    pipeline.image(&plan, adapter).map_err(|e| e.to_string())
}
