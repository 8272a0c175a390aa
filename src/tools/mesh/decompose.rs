//! Approximate convex decomposition (V-HACD, from the parry3d-f64 crate) of a mesh into the
//! convex hulls MuJoCo 2.2 collides exactly: MuJoCo collides a mesh geom as its convex hull,
//! so a ring handle given as one mesh would collide as a solid disc.
use parry3d_f64::math::Vector;
use parry3d_f64::transformation::vhacd::{VHACDParameters, VHACD};
use parry3d_f64::transformation::try_convex_hull;

use super::mass::mass_props;
use super::TriMesh;

/// Decomposition settings (the `sim tools import` flags).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DecomposeOptions {
    /// Voxels along the mesh's longest side. A thin instrument needs enough of them across its
    /// thickness for the cutting planes to see its shape: 256 puts 0.6 mm voxels on a
    /// 150 mm tool.
    pub resolution: u32,
    /// Most hulls to keep.
    pub max_hulls: u32,
    /// Largest concavity (V-HACD's, relative to the mesh size) a hull may hide.
    pub concavity: f64,
    /// Touching hulls are merged while the hull of the pair adds at most this fraction to
    /// their volumes.
    pub merge_tolerance: f64,
    /// A hull becomes a box geom when its bounding box is at most this fraction bigger
    /// (see `box_of`).
    pub box_tolerance: f64,
}

impl Default for DecomposeOptions {
    fn default() -> Self {
        DecomposeOptions { resolution: 256, max_hulls: 32, concavity: 0.002, merge_tolerance: 0.02, box_tolerance: 0.02 }
    }
}

/// Hulls smaller than this carry no contact worth having (and MuJoCo rejects near-flat ones).
const MIN_HULL_VOLUME_MM3: f64 = 0.5;
const MIN_HULL_EXTENT_MM: f64 = 0.2;

/// The convex pieces of `mesh`, each a closed outward-facing triangle mesh, vertices rounded
/// to 1 µm so files written from them are short and reproducible. Hulls are built from the
/// mesh's own triangles clipped to each voxel part, so they keep the mesh's true surface
/// rather than the voxels' staircase.
pub fn decompose(mesh: &TriMesh, opts: &DecomposeOptions) -> Vec<TriMesh> {
    let params = VHACDParameters {
        resolution: opts.resolution,
        max_convex_hulls: opts.max_hulls,
        concavity: opts.concavity,
        ..Default::default()
    };
    let points: Vec<Vector> = mesh.verts.iter().map(|v| Vector::new(v[0], v[1], v[2])).collect();
    let vhacd = VHACD::decompose(&params, &points, &mesh.tris, true);
    let mut hulls = Vec::new();
    for (pts, _) in vhacd.compute_exact_convex_hulls(&points, &mesh.tris) {
        if let Some(h) = rounded_hull(pts.iter().map(|p| [p.x, p.y, p.z])) {
            hulls.push(h);
        }
    }
    merge(hulls, opts.merge_tolerance)
}

/// V-HACD cuts a whole part with each axis-aligned plane, so a plane meant for a ring handle
/// also slices the straight shaft beside it lengthwise, into slivers a fraction of a
/// millimetre wide. A gripper pad closing on a sliver pushes through it, and MuJoCo's
/// convex-convex contact (MPR: one point per pair, its direction taken along the line between
/// the two shapes' centres) then points up or down, not across: the pads press on the tool
/// instead of pinching it. So touching hulls whose joint hull is (almost) no bigger than the
/// two are merged back, the best pair first, until no pair qualifies.
fn merge(mut hulls: Vec<TriMesh>, tolerance: f64) -> Vec<TriMesh> {
    let mut vol: Vec<f64> = hulls.iter().map(|h| mass_props(h).volume).collect();
    loop {
        let mut best: Option<(f64, usize, usize, TriMesh)> = None;
        for i in 0..hulls.len() {
            for j in i + 1..hulls.len() {
                if !touch(&hulls[i], &hulls[j]) {
                    continue;
                }
                let Some(joint) = rounded_hull(hulls[i].verts.iter().chain(&hulls[j].verts).copied()) else { continue };
                let cost = mass_props(&joint).volume / (vol[i] + vol[j]) - 1.0;
                if cost <= tolerance && best.as_ref().is_none_or(|b| cost < b.0) {
                    best = Some((cost, i, j, joint));
                }
            }
        }
        let Some((_, i, j, joint)) = best else { return hulls };
        vol[i] = mass_props(&joint).volume;
        hulls[i] = joint;
        hulls.remove(j);
        vol.remove(j);
    }
}

