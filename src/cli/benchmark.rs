//! `sim benchmark` and `sim tables`: arguments and dispatch; the work is in `crate::benchmark`.
use std::path::PathBuf;

use clap::Args;

use super::CliResult;
use crate::batch::Shard;
use crate::benchmark::{self, tables, BenchmarkConfig, Suite};

#[derive(Args, Debug)]
pub struct BenchmarkArgs {
    /// Suite: a name in benchmarks/ (benchmarks/NAME.json) or a suite file (FILE.json).
    #[arg(long, default_value = "standard")]
    pub suite: String,
    /// Grasp sources, comma-separated: oracle and/or network names (weights DIR/NET.bpk).
    #[arg(long, value_delimiter = ',', required = true)]
    pub grasp: Vec<String>,
    /// Scenarios to run, comma-separated (default: all of the suite's).
    #[arg(long, value_delimiter = ',')]
    pub scenario: Vec<String>,
    /// Trials run in parallel (each trial is single-threaded).
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Run only share I of N of every scenario's trials (1 <= I <= N).
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Run the development seeds (for tuning) instead of the test seeds; the report says so.
    #[arg(long)]
    pub dev: bool,
    /// At most N trials per scenario and source (a smoke run; the report says so).
    #[arg(long, value_name = "N")]
    pub max_trials: Option<usize>,
    /// Network NET uses DIR/NET.bpk [default: the shipped weights/].
    #[arg(long)]
    pub weights_dir: Option<PathBuf>,
    /// Results directory (default results/SUITE, or results/SUITE-dev with --dev).
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub conditions: crate::cli::conditions::SweepConditions,
    /// How far the robot trusts its wrist camera's mounting (see `sim run --hand-eye`).
    #[arg(long, value_enum, default_value_t = crate::trial::hand_eye::HandEye::SelfCorrect)]
    pub hand_eye: crate::trial::hand_eye::HandEye,
    /// No progress bars.
    #[arg(long)]
    pub quiet: bool,
}

#[derive(Args, Debug)]
pub struct TablesArgs {
    /// Documents whose `<!-- table: … -->` blocks to regenerate (default README.md and docs/*.md).
    pub docs: Vec<PathBuf>,
    /// Only check: list stale blocks and fail if there are any.
    #[arg(long)]
    pub check: bool,
}

impl BenchmarkArgs {
    pub fn config(&self) -> Result<BenchmarkConfig, String> {
        let suite = Suite::find(&self.suite)?;
        let out = self.out.clone().unwrap_or_else(|| {
            let dir = if self.dev { format!("{}-dev", suite.name) } else { suite.name.clone() };
            PathBuf::from("results").join(dir)
        });
        let grasp: Vec<&str> = self.grasp.iter().map(|g| g.trim()).collect();
        let mut cfg = BenchmarkConfig::new(suite, &grasp, out);
        cfg.scenarios = self.scenario.iter().map(|s| s.trim().to_string()).filter(|s| !s.is_empty()).collect();
        cfg.jobs = self.jobs;
        cfg.shard = match &self.shard {
            Some(s) => s.parse()?,
            None => Shard::ALL,
        };
        cfg.dev = self.dev;
        cfg.max_trials = self.max_trials;
        cfg.weights_dir = self.weights_dir.clone().unwrap_or_else(crate::assets::shipped_weights);
        cfg.progress = !self.quiet;
        cfg.sensor = self.conditions.sensing.clone();
        cfg.height = self.conditions.height;
        cfg.randomise = self.conditions.randomise;
        cfg.robot = self.conditions.robot.clone();
        cfg.hand_eye = self.hand_eye;
        Ok(cfg)
    }
}

pub fn run_benchmark(args: &BenchmarkArgs) -> CliResult {
    let cfg = args.config()?;
    crate::os::signals::exit_cleanly_on_interrupt(&format!(
        "interrupted: every finished trial is in {}; run the same command again to resume",
        cfg.out.display()
    ));
    let o = benchmark::run_benchmark(&cfg)?;
    let mut text = String::new();
    for s in &o.scenarios {
        match &s.not_run {
            Some(why) => text.push_str(&format!("{}: not run ({why})\n", s.name)),
            None => text.push_str(&format!("{}: ran {} trial(s), skipped {} already there\n", s.name, s.ran, s.skipped)),
        }
    }
    let names: Vec<String> = o.report.iter().map(|p| p.display().to_string()).collect();
    text.push_str(&format!("wrote {}\n", names.join(", ")));
    if cfg.dev {
        text.push_str("DEVELOPMENT seeds: for tuning only, not results to report\n");
    }
    print!("{text}");
    Ok(())
}

fn default_docs() -> Vec<PathBuf> {
    let mut docs = vec![PathBuf::from("README.md")];
    if let Ok(d) = std::fs::read_dir("docs") {
        let mut md: Vec<PathBuf> =
            d.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.extension().is_some_and(|x| x == "md")).collect();
        md.sort();
        docs.extend(md);
    }
    docs
}

pub fn run_tables(args: &TablesArgs) -> CliResult {
    let docs = if args.docs.is_empty() { default_docs() } else { args.docs.clone() };
    let mut stale = Vec::new();
    for doc in &docs {
        for b in tables::refresh(doc, !args.check)? {
            if b.stale {
                stale.push(format!("{}:{} ({})", doc.display(), b.line, b.args));
            }
        }
    }
    if args.check && !stale.is_empty() {
        return Err(format!("stale tables (run `make tables`): {}", stale.join(", ")).into());
    }
    if stale.is_empty() {
        println!("tables up to date");
    } else {
        println!("rewrote {}", stale.join(", "));
    }
    Ok(())
}
