//! HGG-CNN (Hybrid Generative Grasping CNN) and its ablations, after the paper's text:
//! normalised input → Inception block → norm → Dense block → norm → SE layer → norm →
//! four transposed convolutions → the GG-CNN heads, 8,806,986 parameters.
//!
//! # Choices the paper leaves open (and why)
//! * Normalisation = BatchNorm2d (affine: 2 parameters per channel, running stats are buffers).
//! * Inception block on the 1-channel input, four branches of `b = 32` channels each: 1×1, 3×3
//!   and 5×5 convs and a 3×3 max-pool followed by a 1×1 projection (GoogLeNet), ReLU after each
//!   conv; every branch has stride 3 (GG-CNN's first downsampling), so the block yields
//!   100×100×128 — the "upper layer of 100×100×128" the paper mentions.
//! * Between Inception and Dense block a parameter-free 4×4/4 max-pool brings 100×100 to
//!   25×25, GG-CNN's bottleneck resolution (a dense block at 100×100 would cost ~100 GMAC).
//! * Dense block: `L = 16` layers of growth `k = 72`, each BN → ReLU → 3×3 conv → dropout(0.2)
//!   on the concatenation of the block input and all earlier outputs; output 128 + 16·72 = 1280.
//! * SE layer: global average pool → FC 1280→80 (reduction 16) → ReLU → FC 80→1280 → sigmoid →
//!   channel scaling. A BatchNorm before and after it, as the paper's figure describes.
//! * Four transposed convs mirror GG-CNN's decoder with one stride-1 layer first to reduce the
//!   channel count: 3×3/1 1280→128 (25), 3×3/2 128→64 (50), 5×5/2 64→32 (100),
//!   9×9/3 32→16 (301), ReLU after each; then four 2×2 heads → 300×300.
//!
//! # Parameter count (width 1.0)
//! ```text
//! BN(1)                                  2
//! Inception 32·(1+1) + 32·(9+1) + 32·(25+1) + 32·(1+1)       1,280
//! BN(128)                              256
//! Dense Σ_{i<16} [2·c_i + 9·72·c_i + 72], c_i = 128+72i   6,948,352
//! BN(1280)                           2,560
//! SE 1280·80+80 + 80·1280+1280     206,160
//! BN(1280)                           2,560
//! convT 1280·128·9+128           1,474,688
//! convT 128·64·9+64                 73,792
//! convT 64·32·25+32                 51,232
//! convT 32·16·81+16                 41,488
//! heads 4·(16·4+1)                     260
//! total                          8,802,630   (paper: 8,806,986; −0.05 %)
//! ```
//! The width multiplier scales every channel count (`b`, `k`, decoder widths; at least 4);
//! depth and kernel sizes stay. Ablations drop blocks: `inception-ggcnn` (no Dense, no SE),
//! `dense-ggcnn` (Inception replaced by GG-CNN's 9×9/3 conv to the same 4·b channels, no SE),
//! `hggcnn-nose` (no SE; the two norms around it collapse to one).

use burn::module::Module;
use burn::nn::{BatchNorm, BatchNormConfig, Dropout, DropoutConfig};
use burn::tensor::activation::{relu, sigmoid};
use burn::tensor::Tensor;
use serde::{Deserialize, Serialize};

use super::init::Init;
use super::layers::{chain_macs, convt_then_heads, Conv, ConvT, Fc};
use super::{frozen, host, ops, winograd};

/// Configuration of HGG-CNN and its ablations (stored in weight files).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HggConfig {
    pub width: f32,
    pub inception: bool,
    pub dense: bool,
    pub se: bool,
    pub branch: usize,
    pub growth: usize,
    pub layers: usize,
    pub se_reduction: usize,
    pub dropout: f64,
    pub decoder: [usize; 4],
}

impl HggConfig {
    /// The paper's full network.
    pub fn full() -> Self {
        Self {
            width: 1.0,
            inception: true,
            dense: true,
            se: true,
            branch: 32,
            growth: 72,
            layers: 16,
            se_reduction: 16,
            dropout: 0.2,
            decoder: [128, 64, 32, 16],
        }
    }

    pub fn with_width(mut self, width: f32) -> Self {
        self.width = width;
        self
    }

    fn ch(&self, c: usize) -> usize {
        ((c as f32 * self.width).round() as usize).max(4)
    }
}

#[derive(Module, Debug)]
pub struct Inception {
    pub b1: Conv,
    pub b3: Conv,
    pub b5: Conv,
    pub bp: Conv,
}

