//! `sph run --surface` and `sph surface` on a short run of the small dam break.

mod common;

use std::path::Path;

use common::{arg, assert_failure, assert_success, scratch, sph, stdout};

/// The header of a binary PLY file, up to `end_header`.
fn ply_header(path: &Path) -> String {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    ply_header_of(&bytes)
}

/// The header of binary PLY bytes, up to `end_header`.
fn ply_header_of(bytes: &[u8]) -> String {
    let end = bytes
        .windows(11)
        .position(|w| w == b"end_header\n")
        .expect("no end_header");
    String::from_utf8(bytes[..end].to_vec()).unwrap()
}

/// The count of `element NAME <count>` in a PLY header.
fn element_count(header: &str, name: &str) -> usize {
    header
        .lines()
        .find_map(|l| l.strip_prefix(&format!("element {name} ")))
        .unwrap_or_else(|| panic!("no element {name} in\n{header}"))
        .parse()
        .unwrap()
}

#[test]
fn run_with_surface_and_sph_surface_write_the_same_meshes() {
    let dir = scratch("surface_cli");
    let (path, out) = common::run_small_dam_break(&dir, 0.02, &["--surface"]);
    let frames = common::frame_files(&out).len();
    assert!(frames >= 3, "{frames} frames");
    let live: Vec<Vec<u8>> = (0..frames)
        .map(|k| std::fs::read(out.join(format!("surface/frame_{k:05}.ply"))).unwrap())
        .collect();

    // The initial block: a closed box with the frame's fields at its vertices.
    let header = ply_header(&out.join("surface/frame_00000.ply"));
    assert!(
        header.starts_with("ply\nformat binary_little_endian 1.0\n"),
        "{header}"
    );
    for property in ["x", "nx", "speed", "vx", "density", "pressure"] {
        assert!(
            header.contains(&format!("property float {property}\n")),
            "{header}"
        );
    }
    assert!(!header.contains("property float id"), "{header}");
    assert!(header.contains("comment time 0e0"), "{header}");
    assert!(element_count(&header, "face") > 1000, "{header}");

    // `sph surface` writes the same files from the frames.
    std::fs::remove_dir_all(out.join("surface")).unwrap();
    let all = sph(&dir, &["surface", arg(&out)]);
    assert_success(&all);
    let said = stdout(&all);
    assert!(
        said.starts_with(&format!("Wrote {frames} surfaces to "))
            && said.contains("fields speed, vx"),
        "{said}"
    );
    for (k, bytes) in live.iter().enumerate() {
        let again = std::fs::read(out.join(format!("surface/frame_{k:05}.ply"))).unwrap();
        assert!(
            &again == bytes,
            "frame {k}: sph surface differs from sph run --surface"
        );
    }

    // One frame, chosen fields, a finer grid: more triangles, only those fields.
    let one = sph(
        &dir,
        &[
            "surface",
            arg(&out),
            "--frame",
            "1",
            "--fields",
            "pressure,speed",
            "--cube-size",
            "0.35",
            "--smoothing",
            "2",
        ],
    );
    assert_success(&one);
    assert!(
        stdout(&one).contains("Wrote the surface of frame 1 to "),
        "{}",
        stdout(&one)
    );
    let header = ply_header(&out.join("surface/frame_00001.ply"));
    let fields: Vec<&str> = header
        .lines()
        .filter_map(|l| l.strip_prefix("property float "))
        .collect();
    assert_eq!(
        fields,
        ["x", "y", "z", "nx", "ny", "nz", "pressure", "speed"]
    );
    let coarse = element_count(&ply_header_of(&live[1]), "face");
    assert!(
        element_count(&header, "face") > coarse,
        "a finer grid has more triangles"
    );

    // OBJ: geometry only, said so.
    let obj = sph(
        &dir,
        &["surface", arg(&out), "--frame", "2", "--format", "obj"],
    );
    assert_success(&obj);
    assert!(
        stdout(&obj).contains("no fields (OBJ has no per-vertex values)"),
        "{}",
        stdout(&obj)
    );
    let text = std::fs::read_to_string(out.join("surface/frame_00002.obj")).unwrap();
    assert!(text.lines().filter(|l| l.starts_with("f ")).count() > 1000);

    // `sph render --surface` draws the surface of a frame; the picture is not that of the
    // particles.
    let drawn = sph(
        &dir,
        &[
            "render",
            arg(&out),
            "--surface",
            "--frame",
            "1",
            "--color",
            "pressure",
        ],
    );
    assert_success(&drawn);
    let surface_png = out.join("render/surface/frame_00001.png");
    assert!(
        stdout(&drawn).contains(&format!("Wrote {}", surface_png.display())),
        "{}",
        stdout(&drawn)
    );
    let surface_png = std::fs::read(&surface_png).unwrap();
    assert_eq!(&surface_png[..8], b"\x89PNG\r\n\x1a\n");
    assert_success(&sph(
        &dir,
        &["render", arg(&out), "--frame", "1", "--color", "pressure"],
    ));
    let particles_png = std::fs::read(out.join("render/frame_00001.png")).unwrap();
    assert!(surface_png != particles_png);

    // A new run into the folder removes the surfaces of the earlier one.
    let rerun = sph(
        &dir,
        &[
            "run",
            arg(&path),
            "--out",
            arg(&out),
            "--overwrite",
            "--quiet",
        ],
    );
    assert_success(&rerun);
    let left = std::fs::read_dir(out.join("surface")).unwrap().count();
    assert_eq!(left, 0, "surfaces of the earlier run are left");

    // Errors: a missing frame, a missing field, fields in OBJ, an option out of range, no
    // scene.json, no frames.
    let err = assert_failure(&sph(&dir, &["surface", arg(&out), "--frame", "99"]));
    assert!(
        err.contains("there is no frame 99 (the run has frames 0 to"),
        "{err}"
    );
    let err = assert_failure(&sph(
        &dir,
        &[
            "surface",
            arg(&out),
            "--frame",
            "0",
            "--fields",
            "temperature",
        ],
    ));
    assert!(
        err.contains("frame_00000.ply: the frame has no field `temperature` (it has: speed, x"),
        "{err}"
    );
    let err = assert_failure(&sph(
        &dir,
        &["surface", arg(&out), "--format", "obj", "--fields", "speed"],
    ));
    assert!(err.contains("OBJ files have no per-vertex values"), "{err}");
    let err = assert_failure(&sph(
        &dir,
        &["surface", arg(&out), "--iso-threshold", "1.5"],
    ));
    assert!(err.contains("`iso-threshold` must lie in (0, 1)"), "{err}");
    std::fs::remove_file(out.join("scene.json")).unwrap();
    let err = assert_failure(&sph(&dir, &["surface", arg(&out)]));
    assert!(
        err.contains("scene.json: cannot read the scene: the file does not exist"),
        "{err}"
    );
    let err = assert_failure(&sph(&dir, &["surface", arg(&dir)]));
    assert!(
        err.contains("frames: no frames: the folder does not exist"),
        "{err}"
    );
    let err = assert_failure(&sph(
        &dir,
        &[
            "run",
            arg(&path),
            "--out",
            arg(&dir.join("v")),
            "--surface",
            "--format",
            "vtk",
        ],
    ));
    assert!(
        err.contains("--surface reconstructs the PLY frames"),
        "{err}"
    );
}
