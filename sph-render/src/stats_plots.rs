//! Plots of a run's `stats.csv`: mean viscosity and shear rate per material, density error,
//! solver iterations, kinetic energy, largest speed and time step, over simulated time.

use std::path::{Path, PathBuf};

use sph_io::Table;

use crate::RenderError;
use crate::picture::check_size;
use crate::plot::{LinePlot, MIN_PLOT_SIZE, Series, render_plot};

/// One plot file: its name, title and the series it draws.
struct PlotSpec {
    file: &'static str,
    title: &'static str,
    series: Vec<Series>,
}

fn fixed(table: &Table, columns: &[(&str, &str, f64)]) -> Vec<Series> {
    columns
        .iter()
        .filter_map(|&(column, name, factor)| {
            table.column(column).map(|values| Series {
                name: name.to_string(),
                y: values.iter().map(|v| v * factor).collect(),
            })
        })
        .collect()
}

/// The columns `<prefix><material>`, one series per material, named after it.
fn per_material(table: &Table, prefix: &str) -> Vec<Series> {
    table
        .names
        .iter()
        .zip(&table.columns)
        .filter_map(|(name, values)| {
            let material = name.strip_prefix(prefix)?;
            Some(Series {
                name: material.to_string(),
                y: values.clone(),
            })
        })
        .collect()
}

/// Plots of fixed columns: file, title, and per series its column, legend name and the
/// factor its values are multiplied by.
type FixedPlot = (
    &'static str,
    &'static str,
    &'static [(&'static str, &'static str, f64)],
);

const FIXED_PLOTS: [FixedPlot; 5] = [
    (
        "density_error.png",
        "density error (%)",
        &[
            ("mean_density_error", "mean", 100.0),
            ("max_density_error", "max", 100.0),
        ],
    ),
    (
        "iterations.png",
        "solver iterations per step",
        &[
            ("pressure_iterations", "pressure", 1.0),
            ("divergence_iterations", "divergence", 1.0),
        ],
    ),
    (
        "kinetic_energy.png",
        "kinetic energy (J)",
        &[("kinetic_energy", "kinetic energy", 1.0)],
    ),
    (
        "max_speed.png",
        "largest particle speed (m/s)",
        &[("max_speed", "max speed", 1.0)],
    ),
    ("dt.png", "time step (s)", &[("dt", "dt", 1.0)]),
];

fn specs(table: &Table) -> Vec<PlotSpec> {
    let mut specs = vec![
        PlotSpec {
            file: "viscosity.png",
            title: "mean viscosity per material (m^2/s)",
            series: per_material(table, "mean_viscosity_"),
        },
        PlotSpec {
            file: "shear_rate.png",
            title: "mean shear rate per material (1/s)",
            series: per_material(table, "mean_shear_rate_"),
        },
    ];
    specs.extend(FIXED_PLOTS.iter().map(|&(file, title, columns)| PlotSpec {
        file,
        title,
        series: fixed(table, columns),
    }));
    specs
}

/// Draws the plots of `run_dir/stats.csv` into `dir` (created if needed), one PNG per
/// quantity the file has (`viscosity.png` and `shear_rate.png` only for runs with
/// per-material columns), each `width` x `height` pixels. Returns the files written.
///
/// # Errors
///
/// [`RenderError::Stats`] naming `stats.csv` when it is missing, has no rows, no `time`
/// column or nothing to plot; [`RenderError::Io`] when it cannot be read (with line and
/// column) or a picture cannot be written; [`RenderError::InvalidOption`] for a bad size.
pub fn plot_stats(
    run_dir: &Path,
    dir: &Path,
    width: u32,
    height: u32,
) -> Result<Vec<PathBuf>, RenderError> {
    check_size(width, height, MIN_PLOT_SIZE)?;
    let path = run_dir.join("stats.csv");
    let stats_error = |reason: &str| RenderError::Stats {
        path: path.clone(),
        reason: reason.to_string(),
    };
    if !path.is_file() {
        return Err(stats_error(
            "the file does not exist (give the output folder of `sph run`)",
        ));
    }
    let table = sph_io::read_csv(&path)?;
    if table.is_empty() {
        return Err(stats_error(
            "the file has a header but no rows (no step was recorded)",
        ));
    }
    let Some(time) = table.column("time") else {
        return Err(stats_error("the file has no `time` column"));
    };
    let plots: Vec<PlotSpec> = specs(&table)
        .into_iter()
        .filter(|s| !s.series.is_empty())
        .collect();
    if plots.is_empty() {
        return Err(stats_error(&format!(
            "none of its columns is one that is plotted (it has: {})",
            table.names.join(", ")
        )));
    }
    sph_io::ensure_dir(dir)?;
    let mut written = Vec::with_capacity(plots.len());
    for spec in plots {
        let plot = LinePlot {
            title: spec.title.to_string(),
            x_label: "time (s)".into(),
            x: time.to_vec(),
            series: spec.series,
        };
        let out = dir.join(spec.file);
        render_plot(&plot, width, height).save_png(&out)?;
        written.push(out);
    }
    Ok(written)
}
