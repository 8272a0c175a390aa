//! Training on a tiny generated set lowers the loss, checkpoints every epoch, and a resumed run
//! ends with exactly the weights of an uninterrupted one.
use std::path::PathBuf;

use burn::tensor::{Device, Tensor, TensorData};
use graspsim::dataset::generate::{generate, GenSpec};
use graspsim::dataset::split::SplitKind;
use graspsim::nets::train::{WidthLoss, WidthPixels};
use graspsim::nets::{weights, Backend, Input, NetGraspSource};
use graspsim::tools::Split;
use graspsim::training::checkpoint::Checkpoint;
use graspsim::training::objective::Penalties;
use graspsim::training::run::Quiet;
use graspsim::training::{train, TrainSpec};

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("graspsim-training-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `count` images of seen single tools through the d435, `views` per scene, from `seed`.
fn single_tools(count: usize, seed: u64, views: usize) -> GenSpec {
    GenSpec { scene: "single".into(), count, seed, split: Split::Seen, objects: None, rgb: false, views, check_every: 0, sensor: graspsim::sensor::SensorSpec::resolve("d435").unwrap(), randomise: false, verify: None, layout: graspsim::dataset::loader::Layout::Cornell }
}

fn spec(data: PathBuf, out: PathBuf, epochs: usize) -> TrainSpec {
    TrainSpec {
        net: "ggcnn".into(),
        input: Input::Depth,
        data: vec![data],
        epochs,
        batch: 4,
        seed: 3,
        lr: 3e-3,
        schedule: graspsim::training::schedule::LrSchedule::Constant,
        crop: 96,
        split: SplitKind::Image,
        backend: Backend::Cpu,
        out,
        penalties: Penalties::default(),
        steps_per_epoch: Some(10),
        max_val: 4,
        fresh: false,
        init: None,
        ema: None,
        width: WidthLoss::default(),
        min_label_quality: None,
        quality_target: graspsim::dataset::targets::QualityTarget::One,
    }
}

fn output(path: &std::path::Path) -> Vec<f32> {
    let d = Device::flex();
    let net = weights::load("ggcnn", path, &d).unwrap();
    let x: Vec<f32> = (0..96 * 96).map(|i| ((i % 97) as f32 * 0.01).sin() * 0.05).collect();
    net.model.forward(Tensor::from_data(TensorData::new(x, [1, 1, 96, 96]), &d)).into_data().try_into_vec::<f32>().unwrap()
}

#[test]
fn training_lowers_the_loss_and_resumes_exactly() {
    let root = tmp("run");
    let data = root.join("data");
    let g = single_tools(10, 900, 5);
    generate(&g, &data, &|_| {}).unwrap();

    // Uninterrupted: 3 epochs.
    let full = root.join("full.bpk");
    let out = train(&spec(data.clone(), full.clone(), 3), &mut Quiet).unwrap();
    let losses: Vec<f64> = out.state.history.iter().map(|e| e.loss).collect();
    eprintln!("losses {losses:?}");
    assert_eq!(losses.len(), 3);
    assert!(losses[2] < 0.85 * losses[0], "loss did not fall: {losses:?}");
    assert!(out.state.history.iter().all(|e| e.val_accuracy.is_some()));

    // Interrupted after 2 epochs, then resumed to 3.
    let part = root.join("part.bpk");
    train(&spec(data.clone(), part.clone(), 2), &mut Quiet).unwrap();
    let ck = Checkpoint::for_output(&part);
    assert!(ck.model_path(&ck.load_state().unwrap()).exists());
    assert_eq!(ck.load_state().unwrap().epochs_done, 2);
    let resumed = train(&spec(data.clone(), part.clone(), 3), &mut Quiet).unwrap();
    assert_eq!(resumed.resumed_from, Some(2));
    assert_eq!(resumed.state.steps, out.state.steps);
    for (a, b) in resumed.state.history.iter().zip(&out.state.history) {
        assert_eq!(a.loss, b.loss, "epoch {} loss differs after resume", a.epoch);
    }
    assert_eq!(output(&part), output(&full), "resumed weights differ from uninterrupted ones");

    // Fine-tuning (at a lower rate) starts from the given weights: its first epoch ends well
    // below the fresh run's first two.
    let mut ft = spec(data.clone(), root.join("ft.bpk"), 1);
    ft.init = { let c = Checkpoint::for_output(&full); Some(c.model_path(&c.load_state().unwrap())) }; // the last epoch's weights
    ft.lr = 3e-4;
    let tuned = train(&ft, &mut Quiet).unwrap();
    assert!(tuned.state.history[0].loss < 0.9 * losses[1], "fine-tuning {:?} vs fresh {losses:?}", tuned.state.history[0].loss);

    // A cosine schedule logs falling rates from the base rate down towards zero, and its
    // checkpoint does not resume under another length (its rates depend on it).
    let mut cos = spec(data.clone(), root.join("cos.bpk"), 3);
    cos.schedule = graspsim::training::schedule::LrSchedule::Cosine;
    let annealed = train(&cos, &mut Quiet).unwrap();
    let rates: Vec<f64> = annealed.state.history.iter().map(|e| e.lr).collect();
    assert!(rates[0] < 3e-3 && rates[0] > 0.9 * 3e-3 && rates[1] < rates[0] && rates[2] < 0.3 * rates[0], "rates {rates:?}");
    assert_ne!(output(&root.join("cos.bpk")), output(&full), "the schedule changed nothing");
    cos.epochs = 4;
    let e = train(&cos, &mut Quiet).err().expect("refuses another length under a schedule").to_string();
    assert!(e.contains(".ckpt") && e.contains("--fresh"), "{e}");

    // With an average of the weights (`--ema`), the same steps run (the same losses), the
    // average is what validates and is written, the last step's weights validate beside it, and
    // a resumed run averages on exactly where it stopped.
    let mut ema = spec(data.clone(), root.join("ema.bpk"), 3);
    ema.ema = Some(0.9);
    let averaged = train(&ema, &mut Quiet).unwrap();
    assert_eq!(averaged.state.history.iter().map(|e| e.loss).collect::<Vec<_>>(), losses, "averaging changed the steps");
    assert!(averaged.state.history.iter().all(|e| e.val_live.is_some() && e.val_accuracy.is_some()));
    assert_ne!(output(&root.join("ema.bpk")), output(&full), "the average is the last step's weights");
    let mut ema_part = spec(data.clone(), root.join("ema-part.bpk"), 2);
    ema_part.ema = Some(0.9);
    train(&ema_part, &mut Quiet).unwrap();
    ema_part.epochs = 3;
    assert_eq!(train(&ema_part, &mut Quiet).unwrap().resumed_from, Some(2));
    assert_eq!(output(&root.join("ema-part.bpk")), output(&root.join("ema.bpk")), "resumed average differs");
    ema_part.ema = Some(1.0);
    ema_part.fresh = true;
    let e = train(&ema_part, &mut Quiet).err().expect("refuses a decay of 1").to_string();
    assert!(e.contains("--ema 1"), "{e}");

    // Weighing the width map's error more changes what is learnt, and is part of the run's
    // identity (its checkpoint names it).
    let unweighted = root.join("w1.bpk");
    train(&spec(data.clone(), unweighted.clone(), 1), &mut Quiet).unwrap();
    let mut ww = spec(data.clone(), root.join("ww.bpk"), 1);
    ww.width.weight = 5.0;
    train(&ww, &mut Quiet).unwrap();
    assert_ne!(output(&root.join("ww.bpk")), output(&unweighted), "the width weight changed nothing");
    let saved = Checkpoint::for_output(&root.join("ww.bpk")).load_state().unwrap();
    assert_eq!(saved.fingerprint["width_weight"], 5.0);
    // So does averaging it over the grasp pixels only.
    let mut on_grasps = spec(data.clone(), root.join("wg.bpk"), 1);
    on_grasps.width.pixels = WidthPixels::Grasps;
    train(&on_grasps, &mut Quiet).unwrap();
    assert_ne!(output(&root.join("wg.bpk")), output(&unweighted), "the grasp-pixel width loss changed nothing");
    let saved = Checkpoint::for_output(&root.join("wg.bpk")).load_state().unwrap();
    assert_eq!(saved.fingerprint["width_pixels"], "grasps");
    assert!(saved.fingerprint.get("width_weight").is_none());

    // Keeping only labels that held in every try needs a set whose labels were checked.
    let mut strict = spec(data.clone(), root.join("strict.bpk"), 1);
    strict.min_label_quality = Some(1.0);
    let e = train(&strict, &mut Quiet).err().expect("an oracle set has no label qualities").to_string();
    assert!(e.contains("index.json") && e.contains("--verify"), "{e}");
    strict.min_label_quality = None;
    strict.quality_target = graspsim::dataset::targets::QualityTarget::Held;
    let e = train(&strict, &mut Quiet).err().expect("an oracle set has no label qualities").to_string();
    assert!(e.contains("--quality-target held"), "{e}");
    strict.quality_target = graspsim::dataset::targets::QualityTarget::One;
    strict.min_label_quality = Some(0.0);
    let e = train(&strict, &mut Quiet).err().expect("refuses a share of 0").to_string();
    assert!(e.contains("--min-label-quality 0"), "{e}");

    // A checkpoint of a different run is refused.
    let mut other = spec(data, part, 4);
    other.seed = 4;
    let e = train(&other, &mut Quiet).err().expect("refuses a foreign checkpoint").to_string();
    assert!(e.contains(".ckpt") && e.contains("--fresh"), "{e}");
}

#[test]
fn colour_input_trains_and_runs_and_needs_colour_images() {
    let root = tmp("rgbd");
    let data = root.join("data");
    let g = GenSpec { rgb: true, ..single_tools(10, 900, 5) };
    generate(&g, &data, &|_| {}).unwrap();
    let out = root.join("rgbd.bpk");
    let mut s = spec(data.clone(), out.clone(), 5);
    s.input = Input::Rgbd;
    let o = train(&s, &mut Quiet).unwrap();
    let losses: Vec<f64> = o.state.history.iter().map(|e| e.loss).collect();
    eprintln!("rgbd losses {losses:?}");
    assert!(losses[4] < 0.85 * losses[0], "loss did not fall: {losses:?}");
    let header = weights::read_header(&out).unwrap();
    assert_eq!(header.input, Input::Rgbd);
    // The weights say which sensor the training images came from.
    assert_eq!(header.trained_on.as_deref(), Some("d435"));

    // The weights bring their input with them: a grasp source built from them wants colour.
    let mut src = NetGraspSource::new("ggcnn", Some(&out), Backend::Cpu).unwrap();
    assert_eq!(src.net.input, Input::Rgbd);
    let depth = vec![0.4f32; 300 * 300];
    let e = src.raw(&depth).err().expect("no colour given").to_string();
    assert!(e.contains("colour"), "{e}");
    let rgb = vec![128u8; 3 * 300 * 300];
    assert_eq!(src.raw_image(&depth, Some(&rgb)).unwrap().len(), 4 * 300 * 300);

    // A depth-only set cannot train a colour net: the error names the missing image.
    let plain = root.join("plain");
    let g = GenSpec { rgb: false, count: 2, ..g };
    generate(&g, &plain, &|_| {}).unwrap();
    let mut s = spec(plain, root.join("x.bpk"), 1);
    s.input = Input::Rgb;
    let e = train(&s, &mut Quiet).err().expect("refuses a set without colour").to_string();
    assert!(e.contains("r.png") && e.contains("--rgb"), "{e}");
}

#[test]
fn the_regressor_trains_on_one_drawn_rectangle_per_image_and_refuses_crops_and_code_penalties() {
    let root = tmp("regressor");
    let data = root.join("data");
    let g = single_tools(6, 910, 4);
    generate(&g, &data, &|_| {}).unwrap();
    let mut s = spec(data.clone(), root.join("regressor.bpk"), 2);
    s.net = "regressor".into();
    s.crop = 300;
    s.lr = 1e-5;
    s.steps_per_epoch = Some(6);
    let o = train(&s, &mut Quiet).unwrap();
    let losses: Vec<f64> = o.state.history.iter().map(|e| e.loss).collect();
    eprintln!("regressor losses {losses:?}");
    assert!(losses[1] < 0.7 * losses[0], "loss did not fall: {losses:?}");
    assert!(o.state.history.iter().all(|e| e.val_accuracy.is_some()), "validated through its drawn maps");
    let src = NetGraspSource::new("regressor", Some(&root.join("regressor.bpk")), Backend::Cpu).unwrap();
    assert_eq!(src.net.name, "regressor");

    let mut cropped = s.clone();
    cropped.crop = 96;
    let e = train(&cropped, &mut Quiet).err().expect("refuses a crop").to_string();
    assert!(e.contains("--crop 96") && e.contains("--crop 300"), "{e}");
    let mut sparse = s;
    sparse.penalties.sparse = 0.1;
    let e = train(&sparse, &mut Quiet).err().expect("refuses a code penalty").to_string();
    assert!(e.contains("--sparse") && e.contains("regressor"), "{e}");
}
