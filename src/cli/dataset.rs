//! `sim dataset`: render and label a grasp dataset in the Cornell layout.
use std::path::PathBuf;

use clap::Args;

use super::CliResult;
use crate::dataset::generate::{generate, GenSpec};
use crate::tools::Split;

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
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(a: &DatasetArgs) -> CliResult {
    if a.scene != "single" && a.scene != "clutter" {
        return Err(format!("--scene '{}': datasets are made from single or clutter scenes", a.scene).into());
    }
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
    };
    let pb = super::progress::bar(a.count, "dataset");
    let t = std::time::Instant::now();
    let index = generate(&spec, &a.out, &|n| pb.set_position(n as u64))?;
    pb.finish_and_clear();
    let rects: usize = index.images.iter().map(|e| e.rect_tools.len()).sum();
    println!(
        "wrote {} images ({} rectangles, {:.1} per image) to {} in {:.1} s; physics check: {} labels executed, {} rejected",
        index.images.len(),
        rects,
        rects as f64 / index.images.len().max(1) as f64,
        a.out.display(),
        t.elapsed().as_secs_f64(),
        index.check.checked,
        index.check.rejected
    );
    Ok(())
}
