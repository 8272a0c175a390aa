//! `scenes/<kind>.json`: what a kind of generated scene is (region, tools, drop, settle, buffers, cameras).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::assets::asset_root;
use crate::tools::Split;

use super::*;

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Region {
    pub center: [f64; 2],
    pub size: [f64; 2],
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ObjectsCfg {
    pub default: usize,
    pub min: usize,
    pub max: usize,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DropCfg {
    /// Lowest underside height above the table, m.
    pub min_height: f64,
    /// Vertical gap between stacked drop boxes, m.
    pub gap: f64,
    /// Largest random tilt about x and y, radians.
    pub max_tilt_rad: f64,
    /// Whether tools may be dropped upside down.
    pub flip: bool,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SettleCfg {
    /// Every tool's linear speed below this (m/s) ...
    pub lin_speed: f64,
    /// ... and angular speed below this (rad/s) ...
    pub ang_speed: f64,
    /// ... for this long (s) counts as settled.
    pub hold_s: f64,
    pub min_s: f64,
    pub max_s: f64,
    /// While settling, tool speeds are capped at these (m/s, rad/s) so that no part moves
    /// more than ~1 mm per step: a 2 mm blade falling at full speed from 0.25 m (2.2 m/s,
    /// 4.4 mm per 2 ms step) would tunnel into the tools below and wedge there.
    pub max_lin_speed: f64,
    pub max_ang_speed: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SizeCfg {
    pub nconmax: usize,
    pub njmax: usize,
}

/// A fixed camera the scene adds, looking from `pos` at `target` (m).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CameraCfg {
    pub name: String,
    pub pos: [f64; 3],
    pub target: [f64; 3],
    pub fovy: f64,
}

impl CameraCfg {
    /// MJCF `xyaxes` (image right, image up) for a camera looking at the target with
    /// the world's z up (or image up = +y when looking straight down).
    pub fn xyaxes(&self) -> String {
        let f = Vector3::from(self.target) - Vector3::from(self.pos);
        let f = f.normalize();
        let mut x = f.cross(&Vector3::z());
        if x.norm() < 1e-9 {
            x = Vector3::x();
        }
        let x = x.normalize();
        let y = x.cross(&f).normalize();
        let v: Vec<String> = x.iter().chain(y.iter()).map(|c| crate::tools::prim::fmt_fixed(*c, 6)).collect();
        v.join(" ")
    }
}

/// How a scene's seed picks its tools from the split.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Pick {
    /// Drawn from the seeded RNG, without repeats until the split is used up.
    #[default]
    Random,
    /// The split's tools in catalogue order from index `seed mod size`: any run of consecutive
    /// seeds sweeps the split evenly (a set graded by level, each level tried equally often).
    Cycle,
}

impl Pick {
    fn is_random(&self) -> bool {
        *self == Pick::Random
    }
}

/// The contents of scenes/<kind>.json.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SceneConfig {
    pub scene: String,
    pub description: String,
    /// MJCF files included by absolute path, relative to the asset root.
    pub includes: Vec<String>,
    /// Drop region on the table (centre, full size), m.
    pub region: Region,
    /// Where grasps may be (centre, full size on the table, m): the pick bin's interior less a
    /// margin. Absent: anywhere the camera sees.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub workspace: Option<Region>,
    /// Tool centres are drawn within this fraction of the region's half-size.
    pub spread: f64,
    pub objects: ObjectsCfg,
    pub split: Split,
    /// How the seed picks the tools (without `--tool`).
    #[serde(default, skip_serializing_if = "Pick::is_random")]
    pub pick: Pick,
    pub drop: DropCfg,
    pub settle: SettleCfg,
    /// Robot joint positions held while the tools settle (arm out of the way).
    pub arm_hold_qpos: Vec<f64>,
    pub size: SizeCfg,
    /// Cameras added to the scene (the first is the top-down view, `scene_top`).
    pub cameras: Vec<CameraCfg>,
}

/// Read scenes/<kind>.json.
pub fn config(kind: &str) -> Result<SceneConfig, ScenesError> {
    if !GENERATED_SCENES.iter().any(|(n, _)| *n == kind) {
        let known: Vec<&str> = GENERATED_SCENES.iter().map(|(n, _)| *n).collect();
        return Err(ScenesError::UnknownScene(kind.into(), known.join(", ")));
    }
    let path = asset_root().join("scenes").join(format!("{kind}.json"));
    let text = std::fs::read_to_string(&path).map_err(|e| file_err(&path, e))?;
    serde_json::from_str(&text).map_err(|e| file_err(&path, e))
}
