//! Test runs made without simulating: PLY frames, scene.json and stats.csv in scratch folders.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use sph_io::Frame;
use sph_kernels::math::{Real, Vector, vector};

/// A fresh, empty scratch folder for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("sph-render-tests")
        .join(name);
    if dir.exists() {
        std::fs::remove_dir_all(&dir).expect("remove the old scratch folder");
    }
    std::fs::create_dir_all(dir.join("frames")).expect("create the scratch folder");
    dir
}

/// One particle of a test frame.
#[derive(Debug, Clone, Copy)]
pub struct P {
    pub position: [f64; 3],
    pub velocity: [f64; 3],
    pub density: f64,
    pub material: u16,
}

pub fn at(position: [f64; 3]) -> P {
    P {
        position,
        velocity: [0.0; 3],
        density: 1000.0,
        material: 0,
    }
}

fn v(a: [f64; 3]) -> Vector {
    vector(a[0] as Real, a[1] as Real, a[2] as Real)
}

/// The PLY bytes of `particles` at `time`, with a `viscosity` field (`1e-3` times the index)
/// and the material of each.
pub fn frame_bytes(time: f64, particles: &[P]) -> Vec<u8> {
    let position: Vec<Vector> = particles.iter().map(|p| v(p.position)).collect();
    let velocity: Vec<Vector> = particles.iter().map(|p| v(p.velocity)).collect();
    let density: Vec<Real> = particles.iter().map(|p| p.density as Real).collect();
    let pressure: Vec<Real> = (0..particles.len()).map(|i| 10.0 * i as Real).collect();
    let id: Vec<u32> = (0..particles.len() as u32).collect();
    let viscosity: Vec<Real> = (0..particles.len()).map(|i| 1e-3 * i as Real).collect();
    let material: Vec<u16> = particles.iter().map(|p| p.material).collect();
    let scalars = [("viscosity", &viscosity[..])];
    let frame = Frame::new(time, &position, &velocity, &density, &pressure, &id)
        .with_scalars(&scalars)
        .with_material(&material);
    sph_io::encode_ply(&frame).expect("encode the test frame")
}

/// Writes frame `k` of the run in `dir`.
pub fn write_frame(dir: &Path, k: usize, time: f64, particles: &[P]) -> PathBuf {
    let path = dir.join("frames").join(format!("frame_{k:05}.ply"));
    std::fs::write(&path, frame_bytes(time, particles)).expect("write the test frame");
    path
}

/// Writes `scene.json` with two materials (`water` 1000, `honey` 1400 kg/m^3).
pub fn write_scene(dir: &Path, radius: f64, fps: f64) {
    let scene = serde_json::json!({
        "name": "test",
        "particle_radius": radius,
        "materials": [
            { "name": "water", "density": 1000.0, "viscosity": 1e-6 },
            { "name": "honey", "density": 1400.0, "viscosity": 1e-2 }
        ],
        "fluids": [],
        "end_time": 1.0,
        "fps": fps
    });
    std::fs::write(
        dir.join("scene.json"),
        serde_json::to_string_pretty(&scene).unwrap(),
    )
    .expect("write scene.json");
}

/// Width, height and RGB bytes of a PNG file.
pub fn read_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let decoder = png::Decoder::new(std::io::BufReader::new(file));
    let mut reader = decoder.read_info().expect("a PNG header");
    let mut data = vec![0; reader.output_buffer_size().expect("a buffer size")];
    let info = reader.next_frame(&mut data).expect("PNG data");
    assert_eq!(info.color_type, png::ColorType::Rgb);
    data.truncate(info.buffer_size());
    (info.width, info.height, data)
}

/// Number of distinct colours in RGB bytes.
pub fn distinct_colors(data: &[u8]) -> usize {
    let mut colors: Vec<[u8; 3]> = data.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    colors.sort_unstable();
    colors.dedup();
    colors.len()
}
