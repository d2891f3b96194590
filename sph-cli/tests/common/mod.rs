//! Helpers shared by the integration tests of the `sph` binary.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A fresh, empty scratch folder for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("sph-cli-tests")
        .join(name);
    if dir.exists() {
        std::fs::remove_dir_all(&dir).expect("remove the old scratch folder");
    }
    std::fs::create_dir_all(&dir).expect("create the scratch folder");
    dir
}

/// Runs `sph` with `args` in the folder `cwd`.
pub fn sph(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("start the sph binary")
}

/// Standard output as text.
pub fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Standard error as text.
pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Asserts that the command succeeded, showing its output otherwise.
pub fn assert_success(out: &Output) {
    assert!(
        out.status.success(),
        "sph failed with {}\n--- stdout\n{}\n--- stderr\n{}",
        out.status,
        stdout(out),
        stderr(out)
    );
}

/// Whether a line of stderr is a progress log line (`[hh:mm:ss] t = ...`), which runs print
/// when stderr is not a terminal.
pub fn is_progress_line(line: &str) -> bool {
    line.starts_with('[') && line.contains("] t = ")
}

/// Stderr without its progress log lines.
pub fn stderr_without_progress(out: &Output) -> String {
    stderr(out)
        .lines()
        .filter(|l| !is_progress_line(l))
        .map(|l| format!("{l}\n"))
        .collect()
}

/// Asserts that the command failed cleanly (non-zero exit, no panic) and returns its stderr
/// (without progress lines).
pub fn assert_failure(out: &Output) -> String {
    let err = stderr_without_progress(out);
    assert!(
        !out.status.success(),
        "sph should have failed\n--- stdout\n{}\n--- stderr\n{err}",
        stdout(out)
    );
    assert_eq!(
        out.status.code(),
        Some(1),
        "errors exit with status 1, not a signal or panic\n--- stderr\n{err}"
    );
    assert!(!err.contains("panicked"), "sph panicked:\n{err}");
    assert!(err.starts_with("error: "), "message format:\n{err}");
    err
}

/// A small dam break: a 0.2 x 0.3 x 0.1 m block of 750 particles (r = 0.01) in the corner of a
/// 0.5 x 0.4 x 0.1 m container, adaptive time step, 100 frames per second.
pub fn small_dam_break() -> serde_json::Value {
    serde_json::json!({
        "name": "small-dam-break",
        "particle_radius": 0.01,
        "materials": [{ "name": "water", "density": 1000.0, "viscosity": 1.0e-6 }],
        "fluids": [{
            "material": "water",
            "shape": { "type": "box", "min": [0.0, 0.0, 0.0], "max": [0.2, 0.3, 0.1] }
        }],
        "boundaries": [{ "type": "container", "min": [0.0, 0.0, 0.0], "max": [0.5, 0.4, 0.1] }],
        "end_time": 0.1,
        "fps": 100.0
    })
}

/// Runs [`small_dam_break`] to `end_time` from `dir/dam.json` into `dir/out` with `--quiet`
/// and the `extra` options, asserts that it succeeded, and returns the scene file and `out`.
pub fn run_small_dam_break(dir: &Path, end_time: f64, extra: &[&str]) -> (PathBuf, PathBuf) {
    let mut scene = small_dam_break();
    scene["end_time"] = serde_json::json!(end_time);
    let path = write_scene(dir, "dam.json", &scene);
    let out = dir.join("out");
    let mut args = vec!["run", arg(&path), "--out", arg(&out), "--quiet"];
    args.extend_from_slice(extra);
    assert_success(&sph(dir, &args));
    (path, out)
}

/// Fluid particles of [`small_dam_break`].
pub const SMALL_DAM_BREAK_PARTICLES: usize = 10 * 15 * 5;

/// Writes `scene` as pretty JSON to `dir/name` and returns the path.
pub fn write_scene(dir: &Path, name: &str, scene: &serde_json::Value) -> PathBuf {
    let path = dir.join(name);
    let text = serde_json::to_string_pretty(scene).expect("serialise the scene");
    std::fs::write(&path, text).expect("write the scene file");
    path
}

/// The frame files of an output folder, sorted.
pub fn frame_files(out: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(out.join("frames")) else {
        return Vec::new();
    };
    let mut files: Vec<PathBuf> = entries
        .map(|e| e.expect("list the frames").path())
        .filter(|p| p.extension().is_some_and(|e| e == "ply"))
        .collect();
    files.sort();
    files
}

/// `stats.csv` as a header and rows of cells.
pub fn read_stats(out: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(out.join("stats.csv")).expect("read stats.csv");
    let mut lines = text.lines();
    let header = lines
        .next()
        .expect("stats.csv has a header")
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    (header, rows)
}

/// A path as a command-line argument.
pub fn arg(path: &Path) -> &str {
    path.to_str().expect("test paths are UTF-8")
}
