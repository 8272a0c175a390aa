//! Running a suite: every chosen scenario as a batch sweep into `DIR/SCENARIO.jsonl`
//! (resumable, shardable), then one report over the directory.
use std::collections::BTreeSet;
use std::fmt::Write;
use std::path::{Path, PathBuf};

use super::machine;
use super::results::{self, Manifest};
use super::suite::{Scenario, Suite};
use super::tables;
use crate::batch::jsonl::Record;
use crate::batch::report::{write_all_with, ReportPaths};
use crate::batch::{self, BatchConfig, Shard};

#[derive(Debug, Clone)]
pub struct BenchmarkConfig {
    pub suite: Suite,
    pub grasp: Vec<String>,
    /// Scenario names to run; empty: all of them.
    pub scenarios: Vec<String>,
    pub jobs: usize,
    pub shard: Shard,
    /// Run the development seeds (tuning) instead of the test seeds.
    pub dev: bool,
    /// Cap trials per scenario and source (smoke runs; the report says so).
    pub max_trials: Option<usize>,
    pub weights_dir: PathBuf,
    pub out: PathBuf,
    pub progress: bool,
    pub sensor: crate::sensor::cli::SensorArgs,
    pub height: crate::grasp::colour_seg::HeightSource,
    /// Randomise every scenario (a scenario can also ask for it itself).
    pub randomise: bool,
    pub hand_eye: crate::trial::hand_eye::HandEye,
    pub robot: crate::robot::arm::Arm,
}

impl BenchmarkConfig {
    pub fn new(suite: Suite, grasp: &[&str], out: impl Into<PathBuf>) -> BenchmarkConfig {
        BenchmarkConfig {
            suite,
            grasp: grasp.iter().map(|g| g.to_string()).collect(),
            scenarios: Vec::new(),
            jobs: 1,
            shard: Shard::ALL,
            dev: false,
            max_trials: None,
            weights_dir: crate::assets::shipped_weights(),
            out: out.into(),
            progress: true,
            sensor: Default::default(),
            height: Default::default(),
            randomise: false,
            hand_eye: Default::default(),
            robot: Default::default(),
        }
    }

    fn manifest(&self) -> Manifest {
        Manifest { suite: self.suite.name.clone(), seeds: Manifest::seeds_word(self.dev).into(), max_trials: self.max_trials }
    }

    /// The batch sweep of one scenario.
    pub fn batch(&self, s: &Scenario) -> BatchConfig {
        let trials = self.max_trials.map_or(s.trials, |m| m.min(s.trials));
        let grasp: Vec<&str> = self.grasp.iter().map(String::as_str).collect();
        let mut b = BatchConfig::new(&s.scene, trials, s.seeds(self.dev).start, &grasp, results::scenario_file(&self.out, &s.name));
        b.split = s.split;
        b.objects = s.objects;
        b.open_loop = s.open_loop;
        b.move_object = s.move_object;
        b.placement = s.placement;
        b.jobs = self.jobs;
        b.shard = self.shard;
        b.weights_dir = self.weights_dir.clone();
        b.progress = self.progress;
        b.sensor = self.sensor.clone();
        b.height = self.height;
        b.randomise = self.randomise || s.randomise;
        b.hand_eye = self.hand_eye;
        b.robot = self.robot.clone();
        b
    }
}

#[derive(Debug)]
pub struct ScenarioOutcome {
    pub name: String,
    pub ran: usize,
    pub skipped: usize,
    /// Why it was not run (a scenario the simulator cannot run yet).
    pub not_run: Option<String>,
}

#[derive(Debug)]
pub struct BenchmarkOutcome {
    pub scenarios: Vec<ScenarioOutcome>,
    pub report: Vec<PathBuf>,
}

/// Check everything (scenarios, sources, weights, the results directory), then run each
/// scenario's missing trials and write the report.
pub fn run_benchmark(cfg: &BenchmarkConfig) -> Result<BenchmarkOutcome, String> {
    let chosen: Vec<&Scenario> = if cfg.scenarios.is_empty() {
        cfg.suite.scenarios.iter().collect()
    } else {
        cfg.scenarios.iter().map(|n| cfg.suite.scenario(n.trim())).collect::<Result<_, _>>()?
    };
    if cfg.max_trials == Some(0) {
        return Err("--max-trials must be at least 1".into());
    }
    for s in chosen.iter().filter(|s| s.not_runnable.is_none()) {
        batch::plan(&cfg.batch(s)).map_err(|e| format!("scenario {}: {e}", s.name))?;
    }
    let manifest = cfg.manifest();
    match Manifest::read(&cfg.out)? {
        Some(found) => manifest.check_same(&found, &cfg.out)?,
        None => {
            std::fs::create_dir_all(&cfg.out).map_err(|e| format!("{}: {e}", cfg.out.display()))?;
            manifest.write(&cfg.out)?;
        }
    }
    if cfg.dev {
        eprintln!("note: DEVELOPMENT seeds (for tuning): these results are not the benchmark's and must not be reported");
    }
    let mut outcomes = Vec::new();
    for s in chosen {
        if let Some(why) = &s.not_runnable {
            eprintln!("{}: not run ({why})", s.name);
            outcomes.push(ScenarioOutcome { name: s.name.clone(), ran: 0, skipped: 0, not_run: Some(why.clone()) });
            continue;
        }
        let b = cfg.batch(s);
        eprintln!("{}: {} trials per source on seeds {}.. -> {}", s.name, b.trials, b.seed, b.out.display());
        let o = batch::run_batch(&b).map_err(|e| format!("scenario {}: {e}", s.name))?;
        outcomes.push(ScenarioOutcome { name: s.name.clone(), ran: o.ran, skipped: o.skipped, not_run: None });
    }
    let report = write_report(&cfg.suite, &cfg.out)?;
    Ok(BenchmarkOutcome { scenarios: outcomes, report })
}

