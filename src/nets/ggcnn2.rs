//! GG-CNN2 (Morrison et al., IJRR 2020), as in dougsm/ggcnn `models/ggcnn2.py`: 66,676 parameters.
//! Field names `f0 … f18` are the indices of PyTorch's `features` Sequential, so `features.N.*`
//! state-dict keys map onto `fN.*`.

use burn::module::Module;
use burn::tensor::{Tensor, TensorData};

use super::init::Init;
use super::layers::{fused_heads, Conv};

#[derive(Module, Debug)]
pub struct GgCnn2 {
    pub f0: Conv,
    pub f2: Conv,
    pub f5: Conv,
    pub f7: Conv,
    pub f10: Conv,
    pub f12: Conv,
    pub f15: Conv,
    pub f18: Conv,
    pub pos_output: Conv,
    pub cos_output: Conv,
    pub sin_output: Conv,
    pub width_output: Conv,
}

fn pool2(x: Tensor<4>) -> Tensor<4> {
    super::ops::max_pool2d(x, 2, 2, 0)
}

/// Bilinear ×2 upsampling with `align_corners = true` (PyTorch's `UpsamplingBilinear2d`).
pub fn upsample2_align_corners(x: Tensor<4>) -> Tensor<4> {
    let [_, _, h, w] = x.dims();
    resize_align_corners(x, [2 * h, 2 * w])
}

/// Bilinear resampling to `[oh, ow]` with `align_corners = true`, written as two small matrix
/// products so that it is exact, differentiable and GEMM-bound.
pub fn resize_align_corners(x: Tensor<4>, [oh, ow]: [usize; 2]) -> Tensor<4> {
    if super::host::enabled(&x.device()) {
        return super::host::resize_align_corners(x, [oh, ow]);
    }
    let [n, c, h, w] = x.dims();
    let device = x.device();
    let ah = Tensor::<2>::from_data(TensorData::new(interp_matrix(h, oh), [oh, h]), &device);
    let awt = Tensor::<2>::from_data(TensorData::new(interp_matrix(w, ow), [ow, w]), &device).transpose();
    // Rows: [n*c, h, w] x [w, ow] -> [n*c, h, ow]
    let y = x.reshape([n * c, h, w]).matmul(awt.unsqueeze::<3>());
    // Columns: [oh, h] x [n*c, h, ow] -> [n*c, oh, ow]
    let y = ah.unsqueeze::<3>().matmul(y);
    y.reshape([n, c, oh, ow])
}

/// Row-major `[out, inp]` linear-interpolation matrix with aligned corners.
pub(crate) fn interp_matrix(inp: usize, out: usize) -> Vec<f32> {
    let mut m = vec![0.0f32; out * inp];
    for o in 0..out {
        let src = if out > 1 { o as f64 * (inp - 1) as f64 / (out - 1) as f64 } else { 0.0 };
        let i0 = (src.floor() as usize).min(inp - 1);
        let i1 = (i0 + 1).min(inp - 1);
        let f = (src - i0 as f64) as f32;
        m[o * inp + i0] += 1.0 - f;
        m[o * inp + i1] += f;
    }
    m
}

impl GgCnn2 {
    /// With `cin` input planes (1 for depth, as published).
    pub fn new(init: &mut Init, cin: usize) -> Self {
        Self {
            f0: Conv::new(init, cin, 16, 11, 1, 5),
            f2: Conv::new(init, 16, 16, 5, 1, 2),
            f5: Conv::new(init, 16, 16, 5, 1, 2),
            f7: Conv::new(init, 16, 16, 5, 1, 2),
            f10: Conv::dilated(init, 16, 32, 5, 1, 4, 2),
            f12: Conv::dilated(init, 32, 32, 5, 1, 8, 4),
            f15: Conv::new(init, 32, 16, 3, 1, 1),
            f18: Conv::new(init, 16, 16, 3, 1, 1),
            pos_output: Conv::new(init, 16, 1, 1, 1, 0),
            cos_output: Conv::new(init, 16, 1, 1, 1, 0),
            sin_output: Conv::new(init, 16, 1, 1, 1, 0),
            width_output: Conv::new(init, 16, 1, 1, 1, 0),
        }
    }

    pub fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        self.decode(self.encode(x))
    }

    /// The dilated encoder's output (the bottleneck), at a quarter of the input size.
    pub fn encode(&self, x: Tensor<4>) -> Tensor<4> {
        let x = self.f0.forward(x, true);
        let x = pool2(self.f2.forward(x, true));
        let x = self.f5.forward(x, true);
        let x = pool2(self.f7.forward(x, true));
        let x = self.f10.forward(x, true);
        self.f12.forward(x, true)
    }

    pub fn decode(&self, x: Tensor<4>) -> Tensor<4> {
        let x = self.f15.forward(upsample2_align_corners(x), true);
        let x = self.f18.forward(upsample2_align_corners(x), true);
        fused_heads(&[&self.pos_output, &self.cos_output, &self.sin_output, &self.width_output], x)
    }

    pub fn macs(&self, h: usize, w: usize) -> u64 {
        let mut m = self.f0.macs(h, w) + self.f2.macs(h, w);
        let (h2, w2) = (h / 2, w / 2);
        m += self.f5.macs(h2, w2) + self.f7.macs(h2, w2);
        let (h4, w4) = (h2 / 2, w2 / 2);
        m += self.f10.macs(h4, w4) + self.f12.macs(h4, w4);
        m += self.f15.macs(2 * h4, 2 * w4) + self.f18.macs(4 * h4, 4 * w4);
        m + 4 * self.pos_output.macs(4 * h4, 4 * w4)
    }
}
