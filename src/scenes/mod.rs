//! Generated scenes: seeded tool layouts composed into MJCF with the table, robot and bin,
//! simulated until settled, and saved/restored exactly.
//!
//! A scene kind is described by `scenes/<kind>.json` (format: scenes/README.md). The seed
//! alone determines which tools, their drop poses and therefore the settled state: the
//! layout comes from `ChaCha8Rng::seed_from_u64(seed)`, the MJCF text is a pure function of
//! the layout, and MuJoCo's single-threaded stepping is deterministic.
pub mod cli;
mod compose;
mod config;
mod error;
mod layout;
pub mod randomise;
mod settle;
mod state;

use std::sync::Arc;

use nalgebra::{UnitQuaternion, Vector3};
use serde::Serialize;

use crate::mujoco::{Data, Model, ObjKind};

pub use compose::compose;
pub use config::*;
pub use error::*;
pub use layout::*;
pub use state::*;

/// Generated scene kinds (each has scenes/<kind>.json).
pub const GENERATED_SCENES: &[(&str, &str)] = &[
    ("single", "one tool lying on the table, seeded choice and pose (--tool, --split)"),
    ("clutter", "--objects N tools (1-12, default 6) dropped onto the table and settled"),
];
/// The camera every generated scene adds: straight down over the drop region.
pub const TOP_CAMERA: &str = "scene_top";
/// A close oblique view of the drop region, for pictures.
pub const OBLIQUE_CAMERA: &str = "scene_oblique";

/// A tool instance inside a compiled scene.
#[derive(Debug, Clone)]
pub struct SceneObject {
    pub instance: String,
    pub tool: String,
    pub body: usize,
    /// Address of the free joint's 7 qpos and 6 qvel entries.
    pub qpos_adr: usize,
    pub dof_adr: usize,
}

/// How settling went.
#[derive(Debug, Clone, Serialize)]
pub struct SettleReport {
    pub settled: bool,
    /// Simulated time until the settle criterion held, s.
    pub sim_time_s: f64,
    pub steps: usize,
    pub wall_s: f64,
    pub steps_per_s: f64,
    pub max_lin_speed: f64,
    pub max_ang_speed: f64,
    pub ncon: usize,
}

/// A compiled, settled scene.
pub struct Scene {
    pub spec: SceneSpec,
    pub xml: String,
    pub model: Arc<Model>,
    pub data: Data,
    pub objects: Vec<SceneObject>,
    pub report: Option<SettleReport>,
    /// What domain randomisation drew, if it was asked for.
    pub randomisation: Option<randomise::Randomisation>,
    hold: Vec<(usize, usize, f64)>,
    settle_cfg: SettleCfg,
}

impl Scene {
    /// Compile a spec into its initial (unsettled) state, the robot at its hold pose.
    pub fn build(spec: SceneSpec) -> Result<Scene, ScenesError> {
        let cfg = config(&spec.scene)?;
        let xml = compose(&spec)?;
        let mut model = Model::from_xml_str(&xml, &format!("{} seed {}", spec.scene, spec.seed))?;
        let tool_bodies = spec.objects.iter().map(|o| model.id(ObjKind::Body, &o.instance)).collect::<Result<Vec<_>, _>>()?;
        let randomisation = spec.randomise.map(|seed| randomise::apply(&mut model, seed, &tool_bodies));
        let model = Arc::new(model);
        let mut objects = Vec::new();
        for o in &spec.objects {
            let body = model.id(ObjKind::Body, &o.instance)?;
            let j = model.id(ObjKind::Joint, &format!("{}_free", o.instance))?;
            objects.push(SceneObject {
                instance: o.instance.clone(),
                tool: o.tool.clone(),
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
        let mut scene = Scene { spec, xml, model, data, objects, report: None, randomisation, hold, settle_cfg: cfg.settle };
        scene.apply_hold();
        scene.set_hold_ctrl();
        scene.data.forward()?;
        Ok(scene)
    }

    /// Generate (seeded layout), build and settle.
    pub fn generate(kind: &str, seed: u64, opts: &SceneOptions) -> Result<Scene, ScenesError> {
        let mut s = Scene::build(layout(kind, seed, opts)?)?;
        let r = s.settle()?;
        if !r.settled {
            return Err(ScenesError::NotSettled(s.settle_cfg.max_s));
        }
        Ok(s)
    }

    fn apply_hold(&mut self) {
        for &(qa, da, q) in &self.hold {
            self.data.qpos_mut()[qa] = q;
            self.data.qvel_mut()[da] = 0.0;
        }
    }

    /// Point the robot's position servos at the hold pose (arm joints, then the gripper).
    fn set_hold_ctrl(&mut self) {
        let names = self.model.names(ObjKind::Actuator);
        for (a, name) in names.iter().enumerate() {
            if let Ok(j) = self.model.id(ObjKind::Joint, name) {
                let qa = self.model.jnt_qposadr(j);
                if let Some(&(_, _, q)) = self.hold.iter().find(|h| h.0 == qa) {
                    self.data.ctrl_mut()[a] = q;
                }
            }
        }
    }

    /// World position (m) of a tool instance's body origin.
    pub fn object_pos(&self, i: usize) -> [f64; 3] {
        let b = self.objects[i].body;
        let x = self.data.xpos();
        [x[3 * b], x[3 * b + 1], x[3 * b + 2]]
    }
}

/// Tool-table contacts: the deepest penetration (positive metres) per object.
pub fn table_penetration(scene: &Scene) -> Vec<f64> {
    let m = &scene.model;
    let table = m.id(ObjKind::Geom, "table").ok();
    let mut out = vec![0.0f64; scene.objects.len()];
    for c in scene.data.contacts() {
        let (b1, b2) = (m.geom_body(c.geom1), m.geom_body(c.geom2));
        let with_table = Some(c.geom1) == table || Some(c.geom2) == table;
        if !with_table {
            continue;
        }
        for (i, o) in scene.objects.iter().enumerate() {
            if o.body == b1 || o.body == b2 {
                out[i] = out[i].max(-c.dist);
            }
        }
    }
    out
}

/// Unit vector of a tool's local z axis in the world (to tell face up from face down).
pub fn object_up(scene: &Scene, i: usize) -> Vector3<f64> {
    let o = &scene.objects[i];
    let q = &scene.data.qpos()[o.qpos_adr + 3..o.qpos_adr + 7];
    let uq = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]));
    uq * Vector3::z()
}
