//! Whole nets: the fast paths give the same outputs as Burn's stock ops, both as Burn-op
//! compositions (what training and wgpu run) and with the CPU's host kernels (CPU inference).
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
