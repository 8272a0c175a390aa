//! Domain randomisation: seeded draws within their ranges, applied to the compiled model
//! (physics and looks), recorded, and the wrist camera's mounting error hidden from the robot.
use graspsim::scenes::cli::SceneSource;
use graspsim::scenes::randomise::{FRICTION_SCALE, MASS_SCALE};
use graspsim::scenes::World;

fn open(seed: u64, randomise: bool) -> World {
    let src = SceneSource { scene: "clutter".into(), seed, objects: Some(3), tool: None, split: None, load: None, randomise };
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
    let c = cam.capture(&mut w, false).unwrap();
    // `exact` carries the camera's true pose; the sensor frame the believed (nominal) one.
    let believed_true = c.frame.pose * err;
    assert!((believed_true.translation.vector - c.exact.pose.translation.vector).norm() < 1e-9);
    assert!((c.frame.pose.translation.vector - c.exact.pose.translation.vector).norm() > 1e-4, "the mounting error moved the camera");
}
