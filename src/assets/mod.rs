//! Where `sim` finds its models, scenes, benchmark suites and shipped weights, and the named
//! file scenes: MJCF files under scenes/ that include the shared robot and table models.
use std::path::{Path, PathBuf};

pub mod embedded;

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

/// The project root holding models/, scenes/, benchmarks/ and weights/: `$GRASPSIM_ROOT`, else
/// the checkout this binary was built from (so edits there take effect), else — an installed
/// binary whose clone is gone — the copy built into the binary, unpacked once (see `embedded`).
pub fn asset_root() -> PathBuf {
    static ROOT: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    ROOT.get_or_init(|| {
        if let Ok(root) = std::env::var("GRASPSIM_ROOT") {
            return PathBuf::from(root);
        }
        let built = Path::new(env!("CARGO_MANIFEST_DIR"));
        if built.join("models/ur5_2f85.xml").is_file() {
            return built.to_path_buf();
        }
        let dir = embedded::unpack_dir();
        match embedded::unpack(&dir) {
            Ok(()) => dir,
            Err(e) => {
                eprintln!("warning: could not unpack the built-in models into {}: {e}; reading them from the current directory", dir.display());
                PathBuf::from(".")
            }
        }
    })
    .clone()
}

/// The shipped weights, `weights/` under the asset root: where `--grasp NET` finds NET.bpk
/// unless told otherwise.
pub fn shipped_weights() -> PathBuf {
    asset_root().join("weights")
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

