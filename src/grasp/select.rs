//! From grasp maps to the grasp the arm servos to: blurred quality peaks, the choice between
//! them across frames, and the world pose of a pixel grasp with its depth taken from the
//! surface under the fingers' footprint.
use nalgebra::{Point3, Vector3};

use super::maps::{find_grasps, gaussian_blur, GraspCandidate, GraspMaps, PeakParams};
use super::oracle::{MIN_PINCH, OPENING_MARGIN, PAD_THICKNESS, PAD_WIDTH};
use crate::camera::Frame;
use crate::control::nearest_gripper_yaw;
use crate::robot::MAX_OPENING;

/// A grasp in the world: where the pads close, how, and how low they may go.
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct WorldGrasp {
    /// Centre of the grasp on the object's visible surface.
    pub position: [f64; 3],
    /// Closing direction's angle from world x, radians.
    pub yaw: f64,
    /// Opening to approach with, metres.
    pub opening: f64,
    /// Height of the surface under the pads' footprint (the table, for a tool lying on it).
    pub floor_z: f64,
    pub quality: f32,
    #[serde(skip)]
    pub pixel: GraspCandidate,
}

/// Quality peaks of `maps`, blurred (σ = 2 px) as GG-CNN does; each peak's angle and width are
/// read at the best raw pixel near it, so sparse maps (the oracle's) keep exact values.
pub fn peaks(maps: &GraspMaps, params: &PeakParams) -> Vec<GraspCandidate> {
    let s = maps.size;
    let blurred = GraspMaps { size: s, quality: gaussian_blur(&maps.quality, s, s, 2.0), angle: maps.angle.clone(), width_px: maps.width_px.clone() };
    find_grasps(&blurred, params)
        .into_iter()
        .map(|mut g| {
            let (mut best, mut bq) = ((g.row, g.col), f32::MIN);
            for r in g.row.saturating_sub(2)..(g.row + 3).min(s) {
                for c in g.col.saturating_sub(2)..(g.col + 3).min(s) {
                    if maps.quality[r * s + c] > bq {
                        bq = maps.quality[r * s + c];
                        best = (r, c);
                    }
                }
            }
            let i = best.0 * s + best.1;
            g.angle = maps.angle[i];
            g.width_px = maps.width_px[i];
            g
        })
        .collect()
}

/// The world grasp for a pixel grasp, or None where the frame has no depth to place it.
pub fn to_world(frame: &Frame, g: &GraspCandidate) -> Option<WorldGrasp> {
    let centre = frame.deproject(g.col, g.row)?;
    let z = frame.depth_at(g.col, g.row) as f64;
    let px_per_m = frame.intrinsics.fx / z;
    // Closing direction: image axis (cos a, -sin a) in (col, row) = camera (x, y).
    let (s, c) = (g.angle as f64).sin_cos();
    let dir_world = frame.pose.rotation * Vector3::new(c, -s, 0.0);
    let yaw = dir_world.y.atan2(dir_world.x);
    let opening = (g.width_px as f64 / px_per_m).clamp(0.0, MAX_OPENING);
    // Floor: the highest surface under the pads' footprint (from fully open to just outside
    // the grasped part) that still lies MIN_PINCH below the grasp's top, so the pads close on
    // its sides; higher readings are the grasped tool's own raised parts, which the pads pass.
    let reach = 0.5 * opening + PAD_THICKNESS;
    let inner = 0.5 * (g.width_px as f64 / px_per_m - OPENING_MARGIN).max(0.0) + 2.0 / px_per_m;
    let half_width = 0.5 * PAD_WIDTH;
    let pinch_top = centre.z - MIN_PINCH as f64;
    let (mut floor_z, mut lowest) = (f64::NEG_INFINITY, f64::INFINITY);
    for side in [-1.0, 1.0] {
        for i in 0..5 {
            let t = inner + (reach - inner).max(0.0) * i as f64 / 4.0;
            for j in 0..5 {
                let a = -half_width + 2.0 * half_width * j as f64 / 4.0;
                let (du, dv) = (side * t * c - a * s, -side * t * s - a * c);
                let (u, v) = (g.col as f64 + du * px_per_m, g.row as f64 + dv * px_per_m);
                if u < 0.0 || v < 0.0 || u >= frame.width() as f64 - 0.5 || v >= frame.height() as f64 - 0.5 {
                    continue;
                }
                if let Some(p) = frame.deproject(u.round() as usize, v.round() as usize) {
                    lowest = lowest.min(p.z);
                    if p.z <= pinch_top {
                        floor_z = floor_z.max(p.z);
                    }
                }
            }
        }
    }
    if !floor_z.is_finite() {
        floor_z = lowest;
    }
    if !floor_z.is_finite() {
        return None;
    }
    Some(WorldGrasp { position: [centre.x, centre.y, centre.z], yaw, opening, floor_z: floor_z.min(centre.z), quality: g.quality, pixel: *g })
}

/// Chooses among grasps frame after frame, as the closed-loop GG-CNN controller does: far from
/// the object the global best, close in the peak nearest the previous target; the target is
/// smoothed (`alpha` new + (1 − alpha) previous).
pub struct Selector {
    pub alpha: f64,
    pub previous: Option<WorldGrasp>,
}

impl Default for Selector {
    fn default() -> Self {
        Selector { alpha: 0.25, previous: None }
    }
}

impl Selector {
    pub fn choose(&mut self, frame: &Frame, candidates: &[GraspCandidate], close: bool) -> Option<WorldGrasp> {
        let world: Vec<WorldGrasp> = candidates.iter().filter_map(|g| to_world(frame, g)).collect();
        let pick = match (&self.previous, close) {
            (Some(prev), true) => world.iter().min_by(|a, b| dist(a, prev).total_cmp(&dist(b, prev))).copied(),
            _ => world.first().copied(),
        }?;
        let chosen = match self.previous {
            Some(prev) if close || dist(&pick, &prev) < 0.02 => blend(&prev, &pick, self.alpha),
            _ => pick,
        };
        self.previous = Some(chosen);
        Some(chosen)
    }
}

fn dist(a: &WorldGrasp, b: &WorldGrasp) -> f64 {
    let pa = Point3::from(a.position);
    let pb = Point3::from(b.position);
    (pa.xy() - pb.xy()).norm()
}

fn blend(prev: &WorldGrasp, new: &WorldGrasp, alpha: f64) -> WorldGrasp {
    let mix = |a: f64, b: f64| (1.0 - alpha) * a + alpha * b;
    let yaw_new = nearest_gripper_yaw(new.yaw, prev.yaw);
    WorldGrasp {
        position: [mix(prev.position[0], new.position[0]), mix(prev.position[1], new.position[1]), mix(prev.position[2], new.position[2])],
        yaw: mix(prev.yaw, yaw_new),
        opening: prev.opening.max(new.opening),
        floor_z: mix(prev.floor_z, new.floor_z),
        quality: new.quality,
        pixel: new.pixel,
    }
}
