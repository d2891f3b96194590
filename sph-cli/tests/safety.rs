//! Limits on bad input, safe output folders, progress without a terminal, Ctrl-C and
//! `sph check`.

mod common;

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

use common::*;

fn assert_mentions(text: &str, needles: &[&str]) {
    for needle in needles {
        assert!(text.contains(needle), "lacks `{needle}`:\n{text}");
    }
}

/// Writes the small dam break after `edit` into a fresh scratch folder; returns the folder and
/// the scene file.
fn edited_scene(
    test: &str,
    edit: impl FnOnce(&mut serde_json::Value),
) -> (std::path::PathBuf, std::path::PathBuf) {
    let dir = scratch(test);
    let mut scene = small_dam_break();
    edit(&mut scene);
    let path = write_scene(&dir, &format!("{test}.json"), &scene);
    (dir, path)
}

#[test]
fn a_scene_too_large_for_memory_is_refused_with_its_numbers_before_allocating() {
    // r = 0.2 mm: 500 x 750 x 250 particles in the block, about 140 GiB.
    let (dir, path) = edited_scene("oversized", |s| {
        s["particle_radius"] = serde_json::json!(0.0002);
    });
    let out_dir = dir.join("out");
    let err = assert_failure(&sph(&dir, &["run", arg(&path), "--out", arg(&out_dir)]));
    assert_mentions(
        &err,
        &[
            "oversized.json: particle_radius: ",
            "93,750,000 fluid and 0 boundary particles",
            "GiB of memory",
            "limit of 16 GiB",
            "--max-memory",
        ],
    );
    assert!(!out_dir.exists(), "nothing is written for a refused scene");
    // `sph check` refuses it the same way, without building it.
    let err = assert_failure(&sph(&dir, &["check", arg(&path)]));
    assert_mentions(&err, &["93,750,000 fluid", "--max-memory"]);
}

#[test]
fn the_memory_limit_is_set_on_the_command_line() {
    let (dir, path) = edited_scene("memory_limit", |_| {});
    let out_dir = dir.join("out");
    let err = assert_failure(&sph(
        &dir,
        &[
            "run",
            arg(&path),
            "--max-memory",
            "0.001",
            "--out",
            arg(&out_dir),
        ],
    ));
    assert_mentions(&err, &["750 fluid", "limit of 0.001 GiB"]);
    let ok = sph(
        &dir,
        &[
            "run",
            arg(&path),
            "--max-memory",
            "1",
            "--end-time",
            "0.01",
            "-q",
            "--out",
            arg(&out_dir),
        ],
    );
    assert_success(&ok);
}

#[test]
fn astronomical_containers_are_refused_by_their_field() {
    let (dir, path) = edited_scene("huge_container", |s| {
        s["boundaries"][0]["max"] = serde_json::json!([1e300, 0.4, 0.1]);
    });
    let err = assert_failure(&sph(&dir, &["run", arg(&path), "-q"]));
    assert_mentions(
        &err,
        &[
            "huge_container.json: boundaries[0].max: ",
            "1e300",
            "particle spacings from the origin",
        ],
    );
    let (dir, path) = edited_scene("wide_container", |s| {
        s["boundaries"][0]["max"] = serde_json::json!([1e5, 0.4, 0.1]);
    });
    let err = assert_failure(&sph(&dir, &["check", arg(&path)]));
    assert_mentions(
        &err,
        &[
            "wide_container.json: boundaries[0].max[0]: ",
            "spacings a scene may span",
        ],
    );
    let (dir, path) = edited_scene("huge_block", |s| {
        s["fluids"][0]["shape"]["max"] = serde_json::json!([0.2, f64::MAX, 0.1]);
    });
    let err = assert_failure(&sph(&dir, &["run", arg(&path), "-q"]));
    assert_mentions(&err, &["fluids[0].shape.max: component 1"]);
}

#[test]
fn more_frames_than_steps_are_refused() {
    let dir = scratch("absurd_fps");
    let err = assert_failure(&sph(&dir, &["run", "hydrostatic", "--fps", "1e9"]));
    assert_mentions(
        &err,
        &[
            "--fps: 1000000000 frames per second",
            "time_step.max = 0.005 s",
            "at most 200 frames per second",
        ],
    );
    assert!(!dir.join("out").exists());
    let (dir, path) = edited_scene("absurd_fps_file", |s| {
        s["time_step"] = serde_json::json!({ "mode": "fixed", "dt": 0.001 });
        s["fps"] = serde_json::json!(5000.0);
    });
    let err = assert_failure(&sph(&dir, &["run", arg(&path), "-q"]));
    assert_mentions(
        &err,
        &[
            "absurd_fps_file.json: fps: ",
            "time_step.dt = 0.001 s",
            "at most 1000 frames",
        ],
    );
}

