//! Net registry: name → configuration → constructor, parameter count and MACs.

use std::sync::Arc;

use burn::module::Module;
use burn::tensor::{Device, Tensor};
use serde::{Deserialize, Serialize};

use super::ggcnn::GgCnn;
use super::ggcnn2::GgCnn2;
use super::grconvnet::GrConvNet;
use super::hggcnn::{HggCnn, HggConfig};
use super::frozen::Frozen;
use super::init::Init;
use super::regressor::Regressor;
use super::input::Input;
use super::NetError;

/// Input side length every net is specified and measured at.
pub const INPUT_SIZE: usize = 300;

/// The grasp net the project ships as its default: the most accurate shipped net
/// (weights/README.md) and the fastest on one core (docs/networks.md); `make run` uses it.
pub const DEFAULT_NET: &str = SHIPPED_HGGCNN;

/// The HGG-CNN configuration the project ships (the full net is too slow for a 50 Hz loop on CPU).
pub const SHIPPED_HGGCNN: &str = "hggcnn-s";

/// Configuration of one architecture; stored in weight files.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "arch", rename_all = "lowercase")]
pub enum NetConfig {
    Ggcnn,
    Ggcnn2,
    Hggcnn(HggConfig),
    Grconvnet,
    Regressor,
}

/// Every registered net, in listing order.
pub fn names() -> Vec<&'static str> {
    vec![
        "ggcnn",
        "ggcnn2",
        "hggcnn",
        "hggcnn-m",
        "hggcnn-s",
        "inception-ggcnn",
        "dense-ggcnn",
        "hggcnn-nose",
        "grconvnet",
        "regressor",
    ]
}

pub fn config(name: &str) -> Result<NetConfig, NetError> {
    let full = HggConfig::full();
    Ok(match name {
        "ggcnn" => NetConfig::Ggcnn,
        "ggcnn2" => NetConfig::Ggcnn2,
        "hggcnn" => NetConfig::Hggcnn(full),
        "hggcnn-m" => NetConfig::Hggcnn(full.with_width(0.5)),
        "hggcnn-s" => NetConfig::Hggcnn(full.with_width(0.25)),
        "inception-ggcnn" => NetConfig::Hggcnn(HggConfig { dense: false, se: false, ..full }),
        "dense-ggcnn" => NetConfig::Hggcnn(HggConfig { inception: false, se: false, ..full }),
        "hggcnn-nose" => NetConfig::Hggcnn(HggConfig { se: false, ..full }),
        "grconvnet" => NetConfig::Grconvnet,
        "regressor" => NetConfig::Regressor,
        _ => return Err(NetError::UnknownNet(name.to_string(), names().join(", "))),
    })
}

/// Any of the registered architectures.
#[derive(Module, Debug)]
pub enum AnyNet {
    Ggcnn(GgCnn),
    Ggcnn2(GgCnn2),
    Hggcnn(HggCnn),
    GrConvNet(GrConvNet),
    Regressor(Regressor),
}

impl AnyNet {
    pub fn from_config(cfg: &NetConfig, input: Input, device: &Device, seed: u64) -> Self {
        let mut init = Init::new(seed, device);
        let cin = input.channels();
        match cfg {
            NetConfig::Ggcnn => AnyNet::Ggcnn(GgCnn::new(&mut init, cin)),
            NetConfig::Ggcnn2 => AnyNet::Ggcnn2(GgCnn2::new(&mut init, cin)),
            NetConfig::Hggcnn(c) => AnyNet::Hggcnn(HggCnn::new(&mut init, c, cin)),
            NetConfig::Grconvnet => AnyNet::GrConvNet(GrConvNet::new(&mut init, cin)),
            NetConfig::Regressor => AnyNet::Regressor(Regressor::new(&mut init, cin)),
        }
    }