impl Inception {
    /// The three convolution branches share stride 3 and their centre taps (paddings 0, 1, 2),
    /// so they run as one 5×5 conv whose kernel holds the 1×1 and 3×3 kernels zero-padded:
    /// one column matrix and one GEMM instead of three.
    fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        let p = ops::max_pool2d(x.clone(), 3, 3, 1);
        let k = self.b5.weight.dims()[2];
        let embed = |c: &Conv| {
            let m = (k - c.weight.dims()[2]) / 2;
            c.weight.val().pad([(m, m), (m, m)], burn::tensor::ops::PadMode::Constant(0.0))
        };
        let w = Tensor::cat(vec![embed(&self.b1), embed(&self.b3), self.b5.weight.val()], 0);
        let b = Tensor::cat(vec![self.b1.bias.val(), self.b3.bias.val(), self.b5.bias.val()], 0);
        let spec = ops::ConvSpec { stride: self.b5.stride, padding: self.b5.padding, dilation: 1, relu: true };
        Tensor::cat(vec![ops::conv2d(x, w, b, spec), self.bp.forward(p, true)], 1)
    }

    fn macs(&self, h: usize, w: usize) -> u64 {
        self.b1.macs(h, w) + self.b3.macs(h, w) + self.b5.macs(h, w) + self.bp.macs(h.div_ceil(3), w.div_ceil(3))
    }
}

#[derive(Module, Debug)]
pub struct DenseLayer {
    pub norm: BatchNorm,
    pub conv: Conv,
    pub drop: Dropout,
}

#[derive(Module, Debug)]
pub struct SeLayer {
    pub fc1: Fc,
    pub fc2: Fc,
}

impl SeLayer {
    pub fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        let [n, c, h, w] = x.dims();
        let s = x.clone().reshape([n, c, h * w]).mean_dim(2).reshape([n, c]);
        let s = sigmoid(self.fc2.forward(relu(self.fc1.forward(s))));
        x * s.reshape([n, c, 1, 1])
    }
}

#[derive(Module, Debug)]
pub struct HggCnn {
    pub norm0: BatchNorm,
    pub inception: Option<Inception>,
    pub stem: Option<Conv>,
    pub norm1: BatchNorm,
    pub dense: Vec<DenseLayer>,
    pub norm2: BatchNorm,
    pub se: Option<SeLayer>,
    pub norm3: Option<BatchNorm>,
    pub convt1: ConvT,
    pub convt2: ConvT,
    pub convt3: ConvT,
    pub convt4: ConvT,
    pub pos_output: Conv,
    pub cos_output: Conv,
    pub sin_output: Conv,
    pub width_output: Conv,
}

fn bn(init: &Init, c: usize) -> BatchNorm {
    BatchNormConfig::new(c).init(init.device())
}

impl HggCnn {
    /// With `cin` input planes (1 for depth, as in the paper).
    pub fn new(init: &mut Init, cfg: &HggConfig, cin: usize) -> Self {
        let b = cfg.ch(cfg.branch);
        let c0 = 4 * b;
        let (inception, stem) = if cfg.inception {
            let inc = Inception {
                b1: Conv::new(init, cin, b, 1, 3, 0),
                b3: Conv::new(init, cin, b, 3, 3, 1),
                b5: Conv::new(init, cin, b, 5, 3, 2),
                bp: Conv::new(init, cin, b, 1, 1, 0),
            };
            (Some(inc), None)
        } else {
            (None, Some(Conv::new(init, cin, c0, 9, 3, 3)))
        };
        let mut dense = Vec::new();
        let mut c = c0;
        if cfg.dense {
            let k = cfg.ch(cfg.growth);
            for _ in 0..cfg.layers {
                dense.push(DenseLayer {
                    norm: bn(init, c),
                    conv: Conv::new(init, c, k, 3, 1, 1),
                    drop: DropoutConfig::new(cfg.dropout).init(),
                });
                c += k;
            }
        }
        let (se, norm3) = if cfg.se {
            let h = (c / cfg.se_reduction).max(1);
            (Some(SeLayer { fc1: Fc::new(init, c, h), fc2: Fc::new(init, h, c) }), Some(bn(init, c)))
        } else {
            (None, None)
        };
        let d = cfg.decoder.map(|x| cfg.ch(x));
        Self {
            norm0: bn(init, cin),
            inception,
            stem,
            norm1: bn(init, c0),
            dense,
            norm2: bn(init, c),
            se,
            norm3,
            convt1: ConvT::new(init, c, d[0], 3, 1, 1, 0),
            convt2: ConvT::new(init, d[0], d[1], 3, 2, 1, 1),
            convt3: ConvT::new(init, d[1], d[2], 5, 2, 2, 1),
            convt4: ConvT::new(init, d[2], d[3], 9, 3, 3, 1),
            pos_output: Conv::new(init, d[3], 1, 2, 1, 0),
            cos_output: Conv::new(init, d[3], 1, 2, 1, 0),
            sin_output: Conv::new(init, d[3], 1, 2, 1, 0),
            width_output: Conv::new(init, d[3], 1, 2, 1, 0),
        }
    }

