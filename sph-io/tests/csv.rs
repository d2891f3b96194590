//! Statistics CSV: writer, reader, reference data and errors.

mod common;

use std::fs;
use std::path::{Path, PathBuf};

use common::{TempDir, assert_contains_all};
use proptest::prelude::*;
use sph_io::{CsvValue, CsvWriter, IoError, read_csv};

#[test]
fn writes_header_and_rows_and_reads_them_back() {
    let dir = TempDir::new("csv_round_trip");
    let path = dir.join("stats.csv");
    let mut csv = CsvWriter::create(&path, &["step", "time", "ekin", "count", "offset"]).unwrap();
    assert_eq!(csv.columns(), ["step", "time", "ekin", "count", "offset"]);
    assert_eq!(csv.path(), path);
    for step in 0..5u64 {
        let time = step as f64 * 1e-4;
        csv.write_row(&[
            step.into(),
            time.into(),
            (0.1f64 / (step as f64 + 3.0)).into(),
            (step as usize * 1000).into(),
            (-(step as i32)).into(),
        ])
        .unwrap();
    }
    assert_eq!(csv.rows_written(), 5);
    drop(csv);
    let text = fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "step,time,ekin,count,offset");
    assert_eq!(lines[1], "0,0.0,0.03333333333333333,0,0");
    assert_eq!(lines[3], "2,0.0002,0.02,2000,-2");
    assert!(text.ends_with('\n'));

    let table = read_csv(&path).unwrap();
    assert_eq!(table.names, ["step", "time", "ekin", "count", "offset"]);
    assert_eq!(table.len(), 5);
    assert!(!table.is_empty());
    assert_eq!(table.column("step").unwrap(), [0.0, 1.0, 2.0, 3.0, 4.0]);
    assert_eq!(
        table.column("offset").unwrap(),
        [0.0, -1.0, -2.0, -3.0, -4.0]
    );
    assert_eq!(table.column("ekin").unwrap()[2], 0.1 / 5.0);
    assert_eq!(table.row(1).unwrap(), [1.0, 1e-4, 0.1 / 4.0, 1000.0, -1.0]);
    assert!(table.row(5).is_none());
    assert!(table.column("missing").is_none());
}

#[test]
fn every_row_is_on_disk_before_the_writer_is_dropped() {
    let dir = TempDir::new("csv_flush");
    let path = dir.join("stats.csv");
    let mut csv = CsvWriter::create(&path, &["step", "energy"]).unwrap();
    assert_eq!(read_csv(&path).unwrap().len(), 0);
    for step in 0..3u32 {
        csv.write_row(&[step.into(), 0.5f64.into()]).unwrap();
        // Read while the writer is alive, as after a crash.
        let table = read_csv(&path).unwrap();
        assert_eq!(table.len(), step as usize + 1);
    }
    // A run that stops without dropping the writer still leaves a valid file.
    std::mem::forget(csv);
    assert_eq!(read_csv(&path).unwrap().len(), 3);
}

#[test]
fn a_new_run_replaces_the_file_of_an_earlier_one_whole() {
    let dir = TempDir::new("csv_replace");
    let path = dir.join("stats.csv");
    let mut old = CsvWriter::create(&path, &["step", "energy"]).unwrap();
    for step in 0..4u32 {
        old.write_row(&[step.into(), 1.5f64.into()]).unwrap();
    }
    old.sync().unwrap();
    drop(old);

    let mut new = CsvWriter::create(&path, &["step", "time", "dt"]).unwrap();
    new.write_row(&[1u32.into(), 0.1f64.into(), 0.1f64.into()])
        .unwrap();
    new.sync().unwrap();
    assert_eq!(
        fs::read_to_string(&path).unwrap(),
        "step,time,dt\n1,0.1,0.1\n"
    );
    assert_eq!(dir.entries(), ["stats.csv"]);
}

#[test]
fn non_finite_and_extreme_floats_round_trip() {
    let dir = TempDir::new("csv_non_finite");
    let path = dir.join("stats.csv");
    let values = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::MAX,
        f64::MIN_POSITIVE,
        5e-324,
        -0.0,
    ];
    let mut csv = CsvWriter::create(&path, &["v"]).unwrap();
    for v in values {
        csv.write_row(&[v.into()]).unwrap();
    }
    let back = read_csv(&path).unwrap();
    let col = back.column("v").unwrap();
    assert!(col[0].is_nan());
    for (a, b) in col[1..].iter().zip(&values[1..]) {
        assert_eq!(a.to_bits(), b.to_bits());
    }
}

#[test]
fn f32_values_are_written_with_f32_digits() {
    let dir = TempDir::new("csv_f32");
    let path = dir.join("stats.csv");
    let mut csv = CsvWriter::create(&path, &["a", "b"]).unwrap();
    csv.write_row(&[0.1f32.into(), CsvValue::F32(1.0 / 3.0)])
        .unwrap();
    let text = fs::read_to_string(&path).unwrap();
    assert_eq!(text, "a,b\n0.1,0.33333334\n");
    let table = read_csv(&path).unwrap();
    assert_eq!(table.column("b").unwrap()[0] as f32, 1.0f32 / 3.0);
}

