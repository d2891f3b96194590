//! Surfaces of a run's frames: defaults from `scene.json`, fields of the frame, the files
//! written, and clear errors for what is missing.

use std::path::{Path, PathBuf};

use sph_io::Frame;
use sph_kernels::KernelChoice;
use sph_kernels::math::{Real, Vector};
use sph_surface::{
    FieldSelection, MeshFormat, SurfaceError, SurfaceSettings, list_frames, reconstruct_frame,
    surface_path, write_mesh,
};

const R: f64 = 0.01;

fn temp_run(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sph_surface_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("frames")).unwrap();
    dir
}

fn write_scene(dir: &Path, json: &str) {
    std::fs::write(dir.join("scene.json"), json).unwrap();
}

/// A block of 8 x 8 x 8 particles whose temperature rises along x, written as frame `k`.
fn write_block_frame(dir: &Path, k: usize) {
    let mut position = Vec::new();
    for i in 0..8 {
        for j in 0..8 {
            for l in 0..8 {
                position.push(Vector::new(i as Real, j as Real, l as Real) * (2.0 * R) as Real);
            }
        }
    }
    let n = position.len();
    let velocity: Vec<Vector> = position
        .iter()
        .map(|p| Vector::new(0.0, -p.y, 0.0))
        .collect();
    let density = vec![1000.0 as Real; n];
    let pressure = vec![0.0 as Real; n];
    let id: Vec<u32> = (0..n as u32).collect();
    let temperature: Vec<Real> = position.iter().map(|p| 300.0 + 1000.0 * p.x).collect();
    let material = vec![0u16; n];
    let scalars = [("temperature", temperature.as_slice())];
    let frame = Frame::new(0.25, &position, &velocity, &density, &pressure, &id)
        .with_scalars(&scalars)
        .with_material(&material);
    sph_io::write_ply(dir.join(format!("frames/frame_{k:05}.ply")), &frame).unwrap();
}

