//! The `[motion]` table: its `type`, the keys each type takes, and one reader per type.
//!
//! The table is read in two steps: every key into [`RawMotion`] (with its span), then the
//! type's reader turns the keys it takes into a [`MotionSpec`]. A key another type takes is
//! refused here, once, from [`MotionKind::keys`]: no reader checks for keys it ignores.

mod euler_rates;
mod heavy_top;
mod recorded;
mod rigid_body;
mod rotations;
mod sweep;
mod torque_free;

use glam::DVec3;
use serde::Deserialize;

use super::spanned::{Context, F3, S};
use super::{MotionSpec, SceneError};
use crate::dynamics::Easing;
use crate::rotation::{EulerAngles, EulerRates, body_omega};

/// A motion's `type`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum MotionKind {
    /// Euler's equations without torque, solved in closed form.
    TorqueFree,
    /// Euler's equations with the torques the scene names.
    RigidBody,
    /// The symmetric top on a fixed point under gravity.
    HeavyTop,
    /// φ, θ, ψ turned in turn from zero to a target.
    EulerSweep,
    /// Constant Euler-angle rates.
    EulerRates,
    /// The sweep, then Euler's single rotation to the same orientation.
    EulerTheorem,
    /// Finite rotations about named axes, in turn.
    Rotations,
    /// Orientations recorded at times (a log file, or `samples` inline), interpolated.
    Recorded,
}

/// The keys of a recorded motion: where the samples are, which columns hold what, and how they
/// are drawn.
const RECORDED: [&str; 20] = [
    "file",
    "format",
    "samples",
    "time",
    "rate",
    "time_unit",
    "quaternion",
    "euler",
    "euler_convention",
    "angle_unit",
    "matrix",
    "maps",
    "interpolation",
    "start",
    "end",
    "speed",
    "omega",
    "gaps",
    "max_gap",
    "topic",
];

/// The keys that give a dynamic motion its initial state.
const INITIAL_STATE: [&str; 4] = ["euler", "euler_deg", "omega", "euler_rates"];

impl MotionKind {
    /// Every type, in the order the documentation lists them.
    pub const ALL: [MotionKind; 8] = [
        MotionKind::TorqueFree,
        MotionKind::RigidBody,
        MotionKind::HeavyTop,
        MotionKind::EulerSweep,
        MotionKind::EulerRates,
        MotionKind::EulerTheorem,
        MotionKind::Rotations,
        MotionKind::Recorded,
    ];

    /// The `type` key's value.
    pub fn name(self) -> &'static str {
        match self {
            MotionKind::TorqueFree => "torque_free",
            MotionKind::RigidBody => "rigid_body",
            MotionKind::HeavyTop => "heavy_top",
            MotionKind::EulerSweep => "euler_sweep",
            MotionKind::EulerRates => "euler_rates",
            MotionKind::EulerTheorem => "euler_theorem",
            MotionKind::Rotations => "rotations",
            MotionKind::Recorded => "recorded",
        }
    }

    /// The keys of `[motion]` this type takes besides `type` and `duration`.
    pub fn keys(self) -> &'static [&'static str] {
        match self {
            MotionKind::TorqueFree => &INITIAL_STATE,
            MotionKind::HeavyTop => &[
                "euler",
                "euler_deg",
                "omega",
                "euler_rates",
                "gravity",
                "com_distance",
            ],
            MotionKind::RigidBody => &[
                "euler",
                "euler_deg",
                "omega",
                "euler_rates",
                "gravity",
                "torque",
                "torque_frame",
                "pivot",
                "damping",
                "impulse",
            ],
            MotionKind::EulerSweep | MotionKind::EulerTheorem => {
                &["euler_target", "euler_deg_target", "easing"]
            }
            MotionKind::Rotations => &["steps", "easing"],
            MotionKind::EulerRates => &["euler", "euler_deg", "euler_rates"],
            MotionKind::Recorded => &RECORDED,
        }
    }

    /// Whether the body moves as it does on its own, integrated from an initial state or
    /// recorded (ω and L are drawn, a trail traced), rather than by a prescribed construction.
    pub fn is_dynamic(self) -> bool {
        matches!(
            self,
            MotionKind::TorqueFree
                | MotionKind::HeavyTop
                | MotionKind::RigidBody
                | MotionKind::Recorded
        )
    }

    /// Whether the figure draws the Euler-angle construction (line of nodes, angle arcs).
    pub fn draws_euler_angles(self) -> bool {
        matches!(
            self,
            MotionKind::EulerSweep | MotionKind::EulerRates | MotionKind::EulerTheorem
        )
    }

    /// Why `key` does not apply, where a reader would ask.
    fn refusal_hint(self, key: &str) -> &'static str {
        match (self, key) {
            (MotionKind::EulerSweep | MotionKind::EulerTheorem, "euler" | "euler_deg") => {
                ": the sweep starts from 0, 0, 0"
            }
            (MotionKind::Rotations, "euler" | "euler_deg") => {
                ": the rotations start from the space axes"
            }
            (MotionKind::EulerRates, "omega") => ": an euler_rates motion is given by its rates",
            (MotionKind::RigidBody, "com_distance") => {
                ": a rigid body turns about its `pivot` (model coordinates)"
            }
            _ => "",
        }
    }
}

