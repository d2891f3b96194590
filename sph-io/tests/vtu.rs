//! VTK XML frames (`.vtu`) and `.pvd` collections: round trips, layout and errors.
// `x as f64` is a no-op in double precision but a conversion under the `f32` feature.
#![allow(clippy::unnecessary_cast)]

mod common;

use std::fs;

use common::{TempDir, assert_contains_all};
use sph_io::{Frame, IoError, PvdEntry, PvdWriter, read_pvd, read_vtu, write_pvd, write_vtu};
use sph_kernels::math::{Real, Vector, vector};

/// The mandatory fields of a frame.
struct Particles {
    position: Vec<Vector>,
    velocity: Vec<Vector>,
    density: Vec<Real>,
    pressure: Vec<Real>,
    id: Vec<u32>,
}

impl Particles {
    fn frame(&self, time: f64) -> Frame<'_> {
        Frame::new(
            time,
            &self.position,
            &self.velocity,
            &self.density,
            &self.pressure,
            &self.id,
        )
    }
}

/// Values that are not round in binary, so that any loss of precision shows.
fn particles(n: usize) -> Particles {
    let x = |i: usize, k: usize| (i * 7 + k) as Real / 3.0 - 1.1;
    Particles {
        position: (0..n).map(|i| vector(x(i, 0), x(i, 1), x(i, 2))).collect(),
        velocity: (0..n)
            .map(|i| vector(-x(i, 3), x(i, 4) * 1e-7, 1e9))
            .collect(),
        density: (0..n).map(|i| 1000.0 + x(i, 5)).collect(),
        pressure: (0..n).map(|i| x(i, 6) * 1e5).collect(),
        id: (0..n).map(|i| u32::MAX - i as u32).collect(),
    }
}

fn as_f64(values: &[Real]) -> Vec<f64> {
    values.iter().map(|&v| v as f64).collect()
}

fn as_f64_vectors(values: &[Vector]) -> Vec<[f64; 3]> {
    values
        .iter()
        .map(|v| [v.x as f64, v.y as f64, v.z as f64])
        .collect()
}

#[test]
fn a_frame_with_every_field_kind_reads_back_exactly() {
    let dir = TempDir::new("vtu_round_trip");
    let path = dir.join("frame_00003.vtu");
    let n = 37;
    let p = particles(n);
    let viscosity: Vec<Real> = (0..n).map(|i| 1e-6 * (i as Real + 0.3)).collect();
    let shear_rate: Vec<Real> = (0..n).map(|i| (i as Real).sqrt() / 7.0).collect();
    let material: Vec<u16> = (0..n).map(|i| (i % 3) as u16 * 1000).collect();
    let scalars = [
        ("viscosity", &viscosity[..]),
        ("shear_rate", &shear_rate[..]),
    ];
    let frame = p
        .frame(0.1 + 0.2)
        .with_scalars(&scalars)
        .with_material(&material);
    write_vtu(&path, &frame).unwrap();
    assert_eq!(dir.entries(), ["frame_00003.vtu"]);

    let data = read_vtu(&path).unwrap();
    assert_eq!(data.time, Some(0.1 + 0.2));
    assert_eq!(data.point_count, n);
    assert_eq!(data.points, as_f64_vectors(&p.position));
    let names: Vec<&str> = data.point_data.iter().map(|a| a.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "velocity",
            "density",
            "pressure",
            "viscosity",
            "shear_rate",
            "id",
            "material"
        ]
    );
    let velocity_array = data.point_array("velocity").unwrap();
    assert_eq!(velocity_array.components, 3);
    assert_eq!(
        velocity_array.vectors().unwrap(),
        as_f64_vectors(&p.velocity)
    );
    for (name, values) in [
        ("density", &p.density),
        ("pressure", &p.pressure),
        ("viscosity", &viscosity),
        ("shear_rate", &shear_rate),
    ] {
        let array = data.point_array(name).unwrap();
        assert_eq!(array.components, 1, "{name}");
        assert_eq!(array.values, as_f64(values), "{name}");
    }
    let ids = data.point_array("id").unwrap();
    assert_eq!(ids.vtk_type, "UInt32");
    assert_eq!(
        ids.values,
        p.id.iter().map(|&i| f64::from(i)).collect::<Vec<_>>()
    );
    let materials = data.point_array("material").unwrap();
    assert_eq!(materials.vtk_type, "Int32");
    let expected: Vec<f64> = material.iter().map(|&m| f64::from(m)).collect();
    assert_eq!(materials.values, expected);

    // One vertex cell per point, in order.
    assert_eq!(data.cell_count, n);
    let connectivity: Vec<f64> = (0..n).map(|i| i as f64).collect();
    let offsets: Vec<f64> = (1..=n).map(|i| i as f64).collect();
    assert_eq!(
        data.cell_array("connectivity").unwrap().values,
        connectivity
    );
    assert_eq!(data.cell_array("offsets").unwrap().values, offsets);
    assert_eq!(data.cell_array("types").unwrap().values, vec![1.0; n]);
}

