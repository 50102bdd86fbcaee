//! The `[body]` table: a box, a body of parts (`[[body.part]]`) or a mesh, its mass
//! properties (Theorem 3), and its body axes x′ y′ z′ along the principal axes about the
//! fixed point. Every length is in the model's coordinates, the scene's units.

use std::path::Path;
use std::sync::Arc;

use glam::{DMat3, DVec3};
use serde::Deserialize;

use super::{MAX_LENGTH, MIN_LENGTH, SceneError};
use crate::dynamics::{BodyFrame, MassProperties, Primitive, check_moments};
use crate::rotation::EulerAngles;

use super::spanned::{F3, S};

/// Most parts in a body.
pub const MAX_PARTS: usize = 256;

#[derive(Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(rename = "Body")]
pub(super) struct RawBody {
    half_extents: Option<S<F3>>,
    mass: Option<S<f64>>,
    density: Option<S<f64>>,
    inertia: Option<S<F3>>,
    inertia_tensor: Option<S<Vec<Vec<f64>>>>,
    mesh: Option<S<String>>,
    part: Option<S<Vec<S<RawPart>>>>,
}

#[derive(Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(rename = "Part")]
struct RawPart {
    shape: S<PartShape>,
    half_extents: Option<S<F3>>,
    radius: Option<S<f64>>,
    half_length: Option<S<f64>>,
    semi_axes: Option<S<F3>>,
    position: Option<S<F3>>,
    euler_deg: Option<S<F3>>,
    mass: Option<S<f64>>,
    density: Option<S<f64>>,
}

/// A part's `shape`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
enum PartShape {
    Box,
    Cylinder,
    Sphere,
    Ellipsoid,
}

impl PartShape {
    fn name(self) -> &'static str {
        match self {
            PartShape::Box => "box",
            PartShape::Cylinder => "cylinder",
            PartShape::Sphere => "sphere",
            PartShape::Ellipsoid => "ellipsoid",
        }
    }

    /// The size keys the shape takes (each of them required).
    fn keys(self) -> &'static [&'static str] {
        match self {
            PartShape::Box => &["half_extents"],
            PartShape::Cylinder => &["radius", "half_length"],
            PartShape::Sphere => &["radius"],
            PartShape::Ellipsoid => &["semi_axes"],
        }
    }
}

/// A primitive placed in the body: its own axes turned by `rotation` (active, own → body) and
/// its centre at `position`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Part {
    /// Its shape and size.
    pub primitive: Primitive,
    /// Its own axes to the body's (active).
    pub rotation: DMat3,
    /// Its centre, body coordinates.
    pub position: DVec3,
    /// Its mass.
    pub mass: f64,
}

/// What the body looks like, in body axes about the fixed point (except [`Shape::Box`], which
/// the figure places itself, as it always has).
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// The homogeneous box of `Body::half_extents`, centred on the body's origin (moved along
    /// z′ by `com_distance` for a heavy top).
    Box,
    /// Primitives placed in the body.
    Parts(Vec<Part>),
    /// Outward-wound triangles.
    Mesh(Arc<Vec<[DVec3; 3]>>),
}

/// The body's mass properties, as `rotviz inertia` prints them (model axes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    /// Total mass.
    pub mass: f64,
    /// The centre of mass, model coordinates.
    pub center_of_mass: DVec3,
    /// The point the body turns about: the centre of mass, or the pivot.
    pub fixed_point: DVec3,
    /// The inertia tensor about the fixed point, model axes.
    pub inertia_at_fixed_point: DMat3,
    /// The body axes x′ y′ z′ (rows, in model axes) and the moments about them.
    pub frame: BodyFrame,
}

/// The body as the scene wrote it, before the fixed point is known.
pub(super) struct BodyModel {
    shape: ModelShape,
    pub(super) props: MassProperties,
    /// The box's half extents (or the bounding box's, for the other shapes).
    pub(super) half_extents: DVec3,
    /// `inertia` (principal moments about the box's axes), given.
    pub(super) given_moments: Option<DVec3>,
    /// `inertia_tensor` (about the fixed point, model axes), given, and where.
    given_tensor: Option<(DMat3, usize)>,
}

