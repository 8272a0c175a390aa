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
    /// The tool's type (`scalpel`, `hemostat`, ...; see `tools::ToolKind`); for objects that
    /// are not catalogue tools, `kind` again.
    pub tool_type: String,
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
    /// Scratch state for kinematics queries (IK), made once, on a kinematics-only copy of the
    /// model (see `Model::kinematics_copy`).
    pub scratch: Data,
    /// The tool split a generated scene drew from (None for file scenes).
    pub split: Option<crate::tools::Split>,
    /// What domain randomisation drew (None without `--randomise`).
    pub randomisation: Option<crate::scenes::randomise::Randomisation>,
}

impl World {
    /// A loaded model in its starting state: the arm at home, the gripper open, every free body
    /// not belonging to the robot a graspable object.
    pub fn from_model(model: Model) -> Result<World, MjError> {
        let model = Arc::new(model);
        let data = Data::new(model.clone())?;
        World::discover(model, data)
    }

    /// Every free-floating body not belonging to the robot is a graspable object.
    pub fn discover(model: Arc<Model>, data: Data) -> Result<World, MjError> {
        let objects = (0..model.njnt())
            .filter(|&j| model.jnt_type(j) == 0)
            .map(|j| {
                let body = model.jnt_body(j);
                let name = model.name(ObjKind::Body, body).to_string();
                WorldObject { kind: name.clone(), tool_type: name.clone(), name, body, qpos_adr: model.jnt_qposadr(j), dof_adr: model.jnt_dofadr(j) }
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
        let scratch = Data::new(Arc::new(model.kinematics_copy()?))?;
        Ok(World { model, data, robot, objects, geom_object, drop_xy, scratch, split: None, randomisation: None })
    }

    pub fn object_com(&self, i: usize) -> Point3<f64> {
        let b = self.objects[i].body;
        let p = &self.data.xipos()[3 * b..3 * b + 3];
        Point3::new(p[0], p[1], p[2])
    }

    pub fn coms(&self) -> Vec<Point3<f64>> {
        (0..self.objects.len()).map(|i| self.object_com(i)).collect()
    }

    /// Object index each geom id in a segmentation render belongs to.
    pub fn labels(&self, geom_ids: &[i32]) -> Vec<i32> {
        geom_ids.iter().map(|&g| if g >= 0 { self.geom_object[g as usize] } else { -1 }).collect()
    }
}


impl World {
    /// Open a scene by name: generated scenes (single, clutter) are laid out from the seed and
    /// settled; file scenes (empty, bar) are loaded as they are. The arm starts at home.
    pub fn open(src: &crate::scenes::cli::SceneSource) -> Result<World, crate::scenes::ScenesError> {
        use crate::scenes::cli::{is_generated, open};
        if src.load.is_some() || is_generated(&src.scene) {
            let scene = open(src)?;
            let catalog = crate::tools::catalog();
            let type_of = |tool: &str| catalog.iter().find(|t| t.name == tool).map_or(tool.to_string(), |t| t.kind.as_str().to_string());
            let objects = scene
                .objects
                .iter()
                .map(|o| WorldObject {
                    name: o.instance.clone(),
                    kind: o.tool.clone(),
                    tool_type: type_of(&o.tool),
                    body: o.body,
                    qpos_adr: o.qpos_adr,
                    dof_adr: o.dof_adr,
                })
                .collect();
            let split = scene.spec.split;
            let randomisation = scene.randomisation.clone();
            let model = scene.model.clone();
            let mut data = scene.data;
            let drop_xy = match model.id(ObjKind::Site, "bin_drop") {
                Ok(site) => {
                    data.kinematics();
                    [data.site_xpos()[3 * site], data.site_xpos()[3 * site + 1]]
                }
                Err(_) => [0.1, 0.45],
            };
            let mut world = World::new(model, data, objects, drop_xy)?;
            world.split = Some(split);
            world.randomisation = randomisation;
            return Ok(world);
        }
        let model = Arc::new(crate::scene::load_scene(&src.scene)?);
        let data = Data::new(model.clone())?;
        Ok(World::discover(model, data)?)
    }
}
