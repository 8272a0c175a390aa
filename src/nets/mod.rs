//! Grasp networks on Burn: GG-CNN, GG-CNN2, HGG-CNN and its ablations, GR-ConvNet, the
//! single-grasp regressor, their pre- and post-processing, weights, and the fast convolution
//! paths they run on.

pub mod backend;
pub mod cli;
pub mod direct;
pub mod frozen;
pub mod error;
pub mod ggcnn;
pub mod ggcnn2;
pub mod grconvnet;
pub mod hggcnn;
pub mod host;
mod host_train;
pub mod init;
pub mod input;
pub mod kernels;
pub mod layers;
pub mod ops;
mod pool;
pub mod registry;
pub mod regressor;
pub mod views;
pub mod winograd;

pub use backend::Backend;
pub use error::NetError;
pub use input::Input;
pub use kernels::Kernels;
pub use registry::{build, AnyNet, Net, NetConfig, DEFAULT_NET, INPUT_SIZE};
pub mod postprocess;
pub mod preprocess;
pub mod source;
pub mod weights;

pub use postprocess::{GraspCandidate, GraspMaps, PeakParams};
pub use source::NetGraspSource;
pub mod import;
pub mod onnx;
pub mod train;
mod trainable;