/// Whether two hulls' bounding boxes meet (within 1 µm).
fn touch(a: &TriMesh, b: &TriMesh) -> bool {
    let ((alo, ahi), (blo, bhi)) = (a.aabb(), b.aabb());
    (0..3).all(|k| alo[k] <= bhi[k] + 1e-3 && blo[k] <= ahi[k] + 1e-3)
}

/// The convex hull of `pts` after rounding to 1 µm, faces outwards; None when it is too
/// small or too flat to be a solid.
fn rounded_hull(pts: impl Iterator<Item = [f64; 3]>) -> Option<TriMesh> {
    let round = |c: f64| {
        let r = (c * 1000.0).round() / 1000.0;
        if r == 0.0 { 0.0 } else { r }
    };
    let mut uniq: Vec<[f64; 3]> = pts.map(|p| p.map(round)).collect();
    uniq.sort_by(|a, b| a.iter().zip(b).map(|(x, y)| x.total_cmp(y)).find(|o| o.is_ne()).unwrap_or(std::cmp::Ordering::Equal));
    uniq.dedup();
    if uniq.len() < 4 {
        return None;
    }
    let input: Vec<Vector> = uniq.iter().map(|v| Vector::new(v[0], v[1], v[2])).collect();
    let (verts, tris) = try_convex_hull(&input).ok()?;
    let mut hull = TriMesh { verts: verts.iter().map(|p| [p.x, p.y, p.z]).collect(), tris };
    let (lo, hi) = hull.aabb();
    if (0..3).any(|k| hi[k] - lo[k] < MIN_HULL_EXTENT_MM) {
        return None;
    }
    let signed: f64 = hull
        .tris
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| hull.verts[i as usize]);
            a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])
        })
        .sum();
    if signed < 0.0 {
        for t in &mut hull.tris {
            t.swap(1, 2);
        }
    }
    (mass_props(&hull).volume >= MIN_HULL_VOLUME_MM3).then_some(hull)
}

/// A hull that is a box standing on the tool's xy plane, as MJCF box parameters (mm, radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxFit {
    pub c: [f64; 3],
    pub half: [f64; 3],
    pub yaw: f64,
}

