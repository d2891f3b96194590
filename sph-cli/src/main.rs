//! `sph`: run SPH fluid scenes (JSON files or built-in ones), write PLY or VTK frames and
//! per-step statistics, list and print the built-in scenes, benchmark the DFSPH step, and draw
//! runs as PNG pictures and plots.

#![forbid(unsafe_code)]

mod bench;
mod check;
mod format;
mod interrupt;
mod limits;
mod load;
mod output;
mod preview;
mod progress;
mod render;
mod report;
mod resume;
mod run;
mod surface;

use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand, ValueEnum};
use sph_sim::scenes;

/// Run SPH fluid simulations: DFSPH or WCSPH, scenes from JSON files or built in.
///
/// `sph run` writes OUT/frames/frame_00000.ply and so on (binary PLY, one per frame; with
/// `--format vtk` frame_00000.vtu and OUT/frames.pvd),
/// OUT/stats.csv (one row per step) and OUT/scene.json (the fully resolved scene, runnable
/// again with `sph run OUT/scene.json --overwrite`); with `--checkpoint-every N` also
/// OUT/checkpoint.bin, from which `sph resume OUT` continues the run.
///
/// Exit status: 0 when done, 1 on an error, 2 on a usage error, 130 when Ctrl-C stopped a run
/// (after a whole step, with its frames and stats.csv complete).
#[derive(Debug, Parser)]
#[command(name = "sph", version, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a scene: write PLY or VTK frames, stats.csv and the resolved scene.json.
    Run(run::RunArgs),
    /// Validate a scene and show what it would simulate (particles, memory, materials,
    /// pipeline, time step) without running it.
    Check(check::CheckArgs),
    /// Continue a run from OUT/checkpoint.bin: frames and stats.csv go on where it was taken.
    Resume(resume::ResumeArgs),
    /// List the built-in scenes.
    Scenes,
    /// Print a built-in scene as JSON, a starting point for a scene file of your own.
    Scene {
        /// Name of a built-in scene (see `sph scenes`).
        #[arg(value_name = "NAME")]
        name: String,
    },
    /// Time DFSPH steps of the built-in bench-dam-break scene (writes no files).
    Bench(bench::BenchArgs),
    /// Draw the frames of a run to PNG: shaded particles coloured by a field, or a contact sheet.
    Render(render::RenderArgs),
    /// Draw stats.csv of a run to PNG line plots (OUT/plots).
    Plot(render::PlotArgs),
    /// Reconstruct the liquid surface of a run's frames as meshes (OUT/surface), with the
    /// particles' fields at the vertices.
    Surface(surface::SurfaceArgs),
}

/// Pressure solvers selectable on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Solver {
    /// Divergence-free SPH (Bender and Koschier), implicit.
    Dfsph,
    /// Weakly compressible SPH with the Tait equation, explicit.
    Wcsph,
}

impl Solver {
    /// The name `Scene::with_pressure_solver` takes.
    pub fn name(self) -> &'static str {
        match self {
            Solver::Dfsph => "dfsph",
            Solver::Wcsph => "wcsph",
        }
    }
}

/// Frame formats selectable on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum FrameFormatArg {
    /// Binary PLY, frames/frame_00000.ply (Houdini, Blender, ParaView).
    #[default]
    Ply,
    /// VTK XML frames/frame_00000.vtu and the series frames.pvd (ParaView).
    Vtk,
    /// Both side by side.
    Both,
}

impl From<FrameFormatArg> for sph_sim::FrameFormat {
    fn from(format: FrameFormatArg) -> Self {
        match format {
            FrameFormatArg::Ply => Self::Ply,
            FrameFormatArg::Vtk => Self::Vtk,
            FrameFormatArg::Both => Self::Both,
        }
    }
}

/// A simulation number as `f64` (`Real` is `f64`, or `f32` with sph-kernels' `f32` feature).
#[allow(clippy::unnecessary_cast)]
fn real(x: sph_sim::Real) -> f64 {
    x as f64
}

/// An `f64` from the command line as a simulation number.
#[allow(clippy::unnecessary_cast)]
fn to_real(x: f64) -> sph_sim::Real {
    x as sph_sim::Real
}

/// Parses a positive finite number (`--end-time`, `--fps`).
fn positive(s: &str) -> Result<f64, String> {
    let x: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number"))?;
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(format!("must be a positive finite number, got {s}"))
    }
}

/// Parses a thread count: a whole number from 1 to 4096.
fn thread_count(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if (1..=4096).contains(&n) => Ok(n),
        _ => Err(format!("must be a whole number from 1 to 4096, got `{s}`")),
    }
}

/// Parses a step count: a whole number of at least 1.
fn step_count(s: &str) -> Result<u64, String> {
    match s.trim().parse::<u64>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err(format!("must be a whole number of at least 1, got `{s}`")),
    }
}

/// Builds the global rayon pool with exactly `threads` threads, before any parallel work.
fn init_threads(threads: Option<usize>) -> Result<()> {
    if let Some(n) = threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .thread_name(|i| format!("sph-worker-{i}"))
            .build_global()
            .with_context(|| format!("cannot start {n} worker threads"))?;
    }
    Ok(())
}

fn list_scenes() {
    let labels: Vec<String> = scenes::BUILTIN
        .iter()
        .map(|&(name, _)| {
            if name == scenes::DEFAULT {
                format!("{name} (default)")
            } else {
                name.to_string()
            }
        })
        .collect();
    let width = labels.iter().map(String::len).max().unwrap_or(0);
    for (label, (_, description)) in labels.iter().zip(scenes::BUILTIN) {
        println!("{label:width$}  {description}");
    }
}

fn dispatch(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Run(args) => {
            init_threads(args.threads)?;
            Ok(match run::run(&args)? {
                run::RunEnd::Completed => ExitCode::SUCCESS,
                run::RunEnd::Interrupted => ExitCode::from(interrupt::EXIT_INTERRUPTED),
            })
        }
        Command::Check(args) => {
            check::run(&args)?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Resume(args) => {
            init_threads(args.threads)?;
            Ok(match resume::resume(&args)? {
                run::RunEnd::Completed => ExitCode::SUCCESS,
                run::RunEnd::Interrupted => ExitCode::from(interrupt::EXIT_INTERRUPTED),
            })
        }
        Command::Scenes => {
            list_scenes();
            Ok(ExitCode::SUCCESS)
        }
        Command::Scene { name } => {
            println!("{}", load::builtin(&name)?.to_json());
            Ok(ExitCode::SUCCESS)
        }
        Command::Bench(args) => {
            init_threads(args.threads)?;
            bench::run(&args)?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Render(args) => {
            render::render(&args)?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Plot(args) => {
            render::plot(&args)?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Surface(args) => {
            surface::surface(&args)?;
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// Prints an error and its chain of causes, one line each. Every error of the workspace
/// describes only its own level in its message and leaves its cause to `source()`, so no cause
/// is printed twice.
fn report_error(error: &anyhow::Error) {
    eprintln!("error: {error}");
    for cause in error.chain().skip(1) {
        eprintln!("  caused by: {cause}");
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match dispatch(cli) {
        Ok(code) => code,
        Err(error) => {
            report_error(&error);
            ExitCode::FAILURE
        }
    }
}