enum ModelShape {
    Box,
    Parts(Vec<Part>),
    Mesh(Vec<[DVec3; 3]>),
}

impl BodyModel {
    pub(super) fn is_box(&self) -> bool {
        matches!(self.shape, ModelShape::Box)
    }
}

pub(super) struct Reader<'a> {
    pub(super) at: &'a dyn Fn(usize, String) -> SceneError,
    /// The scene file's folder, for `mesh`; `None` where the scene has no file.
    pub(super) folder: Option<&'a Path>,
}

impl Reader<'_> {
    fn spanned<T>(&self, v: &S<T>, message: impl Into<String>) -> SceneError {
        (self.at)(v.span().start, message.into())
    }

    fn finite3(&self, key: &str, v: &S<F3>) -> Result<DVec3, SceneError> {
        let a = v.get_ref().0;
        if a.iter().any(|x| !x.is_finite()) {
            return Err(self.spanned(v, format!("`{key}` must be finite, got {a:?}")));
        }
        Ok(DVec3::from_array(a))
    }

    fn length(&self, key: &str, v: &S<f64>) -> Result<f64, SceneError> {
        let x = *v.get_ref();
        if !(MIN_LENGTH..=MAX_LENGTH).contains(&x) {
            return Err(self.spanned(
                v,
                format!(
                    "`{key}` must be between {MIN_LENGTH:e} and {MAX_LENGTH:e}, got {}",
                    crate::text::short_number(x)
                ),
            ));
        }
        Ok(x)
    }

    fn lengths(&self, key: &str, v: &S<F3>) -> Result<DVec3, SceneError> {
        let a = self.finite3(key, v)?;
        if a.to_array()
            .iter()
            .any(|x| !(MIN_LENGTH..=MAX_LENGTH).contains(x))
        {
            return Err(self.spanned(
                v,
                format!(
                    "`{key}` must be between {MIN_LENGTH:e} and {MAX_LENGTH:e}, got {:?}",
                    a.to_array()
                ),
            ));
        }
        Ok(a)
    }

    fn positive(&self, key: &str, v: &S<f64>) -> Result<f64, SceneError> {
        let x = *v.get_ref();
        if !(x.is_finite() && x > 0.0) {
            return Err(self.spanned(
                v,
                format!(
                    "`{key}` must be a positive finite number, got {}",
                    crate::text::short_number(x)
                ),
            ));
        }
        Ok(x)
    }

    /// `mass` or `density` (one of them) for a solid of this volume: its mass.
    fn mass_of(
        &self,
        what: &str,
        mass: &Option<S<f64>>,
        density: &Option<S<f64>>,
        volume: f64,
        whole: usize,
    ) -> Result<f64, SceneError> {
        match (mass, density) {
            (Some(_), Some(d)) => {
                Err(self.spanned(d, format!("give {what} `mass` or `density`, not both")))
            }
            (Some(m), None) => self.positive("mass", m),
            (None, Some(d)) => {
                let m = self.positive("density", d)? * volume;
                if !(m.is_finite() && m > 0.0) {
                    return Err(self.spanned(d, format!("`density` gives a mass of {m:e}")));
                }
                Ok(m)
            }
            (None, None) => Err((self.at)(
                whole,
                format!("{what} needs `mass` or `density`"),
            )),
        }
    }

    /// Reads the body table, which starts at byte `whole` (for errors about all of it).
    pub(super) fn read(&self, b: &RawBody, whole: usize) -> Result<BodyModel, SceneError> {
        let given = [b.half_extents.is_some(), b.part.is_some(), b.mesh.is_some()]
            .iter()
            .filter(|x| **x)
            .count();
        if given != 1 {
            return Err((self.at)(
                whole,
                "the body is a box (`half_extents`), parts (`[[body.part]]`) or a mesh (`mesh = \"file.stl\"`): give exactly one"
                    .into(),
            ));
        }
        if let (Some(_), Some(t)) = (&b.inertia, &b.inertia_tensor) {
            return Err(self.spanned(
                t,
                "give `inertia` (principal moments) or `inertia_tensor`, not both",
            ));
        }
        let given_tensor = b
            .inertia_tensor
            .as_ref()
            .map(|t| self.tensor(t).map(|m| (m, t.span().start)))
            .transpose()?;
        let (shape, props, half_extents) = if let Some(h) = &b.half_extents {
            let h = self.lengths("half_extents", h)?;
            if let Some(d) = &b.density {
                return Err(self.spanned(
                    d,
                    "a box body takes `mass` (its density would be mass / 8abc)",
                ));
            }
            let mass = match &b.mass {
                Some(m) => self.positive("mass", m)?,
                None => return Err((self.at)(whole, "the box body needs `mass`".into())),
            };
            let props =
                Primitive::Box { half_extents: h }.placed(mass, DMat3::IDENTITY, DVec3::ZERO);
            (ModelShape::Box, props, h)
        } else {
            if let Some(i) = &b.inertia {
                return Err(self.spanned(i, "`inertia` gives the principal moments of a box; for parts or a mesh give `inertia_tensor` (about the fixed point) or none, to have it computed"));
            }
            if let Some(parts) = &b.part {
                for (key, present) in [
                    ("mass", b.mass.as_ref().map(|m| m.span().start)),
                    ("density", b.density.as_ref().map(|d| d.span().start)),
                ] {
                    if let Some(at) = present {
                        return Err((self.at)(
                            at,
                            format!("a body of parts takes `{key}` in each `[[body.part]]`"),
                        ));
                    }
                }
                self.parts(parts)?
            } else {
                let path = b.mesh.as_ref().expect("one of the three is given");
                self.mesh(path, &b.mass, &b.density, whole)?
            }
        };
        Ok(BodyModel {
            shape,
            props,
            half_extents,
            given_moments: b
                .inertia
                .as_ref()
                .map(|i| {
                    let v = self.finite3("inertia", i)?;
                    check_moments(v).map_err(|e| self.spanned(i, e.to_string()))?;
                    Ok(v)
                })
                .transpose()?,
            given_tensor,
        })
    }

    fn tensor(&self, t: &S<Vec<Vec<f64>>>) -> Result<DMat3, SceneError> {
        let rows = t.get_ref();
        if rows.len() != 3 || rows.iter().any(|r| r.len() != 3) {
            return Err(self.spanned(t, "`inertia_tensor` is 3 rows of 3 numbers: [[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]]"));
        }
        let m: Vec<f64> = rows.iter().flatten().copied().collect();
        if m.iter().any(|x| !x.is_finite()) {
            return Err(self.spanned(t, "`inertia_tensor` must be finite"));
        }
        let scale = m.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        for (i, j) in [(0, 1), (0, 2), (1, 2)] {
            if (rows[i][j] - rows[j][i]).abs() > 1e-12 * scale {
                return Err(self.spanned(
                    t,
                    format!(
                        "`inertia_tensor` must be symmetric: row {} column {} is {} but row {} column {} is {}",
                        i + 1,
                        j + 1,
                        rows[i][j],
                        j + 1,
                        i + 1,
                        rows[j][i]
                    ),
                ));
            }
        }
        // Symmetric by construction from the upper triangle.
        let tensor = DMat3::from_cols(
            DVec3::new(rows[0][0], rows[0][1], rows[0][2]),
            DVec3::new(rows[0][1], rows[1][1], rows[1][2]),
            DVec3::new(rows[0][2], rows[1][2], rows[2][2]),
        );
        let moments = BodyFrame::of_tensor(tensor).moments;
        check_moments(moments).map_err(|e| {
            self.spanned(
                t,
                format!(
                    "`inertia_tensor` has principal moments {:?}: {e}",
                    moments.to_array()
                ),
            )
        })?;
        Ok(tensor)
    }

    fn parts(
        &self,
        parts: &S<Vec<S<RawPart>>>,
    ) -> Result<(ModelShape, MassProperties, DVec3), SceneError> {
        let list = parts.get_ref();
        if list.is_empty() || list.len() > MAX_PARTS {
            return Err(self.spanned(
                parts,
                format!("a body has 1 to {MAX_PARTS} parts, got {}", list.len()),
            ));
        }
        let mut placed = Vec::with_capacity(list.len());
        let mut props: Option<MassProperties> = None;
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for raw in list {
            let p = raw.get_ref();
            let kind = p.shape.get_ref().name();
            let primitive = self.primitive(raw)?;
            let (position, rotation) = self.placement(p)?;
            let mass = self.mass_of(
                &format!("a {kind} part"),
                &p.mass,
                &p.density,
                primitive.volume(),
                raw.span().start,
            )?;
            let part = primitive.placed(mass, rotation, position);
            let reach = bounding_half_extents(&primitive, rotation);
            lo = lo.min(position - reach);
            hi = hi.max(position + reach);
            props = Some(props.map_or(part, |all| all.combined(part)));
            placed.push(Part {
                primitive,
                rotation,
                position,
                mass,
            });
        }
        let props = props.expect("at least one part");
        Ok((ModelShape::Parts(placed), props, (hi - lo) / 2.0))
    }

    /// A part's primitive: its shape and the size keys that shape takes, no others.
    fn primitive(&self, raw: &S<RawPart>) -> Result<Primitive, SceneError> {
        let p = raw.get_ref();
        let shape = *p.shape.get_ref();
        let kind = shape.name();
        fn at<T>(value: &Option<S<T>>) -> Option<usize> {
            value.as_ref().map(|v| v.span().start)
        }
        let mut given = [
            ("half_extents", at(&p.half_extents)),
            ("radius", at(&p.radius)),
            ("half_length", at(&p.half_length)),
            ("semi_axes", at(&p.semi_axes)),
        ];
        given.sort_by_key(|&(_, at)| at);
        if let Some((key, Some(at))) = given
            .into_iter()
            .find(|(key, at)| at.is_some() && !shape.keys().contains(key))
        {
            return Err((self.at)(
                at,
                format!("`{key}` does not apply to a {kind} part"),
            ));
        }
        let need = |key: &str| (self.at)(raw.span().start, format!("a {kind} part needs `{key}`"));
        Ok(match shape {
            PartShape::Box => {
                let h = p
                    .half_extents
                    .as_ref()
                    .ok_or_else(|| need("half_extents"))?;
                Primitive::Box {
                    half_extents: self.lengths("half_extents", h)?,
                }
            }
            PartShape::Cylinder => {
                let r = p.radius.as_ref().ok_or_else(|| need("radius"))?;
                let l = p.half_length.as_ref().ok_or_else(|| need("half_length"))?;
                Primitive::Cylinder {
                    radius: self.length("radius", r)?,
                    half_length: self.length("half_length", l)?,
                }
            }
            PartShape::Sphere => {
                let r = p.radius.as_ref().ok_or_else(|| need("radius"))?;
                Primitive::Sphere {
                    radius: self.length("radius", r)?,
                }
            }
            PartShape::Ellipsoid => {
                let a = p.semi_axes.as_ref().ok_or_else(|| need("semi_axes"))?;
                Primitive::Ellipsoid {
                    semi_axes: self.lengths("semi_axes", a)?,
                }
            }
        })
    }

    /// Where a part sits in the model and how it is turned (its own axes to the model's).
    fn placement(&self, p: &RawPart) -> Result<(DVec3, DMat3), SceneError> {
        let position = match &p.position {
            Some(v) => {
                let x = self.finite3("position", v)?;
                if x.abs().max_element() > MAX_LENGTH {
                    return Err(self.spanned(
                        v,
                        format!("`position` must be within {MAX_LENGTH:e} of the origin"),
                    ));
                }
                x
            }
            None => DVec3::ZERO,
        };
        // The chapter's convention: the part's axes are the body's turned by the passive
        // A(φ, θ, ψ), so its own axes in model axes are the rows of A.
        let rotation = match &p.euler_deg {
            Some(e) => {
                let [phi, theta, psi] = self
                    .finite3("euler_deg", e)?
                    .to_array()
                    .map(f64::to_radians);
                EulerAngles::new(phi, theta, psi).matrix().transpose()
            }
            None => DMat3::IDENTITY,
        };
        Ok((position, rotation))
    }

    fn mesh(
        &self,
        path: &S<String>,
        mass: &Option<S<f64>>,
        density: &Option<S<f64>>,
        whole: usize,
    ) -> Result<(ModelShape, MassProperties, DVec3), SceneError> {
        let Some(folder) = self.folder else {
            return Err(self.spanned(path, "a mesh is read from a file beside the scene file; this scene has none (a preset, text, or a scene sent to `rotviz serve`, which reads no files of its own)"));
        };
        let file = folder.join(path.get_ref());
        let triangles = super::mesh_file::read_mesh(&file)
            .map_err(|e| self.spanned(path, format!("{}: {e}", file.display())))?;
        let (unit, volume) = MassProperties::of_polyhedron(&triangles, 1.0);
        let mass = self.mass_of("the mesh body", mass, density, volume, whole)?;
        let props = MassProperties {
            mass,
            center_of_mass: unit.center_of_mass,
            inertia_cm: unit.inertia_cm * (mass / volume),
        };
        let (lo, hi) = triangles.iter().flatten().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        );
        if (hi - lo).max_element() > 2.0 * MAX_LENGTH || (hi - lo).min_element() < MIN_LENGTH {
            return Err(self.spanned(
                path,
                format!(
                    "the mesh's size must be between {MIN_LENGTH:e} and {MAX_LENGTH:e} on each axis"
                ),
            ));
        }
        Ok((ModelShape::Mesh(triangles), props, (hi - lo) / 2.0))
    }
}

