//! The verified oracle (issue 19), the closed loop's ceiling: at the start of each attempt it
//! takes the scene as it lies, samples candidates over every tool from the wrist camera's exact
//! depth and segmentation, and tries them with the free 2F-85 in a copy of the scene
//! (`verify::first_held`) until one holds. The arm then servos to that grasp; the grasp is kept
//! in its tool's frame, so if the tool moves during the approach the grasp moves with it.
use nalgebra::{Isometry3, Point3, Vector3};

use super::verify::{first_held, Search, VerifyConfig};
use crate::grasp::world_grasp::WorldGrasp;
use crate::robot::camera::Frame;
use crate::scenes::World;

/// A verified grasp, held in its tool's frame.
#[derive(Debug, Clone, Copy)]
pub struct Tracked {
    pub object: usize,
    grasp: WorldGrasp,
    /// The tool's pose when the grasp was verified.
    at: Isometry3<f64>,
}

impl Tracked {
    /// `grasp` on `object`, held in the object's frame from where it lies now.
    pub fn new(world: &World, grasp: WorldGrasp, object: usize) -> Tracked {
        Tracked { object, grasp, at: world.object_pose(object) }
    }

    /// The grasp where the tool lies now: centre and closing direction carried with the tool,
    /// the pads' landing level raised or lowered as the grasp's top is.
    pub fn in_world(&self, world: &World) -> WorldGrasp {
        let now = world.object_pose(self.object);
        let moved = now * self.at.inverse();
        let g = &self.grasp;
        let p = moved * Point3::new(g.position[0], g.position[1], g.position[2]);
        let d = moved.rotation * Vector3::new(g.yaw.cos(), g.yaw.sin(), 0.0);
        let dz = p.z - g.position[2];
        WorldGrasp { position: [p.x, p.y, p.z], yaw: d.y.atan2(d.x), floor_z: g.floor_z + dz, ..*g }
    }
}

/// The checker's settings in the closed loop: as a dataset's (`VerifyConfig::default`).
pub fn config() -> VerifyConfig {
    VerifyConfig::default()
}

/// Search the scene, seen in the home view's `exact` depth and `labels`, for a grasp that holds.
pub fn choose(world: &World, exact: &Frame, labels: &[i32], seed: u64) -> Result<(Option<Tracked>, Search), String> {
    let (found, search) = first_held(world, exact, labels, &config(), seed)?;
    let tracked = found.map(|v| Tracked::new(world, v.grasp, v.target));
    Ok((tracked, search))
}
