//! `rotviz simulate` as a user calls it.

use crate::common::rotviz;

const SCENE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/scenes/ex14-symmetric-box.toml"
);

#[test]
fn csv_has_the_contract_header_and_one_row_per_frame() {
    let (code, stdout, stderr) = rotviz(&["simulate", SCENE]);
    assert_eq!(code, 0, "{stderr}");
    let mut lines = stdout.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,phi,theta,psi,omega_x,omega_y,omega_z,L_x,L_y,L_z,energy,a11,a12,a13,a21,a22,a23,a31,a32,a33"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 301, "0 to 10 s at 30 fps, both ends");
    assert_eq!(rows[300][0], 10.0);
    assert!(rows.iter().all(|r| r.len() == 20));
    // Frame k at k / fps; ω_z′ = n constant (Example 14); energy constant; θ in [0, π].
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r[0], k as f64 / 30.0);
        assert!((r[6] - 2.0).abs() < 1e-14);
        assert!((r[10] - rows[0][10]).abs() < 1e-12);
        assert!((0.0..=std::f64::consts::PI).contains(&r[2]));
    }
    // φ and ψ are continuous: no jumps of 2π between frames.
    for w in rows.windows(2) {
        assert!((w[1][1] - w[0][1]).abs() < 1.0 && (w[1][3] - w[0][3]).abs() < 1.0);
    }
    // Full precision: values round-trip (the shortest representation is printed).
    assert!(stdout.contains("0.03333333333333333,"));
}

/// The sweep's last sample is the end of the motion: ψ = 75°, not 74.4°.
#[test]
fn the_last_frame_is_the_end_of_the_motion() {
    let (code, stdout, stderr) = rotviz(&["simulate", "--preset", "euler-sweep"]);
    assert_eq!(code, 0, "{stderr}");
    let last: Vec<f64> = stdout
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(last[0], 4.0);
    assert!(
        (last[3].to_degrees() - 75.0).abs() < 1e-9,
        "ψ = {}",
        last[3].to_degrees()
    );
    assert!((last[2].to_degrees() - 40.0).abs() < 1e-9);
}

#[test]
fn json_has_header_and_frames() {
    let dir = std::env::temp_dir().join(format!("rotviz-sim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("top.json");
    let (code, stdout, stderr) = rotviz(&[
        "simulate",
        "--preset",
        "heavy-top",
        "--format",
        "json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.is_empty());
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let header = &v["header"];
    assert_eq!(header["motion"], "heavy_top");
    assert_eq!(header["principal_moments"].as_array().unwrap().len(), 3);
    assert!(header["invariants"]["energy"].as_f64().unwrap() > 0.0);
    let frames = v["frames"].as_array().unwrap();
    assert_eq!(
        frames.len(),
        header["frame_count"].as_u64().unwrap() as usize
    );
    let keys: Vec<&String> = frames[0].as_object().unwrap().keys().collect();
    assert_eq!(keys.len(), 20);
    assert_eq!(keys[0], "t");
    assert_eq!(keys[19], "a33");
    // Only the final file is left behind.
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
    std::fs::remove_dir_all(&dir).unwrap();
    let (_, stdout, _) = rotviz(&[
        "simulate",
        "--preset",
        "ex14-symmetric-box",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let period = v["header"]["period"].as_f64().unwrap();
    // 2π / (n (I3 − I1)/I1) with n = 2, a = 1, b = 0.5.
    assert!((period - 2.0 * std::f64::consts::PI / (2.0 * 0.75 / 1.25)).abs() < 1e-12);
}

#[test]
fn bad_scenes_exit_2() {
    let dir = std::env::temp_dir().join(format!("rotviz-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        std::fs::read_to_string(SCENE)
            .unwrap()
            .replace("mass = 3.0", "mass = 0"),
    )
    .unwrap();
    let (code, stdout, stderr) = rotviz(&["simulate", bad.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(stdout.is_empty());
    assert!(
        stderr.contains("bad.toml:") && stderr.contains("mass"),
        "{stderr}"
    );
    let (code, _, stderr) = rotviz(&["simulate", "/nonexistent/scene.toml"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("cannot read"));
    let (code, _, stderr) = rotviz(&["simulate", "--preset", "nope"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("euler-sweep"), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}
