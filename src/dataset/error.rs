//! Errors reading or writing grasp datasets: each names the file, and the line where one applies.
use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum DataError {
    #[error("{path}:{line}: {msg}")]
    Line { path: PathBuf, line: usize, msg: String },
    #[error("{path}: {msg}")]
    File { path: PathBuf, msg: String },
    #[error("{0}")]
    Other(String),
}

pub fn file_err(path: &Path, msg: impl std::fmt::Display) -> DataError {
    DataError::File { path: path.to_path_buf(), msg: msg.to_string() }
}

pub fn line_err(path: &Path, line: usize, msg: impl Into<String>) -> DataError {
    DataError::Line { path: path.to_path_buf(), line, msg: msg.into() }
}
