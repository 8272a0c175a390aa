//! Imported tools on disk: one self-contained record per tool, models/tools/imported/NAME.json
//! (what `sim tools import` computed: hulls, mass properties, grasp hint, where it came from),
//! with NAME.xml beside it, the standalone MJCF file for viewing. The catalogue reads the
//! records; the MJCF file is never read back.
use std::path::{Path, PathBuf};
use std::sync::{Arc, RwLock};

use serde::{Deserialize, Serialize};

use super::mesh::{decompose::DecomposeOptions, TriMesh, Unit};
use super::prim::{Hull, Part, Shape};
use super::{GraspHint, Inertial, Split, Tool, ToolKind};

/// Where imported tools live: models/tools/imported/ under the asset root.
pub fn imported_dir() -> PathBuf {
    super::tools_dir().join("imported")
}

/// Where the mesh came from and how it was read.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Source {
    /// The file name as given (no directory: records stay the same wherever the file was).
    pub file: String,
    /// FNV-1a 64 of the file's bytes, `fnv1a64:` and 16 hex digits.
    pub hash: String,
    pub unit: Unit,
    pub triangles: usize,
    /// Whether the mesh was one closed surface (then the mass properties are the mesh's own;
    /// otherwise they come from the hulls).
    pub closed: bool,
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Decomposition {
    pub resolution: u32,
    pub max_hulls: u32,
    pub concavity: f64,
    pub merge_tolerance: f64,
    pub box_tolerance: f64,
    /// "principal" (turned onto its principal axes) or "keep" (the file's axes).
    pub orient: String,
}

impl From<(&DecomposeOptions, &str)> for Decomposition {
    fn from((d, orient): (&DecomposeOptions, &str)) -> Self {
        Decomposition {
            resolution: d.resolution,
            max_hulls: d.max_hulls,
            concavity: d.concavity,
            merge_tolerance: d.merge_tolerance,
            box_tolerance: d.box_tolerance,
            orient: orient.into(),
        }
    }
}

/// A hull written as a box geom (tool frame, mm; turned `yaw` about z).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct BoxRecord {
    pub center_mm: [f64; 3],
    pub half_mm: [f64; 3],
    pub yaw_rad: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct HullRecord {
    pub vertices_mm: Vec<[f64; 3]>,
    pub faces: Vec<[u32; 3]>,
}

/// models/tools/imported/NAME.json.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ImportedRecord {
    pub name: String,
    #[serde(rename = "type")]
    pub kind: ToolKind,
    pub split: Split,
    pub source: Source,
    pub density_kg_m3: f64,
    pub decomposition: Decomposition,
    pub inertial: Inertial,
    pub grasp_hint: GraspHint,
    /// The convex pieces that are boxes, collided as MuJoCo boxes.
    pub boxes: Vec<BoxRecord>,
    /// The other convex pieces, collided as meshes.
    pub hulls: Vec<HullRecord>,
}

impl ImportedRecord {
    /// The catalogue tool this record describes.
    pub fn tool(&self) -> Tool {
        let boxes = self.boxes.iter().map(|b| Part { role: "box", shape: Shape::Box { c: b.center_mm, half: b.half_mm, yaw: b.yaw_rad } });
        let hulls = self.hulls.iter().enumerate().map(|(k, h)| Part {
            role: "hull",
            shape: Shape::Hull(Arc::new(Hull {
                name: format!("{}/hull{k}", self.name),
                mesh: TriMesh { verts: h.vertices_mm.clone(), tris: h.faces.clone() },
            })),
        });
        let parts = boxes.chain(hulls).collect();
        Tool {
            name: self.name.clone(),
            kind: self.kind,
            split: self.split,
            style: format!("imported from {}", self.source.file),
            parts,
            grasp: self.grasp_hint.clone(),
            inertial: Some(self.inertial),
            material: super::Material::Steel,
        }
    }

    /// Check what serde cannot: hull faces index their vertices, numbers are finite.
    fn validate(&self) -> Result<(), String> {
        if self.hulls.is_empty() && self.boxes.is_empty() {
            return Err("no boxes and no hulls".into());
        }
        for (k, b) in self.boxes.iter().enumerate() {
            if !b.half_mm.iter().all(|h| h.is_finite() && *h > 0.0) || !b.center_mm.iter().chain([&b.yaw_rad]).all(|v| v.is_finite()) {
                return Err(format!("boxes[{k}] needs finite numbers and positive half sizes"));
            }
        }
        for (k, h) in self.hulls.iter().enumerate() {
            if h.vertices_mm.len() < 4 || h.faces.len() < 4 {
                return Err(format!("hulls[{k}] has {} vertices and {} faces; a solid needs 4 of each", h.vertices_mm.len(), h.faces.len()));
            }
            if h.faces.iter().flatten().any(|&i| i as usize >= h.vertices_mm.len()) {
                return Err(format!("hulls[{k}].faces refer to a vertex it does not have"));
            }
            if h.vertices_mm.iter().flatten().any(|v| !v.is_finite()) {
                return Err(format!("hulls[{k}].vertices_mm has a value that is not a finite number"));
            }
        }
        if !(self.inertial.mass_kg > 0.0) {
            return Err(format!("inertial.mass_kg is {}; it must be positive", self.inertial.mass_kg));
        }
        Ok(())
    }
}

/// Read one record; errors name the file.
pub fn read_record(path: &Path) -> Result<ImportedRecord, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let rec: ImportedRecord = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    rec.validate().map_err(|e| format!("{}: {e}", path.display()))?;
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or_default();
    if rec.name != stem {
        return Err(format!("{}: name is '{}' but the file is named {stem}.json", path.display(), rec.name));
    }
    Ok(rec)
}

/// Every record in `dir`, by name; unreadable ones are reported and skipped.
pub fn read_dir(dir: &Path) -> (Vec<ImportedRecord>, Vec<String>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return (Vec::new(), Vec::new()) };
    let mut paths: Vec<PathBuf> =
        entries.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.extension().is_some_and(|x| x == "json")).collect();
    paths.sort();
    let mut records = Vec::new();
    let mut errors = Vec::new();
    for p in paths {
        match read_record(&p) {
            Ok(r) => records.push(r),
            Err(e) => errors.push(e),
        }
    }
    (records, errors)
}

static CACHE: RwLock<Option<Arc<Vec<Tool>>>> = RwLock::new(None);

/// The imported tools (read once per process; `reload` after writing one).
pub fn tools() -> Arc<Vec<Tool>> {
    if let Some(t) = CACHE.read().unwrap_or_else(|e| e.into_inner()).as_ref() {
        return t.clone();
    }
    reload()
}

/// Re-read models/tools/imported/. A record that cannot be read is reported once on stderr
/// and left out of the catalogue, so one bad file does not stop every other command.
pub fn reload() -> Arc<Vec<Tool>> {
    let (records, errors) = read_dir(&imported_dir());
    for e in errors {
        eprintln!("warning: imported tool skipped: {e}");
    }
    let builtin: Vec<String> = super::builtin_catalog().into_iter().map(|t| t.name).collect();
    let tools: Vec<Tool> = records
        .iter()
        .filter(|r| {
            let clash = builtin.contains(&r.name);
            if clash {
                eprintln!("warning: imported tool skipped: '{}' is the name of a built-in tool", r.name);
            }
            !clash
        })
        .map(ImportedRecord::tool)
        .collect();
    let tools = Arc::new(tools);
    *CACHE.write().unwrap_or_else(|e| e.into_inner()) = Some(tools.clone());
    tools
}
