//! The one type for a loaded scene: the simulation, the robot and the graspable objects, and
//! for a generated scene what it was made from (spec, MJCF, settling, randomisation).
use std::sync::Arc;

use nalgebra::Point3;

use crate::mujoco::{Data, MjError, Model, ObjKind};
use crate::robot::arm::Arm;
use crate::robot::{Robot, MAX_OPENING};
use crate::tools::Split;

use super::cli::{is_generated, SceneSource};
use super::randomise::{self, Randomisation};
use super::compose::compose_with_arm;
use super::{compose, config, layout, SceneOptions, SceneSpec, ScenesError, SettleCfg, SettleReport};

/// Where picked objects go when a scene has no bin: beside the work area.
const DEFAULT_DROP_XY: [f64; 2] = [0.1, 0.45];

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
    /// Address of the free joint's 7 qpos and 6 qvel entries.
    pub qpos_adr: usize,
    pub dof_adr: usize,
}

/// How a generated scene was made: enough to save it, and to settle it.
#[derive(Clone)]
pub struct Generated {
    pub spec: SceneSpec,
    pub xml: String,
    /// How settling went (None until `World::settle` has run).
    pub settle: Option<SettleReport>,
    /// What domain randomisation drew, if it was asked for.
    pub randomisation: Option<Randomisation>,
    /// (qpos address, dof address, value) of every robot joint held while settling.
    pub(super) hold: Vec<(usize, usize, f64)>,
    pub(super) settle_cfg: SettleCfg,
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
    /// None for file scenes and bare models.
    pub generated: Option<Generated>,
}

impl World {
    /// A loaded model in its starting state: the arm at home, the gripper open, every free body
    /// not belonging to the robot a graspable object.
    pub fn from_model(model: Model) -> Result<World, MjError> {
        let model = Arc::new(model);
        let data = Data::new(model.clone())?;
        let objects = (0..model.njnt())
            .filter(|&j| model.jnt_type(j) == 0)
            .map(|j| {
                let body = model.jnt_body(j);
                let name = model.name(ObjKind::Body, body).to_string();
                WorldObject { kind: name.clone(), tool_type: name.clone(), name, body, qpos_adr: model.jnt_qposadr(j), dof_adr: model.jnt_dofadr(j) }
            })
            .collect();
        let mut world = World::assemble(model, data, objects, DEFAULT_DROP_XY, None)?;
        world.go_home()?;
        Ok(world)
    }

    /// Compile a generated scene's spec into its initial (unsettled) state, the robot held at
    /// the scene's hold pose.
    pub fn build(spec: SceneSpec) -> Result<World, ScenesError> {
        let cfg = config(&spec.scene)?;
        let xml = compose(&spec)?;
        let mut model = Model::from_xml_str(&xml, &format!("{} seed {}", spec.scene, spec.seed))?;
        let tool_bodies = spec.objects.iter().map(|o| model.id(ObjKind::Body, &o.instance)).collect::<Result<Vec<_>, _>>()?;
        let randomisation = spec.randomise.map(|seed| randomise::apply(&mut model, seed, &tool_bodies));
        let model = Arc::new(model);
        let catalog = crate::tools::catalog();
        let mut objects = Vec::new();
        for (o, &body) in spec.objects.iter().zip(&tool_bodies) {
            let j = model.id(ObjKind::Joint, &format!("{}_free", o.instance))?;
            let tool_type = catalog.iter().find(|t| t.name == o.tool).map_or(o.tool.clone(), |t| t.kind.as_str().to_string());
            objects.push(WorldObject {
                name: o.instance.clone(),
                kind: o.tool.clone(),
                tool_type,
                body,
                qpos_adr: model.jnt_qposadr(j),
                dof_adr: model.jnt_dofadr(j),
            });
        }
        // Every non-free joint (the robot) is held at the configured pose while settling.
        let mut hold = Vec::new();
        let mut k = 0;
        for j in 0..model.njnt() {
            if model.jnt_type(j) != 0 {
                let q = cfg.arm_hold_qpos.get(k).copied().unwrap_or(0.0);
                hold.push((model.jnt_qposadr(j), model.jnt_dofadr(j), q));
                k += 1;
            }
        }
        let data = Data::new(model.clone())?;
        let generated = Generated { spec, xml, settle: None, randomisation, hold, settle_cfg: cfg.settle };
        let mut world = World::assemble(model, data, objects, DEFAULT_DROP_XY, Some(generated))?;
        world.apply_hold();
        world.set_hold_ctrl();
        world.data.forward()?;
        if let Ok(site) = world.model.id(ObjKind::Site, "bin_drop") {
            let p = world.data.site_xpos();
            world.drop_xy = [p[3 * site], p[3 * site + 1]];
        }
        Ok(world)
    }

