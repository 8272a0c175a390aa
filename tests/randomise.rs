//! Domain randomisation: seeded draws within their ranges, applied to the compiled model
//! (physics and looks), recorded, and the wrist camera's mounting error hidden from the robot.
use graspsim::scenes::cli::SceneSource;
use graspsim::scenes::randomise::{FRICTION_SCALE, MASS_SCALE};
use graspsim::scenes::World;

fn open(seed: u64, randomise: bool) -> World {
    let src = SceneSource { scene: "clutter".into(), seed, objects: Some(3), tool: None, split: None, load: None, randomise, robot: Default::default() };
    World::open(&src).unwrap()
}

#[test]
fn randomisation_is_seeded_recorded_and_applied() {
    let plain = open(21, false);
    let a = open(21, true);
    let b = open(21, true);
    assert!(plain.randomisation().is_none());
    let r = a.randomisation().cloned().expect("drawn");
    assert_eq!(Some(&r), b.randomisation());
    assert_ne!(Some(&r), open(22, true).randomisation());
    assert_eq!(r.mass_scale.len(), 3);
    for (k, o) in a.objects.iter().enumerate() {
        let (m0, m1) = (plain.model.body_mass(o.body), a.model.body_mass(o.body));
        assert!((m1 / m0 - r.mass_scale[k]).abs() < 1e-9, "mass {m1} vs {m0} × {}", r.mass_scale[k]);
        assert!((MASS_SCALE.0..MASS_SCALE.1).contains(&r.mass_scale[k]));
        assert!((FRICTION_SCALE.0..FRICTION_SCALE.1).contains(&r.friction_scale[k]));
    }
    // The same seed settles to the same state, whatever the randomisation did to it.
    assert_eq!(a.data.qpos().iter().map(|x| x.to_bits()).collect::<Vec<_>>(), b.data.qpos().iter().map(|x| x.to_bits()).collect::<Vec<_>>());
}

#[test]
fn the_robot_believes_the_nominal_camera_mounting() {
    use graspsim::sensor::SensorSpec;
    use graspsim::trial::sensing::WristSensing;
    let mut w = open(5, true);
    let err = w.randomisation().unwrap().camera_error();
    let mut cam = WristSensing::new(&w, &SensorSpec::resolve("ideal").unwrap(), 64, 5).unwrap();
    let c = cam.capture(&mut w, false, false).unwrap();
    // `exact` carries the camera's true pose; the sensor frame the believed (nominal) one.
    let believed_true = c.frame.pose * err;
    assert!((believed_true.translation.vector - c.exact.pose.translation.vector).norm() < 1e-9);
    assert!((c.frame.pose.translation.vector - c.exact.pose.translation.vector).norm() > 1e-4, "the mounting error moved the camera");
}

const W: usize = 160;

/// Brightness (max of R, G, B) of each pixel of a top-down render that shows the table (None
/// elsewhere), row by row, `W` wide.
fn table_pixels(w: &mut World) -> Vec<Option<f32>> {
    use graspsim::mujoco::ObjKind;
    use graspsim::robot::camera::Renderer;
    let mut r = Renderer::new(&w.model, W, 120).unwrap();
    let f = r.render(&mut w.data, graspsim::scenes::TOP_CAMERA).unwrap();
    let ids = r.render_geom_ids(&mut w.data, graspsim::scenes::TOP_CAMERA).unwrap();
    let table = w.model.id(ObjKind::Geom, "table").unwrap() as i32;
    ids.iter()
        .enumerate()
        .map(|(i, &g)| {
            (g == table).then(|| *f.rgb[3 * i..3 * i + 3].iter().max().unwrap() as f32 / 255.0)
        })
        .collect()
}

/// Mean brightness range inside 8 × 8 blocks of table pixels: near zero for a flat colour under
/// smooth lighting, a good part of the contrast for a pattern of millimetres.
fn texture_range(px: &[Option<f32>]) -> f32 {
    let rows = px.len() / W;
    let mut ranges = Vec::new();
    for by in (0..rows - 8).step_by(8) {
        for bx in (0..W - 8).step_by(8) {
            let block: Option<Vec<f32>> = (0..64).map(|k| px[(by + k / 8) * W + bx + k % 8]).collect();
            if let Some(b) = block {
                ranges.push(b.iter().cloned().fold(f32::MIN, f32::max) - b.iter().cloned().fold(f32::MAX, f32::min));
            }
        }
    }
    ranges.iter().sum::<f32>() / ranges.len() as f32
}

#[test]
fn a_randomised_table_is_textured() {
    for seed in 21..=26 {
        let plain = texture_range(&table_pixels(&mut open(seed, false)));
        let mut w = open(seed, true);
        let t = w.randomisation().unwrap().table_texture.clone().expect("a texture is drawn");
        let textured = texture_range(&table_pixels(&mut w));
        eprintln!("seed {seed}: brightness range in 8 px blocks: plain {plain:.4}, {:?} (contrast {:.2}, {:.1} mm) {textured:.4}", t.pattern, t.contrast, t.period_mm);
        assert!(plain < 0.03, "seed {seed}: the plain table is one flat colour (range {plain})");
        assert!(textured > plain + 0.05 * t.contrast, "seed {seed}: the texture shows (range {textured}, contrast {})", t.contrast);
    }
}

#[test]
fn levelling_on_the_table_removes_the_mounting_errors_tilt_and_height() {
    use graspsim::robot::table_calibration::levelled_pose;
    use graspsim::sensor::SensorSpec;
    use graspsim::trial::sensing::WristSensing;
    for seed in [5, 6, 7] {
        let mut w = open(seed, true);
        let mut cam = WristSensing::new(&w, &SensorSpec::resolve("d435").unwrap(), 300, seed).unwrap();
        let c = cam.capture(&mut w, false, false).unwrap();
        // Heights the believed pose gives the table (its top is z = 0): the mean reading of
        // a 21 × 21 patch at each corner of the view, the worst of the four.
        let table_z = |f: &graspsim::robot::camera::Frame| {
            let corners = [(20, 20), (280, 20), (20, 280), (280, 280)];
            let patch = |(u0, v0): (usize, usize)| {
                let z: Vec<f64> = (0..21 * 21).filter_map(|k| f.deproject(u0 - 10 + k % 21, v0 - 10 + k / 21)).map(|p| p.z).collect();
                (z.iter().sum::<f64>() / z.len() as f64).abs()
            };
            corners.into_iter().map(patch).fold(0.0, f64::max)
        };
        let (pose, fit) = levelled_pose(&c.frame).expect("the wrist camera sees the table");
        let fixed = graspsim::robot::camera::Frame { pose, ..c.frame.clone() };
        let (before, after) = (table_z(&c.frame), table_z(&fixed));
        eprintln!("seed {seed}: table corners off by {:.2} mm before, {:.2} mm after ({fit:?})", before * 1e3, after * 1e3);
        assert!(after < 0.3e-3, "seed {seed}: the levelled table is {after} m off z = 0");
        assert!(after < before, "seed {seed}: levelling made it worse ({before} → {after})");
    }
}
