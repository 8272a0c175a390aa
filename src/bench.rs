//! Speed measurements shared by `sim bench` and `benches/`: numbers to report, never to assert.
use std::time::Instant;

use crate::camera::{Renderer, WRIST_CAMERA};
use crate::mujoco::MjError;
use crate::robot::HOME_Q;
use crate::scene::{self, SceneError};
use crate::setup;

#[derive(Debug, Clone, serde::Serialize)]
pub struct CoreBench {
    pub scene: String,
    pub timestep_s: f64,
    pub physics_steps_per_s: f64,
    pub real_time_factor: f64,
    pub frame_size: usize,
    pub ms_per_depth_rgb_frame: f64,
}

/// Physics steps per second with the arm held at home by its servo, and milliseconds per
/// depth+RGB frame from the wrist camera (median of `frames`).
pub fn core(scene_name: &str, steps: usize, frame_size: usize, frames: usize) -> Result<CoreBench, SceneError> {
    let mut sim = setup::start(scene::load_scene(scene_name)?)?;
    let robot = sim.robot.clone();
    let t = Instant::now();
    for _ in 0..steps {
        robot.command_arm(&mut sim.data, &HOME_Q, &[0.0; 6]);
        sim.data.step()?;
    }
    let physics_steps_per_s = steps as f64 / t.elapsed().as_secs_f64();
    let mut renderer = Renderer::new(&sim.model, frame_size, frame_size)?;
    renderer.render(&mut sim.data, WRIST_CAMERA)?; // warm-up: first frame compiles shaders
    let mut times = (0..frames)
        .map(|_| {
            let t = Instant::now();
            renderer.render(&mut sim.data, WRIST_CAMERA).map(|_| t.elapsed().as_secs_f64() * 1e3)
        })
        .collect::<Result<Vec<f64>, MjError>>()?;
    times.sort_by(f64::total_cmp);
    let timestep = sim.model.timestep();
    Ok(CoreBench {
        scene: scene_name.into(),
        timestep_s: timestep,
        physics_steps_per_s,
        real_time_factor: physics_steps_per_s * timestep,
        frame_size,
        ms_per_depth_rgb_frame: times[times.len() / 2],
    })
}
