//! `sph run --checkpoint-every` and `sph resume`: a run continued from its checkpoint writes
//! the frames and statistics of a run that never stopped; bad checkpoints are refused.

mod common;

use std::path::{Path, PathBuf};

use common::{
    arg, assert_failure, assert_success, frame_files, read_stats, scratch, small_dam_break, sph,
    stdout, write_scene,
};

/// Asserts that two output folders hold the same frames byte for byte, the same scene.json and
/// the same stats.csv but for the wall-time column.
fn assert_same_output(straight: &Path, resumed: &Path) {
    let (a, b) = (frame_files(straight), frame_files(resumed));
    assert_eq!(a.len(), 11, "frames 0 to 10");
    let names = |v: &[PathBuf]| -> Vec<_> {
        v.iter()
            .map(|p| p.file_name().unwrap().to_owned())
            .collect()
    };
    assert_eq!(names(&a), names(&b));
    for (fa, fb) in a.iter().zip(&b) {
        assert!(
            std::fs::read(fa).unwrap() == std::fs::read(fb).unwrap(),
            "{} differs from the straight run's",
            fb.display()
        );
    }
    let scene = |dir: &Path| std::fs::read(dir.join("scene.json")).unwrap();
    assert!(scene(straight) == scene(resumed), "scene.json differs");
    let (header_a, rows_a) = read_stats(straight);
    let (header_b, rows_b) = read_stats(resumed);
    assert_eq!(header_a, header_b);
    assert!(
        rows_a.len() >= 30,
        "a few dozen steps, got {}",
        rows_a.len()
    );
    assert_eq!(rows_a.len(), rows_b.len(), "stats.csv rows");
    let wall = header_a.iter().position(|h| h == "wall_seconds").unwrap();
    for (ra, rb) in rows_a.iter().zip(&rows_b) {
        for (k, column) in header_a.iter().enumerate() {
            if k != wall {
                assert_eq!(ra[k], rb[k], "step {}: column {column}", ra[0]);
            }
        }
    }
}

fn run_ok(dir: &Path, args: &[&str]) -> String {
    let out = sph(dir, args);
    assert_success(&out);
    stdout(&out)
}

/// `sph run SCENE -q --out OUT` with `extra` arguments.
fn run_scene(dir: &Path, scene: &Path, out: &Path, extra: &[&str]) {
    let mut args = vec!["run", arg(scene), "-q", "--out", arg(out)];
    args.extend_from_slice(extra);
    run_ok(dir, &args);
}

#[test]
fn a_resumed_run_writes_the_frames_and_stats_of_a_straight_run() {
    let dir = scratch("resume");
    let scene = write_scene(&dir, "dam.json", &small_dam_break());
    let straight = dir.join("straight");
    run_scene(&dir, &scene, &straight, &[]);

    // Stopped at 0.04 s (a checkpoint at frame 2 and at the end), resumed to the end.
    let resumed = dir.join("resumed");
    run_scene(
        &dir,
        &scene,
        &resumed,
        &["--end-time", "0.04", "--checkpoint-every", "2"],
    );
    let checkpoint = resumed.join("checkpoint.bin");
    assert!(checkpoint.is_file());
    let at_004 = std::fs::read(&checkpoint).unwrap();
    let text = run_ok(
        &dir,
        &[
            "resume",
            arg(&resumed),
            "--end-time",
            "0.1",
            "--threads",
            "1",
        ],
    );
    assert!(
        text.contains("Resuming small-dam-break from step"),
        "{text}"
    );
    assert!(text.contains("next frame 5"), "{text}");
    assert_same_output(&straight, &resumed);

    // A run stopped at 0.07 s whose last checkpoint is the one at 0.04 s: resuming cuts the
    // statistics after it and writes the frames after it again.
    run_ok(&dir, &["resume", arg(&resumed), "--end-time", "0.07", "-q"]);
    std::fs::write(&checkpoint, &at_004).unwrap();
    run_ok(
        &dir,
        &[
            "resume",
            arg(&resumed),
            "--end-time",
            "0.1",
            "-q",
            "--checkpoint-every",
            "3",
        ],
    );
    assert_same_output(&straight, &resumed);
    // The checkpoint of the end of the run replaced the one at 0.04 s.
    assert!(std::fs::read(&checkpoint).unwrap() != at_004);
    let again = assert_failure(&sph(&dir, &["resume", arg(&resumed)]));
    assert!(
        again.contains("is not before the end time 0.1 s"),
        "{again}"
    );
}

#[test]
fn bad_checkpoints_are_refused_naming_the_file() {
    let dir = scratch("resume_errors");
    let scene = write_scene(&dir, "dam.json", &small_dam_break());
    let out = dir.join("out");

    let err = assert_failure(&sph(&dir, &["resume", arg(&out)]));
    assert!(err.contains("no such output folder"), "{err}");
    run_scene(&dir, &scene, &out, &["--end-time", "0.02"]);
    let err = assert_failure(&sph(&dir, &["resume", arg(&out), "--end-time", "0.1"]));
    assert!(err.contains("checkpoint.bin: not found"), "{err}");
    assert!(err.contains("--checkpoint-every"), "{err}");

    run_scene(
        &dir,
        &scene,
        &out,
        &[
            "--end-time",
            "0.02",
            "--checkpoint-every",
            "1",
            "--overwrite",
        ],
    );
    let path = out.join("checkpoint.bin");
    let good = std::fs::read(&path).unwrap();
    let refused = |bytes: &[u8]| {
        std::fs::write(&path, bytes).unwrap();
        assert_failure(&sph(&dir, &["resume", arg(&out), "--end-time", "0.1"]))
    };

    let err = refused(&good[..good.len() / 3]);
    assert!(err.contains("checkpoint.bin: truncated"), "{err}");
    let err = refused(b"frame_00000.ply is not a checkpoint");
    assert!(
        err.contains("checkpoint.bin: not a checkpoint file"),
        "{err}"
    );
    let mut version = good.clone();
    version[8] = 99;
    let err = refused(&version);
    assert!(err.contains("checkpoint format version 99"), "{err}");

    // scene.json edited after the run: the checkpoint belongs to the scene it was taken of.
    let mut other = small_dam_break();
    other["fps"] = serde_json::json!(50.0);
    write_scene(&out, "scene.json", &other);
    let err = refused(&good);
    assert!(
        err.contains(
            "checkpoint.bin: the checkpoint belongs to another scene: fps: 100.0 in the \
             checkpoint, 50.0 here"
        ),
        "{err}"
    );
}
