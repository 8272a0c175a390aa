//! Every tool type is graspable by the real UR5 + 2F-85: a scripted search over grasp poses
//! around the tool's grasp hint finds one where the gripper lifts the tool 10 cm and holds it
//! 2 s by contact and friction.
use graspsim::control::kinematics::solve_ik;
use graspsim::control::motion::{hold, move_joints};
use graspsim::mujoco::Data;
use graspsim::robot::{top_down_rotation, HOME_Q};
use graspsim::scenes::cli::SceneSource;
use graspsim::robot::gripper::GRASP_TCP_ABOVE_FLOOR;
use graspsim::trial::judge::held_object;
use graspsim::scenes::World;
use nalgebra::{Point3, Quaternion, UnitQuaternion, Vector3};

/// Pick at (x, y) with the fingers closing along `yaw`: approach, descend, close, lift 10 cm,
/// hold 2 s. True if the tool is still between the pads, 10 cm up.
fn scripted_pick(world: &mut World, x: f64, y: f64, yaw: f64, opening: f64) -> bool {
    let robot = world.robot.clone();
    let mut scratch = Data::new(world.model.clone()).unwrap();
    let rot = top_down_rotation(yaw);
    let z = GRASP_TCP_ABOVE_FLOOR;
    let Ok(above) = solve_ik(&mut scratch, &robot, robot.tcp_site, &Point3::new(x, y, 0.12), &rot, &HOME_Q) else { return false };
    let Ok(at) = solve_ik(&mut scratch, &robot, robot.tcp_site, &Point3::new(x, y, z), &rot, &above) else { return false };
    let Ok(up) = solve_ik(&mut scratch, &robot, robot.tcp_site, &Point3::new(x, y, z + 0.10), &rot, &at) else { return false };
    let d = &mut world.data;
    robot.command_opening(d, opening);
    move_joints(d, &robot, &above, 1.2).unwrap();
    move_joints(d, &robot, &at, 0.8).unwrap();
    hold(d, &robot, 0.2).unwrap();
    robot.command_close(d);
    hold(d, &robot, 0.6).unwrap();
    let z0 = world.object_com(0).z;
    move_joints(&mut world.data, &robot, &up, 1.0).unwrap();
    hold(&mut world.data, &robot, 2.0).unwrap();
    world.object_com(0).z - z0 > 0.095 && held_object(world) == Some(0)
}

#[test]
fn every_tool_type_is_graspable_by_the_2f85() {
    let mut failed = Vec::new();
    for tool in graspsim::tools::catalog().into_iter().filter(|t| t.name.ends_with("_s01")) {
        let src = SceneSource { scene: "single".into(), seed: 1, objects: None, tool: Some(tool.name.clone()), split: None, load: None, randomise: false };
        let start = World::open(&src).unwrap();
        let body = start.objects[0].body;
        let p = &start.data.xpos()[3 * body..3 * body + 3];
        let q = &start.data.xquat()[4 * body..4 * body + 4];
        let pose = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
        let h = &tool.grasp;
        let along = pose * Vector3::x();
        let mut found = None;
        'search: for shift_mm in [0.0, 8.0, -8.0, 16.0, -16.0] {
            for dyaw in [0.0, 0.2, -0.2] {
                let local = Vector3::new(h.pos_mm[0] * 1e-3, h.pos_mm[1] * 1e-3, 0.0);
                let c = Vector3::new(p[0], p[1], p[2]) + pose * local + along * shift_mm * 1e-3;
                let dir = pose * Vector3::new(h.yaw_rad.cos(), h.yaw_rad.sin(), 0.0);
                let yaw = dir.y.atan2(dir.x) + dyaw;
                let opening = (h.width_mm * 1e-3 + 0.02).min(graspsim::robot::MAX_OPENING);
                let mut world = start.try_clone().unwrap();
                if scripted_pick(&mut world, c.x, c.y, yaw, opening) {
                    found = Some((shift_mm, dyaw));
                    break 'search;
                }
            }
        }
        if found.is_none() {
            failed.push(tool.name.clone());
        }
    }
    assert!(failed.is_empty(), "no grasp found for {failed:?}");
}
