//! Any body: `rotviz inertia` against closed forms for primitives and bodies of parts, against
//! exact polyhedral integrals for meshes (OBJ and both STLs), and bad bodies and meshes told
//! apart by exit 2 with the place named.

use crate::common::{rotviz, scratch};

use std::path::Path;

use glam::{DMat3, DVec3};
use serde_json::Value;

const L_BRACKET: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/examples/l-bracket/l-bracket.toml"
);

fn inertia_of(scene: &Path) -> Value {
    let (code, out, err) = rotviz(&["inertia", "--json", scene.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).unwrap()
}

fn inertia_of_text(name: &str, text: &str) -> Value {
    let dir = scratch(name);
    let path = dir.join("scene.toml");
    std::fs::write(&path, text).unwrap();
    inertia_of(&path)
}

fn vec3(v: &Value) -> DVec3 {
    DVec3::new(
        v[0].as_f64().unwrap(),
        v[1].as_f64().unwrap(),
        v[2].as_f64().unwrap(),
    )
}

fn mat3(v: &Value) -> DMat3 {
    DMat3::from_cols(vec3(&v[0]), vec3(&v[1]), vec3(&v[2])).transpose()
}

/// |a − b| ≤ tol · max |b| over every entry.
fn close(a: DMat3, b: DMat3, tol: f64) -> bool {
    let scale = b
        .to_cols_array()
        .iter()
        .fold(1e-300f64, |m, x| m.max(x.abs()));
    (a - b)
        .to_cols_array()
        .iter()
        .all(|x| x.abs() <= tol * scale)
}

const MOTION: &str = "[motion]\ntype = \"torque_free\"\nomega = [0.1, 0.2, 1.0]\nduration = 1.0\n";

#[test]
fn primitives_have_their_closed_forms() {
    use std::f64::consts::PI;
    // (the part's keys, its volume, its moments per unit mass about its centre, own axes)
    let cases = [
        (
            "shape = \"box\"\nhalf_extents = [0.5, 0.3, 0.2]",
            8.0 * 0.5 * 0.3 * 0.2,
            DVec3::new(0.13, 0.29, 0.34) / 3.0,
        ),
        (
            "shape = \"cylinder\"\nradius = 0.4\nhalf_length = 0.9",
            2.0 * PI * 0.16 * 0.9,
            DVec3::new(0.04 + 0.27, 0.04 + 0.27, 0.08),
        ),
        (
            "shape = \"sphere\"\nradius = 0.7",
            4.0 / 3.0 * PI * 0.343,
            DVec3::splat(0.4 * 0.49),
        ),
        (
            "shape = \"ellipsoid\"\nsemi_axes = [0.3, 0.5, 0.9]",
            4.0 / 3.0 * PI * 0.135,
            DVec3::new(1.06, 0.9, 0.34) / 5.0,
        ),
    ];
    for (i, (keys, volume, per_mass)) in cases.iter().enumerate() {
        let text = format!(
            "[body]\n[[body.part]]\n{keys}\nposition = [0.2, -0.1, 0.3]\ndensity = 800.0\n{MOTION}"
        );
        let got = inertia_of_text(&format!("primitive-{i}"), &text);
        let mass = 800.0 * volume;
        assert!(
            (got["mass"].as_f64().unwrap() - mass).abs() <= 1e-12 * mass,
            "{keys}: {got}"
        );
        assert!((vec3(&got["center_of_mass"]) - DVec3::new(0.2, -0.1, 0.3)).length() < 1e-15);
        let tensor = mat3(&got["inertia_at_fixed_point"]);
        let want = DMat3::from_diagonal(*per_mass * mass);
        assert!(close(tensor, want, 1e-12), "{keys}: {tensor} vs {want}");
    }
}

#[test]
fn a_compound_body_has_the_parallel_axis_sum_and_its_principal_axes() {
    // The T-handle of the dzhanibekov preset, by hand: a bar along y (cylinder r = 0.09,
    // h = 0.6) at the origin and a stem along z (r = 0.08, h = 0.4) centred at z = −0.49.
    use std::f64::consts::PI;
    let (rho, bar, stem) = (1000.0, (0.09f64, 0.6f64), (0.08f64, 0.4f64));
    let mass = |(r, h): (f64, f64)| rho * 2.0 * PI * r * r * h;
    let (mb, ms) = (mass(bar), mass(stem));
    let across = |(r, h): (f64, f64), m: f64| m * (r * r / 4.0 + h * h / 3.0);
    let along = |(r, _): (f64, f64), m: f64| m * r * r / 2.0;
    let m = mb + ms;
    let zc = ms * -0.49 / m;
    // About the centre of mass: the bar at distance −zc along z, the stem at −0.49 − zc.
    let (db, ds) = (-zc, -0.49 - zc);
    let ixx = across(bar, mb) + mb * db * db + across(stem, ms) + ms * ds * ds;
    let iyy = along(bar, mb) + mb * db * db + across(stem, ms) + ms * ds * ds;
    let izz = across(bar, mb) + along(stem, ms);
    let got = inertia_of(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/dzhanibekov.toml"));
    assert!((got["mass"].as_f64().unwrap() - m).abs() <= 1e-12 * m);
    assert!((vec3(&got["center_of_mass"]) - DVec3::new(0.0, 0.0, zc)).length() <= 1e-12);
    let want = DMat3::from_diagonal(DVec3::new(ixx, iyy, izz));
    assert!(
        close(mat3(&got["inertia_at_fixed_point"]), want, 1e-12),
        "{got}"
    );
    // Principal moments ascending, with unit, right-handed axes; the body axes are the model's
    // (the parts are already aligned) and z′, the stem, is the intermediate axis.
    let mut sorted = [ixx, iyy, izz];
    sorted.sort_by(f64::total_cmp);
    let moments = vec3(&got["principal_moments"]);
    assert!((moments - DVec3::from_array(sorted)).abs().max_element() <= 1e-12 * sorted[2]);
    let axes = mat3(&got["principal_axes"]);
    assert!((axes.determinant() - 1.0).abs() < 1e-13);
    assert!(close(mat3(&got["body_axes"]), DMat3::IDENTITY, 1e-14));
    let body = vec3(&got["body_moments"]);
    assert!(
        body.z > body.min_element() && body.z < body.max_element(),
        "{body}"
    );
}

#[test]
fn a_mesh_has_the_exact_mass_properties_of_its_polyhedron() {
    // The L-bracket is two boxes: [0, 1]×[−0.2, 0.2]×[0, 0.25] and [0, 0.25]×[−0.2, 0.2]×[0.25, 1].
    let parts = "[body]\n[[body.part]]\nshape = \"box\"\nhalf_extents = [0.5, 0.2, 0.125]\n\
                 position = [0.5, 0.0, 0.125]\ndensity = 2700.0\n[[body.part]]\nshape = \"box\"\n\
                 half_extents = [0.125, 0.2, 0.375]\nposition = [0.125, 0.0, 0.625]\ndensity = 2700.0\n";
    let want = inertia_of_text("l-parts", &format!("{parts}{MOTION}"));
    let mesh = inertia_of(Path::new(L_BRACKET));
    let (a, b) = (
        mesh["mass"].as_f64().unwrap(),
        want["mass"].as_f64().unwrap(),
    );
    assert!((a - b).abs() <= 1e-12 * b, "mass: {a} vs {b}");
    assert!((vec3(&mesh["center_of_mass"]) - vec3(&want["center_of_mass"])).length() <= 1e-12);
    for key in ["inertia_at_fixed_point", "body_axes"] {
        assert!(
            close(mat3(&mesh[key]), mat3(&want[key]), 1e-12),
            "{key}: {mesh} vs {want}"
        );
    }
    // The chapter's sign of a product of inertia: from the centre of mass the two arms lie where
    // (x − xc)(z − zc) < 0, so I_xz = −Σ m (x − xc)(z − zc) > 0.
    assert!(mat3(&mesh["inertia_at_fixed_point"]).z_axis.x > 0.0);

    // The same solid as ASCII STL gives the same numbers; as binary STL too, to the rounding of
    // its corners to f32 (0.2 is not a binary fraction: 1.5e-8 of the mass).
    let obj =
        std::fs::read_to_string(Path::new(L_BRACKET).with_file_name("l-bracket.obj")).unwrap();
    let triangles = obj_triangles(&obj);
    let dir = scratch("l-stl");
    std::fs::write(dir.join("binary.stl"), binary_stl(&triangles)).unwrap();
    std::fs::write(dir.join("ascii.stl"), ascii_stl(&triangles)).unwrap();
    for (file, tolerance) in [("ascii.stl", 1e-12), ("binary.stl", 1e-7)] {
        let scene = dir.join(format!("{file}.toml"));
        std::fs::write(
            &scene,
            format!("[body]\nmesh = \"{file}\"\ndensity = 2700.0\n{MOTION}"),
        )
        .unwrap();
        let got = inertia_of(&scene);
        assert!(
            close(
                mat3(&got["inertia_at_fixed_point"]),
                mat3(&want["inertia_at_fixed_point"]),
                tolerance
            ),
            "{file}: {got}"
        );
    }
}

fn obj_triangles(obj: &str) -> Vec<[[f64; 3]; 3]> {
    let mut v: Vec<[f64; 3]> = Vec::new();
    let mut t = Vec::new();
    for line in obj.lines() {
        let w: Vec<&str> = line.split_whitespace().collect();
        match w.first() {
            Some(&"v") => v.push([
                w[1].parse().unwrap(),
                w[2].parse().unwrap(),
                w[3].parse().unwrap(),
            ]),
            Some(&"f") => {
                let i = |k: usize| v[w[k].parse::<usize>().unwrap() - 1];
                t.push([i(1), i(2), i(3)]);
            }
            _ => {}
        }
    }
    t
}

fn binary_stl(triangles: &[[[f64; 3]; 3]]) -> Vec<u8> {
    let mut out = vec![b' '; 80];
    out.extend((triangles.len() as u32).to_le_bytes());
    for t in triangles {
        out.extend([0u8; 12]);
        for p in t {
            for c in p {
                out.extend((*c as f32).to_le_bytes());
            }
        }
        out.extend([0u8; 2]);
    }
    out
}

fn ascii_stl(triangles: &[[[f64; 3]; 3]]) -> String {
    let mut s = String::from("solid bracket\n");
    for t in triangles {
        s.push_str("  facet normal 0 0 0\n    outer loop\n");
        for p in t {
            s.push_str(&format!("      vertex {} {} {}\n", p[0], p[1], p[2]));
        }
        s.push_str("    endloop\n  endfacet\n");
    }
    s + "endsolid bracket\n"
}

/// Runs `rotviz inertia` on a scene whose mesh file is `mesh` (written beside it as `name`):
/// the exit code and standard error.
fn with_mesh(test: &str, name: &str, mesh: &[u8]) -> (i32, String) {
    let dir = scratch(test);
    std::fs::write(dir.join(name), mesh).unwrap();
    let scene = dir.join("scene.toml");
    std::fs::write(
        &scene,
        format!("[body]\nmesh = \"{name}\"\nmass = 2.0\n{MOTION}"),
    )
    .unwrap();
    let (code, _, err) = rotviz(&["inertia", scene.to_str().unwrap()]);
    (code, err)
}

#[test]
fn bad_meshes_are_refused_naming_the_file_and_the_first_bad_triangle() {
    let obj =
        std::fs::read_to_string(Path::new(L_BRACKET).with_file_name("l-bracket.obj")).unwrap();
    let good = obj_triangles(&obj);
    let obj_of = |t: &[[[f64; 3]; 3]]| -> Vec<u8> {
        let mut s = String::new();
        for tri in t {
            for p in tri {
                s.push_str(&format!("v {} {} {}\n", p[0], p[1], p[2]));
            }
        }
        for k in 0..t.len() {
            s.push_str(&format!("f {} {} {}\n", 3 * k + 1, 3 * k + 2, 3 * k + 3));
        }
        s.into_bytes()
    };
    // Each: the mesh, and what the message must say.
    let mut open = good.clone();
    open.remove(5);
    let mut flipped = good.clone();
    flipped[7].swap(1, 2);
    let inward: Vec<_> = good.iter().map(|t| [t[0], t[2], t[1]]).collect();
    let mut nan = good.clone();
    nan[3][1][0] = f64::NAN;
    let cases: Vec<(&str, Vec<u8>, Vec<&str>)> = vec![
        (
            "open.obj",
            obj_of(&open),
            vec!["open.obj", "the mesh is open", "no neighbour"],
        ),
        (
            "flipped.obj",
            obj_of(&flipped),
            vec!["flipped.obj", "triangle 8", "same direction"],
        ),
        (
            "inward.stl",
            binary_stl(&inward),
            vec!["inward.stl", "volume of -", "wound inward"],
        ),
        (
            "nan.stl",
            ascii_stl(&nan).into_bytes(),
            vec!["nan.stl", "triangle 4: a coordinate is not finite"],
        ),
        (
            "short.stl",
            b"solid x\nfacet normal 0 0 0\nouter loop\nvertex 0 0\n".to_vec(),
            vec!["line 4: `vertex` needs three numbers"],
        ),
        ("shape.ply", obj_of(&good), vec!["STL (.stl", "OBJ (.obj)"]),
        ("missing.obj", Vec::new(), vec!["at least 4 triangles"]),
    ];
    for (name, bytes, wants) in cases {
        let (code, err) = with_mesh(&format!("bad-{name}"), name, &bytes);
        assert_eq!(code, 2, "{name}: {err}");
        for want in wants {
            assert!(err.contains(want), "{name}: {want:?} not in {err}");
        }
        // The scene's line and column of `mesh`.
        assert!(err.contains("scene.toml:2:8"), "{name}: {err}");
    }
    // Over the triangle limit (an OBJ of 1 000 001 faces on one triangle's corners).
    let mut big = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    big.push_str(&"f 1 2 3\n".repeat(1_000_001));
    let (code, err) = with_mesh("bad-big", "big.obj", big.as_bytes());
    assert_eq!(code, 2);
    assert!(err.contains("over the limit of 1000000"), "{err}");
    // Over the file size limit (a sparse file: nothing is written).
    let dir = scratch("bad-huge");
    std::fs::File::create(dir.join("huge.stl"))
        .unwrap()
        .set_len(65 << 20)
        .unwrap();
    let scene = dir.join("scene.toml");
    std::fs::write(
        &scene,
        format!("[body]\nmesh = \"huge.stl\"\nmass = 2.0\n{MOTION}"),
    )
    .unwrap();
    let (code, _, err) = rotviz(&["inertia", scene.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("larger than 64 MiB"), "{err}");
    // The good mesh, written the same way, passes; a missing one is named.
    let (code, err) = with_mesh("bad-none", "present.obj", &obj_of(&good));
    assert_eq!(code, 0, "{err}");
    let dir = scratch("bad-absent");
    std::fs::write(
        dir.join("scene.toml"),
        format!("[body]\nmesh = \"absent.obj\"\nmass = 2.0\n{MOTION}"),
    )
    .unwrap();
    let (code, _, err) = rotviz(&["inertia", dir.join("scene.toml").to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("absent.obj: cannot read the mesh"), "{err}");
}

#[test]
fn bad_bodies_and_torques_are_exit_2_at_their_key() {
    let part = "[[body.part]]\nshape = \"sphere\"\nradius = 0.5\nmass = 1.0\n";
    let cases: Vec<(String, &str)> = vec![
        (format!("[body]\nhalf_extents = [1.0, 1.0, 1.0]\nmass = 1.0\n{part}{MOTION}"), "give exactly one"),
        ("[body]\n[[body.part]]\nshape = \"cylindre\"\nradius = 0.5\nmass = 1.0\n".to_string() + MOTION, "did you mean `cylinder`?"),
        ("[body]\n[[body.part]]\nshape = \"cylinder\"\nradius = 0.5\nmass = 1.0\n".to_string() + MOTION, "a cylinder part needs `half_length`"),
        ("[body]\n[[body.part]]\nshape = \"sphere\"\nradius = 0.5\nhalf_length = 1.0\nmass = 1.0\n".to_string() + MOTION, "`half_length` does not apply to a sphere part"),
        ("[body]\n[[body.part]]\nshape = \"sphere\"\nradius = 0.5\nmass = 1.0\ndensity = 3.0\n".to_string() + MOTION, "not both"),
        ("[body]\n[[body.part]]\nshape = \"sphere\"\nradius = 0.5\n".to_string() + MOTION, "needs `mass` or `density`"),
        (format!("[body]\nmass = 3.0\n{part}{MOTION}"), "takes `mass` in each `[[body.part]]`"),
        (format!("[body]\ninertia_tensor = [[1.0, 0.2, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]\n{part}{MOTION}"), "must be symmetric"),
        (format!("[body]\ninertia_tensor = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 3.0]]\n{part}{MOTION}"), "triangle inequality"),
        (format!("[body]\n{part}[motion]\ntype = \"heavy_top\"\ncom_distance = 0.5\nduration = 1.0\n"), "for a body of parts or a mesh on a pivot"),
        (format!("[body]\n{part}[motion]\ntype = \"rigid_body\"\ngravity = 9.81\nduration = 1.0\n"), "`gravity` acts about a `pivot`"),
        (format!("[body]\n{part}[motion]\ntype = \"rigid_body\"\ntorque = [1.0, 0.0, 0.0]\ntorque_frame = \"world\"\nduration = 1.0\n"), "`torque_frame` is \"body\""),
        (format!("[body]\n{part}[motion]\ntype = \"rigid_body\"\nduration = 1.0\n[[motion.impulse]]\nat = 2.0\nangular_impulse = [1.0, 0.0, 0.0]\n"), "0 to 1 s, got 2"),
        (format!("[body]\n{part}[motion]\ntype = \"torque_free\"\ntorque = [1.0, 0.0, 0.0]\nduration = 1.0\n"), "`torque` does not apply to motion type `torque_free`"),
    ];
    for (i, (text, want)) in cases.iter().enumerate() {
        let dir = scratch(&format!("bad-body-{i}"));
        let path = dir.join("scene.toml");
        std::fs::write(&path, text).unwrap();
        let (code, _, err) = rotviz(&["inertia", path.to_str().unwrap()]);
        assert_eq!(code, 2, "case {i}: {err}");
        assert!(err.contains(want), "case {i}: {want:?} not in {err}");
        // Every one names a line and column of the scene.
        assert!(err.contains("scene.toml:"), "case {i}: {err}");
        assert!(
            err.split("scene.toml:")
                .nth(1)
                .and_then(|r| r.split(':').next())
                .is_some_and(|l| l.parse::<usize>().is_ok()),
            "case {i}: no line in {err}"
        );
    }
}

#[test]
fn scenes_without_a_folder_read_no_mesh() {
    // The service and presets parse text: a mesh by path is refused, not read from the
    // server's working folder.
    let text = format!(
        "[body]\nmesh = \"{}\"\nmass = 1.0\n{MOTION}",
        L_BRACKET.replace(".toml", ".obj")
    );
    let err = rotviz_core::scene::Scene::parse(&text, "request", "request").unwrap_err();
    assert!(
        err.to_string().contains("reads no files of its own"),
        "{err}"
    );
}

#[test]
fn a_rigid_body_on_a_pivot_keeps_its_energy_frame_by_frame() {
    // The gyroscope preset: gravity about the pivot, no other torque; the simulate output's
    // energy (kinetic + potential) stays put, and L·ẑ too.
    let (code, out, err) = rotviz(&["simulate", "--preset", "gyroscope", "--format", "csv"]);
    assert_eq!(code, 0, "{err}");
    let rows: Vec<Vec<f64>> = out
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 361);
    let (e0, lz0) = (rows[0][10], rows[0][9]);
    for r in &rows {
        assert!(
            (r[10] - e0).abs() <= 1e-10 * e0.abs(),
            "t = {}: E {} vs {e0}",
            r[0],
            r[10]
        );
        assert!(
            (r[9] - lz0).abs() <= 1e-10 * lz0.abs(),
            "t = {}: Lz {} vs {lz0}",
            r[0],
            r[9]
        );
    }
    // And it precesses: φ, the axle's azimuth, turns by more than a radian over the run.
    let turned = (rows[360][1] - rows[0][1]).abs();
    assert!(turned > 1.0, "φ turned by {turned}");
}

#[test]
fn the_inertia_ellipsoid_of_any_body_has_semi_axes_as_one_over_root_i() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/dzhanibekov.toml"),
    )
    .unwrap()
    .replace("[figure]\n", "[figure]\ninertia_ellipsoid = true\n");
    let scene = rotviz_core::scene::Scene::parse(&text, "t.toml", "t").unwrap();
    let motion = scene.build_motion().unwrap();
    let t = 1.3;
    let frame = rotviz_core::figure::Figure::new(&scene, &motion).frame(&motion, t);
    let plain = rotviz_core::scene::preset("dzhanibekov").unwrap();
    let plain_frame = rotviz_core::figure::Figure::new(&plain, &motion).frame(&motion, t);
    assert_eq!(frame.meshes.len(), plain_frame.meshes.len() + 1);
    // The one mesh more: its reach along each body axis goes as 1/√I.
    let ellipsoid = frame
        .meshes
        .iter()
        .find(|m| !plain_frame.meshes.contains(m))
        .unwrap();
    let a = motion.state(t).orientation;
    let reach: Vec<f64> = (0..3)
        .map(|k| {
            let axis = a.row(k).as_vec3();
            ellipsoid
                .triangles
                .iter()
                .flatten()
                .map(|p| p.dot(axis) as f64)
                .fold(0.0, f64::max)
        })
        .collect();
    let i = scene.body.moments;
    for k in 1..3 {
        let want = (i[0] / i[k]).sqrt();
        let got = reach[k] / reach[0];
        assert!(
            (got - want).abs() < 0.02 * want,
            "axis {k}: {got} vs {want}"
        );
    }
}

#[test]
fn a_rigid_body_without_torque_is_the_exact_torque_free_motion() {
    let free = rotviz_core::scene::preset("dzhanibekov").unwrap();
    let text = free
        .source
        .replace("type = \"torque_free\"", "type = \"rigid_body\"");
    let rigid = rotviz_core::scene::Scene::parse(&text, "t.toml", "t").unwrap();
    let (a, b) = (free.build_motion().unwrap(), rigid.build_motion().unwrap());
    assert!(matches!(b, rotviz_core::dynamics::Motion::TorqueFree(_)));
    for t in [0.0, 3.3, 16.0] {
        assert_eq!(a.state(t), b.state(t));
    }
    // What simulate says is conserved follows the torques.
    let conserved = |preset: &str| {
        let (code, out, err) = rotviz(&["simulate", "--format", "json", "--preset", preset]);
        assert_eq!(code, 0, "{err}");
        let json: Value = serde_json::from_str(&out).unwrap();
        json["header"]["invariants"]["conserved"].clone()
    };
    assert_eq!(
        conserved("gyroscope"),
        serde_json::json!(["energy", "angular_momentum_z"])
    );
    assert_eq!(conserved("satellite-spin-up"), serde_json::json!([]));
}
