//! Whole nets: the fast paths give the same outputs as Burn's stock ops, both as Burn-op
//! compositions (wgpu) and with the CPU's host kernels (CPU inference), and the same parameter
//! gradients, both from the custom autodiff ops (CPU training) and from Burn's autodiff.
//! Each forward pass names its kernels (`Kernels::run`), so nothing here is process-wide.

use std::path::Path;

use burn::tensor::{Device, Tensor, TensorData};
use graspsim::nets::{build, registry, weights, AnyNet, Kernels};

fn outputs(model: &AnyNet, x: &Tensor<4>, kernels: Kernels) -> Vec<f32> {
    kernels.run(|| model.forward(x.clone())).into_data().try_into_vec::<f32>().unwrap()
}

fn max_abs_diff(a: &[f32], b: &[f32]) -> f32 {
    a.iter().zip(b).map(|(p, q)| (p - q).abs()).fold(0.0f32, f32::max)
}

#[test]
fn every_net_matches_its_stock_path() {
    let d = Device::flex();
    let v: Vec<f32> = (0..300 * 300).map(|i| ((i % 617) as f32 * 0.021).sin() * 0.3).collect();
    let x = Tensor::<4>::from_data(TensorData::new(v, [1, 1, 300, 300]), &d);
    let mut nets: Vec<(String, AnyNet)> =
        registry::names().iter().map(|n| (n.to_string(), build(n, &d, 2).unwrap().model)).collect();
    // Trained weights too: their batch norms carry real running statistics.
    for name in ["ggcnn", "ggcnn2", registry::SHIPPED_HGGCNN] {
        let path = weights::default_path(Path::new(env!("CARGO_MANIFEST_DIR")).join("weights").as_path(), name);
        nets.push((format!("{name} (shipped weights)"), weights::load(name, &path, &d).unwrap().model));
    }
    for (name, model) in &nets {
        let stock = outputs(model, &x, Kernels::Stock);
        let burn_ops = outputs(model, &x, Kernels::FastBurnOps);
        let host_kernels = outputs(model, &x, Kernels::Fast);
        let (a, b) = (max_abs_diff(&stock, &burn_ops), max_abs_diff(&stock, &host_kernels));
        // f32 through a deep net, summed in a different order by each path (and by each CPU's
        // SIMD width): the error scales with the outputs, up to 107 for the shipped hggcnn-s.
        // Measured worst: 1.0e-6 of the largest output (hggcnn-s, host kernels, on an AVX2
        // EPYC; an AVX-512 Xeon gave less), 6e-8 absolute on the seeded nets (outputs ≤ 0.22).
        let scale = stock.iter().fold(1.0f32, |m, v| m.max(v.abs()));
        let tol = 5e-6 * scale;
        assert!(a < tol, "{name}: fast (Burn ops) vs stock max abs diff {a} (tolerance {tol})");
        assert!(b < tol, "{name}: fast (host kernels) vs stock max abs diff {b} (tolerance {tol})");
    }
}

/// Every parameter's gradient, by parameter id.
fn gradients(model: &AnyNet, loss: Tensor<1>) -> Vec<(String, Vec<f32>)> {
    struct Collect<'a> {
        grads: &'a burn::tensor::Gradients,
        out: Vec<(String, Vec<f32>)>,
    }
    impl burn::module::ModuleVisitor for Collect<'_> {
        fn visit_float<const D: usize>(&mut self, p: &burn::module::Param<Tensor<D>>) {
            if let Some(g) = p.val().grad(self.grads) {
                self.out.push((p.id.to_string(), g.into_data().try_into_vec::<f32>().unwrap()));
            }
        }
    }
    let grads = loss.backward();
    let mut c = Collect { grads: &grads, out: Vec::new() };
    burn::module::Module::visit(model, &mut c);
    c.out
}

