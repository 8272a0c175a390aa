//! `sim tools import`: a user's mesh made into a catalogue tool — loaded in its unit, turned
//! into the tool frame, decomposed into convex hulls, its mass properties computed from the
//! mesh, a grasp hint found from its cross-sections, and the record written to
//! models/tools/imported/.
use std::f64::consts::FRAC_PI_2;
use std::path::{Path, PathBuf};

use super::imported::{BoxRecord, Decomposition, HullRecord, ImportedRecord, Source};
use super::mesh::decompose::{box_of, decompose, DecomposeOptions};
use super::mesh::frame::{to_tool_frame, Orient};
use super::mesh::mass::{mass_props, MassProps};
use super::mesh::{load, TriMesh, Unit};
use super::{GraspHint, Inertial, Split, ToolKind};

/// The 2F-85's pads are 22 mm long; a hint's cross-section is taken under them.
const PAD_LENGTH_MM: f64 = 22.0;
/// Widest cross-section a hint may pinch: the 85 mm stroke less the 20 mm the grasp opens
/// beyond the part's width.
const MAX_PINCH_MM: f64 = 65.0;
/// Sizes a tool must have to lie on the table under the wrist camera and fit the gripper.
const LENGTH_RANGE_MM: (f64, f64) = (20.0, 300.0);
const MIN_THICKNESS_MM: f64 = 0.5;

#[derive(Debug, Clone)]
pub struct ImportOptions {
    pub file: PathBuf,
    pub name: String,
    pub kind: ToolKind,
    pub split: Split,
    pub density_kg_m3: f64,
    pub unit: Unit,
    pub orient: Orient,
    pub decompose: DecomposeOptions,
}

#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    #[error(transparent)]
    Mesh(#[from] super::mesh::MeshError),
    #[error("{0}")]
    Invalid(String),
}

/// What the import made, before it is written.
#[derive(Debug, Clone)]
pub struct Imported {
    pub record: ImportedRecord,
    /// Mass properties of the hulls together (they overlap where the decomposition cut, so
    /// their volume is a little above the mesh's): reported beside the mesh's own.
    pub hull_volume_mm3: f64,
    pub mesh_volume_mm3: f64,
    pub open_edges: usize,
}

/// Check a new tool's name: lower-case letters, digits and '_', not a built-in tool's.
pub fn check_name(name: &str) -> Result<(), ImportError> {
    let ok = !name.is_empty()
        && name.len() <= 48
        && name.starts_with(|c: char| c.is_ascii_lowercase())
        && name.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
    if !ok {
        return Err(ImportError::Invalid(format!(
            "--name '{name}': use 1-48 lower-case letters, digits and '_', starting with a letter"
        )));
    }
    if super::builtin_catalog().iter().any(|t| t.name == name) {
        return Err(ImportError::Invalid(format!("--name '{name}' is a built-in tool; pick another")));
    }
    Ok(())
}

