//! An exponential moving average of a net's weights over the training steps (`sim train --ema`).
//! The validation accuracy of a net trained here swings by tens of points from one epoch to the
//! next, so the epoch that happens to validate best is a noisy pick; the average of the recent
//! steps' weights moves slowly and is what gets validated and kept. Measured in the label study
//! (README, session 30), it lagged a net still improving at a constant rate and scored lower than
//! the best epoch's own weights, so it is an option, not the default.
use burn::module::{Module, ModuleMapper, ModuleVisitor, Param};
use burn::tensor::Tensor;

use crate::nets::AnyNet;

/// The averaged float parameters, flattened, in the order `Module::visit` meets them (the
/// order `Module::map` meets them too, since both walk the same fields).
pub struct WeightAverage {
    decay: f64,
    updates: usize,
    values: Vec<Tensor<1>>,
}

impl WeightAverage {
    /// An average with this decay per step (0 < decay < 1), starting from `model`'s weights.
    pub fn new(decay: f64, model: &AnyNet) -> WeightAverage {
        WeightAverage { decay, updates: 0, values: flat_params(model) }
    }

    /// Resumes an average saved as weights (`averaged`) after `updates` updates.
    pub fn resume(decay: f64, averaged: &AnyNet, updates: usize) -> WeightAverage {
        WeightAverage { decay, updates, values: flat_params(averaged) }
    }

    pub fn updates(&self) -> usize {
        self.updates
    }

    /// Folds `model`'s current weights in. The first updates weigh the new weights more
    /// (decay (1 + n) / (10 + n) until that reaches `decay`), so the average does not keep the
    /// initialisation's weights for thousands of steps.
    pub fn update(&mut self, model: &AnyNet) {
        let n = self.updates as f64;
        let d = self.decay.min((1.0 + n) / (10.0 + n));
        let now = flat_params(model);
        assert_eq!(now.len(), self.values.len(), "the averaged net has the trained net's parameters");
        for (avg, x) in self.values.iter_mut().zip(now) {
            *avg = avg.clone().mul_scalar(d).add(x.mul_scalar(1.0 - d));
        }
        self.updates += 1;
    }

    /// `model` (without autodiff) with its float parameters replaced by the average. Anything
    /// else it holds (BatchNorm's running statistics) stays `model`'s own.
    pub fn apply(&self, model: &AnyNet) -> AnyNet {
        let mut mapper = Replace { values: self.values.iter() };
        model.valid().map(&mut mapper)
    }
}

fn flat_params(model: &AnyNet) -> Vec<Tensor<1>> {
    struct Collect(Vec<Tensor<1>>);
    impl ModuleVisitor for Collect {
        fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
            let t = param.base().without_autodiff();
            let n = t.shape().num_elements();
            self.0.push(t.reshape([n]));
        }
    }
    let mut c = Collect(Vec::new());
    model.visit(&mut c);
    c.0
}

struct Replace<'a> {
    values: std::slice::Iter<'a, Tensor<1>>,
}

impl ModuleMapper for Replace<'_> {
    fn map_float<const D: usize>(&mut self, param: Param<Tensor<D>>) -> Param<Tensor<D>> {
        let avg = self.values.next().expect("the averaged net has the trained net's parameters").clone();
        param.map(|t| {
            assert_eq!(t.shape().num_elements(), avg.shape().num_elements(), "the averaged parameter has the trained one's size");
            avg.reshape(t.shape())
        })
    }
}

#[cfg(test)]
mod tests {
    use super::WeightAverage;
    use crate::nets::{registry, Input};

    fn first_weights(model: &crate::nets::AnyNet) -> Vec<f32> {
        super::flat_params(model)[0].clone().into_data().try_to_vec::<f32>().unwrap()
    }

    #[test]
    fn the_average_moves_towards_new_weights_and_keeps_the_net_whole() {
        let dev = crate::nets::Backend::Cpu.device().unwrap();
        let a = registry::build_for("ggcnn", Input::Depth, &dev, 1).unwrap().model;
        let b = registry::build_for("ggcnn", Input::Depth, &dev, 2).unwrap().model;
        let mut avg = WeightAverage::new(0.5, &a);
        avg.update(&b); // the warm-up decay of the first update is 1/10
        let (wa, wb, w) = (first_weights(&a), first_weights(&b), first_weights(&avg.apply(&a)));
        for i in 0..wa.len() {
            let want = 0.1 * wa[i] + 0.9 * wb[i];
            assert!((w[i] - want).abs() < 1e-6, "weight {i}: {} against {want}", w[i]);
        }
        assert_eq!(avg.updates(), 1);
        // The averaged net runs and makes its four maps at full size.
        let y = avg.apply(&a).forward(burn::tensor::Tensor::zeros([1, 1, 300, 300], &dev));
        assert_eq!(y.dims(), [1, 4, 300, 300]);
    }
}
