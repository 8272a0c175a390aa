//! Generated scenes: seeded tool layouts composed into MJCF with the table, robot and bin,
//! simulated until settled, and saved/restored exactly.
//!
//! A scene kind is described by `scenes/<kind>.json` (format: scenes/README.md). The seed
//! alone determines which tools, their drop poses and therefore the settled state: the
//! layout comes from `ChaCha8Rng::seed_from_u64(seed)`, the MJCF text is a pure function of
//! the layout, and MuJoCo's single-threaded stepping is deterministic.
pub mod arm;
pub mod cli;
mod compose;
mod config;
mod error;
mod layout;
pub mod randomise;
mod settle;
mod state;
pub mod table_texture;
mod world;

use nalgebra::{UnitQuaternion, Vector3};
use serde::Serialize;

use crate::mujoco::ObjKind;

pub use compose::compose;
pub use config::*;
pub use error::*;
pub use layout::*;
pub use state::*;
pub use world::{Generated, World, WorldObject};

/// Generated scene kinds (each has scenes/<kind>.json).
pub const GENERATED_SCENES: &[(&str, &str)] = &[
    ("single", "one tool lying on the table, seeded choice and pose (--tool, --split)"),
    ("clutter", "--objects N tools (1-12, default 6) dropped onto the table and settled"),
    ("bin", "--objects N tools (1-12, default 6) dropped into a walled tray (models/pick_bin.xml) and settled"),
    ("graded", "one object of the graded set (difficulty A-G x complexity 0-6, like EGAD's), the seed sweeping the 49 in turn"),
];

/// Whether a generated scene kind holds several tools (`--objects`), which trials pick one
/// after another until none is left.
pub fn takes_objects(kind: &str) -> bool {
    config(kind).is_ok_and(|c| c.objects.max > 1)
}
/// The camera every generated scene adds: straight down over the drop region.
pub const TOP_CAMERA: &str = "scene_top";
/// A close oblique view of the drop region, for pictures.
pub const OBLIQUE_CAMERA: &str = "scene_oblique";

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

/// Tool-table contacts: the deepest penetration (positive metres) per object.
pub fn table_penetration(world: &World) -> Vec<f64> {
    let m = &world.model;
    let table = m.id(ObjKind::Geom, "table").ok();
    let mut out = vec![0.0f64; world.objects.len()];
    for c in world.data.contacts() {
        let (b1, b2) = (m.geom_body(c.geom1), m.geom_body(c.geom2));
        let with_table = Some(c.geom1) == table || Some(c.geom2) == table;
        if !with_table {
            continue;
        }
        for (i, o) in world.objects.iter().enumerate() {
            if o.body == b1 || o.body == b2 {
                out[i] = out[i].max(-c.dist);
            }
        }
    }
    out
}

/// Unit vector of a tool's local z axis in the world (to tell face up from face down).
pub fn object_up(world: &World, i: usize) -> Vector3<f64> {
    let o = &world.objects[i];
    let q = &world.data.qpos()[o.qpos_adr + 3..o.qpos_adr + 7];
    let uq = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]));
    uq * Vector3::z()
}
