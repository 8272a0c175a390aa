//! The wrist camera as a trial sees it: render exactly, then pass the frame through the
//! sensor model; ground truth (exact depth, segmentation) only for sources that ask.
use crate::scenes::World;
use crate::robot::camera::{Frame, Renderer, WRIST_CAMERA};
use crate::mujoco::{Contact, MjError};
use crate::sensor::{frame_seed, Sensor, SensorSpec};

pub struct WristSensing {
    renderer: Renderer,
    pub sensor: Sensor,
    seed: u64,
    frames: u64,
    /// The camera's true pose relative to the one the robot believes (a randomised mounting).
    mount_error: Option<nalgebra::Isometry3<f64>>,
}

/// One control step's view.
pub struct Capture {
    /// What the sensor reports.
    pub frame: Frame,
    /// Exact depth within the sensor's range (ground truth).
    pub exact: Frame,
    /// Per pixel: object index, or -1 (only when asked for).
    pub labels: Option<Vec<i32>>,
}

impl WristSensing {
    /// `seed` (the trial's) seeds every frame's draws, frame k of the trial with `frame_seed(seed, k)`.
    pub fn new(world: &World, spec: &SensorSpec, size: usize, seed: u64) -> Result<WristSensing, MjError> {
        let renderer = Renderer::new(&world.model, size, size)?;
        let mount_error = world.randomisation().map(|r| r.camera_error());
        Ok(WristSensing { renderer, sensor: Sensor::new(spec.clone(), &world.model), seed, frames: 0, mount_error })
    }

    /// This step's view. Without `want_rgb` the frames carry no colour (`rgb` empty) and a step
    /// that needs geom ids renders once, the segmentation pass giving the depth too.
    pub fn capture(&mut self, world: &mut World, want_labels: bool, want_rgb: bool) -> Result<Capture, MjError> {
        let need_ids = want_labels || self.sensor.needs_geom_ids();
        let (mut exact, ids) = match (want_rgb, need_ids) {
            (false, true) => {
                let (frame, ids) = self.renderer.render_depth_and_geom_ids(&mut world.data, WRIST_CAMERA)?;
                (frame, Some(ids))
            }
            (true, true) => {
                let frame = self.renderer.render(&mut world.data, WRIST_CAMERA)?;
                (frame, Some(self.renderer.render_geom_ids(&mut world.data, WRIST_CAMERA)?))
            }
            (_, false) => {
                let mut frame = self.renderer.render(&mut world.data, WRIST_CAMERA)?;
                if !want_rgb {
                    frame.rgb = Vec::new();
                }
                (frame, None)
            }
        };
        let mut frame = self.sensor.observe(&exact, ids.as_deref(), frame_seed(self.seed, self.frames));
        if let Some(e) = self.mount_error {
            // The robot places grasps with the nominal mounting: true pose · error⁻¹.
            frame.pose *= e.inverse();
        }
        self.frames += 1;
        let (lo, hi) = (self.sensor.spec.min_range_m as f32, self.sensor.spec.max_range_m as f32);
        for z in &mut exact.depth {
            if *z < lo || *z > hi {
                *z = 0.0;
            }
        }
        let labels = if want_labels { ids.map(|i| world.labels(&i)) } else { None };
        Ok(Capture { frame, exact, labels })
    }
}

/// Contacts between a finger or pad and something that is not the robot.
pub fn finger_contacts(world: &World) -> impl Iterator<Item = Contact> + '_ {
    let robot = &world.robot;
    let finger = |g: usize| robot.pad_geoms.contains(&g) || robot.finger_bodies.contains(&world.model.geom_body(g));
    let foreign = |g: usize| !robot.owns_body(world.model.geom_body(g));
    world.data.contacts().into_iter().filter(move |c| (finger(c.geom1) && foreign(c.geom2)) || (finger(c.geom2) && foreign(c.geom1)))
}

/// What a wrist force sensor reads of the fingers' contacts: their summed normal force, N.
pub fn finger_force(world: &World) -> f64 {
    finger_contacts(world).map(|c| c.force[0]).sum()
}