#[test]
fn a_non_empty_output_folder_needs_overwrite() {
    let (dir, path) = edited_scene("non_empty", |s| {
        s["end_time"] = serde_json::json!(0.01);
    });
    let out_dir = dir.join("out");
    std::fs::create_dir_all(&out_dir).unwrap();
    std::fs::write(out_dir.join("notes.txt"), "keep me").unwrap();
    let args = ["run", arg(&path), "-q", "--out", arg(&out_dir)];
    let err = assert_failure(&sph(&dir, &args));
    assert_mentions(
        &err,
        &[
            "out: the output folder is not empty",
            "notes.txt",
            "--overwrite",
        ],
    );
    assert!(frame_files(&out_dir).is_empty(), "nothing written");

    assert_success(&sph(&dir, &[&args[..], &["--overwrite"]].concat()));
    assert_eq!(frame_files(&out_dir).len(), 2);
    assert_eq!(
        std::fs::read_to_string(out_dir.join("notes.txt")).unwrap(),
        "keep me",
        "--overwrite replaces the run's files only"
    );
    // Now the folder holds a run: again refused without --overwrite, its frames kept.
    let err = assert_failure(&sph(&dir, &args));
    assert_mentions(&err, &["frames", "scene.json", "stats.csv"]);
    assert_eq!(frame_files(&out_dir).len(), 2);
}

#[test]
fn an_output_path_that_is_a_file_is_named() {
    let dir = scratch("out_is_file");
    let file = dir.join("results");
    std::fs::write(&file, "not a folder").unwrap();
    let err = assert_failure(&sph(&dir, &["run", "hydrostatic", "--out", arg(&file)]));
    assert_mentions(&err, &["results: is a file, not a folder", "--out"]);
}

#[test]
fn the_resolved_scene_runs_again_from_its_output_folder() {
    // The README's rerun line, with the default output folder out/NAME.
    let (dir, path) = edited_scene("rerun", |s| {
        s["end_time"] = serde_json::json!(0.01);
    });
    assert_success(&sph(&dir, &["run", arg(&path), "-q"]));
    let rerun = ["run", "out/small-dam-break/scene.json", "-q"];
    let err = assert_failure(&sph(&dir, &rerun));
    assert_mentions(&err, &["not empty", "--overwrite"]);
    let out = sph(&dir, &[&rerun[..], &["--overwrite"]].concat());
    assert_success(&out);
    assert_mentions(&stdout(&out), &["small-dam-break", "out/small-dam-break"]);
    assert_eq!(frame_files(&dir.join("out/small-dam-break")).len(), 2);
}

#[test]
fn progress_goes_to_log_lines_when_stderr_is_not_a_terminal() {
    let (dir, path) = edited_scene("progress_log", |s| {
        s["end_time"] = serde_json::json!(0.01);
    });
    let out = sph(&dir, &["run", arg(&path), "--out", arg(&dir.join("a"))]);
    assert_success(&out);
    let err = stderr(&out);
    let lines: Vec<&str> = err.lines().filter(|l| is_progress_line(l)).collect();
    assert!(!lines.is_empty(), "no progress line:\n{err}");
    let line = lines[0];
    assert!(line.contains("/0.010 s ("), "{line}");
    assert!(line.contains("step 1, "), "{line}");
    assert!(line.contains(" steps/s, ETA "), "{line}");
    // No bar escape codes when nothing draws a terminal.
    assert!(!err.contains('\u{1b}'), "{err:?}");

    let quiet = sph(
        &dir,
        &["run", arg(&path), "-q", "--out", arg(&dir.join("b"))],
    );
    assert_success(&quiet);
    assert!(stderr(&quiet).is_empty(), "--quiet: {}", stderr(&quiet));
}

