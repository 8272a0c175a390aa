use clap::Args;

use super::CliResult;
use crate::bench;

#[derive(Args, Debug)]
pub struct BenchArgs {
    /// Scene to measure.
    #[arg(long, default_value = "bar")]
    pub scene: String,
    /// Physics steps to time.
    #[arg(long, default_value_t = 20000)]
    pub steps: usize,
    /// Frames to time.
    #[arg(long, default_value_t = 200)]
    pub frames: usize,
    /// Frame size in pixels.
    #[arg(long, default_value_t = 300)]
    pub size: usize,
    #[command(flatten)]
    pub sensing: crate::sensor::cli::SensorArgs,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &BenchArgs) -> CliResult {
    if args.steps == 0 || args.frames == 0 {
        return Err("--steps and --frames must be at least 1".into());
    }
    let r = bench::core(&args.scene, args.steps, args.size, args.frames, &args.sensing.spec()?)?;
    if args.json {
        println!("{}", serde_json::to_string(&r)?);
    } else {
        println!(
            "{}: {:.0} physics steps/s at dt = {} s ({:.1}x real time); {:.2} ms per {}x{} depth+RGB frame; \
             {} sensor model {:.2} ms per frame (+ {:.2} ms segmentation render for reflective surfaces), \
             {:.2} ms on depth alone (a source that reads no colour: one render pass, the segmentation one)",
            r.scene,
            r.physics_steps_per_s,
            r.timestep_s,
            r.real_time_factor,
            r.ms_per_depth_rgb_frame,
            r.frame_size,
            r.frame_size,
            r.sensor,
            r.ms_per_sensor_model,
            r.ms_per_segmentation_render,
            r.ms_per_sensor_model_depth_only
        );
    }
    Ok(())
}
