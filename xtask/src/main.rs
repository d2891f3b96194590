//! Project automation, run as `cargo xtask TASK` (alias in `.cargo/config.toml`).
//!
//! - `cargo xtask ci`: the checks of `.ci/run` (format, clippy, tests, docs), in the same order
//!   and with the same flags.
//! - `cargo xtask bench`: builds `sph` with `--release`, runs `sph bench --json` and prints a
//!   readable report.
//! - `cargo xtask export-scenes`: writes every built-in scene to `scenes/<name>.json`, as
//!   `sph scene NAME` prints it (a test of `sph-sim` checks that the files stay equal).

#![forbid(unsafe_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};

#[derive(Debug, Parser)]
#[command(
    name = "cargo xtask",
    about = "Project automation for the SPH workspace"
)]
struct Cli {
    #[command(subcommand)]
    task: Task,
}

#[derive(Debug, Subcommand)]
enum Task {
    /// Run the CI checks of .ci/run: rustfmt, clippy, the test suite and the docs.
    Ci,
    /// Build sph with --release, run `sph bench --json` and print a readable report.
    Bench {
        /// Worker threads of the benchmark.
        #[arg(long, value_name = "N", default_value_t = 2)]
        threads: usize,
        /// Timed steps.
        #[arg(long, value_name = "N", default_value_t = 200)]
        steps: u64,
        /// Untimed warm-up steps.
        #[arg(long, value_name = "N", default_value_t = 5)]
        warmup: u64,
        /// Also print the raw JSON line of `sph bench --json`.
        #[arg(long)]
        json: bool,
        /// Fluid of the scene (`sph bench --fluid`): inviscid, newtonian or cross.
        #[arg(long, value_name = "FLUID", default_value = "inviscid")]
        fluid: String,
    },
    /// Write every built-in scene to scenes/NAME.json (as `sph scene NAME` prints it) and
    /// remove the JSON files there that are no built-in scene.
    ExportScenes,
}

/// One CI check: a name, the cargo arguments and extra environment variables.
struct Check {
    name: &'static str,
    args: &'static [&'static str],
    env: &'static [(&'static str, &'static str)],
}

/// The checks of `.ci/run`, in order. A test of this crate checks that `.ci/run` runs exactly
/// these commands.
const CHECKS: [Check; 4] = [
    Check {
        name: "format",
        args: &["fmt", "--all", "--check"],
        env: &[],
    },
    Check {
        name: "clippy",
        args: &[
            "clippy",
            "--workspace",
            "--all-targets",
            "--",
            "-D",
            "warnings",
        ],
        env: &[],
    },
    Check {
        name: "test",
        args: &["test", "--workspace", "--profile", "release-test"],
        env: &[],
    },
    Check {
        name: "doc",
        args: &["doc", "--workspace", "--no-deps"],
        env: &[("RUSTDOCFLAGS", "-D warnings")],
    },
];

/// Tool versions printed before the checks, as `.ci/run` prints them.
const VERSIONS: [&[&str]; 4] = [
    &["rustc", "--version"],
    &["cargo", "--version"],
    &["cargo", "fmt", "--version"],
    &["cargo", "clippy", "--version"],
];

/// The workspace root (the folder above this crate).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

/// The cargo that runs this task (`$CARGO`), or `cargo` from the path.
fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".into())
}

/// A command for `program args...`, `cargo` standing for [`cargo`], run in the root.
fn command(program: &str, args: &[&str]) -> Command {
    let mut cmd = Command::new(if program == "cargo" {
        cargo()
    } else {
        program.to_string()
    });
    cmd.args(args).current_dir(root());
    cmd
}

fn shown(env: &[(&str, &str)], program: &str, args: &[&str]) -> String {
    let mut s = String::new();
    for (k, v) in env {
        s.push_str(&format!("{k}='{v}' "));
    }
    s.push_str(program);
    for a in args {
        s.push(' ');
        s.push_str(a);
    }
    s
}

