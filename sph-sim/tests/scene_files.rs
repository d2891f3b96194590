//! The files of `scenes/` are the built-in scenes: one `<name>.json` per entry of
//! `scenes::BUILTIN`, with the text `sph scene NAME` prints, and each loads and validates.

use std::collections::BTreeSet;
use std::path::PathBuf;

use sph_sim::{Scene, scenes};

const REGENERATE: &str = "run `cargo xtask export-scenes`";

fn scenes_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes")
}

#[test]
fn every_builtin_scene_has_an_equal_file() {
    for (name, _) in scenes::BUILTIN {
        let path = scenes_dir().join(format!("{name}.json"));
        let text = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("cannot read {} ({e}): {REGENERATE}", path.display()));
        let scene = scenes::builtin(name).expect("a listed scene is defined");
        assert!(
            text == format!("{}\n", scene.to_json()),
            "{} differs from `sph scene {name}`: {REGENERATE}",
            path.display()
        );
    }
}

#[test]
fn every_file_is_a_builtin_scene() {
    let names: BTreeSet<String> = scenes::BUILTIN
        .iter()
        .map(|(name, _)| format!("{name}.json"))
        .collect();
    let entries = std::fs::read_dir(scenes_dir()).expect("the scenes folder");
    for entry in entries {
        let path = entry.expect("a folder entry").path();
        if path.extension().is_some_and(|e| e == "json") {
            let file = path.file_name().unwrap().to_string_lossy().to_string();
            assert!(
                names.contains(&file),
                "{} is no built-in scene: {REGENERATE}",
                path.display()
            );
        }
    }
}

#[test]
fn every_file_loads_and_validates() {
    for (name, _) in scenes::BUILTIN {
        let path = scenes_dir().join(format!("{name}.json"));
        let scene = Scene::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
        scene
            .validate(&path.display().to_string())
            .unwrap_or_else(|e| panic!("{e}"));
        // Exactly the built-in scene, to the last bit of every number.
        assert!(
            Some(&scene) == scenes::builtin(name).as_ref(),
            "{} loads as another scene than `{name}`",
            path.display()
        );
    }
}

/// The comparison is strict: a changed value or a missing field is a difference.
#[test]
fn a_changed_scene_differs_from_its_file() {
    let scene = scenes::builtin(scenes::DEFAULT).unwrap();
    let text = std::fs::read_to_string(scenes_dir().join(format!("{}.json", scenes::DEFAULT)))
        .expect("the default scene's file");
    let mut changed = scene.clone();
    changed.end_time *= 2.0;
    assert_ne!(text, format!("{}\n", changed.to_json()));
    let mut invalid = scene;
    invalid.fps = 0.0;
    let e = invalid.validate("dam-break.json").unwrap_err();
    assert_eq!(e.path, "fps");
}
