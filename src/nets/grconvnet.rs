//! GR-ConvNet (Kumra, Joshi and Sahin, "Antipodal Robotic Grasping using Generative Residual
//! Convolutional Neural Network", IROS 2020), the architecture its authors published as
//! `grconvnet3` with 32 base channels:
//!
//! ```text
//! conv 9×9/1 (32) BN ReLU → conv 4×4/2 (64) BN ReLU → conv 4×4/2 (128) BN ReLU
//! → 5 residual blocks [conv 3×3 (128) BN ReLU → conv 3×3 (128) BN, + input]
//! → convT 4×4/2 p1 op1 (64) BN ReLU → convT 4×4/2 p2 op1 (32) BN ReLU → convT 9×9/1 p4 (32)
//! → four 2×2 heads
//! ```
//!
//! 300 → 300 → 150 → 75 → (residual) 75 → 151 → 301 → 301 → 300. Every convolution keeps its
//! bias (as published, even before a batch norm), so the count is exactly the paper's:
//!
//! ```text
//! conv1 cin·32·81+32             2,624 (depth) / 10,400 (RGB-D)
//! conv2 32·64·16+64             32,832
//! conv3 64·128·16+128          131,200
//! 5 × residual 2·(128·128·9+128)  1,478,400
//! convT 128·64·16+64           131,136
//! convT 64·32·16+32             32,800
//! convT 32·32·81+32             82,976
//! heads 4·(32·4+1)                 516
//! batch norms 2·(32+64+128+10·128+64+32)  3,200
//! total                      1,893,124 (depth) / 1,900,900 (RGB-D, the published ~1.9 M)
//! ```
//!
//! The published model's optional dropout before the heads is left out (its Jacquard models
//! run without it); the four outputs are raw, like GG-CNN's. At inference each batch norm is
//! folded into the convolution before it (`layers::conv_bn`).

use burn::module::Module;
use burn::nn::{BatchNorm, BatchNormConfig};
use burn::tensor::Tensor;

use super::init::Init;
use super::layers::{chain_macs, conv_bn, convt_bn, fused_heads, Conv, ConvT};

/// Base channel count (`channel_size` in the published code).
const CHANNELS: usize = 32;

fn bn(init: &Init, c: usize) -> BatchNorm {
    BatchNormConfig::new(c).init(init.device())
}

/// `x + bn2(conv2(relu(bn1(conv1(x)))))`, with no ReLU after the sum (as published).
#[derive(Module, Debug)]
pub struct ResidualBlock {
    pub conv1: Conv,
    pub bn1: BatchNorm,
    pub conv2: Conv,
    pub bn2: BatchNorm,
}

impl ResidualBlock {
    fn new(init: &mut Init, c: usize) -> Self {
        Self { conv1: Conv::new(init, c, c, 3, 1, 1), bn1: bn(init, c), conv2: Conv::new(init, c, c, 3, 1, 1), bn2: bn(init, c) }
    }

    fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        let y = conv_bn(&self.conv1, &self.bn1, x.clone(), true);
        conv_bn(&self.conv2, &self.bn2, y, false) + x
    }
}

/// Field names follow the published module, so its state dicts map onto it key for key.
#[derive(Module, Debug)]
pub struct GrConvNet {
    pub conv1: Conv,
    pub bn1: BatchNorm,
    pub conv2: Conv,
    pub bn2: BatchNorm,
    pub conv3: Conv,
    pub bn3: BatchNorm,
    pub res1: ResidualBlock,
    pub res2: ResidualBlock,
    pub res3: ResidualBlock,
    pub res4: ResidualBlock,
    pub res5: ResidualBlock,
    pub conv4: ConvT,
    pub bn4: BatchNorm,
    pub conv5: ConvT,
    pub bn5: BatchNorm,
    pub conv6: ConvT,
    pub pos_output: Conv,
    pub cos_output: Conv,
    pub sin_output: Conv,
    pub width_output: Conv,
}

impl GrConvNet {
    /// With `cin` input planes (the paper's best nets take RGB-D: 4).
    pub fn new(init: &mut Init, cin: usize) -> Self {
        let c = CHANNELS;
        Self {
            conv1: Conv::new(init, cin, c, 9, 1, 4),
            bn1: bn(init, c),
            conv2: Conv::new(init, c, 2 * c, 4, 2, 1),
            bn2: bn(init, 2 * c),
            conv3: Conv::new(init, 2 * c, 4 * c, 4, 2, 1),
            bn3: bn(init, 4 * c),
            res1: ResidualBlock::new(init, 4 * c),
            res2: ResidualBlock::new(init, 4 * c),
            res3: ResidualBlock::new(init, 4 * c),
            res4: ResidualBlock::new(init, 4 * c),
            res5: ResidualBlock::new(init, 4 * c),
            conv4: ConvT::new(init, 4 * c, 2 * c, 4, 2, 1, 1),
            bn4: bn(init, 2 * c),
            conv5: ConvT::new(init, 2 * c, c, 4, 2, 2, 1),
            bn5: bn(init, c),
            conv6: ConvT::new(init, c, c, 9, 1, 4, 0),
            pos_output: Conv::new(init, c, 1, 2, 1, 0),
            cos_output: Conv::new(init, c, 1, 2, 1, 0),
            sin_output: Conv::new(init, c, 1, 2, 1, 0),
            width_output: Conv::new(init, c, 1, 2, 1, 0),
        }
    }

    fn blocks(&self) -> [&ResidualBlock; 5] {
        [&self.res1, &self.res2, &self.res3, &self.res4, &self.res5]
    }

    /// `[n, cin, h, w]` -> `[n, 4, h, w]` (quality, cos 2φ, sin 2φ, width); `h`, `w` even.
    pub fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        self.decode(self.encode(x))
    }

    /// Through the residual blocks: `[n, 128, h/4, w/4]`.
    pub fn encode(&self, x: Tensor<4>) -> Tensor<4> {
        let x = conv_bn(&self.conv1, &self.bn1, x, true);
        let x = conv_bn(&self.conv2, &self.bn2, x, true);
        let mut x = conv_bn(&self.conv3, &self.bn3, x, true);
        for block in self.blocks() {
            x = block.forward(x);
        }
        x
    }

    pub fn decode(&self, x: Tensor<4>) -> Tensor<4> {
        let x = convt_bn(&self.conv4, &self.bn4, x, true);
        let x = convt_bn(&self.conv5, &self.bn5, x, true);
        let x = self.conv6.forward(x, false);
        fused_heads(&[&self.pos_output, &self.cos_output, &self.sin_output, &self.width_output], x)
    }

    pub fn macs(&self, h: usize, w: usize) -> u64 {
        let mut size = [h, w];
        let mut m = chain_macs(&[&self.conv1, &self.conv2, &self.conv3], &mut size);
        for b in self.blocks() {
            m += chain_macs(&[&b.conv1, &b.conv2], &mut size);
        }
        m += chain_macs(&[&self.conv4, &self.conv5, &self.conv6], &mut size);
        m + 4 * self.pos_output.macs(size[0], size[1])
    }
}
