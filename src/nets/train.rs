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

/// [`loss`] with the width map's MSE weighted by `width_weight` (1: GG-CNN's loss). The width
/// target is the opening / 150, about 0.2 where there is a grasp, so its errors are a small part
/// of the unweighted sum beside the quality and angle maps' (targets of order 1).
pub fn weighted_loss(pred: Tensor<4>, target: Tensor<4>, width_weight: f32) -> Tensor<1> {
    if width_weight == 1.0 {
        return loss(pred, target);
    }
    let c = pred.dims()[1];
    assert_eq!(c, 4, "the width weight applies to the four GG-CNN maps");
    let weights = Tensor::<4>::from_data(burn::tensor::TensorData::new(vec![1.0f32, 1.0, 1.0, width_weight], [1, 4, 1, 1]), &pred.device());
    let d = pred - target;
    (d.clone() * d * weights).mean().mul_scalar(c as f32)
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

#[cfg(test)]
mod tests {
    use burn::tensor::{Device, Tensor, TensorData};

    #[test]
    fn the_width_weight_scales_only_the_width_maps_error() {
        let dev = Device::flex();
        let side = 3;
        let n = 4 * side * side;
        let pred: Vec<f32> = (0..n).map(|i| (i as f32 * 0.37).sin()).collect();
        let target: Vec<f32> = (0..n).map(|i| (i as f32 * 0.11).cos() * 0.5).collect();
        let t = |v: &Vec<f32>| Tensor::<4>::from_data(TensorData::new(v.clone(), [1, 4, side, side]), &dev);
        let value = |l: Tensor<1>| l.into_scalar::<f32>();
        let mse_of = |ch: usize| -> f32 {
            let r = ch * side * side..(ch + 1) * side * side;
            pred[r.clone()].iter().zip(&target[r]).map(|(p, q)| (p - q) * (p - q)).sum::<f32>() / (side * side) as f32
        };
        let plain = value(super::loss(t(&pred), t(&target)));
        assert!((plain - (0..4).map(mse_of).sum::<f32>()).abs() < 1e-5);
        assert_eq!(value(super::weighted_loss(t(&pred), t(&target), 1.0)), plain);
        let weighted = value(super::weighted_loss(t(&pred), t(&target), 5.0));
        assert!((weighted - (plain + 4.0 * mse_of(3))).abs() < 1e-5, "{weighted} against {}", plain + 4.0 * mse_of(3));
    }
}