#[test]
fn the_header_is_what_paraview_reads() {
    let dir = TempDir::new("vtu_header");
    let path = dir.join("f.vtu");
    write_vtu(&path, &particles(2).frame(0.5)).unwrap();
    let bytes = fs::read(&path).unwrap();
    let text = String::from_utf8_lossy(&bytes);
    assert_contains_all(
        &text,
        &[
            "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">",
            "<DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"appended\" offset=\"0\"/>",
            "<Piece NumberOfPoints=\"2\" NumberOfCells=\"2\">",
            "<PointData Scalars=\"density\" Vectors=\"velocity\">",
            "Name=\"velocity\" NumberOfComponents=\"3\" format=\"appended\" offset=\"16\"/>",
            "<AppendedData encoding=\"raw\">",
        ],
    );
    assert!(text.ends_with("</AppendedData>\n</VTKFile>\n"));
}

#[test]
fn an_empty_frame_reads_back_empty() {
    let dir = TempDir::new("vtu_empty");
    let path = dir.join("empty.vtu");
    write_vtu(&path, &Frame::new(2.0, &[], &[], &[], &[], &[])).unwrap();
    let data = read_vtu(&path).unwrap();
    assert_eq!((data.point_count, data.cell_count), (0, 0));
    assert!(data.points.is_empty());
    assert!(data.cells.iter().all(|c| c.values.is_empty()));
    assert_eq!(data.time, Some(2.0));
}

#[test]
fn inconsistent_frames_are_refused_and_write_nothing() {
    let dir = TempDir::new("vtu_invalid");
    let path = dir.join("bad.vtu");
    let p = particles(3);
    let density = &p.density[..];
    let short: [Real; 2] = [1.0, 2.0];
    let cases = [
        (
            "viscosity",
            &short[..],
            "scalar field `viscosity` has 2 values",
        ),
        ("velocity", density, "`velocity` is reserved"),
        ("density", density, "reserved for a built-in property"),
        ("two words", density, "contains whitespace"),
    ];
    for (name, values, reason) in cases {
        let scalars = [(name, values)];
        let frame = p.frame(0.0).with_scalars(&scalars);
        let err = write_vtu(&path, &frame).unwrap_err();
        assert!(matches!(err, IoError::InvalidFrame { .. }), "{err:?}");
        assert_contains_all(&err.to_string(), &["bad.vtu", reason]);
    }
    let frame = Frame {
        velocity: &p.velocity[..2],
        ..p.frame(0.0)
    };
    let err = write_vtu(&path, &frame).unwrap_err();
    assert_contains_all(
        &err.to_string(),
        &["`velocity` has 2 values but `position` has 3"],
    );
    assert!(dir.entries().is_empty());
}

