//! Overfitting one sample: 200 Adam steps cut the loss at least tenfold.
//!
//! The nets are fully convolutional, so to keep CI on 2 cores fast this trains on a 96×96
//! crop (a size every net maps to itself) instead of 300×300.

use burn::tensor::{Device, Tensor, TensorData};
use graspsim::nets::registry::{self, AnyNet};
use graspsim::nets::train::Trainer;

const N: usize = 96;

/// A depth image with a raised box and GG-CNN-style targets centred on it.
fn sample(d: &Device) -> (Tensor<4>, Tensor<4>) {
    let mut x = vec![0.0f32; N * N];
    let mut t = vec![0.0f32; 4 * N * N];
    let ang: f32 = 0.4;
    for r in 0..N {
        for c in 0..N {
            let inside = (30..66).contains(&r) && (40..56).contains(&c);
            x[r * N + c] = if inside { -0.1 } else { 0.05 };
            let q = if (38..58).contains(&r) && (44..52).contains(&c) { 1.0 } else { 0.0 };
            t[r * N + c] = q;
            t[N * N + r * N + c] = q * (2.0 * ang).cos();
            t[2 * N * N + r * N + c] = q * (2.0 * ang).sin();
            t[3 * N * N + r * N + c] = q * 0.3;
        }
    }
    (
        Tensor::from_data(TensorData::new(x, [1, 1, N, N]), d),
        Tensor::from_data(TensorData::new(t, [1, 4, N, N]), d),
    )
}

fn overfit(name: &str) {
    let d = Device::flex().autodiff();
    d.seed(5);
    let mut model: AnyNet = registry::build(name, &d, 11).unwrap().model;
    let (x, t) = sample(&d);
    let mut trainer = Trainer::adam(1e-3);
    let mut first = None;
    let mut last = f32::INFINITY;
    for _ in 0..200 {
        let (m, l) = trainer.step(model, x.clone(), t.clone());
        model = m;
        first.get_or_insert(l);
        last = l;
    }
    // Loss of the final weights.
    let (_, end) = trainer.step(model, x, t);
    let first = first.unwrap();
    eprintln!("{name}: loss {first} -> {last} (after 200 steps: {end})");
    assert!(end * 10.0 <= first, "{name}: loss {first} -> {end}, less than tenfold");
}

#[test]
fn ggcnn_overfits_one_sample() {
    overfit("ggcnn");
}

#[test]
fn ggcnn2_overfits_one_sample() {
    overfit("ggcnn2");
}

#[test]
fn shipped_hggcnn_overfits_one_sample() {
    overfit(registry::SHIPPED_HGGCNN);
}

#[test]
fn grconvnet_overfits_one_sample() {
    overfit("grconvnet");
}
