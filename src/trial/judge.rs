//! Judging a trial from the simulator's state: what the pads hold, whether the arm hit
//! something, why an approach stalled, which tool a grasp was aimed at. This reads the truth
//! and decides outcomes; it never feeds a grasp source (perception is below this layer and
//! cannot import it).
use nalgebra::Point3;

use super::report::Cause;
use super::sensing::finger_contacts;
use crate::scenes::World;
use crate::grasp::world_grasp::WorldGrasp;

/// Why a stalled approach stalled: a finger or pad pressing on something that is not the robot
/// (more than 1 N), else an arm joint within twice the controller's blocking margin of a limit.
pub fn stall_cause(world: &World, limit_margin: f64) -> Cause {
    let robot = &world.robot;
    if finger_contacts(world).any(|c| c.force[0] > 1.0) {
        return Cause::FingerContact;
    }
    let q = robot.arm_q(&world.data);
    let at_limit = q.iter().zip(&robot.limits).any(|(&q, &(lo, hi))| q - lo < 2.0 * limit_margin || hi - q < 2.0 * limit_margin);
    if at_limit {
        Cause::JointLimit
    } else {
        Cause::Other
    }
}

/// The object both pads touch, if any.
pub fn held_object(world: &World) -> Option<usize> {
    let pads = world.robot.pad_geoms;
    let mut touching = [Vec::new(), Vec::new()];
    for c in world.data.contacts() {
        for (k, &pad) in pads.iter().enumerate() {
            let other = if c.geom1 == pad { c.geom2 } else if c.geom2 == pad { c.geom1 } else { continue };
            let o = world.geom_object[other];
            if o >= 0 {
                touching[k].push(o as usize);
            }
        }
    }
    touching[0].iter().find(|o| touching[1].contains(o)).copied()
}

pub fn robot_collides(world: &World) -> bool {
    let fingers = &world.robot.finger_bodies;
    world.data.contacts().iter().any(|c| {
        let b1 = world.model.geom_body(c.geom1);
        let b2 = world.model.geom_body(c.geom2);
        let r1 = world.robot.owns_body(b1) && !fingers.contains(&b1);
        let r2 = world.robot.owns_body(b2) && !fingers.contains(&b2);
        (r1 || r2) && c.force[0] > 1.0
    })
}

/// Whether object `i` still lies on the table: not lifted, not dropped in the bin, not fallen
/// off (what clearance counts).
pub fn on_table(world: &World, i: usize) -> bool {
    let p = world.object_com(i);
    let to_drop = ((p.x - world.drop_xy[0]).powi(2) + (p.y - world.drop_xy[1]).powi(2)).sqrt();
    to_drop > 0.15 && p.z < 0.05 && p.z > -0.01
}

/// The tool still on the table whose centre of mass is nearest the grasp (in x-y).
pub fn nearest_object(world: &World, g: &WorldGrasp) -> Option<usize> {
    (0..world.objects.len())
        .filter(|&i| on_table(world, i))
        .min_by(|&a, &b| {
            let da = (world.object_com(a).xy() - Point3::from(g.position).xy()).norm();
            let db = (world.object_com(b).xy() - Point3::from(g.position).xy()).norm();
            da.total_cmp(&db)
        })
}
