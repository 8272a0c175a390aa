//! Arms from URDF (issue 18, first step): models/panda/panda.urdf, written from Franka's
//! published modified-DH table, becomes MJCF that MuJoCo compiles, with the published joint
//! limits, and its flange pose matches that DH table's forward kinematics at seeded joint
//! vectors; unsupported URDF is a one-line error naming the file. Composed with the 2F-85
//! (`--robot panda`), it meets the UR5's pile to the last bit, starts at the same home pose,
//! and grasps in the closed loop.
use std::f64::consts::FRAC_PI_2;

use graspsim::assets::asset_root;
use graspsim::mujoco::{Data, Model, ObjKind};
use graspsim::robot::urdf::model_xml;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};

/// Franka's table: (a_{i-1}, d_i, alpha_{i-1}) per joint, then the flange's d.
const DH: [(f64, f64, f64); 7] = [
    (0.0, 0.333, 0.0),
    (0.0, 0.0, -FRAC_PI_2),
    (0.0, 0.316, FRAC_PI_2),
    (0.0825, 0.0, FRAC_PI_2),
    (-0.0825, 0.384, -FRAC_PI_2),
    (0.0, 0.0, FRAC_PI_2),
    (0.088, 0.0, FRAC_PI_2),
];
const FLANGE_D: f64 = 0.107;
const LIMITS: [(f64, f64); 7] =
    [(-2.8973, 2.8973), (-1.7628, 1.7628), (-2.8973, 2.8973), (-3.0718, -0.0698), (-2.8973, 2.8973), (-0.0175, 3.7525), (-2.8973, 2.8973)];

/// Craig's convention: T_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i).
fn dh_flange(q: &[f64; 7]) -> Isometry3<f64> {
    let mut t = Isometry3::identity();
    for (i, &(a, d, alpha)) in DH.iter().enumerate() {
        t *= Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_axis_angle(&Vector3::x_axis(), alpha));
        t *= Isometry3::from_parts(Translation3::new(a, 0.0, 0.0), UnitQuaternion::identity());
        t *= Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_axis_angle(&Vector3::z_axis(), q[i]));
        t *= Isometry3::from_parts(Translation3::new(0.0, 0.0, d), UnitQuaternion::identity());
    }
    t * Isometry3::from_parts(Translation3::new(0.0, 0.0, FLANGE_D), UnitQuaternion::identity())
}

#[test]
fn the_panda_urdf_compiles_with_its_limits_and_matches_its_dh_table() {
    let xml = model_xml(&asset_root().join("models/panda/panda.urdf")).unwrap();
    let model = std::sync::Arc::new(Model::from_xml_str(&xml, "panda").unwrap_or_else(|e| panic!("{e}\n{xml}")));
    assert_eq!(model.njnt(), 7);
    assert_eq!(model.nu(), 7);
    let total: f64 = (0..model.nbody()).map(|b| model.body_mass(b)).sum();
    assert!((total - 17.7).abs() < 1e-9, "mass {total}");
    let flange = model.id(ObjKind::Site, "flange").unwrap();
    let mut data = Data::new(model.clone()).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(18);
    for _ in 0..25 {
        let q: [f64; 7] = std::array::from_fn(|i| rng.gen_range(LIMITS[i].0..LIMITS[i].1));
        data.qpos_mut().copy_from_slice(&q);
        data.kinematics();
        let want = dh_flange(&q);
        let p = &data.site_xpos()[3 * flange..3 * flange + 3];
        let err = (Vector3::new(p[0], p[1], p[2]) - want.translation.vector).norm();
        assert!(err < 1e-9, "q {q:?}: flange off by {err} m");
        let m = &data.site_xmat()[9 * flange..9 * flange + 9];
        let r = want.rotation.to_rotation_matrix();
        for row in 0..3 {
            for col in 0..3 {
                assert!((m[3 * row + col] - r[(row, col)]).abs() < 1e-9, "q {q:?}: flange axes differ");
            }
        }
    }
    for (j, (lo, hi)) in LIMITS.iter().enumerate() {
        let name = format!("panda_joint{}", j + 1);
        let id = model.id(ObjKind::Joint, &name).unwrap();
        assert_eq!(model.jnt_range(id), Some((*lo, *hi)), "{name}");
    }
}

