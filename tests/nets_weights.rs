//! Weight files: round trip, and clear errors for the wrong net, truncation and wrong shapes.

use std::path::PathBuf;

use burn::tensor::{Device, Tensor, TensorData};
use graspsim::nets::registry;
use graspsim::nets::{build, weights, NetError};

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("graspsim-weights-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn input(d: &Device) -> Tensor<4> {
    let v: Vec<f32> = (0..300 * 300).map(|i| ((i / 300) as f32 * 0.02).cos() * 0.1).collect();
    Tensor::from_data(TensorData::new(v, [1, 1, 300, 300]), d)
}

#[test]
fn round_trip_gives_identical_outputs() {
    let d = Device::flex();
    for name in ["ggcnn", "ggcnn2", "hggcnn-s", "grconvnet", "regressor"] {
        let net = build(name, &d, 3).unwrap();
        let p = tmp(&format!("{name}.bpk"));
        weights::save(&net, &p).unwrap();
        let h = weights::read_header(&p).unwrap();
        assert_eq!((h.name.as_str(), &h.config, h.input), (name, &net.config, graspsim::nets::Input::Depth));
        let loaded = weights::load(name, &p, &d).unwrap();
        let a = net.model.forward(input(&d)).into_data().try_into_vec::<f32>().unwrap();
        let b = loaded.model.forward(input(&d)).into_data().try_into_vec::<f32>().unwrap();
        assert!(a == b, "{name}: outputs differ after reload");
    }
}

#[test]
fn loading_another_nets_weights_names_both() {
    let d = Device::flex();
    let p = tmp("wrong-net.bpk");
    weights::save(&build("ggcnn", &d, 0).unwrap(), &p).unwrap();
    let e = weights::load("ggcnn2", &p, &d).err().unwrap();
    assert!(matches!(e, NetError::WrongNet { .. }), "{e}");
    let msg = e.to_string();
    assert!(msg.contains("wrong-net.bpk") && msg.contains("ggcnn2") && msg.contains("'ggcnn'"), "{msg}");
    let p = tmp("grconvnet-as-hggcnn.bpk");
    weights::save(&build("grconvnet", &d, 0).unwrap(), &p).unwrap();
    let e = weights::load("hggcnn-s", &p, &d).err().unwrap();
    assert!(matches!(e, NetError::WrongNet { .. }), "{e}");
    assert!(e.to_string().contains("'grconvnet'"), "{e}");
}

#[test]
fn truncated_file_is_a_clear_error() {
    let d = Device::flex();
    let p = tmp("full.bpk");
    weights::save(&build("ggcnn", &d, 0).unwrap(), &p).unwrap();
    let bytes = std::fs::read(&p).unwrap();
    for cut in [bytes.len() / 2, bytes.len() - 7, 10] {
        let q = tmp("truncated.bpk");
        std::fs::write(&q, &bytes[..cut]).unwrap();
        let e = weights::load("ggcnn", &q, &d).err().unwrap();
        let msg = e.to_string();
        assert!(msg.contains("truncated.bpk"), "cut {cut}: {msg}");
        assert!(!msg.contains('\n'), "one line: {msg}");
    }
}

#[test]
fn wrong_shapes_name_the_tensor_and_both_shapes() {
    let d = Device::flex();
    // A file that claims to be hggcnn-m but holds hggcnn-s tensors.
    let small = build("hggcnn-s", &d, 0).unwrap();
    let cfg_m = registry::config("hggcnn-m").unwrap();
    let p = tmp("shapes.bpk");
    weights::save_tagged(&small.model, "hggcnn-m", &cfg_m, graspsim::nets::Input::Depth, None, &p).unwrap();
    let e = weights::load("hggcnn-m", &p, &d).err().unwrap();
    match &e {
        NetError::ShapeMismatch { tensor, expected, found, .. } => {
            assert!(!tensor.is_empty());
            assert_ne!(expected, found);
        }
        other => panic!("expected a shape mismatch, got: {other}"),
    }
    assert!(e.to_string().contains("shapes.bpk"), "{e}");
}

#[test]
fn missing_file_and_garbage_are_errors() {
    let d = Device::flex();
    let e = weights::load("ggcnn", &tmp("nope.bpk"), &d).err().unwrap();
    assert!(e.to_string().contains("nope.bpk"), "{e}");
    let g = tmp("garbage.bpk");
    std::fs::write(&g, b"this is not a weight file at all").unwrap();
    let e = weights::load("ggcnn", &g, &d).err().unwrap();
    assert!(e.to_string().contains("garbage.bpk"), "{e}");
}
