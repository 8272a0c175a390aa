//! Speed measurements shared by `sim bench` and `benches/`: numbers to report, never to assert.
use std::time::Instant;

use crate::robot::camera::{Renderer, WRIST_CAMERA};
use crate::mujoco::MjError;
use crate::assets::{self, SceneError};
use crate::scenes::World;

#[derive(Debug, Clone, serde::Serialize)]
pub struct CoreBench {
    pub scene: String,
    pub timestep_s: f64,
    pub physics_steps_per_s: f64,
    pub real_time_factor: f64,
    pub frame_size: usize,
    pub ms_per_depth_rgb_frame: f64,
    /// The sensor model benched (`sensor_ms`) and what it costs per frame on top of the render:
    /// the segmentation render it needs for reflective surfaces, and the model itself.
    pub sensor: String,
    pub ms_per_segmentation_render: f64,
    pub ms_per_sensor_model: f64,
    /// The sensor model on a frame without colour, as a trial whose source reads none runs it
    /// (its one render pass is the segmentation pass).
    pub ms_per_sensor_model_depth_only: f64,
}

fn median_ms(mut f: impl FnMut() -> Result<(), MjError>, n: usize) -> Result<f64, MjError> {
    let mut times = (0..n)
        .map(|_| {
            let t = Instant::now();
            f().map(|_| t.elapsed().as_secs_f64() * 1e3)
        })
        .collect::<Result<Vec<f64>, MjError>>()?;
    times.sort_by(f64::total_cmp);
    Ok(times[times.len() / 2])
}

/// Physics steps per second with the arm held at home by its servo, and milliseconds per
/// depth+RGB frame from the wrist camera (median of `frames`).
pub fn core(scene_name: &str, steps: usize, frame_size: usize, frames: usize, sensor: &crate::sensor::SensorSpec) -> Result<CoreBench, SceneError> {
    let mut sim = World::from_model(assets::load_scene(scene_name)?)?;
    let robot = sim.robot.clone();
    let t = Instant::now();
    let still = vec![0.0; robot.dof()];
    for _ in 0..steps {
        robot.command_arm(&mut sim.data, &robot.home_q, &still);
        sim.data.step()?;
    }
    let physics_steps_per_s = steps as f64 / t.elapsed().as_secs_f64();
    let mut renderer = Renderer::new(&sim.model, frame_size, frame_size)?;
    renderer.render(&mut sim.data, WRIST_CAMERA)?; // warm-up: first frame compiles shaders
    let render_ms = median_ms(|| renderer.render(&mut sim.data, WRIST_CAMERA).map(|_| ()), frames)?;
    let seg_ms = median_ms(|| renderer.render_geom_ids(&mut sim.data, WRIST_CAMERA).map(|_| ()), frames)?;
    let exact = renderer.render(&mut sim.data, WRIST_CAMERA)?;
    let ids = renderer.render_geom_ids(&mut sim.data, WRIST_CAMERA)?;
    let model = crate::sensor::Sensor::new(sensor.clone(), &sim.model);
    // The model with colour, and on depth alone as a source that reads no colour runs it.
    let depth_only = crate::robot::camera::Frame { rgb: Vec::new(), ..exact.clone() };
    let mut k = 0;
    let mut observe_ms = |frame: &crate::robot::camera::Frame| {
        median_ms(
            || {
                k += 1;
                std::hint::black_box(model.observe(frame, Some(&ids), k));
                Ok(())
            },
            frames,
        )
    };
    let sensor_ms = observe_ms(&exact)?;
    let depth_ms = observe_ms(&depth_only)?;
    let timestep = sim.model.timestep();
    Ok(CoreBench {
        scene: scene_name.into(),
        timestep_s: timestep,
        physics_steps_per_s,
        real_time_factor: physics_steps_per_s * timestep,
        frame_size,
        ms_per_depth_rgb_frame: render_ms,
        sensor: sensor.name.clone(),
        ms_per_segmentation_render: seg_ms,
        ms_per_sensor_model: sensor_ms,
        ms_per_sensor_model_depth_only: depth_ms,
    })
}
