//! `sph run`, `sph scenes`, `sph scene` and `sph bench` end to end, on tiny runs.

mod common;

use common::*;
use sph_sim::Scene;

/// Columns stats.csv must have.
const STATS_COLUMNS: [&str; 11] = [
    "step",
    "time",
    "dt",
    "pressure_iterations",
    "divergence_iterations",
    "mean_density_error",
    "max_density_error",
    "max_speed",
    "kinetic_energy",
    "position_corrections",
    "wall_seconds",
];

#[test]
fn run_writes_frames_stats_and_a_scene_json_that_runs_again() {
    let dir = scratch("run_outputs");
    let first = dir.join("first");
    let out = sph(
        &dir,
        &[
            "run",
            "hydrostatic",
            "--no-settle",
            "--end-time",
            "0.02",
            "--fps",
            "200",
            "--out",
            arg(&first),
        ],
    );
    assert_success(&out);
    let report = stdout(&out);
    for needle in ["particle-steps/s", "pressure", "frames", "neighbors"] {
        assert!(
            report.contains(needle),
            "report lacks `{needle}`:\n{report}"
        );
    }

    // Frames 0..=4 at t = k / 200, all with the same particles.
    let frames = frame_files(&first);
    let names: Vec<String> = frames
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        names,
        (0..5)
            .map(|k| format!("frame_{k:05}.ply"))
            .collect::<Vec<_>>()
    );
    let mut scene = sph_sim::scenes::builtin("hydrostatic").unwrap();
    scene.settle = None;
    let particles = sph_sim::Simulation::new(&scene).unwrap().fluid().len();
    for (k, path) in frames.iter().enumerate() {
        let ply = sph_io::read_ply(path).unwrap();
        assert_eq!(ply.vertex_count, particles, "{}", path.display());
        let t = ply.time.expect("frames carry their time");
        assert!((t - k as f64 / 200.0).abs() < 1e-6, "frame {k} at t = {t}");
    }

    // stats.csv: the columns, one row per step, steps counting from 1, time reaching 0.02.
    let (header, rows) = read_stats(&first);
    for column in STATS_COLUMNS {
        assert!(
            header.iter().any(|h| h == column),
            "stats.csv lacks `{column}`: {header:?}"
        );
    }
    assert!(rows.len() >= 4, "{} rows", rows.len());
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), header.len());
        assert_eq!(row[0], (i + 1).to_string());
    }
    let time_col = header.iter().position(|h| h == "time").unwrap();
    let last_time: f64 = rows.last().unwrap()[time_col].parse().unwrap();
    assert!(last_time >= 0.02 - 1e-9, "ends at {last_time}");

    // scene.json: the resolved scene with the overrides, runnable as is.
    let scene_json = first.join("scene.json");
    let scene = Scene::from_file(&scene_json).unwrap();
    assert_eq!(scene.name, "hydrostatic");
    assert_eq!(scene.end_time, 0.02);
    assert_eq!(scene.fps, 200.0);
    assert_eq!(scene.settle, None, "--no-settle is recorded");

    let second = dir.join("second");
    let out = sph(
        &dir,
        &["run", arg(&scene_json), "--out", arg(&second), "--quiet"],
    );
    assert_success(&out);
    let again = frame_files(&second);
    assert_eq!(again.len(), frames.len());
    for (a, b) in frames.iter().zip(&again) {
        assert!(
            std::fs::read(a).unwrap() == std::fs::read(b).unwrap(),
            "{} differs from {}: scene.json does not reproduce the run",
            b.display(),
            a.display()
        );
    }
}

#[test]
fn default_output_folder_is_named_after_the_scene_and_old_frames_go() {
    let dir = scratch("default_out");
    let args = [
        "run",
        "hydrostatic",
        "--no-settle",
        "--end-time",
        "0.01",
        "--fps",
        "200",
        "-q",
    ];
    assert_success(&sph(&dir, &args));
    let out = dir.join("out").join("hydrostatic");
    assert_eq!(frame_files(&out).len(), 3);
    // A stale frame of a longer earlier run does not survive the next run with --overwrite.
    std::fs::copy(
        out.join("frames/frame_00000.ply"),
        out.join("frames/frame_00099.ply"),
    )
    .unwrap();
    assert_success(&sph(&dir, &[&args[..], &["--overwrite"]].concat()));
    assert_eq!(frame_files(&out).len(), 3);
}

#[test]
fn quiet_no_frames_and_solver_override() {
    let dir = scratch("quiet_wcsph");
    let out_dir = dir.join("out");
    let out = sph(
        &dir,
        &[
            "run",
            "hydrostatic",
            "--no-settle",
            "--end-time",
            "0.003",
            "--solver",
            "wcsph",
            "--no-frames",
            "--quiet",
            "--out",
            arg(&out_dir),
        ],
    );
    assert_success(&out);
    let text = stdout(&out);
    assert_eq!(text.lines().count(), 1, "quiet prints one line:\n{text}");
    assert!(
        text.contains("hydrostatic") && text.contains("steps"),
        "{text}"
    );
    assert!(stderr(&out).is_empty(), "quiet: {}", stderr(&out));
    assert!(frame_files(&out_dir).is_empty());
    let scene = Scene::from_file(&out_dir.join("scene.json")).unwrap();
    assert_eq!(scene.pressure.kind(), "wcsph");
    let (_, rows) = read_stats(&out_dir);
    assert!(!rows.is_empty());
}

