//! One trial as a request: which scene, which grasp source, under which settings (the
//! options of `sim run`, reused by `sim batch` for each of its trials), and running it.
use std::path::PathBuf;

use clap::Args;

use super::{record_trial, run_trial, AttemptConfig, TrialResult, TrialSpec};
use crate::scenes::World;
use crate::grasp::colour_seg::HeightSource;
use crate::grasp::oracle::Oracle;
use crate::grasp::placement::Placement;
use super::hand_eye::HandEye;
use crate::grasp::source::Source;
use crate::nets::views::Views;

/// How each attempt of a trial runs (shared by `sim run` and `sim batch`).
#[derive(Args, Debug, Clone, Copy, Default)]
pub struct TrialOptions {
    /// Predict once from the pre-grasp pose and execute without regenerating.
    #[arg(long)]
    pub open_loop: bool,
    /// Push the target tool by a seeded 3-8 cm and up to ±30° during the approach.
    #[arg(long)]
    pub move_object: bool,
    /// How pixel grasps become world grasps: pad-fit (re-centre and re-size on the depth
    /// image and refuse grasps whose pads would land on the tool), as-predicted (GG-CNN as
    /// published) or z-half (the PyBullet reproduction's rule: half the observed height, the
    /// width plus 10 px).
    #[arg(long, value_enum, default_value_t = Placement::PadFit)]
    pub placement: Placement,
    /// How far the robot trusts its wrist camera's mounting: self-correct (re-level the camera
    /// on the table plane every frame, and descend until the fingers touch), or nominal (trust
    /// the calibrated mounting and the depth's height).
    #[arg(long, value_enum, default_value_t = HandEye::SelfCorrect)]
    pub hand_eye: HandEye,
    /// A network's test-time views: each frame's maps averaged over the frame's flips (4 views)
    /// or all 8 symmetries of the square (dihedral), at that many forward passes per frame.
    #[arg(long, value_enum, default_value_t = Views::One)]
    pub views: Views,
}

#[derive(Args, Debug)]
pub struct RunArgs {
    #[command(flatten)]
    pub src: crate::scenes::cli::SceneSource,
    /// Grasp source: oracle, oracle-verified (the ceiling: candidates tried by the free
    /// gripper until one holds), a network name (see `sim nets`), or onnx:FILE.onnx for any
    /// ONNX model with GG-CNN's input and four output maps.
    #[arg(long, default_value = "oracle")]
    pub grasp: String,
    /// Network weights (Burn record written by this project, or imported); default: the shipped
    /// weights/NET.bpk.
    #[arg(long)]
    pub weights: Option<PathBuf>,
    /// Run a network with seeded random weights instead of the shipped weights (a library caller
    /// leaving `weights` empty gets these too).
    #[arg(long, conflicts_with = "weights")]
    pub random_weights: bool,
    /// Backend for networks: cpu, or wgpu in builds with the `wgpu` feature.
    #[arg(long, default_value = "cpu")]
    pub backend: String,
    #[command(flatten)]
    pub options: TrialOptions,
    #[command(flatten)]
    pub sensing: crate::sensor::cli::SensorArgs,
    /// Grasp heights from the depth image, or from colour segmentation and the segment's average
    /// depth (the surgical-tool paper's pipeline; works with RGB-input nets as with depth nets).
    #[arg(long, value_enum, default_value_t = HeightSource::Depth)]
    pub height: HeightSource,
    /// Write one PNG per control step (depth, quality map, chosen grasp) into this directory.
    #[arg(long)]
    pub frames: Option<PathBuf>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Wall-clock guard per attempt, seconds: an attempt still running after it ends as a
    /// timeout (cause wall_clock) instead of hanging.
    #[arg(long, default_value_t = super::attempt::DEFAULT_WALL_LIMIT_S, value_name = "SECONDS")]
    pub wall_limit: f64,
    /// Also write the JSON result to this file.
    #[arg(long)]
    pub save: Option<PathBuf>,
    /// Write a video of the trial here (animated GIF): the overview camera, with the wrist
    /// depth, quality map and chosen grasp inset and each attempt's outcome written on it.
    #[arg(long, value_name = "FILE.gif")]
    pub video: Option<PathBuf>,
    /// Write the video only if the trial did not fully succeed (`sim batch --video-failures`).
    #[arg(skip)]
    pub video_only_failures: bool,
}

