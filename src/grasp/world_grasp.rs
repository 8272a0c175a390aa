//! The grasp the arm servos to, as placement makes it and the selector chooses it.
use super::maps::GraspCandidate;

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
