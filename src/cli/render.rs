use std::fs;
use std::path::PathBuf;

use clap::Args;
use serde_json::json;

use super::CliResult;
use crate::robot::camera::{Renderer, DEFAULT_SIZE, WRIST_CAMERA};
use crate::images;
use crate::scenes::World;

#[derive(Args, Debug)]
pub struct RenderArgs {
    #[command(flatten)]
    pub src: crate::scenes::cli::SceneSource,
    /// Image width and height in pixels.
    #[arg(long, default_value_t = DEFAULT_SIZE)]
    pub size: usize,
    /// Camera to render.
    #[arg(long, default_value = WRIST_CAMERA)]
    pub camera: String,
    #[command(flatten)]
    pub sensing: crate::sensor::cli::SensorArgs,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(args: &RenderArgs) -> CliResult {
    if args.size == 0 || args.size > 4096 {
        return Err(format!("--size {}: must be between 1 and 4096 pixels", args.size).into());
    }
    let spec = args.sensing.spec()?;
    let mut world = World::open(&args.src)?;
    let sensor = crate::sensor::Sensor::new(spec, &world.model);
    let mut renderer = Renderer::new(&world.model, args.size, args.size)?;
    let exact = renderer.render(&mut world.data, &args.camera)?;
    let ids = if sensor.needs_geom_ids() { Some(renderer.render_geom_ids(&mut world.data, &args.camera)?) } else { None };
    let mut frame = sensor.observe(&exact, ids.as_deref(), crate::sensor::frame_seed(args.src.seed, 0));
    if let Some(r) = world.randomisation() {
        frame.pose *= r.camera_error().inverse(); // the pose the robot believes
    }
    fs::create_dir_all(&args.out).map_err(|e| format!("{}: {e}", args.out.display()))?;
    images::save_depth_mm(&frame, &args.out.join("depth.png"))?;
    images::save_depth_preview(&frame, &args.out.join("depth_vis.png"))?;
    images::save_rgb(&frame, &args.out.join("rgb.png"))?;
    let k = frame.intrinsics;
    let pose = frame.pose.to_homogeneous();
    let rows: Vec<Vec<f64>> = (0..4).map(|r| (0..4).map(|c| pose[(r, c)]).collect()).collect();
    let camera = json!({
        "camera": args.camera, "sensor": sensor.spec.name, "scene": args.src.scene, "seed": args.src.seed,
        "width": k.width, "height": k.height, "fx": k.fx, "fy": k.fy, "cx": k.cx, "cy": k.cy,
        "pose": rows,
        "depth_units": "millimetres in depth.png; 0 = no reading",
        "pose_convention": "world-from-camera, camera axes x right, y down, z forward (OpenCV)",
    });
    let path = args.out.join("camera.json");
    fs::write(&path, serde_json::to_string_pretty(&camera)? + "\n").map_err(|e| format!("{}: {e}", path.display()))?;
    println!("wrote depth.png, depth_vis.png, rgb.png, camera.json to {}", args.out.display());
    Ok(())
}
