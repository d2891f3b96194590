//! Output folders.

mod common;

use std::fs;

use common::{TempDir, assert_contains_all};
use sph_io::{IoError, ensure_dir, write_file_atomic};

#[test]
fn creates_nested_folders_and_accepts_existing_ones() {
    let dir = TempDir::new("fs_ensure");
    let nested = dir.join("out/frames/run_1");
    ensure_dir(&nested).unwrap();
    assert!(nested.is_dir());
    ensure_dir(&nested).unwrap();
    ensure_dir(dir.path()).unwrap();
    ensure_dir("").unwrap();
}

#[test]
fn a_file_in_the_way_is_a_clear_error() {
    let dir = TempDir::new("fs_file");
    let file = dir.join("frames");
    fs::write(&file, "not a folder").unwrap();
    let err = ensure_dir(&file).unwrap_err();
    assert!(matches!(err, IoError::NotADirectory { .. }), "{err:?}");
    assert_contains_all(&err.to_string(), &["frames", "exists and is not a folder"]);

    let below = file.join("run_1");
    let err = ensure_dir(&below).unwrap_err();
    assert!(matches!(err, IoError::NotADirectory { .. }), "{err:?}");
    assert_contains_all(
        &err.to_string(),
        &["frames/run_1", "is a file, not a folder"],
    );
}

#[test]
fn atomic_write_replaces_and_cleans_up() {
    let dir = TempDir::new("fs_atomic");
    let path = dir.join("data.bin");
    write_file_atomic(&path, b"one").unwrap();
    write_file_atomic(&path, b"two").unwrap();
    assert_eq!(fs::read(&path).unwrap(), b"two");
    assert_eq!(dir.entries(), ["data.bin"]);
}

#[test]
fn the_error_type_is_a_thread_safe_std_error() {
    fn check<T: std::error::Error + Send + Sync + 'static>() {}
    check::<IoError>();
}

#[test]
fn a_failing_writer_leaves_the_target_and_no_temporary_file() {
    let dir = TempDir::new("fs_atomic_fail");
    let path = dir.join("frame.vtu");
    sph_io::write_atomic(&path, |out| out.write_all(b"old frame")).unwrap();

    let err = sph_io::write_atomic(&path, |out| {
        out.write_all(&[7u8; 100_000])?; // more than the buffer: part reaches the temp file
        Err(std::io::Error::other("the encoder gave up"))
    })
    .unwrap_err();
    assert!(matches!(err, IoError::Io { .. }), "{err:?}");
    assert_contains_all(
        &err.to_string(),
        &[
            "frame.vtu",
            "write the temporary file",
            "the encoder gave up",
        ],
    );
    assert_eq!(fs::read(&path).unwrap(), b"old frame");
    assert_eq!(dir.entries(), ["frame.vtu"]);

    // A file that did not exist stays absent.
    let fresh = dir.join("fresh.pvd");
    assert!(sph_io::write_atomic(&fresh, |_| Err(std::io::Error::other("no"))).is_err());
    assert_eq!(dir.entries(), ["frame.vtu"]);
}

#[test]
fn a_missing_folder_is_reported_and_leaves_nothing() {
    let dir = TempDir::new("fs_atomic_nofolder");
    let path = dir.join("absent/frame.ply");
    let err = write_file_atomic(&path, b"x").unwrap_err();
    assert_contains_all(
        &err.to_string(),
        &["absent/frame.ply", "create the temporary file"],
    );
    assert!(dir.entries().is_empty());
}