/// The `[motion]` table as written: every key any type takes.
#[derive(Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(rename = "Motion")]
pub(super) struct RawMotion {
    #[serde(rename = "type")]
    pub(super) kind: S<MotionKind>,
    euler: Option<S<Triple>>,
    euler_deg: Option<S<F3>>,
    omega: Option<S<Triple>>,
    euler_rates: Option<S<F3>>,
    pub(super) duration: Option<S<f64>>,
    gravity: Option<S<f64>>,
    com_distance: Option<S<f64>>,
    euler_target: Option<S<F3>>,
    euler_deg_target: Option<S<F3>>,
    easing: Option<S<Easing>>,
    steps: Option<S<Vec<(String, f64)>>>,
    torque: Option<S<F3>>,
    torque_frame: Option<S<String>>,
    pivot: Option<S<F3>>,
    damping: Option<S<f64>>,
    impulse: Option<S<Vec<S<rigid_body::RawImpulse>>>>,
    file: Option<S<String>>,
    format: Option<S<super::log_file::LogFormat>>,
    samples: Option<S<Vec<Vec<f64>>>>,
    time: Option<S<String>>,
    rate: Option<S<f64>>,
    time_unit: Option<S<recorded::TimeUnit>>,
    quaternion: Option<S<Vec<String>>>,
    euler_convention: Option<S<String>>,
    angle_unit: Option<S<recorded::AngleUnit>>,
    matrix: Option<S<Vec<String>>>,
    maps: Option<S<recorded::Maps>>,
    interpolation: Option<S<crate::dynamics::Interpolation>>,
    start: Option<S<f64>>,
    end: Option<S<f64>>,
    speed: Option<S<f64>>,
    gaps: Option<S<recorded::Gaps>>,
    max_gap: Option<S<f64>>,
    topic: Option<S<String>>,
}

/// Three numbers, or (in a recorded motion) the names of a file's columns: `euler` and
/// `omega` are either.
#[derive(Debug, Clone)]
pub(super) enum Triple {
    /// Three numbers.
    Numbers(F3),
    /// Column names.
    Columns(Vec<String>),
}

impl<'de> Deserialize<'de> for Triple {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let items = Vec::<toml::Value>::deserialize(deserializer)?;
        if items.iter().all(|v| matches!(v, toml::Value::String(_))) && !items.is_empty() {
            return Ok(Triple::Columns(
                items
                    .into_iter()
                    .filter_map(|v| v.as_str().map(str::to_string))
                    .collect(),
            ));
        }
        let numbers: Option<Vec<f64>> = items
            .iter()
            .map(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
            .collect();
        match numbers {
            Some(n) if n.len() == 3 => Ok(Triple::Numbers(super::array::Array([n[0], n[1], n[2]]))),
            Some(n) => Err(serde::de::Error::custom(format!(
                "expected an array of 3 numbers, got {}",
                n.len()
            ))),
            None => Err(serde::de::Error::custom(
                "expected an array of 3 numbers (or, in a recorded motion, of column names)",
            )),
        }
    }
}

