//! `sph run`: run a scene, write frames, statistics and the resolved scene, report.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use sph_sim::{Recorder, RunSummary, Simulation};

use crate::interrupt::Interrupt;
use crate::limits::{self, MemoryLimit};
use crate::load::{self, Loaded};
use crate::progress::{Display, Progress};
use crate::report::{self, StageTime};
use crate::{Solver, format, output};

/// Options of `sph run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// A JSON scene file, or the name of a built-in scene (see `sph scenes`); without it, the
    /// built-in dam-break runs.
    #[arg(value_name = "SCENE")]
    pub scene: Option<String>,

    /// Output folder; the default is out/NAME, NAME being the scene's name.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,

    /// Simulated time to stop at, in seconds (replaces the scene's end_time).
    #[arg(long, value_name = "SECONDS", value_parser = crate::positive, allow_negative_numbers = true)]
    pub end_time: Option<f64>,

    /// Frames written per simulated second (replaces the scene's fps).
    #[arg(long, value_name = "N", value_parser = crate::positive, allow_negative_numbers = true)]
    pub fps: Option<f64>,

    /// Worker threads; the default is one per CPU core.
    #[arg(long, value_name = "N", value_parser = crate::thread_count)]
    pub threads: Option<usize>,

    /// Pressure solver (replaces the scene's; WCSPH gets the scene's default speed of sound).
    #[arg(long, value_enum, value_name = "SOLVER")]
    pub solver: Option<Solver>,

    /// Write no frames, only stats.csv and scene.json.
    #[arg(long)]
    pub no_frames: bool,

    /// Start from the particle lattice: skip the scene's settling phase (`settle`), which
    /// otherwise runs before t = 0.
    #[arg(long)]
    pub no_settle: bool,

    /// Redraw OUT/preview.png (particles coloured by speed) at every frame.
    #[arg(long)]
    pub preview: bool,

    /// Reconstruct the liquid surface of each frame as it is written, into
    /// OUT/surface/frame_00000.ply and so on (as `sph surface OUT` does; needs PLY frames).
    #[arg(long, conflicts_with = "no_frames")]
    pub surface: bool,

    /// Frame format: ply (frames/frame_00000.ply), vtk (frames/frame_00000.vtu and the
    /// ParaView series frames.pvd) or both.
    #[arg(
        long,
        value_enum,
        value_name = "FORMAT",
        default_value = "ply",
        conflicts_with = "no_frames"
    )]
    pub format: crate::FrameFormatArg,

    /// Write into an output folder that is not empty: the frames of the earlier run there are
    /// removed, stats.csv and scene.json replaced.
    #[arg(long)]
    pub overwrite: bool,

    #[command(flatten)]
    pub memory: MemoryLimit,

    /// Write OUT/checkpoint.bin every N frames and at the end of the run, replacing the one
    /// before; `sph resume OUT` continues from it.
    #[arg(long, value_name = "N", value_parser = crate::step_count)]
    pub checkpoint_every: Option<u64>,

    /// No progress (bar or log lines) and no report: only errors and the final one-line
    /// result.
    #[arg(short, long, conflicts_with = "verbose")]
    pub quiet: bool,

    /// Also print the solver settings before the run and a detailed per-stage timing table.
    #[arg(short, long)]
    pub verbose: bool,
}

/// A file or folder name made of the scene name: characters other than letters, digits, `-`,
/// `_` and `.` become `_`.
fn folder_name(name: &str) -> String {
    let s: String = name
        .trim()
        .chars()
        .map(|c| {
            if c.is_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() || s.chars().all(|c| c == '.') {
        "scene".into()
    } else {
        s
    }
}

/// How a run ended, for the exit status.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunEnd {
    /// It reached its end time.
    Completed,
    /// Ctrl-C stopped it after a whole step.
    Interrupted,
}

/// Runs `sph run`.
pub fn run(args: &RunArgs) -> Result<RunEnd> {
    let wall = Instant::now();
    if args.surface && !sph_sim::FrameFormat::from(args.format).ply() {
        anyhow::bail!("--surface reconstructs the PLY frames: use --format ply or both");
    }
    let Loaded { mut scene, origin } = load::scene(args.scene.as_deref())?;
    if let Some(t) = args.end_time {
        scene.end_time = crate::to_real(t);
    }
    if let Some(fps) = args.fps {
        scene.fps = crate::to_real(fps);
    }
    if let Some(solver) = args.solver {
        scene = scene
            .with_pressure_solver(solver.name())
            .with_context(|| format!("unknown pressure solver `{}`", solver.name()))?;
    }
    limits::check(&scene, &origin, &args.memory, args.fps.is_some())?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(folder_name(&scene.name)));
    output::check(&out, args.overwrite)?;
    if args.no_settle {
        scene.settle = None;
    }
    if let (Some(settle), false) = (&scene.settle, args.quiet) {
        println!(
            "settling for {} s of simulated time before t = 0 (--no-settle skips it)",
            settle.duration
        );
    }
    let mut sim = Simulation::with_origin(&scene, &origin)?;
    let write_frames = !args.no_frames;
    // A folder that passed the check holds an earlier run only with --overwrite.
    let removed = output::remove_old_frames(&out, 0)?;
    sph_surface::remove_surfaces(&out, 0)?;
    let every = args.checkpoint_every.map(|n| n as usize);
    let recorder = Recorder::create(&out, &sim, write_frames)?
        .with_frame_format(args.format.into())?
        .checkpoint_every(every);
    let fluid = sim.fluid().len() as u64;
    let boundary = sim.world().boundary.len() as u64;
    if args.verbose {
        print_settings(&sim, &origin, &out, write_frames);
        if removed > 0 {
            println!("  (removed {removed} frames of an earlier run from the output folder)");
        }
    }
    // Installed before the run is announced, so that a Ctrl-C from then on stops it cleanly.
    let interrupt = Interrupt::install()?;
    if !args.quiet {
        println!(
            "Running {} ({}): {} fluid and {} boundary particles to t = {} s, output in {}",
            scene.name,
            origin,
            format::count(fluid),
            format::count(boundary),
            scene.end_time,
            out.display()
        );
    }
    let shown = Shown {
        out: &out,
        write_frames,
        quiet: args.quiet,
        verbose: args.verbose,
        checkpoints: every.is_some(),
        preview: args.preview,
        surface: args.surface,
        wall,
    };
    execute(&mut sim, recorder, interrupt, &shown)
}

