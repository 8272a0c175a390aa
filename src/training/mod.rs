//! Training the grasp nets on grasp datasets, checkpointed and resumable, and their evaluation
//! with the rectangle metric.
pub mod average;
pub mod batch;
pub mod checkpoint;
pub mod eval;
pub mod objective;
pub mod run;
pub mod schedule;

use std::path::{Path, PathBuf};

pub use run::{train, TrainSpec};

#[derive(Debug, thiserror::Error)]
pub enum TrainError {
    #[error(transparent)]
    Data(#[from] crate::dataset::DataError),
    #[error(transparent)]
    Net(#[from] crate::nets::NetError),
    #[error("{path}: {msg}")]
    File { path: PathBuf, msg: String },
    #[error("{0}")]
    Invalid(String),
}

impl TrainError {
    pub fn file(path: &Path, msg: impl std::fmt::Display) -> TrainError {
        TrainError::File { path: path.to_path_buf(), msg: msg.to_string() }
    }
}
