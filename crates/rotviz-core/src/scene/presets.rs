//! Built-in scenes: the chapter's figures. Each is a scene file under `scenes/`, embedded.

use super::{Scene, SceneError};

/// A built-in scene.
#[derive(Debug, Clone, Copy)]
pub struct Preset {
    /// The name `--preset` takes.
    pub name: &'static str,
    /// One line on what it shows.
    pub summary: &'static str,
    /// The scene file's text.
    pub source: &'static str,
}

const PRESETS: &[Preset] = &[
    Preset {
        name: "euler-sweep",
        summary: "φ 0→60°, then θ 0→40°, then ψ 0→75°: the Euler angles of Theorem 2",
        source: include_str!("../../scenes/euler-sweep.toml"),
    },
    Preset {
        name: "euler-theorem",
        summary: "the same orientation by the sweep, then by one rotation χ about the Euler axis",
        source: include_str!("../../scenes/euler-theorem.toml"),
    },
    Preset {
        name: "ex14-symmetric-box",
        summary: "Example 14: torque-free box with edges 2a, 2a, 2b; ω precesses about z′",
        source: include_str!("../../scenes/ex14-symmetric-box.toml"),
    },
    Preset {
        name: "tennis-racket",
        summary: "spin near the intermediate axis: the tennis-racket flip",
        source: include_str!("../../scenes/tennis-racket.toml"),
    },
    Preset {
        name: "heavy-top",
        summary: "a heavy symmetric top: precession and nutation",
        source: include_str!("../../scenes/heavy-top.toml"),
    },
    Preset {
        name: "poinsot",
        summary: "Poinsot's construction: the inertia ellipsoid rolls on the invariable plane, tracing polhode and herpolhode",
        source: include_str!("../../scenes/poinsot.toml"),
    },
    Preset {
        name: "body-space-cones",
        summary: "Example 14's prolate box: the body cone rolls on the outside of the space cone, ω along their contact",
        source: include_str!("../../scenes/body-space-cones.toml"),
    },
    Preset {
        name: "body-space-cones-oblate",
        summary: "Example 14's flat box: the body cone rolls round the space cone inside it",
        source: include_str!("../../scenes/body-space-cones-oblate.toml"),
    },
    Preset {
        name: "spinor-turn",
        summary: "a turn of 4π about one axis beside the Euler parameters: back at 2π, yet e₀ = −1",
        source: include_str!("../../scenes/spinor-turn.toml"),
    },
    Preset {
        name: "rotating-frame",
        summary: "Example 11: a point moving through a turning body; (dr/dt) space = (dr/dt) body + ω × r at its tip",
        source: include_str!("../../scenes/rotating-frame.toml"),
    },
    Preset {
        name: "finite-rotations-do-not-commute",
        summary: "Examples 5 and 8: 90° about x then y, beside y then x: two different orientations",
        source: include_str!("../../scenes/finite-rotations-do-not-commute.toml"),
    },
    Preset {
        name: "dzhanibekov",
        summary: "a T-handle of two cylinders spun about its intermediate axis flips every few turns (the Dzhanibekov effect)",
        source: include_str!("../../scenes/dzhanibekov.toml"),
    },
    Preset {
        name: "book-toss",
        summary: "a book spun about each principal axis, side by side: steady, tumbling, steady",
        source: include_str!("../../scenes/book-toss.toml"),
    },
    Preset {
        name: "gyroscope",
        summary: "a disc and axle on a pivot, spun fast: precession under gravity's torque",
        source: include_str!("../../scenes/gyroscope.toml"),
    },
    Preset {
        name: "satellite-spin-up",
        summary: "a satellite with solar panels spun up by a constant body torque",
        source: include_str!("../../scenes/satellite-spin-up.toml"),
    },
    Preset {
        name: "kovalevskaya-top",
        summary: "Kovalevskaya's top (I1 = I2 = 2 I3, centre of mass in the equator): the third integrable heavy top",
        source: include_str!("../../scenes/kovalevskaya-top.toml"),
    },
    Preset {
        name: "gimbal-lock",
        summary: "the z-x-z angles as three rings: a steady turn whose z′ passes 2° from z, where φ̇ and ψ̇ blow up while |ω| stays put",
        source: include_str!("../../scenes/gimbal-lock.toml"),
    },
    Preset {
        name: "aircraft-gimbal",
        summary: "yaw, pitch and roll (z-y-x) as three rings: the nose pulled up to the vertical locks roll onto yaw",
        source: include_str!("../../scenes/aircraft-gimbal.toml"),
    },
    Preset {
        name: "gyroscope-in-gimbals",
        summary: "a spinning disc on a pivot in three rings: φ precesses, θ nutates, ψ spins",
        source: include_str!("../../scenes/gyroscope-in-gimbals.toml"),
    },
];

/// All presets, in a fixed order.
pub fn presets() -> &'static [Preset] {
    PRESETS
}

/// A preset by name, parsed; an error lists the names there are.
pub fn preset(name: &str) -> Result<Scene, SceneError> {
    let Some(p) = PRESETS.iter().find(|p| p.name == name) else {
        let names: Vec<&str> = PRESETS.iter().map(|p| p.name).collect();
        return Err(SceneError {
            over_budget: false,
            origin: format!("preset:{name}"),
            position: None,
            message: format!("no such preset; there are: {}", names.join(", ")),
        });
    };
    Scene::parse(p.source, &format!("preset:{}", p.name), p.name)
}