#[test]
fn writer_errors_name_the_file() {
    let dir = TempDir::new("csv_writer_errors");
    let path = dir.join("stats.csv");
    let mut csv = CsvWriter::create(&path, &["step", "time"]).unwrap();
    csv.write_row(&[1u64.into(), 0.5f64.into()]).unwrap();
    let err = csv.write_row(&[1u64.into()]).unwrap_err();
    assert!(matches!(err, IoError::Csv { line: 3, .. }), "{err:?}");
    assert_contains_all(
        &err.to_string(),
        &[
            "stats.csv:3",
            "the row has 1 values but the header has 2 columns",
        ],
    );
    // Nothing was written for the bad row.
    assert_eq!(read_csv(&path).unwrap().len(), 1);

    let bad_headers: [(&[&str], &str); 8] = [
        (&[], "no column names"),
        (&["a", ""], "column 2 has an empty name"),
        (&["a", "a"], "column `a` appears more than once"),
        (&["a,b"], "contains ','"),
        (&["say \"hi\""], "contains '\"'"),
        (&["two\nlines"], "contains '\\n'"),
        (&[" padded"], "surrounding whitespace"),
        (&["#step"], "starts with `#`"),
    ];
    for (names, reason) in bad_headers {
        let bad = dir.join("bad.csv");
        let err = CsvWriter::create(&bad, names).unwrap_err();
        assert!(matches!(err, IoError::CsvHeader { .. }), "{err:?}");
        assert_contains_all(&err.to_string(), &["bad.csv", "invalid CSV header", reason]);
        assert!(!bad.exists());
    }

    let err = CsvWriter::create(dir.join("missing/stats.csv"), &["a"]).unwrap_err();
    assert!(matches!(err, IoError::Io { .. }), "{err:?}");
    assert_contains_all(
        &err.to_string(),
        &["missing/stats.csv", "cannot create the temporary file"],
    );
}

/// A file of the repository's `data/` folder (reference data with its sources, see
/// `data/README.md`).
fn repository_data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../data")
        .join(name)
}

#[test]
fn loads_the_martin_moyce_reference_data() {
    let path = repository_data("martin_moyce_1952_n2_2.csv");
    let table = read_csv(&path).unwrap();
    assert_eq!(table.names, ["T", "Z_over_a"]);
    assert_eq!(table.len(), 15);
    let t = table.column("T").unwrap();
    let z = table.column("Z_over_a").unwrap();
    assert_eq!((t[0], z[0]), (0.832, 1.217));
    assert_eq!((t[14], z[14]), (9.237, 13.970));
    assert!(t.windows(2).all(|w| w[0] < w[1]));
    assert!(z.windows(2).all(|w| w[0] < w[1]));
}

#[test]
fn reader_skips_comments_blank_lines_crlf_bom_and_quotes() {
    let dir = TempDir::new("csv_lenient");
    let path = dir.join("data.csv");
    fs::write(
        &path,
        "\u{feff}# a comment before the header\r\n\r\n\"t\", \"x\" ,y\r\n  # indented comment\r\n\
         0, 1.5 ,-2e3\r\n\r\n1,NaN,inf\r\n",
    )
    .unwrap();
    let table = read_csv(&path).unwrap();
    assert_eq!(table.names, ["t", "x", "y"]);
    assert_eq!(table.column("t").unwrap(), [0.0, 1.0]);
    assert_eq!(table.column("x").unwrap()[0], 1.5);
    assert!(table.column("x").unwrap()[1].is_nan());
    assert_eq!(table.column("y").unwrap(), [-2e3, f64::INFINITY]);
}

#[track_caller]
fn expect_bad_csv(text: &str, line: usize, parts: &[&str]) {
    let dir = TempDir::new("csv_bad");
    let path = dir.join("broken.csv");
    fs::write(&path, text).unwrap();
    let err = read_csv(&path).unwrap_err();
    match &err {
        IoError::Csv { line: l, .. } => assert_eq!(*l, line, "{err}"),
        other => panic!("{other:?}"),
    }
    let msg = err.to_string();
    assert_contains_all(&msg, &[&format!("broken.csv:{line}: ")]);
    assert_contains_all(&msg, parts);
}