#[test]
fn every_net_trains_on_its_stock_gradients() {
    use graspsim::nets::{regressor, train, Input, NetConfig};
    let d = Device::flex().autodiff();
    let side = 96;
    let v: Vec<f32> = (0..2 * side * side).map(|i| ((i % 211) as f32 * 0.037).sin() * 0.4).collect();
    let x = Tensor::<4>::from_data(TensorData::new(v, [2, 1, side, side]), &d);
    let t: Vec<f32> = (0..2 * 4 * side * side).map(|i| ((i % 97) as f32 * 0.05).cos() * 0.5).collect();
    let t = Tensor::<4>::from_data(TensorData::new(t, [2, 4, side, side]), &d);
    // The regressor trains on one rectangle per image (`regressor::target_row`'s units).
    let rect = vec![0.1, -0.05, 0.3, 0.2, 0.1, 1.0, -0.2, 0.1, -1.0, 0.15, 0.05, 1.0];
    let rect = Tensor::<2>::from_data(TensorData::new(rect, [2, 6]), &d);
    let loss = |model: &AnyNet| match model {
        AnyNet::Regressor(m) => regressor::loss(m.regress(x.clone()), rect.clone()),
        _ => train::loss(model.forward(x.clone()), t.clone()),
    };
    for name in registry::names() {
        let mut cfg = registry::config(name).unwrap();
        if let NetConfig::Hggcnn(c) = &mut cfg {
            c.dropout = 0.0; // each path would draw its own dropout masks
        }
        // f32 summed in a different order by each path. Measured worst, custom ops and Burn ops
        // alike: ≤ 1e-5 of a parameter's largest gradient for GG-CNN, GG-CNN2 and the two
        // single-block ablations; 1.5e-4 to 4.1e-3 through HGG-CNN's SE layer and 16 batch norms on
        // a batch of two (hggcnn-nose the worst), 1.6e-4 through GR-ConvNet's 12 batch norms. A
        // wrong gradient is off by its own size.
        let tol = if name.starts_with("hggcnn") || name == "grconvnet" || name == "regressor" { 2e-2 } else { 1e-4 };
        // A fresh model per path (the same seed), so each path's running statistics can be
        // compared afterwards through an inference pass that reads them.
        let step = |k: Kernels| {
            let mut model = AnyNet::from_config(&cfg, Input::Depth, &d, 3);
            if let AnyNet::Regressor(m) = &mut model {
                m.drop = burn::nn::DropoutConfig::new(0.0).init(); // as for HGG-CNN above
            }
            let grads = gradients(&model, k.run(|| loss(&model)));
            let after = Kernels::Stock.run(|| burn::module::Module::valid(&model).forward(x.clone().inner())).into_data();
            (grads, after.try_into_vec::<f32>().unwrap())
        };
        let ((custom, run_c), (burn_ops, _), (stock, run_s)) = (step(Kernels::Fast), step(Kernels::FastBurnOps), step(Kernels::Stock));
        let scale = run_s.iter().fold(1e-3f32, |m, v| m.max(v.abs()));
        let diff = max_abs_diff(&run_c, &run_s) / scale;
        assert!(diff < tol, "{name}: after a training step with the custom ops, inference (running statistics) differs by {diff}");
        assert_eq!(custom.len(), stock.len(), "{name}: parameters with gradients");
        assert!(!stock.is_empty());
        for (path, got) in [("custom autodiff ops", &custom), ("Burn ops", &burn_ops)] {
            // Fresh models have fresh parameter ids: parameters pair up in visiting order.
            let norm = |v: &[f32]| v.iter().map(|x| x * x).sum::<f32>().sqrt();
            let largest = stock.iter().fold(0.0f32, |m, (_, b)| m.max(norm(b)));
            for ((id, a), (_, b)) in got.iter().zip(&stock) {
                assert_eq!(a.len(), b.len(), "{name}: parameter {id}");
                if name == "regressor" {
                    // Its last convolutions run on 14×14 and 7×7 maps, 98 values per channel in
                    // a batch of two, so a value within rounding of zero that passes its ReLU on
                    // one path and not on the other moves its channel's gradients by a tenth
                    // (measured: 12 % of conv6's largest weight gradient). Compared as a whole
                    // instead (relative L2; against the largest gradient's size for the biases
                    // before a batch norm, whose true gradient is zero), the measured worst is
                    // 8.8e-3 (conv1's weights); a plain linear loss on the outputs gives 1.4e-3.
                    let d: Vec<f32> = a.iter().zip(b).map(|(p, q)| p - q).collect();
                    let diff = norm(&d) / norm(b).max(1e-3 * largest);
                    assert!(diff < tol, "{name}, {path}: parameter {id} gradient differs by {diff} in norm (tolerance {tol})");
                    continue;
                }
                let scale = b.iter().fold(1e-3f32, |m, v| m.max(v.abs()));
                let diff = max_abs_diff(a, b) / scale;
                assert!(diff < tol, "{name}, {path}: parameter {id} gradient differs by {diff} of its largest (tolerance {tol})");
            }
        }
    }
}

/// A frozen net keeps the operands its layers derive from their weights; its outputs are the
/// same bits as the unfrozen net's, on every pass and at every input size (a layer's path,
/// and so what it derives, changes with the size).
#[test]
fn frozen_nets_give_the_same_bits() {
    let d = Device::flex();
    let image = |side: usize| {
        let v: Vec<f32> = (0..side * side).map(|i| ((i % 613) as f32 * 0.017).cos() * 0.3).collect();
        Tensor::<4>::from_data(TensorData::new(v, [1, 1, side, side]), &d)
    };
    for name in ["ggcnn2", "grconvnet", "regressor"] {
        let thawed = build(name, &d, 3).unwrap();
        let frozen = build(name, &d, 3).unwrap().freeze();
        for side in [300, 300, 120] {
            let x = image(side);
            let a = thawed.forward(x.clone()).into_data().try_into_vec::<f32>().unwrap();
            let b = frozen.forward(x).into_data().try_into_vec::<f32>().unwrap();
            assert!(a == b, "{name} at {side} px: frozen and thawed outputs differ by {}", max_abs_diff(&a, &b));
        }
        let kept = frozen.frozen().map_or(0, |f| f.len());
        assert!(kept > 0, "{name}: a frozen net kept nothing");
    }
}
