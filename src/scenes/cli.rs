//! `sim scene ...` and `sim render ...` for generated scenes, as library functions with clap
//! argument structs to mount in src/main.rs (see TOOLS_CLI.md).
use std::path::PathBuf;
use std::sync::Arc;

use clap::Args;

use super::{SceneOptions, ScenesError, World, GENERATED_SCENES, TOP_CAMERA};
use crate::robot::camera::Renderer;
use crate::mujoco::{Data, Model};
use crate::tools::Split;

/// Which scene to build: a generated one (seeded) or a restored state.
#[derive(Debug, Args, Clone, Default)]
pub struct SceneSource {
    /// Scene: single, clutter, bin, graded (generated) or a file scene (empty, bar, drop-bin).
    #[arg(long, default_value = "clutter")]
    pub scene: String,
    /// Seed: the only input that decides tools, drop poses and the settled state.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Number of tools (clutter and bin: 1..=12, default 6).
    #[arg(long)]
    pub objects: Option<usize>,
    /// Use this catalogue tool (see `sim tools list`).
    #[arg(long)]
    pub tool: Option<String>,
    /// Draw tools from this split [default: the scene's: seen; graded for the graded scene].
    #[arg(long, value_enum)]
    pub split: Option<Split>,
    /// Restore a state saved with --save instead of generating.
    #[arg(long)]
    pub load: Option<PathBuf>,
    /// Domain randomisation drawn from the seed: lights, tool and table colours, tool
    /// reflectance, the wrist camera's mounting, tool friction and mass (recorded in results).
    #[arg(long)]
    pub randomise: bool,
    /// The arm carrying the 2F-85 and the wrist camera: ur5, panda, or your own FILE.urdf.
    /// The pile is the same for every arm: it settles with the UR5 parked, then the arm is
    /// swapped in.
    #[arg(long, default_value = "ur5")]
    pub robot: crate::robot::arm::Arm,
}