/// Run the import (nothing is written).
pub fn import(opts: &ImportOptions) -> Result<Imported, ImportError> {
    check_name(&opts.name)?;
    let d = opts.density_kg_m3;
    if !(d.is_finite() && (100.0..=25_000.0).contains(&d)) {
        return Err(ImportError::Invalid(format!("--density {d}: expected 100-25000 kg/m^3 (steel is 7900)")));
    }
    let file = opts.file.display().to_string();
    let bytes = std::fs::read(&opts.file).map_err(|e| ImportError::Invalid(format!("{file}: {e}")))?;
    let mut mesh = load(&opts.file, opts.unit)?;
    let open_edges = mesh.open_edges();
    to_tool_frame(&mut mesh, opts.orient);
    let (lo, hi) = mesh.aabb();
    let size = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
    let longest = size.iter().copied().fold(0.0, f64::max);
    if longest < LENGTH_RANGE_MM.0 || longest > LENGTH_RANGE_MM.1 {
        return Err(ImportError::Invalid(format!(
            "{file}: the mesh is {longest:.1} mm long read as --unit {}; tools must be {}-{} mm (wrong --unit?)",
            unit_name(opts.unit),
            LENGTH_RANGE_MM.0,
            LENGTH_RANGE_MM.1
        )));
    }
    if size[2] < MIN_THICKNESS_MM {
        return Err(ImportError::Invalid(format!(
            "{file}: the mesh is {:.2} mm thick; a solid tool needs at least {MIN_THICKNESS_MM} mm",
            size[2]
        )));
    }

    let hulls = decompose(&mesh, &opts.decompose);
    if hulls.is_empty() {
        return Err(ImportError::Invalid(format!("{file}: the convex decomposition found no solid pieces (is the mesh a surface with no inside?)")));
    }
    let hull_props = combine(&hulls.iter().map(mass_props).collect::<Vec<_>>());
    // An open mesh has no inside to integrate over; its hulls stand in for it.
    let mesh_props = mass_props(&mesh);
    let props = if open_edges == 0 { mesh_props } else { hull_props };
    let grasp = grasp_hint(&mesh, props.com).ok_or_else(|| {
        ImportError::Invalid(format!(
            "{file}: no part of the tool is narrower than the 2F-85 can pinch ({MAX_PINCH_MM} mm across under its {PAD_LENGTH_MM} mm pads)"
        ))
    })?;
    let inertial = inertial(&props, d);
    let fits: Vec<_> = hulls.iter().map(|h| box_of(h, opts.decompose.box_tolerance)).collect();
    let record = ImportedRecord {
        name: opts.name.clone(),
        kind: opts.kind,
        split: opts.split,
        source: Source {
            file: opts.file.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or(file.clone()),
            hash: format!("fnv1a64:{:016x}", crate::fingerprint::fnv1a64(&bytes)),
            unit: opts.unit,
            triangles: mesh.tris.len(),
            closed: open_edges == 0,
        },
        density_kg_m3: d,
        decomposition: Decomposition::from((&opts.decompose, orient_name(opts.orient))),
        inertial,
        grasp_hint: grasp,
        boxes: fits
            .iter()
            .flatten()
            .map(|b| BoxRecord { center_mm: b.c, half_mm: b.half, yaw_rad: b.yaw })
            .collect(),
        hulls: hulls
            .iter()
            .zip(&fits)
            .filter(|(_, fit)| fit.is_none())
            .map(|(h, _)| HullRecord { vertices_mm: h.verts.clone(), faces: h.tris.clone() })
            .collect(),
    };
    Ok(Imported { record, hull_volume_mm3: hull_props.volume, mesh_volume_mm3: mesh_props.volume, open_edges })
}

/// Write NAME.json (the record the catalogue reads) and NAME.xml (standalone MJCF) into `dir`.
pub fn write(imported: &Imported, dir: &Path) -> Result<Vec<PathBuf>, ImportError> {
    let io = |p: &Path, e: std::io::Error| ImportError::Invalid(format!("{}: {e}", p.display()));
    std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    let rec = &imported.record;
    let json = dir.join(format!("{}.json", rec.name));
    let mut text = serde_json::to_string(rec).expect("record serialises");
    text.push('\n');
    std::fs::write(&json, text).map_err(|e| io(&json, e))?;
    let xml = dir.join(format!("{}.xml", rec.name));
    std::fs::write(&xml, rec.tool().file_xml()).map_err(|e| io(&xml, e))?;
    Ok(vec![json, xml])
}

fn unit_name(u: Unit) -> &'static str {
    match u {
        Unit::Mm => "mm",
        Unit::Cm => "cm",
        Unit::M => "m",
        Unit::In => "in",
    }
}

fn orient_name(o: Orient) -> &'static str {
    match o {
        Orient::Principal => "principal",
        Orient::Keep => "keep",
    }
}

/// Mass properties of several solids taken together (parallel-axis theorem).
fn combine(parts: &[MassProps]) -> MassProps {
    let volume: f64 = parts.iter().map(|p| p.volume).sum();
    let mut com = [0.0; 3];
    for p in parts {
        for k in 0..3 {
            com[k] += p.volume * p.com[k] / volume;
        }
    }
    let mut inertia = [[0.0; 3]; 3];
    for p in parts {
        let d = [p.com[0] - com[0], p.com[1] - com[1], p.com[2] - com[2]];
        let d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        for i in 0..3 {
            for j in 0..3 {
                let shift = p.volume * (if i == j { d2 } else { 0.0 } - d[i] * d[j]);
                inertia[i][j] += p.inertia[i][j] + shift;
            }
        }
    }
    MassProps { volume, com, inertia }
}