impl schemars::JsonSchema for Triple {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "NumbersOrColumns".into()
    }

    fn json_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "anyOf": [
                generator.subschema_for::<F3>(),
                { "type": "array", "items": { "type": "string" }, "minItems": 3, "maxItems": 3 },
            ],
        })
    }

    fn inline_schema() -> bool {
        true
    }
}

impl RawMotion {
    /// The optional keys written, each with where its value starts.
    fn given(&self) -> Vec<(&'static str, usize)> {
        fn at<T>(value: &Option<S<T>>) -> Option<usize> {
            value.as_ref().map(|v| v.span().start)
        }
        let keys = [
            ("euler", at(&self.euler)),
            ("euler_deg", at(&self.euler_deg)),
            ("omega", at(&self.omega)),
            ("euler_rates", at(&self.euler_rates)),
            ("gravity", at(&self.gravity)),
            ("com_distance", at(&self.com_distance)),
            ("euler_target", at(&self.euler_target)),
            ("euler_deg_target", at(&self.euler_deg_target)),
            ("easing", at(&self.easing)),
            ("steps", at(&self.steps)),
            ("torque", at(&self.torque)),
            ("torque_frame", at(&self.torque_frame)),
            ("pivot", at(&self.pivot)),
            ("damping", at(&self.damping)),
            ("impulse", at(&self.impulse)),
            ("file", at(&self.file)),
            ("format", at(&self.format)),
            ("samples", at(&self.samples)),
            ("time", at(&self.time)),
            ("rate", at(&self.rate)),
            ("time_unit", at(&self.time_unit)),
            ("quaternion", at(&self.quaternion)),
            ("euler_convention", at(&self.euler_convention)),
            ("angle_unit", at(&self.angle_unit)),
            ("matrix", at(&self.matrix)),
            ("maps", at(&self.maps)),
            ("interpolation", at(&self.interpolation)),
            ("start", at(&self.start)),
            ("end", at(&self.end)),
            ("speed", at(&self.speed)),
            ("gaps", at(&self.gaps)),
            ("max_gap", at(&self.max_gap)),
            ("topic", at(&self.topic)),
        ];
        let mut given: Vec<_> = keys
            .into_iter()
            .filter_map(|(key, at)| at.map(|at| (key, at)))
            .collect();
        given.sort_by_key(|&(_, at)| at);
        given
    }

    fn easing(&self) -> Easing {
        self.easing
            .as_ref()
            .map(|e| *e.get_ref())
            .unwrap_or_default()
    }
}

/// Why angles given in radians look like degrees, if they do: one beyond a full turn, or every
/// one a whole number with one of them 5 or more (`[0, 30, 0]`: thirty radians is nobody's
/// angle, thirty degrees is everyone's).
fn degrees_in_radians(angles: [f64; 3]) -> Option<String> {
    let turn = std::f64::consts::TAU;
    let list = || format!("{angles:?}");
    if let Some(big) = angles.iter().find(|a| a.abs() > turn) {
        return Some(format!("{big} is more than a full turn (2π = 6.283)"));
    }
    let whole = angles.iter().all(|a| a.fract() == 0.0);
    if whole && angles.iter().any(|a| a.abs() >= 5.0) {
        return Some(format!("{} reads like degrees", list()));
    }
    None
}

/// What a reader needs besides its keys.
struct Reading<'a> {
    cx: &'a Context<'a>,
    m: &'a RawMotion,
    kind: MotionKind,
    /// Where the `[motion]` table starts (errors about a missing key point there).
    table: usize,
    duration: f64,
    /// Whether the body is the plain box (the heavy top needs one).
    is_box: bool,
    /// The scene's work limits (a log's size and samples).
    limits: super::Limits,
}