/// Write `DIR/report.{md,csv,png,…}`: what was run where, the scenario table, then the full
/// batch report over every scenario.
pub fn write_report(suite: &Suite, dir: &Path) -> Result<Vec<PathBuf>, String> {
    let manifest = Manifest::read(dir)?
        .ok_or_else(|| format!("{}: no {} (not a benchmark results directory)", dir.display(), results::MANIFEST))?;
    let by_scenario = results::scenario_records(suite, dir)?;
    let all: Vec<&Record> = by_scenario.iter().flat_map(|(_, r)| r).collect();
    let summary = batch::summarize(all.iter().copied());
    let mut o = String::new();
    if manifest.is_dev() {
        writeln!(o, "# Benchmark `{}` — DEVELOPMENT SEEDS, NOT FOR REPORTING\n", suite.name).unwrap();
        o.push_str(
            "> **These are development seeds (tuning only).** Numbers here were tuned on and must not be cited; \
             the benchmark's results are its test seeds' (`sim benchmark` without `--dev`).\n\n",
        );
    } else {
        writeln!(o, "# Benchmark `{}`: test seeds\n", suite.name).unwrap();
    }
    if let Some(m) = manifest.max_trials {
        writeln!(
            o,
            "> **Smoke run:** at most {m} trials per scenario and grasp source (`--max-trials {m}`); \
             the suite asks for more. Not the benchmark.\n"
        )
        .unwrap();
    }
    writeln!(o, "| | |\n|---|---|").unwrap();
    let root = crate::assets::asset_root();
    let suite_file = suite.path.strip_prefix(&root).unwrap_or(&suite.path);
    writeln!(o, "| suite | `{}` ({}) |", suite_file.display(), suite.hash).unwrap();
    let range = if manifest.is_dev() { suite.development_seeds } else { suite.test_seeds };
    writeln!(o, "| seeds | {} ({range}) |", manifest.seeds).unwrap();
    writeln!(o, "| commit | {} |", machine::commit(&root)).unwrap();
    writeln!(o, "| sensor | {} |", sensors(&all).join(", ")).unwrap();
    writeln!(o, "| weights | {} |", weights(&all).join("; ")).unwrap();
    writeln!(o, "| machine | {} |", machine::cpu()).unwrap();
    for s in &suite.scenarios {
        let seeds = s.seeds(manifest.is_dev());
        let what = match (&s.not_runnable, by_scenario.iter().find(|(n, _)| *n == s.name)) {
            (Some(why), _) => format!("not run: {why}"),
            (None, Some((_, r))) => format!("{} trials on file (suite: {} per source, seeds {seeds})", r.len(), s.trials),
            (None, None) => "not run yet".into(),
        };
        writeln!(o, "| scenario `{}` | {} |", s.name, what).unwrap();
    }
    o.push_str("\n## Scenarios\n\n");
    o.push_str(&tables::scenario_table(&by_scenario));
    o.push_str("\n## Wall time\n\nEach trial timed alone; a worker (`--jobs J` runs J) runs one trial at a time.\n\n");
    o.push_str(&tables::wall_table(&by_scenario));
    o.push('\n');
    let paths = ReportPaths::with_prefix(&dir.join("report"));
    let sources: Vec<String> = by_scenario.iter().map(|(n, _)| results::scenario_file(dir, n).display().to_string()).collect();
    write_all_with(&summary, &sources, &paths, &o)
}

/// The sensors the sweeps record (sweeps before the field had exact depth).
fn sensors(records: &[&Record]) -> Vec<String> {
    let set: BTreeSet<String> = records
        .iter()
        .map(|r| {
            serde_json::to_value(&r.sweep)
                .ok()
                .and_then(|v| v.get("sensor").and_then(|s| s.as_str()).map(str::to_string))
                .unwrap_or_else(|| "ideal (exact depth)".into())
        })
        .collect();
    set.into_iter().collect()
}

/// `net: FILE@HASH` for every source of the sweeps.
fn weights(records: &[&Record]) -> Vec<String> {
    let set: BTreeSet<String> = records
        .iter()
        .flat_map(|r| r.sweep.grasp.iter().zip(&r.sweep.weights).map(|(g, w)| format!("{g}: {w}")))
        .collect();
    set.into_iter().collect()
}
