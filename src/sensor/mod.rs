//! The wrist camera's sensor model: what a real depth camera reports for the scene the
//! renderer draws exactly. Parameters live in data files (`models/sensors/*.json`, sources in
//! docs/sensors.md); every random draw comes from the frame's seed, so a trial's frames are
//! the same at any job count.
pub mod cli;
pub mod depth;
pub mod draw;
pub mod rgb;
pub mod spec;

pub use draw::frame_seed;
pub use spec::{SensorSpec, DEFAULT_SENSOR};

use crate::robot::camera::Frame;
use crate::mujoco::Model;

/// A sensor model bound to a scene's model (for its surfaces' reflectance).
#[derive(Debug, Clone)]
pub struct Sensor {
    pub spec: SensorSpec,
    /// Per geom: its material's reflectance (0 without a material).
    geom_reflectance: Vec<f32>,
}

impl Sensor {
    pub fn new(spec: SensorSpec, model: &Model) -> Sensor {
        let geom_reflectance = (0..model.ngeom()).map(|g| model.geom_reflectance(g)).collect();
        Sensor { spec, geom_reflectance }
    }

    /// Does `observe` want the frame's geom ids (a segmentation render)?
    pub fn needs_geom_ids(&self) -> bool {
        !self.spec.is_ideal() && self.spec.needs_materials()
    }

    pub fn min_range(&self) -> f64 {
        self.spec.min_range_m
    }

    /// What the sensor reports for the exactly rendered `exact` (`geom_ids` per pixel, -1 for
    /// none, when `needs_geom_ids`), with the draws of `frame_seed`.
    pub fn observe(&self, exact: &Frame, geom_ids: Option<&[i32]>, frame_seed: u64) -> Frame {
        let draws = draw::Draws::new(frame_seed);
        let reflectance: Option<Vec<f32>> =
            geom_ids.map(|ids| ids.iter().map(|&g| if g >= 0 { self.geom_reflectance[g as usize] } else { 0.0 }).collect());
        let input = depth::DepthInput { intrinsics: &exact.intrinsics, exact: &exact.depth, reflectance: reflectance.as_deref() };
        let depth = depth::observe(&self.spec, &input, &draws);
        // A frame without colour stays without (the colour pass was not rendered).
        let rgb = if self.spec.is_ideal() || exact.rgb.is_empty() { exact.rgb.clone() } else { rgb::observe(&self.spec.rgb, &exact.rgb, &draws) };
        Frame { intrinsics: exact.intrinsics, pose: exact.pose, depth, rgb }
    }
}
