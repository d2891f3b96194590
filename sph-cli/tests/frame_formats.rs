//! `sph run --format ply|vtk|both`: VTU frames with their `.pvd` series, and frame files of an
//! earlier run in another format going away.

mod common;

use std::path::{Path, PathBuf};

use common::*;

/// The names of the files of `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Runs the small dam break to 0.02 s at 200 frames per second (frames 0..=4) into `out`.
fn run(dir: &Path, out: &Path, format: &str) {
    let scene = write_scene(dir, "dam.json", &small_dam_break());
    let args = [
        "run",
        arg(&scene),
        "--end-time",
        "0.02",
        "--fps",
        "200",
        "--format",
        format,
        "--out",
        arg(out),
        "-q",
        // The later run of a test goes into the folder of the earlier one.
        "--overwrite",
    ];
    assert_success(&sph(dir, &args));
}

fn frame_names(extension: &str) -> Vec<String> {
    (0..5)
        .map(|k| format!("frame_{k:05}.{extension}"))
        .collect()
}

#[test]
fn vtk_writes_vtu_frames_and_a_pvd_series() {
    let dir = scratch("format_vtk");
    let out = dir.join("out");
    run(&dir, &out, "vtk");
    assert_eq!(names(&out.join("frames")), frame_names("vtu"));
    assert_eq!(
        names(&out),
        ["frames", "frames.pvd", "scene.json", "stats.csv"]
    );

    let series = sph_io::read_pvd(out.join("frames.pvd")).unwrap();
    let files: Vec<&str> = series.iter().map(|e| e.file.as_str()).collect();
    let expected: Vec<String> = frame_names("vtu")
        .iter()
        .map(|n| format!("frames/{n}"))
        .collect();
    assert_eq!(files, expected);
    for (k, entry) in series.iter().enumerate() {
        assert!(
            (entry.time - k as f64 / 200.0).abs() < 1e-6,
            "frame {k} at t = {}",
            entry.time
        );
        let frame = sph_io::read_vtu(out.join(&entry.file)).unwrap();
        assert_eq!(frame.time, Some(entry.time), "{}", entry.file);
        assert_eq!(frame.point_count, SMALL_DAM_BREAK_PARTICLES);
        assert_eq!(frame.points.len(), SMALL_DAM_BREAK_PARTICLES);
        for array in ["velocity", "density", "pressure", "id"] {
            let values = &frame.point_array(array).unwrap().values;
            assert!(values.iter().all(|v| v.is_finite()), "{array}");
        }
        let density = &frame.point_array("density").unwrap().values;
        // Summed densities: below the rest density at the free surface, near it inside.
        let densest = density.iter().copied().fold(f64::MIN, f64::max);
        assert!(density.iter().all(|&d| d > 0.0), "{}", entry.file);
        assert!((990.0..1100.0).contains(&densest), "{densest}");
    }
}

#[test]
fn both_formats_hold_the_same_particles_and_a_later_ply_run_clears_the_vtk_files() {
    let dir = scratch("format_both");
    let out = dir.join("out");
    run(&dir, &out, "both");
    let mut both = frame_names("ply");
    both.extend(frame_names("vtu"));
    both.sort();
    assert_eq!(names(&out.join("frames")), both);

    let frame = |k: usize, ext: &str| -> PathBuf { out.join(format!("frames/frame_{k:05}.{ext}")) };
    for k in [0, 4] {
        let ply = sph_io::read_ply(frame(k, "ply")).unwrap();
        let vtu = sph_io::read_vtu(frame(k, "vtu")).unwrap();
        assert_eq!(ply.time, vtu.time);
        // PLY stores single precision, VTU the simulation's: equal after rounding to f32.
        let to_f32 =
            |v: &[[f64; 3]]| -> Vec<[f32; 3]> { v.iter().map(|p| p.map(|x| x as f32)).collect() };
        assert_eq!(to_f32(&ply.positions().unwrap()), to_f32(&vtu.points));
        let velocity = vtu.point_array("velocity").unwrap().vectors().unwrap();
        assert_eq!(to_f32(&ply.velocities().unwrap()), to_f32(&velocity));
        let ids: Vec<f64> = ply.ids.unwrap().iter().map(|&i| f64::from(i)).collect();
        assert_eq!(ids, vtu.point_array("id").unwrap().values);
    }

    run(&dir, &out, "ply");
    assert_eq!(names(&out.join("frames")), frame_names("ply"));
    assert!(
        !out.join("frames.pvd").exists(),
        "the series of the VTK run stays"
    );
}

#[test]
fn format_is_documented_and_checked() {
    let dir = scratch("format_help");
    let out = sph(&dir, &["run", "--help"]);
    assert_success(&out);
    let text = stdout(&out);
    for needle in ["--format <FORMAT>", "ply", "vtk", "both", "frames.pvd"] {
        assert!(text.contains(needle), "help lacks `{needle}`:\n{text}");
    }
    for args in [
        &["run", "--format", "obj"][..],
        &["run", "--format", "vtk", "--no-frames"][..],
    ] {
        let out = sph(&dir, args);
        assert!(!out.status.success(), "{args:?} should fail");
        let err = stderr(&out);
        assert!(
            err.contains("--format") || err.contains("obj"),
            "{args:?}: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
}
