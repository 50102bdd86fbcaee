//! What a newcomer reads when the arguments are wrong: what is missing, by name, and a
//! subcommand's flag given before the subcommand said to belong after it (issue 40's first
//! and third messages).

use crate::common::rotviz;

#[test]
fn a_render_without_a_scene_names_the_scene_file_and_the_preset() {
    let (code, _, stderr) = rotviz(&["render"]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("SCENE.toml") && stderr.contains("--preset NAME"),
        "{stderr}"
    );
    // What else is missing is listed by name, not an empty list.
    let (code, _, stderr) = rotviz(&["diff"]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("<EXPECTED>") && stderr.contains("<ACTUAL>"),
        "{stderr}"
    );
}

#[test]
fn a_subcommands_flag_before_the_subcommand_is_said_to_belong_after_it() {
    let (code, _, stderr) = rotviz(&["--quiet", "render", "--preset", "euler-sweep"]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("--quiet belongs after the subcommand: rotviz render … --quiet"),
        "{stderr}"
    );
    let (code, _, stderr) = rotviz(&["--frames=3", "render"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("--frames belongs after"), "{stderr}");
    // A flag no subcommand has is just unknown.
    let (code, _, stderr) = rotviz(&["render", "--preset", "euler-sweep", "--nope"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("unexpected argument '--nope'"), "{stderr}");
}