/// The body's `<inertial>`: mass to 1 µg, centre to 1 µm, inertia to 7 significant digits.
fn inertial(p: &MassProps, density: f64) -> Inertial {
    let sig7 = |v: f64| if v == 0.0 { 0.0 } else { format!("{v:.6e}").parse::<f64>().unwrap() };
    let r3 = |v: f64| {
        let r = (v * 1000.0).round() / 1000.0;
        if r == 0.0 { 0.0 } else { r }
    };
    let i = p.inertia_kg_m2(density);
    Inertial {
        mass_kg: (p.mass_kg(density) * 1e9).round() / 1e9,
        com_mm: p.com.map(r3),
        inertia_kg_m2: [i[0][0], i[1][1], i[2][2], i[0][1], i[0][2], i[1][2]].map(sig7),
    }
}

/// The grasp hint of a tool in its frame: the fingers close across the length (along y) under
/// a 22 mm window of the length, at the window closest to the centre of mass whose
/// cross-section the gripper can pinch; the width is that cross-section's extent in y.
fn grasp_hint(mesh: &TriMesh, com: [f64; 3]) -> Option<GraspHint> {
    let (lo, hi) = mesh.aabb();
    let half = 0.5 * PAD_LENGTH_MM;
    let (first, last) = if hi[0] - lo[0] > PAD_LENGTH_MM { (lo[0] + half, hi[0] - half) } else { (0.5 * (lo[0] + hi[0]), 0.5 * (lo[0] + hi[0])) };
    let steps = ((last - first) / 1.0).floor() as usize;
    let mut best: Option<(f64, f64, [f64; 3])> = None;
    for k in 0..=steps {
        let x = first + k as f64;
        let Some((y0, y1, top)) = slab_extent(mesh, x - half, x + half) else { continue };
        let width = y1 - y0;
        if width > MAX_PINCH_MM || top < MIN_THICKNESS_MM {
            continue;
        }
        let score = (x - com[0]).abs();
        if best.is_none_or(|(s, w, _)| score < s - 1e-9 || (score < s + 1e-9 && width < w)) {
            best = Some((score, width, [x, 0.5 * (y0 + y1), 0.5 * top]));
        }
    }
    let round2 = |v: f64| {
        let r = (v * 100.0).round() / 100.0;
        if r == 0.0 { 0.0 } else { r }
    };
    best.map(|(_, width, pos)| GraspHint {
        pos_mm: pos.map(round2),
        yaw_rad: (FRAC_PI_2 * 1e6).round() / 1e6,
        width_mm: round2(width),
        part: "body".into(),
    })
}

/// The extent in y and the top in z of the mesh's part between x = x0 and x = x1: every
/// triangle clipped to the slab.
fn slab_extent(mesh: &TriMesh, x0: f64, x1: f64) -> Option<(f64, f64, f64)> {
    let mut y = (f64::MAX, f64::MIN);
    let mut top = f64::MIN;
    for t in &mesh.tris {
        let poly: Vec<[f64; 3]> = t.iter().map(|&i| mesh.verts[i as usize]).collect();
        let poly = clip(&poly, |p| p[0] - x0);
        let poly = clip(&poly, |p| x1 - p[0]);
        for p in &poly {
            y = (y.0.min(p[1]), y.1.max(p[1]));
            top = top.max(p[2]);
        }
    }
    (y.0 <= y.1).then_some((y.0, y.1, top))
}

/// The part of a convex polygon where `inside(p) >= 0` (one Sutherland–Hodgman pass).
fn clip(poly: &[[f64; 3]], inside: impl Fn(&[f64; 3]) -> f64) -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        let (da, db) = (inside(&a), inside(&b));
        if da >= 0.0 {
            out.push(a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            let t = da / (da - db);
            out.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])]);
        }
    }
    out
}
