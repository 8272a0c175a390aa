//! Triangle meshes a user brings (STL or OBJ, e.g. a CAD export or a scan of an instrument):
//! loading with units, the mass properties of a closed mesh, the tool frame, and the
//! approximate convex decomposition MuJoCo collides.
pub mod decompose;
pub mod frame;
pub mod mass;

use std::path::Path;

/// A triangle mesh in millimetres.
#[derive(Debug, Clone, PartialEq)]
pub struct TriMesh {
    pub verts: Vec<[f64; 3]>,
    pub tris: Vec<[u32; 3]>,
}

/// The length unit a mesh file is written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Unit {
    Mm,
    Cm,
    M,
    In,
}

impl Unit {
    pub fn to_mm(self) -> f64 {
        match self {
            Unit::Mm => 1.0,
            Unit::Cm => 10.0,
            Unit::M => 1000.0,
            Unit::In => 25.4,
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    #[error("{0}: {1}")]
    Read(String, String),
    #[error("{0}: unsupported mesh format (expected .stl or .obj)")]
    Format(String),
    #[error("{0}: {1}")]
    Invalid(String, String),
}

impl TriMesh {
    /// Bounds: (min, max), mm.
    pub fn aabb(&self) -> ([f64; 3], [f64; 3]) {
        let mut lo = [f64::MAX; 3];
        let mut hi = [f64::MIN; 3];
        for v in &self.verts {
            for k in 0..3 {
                lo[k] = lo[k].min(v[k]);
                hi[k] = hi[k].max(v[k]);
            }
        }
        (lo, hi)
    }

    /// Number of directed edges without their opposite twin: 0 for a closed, consistently
    /// oriented surface.
    pub fn open_edges(&self) -> usize {
        let mut count: std::collections::HashMap<(u32, u32), i32> = std::collections::HashMap::new();
        for t in &self.tris {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                *count.entry((a, b)).or_default() += 1;
            }
        }
        count.iter().filter(|(&(a, b), &n)| n != 1 || count.get(&(b, a)) != Some(&1)).count()
    }

    /// Apply `f` to every vertex.
    pub fn map_verts(&mut self, f: impl Fn([f64; 3]) -> [f64; 3]) {
        for v in &mut self.verts {
            *v = f(*v);
        }
    }

    /// Drop triangles with a repeated vertex or (almost) no area, and vertices no triangle uses.
    fn clean(mut self) -> TriMesh {
        let area2 = |t: &[u32; 3]| {
            let [a, b, c] = t.map(|i| self.verts[i as usize]);
            let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            let w = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
            let n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
            (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt()
        };
        let tris: Vec<[u32; 3]> = self
            .tris
            .iter()
            .filter(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2] && area2(t) > 1e-12)
            .copied()
            .collect();
        let mut remap = vec![u32::MAX; self.verts.len()];
        let mut verts = Vec::new();
        for t in &tris {
            for &i in t {
                if remap[i as usize] == u32::MAX {
                    remap[i as usize] = verts.len() as u32;
                    verts.push(self.verts[i as usize]);
                }
            }
        }
        self.tris = tris.iter().map(|t| t.map(|i| remap[i as usize])).collect();
        self.verts = verts;
        self
    }
}

/// Load an STL (binary or ASCII) or OBJ file, scaled to millimetres. Vertices at the same
/// position are merged, so a closed surface stays closed.
pub fn load(path: &Path, unit: Unit) -> Result<TriMesh, MeshError> {
    let name = path.display().to_string();
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let raw = match ext.as_deref() {
        Some("stl") => load_stl(path, &name)?,
        Some("obj") => load_obj(path, &name)?,
        _ => return Err(MeshError::Format(name)),
    };
    if let Some(v) = raw.verts.iter().flatten().find(|v| !v.is_finite()) {
        return Err(MeshError::Invalid(name, format!("vertex coordinate {v} is not a finite number")));
    }
    let s = unit.to_mm();
    let mut mesh = weld(raw).clean();
    mesh.map_verts(|v| v.map(|c| c * s));
    if mesh.tris.len() < 4 {
        return Err(MeshError::Invalid(name, format!("{} usable triangles; a solid needs at least 4", mesh.tris.len())));
    }
    Ok(mesh)
}

fn load_stl(path: &Path, name: &str) -> Result<TriMesh, MeshError> {
    let mut f = std::fs::File::open(path).map_err(|e| MeshError::Read(name.into(), e.to_string()))?;
    let m = stl_io::read_stl(&mut f).map_err(|e| MeshError::Read(name.into(), format!("not a readable STL file ({e})")))?;
    let verts = m.vertices.iter().map(|v| v.0.map(f64::from)).collect::<Vec<_>>();
    let mut tris = Vec::with_capacity(m.faces.len());
    for f in &m.faces {
        if f.vertices.iter().any(|&i| i >= verts.len()) {
            return Err(MeshError::Invalid(name.into(), "a triangle refers to a vertex the file does not have".into()));
        }
        tris.push(f.vertices.map(|i| i as u32));
    }
    Ok(TriMesh { verts, tris })
}

fn load_obj(path: &Path, name: &str) -> Result<TriMesh, MeshError> {
    let opts = tobj::LoadOptions { triangulate: true, ..Default::default() };
    let (models, _materials) =
        tobj::load_obj(path, &opts).map_err(|e| MeshError::Read(name.into(), format!("not a readable OBJ file ({e})")))?;
    let mut mesh = TriMesh { verts: Vec::new(), tris: Vec::new() };
    for m in &models {
        let base = mesh.verts.len() as u32;
        let n = m.mesh.positions.len() / 3;
        mesh.verts.extend(m.mesh.positions.chunks_exact(3).map(|p| [p[0] as f64, p[1] as f64, p[2] as f64]));
        for t in m.mesh.indices.chunks_exact(3) {
            if t.iter().any(|&i| i as usize >= n) {
                return Err(MeshError::Invalid(name.into(), "a face refers to a vertex the file does not have".into()));
            }
            mesh.tris.push([base + t[0], base + t[1], base + t[2]]);
        }
    }
    Ok(mesh)
}

/// Merge vertices with bit-identical coordinates (STL repeats each vertex per triangle;
/// OBJ files from several objects share none).
fn weld(mesh: TriMesh) -> TriMesh {
    let mut index: std::collections::HashMap<[u64; 3], u32> = std::collections::HashMap::new();
    let mut verts = Vec::new();
    let remap: Vec<u32> = mesh
        .verts
        .iter()
        .map(|v| {
            let key = v.map(|c| (c + 0.0).to_bits());
            *index.entry(key).or_insert_with(|| {
                verts.push(*v);
                verts.len() as u32 - 1
            })
        })
        .collect();
    TriMesh { verts, tris: mesh.tris.iter().map(|t| t.map(|i| remap[i as usize])).collect() }
}
