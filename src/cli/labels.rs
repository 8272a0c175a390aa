//! `sim labels`: the physics label checker on a dataset's labels, the oracle's or verified ones
//! (issue 19).
use std::path::PathBuf;

use clap::Args;

use super::CliResult;
use crate::dataset::label_precision::{run, summarize, PrecisionSpec};
use crate::tools::Split;
use crate::trial::label_check::CheckConfig;

#[derive(Args, Debug)]
pub struct LabelsArgs {
    /// Scene: single or clutter.
    #[arg(long, default_value = "single")]
    pub scene: String,
    /// First scene seed (scene k uses seed + k, as `sim dataset`).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Number of scenes.
    #[arg(long, default_value_t = 20)]
    pub scenes: usize,
    #[arg(long, value_enum, default_value_t = Split::Seen)]
    pub split: Split,
    /// Tools per clutter scene (default: the scene's).
    #[arg(long)]
    pub objects: Option<usize>,
    /// Check the best N labels of each scene's home view.
    #[arg(long, default_value_t = 5)]
    pub per_image: usize,
    /// Tries per label: the first as labelled, the others under seeded perturbations.
    #[arg(long, default_value_t = 5)]
    pub tries: usize,
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Whose labels: the oracle's (`sim dataset`), or verified ones (`sim dataset --verify`,
    /// default settings), each re-checked with seeds of its own.
    #[arg(long, value_enum, default_value_t = LabelSource::Oracle)]
    pub labels: LabelSource,
    /// Write every checked label here, one JSON line per scene.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum LabelSource {
    Oracle,
    Verified,
}

pub fn run_labels(a: &LabelsArgs) -> CliResult {
    if a.scene != "single" && a.scene != "clutter" {
        return Err(format!("--scene '{}': labels come from single or clutter scenes", a.scene).into());
    }
    if a.tries == 0 || a.per_image == 0 {
        return Err("--tries and --per-image must be at least 1".into());
    }
    let spec = PrecisionSpec {
        scene: a.scene.clone(),
        split: a.split,
        objects: a.objects,
        seed: a.seed,
        scenes: a.scenes,
        per_image: a.per_image,
        check: CheckConfig { tries: a.tries, ..Default::default() },
        jobs: a.jobs,
        verified: (a.labels == LabelSource::Verified).then(crate::dataset::verify::VerifyConfig::default),
    };
    let bar = super::progress::bar(a.scenes, "scenes");
    let start = std::time::Instant::now();
    let scenes = run(&spec, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let secs = start.elapsed().as_secs_f64();
    if let Some(path) = &a.out {
        let text: String = scenes.iter().map(|s| serde_json::to_string(s).expect("labels serialise") + "\n").collect();
        crate::files::write(path, text.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    let s = summarize(&scenes);
    println!(
        "{} labels from {} scenes ({} failed): {:.1} % held as labelled ({:.1} % of the best), {:.1} % of {} tries held, {:.1} % with quality >= 0.5; {:.2} labels/s",
        s.labels,
        s.scenes,
        s.scenes_failed,
        100.0 * s.as_labelled,
        100.0 * s.best_as_labelled,
        100.0 * s.tries_held,
        a.tries,
        100.0 * s.quality_at_least_half,
        s.labels as f64 / secs
    );
    Ok(())
}
