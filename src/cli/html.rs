//! `rotviz render SCENE --out figure.html`: the scene in one self-contained, interactive page
//! (the browser viewer, its script and the scene inlined; see `rotviz-web`).

use std::io::Write;
use std::path::{Path, PathBuf};

use super::{SceneSource, note};
use crate::{RenderRequest, Scene};

/// Writes the page (to `out`, `-` for standard output, else out/<name>.html). `refused` names
/// the `rotviz render` flags given that do not apply to a page.
pub(crate) fn write(
    source: &SceneSource,
    scene: &Scene,
    out: Option<&Path>,
    request: &RenderRequest,
    refused: &[&str],
    quiet: bool,
) -> Result<(), String> {
    let r = request;
    for (given, flag) in [
        (r.sheet.is_some(), "--sheet"),
        (r.frames.is_some(), "--frames"),
        (r.fps.is_some(), "--fps"),
        (r.size.is_some(), "--size (the page fills its window)"),
    ]
    .into_iter()
    .chain(refused.iter().map(|flag| (true, *flag)))
    {
        if given {
            return Err(format!("{flag} does not apply to an HTML page"));
        }
    }
    let text = match (&source.scene, &source.preset) {
        (Some(path), _) => {
            std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?
        }
        (None, Some(name)) => crate::presets()
            .iter()
            .find(|p| p.name == name)
            .map(|p| p.source.to_string())
            .ok_or_else(|| format!("no preset {name:?} (see `rotviz presets`)"))?,
        (None, None) => return Err("give a scene file or --preset NAME".into()),
    };
    let out = match out {
        Some(out) => out.to_path_buf(),
        None => PathBuf::from("out").join(format!("{}.html", scene.name)),
    };
    let page = page(&text, &scene.name, r.still.unwrap_or(0.0))?;
    if out.as_os_str() == "-" {
        std::io::stdout()
            .write_all(page.as_bytes())
            .map_err(|e| format!("standard output: {e}"))?;
        return Ok(());
    }
    source.refuse_overwriting(&out)?;
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    rotviz_output::write_atomically(&out, |w| w.write_all(page.as_bytes()))
        .map_err(|e| format!("{}: {e}", out.display()))?;
    if !quiet {
        note(&format!(
            "rotviz: wrote {} ({:.1} MB: the viewer and the scene, for any browser, offline)",
            out.display(),
            page.len() as f64 / 1e6
        ));
    }
    Ok(())
}

#[cfg(feature = "html")]
fn page(text: &str, name: &str, start: f64) -> Result<String, String> {
    // The page reads the scene's text alone, as the service does: what it cannot read (a
    // mesh from a file) is said here rather than in the browser.
    rotviz_web::Viewer::new(text).map_err(|e| {
        format!("the page carries the scene's text alone, and it does not stand alone: {e}")
    })?;
    Ok(rotviz_web::page(text, name, start))
}

#[cfg(not(feature = "html"))]
fn page(_: &str, _: &str, _: f64) -> Result<String, String> {
    Err(
        "this rotviz was built without the browser viewer (cargo feature `html`, on by \
         default): build it with `cargo install --path . --features html`"
            .into(),
    )
}
