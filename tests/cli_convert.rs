//! `rotviz convert` as a user calls it: the JSON contract, the table, and bad input.

use crate::common::rotviz;

fn json(args: &[&str]) -> serde_json::Value {
    let (code, stdout, stderr) = rotviz(args);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(
        stdout.trim().lines().count(),
        1,
        "exactly one object: {stdout}"
    );
    serde_json::from_str(&stdout).unwrap()
}

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap()
}

#[test]
fn json_has_the_documented_keys() {
    let v = json(&[
        "convert",
        "--euler",
        "60",
        "40",
        "75",
        "--degrees",
        "--json",
    ]);
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    for key in [
        "euler",
        "gimbal_lock",
        "matrix",
        "euler_parameters",
        "cayley_klein",
        "angle",
        "axis",
        "line_of_nodes",
    ] {
        assert!(keys.contains(&key), "missing {key} in {keys:?}");
    }
    assert_eq!(keys.len(), 8);
    assert!((f(&v["euler"]["phi"]) - 60f64.to_radians()).abs() < 1e-15);
    assert!((f(&v["euler"]["theta"]) - 40f64.to_radians()).abs() < 1e-15);
    assert!((f(&v["euler"]["psi"]) - 75f64.to_radians()).abs() < 1e-15);
    assert_eq!(v["gimbal_lock"], false);
    // a33 = cos θ, a31 = sin θ sin φ.
    assert!((f(&v["matrix"][2][2]) - 40f64.to_radians().cos()).abs() < 1e-15);
    assert!(
        (f(&v["matrix"][2][0]) - 40f64.to_radians().sin() * 60f64.to_radians().sin()).abs() < 1e-15
    );
    for part in ["alpha", "beta", "gamma", "delta"] {
        assert_eq!(v["cayley_klein"][part].as_array().unwrap().len(), 2);
    }
    assert!((f(&v["line_of_nodes"][0]) - 0.5).abs() < 1e-15);
}

#[test]
fn negative_numbers_are_arguments() {
    let v = json(&["convert", "--euler", "-0.5", "1", "-2", "--json"]);
    assert!((f(&v["euler"]["phi"]) + 0.5).abs() < 1e-15);
    assert!((f(&v["euler"]["psi"]) + 2.0).abs() < 1e-15);
}

#[test]
fn matrix_at_gimbal_lock_has_no_line_of_nodes() {
    // D(φ) with φ = 0.3: θ = 0, so ψ = 0 and φ carries everything.
    let (s, c) = 0.3f64.sin_cos();
    let m: Vec<String> = [c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0]
        .iter()
        .map(|x| x.to_string())
        .collect();
    let mut args = vec!["convert", "--json", "--matrix"];
    args.extend(m.iter().map(String::as_str));
    let v = json(&args);
    assert_eq!(v["gimbal_lock"], true);
    assert!(v["line_of_nodes"].is_null());
    assert_eq!(f(&v["euler"]["psi"]), 0.0);
    assert!((f(&v["euler"]["phi"]) - 0.3).abs() < 1e-15);
    let v = json(&["convert", "--json", "--quaternion", "1", "0", "0", "0"]);
    assert!(v["axis"].is_null());
    assert_eq!(f(&v["angle"]), 0.0);
}

