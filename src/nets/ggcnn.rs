//! GG-CNN (Morrison et al., RSS 2018), layer for layer as in dougsm/ggcnn `models/ggcnn.py`:
//! 62,420 parameters; 300 -> 100 -> 50 -> 25 -> 50 -> 100 -> 301 -> 300.

use burn::module::Module;
use burn::tensor::Tensor;

use super::init::Init;
use super::layers::{chain_macs, convt_then_heads, Conv, ConvT};

#[derive(Module, Debug)]
pub struct GgCnn {
    pub conv1: Conv,
    pub conv2: Conv,
    pub conv3: Conv,
    pub convt1: ConvT,
    pub convt2: ConvT,
    pub convt3: ConvT,
    pub pos_output: Conv,
    pub cos_output: Conv,
    pub sin_output: Conv,
    pub width_output: Conv,
}

impl GgCnn {
    /// With `cin` input planes (1 for depth, as published).
    pub fn new(init: &mut Init, cin: usize) -> Self {
        Self {
            conv1: Conv::new(init, cin, 32, 9, 3, 3),
            conv2: Conv::new(init, 32, 16, 5, 2, 2),
            conv3: Conv::new(init, 16, 8, 3, 2, 1),
            convt1: ConvT::new(init, 8, 8, 3, 2, 1, 1),
            convt2: ConvT::new(init, 8, 16, 5, 2, 2, 1),
            convt3: ConvT::new(init, 16, 32, 9, 3, 3, 1),
            pos_output: Conv::new(init, 32, 1, 2, 1, 0),
            cos_output: Conv::new(init, 32, 1, 2, 1, 0),
            sin_output: Conv::new(init, 32, 1, 2, 1, 0),
            width_output: Conv::new(init, 32, 1, 2, 1, 0),
        }
    }

    /// `[n, 1, h, w]` -> `[n, 4, h, w]` (quality, cos 2φ, sin 2φ, width).
    pub fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        self.decode(self.encode(x))
    }

    /// The encoder's output (the bottleneck), `[n, 8, h/12, w/12]`.
    pub fn encode(&self, x: Tensor<4>) -> Tensor<4> {
        let x = self.conv1.forward(x, true);
        let x = self.conv2.forward(x, true);
        self.conv3.forward(x, true)
    }

    pub fn decode(&self, x: Tensor<4>) -> Tensor<4> {
        let x = self.convt1.forward(x, true);
        let x = self.convt2.forward(x, true);
        convt_then_heads(&self.convt3, &[&self.pos_output, &self.cos_output, &self.sin_output, &self.width_output], x)
    }

    pub fn macs(&self, h: usize, w: usize) -> u64 {
        let mut size = [h, w];
        let m = chain_macs(&[&self.conv1, &self.conv2, &self.conv3], &mut size)
            + chain_macs(&[&self.convt1, &self.convt2, &self.convt3], &mut size);
        m + 4 * self.pos_output.macs(size[0], size[1])
    }
}