    pub fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        self.decode(self.encode(x))
    }

    /// Everything before the transposed convolutions (the bottleneck, a quarter of the input size).
    pub fn encode(&self, x: Tensor<4>) -> Tensor<4> {
        let x = ops::batch_norm(&self.norm0, x, false);
        let x = match (&self.inception, &self.stem) {
            (Some(inc), _) => inc.forward(x),
            (None, Some(stem)) => stem.forward(x, true),
            (None, None) => x,
        };
        let x = ops::batch_norm(&self.norm1, x, false);
        let mut x = ops::max_pool2d(x, 4, 4, 0);
        if host::enabled(&x.device()) {
            x = self.dense_host(x);
        } else {
            for layer in &self.dense {
                let y = layer.conv.forward(ops::batch_norm(&layer.norm, x.clone(), true), false);
                let y = layer.drop.forward(y);
                x = Tensor::cat(vec![x, y], 1);
            }
        }
        let mut x = ops::batch_norm(&self.norm2, x, false);
        if let (Some(se), Some(norm3)) = (&self.se, &self.norm3) {
            x = ops::batch_norm(norm3, se.forward(x), false);
        }
        x
    }

    /// The dense block at inference on the CPU: one growing host buffer, each layer's 3×3 conv as
    /// a per-tap GEMM whose shifted sum lands after the channels it read (dropout is the identity).
    fn dense_host(&self, x: Tensor<4>) -> Tensor<4> {
        let total = x.dims()[1] + self.dense.iter().map(|l| l.conv.weight.dims()[0]).sum::<usize>();
        let mut buf = host::DenseBuffer::new(x, total);
        for layer in &self.dense {
            let a = buf.normalised(&layer.norm);
            let [co, c, kh, kw] = layer.conv.weight.dims();
            if winograd::takes(c, co, kh, 1, 1, a.dims()[2] * a.dims()[3]) {
                let (weight, bias) = (&layer.conv.weight, &layer.conv.bias);
                let wt = frozen::layer(weight.id, || {
                    frozen::derive("winograd", weight.dims(), || winograd::Weights::new(weight.val(), bias.val()))
                });
                buf.append_winograd(a, &wt);
                continue;
            }
            let [n, _, h, w] = a.dims();
            let wt = layer.conv.weight.val().permute([2, 3, 0, 1]).reshape([1, kh * kw * co, c]);
            let y = wt.matmul(a.reshape([n, c, h * w])).reshape([n, kh * kw * co, h, w]);
            buf.append_shifted(y, [kh, kw], co, layer.conv.bias.val());
        }
        buf.into_tensor()
    }

    pub fn decode(&self, x: Tensor<4>) -> Tensor<4> {
        let x = self.convt1.forward(x, true);
        let x = self.convt2.forward(x, true);
        let x = self.convt3.forward(x, true);
        convt_then_heads(&self.convt4, &[&self.pos_output, &self.cos_output, &self.sin_output, &self.width_output], x)
    }

    pub fn macs(&self, h: usize, w: usize) -> u64 {
        let mut m = 0;
        let (h1, w1) = match (&self.inception, &self.stem) {
            (Some(inc), _) => {
                m += inc.macs(h, w);
                (inc.b1.out_size(h), inc.b1.out_size(w))
            }
            (None, Some(stem)) => {
                m += stem.macs(h, w);
                (stem.out_size(h), stem.out_size(w))
            }
            _ => (h, w),
        };
        let (h2, w2) = (h1 / 4, w1 / 4);
        for layer in &self.dense {
            m += layer.conv.macs(h2, w2);
        }
        if let Some(se) = &self.se {
            m += (se.fc1.weight.lazy_shape().num_elements() + se.fc2.weight.lazy_shape().num_elements()) as u64;
        }
        let mut size = [h2, w2];
        m += chain_macs(&[&self.convt1, &self.convt2, &self.convt3, &self.convt4], &mut size);
        m + 4 * self.pos_output.macs(size[0], size[1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::tensor::{Device, Distribution};

    #[test]
    fn merged_inception_equals_its_three_branches() {
        let d = Device::flex();
        let mut init = Init::new(5, &d);
        let inc = Inception {
            b1: Conv::new(&mut init, 2, 4, 1, 3, 0),
            b3: Conv::new(&mut init, 2, 4, 3, 3, 1),
            b5: Conv::new(&mut init, 2, 4, 5, 3, 2),
            bp: Conv::new(&mut init, 2, 4, 1, 1, 0),
        };
        let x = Tensor::<4>::random([2, 2, 31, 29], Distribution::Default, &d);
        let p = ops::max_pool2d(x.clone(), 3, 3, 1);
        let apart = Tensor::cat(
            vec![
                inc.b1.forward(x.clone(), true),
                inc.b3.forward(x.clone(), true),
                inc.b5.forward(x.clone(), true),
                inc.bp.forward(p, true),
            ],
            1,
        );
        let merged = inc.forward(x);
        assert_eq!(merged.dims(), apart.dims());
        let diff: f32 = (merged - apart).abs().max().into_scalar();
        assert!(diff < 1e-5, "max abs diff {diff}");
    }
}