    /// `[n, c, h, w]` input planes (`Input::channels`) → `[n, 4, h, w]`: quality, cos 2φ,
    /// sin 2φ, width/150.
    pub fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        match self {
            AnyNet::Ggcnn(m) => m.forward(x),
            AnyNet::Ggcnn2(m) => m.forward(x),
            AnyNet::Hggcnn(m) => m.forward(x),
            AnyNet::GrConvNet(m) => m.forward(x),
            AnyNet::Regressor(m) => m.forward(x),
        }
    }

    /// The encoder's output: the bottleneck the training penalties act on.
    pub fn encode(&self, x: Tensor<4>) -> Tensor<4> {
        match self {
            AnyNet::Ggcnn(m) => m.encode(x),
            AnyNet::Ggcnn2(m) => m.encode(x),
            AnyNet::Hggcnn(m) => m.encode(x),
            AnyNet::GrConvNet(m) => m.encode(x),
            AnyNet::Regressor(m) => m.encode(x),
        }
    }

    /// The decoder and heads, from a bottleneck `encode` made.
    pub fn decode(&self, code: Tensor<4>) -> Tensor<4> {
        match self {
            AnyNet::Ggcnn(m) => m.decode(code),
            AnyNet::Ggcnn2(m) => m.decode(code),
            AnyNet::Hggcnn(m) => m.decode(code),
            AnyNet::GrConvNet(m) => m.decode(code),
            AnyNet::Regressor(m) => m.decode(code),
        }
    }

    pub fn macs(&self, h: usize, w: usize) -> u64 {
        match self {
            AnyNet::Ggcnn(m) => m.macs(h, w),
            AnyNet::Ggcnn2(m) => m.macs(h, w),
            AnyNet::Hggcnn(m) => m.macs(h, w),
            AnyNet::GrConvNet(m) => m.macs(h, w),
            AnyNet::Regressor(m) => m.macs(h, w),
        }
    }
}

/// A named, configured, initialised net.
pub struct Net {
    pub name: String,
    pub config: NetConfig,
    pub input: Input,
    pub model: AnyNet,
    /// The sensor(s) its training images came from (`ideal`, `d435`, … or `external` for
    /// datasets not made by graspsim), as its weight file records; None when unknown.
    pub trained_on: Option<String>,
    /// The kernels its forward pass runs (`Kernels::Fast` unless chosen otherwise).
    pub kernels: super::Kernels,
    /// Set by [`Net::freeze`]: what its layers derive from their weights, kept between passes.
    frozen: Option<Arc<Frozen>>,
}

impl Net {
    pub fn new(name: &str, config: NetConfig, input: Input, model: AnyNet, trained_on: Option<String>) -> Self {
        Net { name: name.to_string(), config, input, model, trained_on, kernels: Default::default(), frozen: None }
    }

    /// The forward pass, with this net's kernels.
    pub fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        self.kernels.run(|| match &self.frozen {
            Some(frozen) => frozen.run(|| self.model.forward(x)),
            None => self.model.forward(x),
        })
    }

    /// From here on its weights do not change: the operands its layers derive from them (batch
    /// norm folded in, the GEMM's weight layout) are made on the first pass and kept (see
    /// `frozen.rs`). For inference only: a net that is trained further must not be frozen.
    pub fn freeze(mut self) -> Self {
        self.frozen = Some(Default::default());
        self
    }

    /// The operands it keeps, if frozen.
    pub fn frozen(&self) -> Option<&Frozen> {
        self.frozen.as_deref()
    }
}

/// Builds the named net for depth input with seeded random weights on `device`.
pub fn build(name: &str, device: &Device, seed: u64) -> Result<Net, NetError> {
    build_for(name, Input::Depth, device, seed)
}

/// Builds the named net for `input` with seeded random weights on `device`.
pub fn build_for(name: &str, input: Input, device: &Device, seed: u64) -> Result<Net, NetError> {
    let config = config(name)?;
    let model = AnyNet::from_config(&config, input, device, seed);
    Ok(Net::new(name, config, input, model, None))
}

/// One row of `sim nets`.
#[derive(Clone, Debug, Serialize)]
pub struct NetInfo {
    pub name: String,
    pub params: usize,
    pub macs: u64,
}

pub fn info(name: &str, device: &Device) -> Result<NetInfo, NetError> {
    let net = build(name, device, 0)?;
    Ok(NetInfo {
        name: name.to_string(),
        params: trainable_params(&net.model),
        macs: net.model.macs(INPUT_SIZE, INPUT_SIZE),
    })
}

/// Trainable parameters, counted as PyTorch's `parameters()` does: BatchNorm's running mean and
/// variance are buffers, not parameters (Burn's `num_params` counts them too).
pub fn trainable_params<M: Module>(m: &M) -> usize {
    struct Counter {
        path: Vec<String>,
        n: usize,
    }
    impl burn::module::ModuleVisitor for Counter {
        fn enter_module(&mut self, name: &str, _container: &str) {
            self.path.push(name.to_string());
        }
        fn exit_module(&mut self, _name: &str, _container: &str) {
            self.path.pop();
        }
        fn visit_float<const D: usize>(&mut self, p: &burn::module::Param<Tensor<D>>) {
            if !self.path.last().is_some_and(|n| n.starts_with("running_")) {
                self.n += p.lazy_shape().num_elements();
            }
        }
    }
    let mut c = Counter { path: Vec::new(), n: 0 };
    m.visit(&mut c);
    c.n
}
