//! A graded object set in the manner of EGAD's 7 × 7 evaluation set (paper 003 grasps it):
//! 49 procedural objects `graded_<D><C>`, grasp difficulty D from A (easiest) to G and shape
//! complexity C from 0 (a plain block) to 6, in their own split (`graded`) so they never enter
//! the surgical tools' scenes or datasets.
//!
//! EGAD measures both axes on evolved meshes (complexity from the shape's curvature, difficulty
//! from sampled grasp quality). Here they are built in, from what makes a parallel-jaw grasp
//! hard for a top-down 85 mm gripper:
//! - difficulty: the narrowest extent of every piece grows from 14 mm (A) to 62 mm (G), so
//!   the opening left beside the pads shrinks from 71 to 23 mm, while the height the pads can
//!   hold falls from 22 to 7 mm;
//! - complexity: C lobes (ellipsoids, cylinders, bars, turned boxes, each as wide as the
//!   core or wider) around a block core, at jittered angles and uneven heights, so the
//!   outline gains concavities and the top surface steps; lobes are pulled in towards the
//!   core's centre until the footprint fits in `MAX_EXTENT_MM` (or, for the bulkiest G
//!   objects, they sit on the centre: at most 195 mm, inside the wrist camera's ~370 mm view
//!   from its 0.45 m survey height).
//!
//! The objects are printed plastic as EGAD's are (PLA, matte): `Material::Plastic`.
use std::f64::consts::{FRAC_PI_2, TAU};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::prim::{r2, Builder};
use super::{Material, Split, Tool, ToolKind};

/// Levels on each axis (A–G, 0–6).
pub const LEVELS: usize = 7;
/// Seed of the set's parameters; changing it changes every object.
pub const GRADED_SEED: u64 = 0x4547_4144_4752_4944; // "EGADGRID"

/// The narrowest width of the pieces at difficulty `d` (0 = A), mm.
pub fn width_mm(d: usize) -> f64 {
    14.0 + 8.0 * d as f64
}

/// The height of the core at difficulty `d`, mm.
pub fn height_mm(d: usize) -> f64 {
    22.0 - 2.5 * d as f64
}

/// The object's name: difficulty letter, complexity digit (`graded_A0` … `graded_G6`).
pub fn name(difficulty: usize, complexity: usize) -> String {
    format!("graded_{}{}", (b'A' + difficulty as u8) as char, complexity)
}

/// Difficulty and complexity levels of a graded object's name, if it is one.
pub fn levels(name: &str) -> Option<(usize, usize)> {
    let code = name.rsplit("graded_").next().filter(|_| name.contains("graded_"))?.as_bytes();
    if code.len() != 2 {
        return None;
    }
    let (d, c) = (code[0].wrapping_sub(b'A') as usize, code[1].wrapping_sub(b'0') as usize);
    (d < LEVELS && c < LEVELS).then_some((d, c))
}

fn u(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    r2(rng.gen_range(lo..hi))
}

/// Where a ray from the centre at angle `a` leaves an axis-aligned box of half sizes `hx, hy`.
fn box_exit(hx: f64, hy: f64, a: f64) -> [f64; 2] {
    let (c, s) = (a.cos(), a.sin());
    let t = (hx / c.abs().max(1e-9)).min(hy / s.abs().max(1e-9));
    [t * c, t * s]
}

/// One lobe as drawn: its kind, direction from the core's centre, size (≥ the level's width),
/// height and the kind's own proportions.
struct Lobe {
    kind: u32,
    angle: f64,
    size: f64,
    height: f64,
    stretch: f64,
    turn: f64,
}

/// The parts of object (d, c), every lobe's position scaled by `pull` towards the core's
/// centre (1 = on the core's edge as drawn, 0 = on the centre).
fn build(len: f64, w: f64, h: f64, lobes: &[Lobe], pull: f64) -> Builder {
    let mut b = Builder::default();
    b.plate("core", [0.0, 0.0], len, w, h);
    for l in lobes {
        let at = box_exit(0.5 * len, 0.5 * w, l.angle);
        let out = [l.angle.cos(), l.angle.sin()];
        let off = |k: f64| [pull * (at[0] + k * out[0]), pull * (at[1] + k * out[1])];
        let r = 0.5 * l.size;
        match l.kind {
            0 => b.bulb("lobe", off(0.5 * r), r * l.stretch, r, 0.5 * l.height, l.angle),
            1 => b.stud("lobe", off(0.4 * r), r, 0.0, l.height),
            2 => {
                // An arm from inside the core outwards, at least as long as it is wide.
                let reach = l.size * (0.6 + 0.4 * l.stretch);
                let (a, e) = (off(-0.2 * l.size), off(reach));
                let len = (e[0] - a[0]).hypot(e[1] - a[1]);
                let e = if len < l.size { [a[0] + l.size * out[0], a[1] + l.size * out[1]] } else { e };
                b.bar("lobe", a, e, l.size, l.height)
            }
            _ => {
                let c = off(0.3 * l.size);
                let yaw = l.angle + l.turn;
                let half = r * l.stretch;
                let (cy, sy) = (yaw.cos(), yaw.sin());
                b.bar("lobe", [c[0] - half * cy, c[1] - half * sy], [c[0] + half * cy, c[1] + half * sy], l.size, l.height)
            }
        }
    }
    b
}

