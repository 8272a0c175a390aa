//! What can go wrong building, settling, saving or loading a scene.
use std::path::Path;

use crate::mujoco::MjError;
use crate::tools::Split;

#[derive(Debug, thiserror::Error)]
pub enum ScenesError {
    #[error("--objects {0}: must be {1}..={2}")]
    Objects(usize, usize, usize),
    #[error("unknown tool '{0}' (see sim tools list)")]
    UnknownTool(String),
    #[error("--tool {0} is a {1} tool, but --split {2} was asked for")]
    SplitMismatch(String, Split, Split),
    #[error("the {0} split has no tools (see sim tools list)")]
    EmptySplit(Split),
    #[error("unknown scene '{0}' (known: {1})")]
    UnknownScene(String, String),
    #[error("{path}: {why}")]
    File { path: String, why: String },
    #[error("only a generated scene (single, clutter, bin, graded) can be settled or saved")]
    NotGenerated,
    #[error("scene did not settle within {0} s")]
    NotSettled(f64),
    #[error(transparent)]
    Mujoco(#[from] MjError),
    #[error(transparent)]
    Arm(#[from] crate::robot::arm::ArmError),
    #[error("{0}")]
    ArmScene(String),
}

impl From<crate::assets::SceneError> for ScenesError {
    fn from(e: crate::assets::SceneError) -> Self {
        match e {
            crate::assets::SceneError::Unknown(n, k) => ScenesError::UnknownScene(n, format!("single, clutter, bin, graded, {k}")),
            crate::assets::SceneError::Mujoco(e) => ScenesError::Mujoco(e),
        }
    }
}

pub(super) fn file_err(path: &Path, why: impl std::fmt::Display) -> ScenesError {
    ScenesError::File { path: path.display().to_string(), why: why.to_string().replace('\n', " ") }
}
