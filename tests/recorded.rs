//! Recorded motion (`type = "recorded"`): a rotviz motion written out by `rotviz simulate`,
//! read back in each format, gives the same A at every sample time and the SLERP of the
//! neighbours between them; bad data is an error at its line.

use std::path::Path;

use crate::common::{rotviz, scratch};

/// The motion written out: torque-free, 40 frames a second (so EuRoC's nanoseconds are whole).
const SOURCE: &str = r#"
name = "source"
[body]
half_extents = [1.0, 0.7, 0.4]
mass = 2.0
[motion]
type = "torque_free"
euler_deg = [10.0, 40.0, -20.0]
omega = [0.8, -0.3, 2.1]
duration = 3.0
[output]
fps = 40.0
"#;

/// t and A (row by row) at each row of `rotviz simulate`'s CSV.
fn simulated(csv: &str) -> Vec<(f64, [f64; 9])> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let at = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (t, a11) = (at("t"), at("a11"));
    lines
        .map(|line| {
            let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            (v[t], std::array::from_fn(|k| v[a11 + k]))
        })
        .collect()
}

fn simulate(scene: &Path) -> Vec<(f64, [f64; 9])> {
    let (code, out, err) = rotviz(&["simulate", scene.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    simulated(&out)
}

/// The unit quaternion (w, x, y, z) of a rotation matrix given row by row (Shepperd's method).
fn quaternion(m: [f64; 9]) -> [f64; 4] {
    let [m00, m01, m02, m10, m11, m12, m20, m21, m22] = m;
    let trace = m00 + m11 + m22;
    let q = if trace > 0.0 {
        let s = 2.0 * (1.0 + trace).sqrt();
        [0.25 * s, (m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s]
    } else if m00 > m11 && m00 > m22 {
        let s = 2.0 * (1.0 + m00 - m11 - m22).sqrt();
        [(m21 - m12) / s, 0.25 * s, (m01 + m10) / s, (m02 + m20) / s]
    } else if m11 > m22 {
        let s = 2.0 * (1.0 + m11 - m00 - m22).sqrt();
        [(m02 - m20) / s, (m01 + m10) / s, 0.25 * s, (m12 + m21) / s]
    } else {
        let s = 2.0 * (1.0 + m22 - m00 - m11).sqrt();
        [(m10 - m01) / s, (m02 + m20) / s, (m12 + m21) / s, 0.25 * s]
    };
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    q.map(|v| v / n)
}

fn transpose(a: [f64; 9]) -> [f64; 9] {
    [a[0], a[3], a[6], a[1], a[4], a[7], a[2], a[5], a[8]]
}

fn largest_difference(a: &[f64; 9], b: &[f64; 9]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Every sample time's A equals the source's, to `tolerance`.
fn assert_same(name: &str, source: &[(f64, [f64; 9])], read: &[(f64, [f64; 9])], tolerance: f64) {
    assert_eq!(source.len(), read.len(), "{name}: frames");
    for ((t, a), (t2, b)) in source.iter().zip(read) {
        assert_eq!(t, t2, "{name}");
        let off = largest_difference(a, b);
        assert!(off < tolerance, "{name}: A differs by {off:e} at t = {t}");
    }
}

fn recorded_scene(dir: &Path, name: &str, motion: &str) -> std::path::PathBuf {
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(
        &path,
        format!(
            "name = \"{name}\"\n[body]\nhalf_extents = [1.0, 0.7, 0.4]\nmass = 2.0\n[motion]\ntype = \"recorded\"\n{motion}\n[output]\nfps = 40.0\n"
        ),
    )
    .unwrap();
    path
}

#[test]
fn a_simulated_motion_read_back_in_each_format_is_the_same_at_every_sample() {
    let dir = scratch("recorded-round-trip");
    let source_scene = dir.join("source.toml");
    std::fs::write(&source_scene, SOURCE).unwrap();
    let (code, csv, err) = rotviz(&["simulate", source_scene.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    std::fs::write(dir.join("simulated.csv"), &csv).unwrap();
    let source = simulated(&csv);
    assert_eq!(source.len(), 121);

    // The simulation's own CSV: A as a matrix (it maps space to body), and the Euler angles.
    let matrix = recorded_scene(
        &dir,
        "matrix",
        "file = \"simulated.csv\"\ntime = \"t\"\nmatrix = [\"a11\", \"a12\", \"a13\", \"a21\", \"a22\", \"a23\", \"a31\", \"a32\", \"a33\"]\nmaps = \"space_to_body\"",
    );
    assert_same("matrix", &source, &simulate(&matrix), 1e-12);
    let euler = recorded_scene(
        &dir,
        "euler",
        "file = \"simulated.csv\"\neuler = [\"phi\", \"theta\", \"psi\"]",
    );
    assert_same("euler", &source, &simulate(&euler), 1e-12);

    // Quaternions of R = Aᵀ (body to space), the file's columns x, y, z, w in that order.
    let mut by_columns = String::from("time,qx,qy,qz,qw\n");
    let mut tum = String::from("# timestamp tx ty tz qx qy qz qw\n");
    let mut euroc = String::from(
        "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []\n",
    );
    for (k, (t, a)) in source.iter().enumerate() {
        let [w, x, y, z] = quaternion(transpose(*a));
        by_columns += &format!("{t:?},{x:?},{y:?},{z:?},{w:?}\n");
        // Whatever the sign: q and −q are one rotation.
        let s = if k % 3 == 0 { -1.0 } else { 1.0 };
        tum += &format!(
            "{t:?} 1.0 2.0 3.0 {:?} {:?} {:?} {:?}\n",
            s * x,
            s * y,
            s * z,
            s * w
        );
        euroc += &format!(
            "{},0,0,0,{w:?},{x:?},{y:?},{z:?}\n",
            1_403_636_579_000_000_000u64 + 25_000_000 * k as u64
        );
    }
    std::fs::write(dir.join("q.csv"), by_columns).unwrap();
    std::fs::write(dir.join("traj.tum"), tum).unwrap();
    std::fs::write(dir.join("data.csv"), euroc).unwrap();
    let q = recorded_scene(
        &dir,
        "quaternion",
        "file = \"q.csv\"\nquaternion = [\"qw\", \"qx\", \"qy\", \"qz\"]",
    );
    assert_same("quaternion", &source, &simulate(&q), 1e-12);
    let tum = recorded_scene(&dir, "tum", "file = \"traj.tum\"");
    assert_same("tum", &source, &simulate(&tum), 1e-12);
    // EuRoC's header says what it is; its nanoseconds are kept whole.
    let euroc = recorded_scene(&dir, "euroc", "file = \"data.csv\"");
    assert_same("euroc", &source, &simulate(&euroc), 1e-12);

    // Between samples, the SLERP of the two beside it: drawn at twice the rate, every other
    // frame is a midpoint, found here from the matrices alone (Rodrigues' formula).
    let doubled = std::fs::read_to_string(&tum)
        .unwrap()
        .replace("fps = 40.0", "fps = 80.0");
    std::fs::write(&tum, doubled).unwrap();
    let fine = simulate(&tum);
    assert_eq!(fine.len(), 241);
    for k in 0..source.len() - 1 {
        let (ra, rb) = (transpose(source[k].1), transpose(source[k + 1].1));
        let mid = transpose((M(ra) * half_way(M(ra).transpose() * M(rb))).0);
        let (t, drawn) = fine[2 * k + 1];
        assert!((t - 0.5 * (source[k].0 + source[k + 1].0)).abs() < 1e-15);
        let off = largest_difference(&mid, &drawn);
        assert!(
            off < 1e-12,
            "the midpoint after t = {} differs by {off:e}",
            source[k].0
        );
    }
}

/// A 3×3 matrix for the midpoint's arithmetic.
#[derive(Clone, Copy)]
struct M([f64; 9]);

impl M {
    fn transpose(self) -> M {
        M(transpose(self.0))
    }
}

impl std::ops::Mul for M {
    type Output = M;
    fn mul(self, b: M) -> M {
        let a = self.0;
        M(std::array::from_fn(|k| {
            let (i, j) = (k / 3, k % 3);
            (0..3).map(|n| a[3 * i + n] * b.0[3 * n + j]).sum()
        }))
    }
}

/// The rotation half way along `d`: its axis, half its angle (Rodrigues' formula).
fn half_way(d: M) -> M {
    let a = d.0;
    let angle = (((a[0] + a[4] + a[8]) - 1.0) / 2.0).clamp(-1.0, 1.0).acos();
    let axis = [a[7] - a[5], a[2] - a[6], a[3] - a[1]];
    let n = axis.iter().map(|v| v * v).sum::<f64>().sqrt();
    let [x, y, z] = axis.map(|v| v / n);
    let h = 0.5 * angle;
    let (s, c) = h.sin_cos();
    let v = 1.0 - c;
    M([
        c + x * x * v,
        x * y * v - z * s,
        x * z * v + y * s,
        y * x * v + z * s,
        c + y * y * v,
        y * z * v - x * s,
        z * x * v - y * s,
        z * y * v + x * s,
        c + z * z * v,
    ])
}

/// Bad data is an error at its place, nothing drawn: each case's scene keys, the file, and
/// what the message must say.
#[test]
fn bad_data_is_an_error_at_its_line() {
    let dir = scratch("recorded-bad");
    let cases: [(&str, &str, &str, &[&str]); 10] = [
        (
            "missing",
            "t,q_w,qx,qy,qz\n0,1,0,0,0\n1,1,0,0,0\n",
            "quaternion = [\"qw\", \"qx\", \"qy\", \"qz\"]",
            &["no column `qw` (did you mean `q_w`?)", "`t`, `q_w`, `qx`"],
        ),
        (
            "text",
            "t,qw,qx,qy,qz\n0,1,0,0,0\n1,one,0,0,0\n",
            "",
            &["line 3: `qw` (column 2) is not a number: \"one\""],
        ),
        (
            "nan",
            "t,qw,qx,qy,qz\n0,1,0,0,0\n1,nan,0,0,0\n",
            "",
            &["line 3: `qw` (column 2) is NaN"],
        ),
        (
            "back",
            "t,qw,qx,qy,qz\n0,1,0,0,0\n2,1,0,0,0\n1,1,0,0,0\n",
            "max_gap = 5.0",
            &["line 4: time does not increase: 1 after 2"],
        ),
        (
            "norm",
            "t,qw,qx,qy,qz\n0,1,0,0,0\n1,1.1,0,0,0\n",
            "",
            &["line 3: the quaternion [1.1, 0, 0, 0] (w, x, y, z) has norm 1.1"],
        ),
        (
            "gap",
            "t,qw,qx,qy,qz\n0,1,0,0,0\n0.5,1,0,0,0\n3,1,0,0,0\n",
            "",
            &["line 4: a gap of 2.5 s", "gaps = \"hold\""],
        ),
        (
            "shear",
            "t,a,b,c,d,e,f,g,h,i\n0,1,0,0,0,1,0,0,0,1\n1,1,0.1,0,0,1,0,0,0,1\n",
            "matrix = [\"a\", \"b\", \"c\", \"d\", \"e\", \"f\", \"g\", \"h\", \"i\"]",
            &["line 3: the matrix is not a rotation"],
        ),
        (
            "mirror",
            "t,a,b,c,d,e,f,g,h,i\n0,1,0,0,0,1,0,0,0,1\n1,-1,0,0,0,1,0,0,0,1\n",
            "matrix = [\"a\", \"b\", \"c\", \"d\", \"e\", \"f\", \"g\", \"h\", \"i\"]",
            &["line 3: the matrix has determinant −1"],
        ),
        (
            "no-time",
            "when,qw,qx,qy,qz\n0,1,0,0,0\n",
            "",
            &["no time column", "`rate`"],
        ),
        (
            "one",
            "t,qw,qx,qy,qz\n0,1,0,0,0\n",
            "",
            &["at least two samples, got 1"],
        ),
    ];
    for (name, data, keys, expected) in cases {
        std::fs::write(dir.join(format!("{name}.csv")), data).unwrap();
        let scene = recorded_scene(&dir, name, &format!("file = \"{name}.csv\"\n{keys}"));
        let (code, _, err) = rotviz(&["simulate", scene.to_str().unwrap()]);
        assert_eq!(code, 2, "{name}: {err}");
        // At the `file` key's line of the scene, naming the file.
        assert!(err.contains(&format!("{name}.toml:7:8: ")), "{name}: {err}");
        for e in expected {
            assert!(err.contains(e), "{name}: wanted {e:?} in {err}");
        }
    }
    // Gaps held: drawn, the last sample before the gap standing still across it.
    let scene = recorded_scene(&dir, "held", "file = \"gap.csv\"\ngaps = \"hold\"");
    assert_eq!(rotviz(&["simulate", scene.to_str().unwrap()]).0, 0);
}

/// A quaternion order that looks wrong (w near 0, another near ±1) is drawn as declared, with
/// a warning that names the likely order; inline samples need no file, and the service's
/// scenes (no folder) cannot read one.
#[test]
fn a_likely_wrong_order_warns_and_inline_samples_stand_alone() {
    let dir = scratch("recorded-order");
    std::fs::write(
        dir.join("xyzw.csv"),
        "t,x,y,z,w\n0,0,0,0,1\n1,0,0,0.0998,0.995\n",
    )
    .unwrap();
    let scene = recorded_scene(
        &dir,
        "order",
        "file = \"xyzw.csv\"\nquaternion = [\"x\", \"y\", \"z\", \"w\"]",
    );
    let (code, _, err) = rotviz(&["simulate", scene.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning: ") && err.contains("quaternion = [\"w\", \"x\", \"y\", \"z\"]"),
        "{err}"
    );

    let inline = "[body]\nhalf_extents = [1.0, 0.7, 0.4]\nmass = 2.0\n[motion]\ntype = \"recorded\"\nsamples = [[0.0, 1, 0, 0, 0], [1.0, 0.0, 0.0, 0.0, 1.0]]\n";
    let scene = rotviz::Scene::parse(inline, "inline", "inline").unwrap();
    assert_eq!(scene.duration, 1.0);
    let motion = scene.build_motion().unwrap();
    // Half way round z by SLERP: 90°.
    let a = motion.orientation(0.5);
    assert!(
        (a.x_axis.y + 1.0).abs() < 1e-15 && a.x_axis.x.abs() < 1e-15,
        "{a}"
    );
    let from_file = "[body]\nhalf_extents = [1.0, 0.7, 0.4]\nmass = 2.0\n[motion]\ntype = \"recorded\"\nfile = \"flight.csv\"\n";
    let e = rotviz::Scene::parse(from_file, "served", "served")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("reads no files") && e.contains("samples = [[t, w, x, y, z]"),
        "{e}"
    );
    // A key of another motion, and `duration`, are refused.
    let e = rotviz::Scene::parse(&format!("{inline}gravity = 9.8\n"), "x", "x")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("`gravity` does not apply to motion type `recorded`"),
        "{e}"
    );
    let e = rotviz::Scene::parse(&format!("{inline}duration = 2.0\n"), "x", "x")
        .unwrap_err()
        .to_string();
    assert!(e.contains("lasts as long as its samples"), "{e}");
}

/// A recorded scene draws as any other: a still as PNG and SVG, with ω and its trail.
#[test]
fn a_recorded_scene_renders_raster_and_vector() {
    let dir = scratch("recorded-render");
    let mut rows = String::from("time_us,qw,qx,qy,qz\n");
    for k in 0..=200 {
        let t = k as f64 / 100.0;
        let (s, c) = (0.5 * std::f64::consts::PI * t).sin_cos();
        rows += &format!("{},{c},{s},0,0\n", k * 10_000);
    }
    std::fs::write(dir.join("roll.csv"), rows).unwrap();
    let scene = recorded_scene(
        &dir,
        "roll",
        "file = \"roll.csv\"\ntime = \"time_us\"\ntime_unit = \"us\"\nspeed = 0.5",
    );
    for ext in ["png", "svg"] {
        let out = dir.join(format!("roll.{ext}"));
        let (code, _, err) = rotviz(&[
            "render",
            scene.to_str().unwrap(),
            "--still",
            "2",
            "--size",
            "320x180",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
        assert!(std::fs::metadata(&out).unwrap().len() > 1000);
    }
    // speed 0.5: 2 s of data last 4 s; ω is per second of data (π rad/s about x).
    let frames = simulate_with_omega(&scene);
    assert_eq!(frames.last().unwrap().0, 4.0);
    let (_, w) = frames[frames.len() / 2];
    assert!(
        (w[0] - std::f64::consts::PI).abs() < 1e-9 && w[1].abs() < 1e-9,
        "{w:?}"
    );
}

fn simulate_with_omega(scene: &Path) -> Vec<(f64, [f64; 3])> {
    let (code, out, err) = rotviz(&["simulate", scene.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    out.lines()
        .skip(1)
        .map(|line| {
            let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            (v[0], [v[4], v[5], v[6]])
        })
        .collect()
}

/// A log where a scene is expected is drawn with the scene `rotviz scene` prints: the same
/// frame from either, and a long log sped up to last 20 s.
#[test]
fn a_log_given_for_a_scene_is_drawn_with_the_scene_rotviz_scene_prints() {
    let dir = scratch("recorded-log-scene");
    let mut rows = String::from("# timestamp tx ty tz qx qy qz qw\n");
    for k in 0..=600 {
        let t = k as f64 / 10.0;
        let (s, c) = (0.05 * t).sin_cos();
        rows += &format!("{t:?} 0 0 0 {s:?} 0 0 {c:?}\n");
    }
    let log = dir.join("long.tum");
    std::fs::write(&log, rows).unwrap();
    let (code, text, err) = rotviz(&["scene", log.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        text.contains("type = \"recorded\"\nfile = \"long.tum\"\n")
            && text.contains("speed = 3.0\n"),
        "{text}"
    );
    let edited = dir.join("long.toml");
    std::fs::write(&edited, &text).unwrap();
    let still = |scene: &Path, out: &str| {
        let out = dir.join(out);
        let (code, _, err) = rotviz(&[
            "render",
            scene.to_str().unwrap(),
            "--still",
            "10",
            "--size",
            "320x180",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
        (std::fs::read(out).unwrap(), err)
    };
    let (from_log, said) = still(&log, "log.png");
    assert!(
        said.contains("default scene") && said.contains("60.000 s of data at speed 3.000, 20 s"),
        "{said}"
    );
    assert_eq!(from_log, still(&edited, "scene.png").0);
    let (code, _, err) = rotviz(&["scene", edited.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("not a log by its name"), "{err}");
}

/// A ULog file written here from the format's specification (docs.px4.io, "ULog File
/// Format"): the header, the flag bits, the formats, the subscriptions, then data messages.
fn ulog(attitude: &[(u64, [f32; 4])], rates: &[(u64, [f32; 3])]) -> Vec<u8> {
    fn message(out: &mut Vec<u8>, kind: u8, payload: &[u8]) {
        out.extend((payload.len() as u16).to_le_bytes());
        out.push(kind);
        out.extend(payload);
    }
    let mut out = vec![0x55, 0x4c, 0x6f, 0x67, 0x01, 0x12, 0x35, 1];
    out.extend(0u64.to_le_bytes());
    message(&mut out, b'B', &[0; 40]);
    message(
        &mut out,
        b'F',
        b"vehicle_attitude:uint64_t timestamp;float[4] q;",
    );
    message(
        &mut out,
        b'F',
        b"vehicle_angular_velocity:uint64_t timestamp;float[3] xyz;",
    );
    message(&mut out, b'A', b"\x00\x00\x00vehicle_attitude");
    message(&mut out, b'A', b"\x00\x01\x00vehicle_angular_velocity");
    for (t, q) in attitude {
        let mut payload = 0u16.to_le_bytes().to_vec();
        payload.extend(t.to_le_bytes());
        q.iter().for_each(|v| payload.extend(v.to_le_bytes()));
        message(&mut out, b'D', &payload);
    }
    for (t, w) in rates {
        let mut payload = 1u16.to_le_bytes().to_vec();
        payload.extend(t.to_le_bytes());
        w.iter().for_each(|v| payload.extend(v.to_le_bytes()));
        message(&mut out, b'D', &payload);
    }
    out
}

/// A (passive, row by row) of the unit quaternion w, x, y, z taking body to space.
fn passive(q: [f64; 4]) -> [f64; 9] {
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    let [w, x, y, z] = q.map(|v| v / n);
    transpose([
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y - w * z),
        2.0 * (x * z + w * y),
        2.0 * (x * y + w * z),
        1.0 - 2.0 * (x * x + z * z),
        2.0 * (y * z - w * x),
        2.0 * (x * z - w * y),
        2.0 * (y * z + w * x),
        1.0 - 2.0 * (x * x + y * y),
    ])
}

/// A ULog's vehicle_attitude is drawn sample for sample (its f32 quaternions, normalised),
/// its vehicle_angular_velocity is the measured ω, and a log cut short, a missing message or
/// a file that is not ULog are errors that say so.
#[test]
fn a_ulog_flight_log_is_read_sample_for_sample() {
    let dir = scratch("recorded-ulog");
    let source = simulated(&{
        let scene = dir.join("source.toml");
        std::fs::write(&scene, SOURCE).unwrap();
        rotviz(&["simulate", scene.to_str().unwrap()]).1
    });
    // 40 Hz: 25 000 µs a sample, from a boot time of 12 s.
    let attitude: Vec<(u64, [f32; 4])> = source
        .iter()
        .enumerate()
        .map(|(k, (_, a))| {
            (
                12_000_000 + 25_000 * k as u64,
                quaternion(transpose(*a)).map(|v| v as f32),
            )
        })
        .collect();
    let rates: Vec<(u64, [f32; 3])> = (0..=60)
        .map(|k| (12_000_000 + 50_000 * k, [0.5, -0.25, 2.0 + k as f32 / 60.0]))
        .collect();
    std::fs::write(dir.join("flight.ulg"), ulog(&attitude, &rates)).unwrap();
    let scene = recorded_scene(&dir, "flight", "file = \"flight.ulg\"");
    let (code, out, err) = rotviz(&["simulate", scene.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let read = simulated(&out);
    let expected: Vec<(f64, [f64; 9])> = source
        .iter()
        .zip(&attitude)
        .map(|((t, _), (_, q))| (*t, passive(q.map(f64::from))))
        .collect();
    assert_same("ulog", &expected, &read, 1e-12);
    // The measured rate, linear between its own samples (every 50 ms): at t = 0.5 s, sample 10.
    let omega = simulate_with_omega(&scene);
    let (t, w) = omega[20];
    assert_eq!(t, 0.5);
    assert!(
        (w[0] - 0.5).abs() < 1e-7 && (w[2] - (2.0 + 10.0 / 60.0)).abs() < 1e-6,
        "{w:?}"
    );

    // A log given where a scene is expected.
    let out = dir.join("flight.png");
    let (code, _, err) = rotviz(&[
        "render",
        dir.join("flight.ulg").to_str().unwrap(),
        "--still",
        "1",
        "--size",
        "320x180",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");

    let bytes = ulog(&attitude, &rates);
    std::fs::write(dir.join("cut.ulg"), &bytes[..bytes.len() - 7]).unwrap();
    let cut = recorded_scene(&dir, "cut", "file = \"cut.ulg\"");
    let (code, _, err) = rotviz(&["simulate", cut.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("cut short") && err.contains(&format!("read {} bytes", bytes.len() - 25)),
        "{err}"
    );
    let other = recorded_scene(
        &dir,
        "other",
        "file = \"flight.ulg\"\ntopic = \"vehicle_gps_position\"",
    );
    let (code, _, err) = rotviz(&["simulate", other.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("no `vehicle_gps_position` messages; the log holds `vehicle_angular_velocity`, `vehicle_attitude`"), "{err}");
    std::fs::write(dir.join("text.ulg"), "t,qw\n").unwrap();
    let text = recorded_scene(&dir, "text", "file = \"text.ulg\"");
    let (code, _, err) = rotviz(&["simulate", text.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("not a ULog file"), "{err}");
}

/// A CCSDS AEM written from the standard (KVN, one segment each way round): its quaternions
/// give the source's A at every epoch, whichever way the segment turns.
#[test]
fn an_aem_attitude_file_is_read_either_way_round() {
    let dir = scratch("recorded-aem");
    let source = simulated(&{
        let scene = dir.join("source.toml");
        std::fs::write(&scene, SOURCE).unwrap();
        rotviz(&["simulate", scene.to_str().unwrap()]).1
    });
    let header =
        "CCSDS_AEM_VERS = 1.0\nCREATION_DATE = 2026-12-22T07:00:00\nORIGINATOR = ROTVIZ TESTS\n\n";
    let meta = |a: &str, b: &str, dir: &str, kind: &str| {
        format!(
            "META_START\nCOMMENT a slew\nOBJECT_NAME = SAT\nOBJECT_ID = 2026-001A\nCENTER_NAME = EARTH\nREF_FRAME_A = {a}\nREF_FRAME_B = {b}\nATTITUDE_DIR = {dir}\nTIME_SYSTEM = UTC\nSTART_TIME = 2026-356T00:00:00\nSTOP_TIME = 2026-356T00:00:03\nATTITUDE_TYPE = QUATERNION\nQUATERNION_TYPE = {kind}\nMETA_STOP\n\nDATA_START\n"
        )
    };
    // Inertial to body: the quaternion of R (x, y, z, w) as Q1 Q2 Q3 QC; body to inertial, as
    // B2A with QC first: the same rotation written from the other side.
    let mut a2b = format!("{header}{}", meta("EME2000", "SC_BODY_1", "A2B", "LAST"));
    let mut b2a = format!("{header}{}", meta("EME2000", "SC_BODY_1", "B2A", "FIRST"));
    for (k, (_, a)) in source.iter().enumerate() {
        let [w, x, y, z] = quaternion(transpose(*a));
        let epoch = format!("2026-12-22T00:00:{:06.3}", 0.025 * k as f64);
        a2b += &format!("{epoch} {x:?} {y:?} {z:?} {w:?}\n");
        b2a += &format!("{epoch} {w:?} {:?} {:?} {:?}\n", -x, -y, -z);
    }
    for (name, text) in [("a2b", a2b), ("b2a", b2a)] {
        std::fs::write(dir.join(format!("{name}.aem")), text + "DATA_STOP\n").unwrap();
        let scene = recorded_scene(&dir, name, &format!("file = \"{name}.aem\""));
        assert_same(name, &source, &simulate(&scene), 1e-12);
    }
    std::fs::write(
        dir.join("euler.aem"),
        format!(
            "{header}{}DATA_STOP\n",
            meta("EME2000", "SC_BODY_1", "A2B", "LAST")
                .replace("ATTITUDE_TYPE = QUATERNION", "ATTITUDE_TYPE = EULER_ANGLE")
        ),
    )
    .unwrap();
    let scene = recorded_scene(&dir, "euler", "file = \"euler.aem\"");
    let (code, _, err) = rotviz(&["simulate", scene.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("euler.aem: line 18: ATTITUDE_TYPE \"EULER_ANGLE\" is not read"),
        "{err}"
    );
}

/// The rest of rotviz works on a recorded motion: its frames in shards are the frames of one
/// run, byte for byte; panels beside the view, `plot` and a contact sheet draw from it.
#[test]
fn shards_panels_plots_and_sheets_take_a_recorded_motion() {
    let dir = scratch("recorded-everything");
    let flip = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/recorded/flip.toml");
    let flip = flip.to_str().unwrap();
    let frames = |out: &Path, shard: Option<&str>| {
        let mut args = vec![
            "render",
            flip,
            "--frames",
            "8",
            "--size",
            "160x90",
            "--out",
            out.to_str().unwrap(),
        ];
        if let Some(s) = shard {
            args.extend(["--shard", s]);
        }
        let (code, _, err) = rotviz(&args);
        assert_eq!(code, 0, "{err}");
    };
    let (whole, split) = (dir.join("whole"), dir.join("split"));
    frames(&whole, None);
    frames(&split, Some("1/2"));
    frames(&split, Some("2/2"));
    let (code, _, err) = rotviz(&["assemble", split.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    for k in 0..8 {
        let name = format!("frame_{k:05}.png");
        assert!(
            std::fs::read(whole.join(&name)).unwrap() == std::fs::read(split.join(&name)).unwrap(),
            "{name}"
        );
    }
    // Panels of ω and the Euler angles beside the view.
    let text = std::fs::read_to_string(flip).unwrap().replace(
        "file = \"flip.csv\"",
        &format!("file = {:?}", Path::new(flip).with_file_name("flip.csv")),
    );
    let panels = dir.join("panels.toml");
    std::fs::write(
        &panels,
        format!("{text}\n[figure.panels]\nseries = [\"omega\", \"euler\"]\n"),
    )
    .unwrap();
    for (args, out) in [
        (
            vec![
                "render",
                panels.to_str().unwrap(),
                "--still",
                "2.8",
                "--size",
                "640x360",
            ],
            "panels.png",
        ),
        (vec!["plot", flip, "--series", "omega,euler"], "plot.svg"),
        (
            vec!["render", flip, "--sheet", "3x1", "--size", "480x90"],
            "sheet.png",
        ),
    ] {
        let out = dir.join(out);
        let mut args = args;
        args.extend(["--out", out.to_str().unwrap()]);
        let (code, _, err) = rotviz(&args);
        assert_eq!(code, 0, "{args:?}: {err}");
        assert!(std::fs::metadata(&out).unwrap().len() > 1000, "{out:?}");
    }
}

/// The shipped flip as PX4 logs it (ULog) and as ulog2csv exports it (CSV) are one motion:
/// A and the measured ω agree to the f32 the ULog keeps.
#[test]
fn the_shipped_flip_is_one_motion_in_ulog_and_csv() {
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/recorded");
    let csv = simulate(&examples.join("flip.toml"));
    let ulog = simulate(&examples.join("flip-ulog.toml"));
    assert_same("flip", &csv, &ulog, 1e-6);
    let (w_csv, w_ulog) = (
        simulate_with_omega(&examples.join("flip.toml")),
        simulate_with_omega(&examples.join("flip-ulog.toml")),
    );
    for ((t, a), (_, b)) in w_csv.iter().zip(&w_ulog) {
        assert!(
            (0..3).all(|k| (a[k] - b[k]).abs() < 1e-5),
            "ω at {t}: {a:?} and {b:?}"
        );
    }
}
