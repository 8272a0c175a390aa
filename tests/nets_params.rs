//! Parameter counts, output shapes and determinism of every registered net.

use graspsim::nets::registry::trainable_params;
use burn::tensor::{Device, Tensor, TensorData};
use graspsim::nets::{build, registry};

#[test]
fn ggcnn_has_exactly_62420_parameters() {
    let net = build("ggcnn", &Device::flex(), 0).unwrap();
    assert_eq!(trainable_params(&net.model), 62_420);
}

#[test]
fn ggcnn2_has_exactly_66676_parameters() {
    let net = build("ggcnn2", &Device::flex(), 0).unwrap();
    assert_eq!(trainable_params(&net.model), 66_676);
}

#[test]
fn hggcnn_is_within_one_percent_of_the_paper() {
    let net = build("hggcnn", &Device::flex(), 0).unwrap();
    let n = trainable_params(&net.model) as f64;
    let paper = 8_806_986.0;
    assert!((n - paper).abs() / paper < 0.01, "hggcnn has {n} parameters");
    assert_eq!(n as usize, 8_802_630, "the count documented in hggcnn.rs");
}

#[test]
fn grconvnet_has_the_published_1900900_parameters_on_rgbd() {
    let d = Device::flex();
    let rgbd = graspsim::nets::registry::build_for("grconvnet", graspsim::nets::Input::Rgbd, &d, 0).unwrap();
    assert_eq!(trainable_params(&rgbd.model), 1_900_900);
    // Depth input: conv1 has 3·32·81 fewer weights.
    assert_eq!(trainable_params(&build("grconvnet", &d, 0).unwrap().model), 1_900_900 - 3 * 32 * 81);
}

#[test]
fn width_multiplier_shrinks_hggcnn() {
    let d = Device::flex();
    let full = trainable_params(&build("hggcnn", &d, 0).unwrap().model);
    let m = trainable_params(&build("hggcnn-m", &d, 0).unwrap().model);
    let s = trainable_params(&build("hggcnn-s", &d, 0).unwrap().model);
    assert!(s < m && m < full);
    let info = registry::info("hggcnn-s", &d).unwrap();
    let info_full = registry::info("hggcnn", &d).unwrap();
    assert!(info.macs * 10 < info_full.macs);
}

#[test]
fn ablations_differ_from_the_full_net() {
    let d = Device::flex();
    let full = trainable_params(&build("hggcnn", &d, 0).unwrap().model);
    for name in ["inception-ggcnn", "dense-ggcnn", "hggcnn-nose"] {
        assert_ne!(trainable_params(&build(name, &d, 0).unwrap().model), full, "{name}");
    }
}

#[test]
fn macs_at_300() {
    let d = Device::flex();
    let g = registry::info("ggcnn", &d).unwrap().macs;
    // conv 25.9M + 32M + 0.72M, convT 0.36M + 8M + 414.7M, heads 46.1M
    assert_eq!(g, 25_920_000 + 32_000_000 + 720_000 + 360_000 + 8_000_000 + 414_720_000 + 46_080_000);
    let g2 = registry::info("ggcnn2", &d).unwrap().macs;
    assert!((1_500_000_000..1_650_000_000).contains(&g2), "{g2}");
    let gr = registry::info("grconvnet", &d).unwrap().macs;
    // conv 233.3M + 737.3M + 737.3M, residual 10·829.4M, convT 737.3M + 747.1M + 7,514.8M, heads 46.1M
    let res: u64 = 10 * 75 * 75 * 128 * 128 * 9;
    let want = 233_280_000 + 737_280_000 + 737_280_000 + res + 737_280_000 + 151 * 151 * 64 * 32 * 16 + 301 * 301 * 32 * 32 * 81 + 46_080_000;
    assert_eq!(gr, want);
}

#[test]
fn unknown_net_is_an_error_naming_it() {
    let e = build("resnet", &Device::flex(), 0).err().unwrap().to_string();
    assert!(e.contains("resnet") && e.contains("ggcnn"), "{e}");
}

fn depth_input(d: &Device) -> Tensor<4> {
    let v: Vec<f32> = (0..300 * 300).map(|i| ((i % 300) as f32 * 0.01).sin() * 0.1).collect();
    Tensor::from_data(TensorData::new(v, [1, 1, 300, 300]), d)
}

#[test]
fn every_net_maps_300x300_to_four_300x300_maps_deterministically() {
    let d = Device::flex();
    for name in registry::names() {
        let net = build(name, &d, 1).unwrap();
        let a = net.model.forward(depth_input(&d));
        assert_eq!(a.dims(), [1, 4, 300, 300], "{name}");
        let b = net.model.forward(depth_input(&d));
        let (a, b) = (a.into_data().try_into_vec::<f32>().unwrap(), b.into_data().try_into_vec::<f32>().unwrap());
        assert!(a == b, "{name}: same input twice gave different outputs");
        assert!(a.iter().all(|v| v.is_finite()), "{name}");
    }
}

#[test]
fn same_seed_same_weights() {
    let d = Device::flex();
    let a = build("ggcnn", &d, 7).unwrap().model.forward(depth_input(&d)).into_data();
    let b = build("ggcnn", &d, 7).unwrap().model.forward(depth_input(&d)).into_data();
    assert_eq!(a.try_into_vec::<f32>().unwrap(), b.try_into_vec::<f32>().unwrap());
}

#[test]
fn regressor_has_the_counts_its_module_documents() {
    let d = Device::flex();
    // Convolutions 6,287,616, batch norms 4,032, FC 51,381,248 + 524,800 + 2,565.
    assert_eq!(trainable_params(&build("regressor", &d, 0).unwrap().model), 58_200_261);
    let rgb = graspsim::nets::registry::build_for("regressor", graspsim::nets::Input::Rgb, &d, 0).unwrap();
    assert_eq!(trainable_params(&rgb.model), 58_200_261 + 2 * 32 * 9);
    // The 300 → 224 resize, six 3×3 convolutions at 224, 112, …, 7, three FC layers.
    let resize = 300 * 300 * 224 + 224 * 300 * 224;
    let convs = 224 * 224 * 32 * 9 + [(112, 32, 64), (56, 64, 128), (28, 128, 256), (14, 256, 512), (7, 512, 1024)].iter().map(|&(s, i, o)| s * s * i * o * 9).sum::<u64>();
    let fc = 7 * 7 * 1024 * 1024 + 1024 * 512 + 512 * 5;
    assert_eq!(registry::info("regressor", &d).unwrap().macs, resize + convs + fc);
}
