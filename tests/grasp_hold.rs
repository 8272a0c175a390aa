//! The gripper holds thin objects by contact and friction alone: scripted joint motion over a
//! 2 mm steel bar and a 20 mm cylinder, close, lift 10 cm, hold 2 s.
mod common;

use std::sync::Arc;

use graspsim::control::kinematics::solve_ik;
use graspsim::control::motion::{hold, move_joints};
use graspsim::mujoco::{Data, Model, ObjKind};
use graspsim::robot::{top_down_rotation, Robot, HOME_Q};
use graspsim::scenes::World;
use nalgebra::{Point3, Vector3};

struct Outcome {
    lifted_by: f64,
    max_drift_mm: f64,
    pad_force: f64,
    other_contacts: usize,
}

/// Approach from above, descend so the pads' lower edges are `clearance` above the table,
/// close, lift 10 cm, hold 2 s; report how far the object moved relative to the TCP.
fn pick(model: Model, body: &str, tcp_height: f64) -> Outcome {
    let mut sim = World::from_model(model).unwrap();
    let robot: Robot = sim.robot.clone();
    let m: Arc<Model> = sim.model.clone();
    let d = &mut sim.data;
    let obj = m.id(ObjKind::Body, body).unwrap();
    // Let the object settle on the table with the arm held at home.
    hold(d, &robot, 0.5).unwrap();
    let p0 = common::body_pos(d, obj);
    let mut scratch = Data::new(m.clone()).unwrap();
    let rot = top_down_rotation(0.0);
    let ik = |s: &mut Data, z: f64, seed: &[f64]| solve_ik(s, &robot, robot.tcp_site, &Point3::new(p0.x, p0.y, z), &rot, seed).unwrap();
    let above = ik(&mut scratch, 0.15, &HOME_Q);
    let at = ik(&mut scratch, tcp_height, &above);
    let lifted = ik(&mut scratch, tcp_height + 0.10, &at);
    move_joints(d, &robot, &above, 1.5).unwrap();
    move_joints(d, &robot, &at, 1.0).unwrap();
    hold(d, &robot, 0.2).unwrap();
    robot.command_close(d);
    hold(d, &robot, 0.6).unwrap();
    let in_tcp = |d: &Data| robot.tcp_rotation(d).inverse() * (common::body_pos(d, obj) - robot.tcp_position(d));
    let grasped: Vector3<f64> = in_tcp(d);
    let mut max_drift: f64 = 0.0;
    let dt = m.timestep();
    move_joints(d, &robot, &lifted, 1.0).unwrap();
    for _ in 0..(2.0 / dt) as usize {
        robot.command_arm(d, &lifted, &[0.0; 6]);
        d.step().unwrap();
        max_drift = max_drift.max((in_tcp(d) - grasped).norm());
    }
    let pads = robot.pad_geoms;
    let contacts = d.contacts();
    let touching = |c: &graspsim::mujoco::Contact| m.geom_body(c.geom1) == obj || m.geom_body(c.geom2) == obj;
    let pad_force: f64 = contacts
        .iter()
        .filter(|c| touching(c) && (pads.contains(&c.geom1) || pads.contains(&c.geom2)))
        .map(|c| c.force[0])
        .sum();
    let other_contacts = contacts.iter().filter(|c| touching(c) && !pads.contains(&c.geom1) && !pads.contains(&c.geom2)).count();
    Outcome { lifted_by: common::body_pos(d, obj).z - p0.z, max_drift_mm: max_drift * 1e3, pad_force, other_contacts }
}

fn check(o: &Outcome) {
    assert!(o.lifted_by > 0.095, "object lifted only {:.1} mm", o.lifted_by * 1e3);
    assert!(o.max_drift_mm < 5.0, "object moved {:.2} mm relative to the pads", o.max_drift_mm);
    assert!(o.pad_force > 1.0, "no pad contact force ({:.2} N): not held by contact", o.pad_force);
    assert_eq!(o.other_contacts, 0, "object touches something besides the pads");
}

#[test]
fn holds_a_2mm_steel_bar() {
    // Pads' lower edges 0.3 mm above the table: the pads are 19 mm tall, the TCP is their centre.
    let o = pick(graspsim::assets::load_scene("bar").unwrap(), "bar", 0.0098);
    check(&o);
}

#[test]
fn holds_a_20mm_cylinder() {
    let model = Arc::try_unwrap(common::scene_with(
        r#"<body name="cyl" pos="0.5 0 0.0101" quat="0.70710678 0.70710678 0 0"><freejoint/>
             <geom type="cylinder" size="0.01 0.05" density="7900" material="steel" contype="1" conaffinity="3"
                   friction="0.4 0.005 0.0001" solref="0.004 1" solimp="0.95 0.99 0.001"/></body>"#,
    ))
    .ok()
    .unwrap();
    let o = pick(model, "cyl", 0.012);
    check(&o);
}