/// The hull as a box turned about z, when the box (its footprint the hull's smallest
/// bounding rectangle in xy, its height the hull's) is at most `tolerance` bigger than it.
///
/// Why: MuJoCo 2.2 collides boxes with boxes exactly, with up to four points per face, but a
/// mesh only by MPR, whose contact direction follows the line between the two shapes' centres.
/// A gripper pad is 19 mm tall and grips a 2-3 mm thick instrument by its bottom edge; pressed
/// ~1 mm in, MPR's direction tips from across the tool to down onto it and the pads ride up
/// over the tool instead of pinching it (measured on the example mesh: every scripted grasp of
/// its straight shaft failed as a mesh and held as a box). Flat instruments are mostly such
/// straight plates, so their hulls are boxes where it matters.
pub fn box_of(h: &TriMesh, tolerance: f64) -> Option<BoxFit> {
    let (lo, hi) = h.aabb();
    let xy = convex_hull_2d(h.verts.iter().map(|v| [v[0], v[1]]).collect());
    let n = xy.len();
    if n < 3 {
        return None;
    }
    // The smallest rectangle has a side along an edge of the hull (rotating calipers).
    let mut best: Option<(f64, f64, [f64; 2], [f64; 2])> = None;
    for i in 0..n {
        let (a, b) = (xy[i], xy[(i + 1) % n]);
        let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        if len < 1e-9 {
            continue;
        }
        let u = [(b[0] - a[0]) / len, (b[1] - a[1]) / len];
        let (mut umin, mut umax, mut vmin, mut vmax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for p in &xy {
            let (pu, pv) = (p[0] * u[0] + p[1] * u[1], -p[0] * u[1] + p[1] * u[0]);
            umin = umin.min(pu);
            umax = umax.max(pu);
            vmin = vmin.min(pv);
            vmax = vmax.max(pv);
        }
        let area = (umax - umin) * (vmax - vmin);
        if best.is_none_or(|b| area < b.0 - 1e-12) {
            best = Some((area, u[1].atan2(u[0]), [umin, umax], [vmin, vmax]));
        }
    }
    let (area, yaw, us, vs) = best?;
    let height = hi[2] - lo[2];
    if area * height > (1.0 + tolerance) * mass_props(h).volume {
        return None;
    }
    let (uc, vc) = (0.5 * (us[0] + us[1]), 0.5 * (vs[0] + vs[1]));
    let (c, s) = (yaw.cos(), yaw.sin());
    let r = |x: f64, d: f64| {
        let v = (x * d).round() / d;
        if v == 0.0 { 0.0 } else { v }
    };
    Some(BoxFit {
        c: [r(uc * c - vc * s, 1e3), r(uc * s + vc * c, 1e3), r(0.5 * (lo[2] + hi[2]), 1e3)],
        half: [r(0.5 * (us[1] - us[0]), 1e3), r(0.5 * (vs[1] - vs[0]), 1e3), r(0.5 * height, 1e3)],
        yaw: r(yaw, 1e6),
    })
}

/// Andrew's monotone chain: the convex hull of 2-D points, counter-clockwise.
fn convex_hull_2d(mut p: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    let mut out: Vec<[f64; 2]> = Vec::new();
    for pass in 0..2 {
        let start = out.len();
        let pts: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 { Box::new(p.iter()) } else { Box::new(p.iter().rev()) };
        for &q in pts {
            while out.len() >= start + 2 && cross(out[out.len() - 2], out[out.len() - 1], q) <= 0.0 {
                out.pop();
            }
            out.push(q);
        }
        out.pop();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_turned_box_hull_is_found_as_that_box() {
        let (c, s) = (0.3f64.cos(), 0.3f64.sin());
        let mut pts = Vec::new();
        for x in [-10.0, 10.0] {
            for y in [-2.0, 2.0] {
                for z in [0.0, 2.5] {
                    pts.push([5.0 + x * c - y * s, -1.0 + x * s + y * c, z]);
                }
            }
        }
        let h = rounded_hull(pts.into_iter()).unwrap();
        let b = box_of(&h, 0.02).unwrap();
        let (short, long) = (b.half[0].min(b.half[1]), b.half[0].max(b.half[1]));
        assert!((long - 10.0).abs() < 2e-3 && (short - 2.0).abs() < 2e-3 && (b.half[2] - 1.25).abs() < 1e-9, "{b:?}");
        assert!((b.c[0] - 5.0).abs() < 2e-3 && (b.c[1] + 1.0).abs() < 2e-3 && (b.c[2] - 1.25).abs() < 1e-9, "{b:?}");
        assert!((b.yaw.rem_euclid(std::f64::consts::FRAC_PI_2) - 0.3).abs() < 1e-4, "{b:?}");
    }

    #[test]
    fn a_wedge_is_no_box() {
        let pts = [[0.0, 0.0, 0.0], [10.0, 0.0, 0.0], [0.0, 10.0, 0.0], [0.0, 0.0, 2.0], [10.0, 0.0, 2.0], [0.0, 10.0, 2.0]];
        let h = rounded_hull(pts.into_iter()).unwrap();
        assert!(box_of(&h, 0.02).is_none());
    }
}