/// Half the axis-aligned extent of a turned primitive.
fn bounding_half_extents(primitive: &Primitive, rotation: DMat3) -> DVec3 {
    let own = match *primitive {
        Primitive::Box { half_extents } => half_extents,
        Primitive::Cylinder {
            radius,
            half_length,
        } => DVec3::new(radius, radius, half_length),
        Primitive::Sphere { radius } => DVec3::splat(radius),
        Primitive::Ellipsoid { semi_axes } => semi_axes,
    };
    let a = rotation.abs();
    a * own
}

impl BodyModel {
    /// The body turning about `fixed_point` (model coordinates): its axes x′ y′ z′ principal
    /// there, the shape moved into them. `Err` is a message for the given tensor's position.
    pub(super) fn about(
        self,
        fixed_point: DVec3,
    ) -> Result<(Shape, Inertia, DVec3), (usize, String)> {
        let tensor = match self.given_tensor {
            Some((t, _)) => t,
            None => self.props.inertia_about(fixed_point),
        };
        let frame = match self.given_moments {
            Some(m) => BodyFrame {
                moments: m,
                axes: DMat3::IDENTITY,
            },
            None => BodyFrame::of_tensor(tensor),
        };
        if let Err(e) = check_moments(frame.moments) {
            let at = self.given_tensor.map_or(0, |(_, at)| at);
            return Err((at, e.to_string()));
        }
        let inertia = Inertia {
            mass: self.props.mass,
            center_of_mass: self.props.center_of_mass,
            fixed_point,
            inertia_at_fixed_point: match self.given_moments {
                Some(m) => DMat3::from_diagonal(m),
                None => tensor,
            },
            frame,
        };
        let r = frame.axes;
        let to_body = |p: DVec3| r * (p - fixed_point);
        let shape = match self.shape {
            ModelShape::Box if fixed_point == DVec3::ZERO && r == DMat3::IDENTITY => Shape::Box,
            ModelShape::Box => Shape::Parts(vec![Part {
                primitive: Primitive::Box {
                    half_extents: self.half_extents,
                },
                rotation: r,
                position: to_body(DVec3::ZERO),
                mass: self.props.mass,
            }]),
            ModelShape::Parts(parts) => Shape::Parts(
                parts
                    .into_iter()
                    .map(|p| Part {
                        rotation: r * p.rotation,
                        position: to_body(p.position),
                        ..p
                    })
                    .collect(),
            ),
            ModelShape::Mesh(triangles) => Shape::Mesh(Arc::new(
                triangles.into_iter().map(|t| t.map(to_body)).collect(),
            )),
        };
        let com_body = to_body(self.props.center_of_mass);
        Ok((shape, inertia, com_body))
    }
}
