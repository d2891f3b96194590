//! `sph resume`: continue a run from the checkpoint in its output folder, writing frames and
//! `stats.csv` on from where the checkpoint was taken.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Result, bail};
use sph_sim::{Checkpoint, Recorder, Simulation};

use crate::interrupt::Interrupt;
use crate::load;
use crate::output::remove_old_frames;
use crate::run::{RunEnd, Shown, execute};

/// Options of `sph resume`.
#[derive(Debug, clap::Args)]
pub struct ResumeArgs {
    /// Output folder of a run with `--checkpoint-every` (holds scene.json and checkpoint.bin).
    #[arg(value_name = "OUT")]
    pub out: PathBuf,

    /// Simulated time to stop at, in seconds (replaces the end_time of OUT/scene.json).
    #[arg(long, value_name = "SECONDS", value_parser = crate::positive, allow_negative_numbers = true)]
    pub end_time: Option<f64>,

    /// Go on writing OUT/checkpoint.bin every N frames and at the end.
    #[arg(long, value_name = "N", value_parser = crate::step_count)]
    pub checkpoint_every: Option<u64>,

    /// Worker threads; the default is one per CPU core (the results do not depend on it).
    #[arg(long, value_name = "N", value_parser = crate::thread_count)]
    pub threads: Option<usize>,

    /// Write no frames, only stats.csv and scene.json (a resumed run writes PLY frames).
    #[arg(long)]
    pub no_frames: bool,

    /// No progress bar and no report: only errors and the final one-line result.
    #[arg(short, long, conflicts_with = "verbose")]
    pub quiet: bool,

    /// Also print a detailed per-stage timing table.
    #[arg(short, long)]
    pub verbose: bool,
}

/// Runs `sph resume`.
pub fn resume(args: &ResumeArgs) -> Result<RunEnd> {
    let wall = Instant::now();
    let out = &args.out;
    if !out.is_dir() {
        bail!("{}: no such output folder", out.display());
    }
    let scene_file = out.join("scene.json");
    if !scene_file.is_file() {
        bail!(
            "{}: not found; `sph resume` continues a run in the output folder of `sph run`",
            scene_file.display()
        );
    }
    let load::Loaded { mut scene, origin } = load::scene(scene_file.to_str())?;
    if let Some(t) = args.end_time {
        scene.end_time = crate::to_real(t);
    }
    let path = Recorder::checkpoint_path(out);
    if !path.is_file() {
        bail!(
            "{}: not found; run the scene with `sph run ... --checkpoint-every N` to write \
             checkpoints",
            path.display()
        );
    }
    let checkpoint = Checkpoint::read(&path)?;
    if checkpoint.time() >= scene.end_time {
        bail!(
            "{}: the checkpoint is at t = {} s, which is not before the end time {} s; give a \
             later --end-time",
            path.display(),
            checkpoint.time(),
            scene.end_time
        );
    }
    let mut sim = Simulation::with_origin(&scene, &origin)?;
    sim.restore(checkpoint)?;
    let write_frames = !args.no_frames;
    if write_frames {
        remove_old_frames(out, sim.next_frame())?;
        sph_surface::remove_surfaces(out, sim.next_frame())?;
    }
    let every = args.checkpoint_every.map(|n| n as usize);
    let recorder = Recorder::resume(out, &sim, write_frames)?.checkpoint_every(every);
    let interrupt = Interrupt::install()?;
    if !args.quiet {
        println!(
            "Resuming {} from step {} (t = {:.6} s, next frame {}) to t = {} s, output in {}",
            scene.name,
            sim.steps(),
            sim.time(),
            sim.next_frame(),
            scene.end_time,
            out.display()
        );
    }
    let shown = Shown {
        out,
        write_frames,
        quiet: args.quiet,
        verbose: args.verbose,
        checkpoints: every.is_some(),
        preview: false,
        surface: false,
        wall,
    };
    execute(&mut sim, recorder, interrupt, &shown)
}