#[test]
fn settings_follow_the_scene() -> Result<(), SurfaceError> {
    let dir = temp_run("scene");
    write_scene(
        &dir,
        r#"{"name": "x", "particle_radius": 0.02, "support_ratio": 2.5, "kernel": "cubic-spline", "end_time": 1}"#,
    );
    let s = SurfaceSettings::from_run(&dir)?;
    assert_eq!(s.particle_radius, 0.02);
    assert!((s.support_radius - 0.1).abs() < 1e-15);
    assert_eq!(s.kernel, KernelChoice::CubicSpline);
    // The scene format's defaults: support ratio 2, Wendland C2.
    write_scene(&dir, r#"{"particle_radius": 0.01}"#);
    let s = SurfaceSettings::from_run(&dir)?;
    assert!((s.support_radius - 0.04).abs() < 1e-15);
    assert_eq!(s.kernel, KernelChoice::WendlandC2);
    std::fs::remove_dir_all(&dir).unwrap();
    Ok(())
}

#[test]
fn a_frame_gives_a_surface_with_its_fields_and_time() -> Result<(), SurfaceError> {
    let dir = temp_run("frame");
    write_scene(&dir, r#"{"particle_radius": 0.01}"#);
    write_block_frame(&dir, 3);
    let frames = list_frames(&dir)?;
    assert_eq!(frames.len(), 1);
    assert_eq!(frames[0].index, 3);
    let settings = SurfaceSettings::from_run(&dir)?;
    let mesh = reconstruct_frame(&frames[0].path, &settings, &FieldSelection::All)?;
    assert!(mesh.is_closed());
    assert_eq!(mesh.time, Some(0.25));
    let names: Vec<&str> = mesh.fields.iter().map(|f| f.name.as_str()).collect();
    // speed first, then the float properties; not id or material.
    assert_eq!(
        names,
        [
            "speed",
            "vx",
            "vy",
            "vz",
            "density",
            "pressure",
            "temperature"
        ]
    );
    // speed = |vy| = y, linear in the block; temperature linear in x.
    let speed = mesh.field("speed").unwrap();
    let temperature = mesh.field("temperature").unwrap();
    // Frames store single precision: positions are off by up to 1e-8 m, 1e-5 K of
    // temperature at 1000 K/m.
    for (k, v) in mesh.vertices.iter().enumerate() {
        assert!(
            (temperature[k] - (300.0 + 1000.0 * v[0])).abs() < 1e-4,
            "{v:?}: {}",
            temperature[k]
        );
        // speed is |y|, linear where y > 0, which is all but a sliver under the block.
        if v[1] > 2.0 * R {
            assert!((speed[k] - v[1]).abs() < 1e-6, "{v:?}: {}", speed[k]);
        }
    }
    let only = FieldSelection::Only(vec!["temperature".into()]);
    let mesh = reconstruct_frame(&frames[0].path, &settings, &only)?;
    assert_eq!(mesh.fields.len(), 1);

    // Written as PLY and OBJ, read back by an independent PLY reader.
    std::fs::create_dir_all(dir.join("surface")).unwrap();
    let ply = surface_path(&dir, 3, MeshFormat::Ply);
    assert!(ply.ends_with("surface/frame_00003.ply"));
    write_mesh(&ply, &mesh, MeshFormat::Ply)?;
    let parser = ply_rs::parser::Parser::<ply_rs::ply::DefaultElement>::new();
    let read = parser
        .read_ply(&mut std::fs::File::open(&ply).unwrap())
        .unwrap();
    assert_eq!(read.payload["vertex"].len(), mesh.vertices.len());
    assert_eq!(read.payload["face"].len(), mesh.triangles.len());
    let v = &read.payload["vertex"][7];
    let ply_rs::ply::Property::Float(t) = v["temperature"] else {
        panic!("temperature is not a float property");
    };
    assert_eq!(t, mesh.fields[0].values[7] as f32);
    let ply_rs::ply::Property::ListInt(ref face) = read.payload["face"][5]["vertex_indices"] else {
        panic!("faces are not int lists");
    };
    assert_eq!(face, &mesh.triangles[5].map(|i| i as i32).to_vec());

    let obj = surface_path(&dir, 3, MeshFormat::Obj);
    write_mesh(&obj, &mesh, MeshFormat::Obj)?;
    let text = std::fs::read_to_string(&obj).unwrap();
    assert_eq!(
        text.lines().filter(|l| l.starts_with("v ")).count(),
        mesh.vertices.len()
    );
    assert_eq!(
        text.lines().filter(|l| l.starts_with("vn ")).count(),
        mesh.vertices.len()
    );
    assert_eq!(
        text.lines().filter(|l| l.starts_with("f ")).count(),
        mesh.triangles.len()
    );
    std::fs::remove_dir_all(&dir).unwrap();
    Ok(())
}

#[test]
fn missing_and_bad_inputs_are_named() {
    let dir = temp_run("errors");
    // No scene.json.
    let e = SurfaceSettings::from_run(&dir).unwrap_err().to_string();
    assert!(
        e.contains("scene.json") && e.contains("does not exist"),
        "{e}"
    );
    // A scene without a particle radius.
    write_scene(&dir, r#"{"name": "x"}"#);
    let e = SurfaceSettings::from_run(&dir).unwrap_err().to_string();
    assert!(
        e.contains("scene.json") && e.contains("particle_radius"),
        "{e}"
    );
    write_scene(&dir, r#"{"particle_radius": -0.01}"#);
    let e = SurfaceSettings::from_run(&dir).unwrap_err().to_string();
    assert!(e.contains("`particle_radius` must be positive"), "{e}");
    // No frames.
    let e = list_frames(&dir).unwrap_err().to_string();
    assert!(
        e.contains("frames") && e.contains("no frame_NNNNN.ply"),
        "{e}"
    );
    let e = list_frames(dir.join("nowhere")).unwrap_err().to_string();
    assert!(e.contains("is not a folder"), "{e}");

    write_block_frame(&dir, 0);
    let frame = dir.join("frames/frame_00000.ply");
    let settings = SurfaceSettings::new(R, 4.0 * R);
    // A field the frame lacks, and an integer one.
    let only = |name: &str| FieldSelection::Only(vec![name.to_string()]);
    let e = reconstruct_frame(&frame, &settings, &only("viscosity"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("frame_00000.ply")
            && e.contains("no field `viscosity`")
            && e.contains("temperature"),
        "{e}"
    );
    let e = reconstruct_frame(&frame, &settings, &only("material"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("`material` is an integer property"), "{e}");
    // Settings out of range.
    for (bad, name) in [
        (
            SurfaceSettings {
                iso_threshold: 1.5,
                ..settings
            },
            "iso-threshold",
        ),
        (
            SurfaceSettings {
                cube_size: 0.0,
                ..settings
            },
            "cube-size",
        ),
        (
            SurfaceSettings {
                support_radius: 0.5 * R,
                ..settings
            },
            "support radius",
        ),
        (
            SurfaceSettings {
                smoothing_iterations: 5000,
                ..settings
            },
            "smoothing",
        ),
    ] {
        let e = reconstruct_frame(&frame, &bad, &FieldSelection::All)
            .unwrap_err()
            .to_string();
        assert!(e.contains(&format!("`{name}`")), "{e}");
    }
    // A frame that is not PLY.
    std::fs::write(&frame, b"not a ply file").unwrap();
    let e = reconstruct_frame(&frame, &settings, &FieldSelection::All)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("frame_00000.ply") && e.contains("invalid PLY"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn no_particles_is_an_error_not_an_empty_file() {
    let settings = SurfaceSettings::new(R, 4.0 * R);
    let e = sph_surface::reconstruct("frame_00007.ply", &[], &[], &settings)
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "frame_00007.ply: there are no particles, so there is no surface"
    );
    let e = sph_surface::reconstruct("p", &[[0.0, f64::NAN, 0.0]], &[], &settings)
        .unwrap_err()
        .to_string();
    assert!(e.contains("particle 0 has a non-finite position"), "{e}");
    let e = sph_surface::reconstruct("p", &[[0.0; 3]], &[("t", &[1.0, 2.0])], &settings)
        .unwrap_err()
        .to_string();
    assert!(e.contains("field `t` has 2 values for 1 particles"), "{e}");
}