/// The grasp source `--grasp` names: the oracle or a network.
pub fn make_source(name: &str, weights: Option<&std::path::Path>, backend: &str, views: Views) -> Result<Source, String> {
    check_views(name, views)?;
    if name == "oracle" {
        return Ok(Source::Oracle(Oracle));
    }
    if name == crate::grasp::source::VERIFIED_ORACLE {
        return Ok(Source::VerifiedOracle);
    }
    if let Some(file) = crate::nets::onnx::file_of(name) {
        if backend != "cpu" {
            return Err(format!("--grasp {name}: ONNX nets run on the cpu backend (tract), not '{backend}'"));
        }
        return Ok(Source::Perception(Box::new(crate::nets::onnx::OnnxNet::load(file)?)));
    }
    let nets = crate::nets::registry::names();
    if !nets.contains(&name) {
        return Err(format!("unknown --grasp '{name}' (known: oracle, oracle-verified, {}, or onnx:FILE.onnx)", nets.join(", ")));
    }
    let backend: crate::nets::Backend = backend.parse().map_err(|e: crate::nets::NetError| e.to_string())?;
    let mut source = crate::nets::NetGraspSource::new(name, weights, backend).map_err(|e| e.to_string())?;
    source.views = views;
    Ok(Source::Perception(Box::new(source)))
}

/// Test-time views other than one are for graspsim's networks: the oracles have no maps to
/// average, and an ONNX net runs as it was exported.
pub fn check_views(name: &str, views: Views) -> Result<(), String> {
    if !views.is_one() && (name == "oracle" || name == crate::grasp::source::VERIFIED_ORACLE || crate::nets::onnx::file_of(name).is_some()) {
        return Err(format!("--views {}: test-time views average a graspsim network's maps; --grasp {name} is not one", views.name()));
    }
    Ok(())
}

/// Run the trial `args` describe and return its result.
pub fn trial(args: &RunArgs) -> Result<TrialResult, Box<dyn std::error::Error>> {
    if !(args.wall_limit > 0.0) {
        return Err(format!("--wall-limit {} must be a positive number of seconds", args.wall_limit).into());
    }
    let mut source = make_source(&args.grasp, args.weights.as_deref(), &args.backend, args.options.views)?;
    if let Some(dir) = &args.frames {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let sensor = args.sensing.spec()?;
    let mut world = World::open(&args.src)?;
    if matches!(source, Source::VerifiedOracle) && world.generated.is_none() {
        return Err(format!("--grasp {}: scene '{}' is a fixed MJCF scene; the verified oracle rebuilds the scene with the free gripper, which only generated scenes (single, clutter, bin, …) allow", args.grasp, args.src.scene).into());
    }
    let spec = TrialSpec {
        scene: &args.src.scene,
        seed: args.src.seed,
        clutter: world.objects.len() > 1,
        attempt: AttemptConfig { open_loop: args.options.open_loop, move_object: args.options.move_object.then_some(args.src.seed), frames_dir: args.frames.clone(), placement: args.options.placement, sensor, height: args.height, wall_limit_s: args.wall_limit, hand_eye: args.options.hand_eye, workspace: world.workspace(), ..Default::default() },
    };
    let robot = (!args.src.robot.is_ur5()).then(|| args.src.robot.name().to_string());
    let views = args.options.views;
    let Some(path) = &args.video else {
        return Ok(TrialResult { robot, views, ..run_trial(&mut world, &mut source, &spec)? });
    };
    if path.extension().is_none_or(|e| !e.eq_ignore_ascii_case("gif")) {
        return Err(format!("--video {}: videos are animated GIFs; name the file FILE.gif", path.display()).into());
    }
    let (result, recording) = record_trial(&mut world, &mut source, &spec, true)?;
    let result = TrialResult { robot, views, ..result };
    let failed = result.attempts.is_empty() || result.cleared < result.objects;
    if let Some(rec) = recording.filter(|_| failed || !args.video_only_failures) {
        match super::video::write_gif(&world.model, &rec, path) {
            Ok(()) => {}
            // A batch keeps the trial's result even when its video cannot be written.
            Err(e) if args.video_only_failures => eprintln!("warning: video not written: {e}"),
            Err(e) => return Err(e.into()),
        }
    }
    Ok(result)
}

impl RunArgs {
    /// A trial of `scene` with `seed` and the given grasp source, everything else default.
    pub fn new(scene: &str, seed: u64, grasp: &str) -> RunArgs {
        RunArgs {
            src: crate::scenes::cli::SceneSource { scene: scene.into(), seed, objects: None, tool: None, split: None, load: None, randomise: false, robot: Default::default() },
            grasp: grasp.into(),
            weights: None,
            random_weights: false,
            backend: "cpu".into(),
            options: TrialOptions::default(),
            sensing: Default::default(),
            height: HeightSource::Depth,
            frames: None,
            json: false,
            wall_limit: super::attempt::DEFAULT_WALL_LIMIT_S,
            save: None,
            video: None,
            video_only_failures: false,
        }
    }
}