impl Reading<'_> {
    fn missing(&self, message: impl Into<String>) -> SceneError {
        self.cx.at(self.table, message)
    }

    /// `key`'s three numbers, where it is given: column names are for a recorded motion.
    fn numbers(&self, key: &str, value: &Option<S<Triple>>) -> Result<Option<S<F3>>, SceneError> {
        match value {
            None => Ok(None),
            Some(v) => match v.get_ref() {
                Triple::Numbers(n) => Ok(Some(S::new(v.span(), *n))),
                Triple::Columns(_) => Err(self.cx.spanned(
                    v,
                    format!(
                        "`{key}` is three numbers here (column names are for a recorded motion's file), got strings"
                    ),
                )),
            },
        }
    }

    /// `euler` or `euler_deg` (one of them), radians; zero if neither.
    fn initial(&self) -> Result<EulerAngles, SceneError> {
        let euler = self.numbers("euler", &self.m.euler)?;
        Ok(self
            .angles(&euler, &self.m.euler_deg, "euler", "euler_deg")?
            .map(|[a, b, c]| EulerAngles::new(a, b, c))
            .unwrap_or(EulerAngles::new(0.0, 0.0, 0.0)))
    }

    /// Angles given in radians under `rad_key` or in degrees under `deg_key`, not both.
    fn angles(
        &self,
        radians: &Option<S<F3>>,
        degrees: &Option<S<F3>>,
        rad_key: &str,
        deg_key: &str,
    ) -> Result<Option<[f64; 3]>, SceneError> {
        let cx = self.cx;
        match (radians, degrees) {
            (Some(_), Some(d)) => {
                Err(cx.spanned(d, format!("give `{rad_key}` or `{deg_key}`, not both")))
            }
            (Some(r), None) => {
                let angles = cx.finite(rad_key, r)?;
                if let Some(why) = degrees_in_radians(angles) {
                    cx.warn(
                        r.span().start,
                        format!(
                            "`{rad_key}` is in radians, and {why}; for degrees write `{deg_key}`"
                        ),
                    );
                }
                Ok(Some(angles))
            }
            (None, Some(d)) => cx.finite(deg_key, d).map(|v| Some(v.map(f64::to_radians))),
            (None, None) => Ok(None),
        }
    }

    /// `euler_rates`, if given.
    fn rates(&self) -> Result<Option<EulerRates>, SceneError> {
        self.m
            .euler_rates
            .as_ref()
            .map(|r| {
                self.cx
                    .finite("euler_rates", r)
                    .map(|[a, b, c]| EulerRates::new(a, b, c))
            })
            .transpose()
    }

    /// ω in body axes at the start: `omega`, or from `euler_rates` at `initial`, else zero.
    fn initial_omega(&self, initial: EulerAngles) -> Result<DVec3, SceneError> {
        let m = self.m;
        if let (Some(_), Some(r)) = (&m.omega, &m.euler_rates) {
            return Err(self
                .cx
                .spanned(r, "give `omega` or `euler_rates`, not both"));
        }
        if let Some(w) = &self.numbers("omega", &m.omega)? {
            return self.cx.finite("omega", w).map(DVec3::from_array);
        }
        Ok(self
            .rates()?
            .map_or(DVec3::ZERO, |r| body_omega(initial, r)))
    }

    /// `gravity`: finite, not negative; 9.81 m/s² unless given.
    fn gravity(&self) -> Result<f64, SceneError> {
        let Some(g) = &self.m.gravity else {
            return Ok(9.81);
        };
        let v = *g.get_ref();
        if !(v.is_finite() && v >= 0.0) {
            return Err(self.cx.spanned(
                g,
                format!(
                    "`gravity` must be finite and non-negative, got {}",
                    crate::text::short_number(v)
                ),
            ));
        }
        Ok(v)
    }
}

