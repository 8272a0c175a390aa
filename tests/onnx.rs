//! ONNX grasp nets, run by tract: a GG-CNN that PyTorch exported (tests/fixtures/ggcnn.onnx,
//! made by make_pytorch_fixture.py) gives what the Burn net with the same state dict gives; our
//! own nets exported with `to_onnx` give what they give in Burn; files that are not grasp nets
//! are refused with one line naming the file; and an exported net grasps in closed loop as the
//! Burn net does.

use std::path::{Path, PathBuf};

use burn::tensor::{Device, Tensor, TensorData};
use graspsim::nets::onnx::graph::Graph;
use graspsim::nets::onnx::{to_onnx, OnnxNet};
use graspsim::nets::{weights, INPUT_SIZE};

mod common;

const S: usize = INPUT_SIZE;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(name)
}

fn shipped(net: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("weights").join(format!("{net}.bpk"))
}

fn tmp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("graspsim-onnx-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A pre-processed depth plane: a tilted table with two bars on it, values within ±1.
fn input_plane() -> Vec<f32> {
    let mut x = vec![0.0f32; S * S];
    for r in 0..S {
        for c in 0..S {
            let mut v = 0.02 * (r as f32 / S as f32 - 0.5) + 0.01 * (c as f32 * 0.05).sin();
            if (120..135).contains(&r) && (60..240).contains(&c) || (40..220).contains(&r) && (200..212).contains(&c) {
                v -= 0.03;
            }
            x[r * S + c] = v;
        }
    }
    x
}

fn burn_forward(net: &graspsim::nets::Net, x: &[f32]) -> Vec<f32> {
    let d = Device::flex();
    let t = Tensor::<4>::from_data(TensorData::new(x.to_vec(), [1, 1, S, S]), &d);
    net.forward(t).into_data().try_into_vec::<f32>().unwrap()
}

fn max_diff(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f32::max)
}

#[test]
fn pytorch_exported_ggcnn_matches_the_burn_net_with_its_state_dict() {
    let d = Device::flex();
    let burn = graspsim::nets::import::import_pytorch("ggcnn", &fixture("ggcnn.pt"), &d).unwrap();
    let onnx = OnnxNet::load(&fixture("ggcnn.onnx")).unwrap();
    let x = input_plane();
    let want = burn_forward(&burn, &x);
    let got = onnx.forward(x).unwrap();
    let diff = max_diff(&got, &want);
    let scale = want.iter().fold(0.0f32, |m, v| m.max(v.abs()));
    assert!(scale > 1e-3, "the fixture's outputs are all but zero ({scale})");
    assert!(diff < 1e-4, "max abs diff {diff} (outputs up to {scale})");
}

fn round_trip(net_name: &str) {
    let d = Device::flex();
    let net = weights::load(net_name, &shipped(net_name), &d).unwrap();
    let bytes = to_onnx(&net);
    let onnx = OnnxNet::from_bytes(&bytes, Path::new(&format!("{net_name}.onnx"))).unwrap();
    let x = input_plane();
    let want = burn_forward(&net, &x);
    let got = onnx.forward(x).unwrap();
    let diff = max_diff(&got, &want);
    assert!(diff < 2e-4, "{net_name}: max abs diff {diff} between tract on the export and Burn");
}

#[test]
fn exported_ggcnn_runs_as_in_burn() {
    round_trip("ggcnn");
}

#[test]
fn exported_ggcnn2_runs_as_in_burn() {
    round_trip("ggcnn2");
}

#[test]
fn exported_hggcnn_runs_as_in_burn() {
    round_trip("hggcnn-s");
}

#[test]
fn exported_grconvnet_runs_as_in_burn() {
    // Seeded weights with batch-norm statistics that are not the identity, so the export's
    // BatchNormalization nodes and residual sums are checked, not skipped.
    let d = Device::flex();
    let mut net = graspsim::nets::build("grconvnet", &d, 4).unwrap();
    if let graspsim::nets::AnyNet::GrConvNet(m) = &mut net.model {
        let mut k = 0.0f32;
        for bn in [&mut m.bn1, &mut m.bn2, &mut m.bn3, &mut m.res2.bn1, &mut m.res5.bn2, &mut m.bn4, &mut m.bn5] {
            k += 1.0;
            let [c] = bn.running_mean.value().dims();
            let mean: Vec<f32> = (0..c).map(|i| 0.01 * k * ((i % 7) as f32 - 3.0)).collect();
            let var: Vec<f32> = (0..c).map(|i| 0.5 + 0.1 * ((i + k as usize) % 5) as f32).collect();
            bn.running_mean = burn::module::RunningState::new(Tensor::from_data(TensorData::new(mean, [c]), &d));
            bn.running_var = burn::module::RunningState::new(Tensor::from_data(TensorData::new(var, [c]), &d));
        }
    }
    let bytes = to_onnx(&net);
    let onnx = OnnxNet::from_bytes(&bytes, Path::new("grconvnet.onnx")).unwrap();
    let x = input_plane();
    let want = burn_forward(&net, &x);
    let got = onnx.forward(x).unwrap();
    let diff = max_diff(&got, &want);
    let scale = want.iter().fold(0.0f32, |m, v| m.max(v.abs()));
    assert!(diff < 2e-4 * scale.max(1.0), "grconvnet: max abs diff {diff} (outputs up to {scale})");
}

