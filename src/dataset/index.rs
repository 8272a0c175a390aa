//! `index.json` beside a generated dataset: which tools each image shows, their split, which
//! tool each rectangle grasps, and how the labels were checked. Image-wise and object-wise
//! train/test splits are both made from it.
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::error::{file_err, DataError};

pub const INDEX_FILE: &str = "index.json";
pub const INDEX_FORMAT: u32 = 1;

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct ToolEntry {
    /// Instance name in the scene.
    pub instance: String,
    /// Catalogue name (see `sim tools list`).
    pub tool: String,
    /// Tool type (scalpel, forceps, …).
    pub kind: String,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct ImageEntry {
    pub id: String,
    pub scene_seed: u64,
    pub view: usize,
    /// Camera height above the table, metres.
    pub camera_height: f64,
    pub split: String,
    pub tools: Vec<ToolEntry>,
    /// Per rectangle in `cpos.txt`, the index in `tools` of the tool it grasps.
    pub rect_tools: Vec<usize>,
    /// Per rectangle, the share of the physics checker's tries that held (verified datasets).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rect_quality: Vec<f64>,
    /// Whether this image's best label was executed by the simulated robot.
    pub checked: bool,
    /// The check's outcome: `success`, or the failure reason and detail.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub check: Option<String>,
    /// Labels the physics check removed from this image.
    pub rejected: usize,
}

#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
pub struct CheckStats {
    /// One scene in this many has its best home-view label executed by the robot.
    pub every: usize,
    pub checked: usize,
    pub rejected: usize,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Index {
    pub format: u32,
    pub scene: String,
    pub seed: u64,
    pub split: String,
    pub views_per_scene: usize,
    /// Seeds of scenes skipped because they did not settle or went unstable.
    #[serde(default)]
    pub skipped_scenes: Vec<u64>,
    pub check: CheckStats,
    /// The sensor the images come from (datasets made before the sensor model: `ideal`).
    #[serde(default = "exact_depth")]
    pub sensor: String,
    /// How the labels were verified by the physics checker (`sim dataset --verify`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub verify: Option<super::verify::VerifyStats>,
    pub images: Vec<ImageEntry>,
}

fn exact_depth() -> String {
    "ideal".into()
}

impl Index {
    pub fn save(&self, dir: &Path) -> Result<(), DataError> {
        let p = dir.join(INDEX_FILE);
        let text = serde_json::to_string_pretty(self).expect("index serialises") + "\n";
        std::fs::write(&p, text).map_err(|e| file_err(&p, e))
    }

    /// The index of `dir`, or None for a dataset without one (the real Cornell set).
    pub fn load(dir: &Path) -> Result<Option<Index>, DataError> {
        let p = dir.join(INDEX_FILE);
        if !p.exists() {
            return Ok(None);
        }
        let text = std::fs::read_to_string(&p).map_err(|e| file_err(&p, e))?;
        let idx: Index = serde_json::from_str(&text).map_err(|e| file_err(&p, e))?;
        if idx.format != INDEX_FORMAT {
            return Err(file_err(&p, format!("format {}, this build reads {INDEX_FORMAT}", idx.format)));
        }
        Ok(Some(idx))
    }

    pub fn entry(&self, id: &str) -> Option<&ImageEntry> {
        self.images.iter().find(|e| e.id == id)
    }
}