/// The motion the table gives, and its duration in seconds.
pub(super) fn read(
    cx: &Context,
    motion: &S<RawMotion>,
    is_box: bool,
    limits: super::Limits,
) -> Result<(MotionSpec, f64), SceneError> {
    let m = motion.get_ref();
    let kind = *m.kind.get_ref();
    // Keys that belong to other motion types are mistakes, not silent no-ops.
    if let Some((key, at)) = m
        .given()
        .into_iter()
        .find(|(key, _)| !kind.keys().contains(key))
    {
        return Err(cx.at(
            at,
            format!(
                "`{key}` does not apply to motion type `{}`{}",
                kind.name(),
                kind.refusal_hint(key)
            ),
        ));
    }
    let table = motion.span().start;
    let duration = match (&m.duration, kind) {
        (Some(d), kind) if kind != MotionKind::Recorded => cx.positive("duration", d)?,
        (None, kind) if kind != MotionKind::Recorded => {
            return Err(cx.at(
                table,
                format!("a {} motion needs `duration` (seconds)", kind.name()),
            ));
        }
        _ => 0.0,
    };
    let reading = Reading {
        cx,
        m,
        kind,
        table,
        duration,
        is_box,
        limits,
    };
    let spec = match kind {
        // A recorded motion's duration is its samples'.
        MotionKind::Recorded => return recorded::read(&reading),
        MotionKind::TorqueFree => torque_free::read(&reading)?,
        MotionKind::RigidBody => rigid_body::read(&reading)?,
        MotionKind::HeavyTop => heavy_top::read(&reading)?,
        MotionKind::EulerSweep | MotionKind::EulerTheorem => sweep::read(&reading)?,
        MotionKind::EulerRates => euler_rates::read(&reading)?,
        MotionKind::Rotations => rotations::read(&reading)?,
    };
    Ok((spec, duration))
}

#[cfg(test)]
mod tests {
    use super::MotionKind;
    use crate::scene::Scene;

    /// A valid value for each optional key, and the keys a type needs besides it.
    const VALUES: [(&str, &str); 15] = [
        ("euler", "[0.1, 0.2, 0.3]"),
        ("euler_deg", "[10.0, 20.0, 30.0]"),
        ("omega", "[0.0, 0.1, 2.0]"),
        ("euler_rates", "[0.1, 0.2, 0.3]"),
        ("gravity", "3.0"),
        ("com_distance", "1.0"),
        ("euler_target", "[0.5, 0.5, 0.5]"),
        ("euler_deg_target", "[30.0, 30.0, 30.0]"),
        ("easing", "\"linear\""),
        ("steps", "[[\"x\", 90.0]]"),
        ("torque", "[0.0, 0.0, 1.0]"),
        ("torque_frame", "\"space\""),
        ("pivot", "[0.0, 0.0, -1.0]"),
        ("damping", "0.1"),
        (
            "impulse",
            "[{ at = 0.5, angular_impulse = [0.0, 1.0, 0.0] }]",
        ),
    ];

