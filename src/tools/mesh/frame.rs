//! Putting a mesh into the tool frame the library uses: x along the length, y across, z up
//! from the flat underside at z = 0, the footprint centred on the origin.
use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use super::mass::mass_props;
use super::TriMesh;

/// How to orient an imported mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Orient {
    /// Turn it onto its principal axes: the axis of least inertia (the length) becomes x,
    /// the axis of most inertia (the normal of a flat instrument) becomes z.
    Principal,
    /// Keep the file's axes (its z is up); only move it.
    Keep,
}

/// The mesh moved into the tool frame. Returns the rotation applied (rows: the new axes in
/// the file's coordinates).
pub fn to_tool_frame(mesh: &mut TriMesh, orient: Orient) -> [[f64; 3]; 3] {
    let rot = match orient {
        Orient::Keep => Matrix3::identity(),
        Orient::Principal => principal_axes(mesh),
    };
    let com = Vector3::from(mass_props(mesh).com);
    mesh.map_verts(|v| (rot * (Vector3::from(v) - com)).into());
    let (lo, hi) = mesh.aabb();
    let shift = [-0.5 * (lo[0] + hi[0]), -0.5 * (lo[1] + hi[1]), -lo[2]];
    mesh.map_verts(|v| [v[0] + shift[0], v[1] + shift[1], v[2] + shift[2]]);
    [0, 1, 2].map(|r| [rot[(r, 0)], rot[(r, 1)], rot[(r, 2)]])
}

/// Rows x, y, z of the principal frame, each axis's largest component made positive so the
/// result does not depend on the eigen solver's sign choice.
fn principal_axes(mesh: &TriMesh) -> Matrix3<f64> {
    let i = mass_props(mesh).inertia;
    let m = Matrix3::from_fn(|r, c| i[r][c]);
    let eig = SymmetricEigen::new(m);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let canon = |v: Vector3<f64>| {
        let k = (0..3).max_by(|&a, &b| v[a].abs().total_cmp(&v[b].abs())).unwrap();
        if v[k] < 0.0 { -v } else { v }
    };
    let x = canon(eig.eigenvectors.column(order[0]).into_owned());
    let z = canon(eig.eigenvectors.column(order[2]).into_owned());
    let y = z.cross(&x);
    Matrix3::from_rows(&[x.transpose(), y.transpose(), z.transpose()])
}
