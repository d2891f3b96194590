//! The per-stage timing report shared by `sph run` and `sph bench`.

use crate::format;

/// Wall time of one pipeline stage over a run.
pub struct StageTime {
    /// Stage name.
    pub name: &'static str,
    /// Total wall time in the stage (s).
    pub total: f64,
    /// Longest single step in the stage (s), when tracked.
    pub max: Option<f64>,
}

/// Adds each stage's time of one step to `totals` and raises its maximum.
pub fn accumulate(totals: &mut Vec<StageTime>, step: &[(&'static str, f64)]) {
    for &(name, t) in step {
        match totals.iter_mut().find(|s| s.name == name) {
            Some(s) => {
                s.total += t;
                s.max = Some(s.max.map_or(t, |m| m.max(t)));
            }
            None => totals.push(StageTime {
                name,
                total: t,
                max: Some(t),
            }),
        }
    }
}

/// Prints the timing report, splashsurf style: one line per stage with its share of the time
/// in steps, its mean time per step and its total; `step_seconds` is the wall time of the
/// steps (the stages plus the pipeline's own overhead).
pub fn print_stage_times(stages: &[StageTime], steps: u64, step_seconds: f64, with_max: bool) {
    let steps_f = steps.max(1) as f64;
    let width = stages
        .iter()
        .map(|s| s.name.len())
        .max()
        .unwrap_or(0)
        .max("(between stages)".len());
    println!(
        "Timings per stage ({} steps, {} in steps, {} ms/step):",
        format::count(steps),
        format::seconds(step_seconds),
        format::ms(step_seconds / steps_f)
    );
    if with_max {
        println!(
            "  {:width$}  {:>6}  {:>10}  {:>10}  {:>10}",
            "stage", "share", "ms/step", "max ms", "total"
        );
    }
    let mut staged = 0.0;
    for s in stages {
        staged += s.total;
        line(
            s.name,
            s.total,
            s.max.filter(|_| with_max),
            steps_f,
            step_seconds,
            width,
            with_max,
        );
    }
    let rest = step_seconds - staged;
    if rest > 0.0005 * step_seconds {
        line(
            "(between stages)",
            rest,
            None,
            steps_f,
            step_seconds,
            width,
            with_max,
        );
    }
}

fn line(
    name: &str,
    total: f64,
    max: Option<f64>,
    steps: f64,
    step_seconds: f64,
    width: usize,
    with_max: bool,
) {
    let share = format::share(total, step_seconds);
    let mean = format::ms(total / steps);
    if with_max {
        let max = max.map_or_else(|| "".to_string(), format::ms);
        println!(
            "  {name:width$}  {share:>5.1}%  {mean:>10}  {max:>10}  {:>10}",
            format::seconds(total)
        );
    } else {
        println!(
            "  {name:width$}  {share:>5.1}%  {mean:>8} ms/step  (total {})",
            format::seconds(total)
        );
    }
}
