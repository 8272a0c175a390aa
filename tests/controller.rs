//! The resolved-rate controller converges from seeded start poses without violating limits.
use graspsim::control::{gripper_yaw, nearest_gripper_yaw, ControllerConfig, ResolvedRate, TopDownPose};
use graspsim::control::kinematics::solve_ik;
use graspsim::mujoco::Data;
use graspsim::robot::{top_down_rotation, HOME_Q};
use graspsim::scenes::World;
use nalgebra::Point3;
use rand::{Rng, SeedableRng};

#[test]
fn converges_from_seeded_starts_within_2mm_and_1deg() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(42);
    for trial in 0..5 {
        let mut sim = World::from_model(graspsim::assets::load_scene("empty").unwrap()).unwrap();
        let robot = sim.robot.clone();
        let mut scratch = Data::new(sim.model.clone()).unwrap();
        // A random top-down start pose, placed by IK.
        let start = Point3::new(rng.gen_range(0.35..0.65), rng.gen_range(-0.2..0.2), rng.gen_range(0.1..0.4));
        let q0 = solve_ik(&mut scratch, &robot, robot.tcp_site, &start, &top_down_rotation(rng.gen_range(-1.5..1.5)), &HOME_Q).unwrap();
        robot.set_arm_q(&mut sim.data, &q0);
        sim.data.forward().unwrap();
        let current_yaw = gripper_yaw(&robot, &sim.data);
        let target = TopDownPose {
            position: Point3::new(rng.gen_range(0.35..0.65), rng.gen_range(-0.2..0.2), rng.gen_range(0.02..0.3)),
            yaw: nearest_gripper_yaw(rng.gen_range(-3.0..3.0), current_yaw),
        };
        let mut ctl = ResolvedRate::new(ControllerConfig::default(), &sim.data, &robot);
        let t_end = sim.data.time() + 6.0;
        let mut done = None;
        while sim.data.time() < t_end {
            let tr = ctl.step(&mut sim.data, &robot, &target, |_| {}).unwrap();
            let q = robot.arm_q(&sim.data);
            for i in 0..6 {
                let (lo, hi) = robot.limits[i];
                assert!(q[i] >= lo - 1e-6 && q[i] <= hi + 1e-6, "trial {trial}: joint {i} at {} outside [{lo}, {hi}]", q[i]);
            }
            if tr.position_error < 2e-3 && tr.angle_error < 1f64.to_radians() {
                done = Some(tr);
                break;
            }
        }
        let tr = done.unwrap_or_else(|| panic!("trial {trial}: did not converge to {target:?}"));
        // Settled, not just passing through: it stays there.
        for _ in 0..25 {
            let t = ctl.step(&mut sim.data, &robot, &target, |_| {}).unwrap();
            assert!(t.position_error < 2e-3 && t.angle_error < 1f64.to_radians(), "trial {trial} drifted: {t:?}");
        }
        assert!(tr.position_error.is_finite());
    }
}

#[test]
fn gripper_yaw_wraps_to_the_nearest_half_turn() {
    let pi = std::f64::consts::PI;
    assert!((nearest_gripper_yaw(pi - 0.1, 0.0) - (-0.1)).abs() < 1e-12);
    assert!((nearest_gripper_yaw(-pi + 0.2, 0.1) - 0.2).abs() < 1e-12);
    assert!((nearest_gripper_yaw(0.3, 0.0) - 0.3).abs() < 1e-12);
}