    /// Generate (seeded layout), build and settle; the robot stays at the hold pose.
    pub fn generate(kind: &str, seed: u64, opts: &SceneOptions) -> Result<World, ScenesError> {
        let mut w = World::build(layout(kind, seed, opts)?)?;
        let r = w.settle()?;
        if !r.settled {
            return Err(ScenesError::NotSettled(w.generated.as_ref().map_or(0.0, |g| g.settle_cfg.max_s)));
        }
        Ok(w)
    }

    /// Open a scene by name, ready for a trial: generated scenes (single, clutter) are laid
    /// out from the seed and settled, or restored from `--load`; file scenes (empty, bar) are
    /// loaded as they are. The arm starts at home, the gripper open.
    pub fn open(src: &SceneSource) -> Result<World, ScenesError> {
        if src.load.is_some() || is_generated(&src.scene) {
            let mut world = super::cli::open(src)?;
            // mj_kinematics renormalises the free joints' quaternions in qpos, in place and not
            // idempotently in the last bit; trials have always started from the settled state
            // after one such pass, and keeping it keeps their results bit for bit.
            world.data.kinematics();
            if !src.robot.is_ur5() {
                // Before going home: that renormalises the tools' quaternions once more, which
                // the swapped-in world then does itself, as the UR5's does.
                return world.with_arm(&src.robot);
            }
            world.go_home()?;
            return Ok(world);
        }
        Ok(World::from_model(super::arm::load_file_scene(&src.scene, &src.robot)?)?)
    }

    /// This generated scene with `arm` in place of the UR5: every tool where it is here, to
    /// the last bit, the arm at its home pose and the gripper open. Scenes settle with the UR5
    /// parked whatever the arm, so on a seed every arm meets the same pile.
    pub fn with_arm(&self, arm: &Arm) -> Result<World, ScenesError> {
        let Some(g) = &self.generated else { return Err(ScenesError::NotGenerated) };
        let xml = compose_with_arm(&g.spec, arm)?;
        let mut model = Model::from_xml_str(&xml, &format!("{} seed {} ({arm})", g.spec.scene, g.spec.seed))?;
        let tool_bodies = self.objects.iter().map(|o| model.id(ObjKind::Body, &o.name)).collect::<Result<Vec<_>, _>>()?;
        let randomisation = g.spec.randomise.map(|seed| randomise::apply(&mut model, seed, &tool_bodies));
        let model = Arc::new(model);
        let mut objects = Vec::new();
        for (o, &body) in self.objects.iter().zip(&tool_bodies) {
            let j = model.id(ObjKind::Joint, &format!("{}_free", o.name))?;
            objects.push(WorldObject { body, qpos_adr: model.jnt_qposadr(j), dof_adr: model.jnt_dofadr(j), ..o.clone() });
        }
        let mut data = Data::new(model.clone())?;
        for (new, old) in objects.iter().zip(&self.objects) {
            data.qpos_mut()[new.qpos_adr..new.qpos_adr + 7].copy_from_slice(&self.data.qpos()[old.qpos_adr..old.qpos_adr + 7]);
            data.qvel_mut()[new.dof_adr..new.dof_adr + 6].copy_from_slice(&self.data.qvel()[old.dof_adr..old.dof_adr + 6]);
        }
        data.set_time(self.data.time());
        let generated = Generated { xml, randomisation, hold: Vec::new(), ..g.clone() };
        let mut world = World::assemble(model, data, objects, self.drop_xy, Some(generated))?;
        world.go_home()?;
        Ok(world)
    }

