//! One training step (forward, the four MSE losses, backward, Adam), shared by the overfit
//! tests and the benchmark. The nets use the same fast convolution paths as in inference.

use burn::optim::{AdamConfig, GradientsParams, ModuleOptimizer};
use burn::tensor::Tensor;

use super::registry::AnyNet;

/// Sum of the four per-map MSEs (quality, cos, sin, width) — GG-CNN's training loss.
pub fn loss(pred: Tensor<4>, target: Tensor<4>) -> Tensor<1> {
    let c = pred.dims()[1] as f32;
    let d = pred - target;
    (d.clone() * d).mean().mul_scalar(c)
}

pub struct Trainer {
    pub optim: ModuleOptimizer,
    pub lr: f64,
}

impl Trainer {
    pub fn adam(lr: f64) -> Self {
        Self { optim: AdamConfig::new().init(), lr }
    }

    /// One Adam step on `(x, target)` with GG-CNN's loss; returns the updated model and the loss
    /// before the step. `model` must live on an autodiff device.
    pub fn step(&mut self, model: AnyNet, x: Tensor<4>, target: Tensor<4>) -> (AnyNet, f32) {
        self.step_on(model, |m| loss(m.forward(x), target))
    }

    /// One Adam step minimising `objective(model)`; returns the updated model and the objective's
    /// value before the step.
    pub fn step_on(&mut self, model: AnyNet, objective: impl FnOnce(&AnyNet) -> Tensor<1>) -> (AnyNet, f32) {
        let l = objective(&model);
        let value = l.clone().into_scalar::<f32>();
        let grads = GradientsParams::from_grads(l.backward(), &model);
        let model = self.optim.step(self.lr, model, grads);
        (model, value)
    }
}
