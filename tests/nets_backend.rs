//! Backend selection; CPU/wgpu equivalence when built with `--features wgpu`.

use graspsim::nets::Backend;

#[test]
fn backend_names_parse() {
    assert_eq!("cpu".parse::<Backend>().unwrap(), Backend::Cpu);
    assert_eq!("wgpu".parse::<Backend>().unwrap(), Backend::Wgpu);
    assert!("cuda".parse::<Backend>().unwrap_err().to_string().contains("cuda"));
    assert!(Backend::Cpu.device().is_ok());
}

#[cfg(not(feature = "wgpu"))]
#[test]
fn wgpu_without_the_feature_is_a_clear_error() {
    let e = Backend::Wgpu.device().err().unwrap().to_string();
    assert!(e.contains("wgpu") && e.contains("--features wgpu"), "{e}");
}

#[cfg(feature = "wgpu")]
#[test]
fn every_net_agrees_on_cpu_and_wgpu_within_1e_4() {
    use burn::tensor::{Tensor, TensorData};
    use graspsim::nets::{build, registry};
    let cpu = Backend::Cpu.device().unwrap();
    let gpu = Backend::Wgpu.device().expect("a wgpu adapter (lavapipe: apt-get install mesa-vulkan-drivers)");
    let v: Vec<f32> = (0..300 * 300).map(|i| ((i % 331) as f32 * 0.03).sin() * 0.2).collect();
    for name in registry::names() {
        let run = |d: &burn::tensor::Device| {
            let net = build(name, d, 4).unwrap();
            let x = Tensor::<4>::from_data(TensorData::new(v.clone(), [1, 1, 300, 300]), d);
            net.model.forward(x).into_data().try_into_vec::<f32>().unwrap()
        };
        let (a, b) = (run(&cpu), run(&gpu));
        let diff = a.iter().zip(&b).map(|(p, q)| (p - q).abs()).fold(0.0f32, f32::max);
        assert!(diff < 1e-4, "{name}: cpu vs wgpu max abs diff {diff}");
    }
}
