//! `sph check`: validate a scene and show what a run of it would simulate, without running it.

use anyhow::{Context, Result};
use sph_sim::scene::{Boundary, SettleConfig, TimeStepConfig};
use sph_sim::{Scene, SceneSize, Simulation};

use crate::format;
use crate::limits::{self, MemoryLimit};
use crate::load::{self, Loaded};

/// Options of `sph check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// A JSON scene file, or the name of a built-in scene (see `sph scenes`).
    #[arg(value_name = "SCENE")]
    pub scene: String,

    #[command(flatten)]
    pub memory: MemoryLimit,
}

/// Runs `sph check`: the scene is sized first and built (which samples its particles) only
/// when it fits the memory limit, and built without its settling phase, which would run it.
pub fn run(args: &CheckArgs) -> Result<()> {
    let Loaded { scene, origin } = load::scene(Some(&args.scene))?;
    let size = limits::check(&scene, &origin, &args.memory, false)?;
    // The settling phase is a run before `t = 0`: the scene is built without it and the
    // settling is only described.
    let unsettled = Scene {
        settle: None,
        ..scene.clone()
    };
    let sim = Simulation::with_origin(&unsettled, &origin)?;
    println!("{} ({origin}): valid", scene.name);
    if !scene.description.is_empty() {
        println!("  description  {}", scene.description);
    }
    print_particles(&scene, &size, &sim);
    println!(
        "  memory       {} estimated (limit {} GiB, --max-memory)",
        limits::bytes(size.memory_bytes),
        args.memory.max_memory
    );
    print_materials(&scene)?;
    println!("  pipeline     {}", sim.stage_names().join(" > "));
    print_access(&sim);
    let steps = match scene.time_step {
        TimeStepConfig::Fixed { dt } => format!("fixed, {dt:.3e} s"),
        TimeStepConfig::Adaptive { cfl, min, max } => format!(
            "adaptive (CFL {cfl}), first step {:.3e} s, within [{min:.1e}, {max:.1e}] s",
            crate::real(sim.world().clock.dt)
        ),
    };
    println!("  time step    {steps}");
    if let Some(settle) = &scene.settle {
        print_settle(settle, crate::real(size.largest_dt));
    }
    let end = crate::real(scene.end_time);
    let frames = (end * crate::real(scene.fps) * (1.0 + 1e-9)).floor() as u64 + 1;
    println!(
        "  run          to t = {end:.3} s: {} frames at {} frames/s, at least {} steps",
        format::count(frames),
        scene.fps,
        fewest_steps(end, crate::real(size.largest_dt))
    );
    Ok(())
}

/// The settling phase before `t = 0`: how long, damped over what time, from how jittered a
/// lattice, at which viscosity, and the fewest steps it can take.
fn print_settle(settle: &SettleConfig, largest_dt: f64) {
    let duration = crate::real(settle.duration);
    let viscosity = match settle.viscosity {
        Some(nu) => format!("Newtonian materials at {nu} m^2/s"),
        None => "the materials' own viscosity".to_string(),
    };
    let damping = if settle.damping_time > 0.0 {
        format!("damped over {} s", settle.damping_time)
    } else {
        "velocities set to zero after every step".to_string()
    };
    println!(
        "  settle       {duration} s before t = 0, at least {} steps: {damping}, \
         lattice jittered by {} spacings, {viscosity} (sph run --no-settle skips it)",
        fewest_steps(duration, largest_dt),
        settle.jitter,
    );
}

/// The fewest steps that cover `duration` at the longest step the scene allows, for print.
fn fewest_steps(duration: f64, largest_dt: f64) -> String {
    format::count((duration / largest_dt).ceil() as u64)
}

/// Particle counts, estimated and sampled, per block and per obstacle.
fn print_particles(scene: &Scene, size: &SceneSize, sim: &Simulation) {
    let blocks: Vec<String> = size
        .fluid_blocks
        .iter()
        .zip(&scene.fluids)
        .map(|(n, f)| format!("{} {}", format::count(*n), f.material))
        .collect();
    println!(
        "  fluid        {} particles ({})",
        format::count(sim.fluid().len() as u64),
        blocks.join(", ")
    );
    let containers = scene
        .boundaries
        .iter()
        .filter(|b| matches!(b, Boundary::Container { .. }))
        .count();
    println!(
        "  boundary     {} particles ({}; {})",
        format::count(sim.world().boundary.len() as u64),
        counted(scene.boundaries.len() - containers, "obstacle"),
        counted(containers, "container with mirror walls")
    );
}

/// `n thing` or `n things` (the plural goes on the first word).
fn counted(n: usize, thing: &str) -> String {
    let (first, rest) = thing.split_once(' ').unwrap_or((thing, ""));
    let plural = if n == 1 { "" } else { "s" };
    format!("{n} {first}{plural} {rest}").trim_end().to_string()
}

/// One line per material: density and its viscosity, or its rheology model and range.
fn print_materials(scene: &Scene) -> Result<()> {
    for (i, m) in scene.materials.iter().enumerate() {
        let label = if i == 0 { "materials" } else { "" };
        let viscosity = match &m.rheology {
            None if m.viscosity == 0.0 => "inviscid".to_string(),
            None => format!("Newtonian, {:.3e} m^2/s", m.viscosity),
            Some(config) => {
                let bounds = config
                    .build(m.density)
                    .with_context(|| format!("materials[{i}].rheology"))?
                    .bounds();
                format!(
                    "rheology {}, {:.3e} to {:.3e} m^2/s",
                    config.model(),
                    bounds.min,
                    bounds.max
                )
            }
        };
        println!(
            "  {label:<12} {}: {} kg/m^3, {viscosity}",
            m.name, m.density
        );
    }
    Ok(())
}

/// One line per stage: what it reads and writes (`sph_sim::Stage::access`).
fn print_access(sim: &Simulation) {
    let access = sim.pipeline().access();
    let width = access.iter().map(|(name, _)| name.len()).max().unwrap_or(0);
    for (i, (name, access)) in access.iter().enumerate() {
        let label = if i == 0 { "stages" } else { "" };
        let what = match access {
            Some(access) => access.to_string(),
            None => "(undeclared)".to_string(),
        };
        println!("  {label:<12} {name:<width$}  {what}");
    }
}
