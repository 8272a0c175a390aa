//! The weights in weights/ load and reach their rectangle-metric accuracy floor on a small,
//! freshly generated set of 81 images of unseen tools (seeds no dataset in weights/README.md uses),
//! rendered through the default d435 sensor the weights were trained on.
use std::path::Path;

use burn::tensor::Device;
use graspsim::dataset::generate::{generate, GenSpec};
use graspsim::dataset::loader::Dataset;
use graspsim::dataset::split::{select, SplitKind};
use graspsim::nets::weights;
use graspsim::tools::Split;
use graspsim::training::eval::evaluate;

/// Each shipped net and the accuracy it must reach here. Measured with the d435-trained weights:
/// hggcnn-s 68/80, ggcnn 61/80, ggcnn2 68/80 (the exact-depth weights before them: 64, 64 and 66
/// of 80 on exact-depth images); since the extra views put the camera, not the gripper, over the
/// tool (session 32): 68/79, 61/79 and 65/79. On 79 images the binomial σ is 3.9 points at 86 %,
/// 4.3 at 82 % and 4.7 at 77 %, so the floors (76 %, 72 %, 65 %) sit 2.3σ or more below the
/// measured rates; the 364-image unseen test set gives 89.6 / 79.4 / 81.3 % (weights/README.md).
const SHIPPED: [(&str, f64); 3] = [("hggcnn-s", 0.76), ("ggcnn", 0.65), ("ggcnn2", 0.72)];

#[test]
fn shipped_weights_reach_their_floor_on_unseen_tools() {
    let dir = std::env::temp_dir().join(format!("graspsim-shipped-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let spec = GenSpec { scene: "single".into(), count: 81, seed: 7_000_000, split: Split::Unseen, objects: None, rgb: false, views: 3, check_every: 0, sensor: graspsim::sensor::SensorSpec::resolve("d435").unwrap(), randomise: false, verify: None, layout: graspsim::dataset::loader::Layout::Cornell };
    generate(&spec, &dir, &|_| {}).unwrap();
    let data = Dataset::load(&dir).unwrap();
    let test = select(&data, SplitKind::Object, true).unwrap();
    assert_eq!(test.len(), 81);
    let device = Device::flex();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("weights");
    for (name, floor) in SHIPPED {
        let net = weights::load(name, &weights::default_path(&root, name), &device).unwrap_or_else(|e| panic!("{e}"));
        let r = evaluate(&net.model, net.input, &device, &data, &test, &|_| {});
        eprintln!("{name}: {}/{} = {:.1}%", r.overall.correct, r.overall.images, 100.0 * r.overall.accuracy);
        assert!(r.overall.images >= 20, "{name}: only {} images with labels", r.overall.images);
        assert!(r.overall.accuracy >= floor, "{name}: {:.1}% < {:.0}% on unseen tools", 100.0 * r.overall.accuracy, 100.0 * floor);
    }
}