#[test]
fn verbose_prints_settings_and_stage_table() {
    let dir = scratch("verbose");
    let out = sph(
        &dir,
        &[
            "run",
            "hydrostatic",
            "--no-settle",
            "--end-time",
            "0.005",
            "--no-frames",
            "-v",
            "--out",
            arg(&dir.join("out")),
        ],
    );
    assert_success(&out);
    let text = stdout(&out);
    for needle in [
        "Settings",
        "\"type\":\"dfsph\"",
        "pipeline",
        "max ms",
        "share",
    ] {
        assert!(text.contains(needle), "verbose lacks `{needle}`:\n{text}");
    }
}

#[test]
fn thread_count_does_not_change_the_results() {
    let dir = scratch("determinism");
    let mut scene = small_dam_break();
    // Loops over fewer than twice the parallel grain run on the calling thread whatever the
    // thread count, so the column must be large enough to be split into several tasks: at
    // r = 5 mm it holds 20 x 30 x 10 = 6,000 particles (checked below).
    scene["particle_radius"] = serde_json::json!(0.005);
    scene["end_time"] = serde_json::json!(0.1);
    let path = write_scene(&dir, "dam.json", &scene);
    let outs: Vec<_> = ["1", "2"]
        .iter()
        .map(|threads| {
            let out_dir = dir.join(format!("threads-{threads}"));
            let out = sph(
                &dir,
                &[
                    "run",
                    arg(&path),
                    "--threads",
                    threads,
                    "-q",
                    "--out",
                    arg(&out_dir),
                ],
            );
            assert_success(&out);
            out_dir
        })
        .collect();

    let (a, b) = (frame_files(&outs[0]), frame_files(&outs[1]));
    assert_eq!(a.len(), 11);
    let first = std::fs::read(&a[0]).unwrap();
    let header = String::from_utf8_lossy(&first[..first.len().min(4096)]);
    let vertices: usize = header
        .lines()
        .find_map(|l| l.strip_prefix("element vertex "))
        .and_then(|n| n.trim().parse().ok())
        .expect("vertex count in the PLY header");
    assert!(
        vertices >= 4 * sph_sim::neighbors::parallel::CHUNK,
        "{vertices} particles do not split into several parallel tasks"
    );
    assert_eq!(a.len(), b.len());
    for (fa, fb) in a.iter().zip(&b) {
        assert_eq!(fa.file_name(), fb.file_name());
        assert!(
            std::fs::read(fa).unwrap() == std::fs::read(fb).unwrap(),
            "{} differs between 1 and 2 threads",
            fa.file_name().unwrap().to_string_lossy()
        );
    }

    let (header_a, rows_a) = read_stats(&outs[0]);
    let (header_b, rows_b) = read_stats(&outs[1]);
    assert_eq!(header_a, header_b);
    assert!(
        rows_a.len() >= 30,
        "a few dozen steps, got {}",
        rows_a.len()
    );
    assert_eq!(rows_a.len(), rows_b.len());
    let wall = header_a.iter().position(|h| h == "wall_seconds").unwrap();
    for (ra, rb) in rows_a.iter().zip(&rows_b) {
        for (k, column) in header_a.iter().enumerate() {
            if k != wall {
                assert_eq!(ra[k], rb[k], "step {}: column {column}", ra[0]);
            }
        }
    }
}

#[test]
fn unstable_run_names_step_time_and_particle_and_keeps_its_frames() {
    let dir = scratch("unstable_speed");
    let mut scene = small_dam_break();
    // Free fall reaches 0.5 m/s after about 0.05 s: a few frames at 200 fps first.
    scene["max_speed"] = serde_json::json!(0.5);
    scene["fps"] = serde_json::json!(200.0);
    let path = write_scene(&dir, "unstable.json", &scene);
    let out_dir = dir.join("out");
    let out = sph(&dir, &["run", arg(&path), "--out", arg(&out_dir)]);
    let err = assert_failure(&out);
    for needle in [
        "simulation unstable at step ",
        ", t = ",
        "particle id ",
        "exceeds",
    ] {
        assert!(err.contains(needle), "message lacks `{needle}`:\n{err}");
    }
    let step: u64 = err
        .split("unstable at step ")
        .nth(1)
        .and_then(|s| s.split(',').next())
        .and_then(|s| s.parse().ok())
        .expect("a step number in the message");

    let frames = frame_files(&out_dir);
    assert!(frames.len() >= 2, "{} frames kept", frames.len());
    assert!(
        err.contains(&format!("the {} frames written before it", frames.len())),
        "{err}"
    );
    let mut previous = -1.0;
    for path in &frames {
        let ply = sph_io::read_ply(path).unwrap();
        assert_eq!(ply.vertex_count, SMALL_DAM_BREAK_PARTICLES);
        assert_eq!(ply.positions().unwrap().len(), SMALL_DAM_BREAK_PARTICLES);
        let t = ply.time.unwrap();
        assert!(t > previous, "frame times increase");
        previous = t;
    }
    // stats.csv holds the steps completed before the failing one.
    let (_, rows) = read_stats(&out_dir);
    assert_eq!(rows.len() as u64, step - 1);
}

