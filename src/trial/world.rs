//! A scene as the trial runner sees it: the simulation, the robot and the graspable objects.
use std::sync::Arc;

use nalgebra::Point3;

use crate::mujoco::{Data, MjError, Model, ObjKind};
use crate::robot::{Robot, HOME_Q, MAX_OPENING};

#[derive(Debug, Clone)]
pub struct WorldObject {
    /// Instance name (the body's name).
    pub name: String,
    /// Which tool (or primitive) it is.
    pub kind: String,
    pub body: usize,
    pub qpos_adr: usize,
    pub dof_adr: usize,
}

pub struct World {
    pub model: Arc<Model>,
    pub data: Data,
    pub robot: Robot,
    pub objects: Vec<WorldObject>,
    /// Per geom: index into `objects`, or -1.
    pub geom_object: Vec<i32>,
    /// Where picked objects are dropped (above the bin, or beside the work area).
    pub drop_xy: [f64; 2],
}

impl World {
    /// Every free-floating body not belonging to the robot is a graspable object.
    pub fn discover(model: Arc<Model>, data: Data) -> Result<World, MjError> {
        let objects = (0..model.njnt())
            .filter(|&j| model.jnt_type(j) == 0)
            .map(|j| {
                let body = model.jnt_body(j);
                let name = model.name(ObjKind::Body, body).to_string();
                WorldObject { kind: name.clone(), name, body, qpos_adr: model.jnt_qposadr(j), dof_adr: model.jnt_dofadr(j) }
            })
            .collect();
        World::new(model, data, objects, [0.1, 0.45])
    }

    pub fn new(model: Arc<Model>, mut data: Data, objects: Vec<WorldObject>, drop_xy: [f64; 2]) -> Result<World, MjError> {
        let robot = Robot::for_model(&model)?;
        let geom_object = (0..model.ngeom())
            .map(|g| objects.iter().position(|o| o.body == model.geom_body(g)).map_or(-1, |i| i as i32))
            .collect();
        robot.set_arm_q(&mut data, &HOME_Q);
        robot.set_opening(&mut data, MAX_OPENING);
        data.forward()?;
        Ok(World { model, data, robot, objects, geom_object, drop_xy })
    }

    pub fn object_com(&self, i: usize) -> Point3<f64> {
        let b = self.objects[i].body;
        let p = &self.data.xipos()[3 * b..3 * b + 3];
        Point3::new(p[0], p[1], p[2])
    }

    pub fn coms(&self) -> Vec<Point3<f64>> {
        (0..self.objects.len()).map(|i| self.object_com(i)).collect()
    }

    /// Objects still lying in the work area (not lifted away or dropped in the bin).
    pub fn on_table(&self, i: usize) -> bool {
        let p = self.object_com(i);
        let d = ((p.x - crate::robot::WORK_CENTER[0]).powi(2) + (p.y - crate::robot::WORK_CENTER[1]).powi(2)).sqrt();
        d < 0.3 && p.z < 0.05 && p.z > -0.05
    }

    /// Object index each geom id in a segmentation render belongs to.
    pub fn labels(&self, geom_ids: &[i32]) -> Vec<i32> {
        geom_ids.iter().map(|&g| if g >= 0 { self.geom_object[g as usize] } else { -1 }).collect()
    }
}

