//! `sim batch`, `sim report` and `sim merge`: arguments and dispatch; the work is in
//! `crate::batch`.
use std::path::PathBuf;

use clap::Args;

use super::CliResult;
use crate::batch::{self, report::ReportPaths, BatchConfig, Shard};
use crate::tools::Split;

#[derive(Args, Debug)]
pub struct BatchArgs {
    /// Scene: single, clutter, bin or graded.
    #[arg(long, default_value = "single")]
    pub scene: String,
    /// Trials per grasp source.
    #[arg(long)]
    pub trials: usize,
    /// Base seed: trial k of each source uses seed S + k.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Grasp sources, comma-separated: oracle and/or network names (see `sim nets`).
    #[arg(long, value_delimiter = ',', required = true)]
    pub grasp: Vec<String>,
    /// Tool split to draw from [default: the scene's: seen, graded for the graded scene].
    #[arg(long, value_enum)]
    pub split: Option<Split>,
    /// Number of tools in clutter (default 6).
    #[arg(long)]
    pub objects: Option<usize>,
    /// Trials run in parallel (each trial is single-threaded).
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    #[command(flatten)]
    pub options: crate::trial::request::TrialOptions,
    #[command(flatten)]
    pub conditions: crate::cli::conditions::SweepConditions,
    /// Network NET uses DIR/NET.bpk; a missing file is an error unless --random-weights
    /// [default: the shipped weights/].
    #[arg(long)]
    pub weights_dir: Option<PathBuf>,
    /// Run every network with seeded random weights (weight files are ignored).
    #[arg(long)]
    pub random_weights: bool,
    /// Run only share I of N of the trials (1 <= I <= N), e.g. a job array's task.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Results file (JSONL), appended to; trials already in it are skipped.
    #[arg(long)]
    pub out: PathBuf,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Wall-clock guard per attempt, seconds (see `sim run --wall-limit`).
    #[arg(long, default_value_t = crate::trial::attempt::DEFAULT_WALL_LIMIT_S, value_name = "SECONDS")]
    pub wall_limit: f64,
    /// Write a video (animated GIF, as `sim run --video`) of every trial that did not fully
    /// succeed into this folder, as SCENE-SEED-SOURCE.gif.
    #[arg(long, value_name = "DIR")]
    pub video_failures: Option<PathBuf>,
}

#[derive(Args, Debug)]
pub struct ReportArgs {
    /// Results files (JSONL) of one or more sweeps.
    #[arg(required = true)]
    pub results: Vec<PathBuf>,
    /// Prefix of the report files (default: beside the first results file, e.g.
    /// results.csv, results.md, results.png).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print only the closed-loop table that goes between a document's `<!-- table: PATH… -->`
    /// markers (results files, directories of them, or a benchmark results directory).
    #[arg(long)]
    pub markdown_table: bool,
}

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// Shards' results files.
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    /// Merged results file.
    #[arg(long)]
    pub out: PathBuf,
}

impl BatchArgs {
    pub fn config(&self) -> Result<BatchConfig, String> {
        let shard = match &self.shard {
            Some(s) => s.parse::<Shard>()?,
            None => Shard::ALL,
        };
        Ok(BatchConfig {
            scene: self.scene.clone(),
            trials: self.trials,
            seed: self.seed,
            grasp: self.grasp.iter().map(|g| g.trim().to_string()).collect(),
            // A scene that is not a generated one keeps the old default: the batch says what is
            // wrong with it.
            split: self.split.unwrap_or_else(|| crate::scenes::config(&self.scene).map_or(Split::Seen, |c| c.split)),
            objects: self.objects,
            jobs: self.jobs,
            open_loop: self.options.open_loop,
            move_object: self.options.move_object,
            placement: self.options.placement,
            hand_eye: self.options.hand_eye,
            views: self.options.views,
            sensor: self.conditions.sensing.clone(),
            height: self.conditions.height,
            randomise: self.conditions.randomise,
            robot: self.conditions.robot.clone(),
            weights_dir: self.weights_dir.clone().unwrap_or_else(crate::assets::shipped_weights),
            random_weights: self.random_weights,
            shard,
            out: self.out.clone(),
            progress: !self.quiet,
            wall_limit_s: self.wall_limit,
            video_failures: self.video_failures.clone(),
        })
    }
}

pub fn run_batch(args: &BatchArgs) -> CliResult {
    let cfg = args.config()?;
    crate::os::signals::exit_cleanly_on_interrupt(&format!(
        "interrupted: every finished trial is in {}; run the same command again to resume",
        cfg.out.display()
    ));
    let outcome = batch::run_batch(&cfg)?;
    let mut text = format!(
        "{}: ran {} trial(s), skipped {} already there ({:.1} s){}\n",
        cfg.out.display(),
        outcome.ran,
        outcome.skipped,
        outcome.wall_s,
        if cfg.shard == Shard::ALL { String::new() } else { format!(", shard {}", cfg.shard) }
    );
    if let Some(peak) = crate::os::memory::peak_resident_bytes() {
        let jobs = cfg.jobs.min(outcome.ran.max(1));
        text.push_str(&format!("peak resident memory {:.0} MB ({:.0} MB per job, {jobs} job(s))\n", peak as f64 / 1e6, peak as f64 / 1e6 / jobs as f64));
    }
    text.push_str(&outcome.summary.to_text());
    let written = batch::report::write_all(&outcome.summary, &[cfg.out.display().to_string()], &ReportPaths::beside(&cfg.out))?;
    text.push_str(&written_line(&written));
    emit(&text);
    Ok(())
}

pub fn run_report(args: &ReportArgs) -> CliResult {
    if args.markdown_table {
        emit(&crate::benchmark::tables::block(&args.results)?);
        return Ok(());
    }
    let mut records = Vec::new();
    for path in &args.results {
        let contents = batch::jsonl::read(path, None)?;
        if let Some(n) = contents.half_written {
            eprintln!("note: {}:{n}: half-written last line skipped", path.display());
        }
        records.extend(contents.lines.into_iter().map(|l| l.record));
    }
    let summary = batch::summarize(&records);
    let mut text = summary.to_text();
    let paths = match &args.out {
        Some(prefix) => ReportPaths::with_prefix(prefix),
        None => ReportPaths::beside(&args.results[0]),
    };
    let sources: Vec<String> = args.results.iter().map(|p| p.display().to_string()).collect();
    text.push_str(&written_line(&batch::report::write_all(&summary, &sources, &paths)?));
    emit(&text);
    Ok(())
}

pub fn run_merge(args: &MergeArgs) -> CliResult {
    let m = batch::merge::merge(&args.inputs, &args.out)?;
    emit(&format!(
        "{}: {} of {} trials from {} file(s){}\n",
        args.out.display(),
        m.trials,
        m.sweep.len(),
        args.inputs.len(),
        if m.missing > 0 { format!("; {} missing (run the remaining shards)", m.missing) } else { String::new() }
    ));
    Ok(())
}

fn written_line(paths: &[PathBuf]) -> String {
    let names: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
    format!("wrote {}\n", names.join(", "))
}

/// Print to stdout; a closed pipe (`| head`) is not an error: the results are already on disk.
fn emit(text: &str) {
    use std::io::Write;
    let _ = std::io::stdout().lock().write_all(text.as_bytes());
}
