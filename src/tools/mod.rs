//! The surgical-tool library: procedurally generated steel instruments built from convex
//! primitives (so MuJoCo's collision is exact for ring handles and other non-convex shapes),
//! a fixed catalogue with a seen/unseen split, MJCF files under models/tools/ and an index;
//! plus the instruments users import from meshes (`import`, `imported`), in their own split.
//!
//! Tool frame: x along the length, y across, z up from the flat underside (z = 0), origin at
//! the centre of the tool's footprint. Lying flat on the table, a tool's body sits at z = 0.
pub mod cli;
pub mod graded;
pub mod import;
pub mod imported;
pub mod kinds;
pub mod mesh;
pub mod prim;

use std::fmt::Write;
use std::path::{Path, PathBuf};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

pub use kinds::ToolKind;
pub use prim::{Part, Shape};

/// Stainless steel (AISI 304/420), kg/m^3.
pub const STEEL_DENSITY: f64 = 7900.0;
/// Printed PLA, kg/m^3.
pub const PLA_DENSITY: f64 = 1240.0;
/// Seed of the catalogue's parameters; changing it changes every tool.
pub const CATALOG_SEED: u64 = 0x6752_4153_5053_494d; // "gRASPSIM"
pub const SEEN_PER_KIND: usize = 3;
pub const UNSEEN_PER_KIND: usize = 1;
/// Contact attributes every tool geom carries after its material and density. Stiff contacts (solref 5 ms, solimp up to
/// 0.99, given weight by solmix over the table's defaults) keep resting penetration at
/// ~0.02 mm, so depth images show a tool's true thickness; friction 0.4 is steel on the
/// table's laminate (the gripper pads' own friction 1.0 wins where they touch: MuJoCo takes
/// the larger one).
pub const GEOM_ATTRS: &str = r#"contype="1" conaffinity="3" friction="0.4 0.005 0.0001" solref="0.005 1" solimp="0.95 0.99 0.001" solmix="10""#;
/// The free joint of every tool. A thin instrument's inertia about its long axis is tiny
/// (a 2.4 mm probe: ~5e-9 kg m^2), so in a falling pile one knock can spin it at hundreds
/// of rad/s, where explicit Euler's gyroscopic term diverges (omega * dt ~ 1). A rotor-like
/// armature of 1e-6 kg m^2 (and 1e-6 kg on the translations: 0.01 % of the lightest tool)
/// floors that inertia, and light damping (1e-5 N m s: 10/s on the floored axis, < 0.001/s
/// on the translations) bleeds spin; MuJoCo integrates both implicitly.
pub const FREE_JOINT_ATTRS: &str = r#"armature="1e-06" damping="1e-05""#;
/// The steel material as models/table.xml defines it (repeated in standalone tool files).
pub const STEEL_MATERIAL: &str =
    r#"<material name="steel" rgba="0.78 0.8 0.83 1" specular="0.9" shininess="0.8" reflectance="0.2"/>"#;

/// What a tool is made of: its MJCF material (models/table.xml) and density.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Material {
    /// Stainless steel, shiny: the surgical instruments.
    Steel,
    /// Matte printed PLA (1,240 kg/m^3): the graded object set, as EGAD's objects are printed.
    Plastic,
}

impl Material {
    pub fn name(self) -> &'static str {
        match self {
            Material::Steel => "steel",
            Material::Plastic => "plastic",
        }
    }

    pub fn density_kg_m3(self) -> f64 {
        match self {
            Material::Steel => STEEL_DENSITY,
            Material::Plastic => PLA_DENSITY,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Split {
    Seen,
    Unseen,
    /// Tools a user imported (`sim tools import`): their own pool, so importing one never
    /// changes the seeded scenes or datasets of the built-in splits.
    Imported,
    /// The graded object set (`graded`): 7 grasp difficulties × 7 shape complexities, its own
    /// scene (`scenes/graded.json`).
    Graded,
}

impl Split {
    pub fn as_str(self) -> &'static str {
        match self {
            Split::Seen => "seen",
            Split::Unseen => "unseen",
            Split::Imported => "imported",
            Split::Graded => "graded",
        }
    }
}

impl std::fmt::Display for Split {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Where a parallel gripper should pinch a tool, in the tool frame.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct GraspHint {
    /// Grasp centre, mm (z is half the local thickness: the pads' mid-height).
    pub pos_mm: [f64; 3],
    /// Direction the fingers close along, radians about the tool's z from its x axis.
    pub yaw_rad: f64,
    /// Extent of the tool across the closing direction under the 22 mm pads, mm
    /// (the opening needed; the 2F-85 strokes 85 mm).
    pub width_mm: f64,
    /// The part pinched ("handle", "box_lock", "arms", ...).
    pub part: String,
}

/// One instrument of the catalogue.
#[derive(Debug, Clone)]
pub struct Tool {
    pub name: String,
    pub kind: ToolKind,
    pub split: Split,
    pub style: String,
    pub parts: Vec<Part>,
    pub grasp: GraspHint,
    /// Mass properties computed from an imported mesh; None lets MuJoCo compute them from the
    /// geoms (exact for the built-in tools, whose primitives do not overlap much).
    pub inertial: Option<Inertial>,
    pub material: Material,
}

/// A body's mass properties in the tool frame.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct Inertial {
    pub mass_kg: f64,
    pub com_mm: [f64; 3],
    /// Inertia about the centre of mass, kg m^2: xx yy zz xy xz yz (MJCF's fullinertia).
    pub inertia_kg_m2: [f64; 6],
}

/// Bounding box in the tool frame, mm.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct BBox {
    pub min: [f64; 3],
    pub max: [f64; 3],
}

