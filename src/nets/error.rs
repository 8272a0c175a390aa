//! Errors of the grasp-network part.

use std::path::PathBuf;

/// Everything that can go wrong building, loading or running a grasp network.
#[derive(Debug, thiserror::Error)]
pub enum NetError {
    #[error("unknown net '{0}' (known: {1})")]
    UnknownNet(String, String),
    #[error("backend '{0}' is not available in this build: {1}")]
    BackendUnavailable(String, String),
    #[error("unknown backend '{0}' (expected cpu or wgpu)")]
    UnknownBackend(String),
    #[error("weights file {path}: {msg}")]
    Weights { path: PathBuf, msg: String },
    #[error("weights file {path}: made for net '{found}', but net '{expected}' was asked for")]
    WrongNet {
        path: PathBuf,
        expected: String,
        found: String,
    },
    #[error("weights file {path}: tensor '{tensor}' has shape {found:?}, net expects {expected:?}")]
    ShapeMismatch {
        path: PathBuf,
        tensor: String,
        expected: Vec<usize>,
        found: Vec<usize>,
    },
    #[error("depth image has {found} values, expected {expected} ({side}x{side})")]
    InputSize {
        found: usize,
        expected: usize,
        side: usize,
    },
    #[error("net '{net}' takes {input} input, but no colour image came with the depth")]
    NoColour { net: String, input: super::Input },
    #[error("I/O error on {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("tensor readback failed: {0}")]
    Readback(String),
    /// An ONNX net's load or run failed (the message names the file).
    #[error("{0}")]
    Onnx(String),
}
