//! `sim eval`: the rectangle (IoU) metric of a net's weights on a dataset's test split.
use std::path::PathBuf;

use clap::Args;

use super::CliResult;
use crate::dataset::loader::Dataset;
use crate::dataset::split::{select, SplitKind};
use crate::nets::views::Views;
use crate::training::eval::evaluate_averaged;

#[derive(Args, Debug)]
pub struct EvalArgs {
    /// Net architecture of the weights (see `sim nets`).
    #[arg(long)]
    pub net: String,
    /// Weights to score (a graspsim .bpk file); repeat to score several runs' weights of the same
    /// net together, their maps averaged (an ensemble).
    #[arg(long, required = true)]
    pub weights: Vec<PathBuf>,
    /// Test-time augmentation: average each image's maps over its flips (4 views) or over all 8
    /// symmetries of the square (dihedral), each view's maps brought back to the image's frame.
    #[arg(long, value_enum, default_value_t = Views::One)]
    pub views: Views,
    /// Dataset directory (Cornell or Jacquard layout).
    #[arg(long)]
    pub data: PathBuf,
    /// Test part: every fifth image (image), or images of held-out tools (object; a dataset of
    /// unseen tools is all test).
    #[arg(long, value_enum, default_value_t = SplitKind::Object)]
    pub split: SplitKind,
    /// Inference backend: cpu, or wgpu when built with the `wgpu` feature.
    #[arg(long, default_value = "cpu")]
    pub backend: String,
    /// Print the accuracy as JSON.
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: &EvalArgs) -> CliResult {
    let backend: crate::nets::Backend = a.backend.parse().map_err(|e: crate::nets::NetError| e.to_string())?;
    let device = backend.device()?;
    // Their weights are fixed here: what each net's layers derive from them is made once and
    // kept, per net (`nets::frozen`).
    let nets = a.weights.iter().map(|w| crate::nets::weights::load(&a.net, w, &device).map(|n| n.freeze())).collect::<Result<Vec<_>, _>>()?;
    let input = nets[0].input;
    if let Some((w, other)) = a.weights.iter().zip(&nets).find(|(_, n)| n.input != input) {
        return Err(format!("{}: takes {:?} input, {} takes {:?}; an ensemble's weights must take the same", w.display(), other.input, a.weights[0].display(), input).into());
    }
    let data = Dataset::load(&a.data)?;
    data.check_colour(input)?;
    let test = select(&data, a.split, true)?;
    if test.is_empty() {
        return Err(format!("{}: no test images in the {:?} split", a.data.display(), a.split).into());
    }
    let pb = super::progress::bar(test.len(), "eval");
    let forward = |k: usize, x| nets[k].forward(x);
    let report = evaluate_averaged(nets.len(), &forward, a.views, input, &device, &data, &test, &|n| pb.set_position(n as u64));
    pb.finish_and_clear();
    if a.json {
        println!("{}", serde_json::to_string(&report)?);
        return Ok(());
    }
    let averaged = match (a.views.count(), nets.len()) {
        (1, 1) => String::new(),
        (v, 1) => format!(", maps averaged over {v} views"),
        (1, n) => format!(", maps of {n} weights averaged"),
        (v, n) => format!(", maps of {n} weights averaged over {v} views"),
    };
    println!("{} on {} ({:?}-wise test split{averaged}), IoU > 0.25 and angle within 30°:", a.net, a.data.display(), a.split);
    println!("{:<16} {:>7} {:>9}", "tool type", "images", "accuracy");
    for (kind, s) in &report.per_kind {
        println!("{:<16} {:>7} {:>8.2}%", kind, s.images, 100.0 * s.accuracy);
    }
    println!("{:<16} {:>7} {:>8.2}%", "overall", report.overall.images, 100.0 * report.overall.accuracy);
    use crate::training::eval::MissCause;
    let count = |c: MissCause| report.misses.iter().filter(|m| m.verdict.miss_cause() == Some(c)).count();
    let (none, width, angle, overlap) =
        (count(MissCause::NoGrasp), count(MissCause::WrongWidth), count(MissCause::WrongAngle), count(MissCause::NoOverlap));
    println!(
        "misses: {none} without a grasp, {width} right but for the opening, {angle} overlapping a rectangle at the wrong angle, {overlap} overlapping none (--json lists them)"
    );
    Ok(())
}
