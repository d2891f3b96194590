//! JSON: error messages name the file, the JSON path and the reason; atomic pretty writes.

mod common;

use std::collections::BTreeMap;
use std::fs;

use common::{TempDir, assert_contains_all};
use serde::{Deserialize, Serialize};
use sph_io::{IoError, JsonErrorCategory, parse_json, read_json, write_json_pretty};

#[derive(Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Scene {
    name: String,
    fluids: Vec<Fluid>,
    #[serde(default)]
    end_time: Option<f64>,
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Fluid {
    spacing: f64,
    material: Material,
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Material {
    density: f64,
    viscosity: f64,
}

const GOOD: &str = r#"{
  "name": "dam break",
  "fluids": [
    { "spacing": 0.01, "material": { "density": 1000.0, "viscosity": 1e-3 } },
    { "spacing": 0.02, "material": { "density": 800.0, "viscosity": 0.5 } }
  ]
}"#;

fn scene() -> Scene {
    Scene {
        name: "dam break".into(),
        fluids: vec![
            Fluid {
                spacing: 0.01,
                material: Material {
                    density: 1000.0,
                    viscosity: 1e-3,
                },
            },
            Fluid {
                spacing: 0.02,
                material: Material {
                    density: 800.0,
                    viscosity: 0.5,
                },
            },
        ],
        end_time: None,
    }
}

#[test]
fn parses_and_reads_valid_json() {
    assert_eq!(parse_json::<Scene>(GOOD, "scene.json").unwrap(), scene());
    let dir = TempDir::new("json_read");
    let path = dir.join("scene.json");
    fs::write(&path, GOOD).unwrap();
    assert_eq!(read_json::<Scene>(&path).unwrap(), scene());
}

/// Parses `text` from a file and from a string and checks both errors.
#[track_caller]
fn expect_error(
    text: &str,
    category: JsonErrorCategory,
    line: usize,
    json_path: &str,
    parts: &[&str],
) {
    let dir = TempDir::new("json_err");
    let path = dir.join("scene.json");
    fs::write(&path, text).unwrap();
    let from_file = read_json::<Scene>(&path).unwrap_err();
    let from_text = parse_json::<Scene>(text, "inline scene").unwrap_err();
    for (err, origin) in [
        (from_file, path.display().to_string()),
        (from_text, "inline scene".into()),
    ] {
        let IoError::Json {
            json_path: p,
            line: l,
            category: c,
            ..
        } = &err
        else {
            panic!("{err:?}");
        };
        assert_eq!(p, json_path, "{err}");
        assert_eq!(*l, line, "{err}");
        assert_eq!(*c, category, "{err}");
        let msg = err.to_string();
        assert_contains_all(&msg, &[&format!("{origin}:{line}:")]);
        if json_path == "." {
            assert_contains_all(&msg, &["at the top level"]);
        } else {
            assert_contains_all(&msg, &[&format!("at JSON path `{json_path}`")]);
        }
        assert_contains_all(&msg, parts);
        // The location is not repeated in serde_json's words.
        assert!(!msg.contains(" at line "), "{msg}");
    }
}

#[test]
fn unknown_field_names_the_path() {
    let text = GOOD.replace("\"viscosity\": 0.5", "\"viscosty\": 0.5");
    expect_error(
        &text,
        JsonErrorCategory::Data,
        5,
        "fluids[1].material.viscosty",
        &["unknown field `viscosty`, expected `density` or `viscosity`"],
    );
}

#[test]
fn wrong_type_names_the_path() {
    let text = GOOD.replace("\"viscosity\": 1e-3", "\"viscosity\": \"thick\"");
    expect_error(
        &text,
        JsonErrorCategory::Data,
        4,
        "fluids[0].material.viscosity",
        &["invalid type: string \"thick\", expected f64"],
    );
    let text = GOOD.replace("\"fluids\": [", "\"fluids\": 3, \"x\": [");
    expect_error(
        &text,
        JsonErrorCategory::Data,
        3,
        "fluids",
        &["invalid type: integer `3`, expected a sequence"],
    );
}

