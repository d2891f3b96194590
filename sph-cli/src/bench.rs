//! `sph bench`: time DFSPH steps of the built-in `bench-dam-break` scene.

use std::time::Instant;

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use sph_sim::{RunSummary, Simulation};

use crate::report::{self, StageTime};
use crate::{format, load};

/// The scene `sph bench` runs.
pub const SCENE: &str = "bench-dam-break";

/// Options of `sph bench`.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Timed steps.
    #[arg(long, value_name = "N", default_value_t = 200, value_parser = crate::step_count)]
    pub steps: u64,

    /// Untimed warm-up steps before the timed ones.
    #[arg(long, value_name = "N", default_value_t = 5)]
    pub warmup: u64,

    /// Worker threads; the default is one per CPU core.
    #[arg(long, value_name = "N", value_parser = crate::thread_count)]
    pub threads: Option<usize>,

    /// Print the results as one JSON object on stdout instead of the report.
    #[arg(long)]
    pub json: bool,

    /// The fluid of the scene: inviscid (the reference configuration), a Newtonian one of
    /// 0.01 m^2/s, or a shear-thinning Cross fluid between 0.001 and 0.01 m^2/s (the cost of
    /// the strain-rate and rheology stages is the difference between the last two).
    #[arg(long, value_enum, default_value_t = BenchFluid::Inviscid)]
    pub fluid: BenchFluid,
}

/// Fluids `sph bench` can run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum BenchFluid {
    /// No viscosity (the reference configuration of the SPlisHSPlasH comparison).
    Inviscid,
    /// Constant viscosity 0.01 m^2/s.
    Newtonian,
    /// Cross fluid: 0.01 m^2/s at rest, 0.001 under shear, K = 1 s, n = 1.
    Cross,
}

impl BenchFluid {
    fn name(self) -> &'static str {
        match self {
            BenchFluid::Inviscid => "inviscid",
            BenchFluid::Newtonian => "newtonian",
            BenchFluid::Cross => "cross",
        }
    }
}

/// Peak resident memory of this process (`VmHWM` of `/proc/self/status`) in MiB, where the
/// system reports it.
pub fn peak_memory_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let mut words = line["VmHWM:".len()..].split_whitespace();
    let value: f64 = words.next()?.parse().ok()?;
    let factor = match words.next()? {
        "kB" => 1.0 / 1024.0,
        "mB" | "MB" => 1.0,
        "gB" | "GB" => 1024.0,
        _ => return None,
    };
    Some(value * factor)
}

