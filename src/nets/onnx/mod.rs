//! ONNX in and out: any GG-CNN-shaped ONNX model as a grasp source (`--grasp onnx:FILE`), and
//! our nets exported as ONNX (`sim nets --export NET --out FILE.onnx`).

pub mod export;
pub mod graph;
pub mod runtime;

pub use export::to_onnx;
pub use runtime::OnnxNet;

/// The `--grasp` prefix that names an ONNX file.
pub const PREFIX: &str = "onnx:";

/// The file a `--grasp onnx:FILE` names, if it is one.
pub fn file_of(grasp: &str) -> Option<&std::path::Path> {
    grasp.strip_prefix(PREFIX).map(std::path::Path::new)
}
