//! Whole nets: the fast paths give the same outputs as Burn's stock ops.
//! (One test in its own binary: it flips the process-wide path switch.)

use burn::tensor::{Device, Tensor, TensorData};
use graspsim::nets::{build, ops, registry};

#[test]
fn every_net_matches_its_stock_path() {
    let d = Device::flex();
    let v: Vec<f32> = (0..300 * 300).map(|i| ((i % 617) as f32 * 0.021).sin() * 0.3).collect();
    let x = Tensor::<4>::from_data(TensorData::new(v, [1, 1, 300, 300]), &d);
    for name in registry::names() {
        let net = build(name, &d, 2).unwrap();
        ops::set_fast(false);
        let a = net.model.forward(x.clone()).into_data().try_into_vec::<f32>().unwrap();
        ops::set_fast(true);
        let b = net.model.forward(x.clone()).into_data().try_into_vec::<f32>().unwrap();
        let diff = a.iter().zip(&b).map(|(p, q)| (p - q).abs()).fold(0.0f32, f32::max);
        assert!(diff < 1e-4, "{name}: fast vs stock max abs diff {diff}");
    }
}