/// How a run is shown and what it writes besides the recorder's files.
pub(crate) struct Shown<'a> {
    pub out: &'a Path,
    pub write_frames: bool,
    pub quiet: bool,
    pub verbose: bool,
    /// Write a checkpoint at the end of the run.
    pub checkpoints: bool,
    /// Redraw `OUT/preview.png` at every frame.
    pub preview: bool,
    /// Reconstruct the surface of every frame into `OUT/surface`.
    pub surface: bool,
    /// When the command started.
    pub wall: Instant,
}

/// Runs `sim` to its scene's end time with `recorder` and the progress display, stopping
/// after the step in which Ctrl-C was pressed, then reports.
pub(crate) fn execute(
    sim: &mut Simulation,
    recorder: Recorder,
    interrupt: Interrupt,
    shown: &Shown,
) -> Result<RunEnd> {
    let Shown {
        out,
        write_frames,
        wall,
        ..
    } = *shown;
    let scene = sim.scene().clone();
    let fluid = sim.fluid().len() as u64;
    let boundary = sim.world().boundary.len() as u64;
    let end_time = scene.end_time;
    let display = Display::choose(shown.quiet);
    let mut progress = Progress::new(recorder, crate::real(end_time), display, interrupt);
    progress.preview = shown.preview.then(|| crate::preview::Preview::new(out));
    if shown.surface {
        progress.surface = Some(crate::surface::LiveSurface::new(out, sim)?);
    }
    let result = sim.run(end_time, &mut progress);
    progress.clear();
    let frames = progress.recorder.frames_written();
    let summary = result.with_context(|| {
        let written = match (write_frames, frames) {
            (false, _) => "no frames were written (--no-frames)".to_string(),
            (true, 1) => format!(
                "the frame written before it is in {}",
                out.join("frames").display()
            ),
            (true, n) => format!(
                "the {n} frames written before it are in {}",
                out.join("frames").display()
            ),
        };
        let steps = match progress.steps {
            1 => "1 completed step".to_string(),
            n => format!("{} completed steps", format::count(n)),
        };
        format!(
            "the run of {} stopped after {steps} (t = {:.6} s); {written}, and stats.csv has \
             a row per completed step",
            scene.name, progress.last_time
        )
    })?;
    let interrupted = progress.interrupted() && sim.time() < end_time;
    // A checkpoint at the end of a run with checkpoints, and always when Ctrl-C stopped it, so
    // that `sph resume OUT` continues it.
    if shown.checkpoints || interrupted {
        progress.recorder.write_checkpoint(sim)?;
    }
    let wall = wall.elapsed();
    let result = RunResult {
        sim: &*sim,
        summary: &summary,
        fluid,
        boundary,
        frames,
        write_frames,
        out,
        wall,
        interrupted,
    };
    if shown.quiet {
        result.print_line();
    } else {
        result.print_report(&progress.stages, shown.verbose);
    }
    if interrupted {
        eprintln!(
            "interrupted by Ctrl-C at t = {:.6} s of {} s, after {} steps; {} and stats.csv \
             in {} are complete up to there, and {} continues the run",
            sim.time(),
            end_time,
            format::count(summary.steps),
            match frames {
                1 => "the frame".to_string(),
                n => format!("the {n} frames"),
            },
            out.display(),
            Recorder::checkpoint_path(out).display()
        );
        return Ok(RunEnd::Interrupted);
    }
    Ok(RunEnd::Completed)
}

/// A settings value as compact JSON, for the verbose report.
macro_rules! json {
    ($value:expr) => {
        serde_json::to_string($value).unwrap_or_else(|e| format!("(cannot show: {e})"))
    };
}

