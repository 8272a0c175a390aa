//! Overfitting one sample: 200 Adam steps cut the loss at least tenfold (the regressor, whose
//! loss is on five numbers, needs far fewer).
//!
//! The nets are fully convolutional, so to keep CI on 2 cores fast this trains on a 96×96
//! crop (a size every net maps to itself) instead of 300×300.

use burn::tensor::{Device, Tensor, TensorData};
use graspsim::nets::registry::{self, AnyNet};
use graspsim::nets::regressor;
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

#[test]
fn regressor_overfits_one_sample() {
    let d = Device::flex().autodiff();
    d.seed(5);
    let mut model: AnyNet = registry::build("regressor", &d, 11).unwrap().model;
    // Without dropout: at p = 0.5 on one image the loss is too noisy to judge in a few steps,
    // and this checks that the net and its loss fit, not how they regularise.
    if let AnyNet::Regressor(r) = &mut model {
        r.drop = burn::nn::DropoutConfig::new(0.0).init();
    }
    let (x, _) = sample(&d);
    // The box's grasp: across it at its middle, in the maps' angle convention.
    let row = regressor::target_row([47.5, 47.5, 0.0, 24.0, 12.0], N);
    let t = Tensor::<2>::from_data(TensorData::new(row.to_vec(), [1, regressor::TARGET_COLUMNS]), &d);
    let objective = |m: &AnyNet| match m {
        AnyNet::Regressor(r) => regressor::loss(r.regress(x.clone()), t.clone()),
        _ => unreachable!(),
    };
    // Adam at the overfits' 1e-3 moves each of the first FC layer's 51 M weights by about the
    // step size at once, which throws its outputs far off: this net trains at 1e-5.
    let mut trainer = Trainer::adam(1e-5);
    let mut first = None;
    for _ in 0..STEPS {
        let (m, l) = trainer.step_on(model, objective);
        model = m;
        first.get_or_insert(l);
    }
    // Loss of the final weights, as the other overfits measure it.
    let (_, end) = trainer.step_on(model, objective);
    let first = first.unwrap();
    eprintln!("regressor: loss {first} -> {end} after {STEPS} steps");
    assert!(end * 10.0 <= first, "regressor: loss {first} -> {end}, less than tenfold");
}

/// Adam steps of the regressor's overfit (measured: 335 → below 4 from step 23 on).
const STEPS: usize = 30;
