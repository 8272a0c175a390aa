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

/// Which pixels the width map's error is averaged over.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum WidthPixels {
    /// Every pixel, as GG-CNN: the background's width target is 0.
    #[default]
    All,
    /// Only the labelled grasp pixels (weighted by the quality target). The width is read only
    /// at the quality map's peak, and a zero target on the background lets a net lower its loss
    /// by scaling the width with the quality instead of reading the tool's opening.
    Grasps,
}

/// The width map's term of the loss: its MSE over `pixels`, times `weight`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WidthLoss {
    pub weight: f32,
    pub pixels: WidthPixels,
}

impl Default for WidthLoss {
    /// GG-CNN's: the unweighted MSE over every pixel.
    fn default() -> Self {
        WidthLoss { weight: 1.0, pixels: WidthPixels::All }
    }
}

/// [`loss`] with the width map's MSE taken as `width` says (its default: GG-CNN's loss). The
/// width target is the opening / 150, about 0.2 where there is a grasp, so its errors are a small
/// part of the unweighted sum beside the quality and angle maps' (targets of order 1).
pub fn weighted_loss(pred: Tensor<4>, target: Tensor<4>, width: WidthLoss) -> Tensor<1> {
    if width == WidthLoss::default() {
        return loss(pred, target);
    }
    let [b, c, h, w] = pred.dims();
    assert_eq!(c, 4, "the width loss applies to the four GG-CNN maps");
    let d = pred - target.clone();
    let sq = d.clone() * d;
    let others = sq.clone().slice([0..b, 0..3, 0..h, 0..w]).mean().mul_scalar(3.0);
    let width_sq = sq.slice([0..b, 3..4, 0..h, 0..w]);
    let width_mse = match width.pixels {
        WidthPixels::All => width_sq.mean(),
        WidthPixels::Grasps => {
            let mask = target.slice([0..b, 0..1, 0..h, 0..w]);
            // At least one pixel's worth, so a crop without grasps adds nothing rather than 0/0.
            let count = mask.clone().sum().clamp_min(1.0);
            (width_sq * mask).sum() / count
        }
    };
    others + width_mse.mul_scalar(width.weight)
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
        let weighing = |weight, pixels| super::WidthLoss { weight, pixels };
        assert_eq!(value(super::weighted_loss(t(&pred), t(&target), super::WidthLoss::default())), plain);
        let weighted = value(super::weighted_loss(t(&pred), t(&target), weighing(5.0, super::WidthPixels::All)));
        assert!((weighted - (plain + 4.0 * mse_of(3))).abs() < 1e-5, "{weighted} against {}", plain + 4.0 * mse_of(3));
    }

    #[test]
    fn the_grasp_pixels_width_loss_counts_only_where_the_quality_target_is_set() {
        let dev = Device::flex();
        let side = 3;
        let plane = side * side;
        let pred: Vec<f32> = (0..4 * plane).map(|i| (i as f32 * 0.37).sin()).collect();
        // Quality target 1 on pixels 0 and 4 only; widths anywhere.
        let mut target: Vec<f32> = (0..4 * plane).map(|i| (i as f32 * 0.11).cos() * 0.5).collect();
        for (i, q) in target[..plane].iter_mut().enumerate() {
            *q = if i == 0 || i == 4 { 1.0 } else { 0.0 };
        }
        let t = |v: &Vec<f32>| Tensor::<4>::from_data(TensorData::new(v.clone(), [1, 4, side, side]), &dev);
        let mse = |ch: usize, pixels: &[usize]| -> f32 {
            pixels.iter().map(|&i| (pred[ch * plane + i] - target[ch * plane + i]).powi(2)).sum::<f32>() / pixels.len() as f32
        };
        let every: Vec<usize> = (0..plane).collect();
        let expected = (0..3).map(|ch| mse(ch, &every)).sum::<f32>() + 2.0 * mse(3, &[0, 4]);
        let got = super::weighted_loss(t(&pred), t(&target), super::WidthLoss { weight: 2.0, pixels: super::WidthPixels::Grasps }).into_scalar::<f32>();
        assert!((got - expected).abs() < 1e-5, "{got} against {expected}");
        // Changing a background pixel's width changes nothing.
        let mut moved = pred.clone();
        moved[3 * plane + 8] += 10.0;
        let again = super::weighted_loss(t(&moved), t(&target), super::WidthLoss { weight: 2.0, pixels: super::WidthPixels::Grasps }).into_scalar::<f32>();
        assert!((again - got).abs() < 1e-6);
    }
}
