//! Volume, centre of mass and inertia of a closed triangle mesh of uniform density, by the
//! divergence theorem: the solid is a signed sum of tetrahedra from the origin to each
//! triangle, so concave parts and holes count exactly (unlike a sum over convex pieces,
//! which overlap).
use super::TriMesh;

/// Mass properties per unit density, in mm: volume (mm^3), centre of mass (mm) and the
/// inertia tensor about the centre of mass (mm^5; times density gives kg mm^2 per kg/mm^3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProps {
    pub volume: f64,
    pub com: [f64; 3],
    pub inertia: [[f64; 3]; 3],
}

impl MassProps {
    /// Mass in kg at `density` kg/m^3.
    pub fn mass_kg(&self, density: f64) -> f64 {
        self.volume * 1e-9 * density
    }

    /// Inertia about the centre of mass in kg m^2 at `density` kg/m^3.
    pub fn inertia_kg_m2(&self, density: f64) -> [[f64; 3]; 3] {
        self.inertia.map(|row| row.map(|v| v * density * 1e-15))
    }
}

/// The mesh's mass properties. The sign of the volume is normalised, so a surface whose
/// triangles all face inwards gives the same result as one facing outwards.
pub fn mass_props(mesh: &TriMesh) -> MassProps {
    let mut vol = 0.0;
    let mut first = [0.0; 3];
    // Second moment ∫ x xᵀ dV about the origin.
    let mut second = [[0.0; 3]; 3];
    for t in &mesh.tris {
        let [a, b, c] = t.map(|i| mesh.verts[i as usize]);
        let det = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
        vol += det / 6.0;
        let s = [a[0] + b[0] + c[0], a[1] + b[1] + c[1], a[2] + b[2] + c[2]];
        for i in 0..3 {
            first[i] += det / 24.0 * s[i];
            for j in 0..3 {
                // ∫ over the tetrahedron (0, a, b, c): det/120 (a aᵀ + b bᵀ + c cᵀ + s sᵀ).
                second[i][j] += det / 120.0 * (a[i] * a[j] + b[i] * b[j] + c[i] * c[j] + s[i] * s[j]);
            }
        }
    }
    if vol < 0.0 {
        vol = -vol;
        first = first.map(|v| -v);
        second = second.map(|r| r.map(|v| -v));
    }
    let com = first.map(|v| v / vol);
    // Second moment about the centre of mass, then I = tr(C) 1 - C.
    let mut c = second;
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] -= vol * com[i] * com[j];
        }
    }
    let tr = c[0][0] + c[1][1] + c[2][2];
    let mut inertia = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            inertia[i][j] = if i == j { tr - c[i][j] } else { -c[i][j] };
        }
    }
    MassProps { volume: vol, com, inertia }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An axis-aligned box as 12 outward triangles.
    fn cuboid(lo: [f64; 3], hi: [f64; 3]) -> TriMesh {
        let mut verts = Vec::new();
        for k in 0..8 {
            verts.push([
                if k & 1 == 0 { lo[0] } else { hi[0] },
                if k & 2 == 0 { lo[1] } else { hi[1] },
                if k & 4 == 0 { lo[2] } else { hi[2] },
            ]);
        }
        let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
        let tris = quads.iter().flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]).collect();
        TriMesh { verts, tris }
    }

    #[test]
    fn a_box_has_the_textbook_mass_properties() {
        let m = cuboid([1.0, 2.0, 3.0], [11.0, 6.0, 5.0]);
        assert_eq!(m.open_edges(), 0);
        let p = mass_props(&m);
        let (a, b, c) = (10.0, 4.0, 2.0);
        let v = a * b * c;
        assert!((p.volume - v).abs() < 1e-9);
        for (got, want) in p.com.iter().zip([6.0, 4.0, 4.0]) {
            assert!((got - want).abs() < 1e-9);
        }
        let want = [v * (b * b + c * c) / 12.0, v * (a * a + c * c) / 12.0, v * (a * a + b * b) / 12.0];
        for i in 0..3 {
            assert!((p.inertia[i][i] - want[i]).abs() < 1e-6, "{i}: {} vs {}", p.inertia[i][i], want[i]);
            for j in 0..3 {
                if i != j {
                    assert!(p.inertia[i][j].abs() < 1e-6);
                }
            }
        }
    }

    #[test]
    fn inside_out_triangles_give_the_same_result() {
        let m = cuboid([0.0; 3], [3.0, 2.0, 1.0]);
        let flipped = TriMesh { verts: m.verts.clone(), tris: m.tris.iter().map(|t| [t[0], t[2], t[1]]).collect() };
        let (a, b) = (mass_props(&m), mass_props(&flipped));
        assert!((a.volume - b.volume).abs() < 1e-12 && a.volume > 0.0);
        for i in 0..3 {
            assert!((a.com[i] - b.com[i]).abs() < 1e-12);
            for j in 0..3 {
                assert!((a.inertia[i][j] - b.inertia[i][j]).abs() < 1e-12);
            }
        }
    }
}
