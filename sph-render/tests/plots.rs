//! Plots of stats.csv: which files, their size, content, and the errors.

mod common;

use common::{distinct_colors, read_png, scratch};
use sph_render::{PLOT_BACKGROUND, RenderError, plot_stats};

/// A stats.csv of 50 steps with the columns `sph run` writes, and per-material columns for
/// `materials`.
fn write_stats(dir: &std::path::Path, materials: &[&str]) {
    // The fixed columns of `sph run`'s stats.csv, in its order.
    let fixed = "step,time,dt,pressure_iterations,divergence_iterations,mean_density_error,\
                 max_density_error,max_speed,kinetic_energy,position_corrections,wall_seconds,\
                 boundary_force_x,boundary_force_y,boundary_force_z";
    let mut header: Vec<String> = fixed.split(',').map(str::to_string).collect();
    for m in materials {
        header.push(format!("mean_viscosity_{m}"));
        header.push(format!("mean_shear_rate_{m}"));
    }
    let mut text = header.join(",") + "\n";
    for step in 1..=50 {
        let t = 0.002 * step as f64;
        let mut row = vec![
            step as f64,
            t,
            0.002,
            (step % 7) as f64,
            1.0,
            1e-4 * t,
            3e-4 * t,
            t,
            0.5 * t * t,
            0.0,
            0.01,
            0.0,
            9.81,
            0.0,
        ];
        for (k, _) in materials.iter().enumerate() {
            row.push(10.0 + k as f64 + t);
            row.push(if step == 20 { f64::NAN } else { 5.0 * t });
        }
        let cells: Vec<String> = row.iter().map(|v| v.to_string()).collect();
        text += &(cells.join(",") + "\n");
    }
    std::fs::write(dir.join("stats.csv"), text).unwrap();
}

fn names(paths: &[std::path::PathBuf]) -> Vec<String> {
    paths
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect()
}

#[test]
fn every_quantity_gets_a_plot_of_the_asked_size() {
    let dir = scratch("plots");
    write_stats(&dir, &["thinning", "thickening"]);
    let written = plot_stats(&dir, &dir.join("plots"), 640, 360).unwrap();
    assert_eq!(
        names(&written),
        [
            "viscosity.png",
            "shear_rate.png",
            "density_error.png",
            "iterations.png",
            "kinetic_energy.png",
            "max_speed.png",
            "dt.png"
        ]
    );
    for path in &written {
        let (w, h, data) = read_png(path);
        assert_eq!((w, h), (640, 360), "{}", path.display());
        let background = data
            .chunks_exact(3)
            .filter(|c| *c == PLOT_BACKGROUND)
            .count();
        assert!(
            background < 640 * 360 && background > 640 * 360 / 2,
            "{}",
            path.display()
        );
        assert!(
            distinct_colors(&data) >= 4,
            "{}: axes, text and lines",
            path.display()
        );
    }
    // The viscosity plot has a line per material in the palette's first two colours.
    let (_, _, data) = read_png(&written[0]);
    for k in 0..2 {
        let c = sph_render::category(k);
        let n = data.chunks_exact(3).filter(|p| *p == c).count();
        assert!(n > 200, "material {k}: {n} pixels of its colour");
    }
}

#[test]
fn newtonian_runs_have_no_viscosity_plot() {
    let dir = scratch("plots-newtonian");
    write_stats(&dir, &[]);
    let written = plot_stats(&dir, &dir.join("plots"), 400, 300).unwrap();
    let names = names(&written);
    assert!(
        !names
            .iter()
            .any(|n| n == "viscosity.png" || n == "shear_rate.png"),
        "{names:?}"
    );
    assert!(names.iter().any(|n| n == "dt.png"));
    // Drawn again: byte-identical.
    let again = plot_stats(&dir, &dir.join("again"), 400, 300).unwrap();
    for (a, b) in written.iter().zip(&again) {
        assert_eq!(std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
    }
}

#[test]
fn missing_or_empty_statistics_are_reported() {
    let dir = scratch("plots-errors");
    let err = plot_stats(&dir, &dir.join("plots"), 400, 300).unwrap_err();
    assert!(matches!(err, RenderError::Stats { .. }));
    let text = err.to_string();
    assert!(
        text.contains("stats.csv") && text.contains("does not exist"),
        "{text}"
    );

    std::fs::write(dir.join("stats.csv"), "step,time,dt\n").unwrap();
    let err = plot_stats(&dir, &dir.join("plots"), 400, 300)
        .unwrap_err()
        .to_string();
    assert!(err.contains("no rows"), "{err}");

    std::fs::write(dir.join("stats.csv"), "step,time,foo\n1,0.1,2\n").unwrap();
    let err = plot_stats(&dir, &dir.join("plots"), 400, 300)
        .unwrap_err()
        .to_string();
    assert!(err.contains("foo") && err.contains("plotted"), "{err}");

    std::fs::write(dir.join("stats.csv"), "step,time,dt\n1,x,2\n").unwrap();
    let err = plot_stats(&dir, &dir.join("plots"), 400, 300)
        .unwrap_err()
        .to_string();
    assert!(err.contains("stats.csv:2"), "{err}");

    let err = plot_stats(&dir, &dir.join("plots"), 400, 20)
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("--height"), "{err}");
    assert!(!dir.join("plots").exists());
}
