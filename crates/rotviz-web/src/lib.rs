//! rotviz in the browser. [`Viewer`] is what the page runs: the core's figure of an instant,
//! seen from any azimuth, elevation and zoom, drawn by the vector backend as SVG (labels laid
//! out by the same code as the CLI's, math labels as paths). Compiled to WebAssembly it is the
//! viewer inside `rotviz render --out figure.html`; [`page`] writes that one file: the viewer
//! (the committed `dist/rotviz-viewer.wasm`, rebuilt by `tools/build-viewer.sh` and checked by
//! CI byte for byte), its script and the scene, all inlined, opened from `file://` with no
//! network.
//!
//! Why SVG rather than wgpu in the page: headless Chromium offers WebGL2 through SwiftShader
//! and may offer no WebGPU; the vector backend needs neither, draws hidden lines exactly, and
//! is the backend already held to the raster one's images (`tests/vector.rs`), so a page
//! matches the CLI's stills on any machine. The page says which it used (`rotviz.backend`).

#![deny(missing_docs)]

use rotviz_core::dynamics::Motion;
use rotviz_core::figure::Figure;
#[cfg(not(target_arch = "wasm32"))]
use rotviz_core::figure::Typeface;
use rotviz_core::scene::Scene;

#[cfg(target_arch = "wasm32")]
mod exports;

/// A scene, its motion and its figure, as the page shows them.
pub struct Viewer {
    scene: Scene,
    motion: Motion,
    /// The figure at the page's size, from the scene's own view.
    figure: Figure,
    size: [u32; 2],
}

impl Viewer {
    /// The scene from its TOML (as `rotviz render` reads a file): its error at its line and
    /// column otherwise.
    pub fn new(toml: &str) -> Result<Viewer, String> {
        let scene = Scene::parse(toml, "scene", "scene").map_err(|e| e.to_string())?;
        let motion = scene.build_motion().map_err(|e| e.to_string())?;
        let size = scene.output.size;
        let figure = Figure::sized(&scene, &motion, size);
        Ok(Viewer {
            scene,
            motion,
            figure,
            size,
        })
    }

    /// The motion's duration, seconds.
    pub fn duration(&self) -> f64 {
        self.scene.duration
    }

    /// The scene's frames per second.
    pub fn fps(&self) -> f64 {
        self.scene.output.fps
    }

    /// The scene's own azimuth and elevation (degrees).
    pub fn home_view(&self) -> (f64, f64) {
        self.figure.view_angles()
    }

    /// The scene's image size, which the page's aspect starts from.
    pub fn scene_size(&self) -> [u32; 2] {
        self.scene.output.size
    }

    /// The figure at `t` seen from `azimuth`, `elevation` (degrees) at `zoom`, as an SVG
    /// document `width`×`height` pixels.
    pub fn svg(
        &mut self,
        t: f64,
        azimuth: f64,
        elevation: f64,
        zoom: f64,
        size: [u32; 2],
    ) -> String {
        let size = size.map(|v| v.clamp(16, 8192));
        if size != self.size {
            self.figure = Figure::sized(&self.scene, &self.motion, size);
            self.size = size;
        }
        let t = t.clamp(0.0, self.scene.duration);
        let frame = self
            .figure
            .seen_from(azimuth, elevation, zoom)
            .frame(&self.motion, t);
        rotviz_vector::frame_svg(&frame, size[0], size[1])
    }

    /// The instant as the CLI's captions say it: t, and φ θ ψ for motions given by them.
    pub fn caption(&self, t: f64) -> String {
        self.figure
            .instant_caption(&self.motion, t.clamp(0.0, self.scene.duration))
    }
}

/// The committed viewer: the crate built for wasm32 by `tools/build-viewer.sh` (not in the
/// viewer itself, which would then carry its own last build).
#[cfg(not(target_arch = "wasm32"))]
pub const VIEWER_WASM: &[u8] = include_bytes!("../dist/rotviz-viewer.wasm");
#[cfg(not(target_arch = "wasm32"))]
const TEMPLATE: &str = include_str!("../assets/viewer.html");
/// The viewer's script (the page inlines it; `rotviz serve` serves it to the playground).
#[cfg(not(target_arch = "wasm32"))]
pub const VIEWER_JS: &str = include_str!("../assets/viewer.js");
#[cfg(not(target_arch = "wasm32"))]
const SCRIPT: &str = VIEWER_JS;
/// The viewer's elements and their style, which both pages hold (`{{viewer}}`).
#[cfg(not(target_arch = "wasm32"))]
const VIEWER_PARTS: &str = include_str!("../assets/viewer-parts.html");
#[cfg(not(target_arch = "wasm32"))]
const PLAYGROUND: &str = include_str!("../assets/playground.html");

/// `template` with the viewer's elements in it, the figure described by `label`.
#[cfg(not(target_arch = "wasm32"))]
fn with_viewer(template: &str, label: &str) -> String {
    template.replace(
        "{{viewer}}",
        &VIEWER_PARTS.replace("{{figure_label}}", label),
    )
}