#[test]
fn quaternion_input_and_other_conventions() {
    let h = std::f64::consts::FRAC_1_SQRT_2.to_string();
    let v = json(&["convert", "--json", "--quaternion", &h, "0", "0", &h]);
    // A quarter turn about z: φ + ψ = π/2 at θ = 0.
    assert!((f(&v["angle"]) - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    assert!((f(&v["axis"][2]) - 1.0).abs() < 1e-15);
    let v = json(&[
        "convert",
        "--json",
        "--euler",
        "30",
        "20",
        "10",
        "--degrees",
        "--convention",
        "zyx-active",
    ]);
    assert!((f(&v["euler"]["phi"]) - 30f64.to_radians()).abs() < 1e-14);
    assert!((f(&v["euler"]["theta"]) - 20f64.to_radians()).abs() < 1e-14);
}

#[test]
fn table_is_readable() {
    let (code, stdout, _) = rotviz(&["convert", "--euler", "60", "40", "75", "--degrees"]);
    assert_eq!(code, 0);
    for needle in [
        "Passive matrix A",
        "φ = 1.047197551 rad (60.000000°)",
        "Euler parameters",
        "Cayley–Klein",
        "χ =",
        "Line of nodes",
    ] {
        assert!(stdout.contains(needle), "{needle} not in\n{stdout}");
    }
}

#[test]
fn bad_input_exits_2_with_one_line() {
    let cases: &[&[&str]] = &[
        &["convert", "--euler", "1", "x", "3"],
        &["convert", "--euler", "1", "2"],
        &["convert", "--euler", "nan", "0", "0"],
        &["convert", "--euler", "inf", "0", "0"],
        &[
            "convert", "--matrix", "1", "0", "0", "0", "1", "0", "0", "0", "-1",
        ],
        &[
            "convert", "--matrix", "1", "0.1", "0", "0", "1", "0", "0", "0", "1",
        ],
        &[
            "convert", "--matrix", "1", "0", "0", "0", "1", "0", "0", "0",
        ],
        &["convert", "--quaternion", "1", "1", "0", "0"],
        &["convert", "--euler", "1", "2", "3", "--convention", "zzx"],
        &["convert"],
    ];
    for args in cases {
        let (code, stdout, stderr) = rotviz(args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stdout.is_empty(), "{args:?}");
        assert_eq!(stderr.trim().lines().count(), 1, "{args:?}: {stderr}");
        assert!(stderr.starts_with("rotviz: "), "{stderr}");
        assert!(!stderr.contains("panicked"));
    }
    let (_, _, stderr) = rotviz(&[
        "convert", "--matrix", "1", "0", "0", "0", "1", "0", "0", "0", "-1",
    ]);
    assert!(stderr.contains("improper"), "{stderr}");
    let (_, _, stderr) = rotviz(&[
        "convert", "--matrix", "1", "0.1", "0", "0", "1", "0", "0", "0", "1",
    ]);
    assert!(stderr.contains("not orthogonal"), "{stderr}");
}

/// numpy and rotviz's own JSON print small negatives with exponents; they must read back.
#[test]
fn negative_numbers_with_exponents_are_accepted() {
    let (code, stdout, stderr) = rotviz(&[
        "convert",
        "--euler",
        "-1.98e-10",
        "-3e-07",
        "-1.0e+7",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    // Feed the matrix that was printed back in, exponents and all.
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let numbers: Vec<String> = v["matrix"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|row| row.as_array().unwrap().iter().map(|x| x.to_string()))
        .collect();
    assert!(numbers.iter().any(|n| n.contains('e')), "{numbers:?}");
    let mut args = vec!["convert", "--matrix"];
    args.extend(numbers.iter().map(String::as_str));
    args.push("--json");
    let (code, back, stderr) = rotviz(&args);
    assert_eq!(code, 0, "{stderr}");
    let w: serde_json::Value = serde_json::from_str(&back).unwrap();
    assert_eq!(w["matrix"], v["matrix"]);
    // A flag where a number belongs is still an error, naming it.
    let (code, _, stderr) = rotviz(&["convert", "--euler", "1", "2", "--json"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("'--json'"), "{stderr}");
}

#[test]
fn completions_and_manual_page() {
    let (code, bash, _) = rotviz(&["completions", "bash"]);
    assert_eq!(code, 0);
    assert!(
        bash.contains("_rotviz()") && bash.contains("--preset"),
        "{bash}"
    );
    let (code, zsh, _) = rotviz(&["completions", "zsh"]);
    assert_eq!(code, 0);
    assert!(zsh.starts_with("#compdef rotviz"));
    let (code, fish, _) = rotviz(&["completions", "fish"]);
    assert_eq!(code, 0);
    assert!(fish.contains("complete -c rotviz"));
    let (code, man, _) = rotviz(&["man"]);
    assert_eq!(code, 0);
    assert!(
        man.contains(".TH rotviz 1") && man.contains("render"),
        "{man}"
    );
    let (code, _, stderr) = rotviz(&["completions", "tcsh"]);
    assert_eq!(code, 2, "{stderr}");
}
