//! Named scenes: MJCF files under scenes/ that include the shared robot and table models.
use std::path::{Path, PathBuf};

use crate::mujoco::{MjError, Model};

/// Scenes shipped as MJCF files in scenes/.
pub const FILE_SCENES: &[(&str, &str)] = &[
    ("empty", "robot and table"),
    ("bar", "robot, table and a 2 x 10 x 150 mm steel bar under the wrist camera"),
    ("bin", "robot, table and the drop bin (models/bin.xml), no tools"),
];

#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("unknown scene '{0}' (known: {1})")]
    Unknown(String, String),
    #[error(transparent)]
    Mujoco(#[from] MjError),
}

/// The project root holding models/ and scenes/: $GRASPSIM_ROOT, else the crate directory
/// this binary was built from, else the current directory.
pub fn asset_root() -> PathBuf {
    if let Ok(root) = std::env::var("GRASPSIM_ROOT") {
        return PathBuf::from(root);
    }
    let built = Path::new(env!("CARGO_MANIFEST_DIR"));
    if built.join("models").is_dir() {
        built.to_path_buf()
    } else {
        PathBuf::from(".")
    }
}

pub fn scene_names() -> Vec<&'static str> {
    FILE_SCENES.iter().map(|(n, _)| *n).collect()
}

/// Path of a file scene.
pub fn scene_path(name: &str) -> Result<PathBuf, SceneError> {
    if !FILE_SCENES.iter().any(|(n, _)| *n == name) {
        return Err(SceneError::Unknown(name.into(), scene_names().join(", ")));
    }
    Ok(asset_root().join("scenes").join(format!("{name}.xml")))
}

pub fn load_scene(name: &str) -> Result<Model, SceneError> {
    Ok(Model::from_file(scene_path(name)?)?)
}
