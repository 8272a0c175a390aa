//! The wrist sensor model on real renders: noise and quantisation on a flat table against the
//! model, stereo shadows on the documented side of a step, seeded frames, exact depth kept by
//! `ideal`, and bad sensor input.
mod common;

use std::process::Command;

use graspsim::robot::camera::{Frame, Renderer};
use graspsim::mujoco::Data;
use graspsim::sensor::{frame_seed, Sensor, SensorSpec};

/// The table seen straight down from `height` m by a camera at (0.5, 0.45), away from the arm;
/// `extra` adds bodies.
fn top_view(height: f64, extra: &str) -> (std::sync::Arc<graspsim::mujoco::Model>, Frame) {
    let model = common::scene_with(&format!(r#"<camera name="top" pos="0.5 0.45 {height}" xyaxes="1 0 0 0 1 0" fovy="45"/>{extra}"#));
    let mut data = Data::new(model.clone()).unwrap();
    data.forward().unwrap();
    let mut r = Renderer::new(&model, 300, 300).unwrap();
    let f = r.render(&mut data, "top").unwrap();
    (model, f)
}

/// Expected mean and standard deviation of round((z + σ·n) / u) · u for a standard normal n
/// (numerical integration): what a quantised noisy reading of depth z should show.
fn quantised_moments(z: f64, sigma: f64, u: f64) -> (f64, f64) {
    let (mut m0, mut m1, mut m2) = (0.0, 0.0, 0.0);
    let steps = 4000;
    for k in 0..=steps {
        let n = -6.0 + 12.0 * k as f64 / steps as f64;
        let w = (-0.5 * n * n).exp();
        let q = ((z + sigma * n) / u).round() * u;
        m0 += w;
        m1 += w * q;
        m2 += w * q * q;
    }
    let mean = m1 / m0;
    (mean, (m2 / m0 - mean * mean).max(0.0).sqrt())
}

fn moments(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    (m, (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n).sqrt())
}

#[test]
fn noise_and_quantisation_on_a_flat_table_match_the_model_at_three_distances() {
    let d435 = SensorSpec::resolve("d435").unwrap();
    // The same sensor without quantisation, to see the noise alone.
    let mut unquantised = d435.clone();
    unquantised.depth_unit_m = 0.0;
    // Camera heights chosen off the 1 mm grid so the quantisation shows.
    for height in [0.2504, 0.3507, 0.4502] {
        let (model, exact) = top_view(height, "");
        let centre: Vec<usize> = (100..200).flat_map(|r| (100..200).map(move |c| r * 300 + c)).collect();
        let z_true = centre.iter().map(|&i| exact.depth[i] as f64).sum::<f64>() / centre.len() as f64;
        let sigma = d435.axial_sigma(z_true, 0.0);
        // Noise alone: its standard deviation against the model's.
        let frame = Sensor::new(unquantised.clone(), &model).observe(&exact, None, frame_seed(1, 0));
        let errs: Vec<f64> = centre.iter().filter(|&&i| frame.depth[i] > 0.0).map(|&i| (frame.depth[i] - exact.depth[i]) as f64).collect();
        let (m, s) = moments(&errs);
        assert!(m.abs() < 0.1 * sigma, "{height} m: noise mean {m} against σ {sigma}");
        assert!((s / sigma - 1.0).abs() < 0.1, "{height} m: noise σ {s} against the model's {sigma}");
        // Noise and quantisation: every reading on the 1 mm grid, mean and spread as rounding
        // a Gaussian predicts.
        let frame = Sensor::new(d435.clone(), &model).observe(&exact, None, frame_seed(1, 0));
        let vals: Vec<f64> = centre.iter().map(|&i| frame.depth[i] as f64).filter(|&z| z > 0.0).collect();
        assert!(vals.len() > 9_900, "{height} m: {} of 10000 readings", vals.len());
        for z in &vals {
            let k = z / 0.001;
            assert!((k - k.round()).abs() < 1e-3, "{height} m: {z} is not a multiple of the 1 mm unit");
        }
        let (m, s) = moments(&vals);
        let (m_want, s_want) = quantised_moments(z_true, sigma, 0.001);
        assert!((m - m_want).abs() < 0.1 * s_want.max(1e-4), "{height} m: mean {m} against {m_want}");
        assert!((s / s_want - 1.0).abs() < 0.1, "{height} m: spread {s} against {s_want}");
    }
}

#[test]
fn stereo_shadow_falls_left_of_a_raised_block() {
    // A 30 mm tall block under a camera 0.4 m up: the second imager, 50 mm to the right,
    // cannot see the table just left of it: a band ≈ f·B·(1/0.37 − 1/0.40) ≈ 3.7 px wide.
    let block = r#"<body pos="0.5 0.45 0.015"><geom type="box" size="0.03 0.03 0.015" contype="0" conaffinity="0"/></body>"#;
    let (model, exact) = top_view(0.4, block);
    let mut spec = SensorSpec::resolve("d435").unwrap();
    // The shadow alone: no block-matching holes beside edges, no random holes.
    if let graspsim::sensor::spec::Edges::StereoShadow { edge_dropout, .. } = &mut spec.edges {
        *edge_dropout = 0.0;
    }
    spec.random_dropout = 0.0;
    let frame = Sensor::new(spec, &model).observe(&exact, None, frame_seed(2, 0));
    let row = 150;
    let line = &exact.depth[row * 300..(row + 1) * 300];
    let left = (0..300).find(|&u| line[u] < 0.38).expect("the block is in view");
    let right = (0..300).rev().find(|&u| line[u] < 0.38).unwrap();
    let holes = |from: usize, to: usize| (from..to).filter(|&u| frame.depth[row * 300 + u] == 0.0).count();
    assert!((3..=5).contains(&holes(left - 8, left)), "left of the block: {} holes", holes(left - 8, left));
    assert_eq!(holes(right + 1, right + 9), 0, "right of the block");
    assert_eq!(holes(left, right + 1), 0, "on the block");
}

#[test]
fn the_same_seed_gives_the_same_noisy_frame() {
    let (model, exact) = top_view(0.35, r#"<body pos="0.5 0.45 0.002"><geom type="box" size="0.05 0.003 0.002" material="steel" contype="0" conaffinity="0"/></body>"#);
    let sensor = Sensor::new(SensorSpec::resolve("d435").unwrap(), &model);
    let ids: Vec<i32> = {
        let mut data = Data::new(model.clone()).unwrap();
        data.forward().unwrap();
        Renderer::new(&model, 300, 300).unwrap().render_geom_ids(&mut data, "top").unwrap()
    };
    let a = sensor.observe(&exact, Some(&ids), frame_seed(9, 4));
    let b = sensor.observe(&exact, Some(&ids), frame_seed(9, 4));
    let c = sensor.observe(&exact, Some(&ids), frame_seed(9, 5));
    let bits = |f: &Frame| f.depth.iter().map(|z| z.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(a.rgb, b.rgb);
    assert_ne!(bits(&a), bits(&c));
    // The steel bar loses readings to glints; the matte table does not.
    let bar: Vec<usize> = (0..300 * 300).filter(|&i| ids[i] >= 0 && model.geom_reflectance(ids[i] as usize) > 0.0).collect();
    assert!(!bar.is_empty());
    let bar_holes = bar.iter().filter(|&&i| a.depth[i] == 0.0).count() as f64 / bar.len() as f64;
    assert!(bar_holes > 0.05, "steel bar: {bar_holes} of its pixels without depth");
}

#[test]
fn the_ideal_sensor_reports_the_exact_render() {
    let (model, exact) = top_view(0.3, "");
    let f = Sensor::new(SensorSpec::resolve("ideal").unwrap(), &model).observe(&exact, None, frame_seed(3, 0));
    assert_eq!(f.depth, exact.depth);
    assert_eq!(f.rgb, exact.rgb);
}

fn sim(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_sim")).args(args).output().unwrap()
}

#[test]
fn a_bad_sensor_name_or_file_is_a_one_line_error() {
    let out = sim(&["render", "--scene", "bar", "--sensor", "realsense9000", "--out", "/tmp/graspsim-never"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("unknown --sensor 'realsense9000'") && err.trim().lines().count() == 1, "{err}");
    let dir = std::env::temp_dir().join(format!("graspsim-sensor-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("broken.json");
    std::fs::write(&bad, r#"{"name": "x", "kind": "active-stereo", "min_range_m": 0.5, "max_range_m": 0.2}"#).unwrap();
    let out = sim(&["run", "--scene", "bar", "--sensor", bad.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("broken.json") && err.trim().lines().count() == 1, "{err}");
}

#[test]
fn colour_segmentation_recovers_the_tool_masks() {
    use graspsim::grasp::colour_seg::{segmented_depth, tool_mask};
    use graspsim::trial::sensing::WristSensing;
    // Single tools and a pile, through the d435 model's colour noise and exposure.
    for (scene, seed) in [("single", 3u64), ("single", 11), ("clutter", 4)] {
        let src = graspsim::scenes::cli::SceneSource { scene: scene.into(), seed, objects: None, tool: None, split: None, load: None, randomise: false, robot: Default::default() };
        let mut world = graspsim::scenes::World::open(&src).unwrap();
        let mut camera = WristSensing::new(&world, &SensorSpec::resolve("d435").unwrap(), 300, seed).unwrap();
        let cap = camera.capture(&mut world, true, true).unwrap();
        let labels = cap.labels.unwrap();
        let mask = tool_mask(&cap.frame.rgb, 300, 300);
        let inter = (0..300 * 300).filter(|&i| mask[i] && labels[i] >= 0).count() as f64;
        let union = (0..300 * 300).filter(|&i| mask[i] || labels[i] >= 0).count() as f64;
        assert!(union > 0.0 && inter / union >= 0.9, "{scene} seed {seed}: IoU {:.3}", inter / union);
        // The segmented depth: the tools stand above the table plane it fits.
        let seg = segmented_depth(&cap.frame).expect("enough table to fit");
        let tool_px = (0..300 * 300).find(|&i| mask[i] && labels[i] >= 0).unwrap();
        let table_px = (0..300 * 300).find(|&i| labels[i] < 0 && !mask[i]).unwrap();
        let (t, b) = (cap.exact.depth[tool_px], cap.exact.depth[table_px]);
        assert!((seg.depth[table_px] - b).abs() < 0.002, "table {} vs exact {b}", seg.depth[table_px]);
        assert!(seg.depth[tool_px] < seg.depth[table_px] && (seg.depth[tool_px] - t).abs() < 0.004, "tool {} vs exact {t}", seg.depth[tool_px]);
    }
}

/// A step that needs no colour renders once (the segmentation pass gives the depth): the
/// sensor's depth and the labels are the same bits as with the colour pass, on single tools
/// and a pile, and the frame carries no colour.
#[test]
fn frames_without_colour_have_the_same_depth() {
    use graspsim::trial::sensing::WristSensing;
    for (scene, seed) in [("single", 3u64), ("clutter", 4)] {
        let src = graspsim::scenes::cli::SceneSource { scene: scene.into(), seed, objects: None, tool: None, split: None, load: None, randomise: false, robot: Default::default() };
        let mut world = graspsim::scenes::World::open(&src).unwrap();
        let spec = SensorSpec::resolve("d435").unwrap();
        let mut with = WristSensing::new(&world, &spec, 300, seed).unwrap();
        let mut without = WristSensing::new(&world, &spec, 300, seed).unwrap();
        for want_labels in [true, false] {
            let a = with.capture(&mut world, want_labels, true).unwrap();
            let b = without.capture(&mut world, want_labels, false).unwrap();
            assert!(a.frame.rgb.len() == 3 * 300 * 300 && b.frame.rgb.is_empty());
            let bits = |f: &graspsim::robot::camera::Frame| f.depth.iter().map(|z| z.to_bits()).collect::<Vec<_>>();
            assert!(bits(&a.frame) == bits(&b.frame), "{scene} seed {seed}: the sensor's depth differs without colour");
            assert!(bits(&a.exact) == bits(&b.exact), "{scene} seed {seed}: the exact depth differs without colour");
            assert_eq!(a.labels, b.labels);
            assert!(a.frame.depth.iter().filter(|&&z| z == 0.0).count() > 100, "the d435 model made holes");
        }
    }
}

/// `sim bench` times the render passes and the sensor model, with colour and on depth alone.
#[test]
fn sim_bench_reports_the_sensor_model_with_and_without_colour() {
    let out = sim(&["bench", "--frames", "3", "--steps", "50", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(r["sensor"], "d435");
    for key in ["physics_steps_per_s", "ms_per_depth_rgb_frame", "ms_per_segmentation_render", "ms_per_sensor_model", "ms_per_sensor_model_depth_only"] {
        assert!(r[key].as_f64().is_some_and(|v| v > 0.0), "{key}: {}", r[key]);
    }
}