#[test]
fn huge_fixed_time_step_is_unstable_at_the_first_step() {
    let dir = scratch("unstable_dt");
    let mut scene = small_dam_break();
    scene["time_step"] = serde_json::json!({ "mode": "fixed", "dt": 0.5 });
    // A frame per step at most (more frames than steps are refused).
    scene["fps"] = serde_json::json!(2.0);
    let path = write_scene(&dir, "dt.json", &scene);
    let out_dir = dir.join("out");
    let out = sph(&dir, &["run", arg(&path), "--out", arg(&out_dir)]);
    let err = assert_failure(&out);
    assert!(
        err.contains("unstable at step 1, t = 0.000000 s, particle id "),
        "{err}"
    );
    let frames = frame_files(&out_dir);
    assert_eq!(frames.len(), 1, "the initial frame");
    let ply = sph_io::read_ply(&frames[0]).unwrap();
    assert_eq!(ply.vertex_count, SMALL_DAM_BREAK_PARTICLES);
    assert_eq!(ply.time, Some(0.0));
}

#[test]
fn scenes_lists_every_builtin() {
    let dir = scratch("scenes");
    let out = sph(&dir, &["scenes"]);
    assert_success(&out);
    let text = stdout(&out);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), sph_sim::scenes::BUILTIN.len(), "{text}");
    for ((name, description), line) in sph_sim::scenes::BUILTIN.iter().zip(&lines) {
        assert!(line.starts_with(name), "{line}");
        assert!(line.ends_with(description), "{line}");
    }
    assert!(text.contains("dam-break (default)"), "{text}");
    for name in [
        "dam-break",
        "hydrostatic",
        "martin-moyce",
        "bench-dam-break",
        "falling-blocks",
        "falling-blocks-low",
        "dam-break-pair",
        "column-sphere",
    ] {
        assert!(text.contains(name), "{text}");
    }
}

#[test]
fn scene_prints_the_builtin_as_json() {
    let dir = scratch("scene_json");
    let out = sph(&dir, &["scene", "martin-moyce"]);
    assert_success(&out);
    let scene = Scene::from_json_str(&stdout(&out), "stdout").unwrap();
    assert_eq!(Some(scene), sph_sim::scenes::builtin("martin-moyce"));
}

#[test]
fn help_documents_every_run_option() {
    let dir = scratch("help");
    let out = sph(&dir, &["run", "--help"]);
    assert_success(&out);
    let text = stdout(&out);
    for option in [
        "--out <DIR>",
        "--end-time <SECONDS>",
        "--fps <N>",
        "--threads <N>",
        "--solver <SOLVER>",
        "--no-frames",
        "--overwrite",
        "--max-memory <GIB>",
        "-q, --quiet",
        "-v, --verbose",
        "dfsph",
        "wcsph",
    ] {
        assert!(text.contains(option), "help lacks `{option}`:\n{text}");
    }
}

#[test]
fn bench_json_reports_timings() {
    let dir = scratch("bench");
    let out = sph(
        &dir,
        &[
            "bench",
            "--steps",
            "2",
            "--warmup",
            "1",
            "--threads",
            "2",
            "--json",
        ],
    );
    assert_success(&out);
    let v: serde_json::Value = serde_json::from_str(stdout(&out).trim()).unwrap();
    assert_eq!(v["scene"], "bench-dam-break");
    assert_eq!(v["fluid_particles"], 32768);
    assert_eq!(v["threads"], 2);
    assert_eq!(v["steps"], 2);
    assert_eq!(v["warmup_steps"], 1);
    for key in [
        "ms_per_step_mean",
        "ms_per_step_median",
        "particle_steps_per_second",
    ] {
        assert!(v[key].as_f64().is_some_and(|x| x > 0.0), "{key}: {v}");
    }
    // The solves stop before iterating when the error is within tolerance, as in the first
    // steps of a column at rest on its lattice.
    assert!(
        v["mean_pressure_iterations"]
            .as_f64()
            .is_some_and(|x| x >= 0.0),
        "{v}"
    );
    assert!(
        v["mean_divergence_iterations"]
            .as_f64()
            .is_some_and(|x| x >= 0.0),
        "{v}"
    );
    let stages = v["stages"].as_array().unwrap();
    assert!(stages.iter().any(|s| s["name"] == "pressure"), "{v}");
    assert!(v["peak_memory_mib"].is_null() || v["peak_memory_mib"].as_f64().unwrap() > 0.0);
}