#[test]
fn reader_errors_name_file_line_and_column() {
    expect_bad_csv(
        "# c\nT,Z\n1,2\n3\n",
        4,
        &["the row has 1 values but the header has 2 columns"],
    );
    expect_bad_csv(
        "T,Z\n1,2,3\n",
        2,
        &["the row has 3 values but the header has 2"],
    );
    expect_bad_csv(
        "T,Z_over_a\n1,2\n1,abc\n",
        3,
        &["column 2 (`Z_over_a`)", "cannot parse \"abc\" as a number"],
    );
    expect_bad_csv(
        "T,Z\n,2\n",
        2,
        &["column 1 (`T`)", "an empty value is not a number"],
    );
    expect_bad_csv("T,Z\n1,0x10\n", 2, &["cannot parse \"0x10\""]);
    expect_bad_csv("T,,Z\n", 1, &["column 2 has an empty name"]);
    expect_bad_csv("T,Z,T\n", 1, &["column `T` appears more than once"]);
    expect_bad_csv("", 1, &["no header row"]);
    expect_bad_csv("# only\n# comments\n", 3, &["no header row"]);
}

#[test]
fn reader_rejects_invalid_utf8_and_missing_files() {
    let dir = TempDir::new("csv_utf8");
    let path = dir.join("latin1.csv");
    fs::write(&path, b"T,Z\n1,2\n\xe9,3\n").unwrap();
    let err = read_csv(&path).unwrap_err().to_string();
    assert_contains_all(&err, &["latin1.csv:3", "not valid UTF-8"]);

    let err = read_csv(dir.join("nope.csv")).unwrap_err();
    assert!(matches!(err, IoError::Io { .. }));
    assert_contains_all(&err.to_string(), &["nope.csv", "cannot read the file"]);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn any_numbers_round_trip(
        rows in prop::collection::vec(
            (any::<i64>(), any::<u64>(), prop::num::f64::ANY, prop::num::f32::ANY),
            0..20,
        )
    ) {
        let dir = TempDir::new("csv_prop");
        let path = dir.join("p.csv");
        let mut csv = CsvWriter::create(&path, &["i", "u", "d", "f"]).unwrap();
        for &(i, u, d, f) in &rows {
            csv.write_row(&[i.into(), u.into(), d.into(), f.into()]).unwrap();
        }
        let table = read_csv(&path).unwrap();
        prop_assert_eq!(table.len(), rows.len());
        for (k, &(i, u, d, f)) in rows.iter().enumerate() {
            let row = table.row(k).unwrap();
            // Integers come back as the nearest f64.
            prop_assert_eq!(row[0], i as f64);
            prop_assert_eq!(row[1], u as f64);
            prop_assert!(row[2].to_bits() == d.to_bits() || (d.is_nan() && row[2].is_nan()));
            let f_back = row[3] as f32;
            prop_assert!(f_back.to_bits() == f.to_bits() || (f.is_nan() && f_back.is_nan()));
        }
    }
}

#[test]
fn resume_keeps_the_first_rows_and_appends_after_them() {
    let dir = TempDir::new("csv_resume");
    let path = dir.join("stats.csv");
    let row = |step: u64| [step.into(), (step as f64 * 0.5).into()];
    let mut straight = CsvWriter::create(&path, &["step", "time"]).unwrap();
    for step in 1..=5u64 {
        straight.write_row(&row(step)).unwrap();
    }
    drop(straight);
    let expected = fs::read(&path).unwrap();

    // Rows 4 and 5 are cut and written again; a run resumed at step 3 ends up the same.
    let mut resumed = CsvWriter::resume(&path, &["step", "time"], 3).unwrap();
    assert_eq!(resumed.rows_written(), 3);
    assert_eq!(fs::read_to_string(&path).unwrap().lines().count(), 4);
    for step in 4..=5u64 {
        resumed.write_row(&row(step)).unwrap();
    }
    drop(resumed);
    assert_eq!(fs::read(&path).unwrap(), expected);

    // From no row at all: only the header stays.
    drop(CsvWriter::resume(&path, &["step", "time"], 0).unwrap());
    assert_eq!(fs::read_to_string(&path).unwrap(), "step,time\n");
}

#[test]
fn resume_refuses_another_header_or_too_few_rows() {
    let dir = TempDir::new("csv_resume_errors");
    let path = dir.join("stats.csv");
    let mut csv = CsvWriter::create(&path, &["step", "time"]).unwrap();
    csv.write_row(&[1u64.into(), 0.5f64.into()]).unwrap();
    drop(csv);
    let header = CsvWriter::resume(&path, &["step", "dt"], 1).unwrap_err();
    assert!(matches!(header, IoError::CsvHeader { .. }), "{header}");
    assert_contains_all(&header.to_string(), &["stats.csv", "step,dt"]);
    let short = CsvWriter::resume(&path, &["step", "time"], 2).unwrap_err();
    assert!(matches!(short, IoError::Csv { .. }), "{short}");
    assert_contains_all(&short.to_string(), &["stats.csv", "2 complete rows"]);
    let missing = CsvWriter::resume(dir.join("none.csv"), &["step"], 0).unwrap_err();
    assert!(matches!(missing, IoError::Io { .. }), "{missing}");
    // Nothing was cut by the refusals.
    assert_eq!(fs::read_to_string(&path).unwrap(), "step,time\n1,0.5\n");
}
