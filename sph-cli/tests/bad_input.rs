//! Bad input: every mistake exits with status 1 and a message naming the file, the JSON path
//! and the reason, never a panic.

mod common;

use common::*;

/// Runs the small dam break after `edit`, returns stderr of the failed run and the file name.
fn run_edited(test: &str, edit: impl FnOnce(&mut serde_json::Value)) -> (String, String) {
    let dir = scratch(test);
    let mut scene = small_dam_break();
    edit(&mut scene);
    let path = write_scene(&dir, &format!("{test}.json"), &scene);
    let out = sph(
        &dir,
        &["run", arg(&path), "--out", arg(&dir.join("out")), "-q"],
    );
    (assert_failure(&out), format!("{test}.json"))
}

fn assert_mentions(err: &str, needles: &[&str]) {
    for needle in needles {
        assert!(err.contains(needle), "message lacks `{needle}`:\n{err}");
    }
}

#[test]
fn missing_scene_file() {
    let dir = scratch("missing_file");
    let err = assert_failure(&sph(&dir, &["run", "scenes/does-not-exist.json"]));
    assert_mentions(&err, &["scenes/does-not-exist.json", "not found"]);
}

#[test]
fn unknown_builtin_scene() {
    let dir = scratch("unknown_builtin");
    let err = assert_failure(&sph(&dir, &["run", "dam-brake"]));
    assert_mentions(&err, &["dam-brake", "built-in", "dam-break", "hydrostatic"]);
    let err = assert_failure(&sph(&dir, &["scene", "dam-brake"]));
    assert_mentions(&err, &["dam-brake", "built-in", "dam-break"]);
}

#[test]
fn folder_instead_of_scene_file() {
    let dir = scratch("folder");
    let err = assert_failure(&sph(&dir, &["run", arg(&dir)]));
    assert_mentions(&err, &["folder"]);
}

#[test]
fn malformed_json() {
    let dir = scratch("malformed");
    let path = dir.join("broken.json");
    std::fs::write(&path, "{ \"name\": \"x\", ").unwrap();
    let err = assert_failure(&sph(&dir, &["run", arg(&path)]));
    assert_mentions(&err, &["broken.json:1:"]);
}

#[test]
fn unknown_field() {
    let (err, file) = run_edited("unknown_field", |s| {
        s["fluids"][0]["colour"] = serde_json::json!("blue");
    });
    assert_mentions(&err, &[&file, "fluids[0]", "unknown field `colour`"]);
}

#[test]
fn wrong_type() {
    let (err, file) = run_edited("wrong_type", |s| {
        s["particle_radius"] = serde_json::json!("small");
    });
    assert_mentions(&err, &[&file, "particle_radius", "invalid type"]);
}

#[test]
fn negative_particle_radius() {
    let (err, file) = run_edited("negative_radius", |s| {
        s["particle_radius"] = serde_json::json!(-0.01);
    });
    assert_mentions(&err, &[&file, ": particle_radius: ", "positive", "-0.01"]);
}

#[test]
fn out_of_range_fps_in_the_file() {
    let (err, file) = run_edited("zero_fps", |s| {
        s["fps"] = serde_json::json!(0.0);
    });
    assert_mentions(&err, &[&file, ": fps: ", "positive"]);
}

#[test]
fn empty_fluid_block() {
    let (err, file) = run_edited("empty_block", |s| {
        s["fluids"][0]["shape"]["max"] = serde_json::json!([0.2, 0.01, 0.1]);
    });
    assert_mentions(&err, &[&file, "fluids[0].shape", "no particle", "thinner"]);
}

#[test]
fn fluid_block_outside_the_domain() {
    let (err, file) = run_edited("outside_domain", |s| {
        s["fluids"][0]["shape"]["max"] = serde_json::json!([0.8, 0.3, 0.1]);
    });
    assert_mentions(&err, &[&file, "fluids[0].shape", "outside the domain"]);
}

#[test]
fn fluid_block_overlapping_a_wall() {
    let (err, file) = run_edited("overlapping_wall", |s| {
        s["fluids"][0]["shape"]["max"] = serde_json::json!([0.2, 0.3, 0.14]);
    });
    assert_mentions(
        &err,
        &[
            &file,
            "fluids[0].shape",
            "overlaps the walls of boundaries[0]",
        ],
    );
}

#[test]
fn non_positive_artificial_viscosity() {
    let (err, file) = run_edited("artificial_alpha", |s| {
        s["viscosity"]["artificial"] = serde_json::json!({ "alpha": 0.0 });
    });
    assert_mentions(&err, &[&file, "viscosity.artificial.alpha", "positive"]);
    let (err, file) = run_edited("artificial_speed", |s| {
        s["viscosity"]["artificial"] = serde_json::json!({ "alpha": 0.1, "speed_of_sound": -3.0 });
    });
    assert_mentions(
        &err,
        &[&file, "viscosity.artificial.speed_of_sound", "positive"],
    );
}

#[test]
fn moving_faces_slide_in_their_own_plane() {
    let (err, file) = run_edited("moving_face_normal", |s| {
        s["boundaries"][0]["moving"] =
            serde_json::json!([{ "face": "y_max", "velocity": [0.1, 0.2, 0.0] }]);
    });
    assert_mentions(
        &err,
        &[&file, "boundaries[0].moving[0].velocity", "own plane"],
    );
    let (err, file) = run_edited("moving_face_name", |s| {
        s["boundaries"][0]["moving"] =
            serde_json::json!([{ "face": "top", "velocity": [0.1, 0.0, 0.0] }]);
    });
    assert_mentions(
        &err,
        &[&file, "boundaries[0].moving[0].face", "unknown face `top`"],
    );
}

#[test]
fn bad_command_line_values_are_usage_errors() {
    let dir = scratch("usage");
    for (args, needle) in [
        (&["run", "--threads", "0"][..], "--threads"),
        (&["run", "--end-time", "-1"][..], "--end-time"),
        (&["run", "--fps", "many"][..], "--fps"),
        (&["run", "--solver", "iisph"][..], "--solver"),
        (&["bench", "--steps", "0"][..], "--steps"),
        (&["run", "--quiet", "--verbose"][..], "--quiet"),
    ] {
        let out = sph(&dir, args);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    // Nothing was run or written.
    assert!(!dir.join("out").exists());
}
