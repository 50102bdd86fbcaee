//! `rotviz render SCENE --out figure.html`: the scene in one self-contained, interactive page
//! (the browser viewer, its script and the scene inlined; see `rotviz-web`).

use std::io::Write;
use std::path::{Path, PathBuf};

use super::{SceneSource, note};
use crate::{RenderRequest, Scene};

/// Where a page goes: `out` (`-` for standard output, else out/<name>.html), and the shared
/// viewer it loads instead of carrying one, relative to the page's folder.
pub(crate) struct Where<'a> {
    pub(crate) out: Option<&'a Path>,
    pub(crate) viewer: Option<&'a Path>,
}

/// Writes the page where `to` says. `refused` names the `rotviz render` flags given that do
/// not apply to a page.
pub(crate) fn write(
    source: &SceneSource,
    scene: &Scene,
    to: Where,
    request: &RenderRequest,
    refused: &[&str],
    quiet: bool,
) -> Result<(), String> {
    let (out, viewer) = (to.out, to.viewer);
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
    let start = r.still.unwrap_or(0.0);
    let page = match viewer {
        None => page(&text, &scene.name, start)?,
        Some(viewer) => {
            if out.as_os_str() == "-" {
                return Err("--viewer names a file beside the page: give --out NAME.html".into());
            }
            // The scene checked before anything is written.
            let page = shared_viewer_page(&text, &scene.name, start, viewer)?;
            let folder = out.parent().unwrap_or(Path::new(""));
            write_shared_viewer(&folder.join(viewer), quiet)?;
            page
        }
    };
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
        let what = match viewer {
            None => format!(
                "{:.1} MB: the viewer and the scene, for any browser, offline",
                page.len() as f64 / 1e6
            ),
            Some(v) => format!(
                "{:.0} KB: the scene, drawn by the viewer in {}",
                page.len() as f64 / 1e3,
                v.display()
            ),
        };
        note(&format!("rotviz: wrote {} ({what})", out.display()));
    }
    Ok(())
}

/// Writes the shared viewer at `path` unless the same file is there already (every page of a
/// site names the one file).
#[cfg(feature = "html")]
fn write_shared_viewer(path: &Path, quiet: bool) -> Result<(), String> {
    let script = rotviz_web::shared_viewer();
    if std::fs::read(path).is_ok_and(|held| held == script.as_bytes()) {
        return Ok(());
    }
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    rotviz_output::write_atomically(path, |w| w.write_all(script.as_bytes()))
        .map_err(|e| format!("{}: {e}", path.display()))?;
    if !quiet {
        note(&format!(
            "rotviz: wrote {} ({:.1} MB: the viewer its pages share)",
            path.display(),
            script.len() as f64 / 1e6
        ));
    }
    Ok(())
}

#[cfg(feature = "html")]
fn shared_viewer_page(text: &str, name: &str, start: f64, viewer: &Path) -> Result<String, String> {
    stands_alone(text)?;
    // A URL: forward slashes whatever the system's separator.
    let src: Vec<String> = viewer
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    Ok(rotviz_web::page_with_shared_viewer(
        text,
        name,
        start,
        &src.join("/"),
    ))
}

#[cfg(not(feature = "html"))]
fn write_shared_viewer(_: &Path, _: bool) -> Result<(), String> {
    page("", "", 0.0).map(|_| ())
}

#[cfg(not(feature = "html"))]
fn shared_viewer_page(_: &str, _: &str, _: f64, _: &Path) -> Result<String, String> {
    page("", "", 0.0)
}

#[cfg(feature = "html")]
fn page(text: &str, name: &str, start: f64) -> Result<String, String> {
    stands_alone(text)?;
    Ok(rotviz_web::page(text, name, start))
}

/// The page reads the scene's text alone, as the service does: what it cannot read (a mesh
/// from a file) is said here rather than in the browser.
#[cfg(feature = "html")]
fn stands_alone(text: &str) -> Result<(), String> {
    rotviz_web::Viewer::new(text).map(|_| ()).map_err(|e| {
        format!("the page carries the scene's text alone, and it does not stand alone: {e}")
    })
}

#[cfg(not(feature = "html"))]
fn page(_: &str, _: &str, _: f64) -> Result<String, String> {
    Err(
        "this rotviz was built without the browser viewer (cargo feature `html`, on by \
         default): build it with `cargo install --path . --features html`"
            .into(),
    )
}