/// `rotviz serve`'s page at `/`: a preset picker, a TOML editor, the viewer updating as you
/// type (in the page), errors at their line and column, exports through `POST /v1/render`.
#[cfg(not(target_arch = "wasm32"))]
pub fn playground_html() -> &'static str {
    static PAGE: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    PAGE.get_or_init(|| with_viewer(PLAYGROUND, "the scene"))
}

/// The committed viewer and the font files of `faces` one after another, deflated as one
/// stream (zlib; the page inflates it with the browser's `DecompressionStream`, once: a second
/// stream to wait for gave headless Chromium's virtual time room to run out first), in
/// base64, with each part's length. Made once a process for each set of faces.
#[cfg(not(target_arch = "wasm32"))]
fn deflated_parts(faces: &[Typeface]) -> &'static (String, Vec<usize>) {
    use base64::Engine;
    static PACKS: [std::sync::OnceLock<(String, Vec<usize>)>; 8] =
        [const { std::sync::OnceLock::new() }; 8];
    let set = faces.iter().fold(0, |m, f| m | (1 << f.index()));
    PACKS[set].get_or_init(|| {
        let mut joined = VIEWER_WASM.to_vec();
        let mut lengths = vec![VIEWER_WASM.len()];
        for face in faces {
            joined.extend_from_slice(face.data());
            lengths.push(face.data().len());
        }
        let deflated = miniz_oxide::deflate::compress_to_vec_zlib(&joined, 6);
        (
            base64::engine::general_purpose::STANDARD.encode(deflated),
            lengths,
        )
    })
}

/// The typefaces a page's scene can show: DejaVu Sans (the controls' fallback and the default),
/// the scene's own face, and the math face where the scene writes math (`$`) or is set in it.
/// A scene that does not read carries every face (the viewer shows its error either way).
#[cfg(not(target_arch = "wasm32"))]
fn page_faces(toml: &str) -> Vec<Typeface> {
    let Ok(scene) = Scene::parse(toml, "scene", "scene") else {
        return Typeface::ALL.to_vec();
    };
    let own = scene.figure.typeface;
    Typeface::ALL
        .into_iter()
        .filter(|&f| f == Typeface::Sans || f == own || (f == Typeface::Tex && toml.contains('$')))
        .collect()
}

/// The one-file page for a scene given as TOML (`title` names it), opening at time `start`
/// (the URL fragment's `t` wins): the viewer, its script, the fonts its scene can show and the
/// scene inlined (base64), nothing fetched.
#[cfg(not(target_arch = "wasm32"))]
pub fn page(toml: &str, title: &str, start: f64) -> String {
    let module = format!("<script>\n{}</script>", module_constants(&page_faces(toml)));
    filled_page(toml, title, start, &module)
}

/// The viewer shared by many pages (`rotviz render --out a.html --viewer FILE`): a script
/// that holds the module and every typeface, deflated as one stream, for pages that name it
/// instead of carrying their own. A site caches it once.
#[cfg(not(target_arch = "wasm32"))]
pub fn shared_viewer() -> String {
    module_constants(&Typeface::ALL)
}

/// The page of [`page`] that loads the viewer from `viewer_src` (a URL relative to the page,
/// written with [`shared_viewer`]) instead of carrying it: a few kilobytes a page.
#[cfg(not(target_arch = "wasm32"))]
pub fn page_with_shared_viewer(toml: &str, title: &str, start: f64, viewer_src: &str) -> String {
    let module = format!(
        "<script src=\"{}\"></script>",
        rotviz_core::text::escape_xml(viewer_src)
    );
    filled_page(toml, title, start, &module)
}

/// The script constants that carry the viewer's module and the font files of `faces`:
/// `ROTVIZ_WASM`, one deflated stream in base64, with the module's length and each face's.
#[cfg(not(target_arch = "wasm32"))]
fn module_constants(faces: &[Typeface]) -> String {
    let (deflated, lengths) = deflated_parts(faces);
    let fonts: Vec<String> = faces
        .iter()
        .zip(&lengths[1..])
        .map(|(f, n)| format!("[{}, {n}]", f.index()))
        .collect();
    format!(
        "// The viewer's module, then the font files of ROTVIZ_FONTS ([face, length] pairs),\n\
         // deflated as one stream.\n\
         const ROTVIZ_WASM = \"{deflated}\";\nconst ROTVIZ_WASM_LENGTH = {};\n\
         const ROTVIZ_FONTS = [{}];\n",
        lengths[0],
        fonts.join(", ")
    )
}