    /// What each type needs to be a scene at all (its required keys).
    fn needs(kind: MotionKind) -> &'static [&'static str] {
        match kind {
            MotionKind::HeavyTop => &["com_distance"],
            MotionKind::EulerSweep | MotionKind::EulerTheorem => &["euler_deg_target"],
            MotionKind::Rotations => &["steps"],
            MotionKind::EulerRates => &["euler_rates"],
            MotionKind::TorqueFree | MotionKind::RigidBody => &[],
            MotionKind::Recorded => {
                unreachable!("a recorded motion's keys are tested with its files")
            }
        }
    }

    fn scene(kind: MotionKind, keys: &[&str]) -> Result<Scene, String> {
        let mut source = format!(
            "[body]\nhalf_extents = [1.0, 0.6, 0.3]\nmass = 1.0\n[motion]\ntype = \"{}\"\nduration = 1.0\n",
            kind.name()
        );
        for key in keys {
            let value = VALUES.iter().find(|(k, _)| k == key).expect("a value").1;
            source.push_str(&format!("{key} = {value}\n"));
        }
        Scene::parse(&source, "t.toml", "t").map_err(|e| e.to_string())
    }

    #[test]
    fn every_type_takes_its_own_keys_and_refuses_the_others() {
        let needs_too = |key: &str| match key {
            "torque_frame" => vec!["torque"],
            "gravity" => vec!["pivot"],
            _ => vec![],
        };
        // A recorded motion's keys name a file's columns: tests/recorded.rs tries them.
        for kind in MotionKind::ALL
            .into_iter()
            .filter(|k| *k != MotionKind::Recorded)
        {
            let base = needs(kind);
            let parsed = scene(kind, base).expect("the type's required keys make a scene");
            assert_eq!(parsed.motion.kind(), kind);
            for (key, _) in VALUES {
                let mut keys = base.to_vec();
                if !keys.contains(&key) {
                    keys.push(key);
                }
                let given = kind.keys().contains(&key);
                if given {
                    // Keys that pair (a frame with its torque, gravity with its pivot).
                    keys.extend(
                        needs_too(key)
                            .into_iter()
                            .filter(|k| kind.keys().contains(k)),
                    );
                    // Two ways to give one thing are refused as such, not as foreign keys.
                    keys.retain(|k| {
                        *k == key || !matches!((key, *k), ("euler_target", "euler_deg_target"))
                    });
                }
                let result = scene(kind, &keys);
                if given {
                    assert!(
                        result.is_ok(),
                        "{} takes `{key}`: {:?}",
                        kind.name(),
                        result.err()
                    );
                    // A key a type takes is read, not dropped: the motion differs without it
                    // (where the type stands without it).
                    let without: Vec<&str> = keys.iter().copied().filter(|k| *k != key).collect();
                    if let (Ok(with), Ok(without)) = (&result, scene(kind, &without)) {
                        assert_ne!(
                            with.motion,
                            without.motion,
                            "{} ignores `{key}`",
                            kind.name()
                        );
                    }
                } else {
                    let e = result.expect_err(key);
                    assert!(
                        e.contains(&format!(
                            "`{key}` does not apply to motion type `{}`",
                            kind.name()
                        )),
                        "{}, `{key}`: {e}",
                        kind.name()
                    );
                }
            }
        }
    }

    /// Degrees written in a radians key are drawn as written, with a warning at their line
    /// naming the degrees key (issue 40, message 10); radians that read as radians say nothing.
    #[test]
    fn degrees_in_a_radians_key_are_warned_of_at_their_line() {
        let scene = |euler: &str| {
            let source = format!(
                "[body]\nhalf_extents = [1.0, 0.6, 0.3]\nmass = 1.0\n[motion]\ntype = \"torque_free\"\neuler = {euler}\nomega = [0, 0, 1]\nduration = 1.0\n"
            );
            Scene::parse(&source, "t.toml", "t").unwrap()
        };
        let warned = scene("[0, 30, 0]");
        assert_eq!(
            warned.warnings,
            [
                "t.toml:6:9: `euler` is in radians, and 30 is more than a full turn (2π = 6.283); for degrees write `euler_deg`"
            ]
        );
        assert_eq!(warned.motion, scene("[0.0, 30.0, 0.0]").motion);
        let whole = scene("[5, 0, 0]");
        assert!(
            whole.warnings[0].contains("[5.0, 0.0, 0.0] reads like degrees"),
            "{:?}",
            whole.warnings
        );
        for quiet in ["[0, 0.5, 0]", "[1, 2, 3]", "[-3.1, 1.2, 6.2]"] {
            assert!(scene(quiet).warnings.is_empty(), "{quiet}");
        }
        // The same for a heavy top's start and a sweep's target.
        let top = "[body]\nhalf_extents = [0.5, 0.5, 0.2]\nmass = 1.0\n[motion]\ntype = \"heavy_top\"\neuler = [0, 20, 0]\neuler_rates = [0, 0, 20]\ngravity = 9.8\ncom_distance = 0.3\nduration = 1.0\n";
        assert_eq!(Scene::parse(top, "t", "t").unwrap().warnings.len(), 1);
    }

    #[test]
    fn an_unknown_type_lists_the_types_and_suggests_one() {
        let source = "[body]\nhalf_extents = [1.0, 1.0, 1.0]\n[motion]\ntype = \"torque_fre\"\nduration = 1.0\n";
        let e = Scene::parse(source, "t.toml", "t").unwrap_err().to_string();
        assert!(e.starts_with("t.toml:4:8:"), "{e}");
        for kind in MotionKind::ALL {
            assert!(e.contains(&format!("`{}`", kind.name())), "{e}");
        }
        assert!(e.contains("did you mean `torque_free`?"), "{e}");
    }
}
