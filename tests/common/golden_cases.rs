//! The golden cases: every preset at characteristic frames and focused cases, shared by the
//! raster golden test and the vector backend's cross-renderer test.
#![allow(dead_code)] // each test crate uses its own subset

use rotviz_core::dynamics::Motion;
use rotviz_core::figure::{Figure, Frame};
use rotviz_core::scene::{Scene, preset};

pub const SIZE: [u32; 2] = [320, 180];

pub const SWEEP: &str = include_str!("../../scenes/euler-sweep.toml");

pub struct Case {
    pub name: &'static str,
    /// A preset name, or scene text.
    pub scene: Source,
    pub t: f64,
}

pub enum Source {
    Preset(&'static str),
    /// The Euler sweep with this `[figure]` section.
    SweepWith(&'static str),
    Toml(&'static str),
    /// A scene file, relative to the repository (its mesh beside it).
    File(&'static str),
}

pub fn cases() -> Vec<Case> {
    use Source::*;
    let c = |name, scene, t| Case { name, scene, t };
    vec![
        c("euler-sweep-phi", Preset("euler-sweep"), 0.9),
        c("euler-sweep-theta", Preset("euler-sweep"), 2.0),
        c("euler-sweep-final", Preset("euler-sweep"), 3.99),
        c("euler-theorem-sweep", Preset("euler-theorem"), 2.9),
        c("euler-theorem-single", Preset("euler-theorem"), 4.5),
        c("ex14-start", Preset("ex14-symmetric-box"), 0.0),
        c("ex14-later", Preset("ex14-symmetric-box"), 6.0),
        c("tennis-racket-flip", Preset("tennis-racket"), 5.0),
        c("heavy-top", Preset("heavy-top"), 4.0),
        c("poinsot", Preset("poinsot"), 6.0),
        c("body-space-cones", Preset("body-space-cones"), 3.0),
        c(
            "body-space-cones-oblate",
            Preset("body-space-cones-oblate"),
            3.0,
        ),
        c("spinor-turn", Preset("spinor-turn"), 4.0),
        c("rotating-frame", Preset("rotating-frame"), 6.0),
        c(
            "finite-rotations-do-not-commute",
            Preset("finite-rotations-do-not-commute"),
            6.0,
        ),
        c("dzhanibekov", Preset("dzhanibekov"), 2.3),
        c("book-toss", Preset("book-toss"), 4.0),
        c("gyroscope", Preset("gyroscope"), 6.0),
        c("satellite-spin-up", Preset("satellite-spin-up"), 5.0),
        c("kovalevskaya-top", Preset("kovalevskaya-top"), 4.3),
        c("gimbal-lock", Preset("gimbal-lock"), 3.9),
        c("aircraft-gimbal", Preset("aircraft-gimbal"), 5.9),
        c("gyroscope-in-gimbals", Preset("gyroscope-in-gimbals"), 3.0),
        c(
            "mesh-l-bracket",
            File("examples/l-bracket/l-bracket.toml"),
            2.5,
        ),
        c(
            "omega-components",
            File("examples/omega-components.toml"),
            2.9,
        ),
        c(
            "panels-below",
            Toml(
                "[body]\nhalf_extents = [1.0, 1.0, 0.5]\nmass = 3.0\n[motion]\ntype = \"torque_free\"\n\
                 euler = [0.0, 0.3, 0.0]\nomega = [0.6, -0.2, 2.0]\nduration = 10.0\n\
                 [figure.panels]\nseries = [\"omega\", \"energy\"]\nposition = \"below\"\nsize = 0.5\n",
            ),
            6.0,
        ),
        c(
            "only-space-axes",
            SweepWith("box = false\nbody_axes = false\nline_of_nodes = false\nangle_arcs = false"),
            3.99,
        ),
        c(
            "only-body-axes",
            SweepWith("box = false\nspace_axes = false\nline_of_nodes = false\nangle_arcs = false"),
            3.99,
        ),
        c(
            "only-box",
            SweepWith(
                "space_axes = false\nbody_axes = false\nline_of_nodes = false\nangle_arcs = false",
            ),
            3.99,
        ),
        c(
            "line-of-nodes-and-arcs",
            SweepWith("box = false\nspace_axes = false\nbody_axes = false\nlabel_size = 30.0"),
            3.99,
        ),
        c(
            "intermediate-axes",
            SweepWith("intermediate_axes = true\nbox = false"),
            3.99,
        ),
        c("hidden-dashed", SweepWith("hidden = \"dashed\""), 2.0),
        c("hidden-faded", SweepWith("hidden = \"faded\""), 2.0),
        c("translucent-box", SweepWith("box_opacity = 0.5"), 2.0),
        c("perspective", SweepWith("camera = \"perspective\""), 3.99),
        c(
            "transparent-background",
            SweepWith("background = \"transparent\""),
            3.99,
        ),
        c(
            "greek-labels-large",
            SweepWith("label_size = 40.0\nbox = false"),
            3.99,
        ),
        c(
            "gimbal-lock-theta-0",
            Toml(
                "[body]\nhalf_extents = [1.0, 0.6, 0.3]\nmass = 1.0\n[motion]\ntype = \"euler_rates\"\n\
                 euler_deg = [30.0, 0.0, 40.0]\neuler_rates = [0.0, 0.0, 0.0]\nduration = 1.0\n",
            ),
            0.5,
        ),
        c(
            "omega-and-momentum",
            Toml(
                "[body]\nhalf_extents = [1.0, 0.6, 0.3]\nmass = 1.0\n[motion]\ntype = \"torque_free\"\neuler_deg = [0.0, 20.0, 0.0]\nomega = [0.8, 0.3, 2.0]\nduration = 4.0\n[figure]\ntrail = false\n",
            ),
            1.5,
        ),
        c(
            "theme-dark",
            SweepWith("[figure.style]\ntheme = \"dark\""),
            3.99,
        ),
        c(
            "theme-print",
            SweepWith("[figure.style]\ntheme = \"print\""),
            3.99,
        ),
        c(
            "style-overrides",
            SweepWith(
                "[figure.style.body_x]\nlabel = \"e₁\"\n[figure.style.body_y]\nlabel = \"e₂\"\n\
                 [figure.style.body_z]\nlabel = \"e₃\"\ncolor = \"#7a1fa2\"\nwidth = 5.0\n\
                 [figure.style.line_of_nodes]\nlabel = \"\"\n[figure.style.space_z]\nlabel_size = 34.0",
            ),
            3.99,
        ),
        c(
            "heavy-top-perspective",
            Toml(
                "[body]\nhalf_extents = [0.5, 0.5, 0.2]\nmass = 1.0\n[motion]\ntype = \"heavy_top\"\n\
                 euler_deg = [0.0, 30.0, 0.0]\nomega = [0.0, 0.0, 25.0]\ngravity = 9.81\n\
                 com_distance = 0.6\nduration = 8.0\n[figure]\ncamera = \"perspective\"\n",
            ),
            1.6,
        ),
        c(
            "serif-labels",
            SweepWith("font = \"serif\"\nlabel_size = 30.0"),
            3.99,
        ),
        c("annotations", File("examples/annotations.toml"), 5.0),
        // Labels set as TeX math (outlines, in every backend), and a figure in the math face.
        c("math-labels", File("examples/math-labels.toml"), 2.0),
        c(
            "font-tex",
            SweepWith("font = \"tex\"\nline_of_nodes = true\nlabel_size = 30.0"),
            3.0,
        ),
        c(
            "crowded-view",
            Toml(
                "[body]\nhalf_extents = [1.0, 0.7, 0.4]\nmass = 1.0\n[motion]\ntype = \"euler_sweep\"\n\
                 euler_deg_target = [30.0, 60.0, 45.0]\nduration = 6.0\n[figure]\n\
                 azimuth_deg = 120.0\nelevation_deg = 30.0\n",
            ),
            5.99,
        ),
    ]
}

/// The Euler sweep's scene text up to its `[figure]` table.
fn sweep_without_figure() -> &'static str {
    SWEEP
        .split("\n[figure]")
        .next()
        .expect("split gives one part at least")
}

pub fn scene_of(case: &Case) -> Scene {
    let scene = match &case.scene {
        Source::Preset(name) => preset(name),
        // In the view these cases were made in (the preset's own `[figure]` left out).
        Source::SweepWith(figure) => Scene::parse(
            &format!("{}\n[figure]\n{figure}\n", sweep_without_figure()),
            case.name,
            case.name,
        ),
        Source::Toml(text) => Scene::parse(text, case.name, case.name),
        Source::File(path) => {
            Scene::from_path(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path))
        }
    };
    let mut scene = scene.unwrap_or_else(|e| panic!("{}: {e}", case.name));
    scene.output.size = SIZE;
    scene
}

pub fn frame_of(case: &Case) -> (Frame, Scene, Motion) {
    let scene = scene_of(case);
    let motion = scene.build_motion().unwrap();
    let frame = Figure::new(&scene, &motion).frame(&motion, case.t);
    (frame, scene, motion)
}