fn ci() -> Result<()> {
    println!("== tool versions");
    for v in VERSIONS {
        let out = command(v[0], &v[1..])
            .stderr(Stdio::inherit())
            .output()
            .with_context(|| format!("cannot run `{}`", v.join(" ")))?;
        if !out.status.success() {
            bail!("`{}` failed ({})", v.join(" "), out.status);
        }
        print!("{}", String::from_utf8_lossy(&out.stdout));
    }
    let mut times = Vec::new();
    for check in &CHECKS {
        println!(
            "== {}: {}",
            check.name,
            shown(check.env, "cargo", check.args)
        );
        let start = Instant::now();
        let status = command("cargo", check.args)
            .envs(check.env.iter().copied())
            .status()
            .with_context(|| format!("cannot run cargo {}", check.args.join(" ")))?;
        let seconds = start.elapsed().as_secs_f64();
        if !status.success() {
            bail!(
                "CI check `{}` failed ({status}) after {seconds:.1} s: {}",
                check.name,
                shown(check.env, "cargo", check.args)
            );
        }
        times.push((check.name, seconds));
    }
    println!("== all CI checks passed");
    for (name, seconds) in times {
        println!("  {name:8} {seconds:8.1} s");
    }
    Ok(())
}

fn number(v: &serde_json::Value, key: &str) -> Result<f64> {
    v[key]
        .as_f64()
        .with_context(|| format!("`sph bench --json` gave no number `{key}`: {v}"))
}

fn bench(threads: usize, steps: u64, warmup: u64, fluid: &str, raw: bool) -> Result<()> {
    let (threads, steps, warmup) = (threads.to_string(), steps.to_string(), warmup.to_string());
    let args = [
        "run",
        "--release",
        "--package",
        "sph-cli",
        "--bin",
        "sph",
        "--",
        "bench",
        "--json",
        "--threads",
        &threads,
        "--steps",
        &steps,
        "--warmup",
        &warmup,
        "--fluid",
        fluid,
    ];
    eprintln!("== {}", shown(&[], "cargo", &args));
    let out = command("cargo", &args)
        .stderr(Stdio::inherit())
        .output()
        .context("cannot run cargo")?;
    if !out.status.success() {
        bail!("`sph bench` failed ({})", out.status);
    }
    let text = String::from_utf8(out.stdout).context("`sph bench --json` printed non-UTF-8")?;
    let v: serde_json::Value = serde_json::from_str(text.trim())
        .with_context(|| format!("`sph bench --json` printed no JSON object: {text}"))?;
    if raw {
        println!("{}", text.trim());
    }
    print_report(&v)
}

fn print_report(v: &serde_json::Value) -> Result<()> {
    let fluid = number(v, "fluid_particles")?;
    println!(
        "Benchmark {}, {} fluid ({} fluid, {} boundary particles), {} threads, {} warm-up + {} timed steps, release build",
        v["scene"].as_str().unwrap_or("?"),
        v["fluid"].as_str().unwrap_or("?"),
        fluid,
        v["boundary_particles"],
        v["threads"],
        v["warmup_steps"],
        v["steps"]
    );
    println!(
        "  ms/step            {:.2} mean, {:.2} median (min {:.2}, max {:.2})",
        number(v, "ms_per_step_mean")?,
        number(v, "ms_per_step_median")?,
        number(v, "ms_per_step_min")?,
        number(v, "ms_per_step_max")?
    );
    println!(
        "  particle-steps/s   {:.4e}",
        number(v, "particle_steps_per_second")?
    );
    println!(
        "  iterations/step    {:.2} pressure, {:.2} divergence (mean)",
        number(v, "mean_pressure_iterations")?,
        number(v, "mean_divergence_iterations")?
    );
    println!(
        "  density error      {:.4}% (mean)",
        100.0 * number(v, "mean_density_error")?
    );
    println!("  setup              {:.2} s", number(v, "setup_seconds")?);
    match v["peak_memory_mib"].as_f64() {
        Some(m) => println!("  peak memory        {m:.1} MiB"),
        None => println!("  peak memory        n/a"),
    }
    println!("  per stage              ms/step    share");
    if let Some(stages) = v["stages"].as_array() {
        for s in stages {
            println!(
                "    {:20} {:>8.3}  {:>6.1}%",
                s["name"].as_str().unwrap_or("?"),
                s["ms_per_step"].as_f64().unwrap_or(f64::NAN),
                100.0 * s["share"].as_f64().unwrap_or(f64::NAN)
            );
        }
    }
    Ok(())
}

/// The folder of the exported built-in scenes.
const SCENES_DIR: &str = "scenes";

