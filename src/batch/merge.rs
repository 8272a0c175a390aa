//! `sim merge`: combine the shards of one sweep into one results file, refusing lines of
//! different sweeps and trials that appear in more than one shard.
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::jsonl::{self, Line};
use super::sweep::Sweep;

#[derive(Debug)]
pub struct Merged {
    pub sweep: Sweep,
    /// Trials written.
    pub trials: usize,
    /// Trials of the sweep in none of the inputs.
    pub missing: usize,
}

/// Merge `inputs` into `out` (sorted by trial index, each line as its shard wrote it).
pub fn merge(inputs: &[PathBuf], out: &Path) -> Result<Merged, String> {
    if inputs.is_empty() {
        return Err("merge: no input files".into());
    }
    let mut sweep: Option<(Sweep, PathBuf)> = None;
    let mut by_trial: BTreeMap<usize, (Line, PathBuf)> = BTreeMap::new();
    for path in inputs {
        let contents = jsonl::read(path, sweep.as_ref().map(|(s, _)| s))?;
        if let Some(n) = contents.half_written {
            return Err(format!("{}:{n}: half-written line (finish that shard by rerunning it with the same --out)", path.display()));
        }
        for line in contents.lines {
            if sweep.is_none() {
                sweep = Some((line.record.sweep.clone(), path.clone()));
            }
            let (s, first) = sweep.as_ref().unwrap();
            if *s != line.record.sweep {
                let diff = s.difference(&line.record.sweep).unwrap_or_default();
                return Err(format!("{}:{}: line from another sweep than {} ({diff})", path.display(), line.line_no, first.display()));
            }
            if let Some((prev, prev_path)) = by_trial.get(&line.record.trial) {
                return Err(format!(
                    "{}:{}: trial {} is also in {}:{} (overlapping shards)",
                    path.display(),
                    line.line_no,
                    line.record.trial,
                    prev_path.display(),
                    prev.line_no
                ));
            }
            by_trial.insert(line.record.trial, (line, path.clone()));
        }
    }
    let Some((sweep, _)) = sweep else {
        return Err(format!("merge: no results in {}", inputs.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", ")));
    };
    let mut text = String::new();
    for (line, _) in by_trial.values() {
        text.push_str(&line.text);
        text.push('\n');
    }
    // Written beside the target and renamed, so `--out` may also be one of the inputs.
    let tmp = out.with_extension("merge-tmp");
    crate::files::write(&tmp, text).map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, out).map_err(|e| format!("{}: {e}", out.display()))?;
    Ok(Merged { trials: by_trial.len(), missing: sweep.len() - by_trial.len(), sweep })
}