#[test]
fn exported_regressor_runs_as_in_burn() {
    // Seeded weights and batch-norm statistics that are not the identity; the export ends at
    // the five outputs, which the runtime draws into maps as the Burn net does.
    let d = Device::flex();
    let mut net = graspsim::nets::build("regressor", &d, 6).unwrap();
    if let graspsim::nets::AnyNet::Regressor(m) = &mut net.model {
        for (k, bn) in m.norms.iter_mut().enumerate() {
            let [c] = bn.running_mean.value().dims();
            let mean: Vec<f32> = (0..c).map(|i| 0.02 * (k as f32 + 1.0) * ((i % 5) as f32 - 2.0)).collect();
            let var: Vec<f32> = (0..c).map(|i| 0.6 + 0.1 * ((i + k) % 4) as f32).collect();
            bn.running_mean = burn::module::RunningState::new(Tensor::from_data(TensorData::new(mean, [c]), &d));
            bn.running_var = burn::module::RunningState::new(Tensor::from_data(TensorData::new(var, [c]), &d));
        }
    }
    let onnx = OnnxNet::from_bytes(&to_onnx(&net), Path::new("regressor.onnx")).unwrap();
    let x = input_plane();
    let t = Tensor::<4>::from_data(TensorData::new(x.clone(), [1, 1, S, S]), &d);
    let graspsim::nets::AnyNet::Regressor(m) = &net.model else { unreachable!() };
    let want = net.kernels.run(|| m.regress(t)).into_data().try_into_vec::<f32>().unwrap();
    let got = onnx.outputs(x.clone()).unwrap();
    let scale = want.iter().fold(0.0f32, |m, v| m.max(v.abs()));
    assert!(scale > 1e-3, "the outputs are all but zero ({scale})");
    assert!(max_diff(&got, &want) < 1e-4 * scale.max(1.0), "regressor: {got:?} against Burn's {want:?}");
    let maps = max_diff(&onnx.forward(x.clone()).unwrap(), &burn_forward(&net, &x));
    assert!(maps < 1e-3, "regressor: the drawn maps differ by {maps}");
}

/// A model with GG-CNN's input and a single `[1, 1, 300, 300]` output: not a grasp net.
fn one_output_model() -> Vec<u8> {
    use prost::Message;
    let mut g = Graph::default();
    let x = g.input("input", &[1, 1, S, S]);
    let y = g.relu(&x);
    g.output(&y, "pos", &[1, 1, S, S]);
    g.into_model("one-output", "").encode_to_vec()
}

#[test]
fn files_that_are_not_grasp_nets_get_one_line_naming_them() {
    let dir = tmp_dir("bad");
    let wrong = dir.join("wrong-outputs.onnx");
    std::fs::write(&wrong, one_output_model()).unwrap();
    let garbage = dir.join("garbage.onnx");
    std::fs::write(&garbage, b"this is not protobuf at all \xff\xfe").unwrap();
    for (file, says) in [(&wrong, "not GG-CNN's"), (&garbage, "not a readable ONNX model"), (&dir.join("missing.onnx"), "")] {
        let grasp = format!("onnx:{}", file.display());
        let out = common::sim(&["run", "--scene", "single", "--seed", "1", "--grasp", &grasp], &dir);
        let err = common::one_line_error(&out);
        assert!(err.contains(&file.display().to_string()) && err.contains(says), "{err}");
    }
    let e = OnnxNet::load(&wrong).err().unwrap();
    assert!(e.contains("[1, 1, 300, 300]"), "{e}");
}

#[test]
fn an_exported_net_grasps_in_closed_loop_as_the_burn_net_does() {
    let dir = tmp_dir("loop");
    let file = dir.join("ggcnn.onnx");
    let out = common::sim(&["nets", "--export", "ggcnn", "--out", file.to_str().unwrap()], &dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let grasp = format!("onnx:{}", file.display());
    let sweep = |source: &str, name: &str| {
        let results = dir.join(name);
        let args = ["batch", "--scene", "single", "--split", "unseen", "--trials", "4", "--seed", "21", "--grasp", source, "--jobs", "2", "--quiet", "--out"];
        let out = common::sim(&[&args[..], &[results.to_str().unwrap()]].concat(), &dir);
        assert!(out.status.success(), "{source}: {}", String::from_utf8_lossy(&out.stderr));
        common::results(&results)
    };
    let burn = sweep("ggcnn", "burn.jsonl");
    let onnx = sweep(&grasp, "onnx.jsonl");
    assert_eq!(burn.len(), 4);
    // The maps agree to ~1e-4, not bit for bit, and a closed loop carries any difference into
    // the next frame, so the grasps drift apart by millimetres; the outcomes should not.
    for (b, o) in burn.iter().zip(&onnx) {
        assert_eq!(o["grasp"], serde_json::json!(grasp));
        assert_eq!(b["cleared"], o["cleared"], "trial {}: {b} vs {o}", b["trial"]);
    }
    assert!(burn.iter().any(|b| b["cleared"] == 1), "no trial succeeded, so the comparison shows nothing");
}