#[test]
fn check_shows_a_builtin_scene_without_running_it() {
    let dir = scratch("check_builtin");
    let out = sph(&dir, &["check", "dam-break"]);
    assert_success(&out);
    let text = stdout(&out);
    assert_mentions(
        &text,
        &[
            "dam-break (built-in scene dam-break): valid",
            "fluid        15,360 particles",
            "boundary     0 particles",
            "MiB estimated",
            "water: 1000 kg/m^3, Newtonian",
            "neighbors > kernel > density",
            // What each stage reads and writes, one line per stage.
            "stages       neighbors ",
            "reads position; writes neighbor_lists",
            "reads mass, rest_density, neighbor_lists, kernel_cache; writes density",
            "time step    adaptive",
            "61 frames at 30 frames/s",
        ],
    );
    assert!(!dir.join("out").exists(), "check writes nothing");
    // A shear-dependent material shows its model, and the pipeline its rheology stages.
    let out = sph(&dir, &["check", "falling-blocks"]);
    assert_success(&out);
    let text = stdout(&out);
    assert_mentions(
        &text,
        &[
            "rheology cross",
            "strain-rate > rheology",
            "writes shear_rate",
            "reads shear_rate; writes viscosity",
        ],
    );
    let stage_lines = text.lines().skip_while(|l| !l.starts_with("  stages"));
    let listed = stage_lines
        .take_while(|l| !l.starts_with("  time step"))
        .count();
    assert_eq!(listed, 13, "one line per stage of falling-blocks:\n{text}");
    assert!(
        !text.lines().any(|l| l.starts_with("  settle")),
        "falling-blocks does not settle:\n{text}"
    );
    // A scene that settles says for how long, how, and how to skip it.
    let out = sph(&dir, &["check", "hydrostatic"]);
    assert_success(&out);
    assert_mentions(
        &stdout(&out),
        &[
            "settle       16 s before t = 0, at least 3,200 steps: damped over 0.2 s, lattice \
             jittered by 0.01 spacings, Newtonian materials at 0.001 m^2/s (sph run \
             --no-settle skips it)",
        ],
    );
    // A packing: a settle with the velocities set to zero after every step.
    let (packing_dir, path) = edited_scene("check_packing", |s| {
        s["settle"] = serde_json::json!({"duration": 0.01, "damping_time": 0.0, "jitter": 0.05});
    });
    let out = sph(&packing_dir, &["check", arg(&path)]);
    assert_success(&out);
    assert_mentions(
        &stdout(&out),
        &[
            "settle       0.01 s before t = 0, at least ",
            " steps: velocities set to zero after \
           every step, lattice jittered by 0.05 spacings, the materials' own viscosity",
        ],
    );
    assert!(!dir.join("out").exists(), "check writes nothing");
}

#[test]
fn check_names_the_error_of_a_bad_scene_file() {
    let (dir, path) = edited_scene("check_bad", |s| {
        s["materials"][0]["density"] = serde_json::json!(-1.0);
    });
    let out = sph(&dir, &["check", arg(&path)]);
    let err = assert_failure(&out);
    assert_mentions(
        &err,
        &["check_bad.json: materials[0].density: ", "positive"],
    );
    assert!(stdout(&out).is_empty(), "{}", stdout(&out));
}

/// Ctrl-C (SIGINT, sent with `kill` once the run has started): the run ends after a whole
/// step, reports, says so and exits with 130; frames and stats.csv are complete.
#[cfg(unix)]
#[test]
fn ctrl_c_ends_the_run_cleanly_with_status_130() {
    let (dir, path) = edited_scene("ctrl_c", |s| {
        s["end_time"] = serde_json::json!(100.0);
    });
    let out_dir = dir.join("out");
    let mut child = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(["run", arg(&path), "--out", arg(&out_dir)])
        .current_dir(&dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start sph");
    // The handler is in place once the run announces itself.
    let mut stdout = BufReader::new(child.stdout.take().unwrap());
    let mut first = String::new();
    stdout.read_line(&mut first).unwrap();
    assert!(first.starts_with("Running small-dam-break"), "{first}");
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("run kill");
    assert!(killed.success());
    let mut rest = String::new();
    std::io::Read::read_to_string(&mut stdout, &mut rest).unwrap();
    let output = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(130), "{rest}\n{err}");
    assert_mentions(
        &rest,
        &["Interrupted (Ctrl-C).", "steps ", "Timings per stage"],
    );
    assert_mentions(&err, &["interrupted by Ctrl-C at t = ", " s of 100 s"]);
    let steps: usize = rest
        .lines()
        .find_map(|l| l.trim().strip_prefix("steps"))
        .and_then(|s| s.split_whitespace().next())
        .and_then(|s| s.replace(',', "").parse().ok())
        .expect("the report's step count");
    let (_, rows) = read_stats(&out_dir);
    assert_eq!(rows.len(), steps, "a stats row per completed step");
    let frames = frame_files(&out_dir);
    assert!(!frames.is_empty());
    for frame in &frames {
        let ply = sph_io::read_ply(frame).expect("every frame is whole");
        assert_eq!(ply.vertex_count, SMALL_DAM_BREAK_PARTICLES);
    }
    // The interrupted run left its state, and `sph resume` continues it by a little.
    let checkpoint = sph_sim::Checkpoint::read(&out_dir.join("checkpoint.bin"))
        .expect("an interrupted run writes a checkpoint");
    let end = format!("{}", checkpoint.time() + 0.01);
    let resumed = sph(&dir, &["resume", arg(&out_dir), "--end-time", &end, "-q"]);
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    let (_, rows) = read_stats(&out_dir);
    assert!(rows.len() > steps, "the resumed run adds rows");
}
