//! MuJoCo's flange pose against UR5 DH forward kinematics computed here with nalgebra.
use graspsim::mujoco::{Data, ObjKind};
use graspsim::robot::Robot;
use graspsim::assets::load_scene;
use nalgebra::{Isometry3, Matrix4, Rotation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use std::sync::Arc;

/// Standard DH table of the UR5: (d, a, alpha).
const DH: [(f64, f64, f64); 6] = [
    (0.089159, 0.0, std::f64::consts::FRAC_PI_2),
    (0.0, -0.425, 0.0),
    (0.0, -0.39225, 0.0),
    (0.10915, 0.0, std::f64::consts::FRAC_PI_2),
    (0.09465, 0.0, -std::f64::consts::FRAC_PI_2),
    (0.0823, 0.0, 0.0),
];

fn dh_fk(q: &[f64; 6]) -> Matrix4<f64> {
    let mut t = Matrix4::identity();
    for (i, &(d, a, alpha)) in DH.iter().enumerate() {
        let (ct, st) = (q[i].cos(), q[i].sin());
        let (ca, sa) = (alpha.cos(), alpha.sin());
        #[rustfmt::skip]
        let a_i = Matrix4::new(
            ct, -st * ca,  st * sa, a * ct,
            st,  ct * ca, -ct * sa, a * st,
            0.0,      sa,       ca,      d,
            0.0,     0.0,      0.0,    1.0,
        );
        t *= a_i;
    }
    t
}

#[test]
fn flange_matches_dh_forward_kinematics() {
    let model = Arc::new(load_scene("empty").unwrap());
    let robot = Robot::for_model(&model).unwrap();
    let mut data = Data::new(model.clone()).unwrap();
    let flange = model.id(ObjKind::Site, "flange").unwrap();
    // The model mounts the base at the world origin turned half a turn about z.
    let world_from_base = Isometry3::rotation(Vector3::z() * std::f64::consts::PI).to_homogeneous();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    for trial in 0..25 {
        let mut q = [0.0; 6];
        for (i, qi) in q.iter_mut().enumerate() {
            let lim = if i == 2 { 3.1 } else { 6.2 };
            *qi = rng.gen_range(-lim..lim);
        }
        robot.set_arm_q(&mut data, &q);
        data.kinematics();
        let expected = world_from_base * dh_fk(&q);
        let p = &data.site_xpos()[3 * flange..3 * flange + 3];
        let m = &data.site_xmat()[9 * flange..9 * flange + 9];
        let pos_err = (Vector3::new(p[0], p[1], p[2]) - expected.fixed_view::<3, 1>(0, 3)).norm();
        let r_mj = Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_row_slice(m));
        let r_dh = Rotation3::from_matrix_unchecked(expected.fixed_view::<3, 3>(0, 0).into_owned());
        let ang_err = UnitQuaternion::from_rotation_matrix(&r_mj).angle_to(&UnitQuaternion::from_rotation_matrix(&r_dh)).to_degrees();
        assert!(pos_err < 1e-3, "trial {trial} q={q:?}: position error {:.4} mm", pos_err * 1e3);
        assert!(ang_err < 0.1, "trial {trial} q={q:?}: orientation error {ang_err:.4} deg");
    }
}

#[test]
fn ik_reaches_top_down_poses() {
    let model = Arc::new(load_scene("empty").unwrap());
    let robot = Robot::for_model(&model).unwrap();
    let mut scratch = Data::new(model.clone()).unwrap();
    for (x, y, z, yaw) in [(0.5, 0.0, 0.05, 0.0), (0.4, 0.15, 0.2, 0.7), (0.6, -0.15, 0.01, -1.2)] {
        let target = nalgebra::Point3::new(x, y, z);
        let rot = graspsim::robot::top_down_rotation(yaw);
        let q = graspsim::control::kinematics::solve_ik(&mut scratch, &robot, robot.tcp_site, &target, &rot, &graspsim::robot::HOME_Q).unwrap();
        robot.set_arm_q(&mut scratch, &q);
        scratch.kinematics();
        assert!((robot.tcp_position(&scratch) - target).norm() < 1e-4);
        let r = UnitQuaternion::from_rotation_matrix(&robot.tcp_rotation(&scratch));
        assert!(r.angle_to(&UnitQuaternion::from_rotation_matrix(&rot)) < 1e-3);
    }
}