/// An entry of models/tools/index.json.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ToolInfo {
    pub name: String,
    #[serde(rename = "type")]
    pub kind: ToolKind,
    pub split: Split,
    pub style: String,
    pub file: String,
    pub length_mm: f64,
    pub width_mm: f64,
    pub thickness_mm: f64,
    pub mass_kg: f64,
    pub bbox_mm: BBox,
    pub n_geoms: usize,
    pub grasp_hint: GraspHint,
}

fn round_to(x: f64, dec: i32) -> f64 {
    let p = 10f64.powi(dec);
    let r = (x * p).round() / p;
    if r == 0.0 { 0.0 } else { r }
}

impl Tool {
    pub fn bbox(&self) -> BBox {
        let mut lo = [f64::MAX; 3];
        let mut hi = [f64::MIN; 3];
        for p in &self.parts {
            let (a, b) = p.shape.aabb();
            for k in 0..3 {
                lo[k] = lo[k].min(a[k]);
                hi[k] = hi[k].max(b[k]);
            }
        }
        BBox { min: lo.map(|v| round_to(v, 3)), max: hi.map(|v| round_to(v, 3)) }
    }

    /// Mass as MuJoCo computes it: from the imported mesh, else from the geoms (sum of
    /// primitive volumes × the material's density), kg.
    pub fn mass_kg(&self) -> f64 {
        if let Some(i) = &self.inertial {
            return i.mass_kg;
        }
        let vol_mm3: f64 = self.parts.iter().map(|p| p.shape.volume()).sum();
        vol_mm3 * 1e-9 * self.material.density_kg_m3()
    }

    /// The `<mesh>` assets this tool's geoms use (one per line, `indent` before each); empty
    /// for the built-in tools, which are primitives only.
    pub fn asset_xml(&self, indent: &str) -> String {
        let mut s = String::new();
        for p in &self.parts {
            if let Shape::Hull(h) = &p.shape {
                writeln!(s, "{indent}{}", h.asset_xml()).unwrap();
            }
        }
        s
    }

    pub fn thickness_mm(&self) -> f64 {
        let b = self.bbox();
        round_to(b.max[2] - b.min[2], 3)
    }

    pub fn length_mm(&self) -> f64 {
        let b = self.bbox();
        round_to(b.max[0] - b.min[0], 3)
    }

    pub fn info(&self) -> ToolInfo {
        let b = self.bbox();
        ToolInfo {
            name: self.name.clone(),
            kind: self.kind,
            split: self.split,
            style: self.style.to_string(),
            file: match self.split {
                Split::Imported => format!("models/tools/imported/{}.xml", self.name),
                // Built by the scenes that use them; no model file of their own.
                Split::Graded => "src/tools/graded.rs".into(),
                Split::Seen | Split::Unseen => format!("models/tools/{}.xml", self.name),
            },
            length_mm: round_to(b.max[0] - b.min[0], 3),
            width_mm: round_to(b.max[1] - b.min[1], 3),
            thickness_mm: round_to(b.max[2] - b.min[2], 3),
            mass_kg: round_to(self.mass_kg(), 6),
            bbox_mm: b,
            n_geoms: self.parts.len(),
            grasp_hint: self.grasp.clone(),
        }
    }