fn print_settings(sim: &Simulation, origin: &str, out: &Path, write_frames: bool) {
    let scene = sim.scene();
    let world = sim.world();
    println!("Settings");
    println!("  scene           {} ({origin})", scene.name);
    if !scene.description.is_empty() {
        println!("  description     {}", scene.description);
    }
    println!(
        "  particles       {} fluid, {} boundary",
        format::count(sim.fluid().len() as u64),
        format::count(world.boundary.len() as u64)
    );
    println!(
        "  resolution      r = {} m, spacing {} m, support radius h = {} m ({})",
        scene.particle_radius,
        scene.spacing(),
        scene.support_radius(),
        scene.kernel.name()
    );
    println!("  pressure        {}", json!(&scene.pressure));
    println!("  time step       {}", json!(&scene.time_step));
    if !world.forces.is_empty() {
        println!("  viscosity       {}", json!(&scene.viscosity));
    } else {
        println!("  viscosity       none (inviscid materials)");
    }
    println!(
        "  gravity         {:?} m/s^2 (ramp {} s)",
        scene.gravity, scene.gravity_ramp
    );
    println!("  speed bound     {:.3} m/s", world.params.max_speed);
    println!(
        "  run             to t = {} s, {} frames/s, frames {}",
        scene.end_time,
        scene.fps,
        if write_frames { "on" } else { "off" }
    );
    println!("  threads         {}", rayon::current_num_threads());
    println!("  pipeline        {}", sim.stage_names().join(" > "));
    println!("  output          {}", out.display());
}

/// What a finished run reports.
struct RunResult<'a> {
    sim: &'a Simulation,
    summary: &'a RunSummary,
    fluid: u64,
    boundary: u64,
    frames: usize,
    write_frames: bool,
    out: &'a Path,
    wall: Duration,
    interrupted: bool,
}

impl RunResult<'_> {
    /// Fluid particles times steps per second of wall time in steps.
    fn throughput(&self) -> f64 {
        let s = self.summary.step_seconds;
        if s > 0.0 {
            self.fluid as f64 * self.summary.steps as f64 / s
        } else {
            f64::NAN
        }
    }

    fn print_line(&self) {
        println!(
            "{}: {} steps to t = {:.4} s in {} ({} fluid particles, {} particle-steps/s), {} \
             frames, output in {}{}",
            self.sim.scene().name,
            format::count(self.summary.steps),
            self.sim.time(),
            format::duration(self.wall),
            format::count(self.fluid),
            format::si(self.throughput()),
            self.frames,
            self.out.display(),
            if self.interrupted {
                " (interrupted)"
            } else {
                ""
            }
        );
    }

    fn print_report(&self, stages: &[StageTime], verbose: bool) {
        let s = self.summary;
        let steps = s.steps.max(1) as f64;
        println!(
            "{}",
            if self.interrupted {
                "Interrupted (Ctrl-C)."
            } else {
                "Done."
            }
        );
        println!(
            "  particles        {} fluid, {} boundary",
            format::count(self.fluid),
            format::count(self.boundary)
        );
        println!(
            "  steps            {} (mean dt {:.3e} s)",
            format::count(s.steps),
            crate::real(self.sim.time()) / steps
        );
        println!("  simulated time   {:.6} s", self.sim.time());
        println!(
            "  wall time        {} ({} in steps, {} ms/step)",
            format::duration(self.wall),
            format::seconds(s.step_seconds),
            format::ms(s.step_seconds / steps)
        );
        println!(
            "  throughput       {} particle-steps/s",
            format::si(self.throughput())
        );
        println!(
            "  solver           {}: {:.2} pressure and {:.2} divergence iterations per step (mean)",
            self.sim.world().pressure.name(),
            s.mean_pressure_iterations(),
            s.mean_divergence_iterations()
        );
        println!(
            "  density error    {:.4}% (mean over steps of the mean compression)",
            100.0 * s.mean_density_error()
        );
        if self.write_frames {
            println!(
                "  frames           {} in {}",
                self.frames,
                self.out.join("frames").display()
            );
        } else {
            println!("  frames           none (--no-frames)");
        }
        println!(
            "  output           {} (stats.csv, scene.json)",
            self.out.display()
        );
        let stages: Vec<StageTime> = if verbose {
            stages
                .iter()
                .map(|t| StageTime {
                    name: t.name,
                    total: t.total,
                    max: t.max,
                })
                .collect()
        } else {
            s.stage_seconds
                .iter()
                .map(|&(name, total)| StageTime {
                    name,
                    total,
                    max: None,
                })
                .collect()
        };
        println!();
        report::print_stage_times(&stages, s.steps, s.step_seconds, verbose);
        let outside = self.wall.as_secs_f64() - s.step_seconds;
        if outside > 0.0 {
            println!(
                "  outside steps: {} (setup, frames and stats.csv output)",
                format::seconds(outside)
            );
        }
    }
}