/// Median of the values (sorted in place); NaN for none.
fn median(values: &mut [f64]) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// Runs `sph bench`.
pub fn run(args: &BenchArgs) -> Result<()> {
    let mut scene = load::builtin(SCENE)?;
    let water = &mut scene.materials[0];
    match args.fluid {
        BenchFluid::Inviscid => {}
        BenchFluid::Newtonian => water.viscosity = 0.01,
        BenchFluid::Cross => {
            water.viscosity = 0.0;
            water.rheology = Some(sph_sim::sph_rheology::RheologyConfig::Cross(
                sph_sim::sph_rheology::CrossConfig {
                    units: sph_sim::sph_rheology::Units::Kinematic,
                    viscosity_zero: 0.01,
                    viscosity_infinity: 0.001,
                    k: 1.0,
                    n: 1.0,
                },
            ));
        }
    }
    let setup = Instant::now();
    let mut sim = Simulation::with_origin(&scene, &format!("built-in scene {SCENE}"))?;
    let setup_seconds = setup.elapsed().as_secs_f64();
    let fluid = sim.fluid().len() as u64;
    let boundary = sim.world().boundary.len() as u64;
    let threads = rayon::current_num_threads();
    if !args.json {
        println!(
            "Benchmark {SCENE} ({} fluid): {} fluid and {} boundary particles, {} threads, {} \
             warm-up and {} timed steps",
            args.fluid.name(),
            format::count(fluid),
            format::count(boundary),
            threads,
            args.warmup,
            args.steps
        );
    }

    let bar = ProgressBar::with_draw_target(
        Some(args.warmup + args.steps),
        ProgressDrawTarget::stderr_with_hz(10),
    );
    bar.set_style(
        ProgressStyle::with_template("[{elapsed_precise}] {bar:30.cyan/blue} {pos}/{len} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.set_message("warm-up");
    for k in 1..=args.warmup {
        sim.step()
            .with_context(|| format!("warm-up step {k} of {SCENE} failed"))?;
        bar.inc(1);
    }
    bar.set_message("timed steps");
    let mut summary = RunSummary::default();
    let mut stages: Vec<StageTime> = Vec::new();
    let mut step_ms: Vec<f64> = Vec::with_capacity(args.steps as usize);
    let timed = Instant::now();
    for k in 1..=args.steps {
        let start = Instant::now();
        let stats = sim
            .step()
            .with_context(|| format!("timed step {k} of {SCENE} failed"))?;
        step_ms.push(start.elapsed().as_secs_f64() * 1e3);
        summary.add(stats);
        report::accumulate(&mut stages, &stats.stage_seconds);
        bar.inc(1);
    }
    let timed_seconds = timed.elapsed().as_secs_f64();
    bar.finish_and_clear();

    let steps = args.steps as f64;
    let mean_ms = step_ms.iter().sum::<f64>() / steps;
    let min_ms = step_ms.iter().copied().fold(f64::INFINITY, f64::min);
    let max_ms = step_ms.iter().copied().fold(0.0, f64::max);
    let median_ms = median(&mut step_ms);
    let throughput = fluid as f64 / (mean_ms * 1e-3);
    let memory = peak_memory_mib();

    if args.json {
        let stage_json: Vec<serde_json::Value> = stages
            .iter()
            .map(|s| {
                serde_json::json!({
                    "name": s.name,
                    "ms_per_step": s.total * 1e3 / steps,
                    "max_ms": s.max.map(|m| m * 1e3),
                    "share": format::share(s.total, summary.step_seconds) / 100.0,
                })
            })
            .collect();
        let value = serde_json::json!({
            "scene": SCENE,
            "fluid": args.fluid.name(),
            "fluid_particles": fluid,
            "boundary_particles": boundary,
            "threads": threads,
            "warmup_steps": args.warmup,
            "steps": args.steps,
            "setup_seconds": setup_seconds,
            "timed_seconds": timed_seconds,
            "ms_per_step_mean": mean_ms,
            "ms_per_step_median": median_ms,
            "ms_per_step_min": min_ms,
            "ms_per_step_max": max_ms,
            "particle_steps_per_second": throughput,
            "mean_pressure_iterations": summary.mean_pressure_iterations(),
            "mean_divergence_iterations": summary.mean_divergence_iterations(),
            "mean_density_error": summary.mean_density_error(),
            "stages": stage_json,
            "peak_memory_mib": memory,
        });
        println!("{value}");
        return Ok(());
    }

    println!(
        "  ms/step            {} mean, {} median (min {}, max {})",
        format::ms(mean_ms * 1e-3),
        format::ms(median_ms * 1e-3),
        format::ms(min_ms * 1e-3),
        format::ms(max_ms * 1e-3)
    );
    println!(
        "  throughput         {} particle-steps/s",
        format::si(throughput)
    );
    println!(
        "  iterations/step    {:.2} pressure, {:.2} divergence (mean)",
        summary.mean_pressure_iterations(),
        summary.mean_divergence_iterations()
    );
    println!(
        "  density error      {:.4}% (mean)",
        100.0 * summary.mean_density_error()
    );
    println!("  setup              {}", format::seconds(setup_seconds));
    println!(
        "  peak memory        {}",
        memory.map_or_else(|| "n/a".to_string(), |m| format!("{m:.1} MiB"))
    );
    println!();
    report::print_stage_times(&stages, summary.steps, summary.step_seconds, true);
    Ok(())
}