/// The file of each built-in scene in the scenes folder and its text: the JSON of
/// `sph scene NAME`, with a final newline.
fn scene_files() -> Result<Vec<(String, String)>> {
    sph_sim::scenes::BUILTIN
        .iter()
        .map(|(name, _)| {
            let scene = sph_sim::scenes::builtin(name)
                .with_context(|| format!("built-in scene `{name}` is listed but not defined"))?;
            Ok((format!("{name}.json"), format!("{}\n", scene.to_json())))
        })
        .collect()
}

/// `path` relative to the workspace root where it lies below it.
fn shown_path(path: &Path) -> String {
    let root = root();
    path.strip_prefix(&root)
        .unwrap_or(path)
        .display()
        .to_string()
}

/// Writes the built-in scenes into `dir` and removes the other `.json` files there.
fn export_scenes(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let files = scene_files()?;
    for (file, text) in &files {
        let path = dir.join(file);
        std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))?;
        println!("wrote {}", shown_path(&path));
    }
    let entries =
        std::fs::read_dir(dir).with_context(|| format!("cannot list {}", dir.display()))?;
    for entry in entries {
        let path = entry
            .with_context(|| format!("cannot list {}", dir.display()))?
            .path();
        let stale = path.extension().is_some_and(|e| e == "json")
            && !files
                .iter()
                .any(|(file, _)| path.file_name().is_some_and(|n| n == file.as_str()));
        if stale {
            std::fs::remove_file(&path)
                .with_context(|| format!("cannot remove {}", path.display()))?;
            println!(
                "removed {} (no built-in scene of that name)",
                shown_path(&path)
            );
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.task {
        Task::Ci => ci(),
        Task::Bench {
            threads,
            steps,
            warmup,
            json,
            fluid,
        } => bench(threads, steps, warmup, &fluid, json),
        Task::ExportScenes => export_scenes(&root().join(SCENES_DIR)),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `.ci/run` without comments, for matching command lines.
    fn ci_script() -> String {
        let text = std::fs::read_to_string(root().join(".ci/run")).expect("read .ci/run");
        text.lines()
            .map(|l| l.trim())
            .filter(|l| !l.starts_with('#'))
            .collect::<Vec<_>>()
            .join("\n")
    }

    #[test]
    fn ci_script_runs_the_same_checks_in_the_same_order() {
        let script = ci_script();
        let mut from = 0;
        for check in &CHECKS {
            let line = shown(check.env, "cargo", check.args);
            let at = script[from..]
                .find(&line)
                .unwrap_or_else(|| panic!(".ci/run lacks `{line}` (after the previous check)"));
            from += at + line.len();
        }
        let commands = script
            .lines()
            .filter(|l| l.contains("cargo ") && !l.contains("--version"))
            .count();
        assert_eq!(commands, CHECKS.len(), ".ci/run runs other cargo commands");
        for v in VERSIONS {
            assert!(
                script.contains(&v.join(" ")),
                ".ci/run lacks `{}`",
                v.join(" ")
            );
        }
    }

    #[test]
    fn export_writes_every_builtin_scene_and_removes_stale_files() {
        let dir = std::env::temp_dir().join(format!("xtask-scenes-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("retired-scene.json"), "{}").unwrap();
        std::fs::write(dir.join("notes.txt"), "kept").unwrap();
        export_scenes(&dir).unwrap();
        for (name, _) in sph_sim::scenes::BUILTIN {
            let text = std::fs::read_to_string(dir.join(format!("{name}.json"))).unwrap();
            let scene = sph_sim::Scene::from_json_str(&text, name).unwrap();
            assert_eq!(Some(scene), sph_sim::scenes::builtin(name), "{name}");
        }
        assert!(!dir.join("retired-scene.json").exists());
        assert!(dir.join("notes.txt").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn ci_script_is_strict_bash() {
        let text = std::fs::read_to_string(root().join(".ci/run")).unwrap();
        assert!(text.starts_with("#!/usr/bin/env bash\n"));
        assert!(text.contains("set -euo pipefail"));
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(root().join(".ci/run"))
                .unwrap()
                .permissions()
                .mode();
            assert!(mode & 0o111 != 0, ".ci/run is not executable");
        }
    }
}
