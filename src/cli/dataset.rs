//! `sim dataset`: render and label a grasp dataset (Cornell or Jacquard layout; oracle or physics-verified labels).
use std::path::PathBuf;

use clap::Args;

use super::CliResult;
use crate::dataset::generate::{generate, GenSpec};
use crate::dataset::loader::Layout;
use crate::dataset::verify::VerifyConfig;
use crate::tools::Split;
use crate::trial::label_check::CheckConfig;

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Cornell,
    Jacquard,
}

#[derive(Args, Debug)]
pub struct DatasetArgs {
    /// Scene to generate: single or clutter.
    #[arg(long, default_value = "single")]
    pub scene: String,
    /// Number of images.
    #[arg(long, default_value_t = 100)]
    pub count: usize,
    /// First scene seed (scene k uses seed + k). Trials use small seeds; datasets default far away.
    #[arg(long, default_value_t = 1_000_000)]
    pub seed: u64,
    /// Tools from this split: seen (training sets) or unseen (test sets only).
    #[arg(long, value_enum, default_value_t = Split::Seen)]
    pub split: Split,
    /// Tools per clutter scene (default: the scene's).
    #[arg(long)]
    pub objects: Option<usize>,
    /// Camera views per settled scene (the first from the home pose).
    #[arg(long, default_value_t = 4)]
    pub views: usize,
    /// Execute the best home-view label with the robot in one scene of every N (0: never).
    #[arg(long, default_value_t = 10)]
    pub check_every: usize,
    /// Also write the colour image (`r.png`).
    #[arg(long)]
    pub rgb: bool,
    #[command(flatten)]
    pub sensing: crate::sensor::cli::SensorArgs,
    /// Domain randomisation per scene (see `sim run --randomise`).
    #[arg(long)]
    pub randomise: bool,
    /// Label with physics-verified grasps: candidates sampled densely over every tool, each
    /// tried by the 2F-85 alone in the settled scene (descend, close, lift, shake) under
    /// seeded perturbations; those that held often enough become the labels.
    #[arg(long)]
    pub verify: bool,
    /// With --verify: tries per candidate (the first as placed, the others perturbed).
    #[arg(long, default_value_t = 3, requires = "verify")]
    pub verify_tries: usize,
    /// With --verify: share of tries that must hold.
    #[arg(long, default_value_t = 0.6, requires = "verify")]
    pub verify_min: f64,
    /// With --verify: at most this many candidates per tool, those nearest its centre of mass
    /// (48 covers whole tools; 16 leaves their ends unlabelled).
    #[arg(long, default_value_t = 48, requires = "verify")]
    pub verify_per_tool: usize,
    /// Layout of the written samples: cornell (`<id>d.tiff`, `<id>cpos.txt`) or jacquard
    /// (`<id>_perfect_depth.tiff` or `_stereo_depth.tiff`, `<id>_grasps.txt`).
    #[arg(long, value_enum, default_value_t = Format::Cornell)]
    pub format: Format,
    /// Scenes (and, with --verify, checks) run on this many threads (default: one per core);
    /// the files are the same for any number.
    #[arg(long)]
    pub jobs: Option<usize>,
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(a: &DatasetArgs) -> CliResult {
    if a.scene != "single" && a.scene != "clutter" {
        return Err(format!("--scene '{}': datasets are made from single or clutter scenes", a.scene).into());
    }
    if a.verify && (a.verify_tries == 0 || !(0.0..=1.0).contains(&a.verify_min) || a.verify_per_tool == 0) {
        return Err(format!(
            "--verify-tries {} / --verify-min {} / --verify-per-tool {}: tries and per-tool must be at least 1, the share within 0..1",
            a.verify_tries, a.verify_min, a.verify_per_tool
        )
        .into());
    }
    let verify = a.verify.then(|| VerifyConfig {
        per_tool: a.verify_per_tool,
        min_quality: a.verify_min,
        check: CheckConfig { tries: a.verify_tries, ..Default::default() },
        ..Default::default()
    });
    let spec = GenSpec {
        scene: a.scene.clone(),
        count: a.count,
        seed: a.seed,
        split: a.split,
        objects: a.objects,
        rgb: a.rgb,
        views: a.views,
        check_every: a.check_every,
        sensor: a.sensing.spec()?,
        randomise: a.randomise,
        verify,
        layout: match a.format {
            Format::Cornell => Layout::Cornell,
            Format::Jacquard => Layout::Jacquard,
        },
    };
    let pb = super::progress::bar(a.count, "dataset");
    let t = std::time::Instant::now();
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(j) = a.jobs {
        if j == 0 {
            return Err("--jobs must be at least 1".into());
        }
        pool = pool.num_threads(j);
    }
    let pool = pool.build().map_err(|e| format!("thread pool: {e}"))?;
    let index = pool.install(|| generate(&spec, &a.out, &|n| pb.set_position(n as u64)))?;
    let secs = t.elapsed().as_secs_f64();
    pb.finish_and_clear();
    let rects: usize = index.images.iter().map(|e| e.rect_tools.len()).sum();
    println!(
        "wrote {} images ({} rectangles, {:.1} per image) to {} in {:.1} s; physics check: {} labels executed, {} rejected",
        index.images.len(),
        rects,
        rects as f64 / index.images.len().max(1) as f64,
        a.out.display(),
        secs,
        index.check.checked,
        index.check.rejected
    );
    if let Some(v) = &index.verify {
        println!(
            "verified labels: {} candidates, {} placed and checked ({} tries), {} held (kept); {:.2} candidates/s over the run{}",
            v.candidates,
            v.placed,
            v.tries,
            v.kept,
            v.placed as f64 / secs.max(1e-9),
            if v.unstable > 0 { format!(", {} unstable", v.unstable) } else { String::new() }
        );
    }
    Ok(())
}
