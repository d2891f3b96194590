//! Times writing a particle frame (default 100 000 particles, 4 extra scalar fields).
//!
//! ```text
//! cargo run -p sph-io --profile release-test --example ply_timing -- [particles] [folder]
//! ```

use std::time::{Duration, Instant};

use sph_io::{Frame, encode_ply, ensure_dir, read_ply, write_ply};
use sph_kernels::math::{Real, vector};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let n: usize = args
        .next()
        .map(|a| a.parse())
        .transpose()?
        .unwrap_or(100_000);
    let dir = args
        .next()
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| {
            std::env::temp_dir().join(format!("sph_io_timing_{}", std::process::id()))
        });
    ensure_dir(&dir)?;

    let r = |i: usize| i as Real * 1e-3;
    let position: Vec<_> = (0..n)
        .map(|i| vector(r(i), r(i) * 0.5, 1.0 - r(i)))
        .collect();
    let velocity: Vec<_> = (0..n).map(|i| vector(0.0, -r(i), 0.1)).collect();
    let density: Vec<Real> = (0..n).map(|i| 1000.0 + r(i)).collect();
    let pressure: Vec<Real> = (0..n).map(r).collect();
    let id: Vec<u32> = (0..n as u32).collect();
    let extra: Vec<Vec<Real>> = (0..4).map(|k| (0..n).map(|i| r(i + k)).collect()).collect();
    let names = ["viscosity", "shear_rate", "temperature", "surface"];
    let scalars: Vec<(&str, &[Real])> = names
        .iter()
        .zip(&extra)
        .map(|(n, v)| (*n, v.as_slice()))
        .collect();
    let frame =
        Frame::new(0.125, &position, &velocity, &density, &pressure, &id).with_scalars(&scalars);

    let runs = 20;
    let time = |f: &mut dyn FnMut() -> Result<(), sph_io::IoError>| -> Result<Vec<Duration>, sph_io::IoError> {
        let mut times = Vec::with_capacity(runs);
        for _ in 0..runs {
            let start = Instant::now();
            f()?;
            times.push(start.elapsed());
        }
        times.sort();
        Ok(times)
    };
    let encode = time(&mut || encode_ply(&frame).map(drop))?;
    let path = dir.join("frame.ply");
    let write = time(&mut || write_ply(&path, &frame))?;
    let size = std::fs::metadata(&path)?.len();
    assert_eq!(read_ply(&path)?.vertex_count, n);

    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    println!(
        "{n} particles, {} extra fields, {:.1} MB per frame, {runs} runs",
        names.len(),
        size as f64 / 1e6
    );
    println!(
        "  encode_ply (memory only):        min {:.2} ms  median {:.2} ms",
        ms(encode[0]),
        ms(encode[runs / 2])
    );
    println!(
        "  write_ply (encode, write, fsync, rename): min {:.2} ms  median {:.2} ms  max {:.2} ms",
        ms(write[0]),
        ms(write[runs / 2]),
        ms(write[runs - 1])
    );
    std::fs::remove_file(&path)?;
    let _ = std::fs::remove_dir(&dir);
    Ok(())
}