#[derive(Debug, Args, Clone)]
pub struct SceneArgs {
    #[command(flatten)]
    pub src: SceneSource,
    /// Save the settled state (JSON) here.
    #[arg(long)]
    pub save: Option<PathBuf>,
    /// Write the composed MJCF here.
    #[arg(long)]
    pub xml: Option<PathBuf>,
    /// Print the summary as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args, Clone)]
pub struct RenderArgs {
    #[command(flatten)]
    pub src: SceneSource,
    /// Cameras to render (default: overview, scene_top, scene_oblique, wrist_cam).
    #[arg(long = "camera")]
    pub cameras: Vec<String>,
    #[arg(long, default_value_t = 640)]
    pub width: usize,
    #[arg(long, default_value_t = 480)]
    pub height: usize,
    /// Output directory for <scene>_seed<N>_<camera>_{rgb,depth,depth_mm}.png.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
}

pub fn is_generated(scene: &str) -> bool {
    GENERATED_SCENES.iter().any(|(n, _)| *n == scene)
}

/// Build (and settle) or restore the generated scene a source names, the robot at the hold
/// pose it settled in. Validates the flags first.
pub fn open(src: &SceneSource) -> Result<World, ScenesError> {
    if let Some(p) = &src.load {
        return World::load(p);
    }
    if !is_generated(&src.scene) {
        let mut known: Vec<&str> = GENERATED_SCENES.iter().map(|(n, _)| *n).collect();
        known.extend(crate::assets::scene_names());
        return Err(ScenesError::UnknownScene(src.scene.clone(), known.join(", ")));
    }
    let opts = SceneOptions { objects: src.objects, tool: src.tool.clone(), split: src.split, randomise: src.randomise };
    World::generate(&src.scene, src.seed, &opts)
}

/// `sim scene`: build/settle or load, optionally save; returns the summary to print.
pub fn run_scene(args: &SceneArgs) -> Result<String, ScenesError> {
    let s = open(&args.src)?;
    let g = s.generated.as_ref().ok_or(ScenesError::NotGenerated)?;
    if let Some(p) = &args.xml {
        crate::files::write(p, &g.xml).map_err(|e| super::file_err(p, e))?;
    }
    if let Some(p) = &args.save {
        s.save(p)?;
    }
    let mut out = String::new();
    if args.json {
        let v = serde_json::json!({
            "scene": g.spec.scene, "seed": g.spec.seed, "split": g.spec.split,
            "settle": g.settle, "objects": s.state()?.settled, "buffers": s.data.buffer_use(),
            "capacity": { "contacts": s.model.nconmax(), "constraints": s.model.njmax(), "stack": s.model.nstack() },
        });
        out.push_str(&serde_json::to_string_pretty(&v).unwrap());
        out.push('\n');
        return Ok(out);
    }
    out.push_str(&format!(
        "scene {} seed {} ({} split): {} tools, t = {:.3} s, {} contacts\n",
        g.spec.scene,
        g.spec.seed,
        g.spec.split,
        s.objects.len(),
        s.data.time(),
        s.data.ncon()
    ));
    if let Some(r) = &g.settle {
        out.push_str(&format!(
            "settled in {:.3} s simulated ({} steps, {:.2} s wall, {:.0} steps/s); max speed {:.2e} m/s\n",
            r.sim_time_s, r.steps, r.wall_s, r.steps_per_s, r.max_lin_speed
        ));
    }
    let u = s.data.buffer_use();
    out.push_str(&format!(
        "MuJoCo buffers at most: {} of {} contacts, {} of {} constraint rows, {} of {} stack mjtNums ({:.0} MB per mjData)\n",
        u.contacts,
        s.model.nconmax(),
        u.constraints,
        s.model.njmax(),
        u.stack,
        s.model.nstack(),
        s.data.allocated_bytes() as f64 / 1e6
    ));
    for (i, o) in s.objects.iter().enumerate() {
        let p = s.object_pos(i);
        let up = super::object_up(&s, i);
        out.push_str(&format!(
            "  {:<30} at ({:.4}, {:.4}, {:.4}) {}\n",
            o.name,
            p[0],
            p[1],
            p[2],
            if up.z > 0.0 { "face up" } else { "face down" }
        ));
    }
    if let Some(p) = &args.save {
        out.push_str(&format!("saved {}\n", p.display()));
    }
    Ok(out)
}

/// `sim render` on generated and file scenes: writes RGB, depth preview and 16-bit depth
/// PNGs per camera; returns the paths written.
pub fn run_render(args: &RenderArgs) -> Result<Vec<PathBuf>, ScenesError> {
    let (model, mut data, tag): (Arc<Model>, Data, String) = if args.src.load.is_some() || is_generated(&args.src.scene) {
        let s = open(&args.src)?;
        let spec = &s.generated.as_ref().ok_or(ScenesError::NotGenerated)?.spec;
        let tag = format!("{}_seed{}", spec.scene, spec.seed);
        (s.model.clone(), s.data, tag)
    } else {
        let m = crate::assets::load_scene(&args.src.scene)?;
        let m = Arc::new(m);
        let mut d = Data::new(m.clone())?;
        d.forward()?;
        (m, d, args.src.scene.clone())
    };
    let cams: Vec<String> = if args.cameras.is_empty() {
        let mut v = vec!["overview".to_string()];
        for c in [TOP_CAMERA, super::OBLIQUE_CAMERA] {
            if model.id(crate::mujoco::ObjKind::Camera, c).is_ok() {
                v.push(c.into());
            }
        }
        v.push(crate::robot::camera::WRIST_CAMERA.into());
        v
    } else {
        args.cameras.clone()
    };
    std::fs::create_dir_all(&args.out).map_err(|e| super::file_err(&args.out, e))?;
    let mut r = Renderer::new(&model, args.width, args.height)?;
    let mut written = Vec::new();
    for cam in &cams {
        let f = r.render(&mut data, cam)?;
        let base = args.out.join(format!("{tag}_{cam}"));
        let rgb = base.with_file_name(format!("{tag}_{cam}_rgb.png"));
        let prev = base.with_file_name(format!("{tag}_{cam}_depth.png"));
        let mm = base.with_file_name(format!("{tag}_{cam}_depth_mm.png"));
        let img = |e: crate::images::ImageError| ScenesError::File { path: e.path, why: e.message };
        crate::images::save_rgb(&f, &rgb).map_err(img)?;
        crate::images::save_depth_preview(&f, &prev).map_err(img)?;
        crate::images::save_depth_mm(&f, &mm).map_err(img)?;
        written.extend([rgb, prev, mm]);
    }
    Ok(written)
}