    /// Where grasps may be, if the scene's kind says (`scenes/<kind>.json`, `workspace`).
    pub fn workspace(&self) -> Option<super::Region> {
        self.generated.as_ref().and_then(|g| config(&g.spec.scene).ok()).and_then(|c| c.workspace)
    }

    /// An independent copy in the same state (sharing the compiled model).
    pub fn try_clone(&self) -> Result<World, MjError> {
        World::assemble(self.model.clone(), self.data.clone(), self.objects.clone(), self.drop_xy, self.generated.clone())
    }

    fn assemble(model: Arc<Model>, data: Data, objects: Vec<WorldObject>, drop_xy: [f64; 2], generated: Option<Generated>) -> Result<World, MjError> {
        let robot = Robot::for_model(&model)?;
        let geom_object = (0..model.ngeom())
            .map(|g| objects.iter().position(|o| o.body == model.geom_body(g)).map_or(-1, |i| i as i32))
            .collect();
        let scratch = Data::new(Arc::new(model.kinematics_copy()?))?;
        Ok(World { model, data, robot, objects, geom_object, drop_xy, scratch, generated })
    }

    /// The arm at its home pose, the gripper open.
    pub fn go_home(&mut self) -> Result<(), MjError> {
        let home = self.robot.home_q.clone();
        self.robot.set_arm_q(&mut self.data, &home);
        self.robot.set_opening(&mut self.data, MAX_OPENING);
        self.data.forward()
    }

    /// The tool split a generated scene drew from (None for file scenes).
    pub fn split(&self) -> Option<Split> {
        self.generated.as_ref().map(|g| g.spec.split)
    }

    /// What domain randomisation drew (None without `--randomise`).
    pub fn randomisation(&self) -> Option<&Randomisation> {
        self.generated.as_ref().and_then(|g| g.randomisation.as_ref())
    }

    /// World position (m) of an object's body origin.
    pub fn object_pos(&self, i: usize) -> [f64; 3] {
        let b = self.objects[i].body;
        let x = self.data.xpos();
        [x[3 * b], x[3 * b + 1], x[3 * b + 2]]
    }

    /// World pose of an object's body frame.
    pub fn object_pose(&self, i: usize) -> nalgebra::Isometry3<f64> {
        let b = self.objects[i].body;
        let [x, y, z] = self.object_pos(i);
        let q = &self.data.xquat()[4 * b..4 * b + 4];
        let rot = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]));
        nalgebra::Isometry3::from_parts(nalgebra::Translation3::new(x, y, z), rot)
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

    pub(super) fn apply_hold(&mut self) {
        let Some(g) = &self.generated else { return };
        for &(qa, da, q) in &g.hold {
            self.data.qpos_mut()[qa] = q;
            self.data.qvel_mut()[da] = 0.0;
        }
    }

    /// Point the robot's position servos at the hold pose (arm joints, then the gripper).
    fn set_hold_ctrl(&mut self) {
        let Some(g) = &self.generated else { return };
        let names = self.model.names(ObjKind::Actuator);
        for (a, name) in names.iter().enumerate() {
            if let Ok(j) = self.model.id(ObjKind::Joint, name) {
                let qa = self.model.jnt_qposadr(j);
                if let Some(&(_, _, q)) = g.hold.iter().find(|h| h.0 == qa) {
                    self.data.ctrl_mut()[a] = q;
                }
            }
        }
    }

    /// One physics step with the robot held at the hold pose (a generated scene's; otherwise
    /// a plain step).
    pub fn step_held(&mut self) -> Result<(), MjError> {
        self.apply_hold();
        self.data.step()
    }
}
