//! Named scenes: MJCF files under scenes/ that include the shared robot and table models.
use std::path::{Path, PathBuf};

use crate::mujoco::{MjError, Model};

/// Scenes shipped as MJCF files in scenes/.
pub const FILE_SCENES: &[(&str, &str)] = &[
    ("empty", "robot and table"),
    ("bar", "robot, table and a 2 x 10 x 150 mm steel bar under the wrist camera"),
    ("drop-bin", "robot, table and the drop bin (models/bin.xml), no tools"),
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

/// A warning when the current directory lies in a graspsim checkout other than the one this
/// binary reads its models and scenes from: the physics would then come from files the user
/// is not looking at (a binary built in another worktree, say, sharing the target directory).
pub fn other_checkout_warning() -> Option<String> {
    if std::env::var_os("GRASPSIM_ROOT").is_some() {
        return None;
    }
    let cwd = std::env::current_dir().ok()?;
    let here = cwd.ancestors().find(|d| d.join("models/ur5_2f85.xml").is_file() && d.join("scenes").is_dir())?;
    let root = asset_root();
    let same = match (here.canonicalize(), root.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => true,
    };
    (!same).then(|| {
        format!(
            "warning: this sim reads models/ and scenes/ from {} (where it was built), not from {}; rebuild here or set GRASPSIM_ROOT",
            root.display(),
            here.display()
        )
    })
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