#[test]
fn missing_field_names_the_enclosing_object() {
    let text = GOOD.replace("\"density\": 800.0, ", "");
    expect_error(
        &text,
        JsonErrorCategory::Data,
        5,
        "fluids[1].material",
        &["missing field `density`"],
    );
    expect_error(
        "{ \"fluids\": [] }",
        JsonErrorCategory::Data,
        1,
        ".",
        &["missing field `name`"],
    );
}

#[test]
fn syntax_errors_name_line_and_column() {
    let text = GOOD.replace("\"spacing\": 0.02,", "\"spacing\": 0.02");
    expect_error(
        &text,
        JsonErrorCategory::Syntax,
        5,
        // The error comes where the next key should be: known object, unknown key.
        "fluids[1].?",
        &["expected `,` or `}`"],
    );
    let err = parse_json::<Scene>(&text, "scene.json")
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("scene.json:5:23: "), "{err}");

    expect_error(
        &GOOD[..GOOD.len() - 10],
        JsonErrorCategory::Eof,
        5,
        "fluids[1].material.?",
        &["EOF while parsing an object"],
    );
    expect_error(
        "",
        JsonErrorCategory::Eof,
        1,
        ".",
        &["EOF while parsing a value"],
    );
    expect_error(
        &format!("{GOOD} trailing"),
        JsonErrorCategory::Syntax,
        7,
        ".",
        &["trailing characters"],
    );
}

#[test]
fn invalid_utf8_in_a_file_is_a_json_error() {
    let dir = TempDir::new("json_utf8");
    let path = dir.join("latin1.json");
    fs::write(&path, b"{ \"name\": \"caf\xe9\", \"fluids\": [] }").unwrap();
    let err = read_json::<Scene>(&path).unwrap_err();
    assert!(matches!(err, IoError::Json { .. }), "{err:?}");
    assert_contains_all(
        &err.to_string(),
        &["latin1.json:1:", "name", "invalid unicode"],
    );
}

#[test]
fn missing_file_is_an_io_error() {
    let dir = TempDir::new("json_missing");
    let err = read_json::<Scene>(dir.join("nope.json")).unwrap_err();
    assert!(matches!(err, IoError::Io { .. }), "{err:?}");
    assert_contains_all(&err.to_string(), &["nope.json", "cannot read the file"]);
}

#[test]
fn writes_pretty_json_atomically() {
    let dir = TempDir::new("json_write");
    let path = dir.join("scene.json");
    fs::write(&path, "old content").unwrap();
    write_json_pretty(&path, &scene()).unwrap();
    assert_eq!(dir.entries(), ["scene.json"]);
    let text = fs::read_to_string(&path).unwrap();
    assert!(
        text.starts_with("{\n  \"name\": \"dam break\",\n"),
        "{text}"
    );
    assert!(text.ends_with("}\n"));
    assert_eq!(read_json::<Scene>(&path).unwrap(), scene());
}

#[test]
fn write_errors_name_the_file_and_path() {
    let dir = TempDir::new("json_write_err");
    // Non-string map keys cannot be written as JSON.
    let mut bad = BTreeMap::new();
    bad.insert("fluids", BTreeMap::from([((1, 2), 3.0)]));
    let err = write_json_pretty(dir.join("bad.json"), &bad).unwrap_err();
    assert!(matches!(err, IoError::Json { .. }), "{err:?}");
    assert_contains_all(
        &err.to_string(),
        &["bad.json", "key must be a string", "fluids"],
    );
    assert!(dir.entries().is_empty());

    let err = write_json_pretty(dir.join("missing/scene.json"), &scene()).unwrap_err();
    assert!(matches!(err, IoError::Io { .. }), "{err:?}");
    assert_contains_all(
        &err.to_string(),
        &["missing/scene.json", "cannot create the temporary file"],
    );
}
