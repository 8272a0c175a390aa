//! A benchmark's results directory: `benchmark.json` (which suite, which seeds, any trial
//! cap) and one JSONL per scenario, `SCENARIO.jsonl`, as `sim batch` writes them.
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::batch::jsonl::{self, Record};

pub const MANIFEST: &str = "benchmark.json";

/// What a results directory holds: results of this suite, on these seeds, with this cap.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    pub suite: String,
    /// `test` or `development`.
    pub seeds: String,
    /// Trials per scenario and source were capped at this (a smoke run), or not.
    pub max_trials: Option<usize>,
}

impl Manifest {
    pub fn seeds_word(dev: bool) -> &'static str {
        if dev {
            "development"
        } else {
            "test"
        }
    }

    pub fn is_dev(&self) -> bool {
        self.seeds == "development"
    }

    pub fn read(dir: &Path) -> Result<Option<Manifest>, String> {
        let path = dir.join(MANIFEST);
        if !path.exists() {
            return Ok(None);
        }
        let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let m: Manifest = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        if !["test", "development"].contains(&m.seeds.as_str()) {
            return Err(format!("{}: `seeds` '{}' is neither 'test' nor 'development'", path.display(), m.seeds));
        }
        Ok(Some(m))
    }

    /// Refuse a directory holding another suite's results, other seeds or another cap.
    pub fn check_same(&self, found: &Manifest, dir: &Path) -> Result<(), String> {
        let path = dir.join(MANIFEST);
        if found.suite != self.suite {
            return Err(format!(
                "{}: `suite` is '{}', not '{}': a results directory of another suite (pass another --out)",
                path.display(),
                found.suite,
                self.suite
            ));
        }
        if found.seeds != self.seeds {
            return Err(format!(
                "{}: `seeds` is '{}', this run uses {} seeds (development and test results never share a directory)",
                path.display(),
                found.seeds,
                self.seeds
            ));
        }
        if found.max_trials != self.max_trials {
            let show = |m: Option<usize>| m.map_or("none".to_string(), |n| n.to_string());
            return Err(format!(
                "{}: `max_trials` is {}, this run has {} (pass another --out)",
                path.display(),
                show(found.max_trials),
                show(self.max_trials)
            ));
        }
        Ok(())
    }

    pub fn write(&self, dir: &Path) -> Result<(), String> {
        let path = dir.join(MANIFEST);
        let text = serde_json::to_string_pretty(self).map_err(|e| e.to_string())? + "\n";
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))
    }
}

pub fn scenario_file(dir: &Path, scenario: &str) -> PathBuf {
    dir.join(format!("{scenario}.jsonl"))
}

/// The records of a results file; a half-written last line is left out.
pub fn records(path: &Path) -> Result<Vec<Record>, String> {
    Ok(jsonl::read(path, None)?.lines.into_iter().map(|l| l.record).collect())
}

/// The scenarios' records found in `dir`, in suite order.
pub fn scenario_records(suite: &super::suite::Suite, dir: &Path) -> Result<Vec<(String, Vec<Record>)>, String> {
    let mut out = Vec::new();
    for s in &suite.scenarios {
        let path = scenario_file(dir, &s.name);
        if path.exists() {
            out.push((s.name.clone(), records(&path)?));
        }
    }
    Ok(out)
}