/// The largest side of a footprint the camera and the pick region take, mm: lobes are pulled
/// towards the core (never shrunk: that would ease the grasp) until the object fits.
pub const MAX_EXTENT_MM: f64 = 170.0;

/// The parts of object (d, c) and its grasp (centre, closing direction).
fn design(d: usize, c: usize, rng: &mut ChaCha8Rng) -> (Builder, [f64; 2], f64) {
    let w = width_mm(d);
    let h = height_mm(d);
    let len = (w * u(rng, 1.2, 1.5)).min(100.0);
    let turn = rng.gen_range(0.0..TAU);
    // Angular jitter grows with complexity: evenly spaced lobes read as a simpler shape.
    let jitter = 0.5 * TAU / (c.max(1) as f64) * (c as f64 / 6.0);
    let lobes: Vec<Lobe> = (0..c)
        .map(|i| Lobe {
            angle: turn + TAU * i as f64 / c as f64 + rng.gen_range(-jitter..=jitter),
            height: r2(h * u(rng, 1.0 - 0.07 * c as f64, 1.0)),
            size: w * u(rng, 1.0, 1.25),
            kind: (i as u32 + rng.gen_range(0..4)) % 4,
            stretch: u(rng, 1.0, 1.5),
            turn: rng.gen_range(-0.8..0.8),
        })
        .collect();
    let mut pull = 1.0;
    let mut b = build(len, w, h, &lobes, pull);
    while pull > 0.0 {
        let (lo, hi) = b.aabb();
        if (hi[0] - lo[0]).max(hi[1] - lo[1]) <= MAX_EXTENT_MM {
            break;
        }
        pull = r2(pull - 0.05);
        b = build(len, w, h, &lobes, pull.max(0.0));
    }
    (b, [0.0, 0.0], FRAC_PI_2)
}

/// Object (difficulty, complexity) of the set.
pub fn make(difficulty: usize, complexity: usize) -> Tool {
    let mut rng = ChaCha8Rng::seed_from_u64(GRADED_SEED ^ ((difficulty as u64) << 8 | complexity as u64));
    let (b, g, yaw) = design(difficulty, complexity, &mut rng);
    let (parts, grasp) = super::centred(b.parts, g, "core", yaw);
    Tool {
        name: name(difficulty, complexity),
        kind: ToolKind::Graded,
        split: Split::Graded,
        style: format!(
            "difficulty {} ({:.0} mm wide, {:.1} mm high), complexity {complexity} ({complexity} lobes)",
            (b'A' + difficulty as u8) as char,
            width_mm(difficulty),
            height_mm(difficulty)
        ),
        parts,
        grasp,
        inertial: None,
        material: Material::Plastic,
    }
}

/// The 49 objects, A0, A1, … G6.
pub fn set() -> Vec<Tool> {
    (0..LEVELS).flat_map(|d| (0..LEVELS).map(move |c| make(d, c))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_read_back_as_levels() {
        assert_eq!(levels(&name(3, 5)), Some((3, 5)));
        assert_eq!(levels("obj0_graded_G6"), Some((6, 6)));
        assert_eq!(levels("graded_H0"), None);
        assert_eq!(levels("scalpel_s01"), None);
    }

    #[test]
    fn complexity_adds_lobes_and_difficulty_widens_every_piece() {
        for d in 0..LEVELS {
            for c in 0..LEVELS {
                let t = make(d, c);
                assert_eq!(t.parts.len(), 1 + c, "{}", t.name);
                let b = t.bbox();
                assert!((b.max[0] - b.min[0]).max(b.max[1] - b.min[1]) <= 195.0, "{}", t.name);
                for p in &t.parts {
                    let (lo, hi) = p.shape.aabb();
                    let narrow = (hi[0] - lo[0]).min(hi[1] - lo[1]);
                    assert!(narrow >= width_mm(d) - 0.05, "{}: a piece {narrow} mm across", t.name);
                }
            }
        }
    }
}