    /// The tool as one MJCF `<body>` with a free joint, named `instance`, placed at `pos`
    /// (metres) turned by `quat` (w x y z). Geoms are named `instance/role<k>`.
    pub fn body_xml(&self, instance: &str, pos: [f64; 3], quat: [f64; 4], indent: &str) -> String {
        let mut s = String::new();
        let p = pos.map(|v| prim::fmt_fixed(v, 9));
        let q = quat.map(|v| prim::fmt_fixed(v, 12));
        writeln!(
            s,
            r#"{indent}<body name="{instance}" pos="{} {} {}" quat="{} {} {} {}">"#,
            p[0], p[1], p[2], q[0], q[1], q[2], q[3]
        )
        .unwrap();
        writeln!(s, r#"{indent}  <joint name="{instance}_free" type="free" {FREE_JOINT_ATTRS}/>"#).unwrap();
        if let Some(i) = &self.inertial {
            let c = i.com_mm.map(prim::num);
            let f = i.inertia_kg_m2.map(|v| format!("{v:.6e}"));
            writeln!(
                s,
                r#"{indent}  <inertial pos="{} {} {}" mass="{}" fullinertia="{}"/>"#,
                c[0],
                c[1],
                c[2],
                prim::fmt_fixed(i.mass_kg, 9),
                f.join(" ")
            )
            .unwrap();
        }
        let mut counts: Vec<(&str, usize)> = Vec::new();
        for part in &self.parts {
            let k = match counts.iter_mut().find(|(r, _)| *r == part.role) {
                Some((_, n)) => {
                    *n += 1;
                    *n - 1
                }
                None => {
                    counts.push((part.role, 1));
                    0
                }
            };
            writeln!(
                s,
                r#"{indent}  <geom name="{instance}/{}{k}" {} material="{}" density="{}" {GEOM_ATTRS}/>"#,
                part.role,
                part.shape.mjcf_attrs(),
                self.material.name(),
                self.material.density_kg_m3()
            )
            .unwrap();
        }
        writeln!(s, "{indent}</body>").unwrap();
        s
    }

    /// The standalone MJCF file of models/tools/<name>.xml.
    pub fn file_xml(&self) -> String {
        let i = self.info();
        let mut s = String::new();
        writeln!(s, "<!-- graspsim surgical tool library: {} ({}, {} split; {}).", self.name, self.kind, self.split, self.style).unwrap();
        writeln!(
            s,
            "     Length {} mm, width {} mm, thickness {} mm, mass {} g, {} convex geoms of stainless steel.",
            i.length_mm,
            i.width_mm,
            i.thickness_mm,
            round_to(i.mass_kg * 1000.0, 2),
            i.n_geoms
        )
        .unwrap();
        writeln!(s, "     Tool frame: x along the length, z up from the flat underside at z = 0.").unwrap();
        if self.split == Split::Imported {
            writeln!(s, "     Written by `sim tools import` (src/tools/import.rs); do not edit by hand. -->").unwrap();
        } else {
            writeln!(s, "     Generated by `sim tools generate` (src/tools/); do not edit by hand. -->").unwrap();
        }
        writeln!(s, r#"<mujoco model="{}">"#, self.name).unwrap();
        writeln!(s, r#"  <compiler angle="radian"/>"#).unwrap();
        writeln!(s, "  <asset>\n    {STEEL_MATERIAL}\n{}  </asset>", self.asset_xml("    ")).unwrap();
        writeln!(s, "  <worldbody>").unwrap();
        s.push_str(&self.body_xml(&self.name, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0], "    "));
        writeln!(s, "  </worldbody>").unwrap();
        writeln!(s, "</mujoco>").unwrap();
        s
    }
}

/// Build one tool of the catalogue: the `variant`-th of its kind and split.
fn make_tool(kind: ToolKind, split: Split, variant: usize) -> Tool {
    let ki = ToolKind::ALL.iter().position(|k| *k == kind).unwrap() as u64;
    let vi = variant as u64 + if split == Split::Unseen { 8 } else { 0 };
    let mut rng = ChaCha8Rng::seed_from_u64(CATALOG_SEED ^ (ki << 8 | vi));
    let unseen = split == Split::Unseen;
    let d = kinds::design(kind, unseen, &mut rng, variant);
    let (parts, grasp) = centred(d.b.parts, d.grasp.0, d.grasp.1, d.grasp.2);
    let code = if unseen { 'u' } else { 's' };
    let (seen_style, unseen_style) = kind.styles();
    Tool {
        name: format!("{}_{}{:02}", kind.as_str(), code, variant + 1),
        kind,
        split,
        style: if unseen { unseen_style } else { seen_style }.to_string(),
        parts,
        grasp,
        inertial: None,
        material: Material::Steel,
    }
}

/// `parts` moved so their footprint is centred on the origin, and the hint for a grasp at `g`
/// (before the move) on `part`, closing along `yaw`.
fn centred(mut parts: Vec<Part>, g: [f64; 2], part: &str, yaw: f64) -> (Vec<Part>, GraspHint) {
    let (lo, hi) = prim::Builder { parts: parts.clone() }.aabb();
    let shift = [prim::r2(-0.5 * (lo[0] + hi[0])), prim::r2(-0.5 * (lo[1] + hi[1]))];
    for p in &mut parts {
        p.shape.translate(shift);
    }
    let hint = grasp_hint(&parts, [g[0] + shift[0], g[1] + shift[1]], part, yaw);
    (parts, hint)
}

/// The hint for a grasp centred at `g` closing along `yaw`: the width is the extent, across
/// the closing direction, of every part overlapping the pads' 22 mm footprint.
fn grasp_hint(parts: &[Part], g: [f64; 2], part: &str, yaw: f64) -> GraspHint {
    let (c, s) = (yaw.cos(), yaw.sin());
    let mut lo = f64::MAX;
    let mut hi = f64::MIN;
    let mut top: f64 = 0.0;
    for p in parts {
        let (a, b) = p.shape.aabb();
        // Corners of the part's box in the grasp frame (u: closing, v: along the pads).
        let mut ulo = f64::MAX;
        let mut uhi = f64::MIN;
        let mut vlo = f64::MAX;
        let mut vhi = f64::MIN;
        for x in [a[0], b[0]] {
            for y in [a[1], b[1]] {
                let (dx, dy) = (x - g[0], y - g[1]);
                let uu = dx * c + dy * s;
                let vv = -dx * s + dy * c;
                ulo = ulo.min(uu);
                uhi = uhi.max(uu);
                vlo = vlo.min(vv);
                vhi = vhi.max(vv);
            }
        }
        if vhi >= -11.0 && vlo <= 11.0 && ulo <= 45.0 && uhi >= -45.0 {
            lo = lo.min(ulo);
            hi = hi.max(uhi);
            top = top.max(b[2]);
        }
    }
    GraspHint {
        pos_mm: [round_to(g[0], 2), round_to(g[1], 2), round_to(0.5 * top, 2)],
        yaw_rad: round_to(yaw, 6),
        width_mm: round_to(hi - lo, 2),
        part: part.to_string(),
    }
}

/// The catalogue: the built-in tools, the graded object set, then the imported tools
/// (models/tools/imported/).
pub fn catalog() -> Vec<Tool> {
    let mut all = builtin_catalog();
    all.extend(graded::set());
    all.extend(imported::tools().iter().cloned());
    all
}

/// The fixed procedural catalogue: for every kind, 3 seen and 1 unseen tool (27 + 9 = 36).
pub fn builtin_catalog() -> Vec<Tool> {
    let mut out = Vec::new();
    for split in [Split::Seen, Split::Unseen] {
        for kind in ToolKind::ALL {
            let n = if split == Split::Seen { SEEN_PER_KIND } else { UNSEEN_PER_KIND };
            for v in 0..n {
                out.push(make_tool(kind, split, v));
            }
        }
    }
    out
}

/// A catalogue tool by name.
pub fn find(name: &str) -> Option<Tool> {
    catalog().into_iter().find(|t| t.name == name)
}

/// Directory holding the generated tool files.
pub fn tools_dir() -> PathBuf {
    crate::assets::asset_root().join("models").join("tools")
}

/// Everything `sim tools generate` writes, as (file name, contents), in a fixed order.
pub fn generated_files() -> Vec<(String, String)> {
    let cat = builtin_catalog();
    let mut files: Vec<(String, String)> = cat.iter().map(|t| (format!("{}.xml", t.name), t.file_xml())).collect();
    let index: Vec<ToolInfo> = cat.iter().map(|t| t.info()).collect();
    let mut json = serde_json::to_string_pretty(&index).expect("index serialises");
    json.push('\n');
    files.push(("index.json".into(), json));
    files
}

/// Write every generated file into `dir`; returns the paths written.
pub fn write_all(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let mut out = Vec::new();
    for (name, text) in generated_files() {
        let p = dir.join(&name);
        std::fs::write(&p, text)?;
        out.push(p);
    }
    Ok(out)
}

/// The committed index (models/tools/index.json).
pub fn load_index() -> Result<Vec<ToolInfo>, String> {
    let p = tools_dir().join("index.json");
    let text = std::fs::read_to_string(&p).map_err(|e| format!("{}: {e}", p.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", p.display()))
}
