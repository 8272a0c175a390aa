//! The graspability check every tool passes: on the real UR5 + 2F-85, a scripted search over
//! grasp poses around the tool's grasp hint for one where the gripper lifts the tool 10 cm and
//! holds it 2 s by contact and friction. The test suite runs it on the built-in types;
//! `sim tools import` runs it on each imported tool. (It lives with the trials, not the tool
//! library, because it drives the robot: the library sits below the scenes and the arm.)
use nalgebra::{Point3, Quaternion, UnitQuaternion, Vector3};

use crate::control::kinematics::solve_ik;
use crate::control::motion::{hold, move_joints};
use crate::mujoco::Data;
use crate::robot::gripper::GRASP_TCP_ABOVE_FLOOR;
use crate::robot::{top_down_rotation, MAX_OPENING};
use crate::scenes::cli::SceneSource;
use crate::scenes::World;
use crate::trial::judge::held_object;

use crate::tools::Tool;

/// Shifts along the tool's length (mm) and turns of the closing direction (rad) the search
/// tries around the hint, in this order.
pub const SHIFTS_MM: [f64; 5] = [0.0, 8.0, -8.0, 16.0, -16.0];
pub const TURNS_RAD: [f64; 3] = [0.0, 0.2, -0.2];

/// The first pose that held, as (shift along the length in mm, turn in rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Found {
    pub shift_mm: f64,
    pub turn_rad: f64,
}

/// Search for a grasp that lifts `tool`, lying alone where the single scene of `seed` drops it.
/// `Ok(None)`: no pose of the search held. Errors are the scene's (bad model, unstable physics).
pub fn find_grasp(tool: &Tool, seed: u64) -> Result<Option<Found>, String> {
    let src = SceneSource {
        scene: "single".into(),
        seed,
        objects: None,
        tool: Some(tool.name.clone()),
        split: None,
        load: None,
        randomise: false,
        robot: Default::default(),
    };
    let start = World::open(&src).map_err(|e| e.to_string())?;
    let body = start.objects[0].body;
    let p = &start.data.xpos()[3 * body..3 * body + 3];
    let q = &start.data.xquat()[4 * body..4 * body + 4];
    let pose = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
    let h = &tool.grasp;
    let along = pose * Vector3::x();
    for shift_mm in SHIFTS_MM {
        for turn_rad in TURNS_RAD {
            let local = Vector3::new(h.pos_mm[0] * 1e-3, h.pos_mm[1] * 1e-3, 0.0);
            let c = Vector3::new(p[0], p[1], p[2]) + pose * local + along * shift_mm * 1e-3;
            let dir = pose * Vector3::new(h.yaw_rad.cos(), h.yaw_rad.sin(), 0.0);
            let yaw = dir.y.atan2(dir.x) + turn_rad;
            let opening = (h.width_mm * 1e-3 + 0.02).min(MAX_OPENING);
            let mut world = start.try_clone().map_err(|e| e.to_string())?;
            if scripted_pick(&mut world, c.x, c.y, yaw, opening)? {
                return Ok(Some(Found { shift_mm, turn_rad }));
            }
        }
    }
    Ok(None)
}

/// Pick at (x, y) with the fingers closing along `yaw`: approach, descend, close, lift 10 cm,
/// hold 2 s. True if the tool is still between the pads, 10 cm up.
pub fn scripted_pick(world: &mut World, x: f64, y: f64, yaw: f64, opening: f64) -> Result<bool, String> {
    let robot = world.robot.clone();
    let mut scratch = Data::new(world.model.clone()).map_err(|e| e.to_string())?;
    let rot = top_down_rotation(yaw);
    let z = GRASP_TCP_ABOVE_FLOOR;
    let Ok(above) = solve_ik(&mut scratch, &robot, robot.tcp_site, &Point3::new(x, y, 0.12), &rot, &robot.home_q) else { return Ok(false) };
    let Ok(at) = solve_ik(&mut scratch, &robot, robot.tcp_site, &Point3::new(x, y, z), &rot, &above) else { return Ok(false) };
    let Ok(up) = solve_ik(&mut scratch, &robot, robot.tcp_site, &Point3::new(x, y, z + 0.10), &rot, &at) else { return Ok(false) };
    let err = |e: crate::mujoco::MjError| e.to_string();
    let d = &mut world.data;
    robot.command_opening(d, opening);
    move_joints(d, &robot, &above, 1.2).map_err(err)?;
    move_joints(d, &robot, &at, 0.8).map_err(err)?;
    hold(d, &robot, 0.2).map_err(err)?;
    robot.command_close(d);
    hold(d, &robot, 0.6).map_err(err)?;
    let z0 = world.object_com(0).z;
    move_joints(&mut world.data, &robot, &up, 1.0).map_err(err)?;
    hold(&mut world.data, &robot, 2.0).map_err(err)?;
    Ok(world.object_com(0).z - z0 > 0.095 && held_object(world) == Some(0))
}
