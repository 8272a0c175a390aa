//! The seeded layout: which tools, where and how they are dropped.

use nalgebra::{Point3, UnitQuaternion};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::tools::{self, Split, Tool};

use super::*;

/// One tool instance of a scene: body `instance`, catalogue tool `tool`, initial pose.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Placement {
    pub instance: String,
    pub tool: String,
    /// Body position (m) and orientation (w x y z) before settling.
    pub pos: [f64; 3],
    pub quat: [f64; 4],
}

impl Placement {
    /// A tool lying flat with its underside `height` m above the table at (x, y), turned
    /// `yaw` about z, face up or (turned over about its length) face down.
    pub fn flat(instance: &str, tool: &Tool, xy: [f64; 2], yaw: f64, face_down: bool, height: f64) -> Placement {
        let roll = if face_down { std::f64::consts::PI } else { 0.0 };
        let q = UnitQuaternion::from_euler_angles(roll, 0.0, yaw);
        let z = if face_down { height + tool.bbox().max[2] * 1e-3 } else { height };
        let c = q.into_inner().coords;
        Placement {
            instance: instance.into(),
            tool: tool.name.clone(),
            pos: [round9(xy[0]), round9(xy[1]), round9(z)],
            quat: [round9(c[3]), round9(c[0]), round9(c[1]), round9(c[2])],
        }
    }
}

/// What a scene is made of: enough to recompose its MJCF byte for byte.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct SceneSpec {
    pub scene: String,
    pub seed: u64,
    pub split: Split,
    pub objects: Vec<Placement>,
    /// Seed of the domain randomisation applied to the compiled model, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub randomise: Option<u64>,
}

/// Options for generating a scene (the CLI flags).
#[derive(Debug, Clone, Default)]
pub struct SceneOptions {
    pub objects: Option<usize>,
    pub tool: Option<String>,
    pub split: Option<Split>,
    /// Domain randomisation drawn from the seed.
    pub randomise: bool,
}

fn pool(split: Split) -> Vec<Tool> {
    tools::catalog().into_iter().filter(|t| t.split == split).collect()
}

fn round9(x: f64) -> f64 {
    let r = (x * 1e9).round() / 1e9;
    if r == 0.0 { 0.0 } else { r }
}

/// The seeded layout of a generated scene.
pub fn layout(kind: &str, seed: u64, opts: &SceneOptions) -> Result<SceneSpec, ScenesError> {
    let cfg = config(kind)?;
    let n = opts.objects.unwrap_or(cfg.objects.default);
    if n < cfg.objects.min || n > cfg.objects.max {
        return Err(ScenesError::Objects(n, cfg.objects.min, cfg.objects.max));
    }
    let mut split = opts.split.unwrap_or(cfg.split);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let chosen: Vec<Tool> = if let Some(name) = &opts.tool {
        let t = tools::find(name).ok_or_else(|| ScenesError::UnknownTool(name.clone()))?;
        if let Some(s) = opts.split {
            if s != t.split {
                return Err(ScenesError::SplitMismatch(name.clone(), t.split, s));
            }
        }
        split = t.split;
        vec![t; n]
    } else if cfg.pick == Pick::Cycle {
        let p = pool(split);
        if p.is_empty() {
            return Err(ScenesError::EmptySplit(split));
        }
        (0..n).map(|i| p[(seed as usize).wrapping_add(i) % p.len()].clone()).collect()
    } else {
        let mut p = pool(split);
        if p.is_empty() {
            return Err(ScenesError::EmptySplit(split));
        }
        let mut out = Vec::new();
        while out.len() < n {
            if p.is_empty() {
                p = pool(split);
            }
            let i = rng.gen_range(0..p.len());
            out.push(p.remove(i));
        }
        out
    };

    let half = [0.5 * cfg.region.size[0] * cfg.spread, 0.5 * cfg.region.size[1] * cfg.spread];
    // Drop boxes already placed: (xy min, xy max, top z).
    let mut placed: Vec<([f64; 2], [f64; 2], f64)> = Vec::new();
    let mut objects = Vec::new();
    for (i, t) in chosen.iter().enumerate() {
        let x = cfg.region.center[0] + rng.gen_range(-half[0]..=half[0]);
        let y = cfg.region.center[1] + rng.gen_range(-half[1]..=half[1]);
        let yaw = rng.gen_range(-std::f64::consts::PI..std::f64::consts::PI);
        let flip = cfg.drop.flip && rng.gen_bool(0.5);
        let (tx, ty) = if cfg.drop.max_tilt_rad > 0.0 {
            let m = cfg.drop.max_tilt_rad;
            (rng.gen_range(-m..=m), rng.gen_range(-m..=m))
        } else {
            (0.0, 0.0)
        };
        let roll = tx + if flip { std::f64::consts::PI } else { 0.0 };
        let q = UnitQuaternion::from_euler_angles(roll, ty, yaw);
        // World-aligned box of the turned tool, relative to its body origin.
        let b = t.bbox();
        let mut lo = [f64::MAX; 3];
        let mut hi = [f64::MIN; 3];
        for cx in [b.min[0], b.max[0]] {
            for cy in [b.min[1], b.max[1]] {
                for cz in [b.min[2], b.max[2]] {
                    let p = q * Point3::new(cx, cy, cz) * 1e-3;
                    for k in 0..3 {
                        lo[k] = lo[k].min(p[k]);
                        hi[k] = hi[k].max(p[k]);
                    }
                }
            }
        }
        let (xy_lo, xy_hi) = ([x + lo[0], y + lo[1]], [x + hi[0], y + hi[1]]);
        let mut bottom = cfg.drop.min_height;
        for (plo, phi, top) in &placed {
            let overlap = xy_lo[0] < phi[0] && xy_hi[0] > plo[0] && xy_lo[1] < phi[1] && xy_hi[1] > plo[1];
            if overlap {
                bottom = bottom.max(top + cfg.drop.gap);
            }
        }
        let z = bottom - lo[2];
        placed.push((xy_lo, xy_hi, bottom + hi[2] - lo[2]));
        let qc = q.into_inner().coords; // (i, j, k, w)
        objects.push(Placement {
            instance: format!("obj{i}_{}", t.name),
            tool: t.name.clone(),
            pos: [round9(x), round9(y), round9(z)],
            quat: [round9(qc[3]), round9(qc[0]), round9(qc[1]), round9(qc[2])],
        });
    }
    Ok(SceneSpec { scene: kind.into(), seed, split, objects, randomise: opts.randomise.then_some(seed) })
}