#[test]
fn damaged_files_are_clear_errors() {
    let dir = TempDir::new("vtu_damaged");
    let good = dir.join("good.vtu");
    write_vtu(&good, &particles(5).frame(0.0)).unwrap();
    let bytes = fs::read(&good).unwrap();
    let bad = dir.join("bad.vtu");
    let text = String::from_utf8_lossy(&bytes).into_owned();
    let header_end = text.find("<AppendedData").unwrap();
    let cases: Vec<(Vec<u8>, &str)> = vec![
        (bytes[..bytes.len() - 60].to_vec(), "truncated"),
        (
            [&bytes[..], b"junk"].concat(),
            "not followed by </AppendedData>",
        ),
        (b"hello".to_vec(), "no <AppendedData>"),
        (
            text[..header_end]
                .replace("UnstructuredGrid", "PolyData")
                .into_bytes(),
            "no <AppendedData>",
        ),
        (
            [
                text[..header_end]
                    .replacen("type=\"UnstructuredGrid\"", "type=\"PolyData\"", 1)
                    .as_bytes(),
                &bytes[header_end..],
            ]
            .concat(),
            "`UnstructuredGrid` is expected",
        ),
        (
            [
                text[..header_end]
                    .replace("NumberOfPoints=\"5\"", "NumberOfPoints=\"6\"")
                    .as_bytes(),
                &bytes[header_end..],
            ]
            .concat(),
            "5 tuples, but 6 are expected",
        ),
        (
            [
                text[..header_end]
                    .replace("NumberOfPoints=\"5\"", "NumberOfPoints=\"five\"")
                    .as_bytes(),
                &bytes[header_end..],
            ]
            .concat(),
            "`NumberOfPoints` = \"five\" is not a valid usize",
        ),
    ];
    for (content, reason) in cases {
        fs::write(&bad, &content).unwrap();
        let err = read_vtu(&bad).unwrap_err();
        assert!(matches!(err, IoError::Vtk { .. }), "{err:?}");
        assert_contains_all(&err.to_string(), &["bad.vtu", "invalid VTK file", reason]);
    }
    let err = read_vtu(dir.join("missing.vtu")).unwrap_err();
    assert!(matches!(err, IoError::Io { .. }), "{err:?}");
}

#[test]
fn a_collection_lists_the_frames_with_their_times_in_order_after_every_frame() {
    let dir = TempDir::new("pvd_series");
    let path = dir.join("frames.pvd");
    let mut pvd = PvdWriter::create(&path).unwrap();
    assert_eq!(read_pvd(&path).unwrap(), []);
    let mut expected = Vec::new();
    for k in 0..5usize {
        let time = k as f64 / 30.0;
        let file = format!("frames/frame_{k:05}.vtu");
        pvd.push(time, file.clone()).unwrap();
        expected.push(PvdEntry { time, file });
        // Valid and complete after each frame, as a crashed run would leave it.
        assert_eq!(read_pvd(&path).unwrap(), expected);
    }
    assert_eq!(pvd.entries(), expected);
    let text = fs::read_to_string(&path).unwrap();
    assert_contains_all(
        &text,
        &[
            "<VTKFile type=\"Collection\"",
            "<DataSet timestep=\"0.03333333333333333\" group=\"\" part=\"0\" file=\"frames/frame_00001.vtu\"/>",
        ],
    );
    assert_eq!(dir.entries(), ["frames.pvd"]);
}

#[test]
fn collection_entries_are_checked_and_escaped() {
    let dir = TempDir::new("pvd_entries");
    let path = dir.join("series.pvd");
    let mut pvd = PvdWriter::create(&path).unwrap();
    for (time, file, reason) in [
        (f64::NAN, "a.vtu", "is not a finite number"),
        (0.0, "", "empty file name"),
        (0.0, "/abs/a.vtu", "is absolute"),
        (0.0, "two\nlines.vtu", "control character"),
    ] {
        let err = pvd.push(time, file).unwrap_err();
        assert!(matches!(err, IoError::InvalidFrame { .. }), "{err:?}");
        assert_contains_all(&err.to_string(), &["series.pvd", reason]);
    }
    assert!(pvd.entries().is_empty());

    let odd = [PvdEntry {
        time: -1e-300,
        file: "runs/a&b \"<1>\".vtu".into(),
    }];
    write_pvd(&path, &odd).unwrap();
    assert_eq!(read_pvd(&path).unwrap(), odd);

    fs::write(&path, "<VTKFile type=\"Collection\"><Collection>").unwrap();
    let err = read_pvd(&path).unwrap_err();
    assert_contains_all(&err.to_string(), &["series.pvd", "truncated"]);
    fs::write(
        &path,
        "<VTKFile type=\"Collection\"><Collection><DataSet timestep=\"soon\" file=\"a.vtu\"/></Collection></VTKFile>",
    )
    .unwrap();
    let err = read_pvd(&path).unwrap_err();
    assert_contains_all(&err.to_string(), &["DataSet 1", "`timestep` = \"soon\""]);
}
