//! Finding the scene a command line names: a JSON file or a built-in scene.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use sph_sim::Scene;
use sph_sim::scene::Boundary;
use sph_sim::scenes;

/// A scene and where it came from.
pub struct Loaded {
    /// The scene as read (before command-line overrides).
    pub scene: Scene,
    /// Names the source in errors: the file path, or `built-in scene NAME`.
    pub origin: String,
}

/// Comma-separated names of the built-in scenes.
pub fn builtin_names() -> String {
    scenes::BUILTIN
        .iter()
        .map(|(name, _)| *name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// The built-in scene `name`, or an error listing the built-in scenes.
pub fn builtin(name: &str) -> Result<Scene> {
    scenes::builtin(name).with_context(|| {
        format!(
            "unknown built-in scene `{name}`; the built-in scenes are {} (see `sph scenes`)",
            builtin_names()
        )
    })
}

/// Whether `arg` is written like a path rather than a scene name.
fn looks_like_path(arg: &str) -> bool {
    arg.contains('/')
        || arg.contains(std::path::MAIN_SEPARATOR)
        || Path::new(arg)
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"))
}

/// Loads the scene `arg` names: an existing file, else a built-in scene, else (when `arg` is
/// written like a path) a file that is missing; `None` is the default built-in scene.
pub fn scene(arg: Option<&str>) -> Result<Loaded> {
    let Some(arg) = arg else {
        return Ok(Loaded {
            scene: builtin(scenes::DEFAULT)?,
            origin: format!("built-in scene {}", scenes::DEFAULT),
        });
    };
    let path = Path::new(arg);
    if path.is_file() {
        return from_file(path);
    }
    if path.is_dir() {
        bail!("{arg}: is a folder, not a scene file");
    }
    if let Some(scene) = scenes::builtin(arg) {
        return Ok(Loaded {
            scene,
            origin: format!("built-in scene {arg}"),
        });
    }
    if looks_like_path(arg) {
        bail!("{arg}: scene file not found");
    }
    bail!(
        "unknown scene `{arg}`: there is no such file, and it is not one of the built-in scenes \
         {} (see `sph scenes`)",
        builtin_names()
    )
}

/// Reads a scene file. Relative mesh paths, which [`Scene::from_file`] resolves against the
/// file's folder, are made absolute, so that the `scene.json` written into the output folder
/// runs again from there.
fn from_file(path: &Path) -> Result<Loaded> {
    let origin = path.display().to_string();
    let mut scene = Scene::from_file(path).map_err(|e| {
        // I/O errors already name the file in their reason; leave out the JSON path `.`.
        if e.path == "." && e.reason.starts_with(&origin) {
            anyhow::anyhow!(e.reason)
        } else {
            anyhow::Error::new(e)
        }
    })?;
    for b in &mut scene.boundaries {
        if let Boundary::Mesh { path: mesh, .. } = b {
            let absolute: PathBuf = std::path::absolute(mesh.as_str())
                .with_context(|| format!("{origin}: cannot resolve the mesh path `{mesh}`"))?;
            *mesh = absolute.display().to_string();
        }
    }
    Ok(Loaded { scene, origin })
}