/// The page template with the viewer's elements, its script, `module` (the viewer's script
/// element), the scene and its start filled in.
#[cfg(not(target_arch = "wasm32"))]
fn filled_page(toml: &str, title: &str, start: f64, module: &str) -> String {
    use base64::Engine;
    let b64 = base64::engine::general_purpose::STANDARD;
    // The title last: nothing it holds is read as a placeholder.
    with_viewer(TEMPLATE, "{{title}}")
        .replace("{{script}}", SCRIPT)
        .replace("{{module}}", module)
        .replace("{{scene}}", &b64.encode(toml.as_bytes()))
        .replace(
            "{{start}}",
            &format!("{}", if start.is_finite() { start } else { 0.0 }),
        )
        .replace("{{title}}", &rotviz_core::text::escape_xml(title))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sweep preset's text, as the page would carry it.
    static SWEEP: std::sync::LazyLock<&str> = std::sync::LazyLock::new(|| {
        rotviz_core::scene::presets()
            .iter()
            .find(|p| p.name == "euler-sweep")
            .expect("the sweep preset")
            .source
    });

    #[test]
    fn the_viewer_draws_the_figure_from_the_view_it_is_given() {
        let mut v = Viewer::new(&SWEEP).unwrap();
        assert_eq!(v.home_view(), (38.0, 25.0));
        let home = v.svg(3.0, 38.0, 25.0, 1.0, [1280, 720]);
        assert!(
            home.contains("<svg") && home.contains("width=\"1280\""),
            "{}",
            &home[..200]
        );
        // The scene's own view is the CLI's figure at that instant.
        let scene = Scene::parse(&SWEEP, "scene", "scene").unwrap();
        let motion = scene.build_motion().unwrap();
        let cli = Figure::sized(&scene, &motion, [1280, 720]).frame(&motion, 3.0);
        assert_eq!(home, rotviz_vector::frame_svg(&cli, 1280, 720));
        assert_ne!(home, v.svg(3.0, 120.0, 25.0, 1.0, [1280, 720]));
        assert_ne!(home, v.svg(3.0, 38.0, 25.0, 2.0, [1280, 720]));
        assert!(
            v.svg(3.0, 38.0, 25.0, 1.0, [640, 480])
                .contains("height=\"480\"")
        );
        assert!(
            v.caption(3.0).starts_with("t = 3.00 s   φ 60.0°"),
            "{}",
            v.caption(3.0)
        );
    }

    #[test]
    fn a_page_carries_the_faces_its_scene_can_show() {
        let faces = |toml: &str| page_faces(toml);
        assert_eq!(faces(&SWEEP), [Typeface::Sans]);
        let serif = format!("{}\nfont = \"serif\"\n", *SWEEP);
        assert_eq!(faces(&serif), [Typeface::Sans, Typeface::Serif]);
        let tex = format!("{}\nfont = \"tex\"\n", *SWEEP);
        assert_eq!(faces(&tex), [Typeface::Sans, Typeface::Tex]);
        let math = format!(
            "{}\n[[figure.text]]\ntext = \"$\\\\omega$\"\nposition = [10.0, 10.0]\n",
            *SWEEP
        );
        assert_eq!(faces(&math), [Typeface::Sans, Typeface::Tex]);
        assert_eq!(faces("not a scene"), Typeface::ALL);
        // Each carried as its file, after the viewer, in one deflated stream.
        let page = page(&math, "math", 0.0);
        let (deflated, lengths) = deflated_parts(&[Typeface::Sans, Typeface::Tex]);
        assert!(page.contains(deflated.as_str()));
        let sizes = [Typeface::Sans, Typeface::Tex].map(|f| f.data().len());
        assert!(page.contains(&format!("[[0, {}], [2, {}]]", sizes[0], sizes[1])));
        assert_eq!(lengths[0], VIEWER_WASM.len());
        assert!(page.len() < 2_300_000, "{} bytes", page.len());
    }

    #[test]
    fn a_page_can_name_a_shared_viewer_instead_of_carrying_it() {
        let page = page_with_shared_viewer(&SWEEP, "sweep", 1.5, "../assets/rotviz-viewer.js");
        assert!(page.contains("<script src=\"../assets/rotviz-viewer.js\"></script>"));
        assert!(
            !page.contains("const ROTVIZ_WASM") && !page.contains("{{"),
            "{}",
            &page[..400]
        );
        assert!(page.contains("const ROTVIZ_START = 1.5;") && page.len() < 100_000);
        let shared = shared_viewer();
        let (deflated, lengths) = deflated_parts(&Typeface::ALL);
        assert!(shared.contains(deflated.as_str()));
        assert!(shared.contains(&format!("const ROTVIZ_WASM_LENGTH = {};", lengths[0])));
        let sizes = Typeface::ALL.map(|f| f.data().len());
        let fonts = format!("[[0, {}], [1, {}], [2, {}]]", sizes[0], sizes[1], sizes[2]);
        assert!(shared.contains(&fonts));
    }

    #[test]
    fn a_broken_scene_is_its_error_at_its_line() {
        let e = Viewer::new(&SWEEP.replace("duration = 4.0", "duration = -4.0"))
            .err()
            .expect("refused");
        assert!(e.starts_with("scene:") && e.contains("duration"), "{e}");
    }

    #[test]
    fn the_page_holds_the_scene_and_the_start() {
        use base64::Engine;
        let page = page(&SWEEP, "a <sweep>", 2.5);
        assert!(page.contains("a &lt;sweep&gt; — rotviz"));
        assert!(page.contains("const ROTVIZ_START = 2.5;"));
        let b64 = base64::engine::general_purpose::STANDARD.encode(*SWEEP);
        assert!(page.contains(&format!("const ROTVIZ_SCENE = \"{b64}\"")));
        assert!(!page.contains("{{"), "a placeholder left");
    }
}
