//! One rule per knob, whatever the front: each bad value of `tests/knob_cases.json` is given to
//! the command line (`--knob value`) and to the service (`knob=value`), which must both refuse
//! it with the pipeline's rule, worded with their own spelling of the knob. (Python's keywords
//! are given the same table in python/tests/test_rotviz.py.)

use super::{Server, agent, post};

/// One row of the table.
struct Case {
    knob: String,
    value: String,
    format: String,
    still: bool,
    rule: String,
}

fn cases() -> Vec<Case> {
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/knob_cases.json"),
    )
    .unwrap();
    let table: serde_json::Value = serde_json::from_str(&text).unwrap();
    let text_of = |row: &serde_json::Value, key: &str| row[key].as_str().unwrap().to_string();
    table["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|row| Case {
            knob: text_of(row, "knob"),
            value: text_of(row, "value"),
            format: text_of(row, "format"),
            still: row["still"].as_bool().unwrap_or(false),
            rule: text_of(row, "rule"),
        })
        .collect()
}

#[test]
fn the_same_bad_value_meets_the_same_rule_on_the_command_line_and_the_service() {
    let server = Server::start(&["--workers", "1"]);
    let agent = agent();
    let sweep = rotviz::presets()
        .iter()
        .find(|p| p.name == "euler-sweep")
        .unwrap()
        .source;
    let dir = super::common::scratch("fronts");
    for case in cases() {
        let flag = format!("--{}", case.knob);
        let out = dir.join(format!("out.{}", case.format));
        let mut args = vec![
            "render".to_string(),
            "--preset".into(),
            "euler-sweep".into(),
            "--out".into(),
            out.display().to_string(),
            flag.clone(),
            case.value.clone(),
        ];
        if case.still {
            args.extend(["--still".into(), "1".into()]);
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, _, stderr) = super::common::rotviz(&args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        // The preset's origin is its name on the command line, "scene" in the service.
        let rule = case.rule.replace("preset:euler-sweep", "");
        assert!(
            stderr.contains(&rule) && stderr.contains(&flag),
            "{args:?}: {stderr}"
        );

        let mut query = format!(
            "format={}&{}={}",
            case.format,
            case.knob,
            case.value.replace('+', "%2B")
        );
        if case.still {
            query.push_str("&still=1");
        }
        let answer = post(
            &agent,
            &server.url(&format!("/v1/render?{query}")),
            sweep.as_bytes(),
        );
        let message = answer.json()["error"].as_str().unwrap_or("").to_string();
        assert!(
            matches!(answer.status, 400 | 422) && message.contains(&rule),
            "{query}: {} {message}",
            answer.status
        );
        assert!(
            message.starts_with(&case.knob) || message.contains(&format!(" {} ", case.knob)),
            "{query}: the message names the knob as the query spells it: {message}"
        );
        assert!(!message.contains("--"), "{query}: {message}");
    }
}
