//! `sph run --preview`, `sph render` and `sph plot` on a short run of the small dam break.

mod common;

use std::path::Path;

use common::{arg, assert_failure, assert_success, scratch, sph, stdout};

/// Width and height from the IHDR chunk of a PNG file.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} is a PNG",
        path.display()
    );
    assert_eq!(&bytes[12..16], b"IHDR");
    let word = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
    (word(16), word(20))
}

#[test]
fn preview_render_and_plot_of_a_run() {
    let dir = scratch("render_cli");
    let (_, out) = common::run_small_dam_break(&dir, 0.03, &["--preview"]);
    assert_eq!(png_size(&out.join("preview.png")), (800, 600));
    let frames = common::frame_files(&out).len();
    assert!(frames >= 3, "{frames} frames");

    let render = sph(
        &dir,
        &["render", arg(&out), "--width", "400", "--height", "300"],
    );
    assert_success(&render);
    assert!(
        stdout(&render).contains(&format!("Wrote {frames} pictures")),
        "{}",
        stdout(&render)
    );
    for k in 0..frames {
        let png = out.join("render").join(format!("frame_{k:05}.png"));
        assert_eq!(png_size(&png), (400, 300));
    }

    let one = sph(
        &dir,
        &[
            "render",
            arg(&out),
            "--frame",
            "1",
            "--color",
            "pressure",
            "--perspective",
            "--view",
            "x",
            "--range",
            "-10",
            "500",
            "--output",
            arg(&dir.join("one")),
        ],
    );
    assert_success(&one);
    assert_eq!(png_size(&dir.join("one/frame_00001.png")), (960, 720));

    let sheet = sph(
        &dir,
        &["render", arg(&out), "--sheet", "--sheet-frames", "3"],
    );
    assert_success(&sheet);
    assert_eq!(png_size(&out.join("render/sheet.png")), (1440, 900));

    let plot = sph(&dir, &["plot", arg(&out)]);
    assert_success(&plot);
    for name in ["density_error", "iterations", "kinetic_energy", "dt"] {
        assert_eq!(
            png_size(&out.join("plots").join(format!("{name}.png"))),
            (900, 500)
        );
    }
    assert!(
        !out.join("plots/viscosity.png").exists(),
        "water has no viscosity column"
    );

    // Errors: a field the frames lack, a frame that is not there, a folder without a run.
    let err = assert_failure(&sph(&dir, &["render", arg(&out), "--color", "temperature"]));
    assert!(
        err.contains("frame_00000.ply") && err.contains("`temperature`"),
        "{err}"
    );
    let err = assert_failure(&sph(&dir, &["render", arg(&out), "--frame", "999"]));
    assert!(err.contains("no frame 999"), "{err}");
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let err = assert_failure(&sph(&dir, &["render", arg(&empty)]));
    assert!(err.contains("frames") && err.contains("no frames"), "{err}");
    let err = assert_failure(&sph(&dir, &["plot", arg(&empty)]));
    assert!(
        err.contains("stats.csv") && err.contains("does not exist"),
        "{err}"
    );
    let err = assert_failure(&sph(&dir, &["render", arg(&out), "--range", "3", "1"]));
    assert!(err.contains("--range"), "{err}");
    let clash = sph(&dir, &["render", arg(&out), "--frame", "1", "--sheet"]);
    assert!(!clash.status.success());
}
