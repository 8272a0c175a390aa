//! PyTorch import: the fixture state dicts (made by tests/fixtures/make_pytorch_fixture.py with
//! PyTorch) give, in Burn, the outputs PyTorch computed for the same input, within 1e-4.

use std::path::PathBuf;

use burn::tensor::{Device, Tensor, TensorData};
use graspsim::nets::import::import_pytorch;

const N: usize = 96;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(name)
}

fn read_f32(name: &str) -> Vec<f32> {
    let b = std::fs::read(fixture(name)).unwrap();
    b.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect()
}

fn check(net: &str) {
    let d = Device::flex();
    let model = import_pytorch(net, &fixture(&format!("{net}.pt")), &d).unwrap().model;
    let x = read_f32(&format!("{net}_input.f32"));
    let want = read_f32(&format!("{net}_output.f32"));
    let x = Tensor::<4>::from_data(TensorData::new(x, [1, 1, N, N]), &d);
    let got = model.forward(x).into_data().try_into_vec::<f32>().unwrap();
    assert_eq!(got.len(), want.len());
    let diff = got.iter().zip(&want).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
    assert!(diff < 1e-4, "{net}: max abs diff to PyTorch {diff}");
}

#[test]
fn ggcnn_state_dict_matches_pytorch() {
    check("ggcnn");
}

#[test]
fn ggcnn2_state_dict_matches_pytorch() {
    check("ggcnn2");
}

#[test]
fn import_errors_name_the_file() {
    let d = Device::flex();
    // GG-CNN's state dict into GG-CNN2: tensors missing / unexpected.
    let e = import_pytorch("ggcnn2", &fixture("ggcnn.pt"), &d).err().unwrap().to_string();
    assert!(e.contains("ggcnn.pt"), "{e}");
    let e = import_pytorch("ggcnn", &fixture("no-such.pt"), &d).err().unwrap().to_string();
    assert!(e.contains("no-such.pt"), "{e}");
}
