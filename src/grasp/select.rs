//! From grasp maps to the grasp the arm servos to: blurred quality peaks and the choice between
//! them across frames (their world placement is in `placement`).
use nalgebra::Point3;

use super::colour_seg::{segmented_depth, HeightSource};
use super::maps::{find_grasps, gaussian_blur, GraspCandidate, GraspMaps, PeakParams};
pub use super::placement::{median_filtered, to_world, to_world_relaxed, DepthNoise, DepthView, Placement};
use crate::robot::camera::Frame;
use crate::control::nearest_gripper_yaw;
use super::world_grasp::WorldGrasp;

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

/// Chooses among grasps frame after frame, as the closed-loop GG-CNN controller does: far from
/// the object the global best, close in the peak nearest the previous target; the target is
/// smoothed (`alpha` new + (1 − alpha) previous).
pub struct Selector {
    pub alpha: f64,
    pub placement: Placement,
    /// The depth sensor's errors, which the placement reads the frame with.
    pub noise: DepthNoise,
    /// Where grasp heights come from: the depth image, or colour segmentation.
    pub height: HeightSource,
    pub previous: Option<WorldGrasp>,
}

impl Selector {
    pub fn new(placement: Placement, noise: DepthNoise) -> Self {
        Selector { alpha: 0.25, placement, noise, height: HeightSource::Depth, previous: None }
    }

    pub fn with_height(self, height: HeightSource) -> Self {
        Selector { height, ..self }
    }

    pub fn choose(&mut self, frame: &Frame, candidates: &[GraspCandidate], close: bool) -> Option<WorldGrasp> {
        let filtered;
        let segmented = match self.height {
            HeightSource::ColourSeg => segmented_depth(frame),
            HeightSource::Depth => None,
        };
        // Segmented depth is clean (the table plane, one depth per tool): read it as exact.
        let (view, noise) = if let Some(seg) = &segmented {
            (DepthView::exact(seg), &DepthNoise::EXACT)
        } else if self.noise.exact {
            (DepthView::exact(frame), &self.noise)
        } else {
            filtered = median_filtered(frame);
            (DepthView { raw: frame, filtered: &filtered }, &self.noise)
        };
        let mut world: Vec<WorldGrasp> = candidates.iter().filter_map(|g| to_world(&view, g, self.placement, noise)).collect();
        if world.is_empty() && self.placement == Placement::PadFit {
            world = candidates.iter().filter_map(|g| to_world_relaxed(&view, g, noise)).collect();
        }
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