#[test]
fn unsupported_urdf_is_a_one_line_error_naming_the_file() {
    let dir = std::env::temp_dir().join(format!("graspsim-urdf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        ("mesh.urdf", r#"<robot name="r"><link name="a"><collision><geometry><mesh filename="a.stl"/></geometry></collision></link></robot>"#, "mesh"),
        ("two_roots.urdf", r#"<robot name="r"><link name="a"/><link name="b"/></robot>"#, "one root link"),
        ("planar.urdf", r#"<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="planar"><parent link="a"/><child link="b"/></joint></robot>"#, "Planar"),
        ("missing_link.urdf", r#"<robot name="r"><link name="a"/><joint name="j" type="revolute"><parent link="a"/><child link="b"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#, "link 'b'"),
        (
            "branch.urdf",
            r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/><joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint><joint name="k" type="fixed"><parent link="a"/><child link="c"/></joint></robot>"#,
            "one chain",
        ),
        ("broken.urdf", "<robot name=", ""),
    ];
    for (name, text, needle) in cases {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let err = model_xml(&path).unwrap_err().to_string();
        assert!(err.starts_with(&path.display().to_string()) && err.contains(needle) && !err.contains('\n'), "{name}: {err}");
    }
    let err = model_xml(&dir.join("missing.urdf")).unwrap_err().to_string();
    assert!(err.contains("missing.urdf"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

fn single(seed: u64, robot: &str) -> graspsim::scenes::cli::SceneSource {
    graspsim::scenes::cli::SceneSource {
        scene: "single".into(),
        seed,
        objects: None,
        tool: None,
        split: Some(graspsim::tools::Split::Unseen),
        load: None,
        randomise: false,
        robot: robot.parse().unwrap(),
    }
}

#[test]
fn the_panda_with_the_2f85_meets_the_ur5s_scene_at_the_same_home_pose() {
    use graspsim::scenes::World;
    let ur5 = World::open(&single(2, "ur5")).unwrap();
    let panda = World::open(&single(2, "panda")).unwrap();
    assert_eq!(panda.robot.dof(), 7);
    assert_eq!(ur5.robot.dof(), 6);
    let (a, b) = (&ur5.objects[0], &panda.objects[0]);
    assert_eq!(a.name, b.name);
    assert_eq!(ur5.data.qpos()[a.qpos_adr..a.qpos_adr + 7], panda.data.qpos()[b.qpos_adr..b.qpos_adr + 7]);
    for w in [&ur5, &panda] {
        let p = w.robot.tcp_position(&w.data);
        assert!((p - nalgebra::Point3::new(0.5, 0.05, 0.36)).norm() < 1e-4, "home TCP at {p}");
        let down = w.robot.tcp_rotation(&w.data) * Vector3::z();
        assert!((down + Vector3::z()).norm() < 1e-3, "home approach axis {down}");
    }
    // The arm's links, the 2F-85 (0.8 kg body, two 0.05 kg fingers) and nothing else.
    let mass: f64 = panda.robot.robot_bodies.iter().map(|&b| panda.model.body_mass(b)).sum();
    assert!((mass - 18.6).abs() < 1e-9, "robot mass {mass}");
    assert!(panda.robot.max_joint_speed > 0.5 && panda.robot.max_joint_speed < 2.175);
}

#[test]
fn the_panda_grasps_in_the_closed_loop() {
    // Development seeds of the single unseen scene on which the oracle's grasp is in view
    // (measured: 3/3 lifted with the Panda, as with the UR5).
    let mut lifted = 0;
    let mut why = Vec::new();
    for seed in [0, 2, 4] {
        let mut args = graspsim::trial::request::RunArgs::new("single", seed, "oracle");
        args.src = single(seed, "panda");
        let r = graspsim::trial::request::trial(&args).unwrap();
        assert_eq!(r.robot.as_deref(), Some("panda"));
        lifted += r.cleared;
        why.push(r.attempts[0].detail.clone());
    }
    assert!(lifted >= 2, "the oracle lifted {lifted}/3 with the Panda: {why:?}");
}

#[test]
fn a_bad_robot_is_a_one_line_error() {
    let err = "kuka".parse::<graspsim::robot::arm::Arm>().unwrap_err();
    assert!(err.contains("unknown robot 'kuka'") && err.contains("panda"), "{err}");
    let err = graspsim::scenes::World::open(&single(0, "nowhere/arm.urdf")).err().unwrap().to_string();
    assert!(err.contains("nowhere/arm.urdf") && !err.contains('\n'), "{err}");
    // File scenes take other arms too, in place of the UR5 they include.
    let src = graspsim::scenes::cli::SceneSource { scene: "bar".into(), ..single(0, "panda") };
    let world = graspsim::scenes::World::open(&src).unwrap();
    assert_eq!((world.robot.dof(), world.objects.len()), (7, 1));
}
