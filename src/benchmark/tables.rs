//! Tables made from committed results, and the blocks of the README and docs that hold them:
//! `<!-- table: PATH… -->` … `<!-- /table -->`, where the lines between the markers are
//! exactly what `sim report --markdown-table PATH…` prints. `sim tables` rewrites them,
//! `sim tables --check` (and tests/report_tables.rs) says which are stale. A directory that
//! names a paper (`papers.rs`) renders as that paper's table, one that names the label study
//! (`label_study.rs`) as its table.
use std::fmt::Write;
use std::path::{Path, PathBuf};

use super::results::{self, Manifest};
use super::results::scenario_records;
use super::suite::Suite;
use crate::batch::jsonl::Record;
use crate::batch::summary::{summarize, show_percentiles};

pub const OPEN: &str = "<!-- table:";
pub const CLOSE: &str = "<!-- /table -->";

/// One row per grasp source (and setting) per scenario: success per attempt with its Wilson
/// 95% interval, clutter clearance, failures by reason, the grasp source's p50 / p95 / max.
pub fn scenario_table(by_scenario: &[(String, Vec<Record>)]) -> String {
    let mut o = String::from(
        "| scenario | grasp source | success | 95 % CI | clearance | failures | grasp source ms, p50 / p95 / max |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for (name, records) in by_scenario {
        let s = summarize(records);
        for (key, reasons) in &s.failures {
            let success = s.success.iter().find(|r| &r.key == key && r.tool_type == "all");
            let (rate, ci) = match success {
                Some(r) => (
                    format!("{}/{} ({:.1} %)", r.rate.k, r.rate.n, 100.0 * r.rate.rate),
                    format!("[{:.3}, {:.3}]", r.rate.lo, r.rate.hi),
                ),
                None => ("—".into(), "—".into()),
            };
            let clearance = s.clutter.iter().find(|c| &c.key == key).map_or("—".to_string(), |c| {
                let (k, n, rate) = (c.clearance.k, c.clearance.n, 100.0 * c.clearance.rate);
                format!("{k}/{n} ({rate:.1} %), {:.2} attempts per tool", c.attempts_per_object)
            });
            let failures: Vec<String> = reasons.iter().map(|(r, n)| format!("{r} {n}")).collect();
            let failures = if failures.is_empty() { "none".to_string() } else { failures.join(", ") };
            let latency = s.timing.iter().find(|t| &t.key == key).map_or("-".to_string(), |t| show_percentiles(t.source));
            writeln!(o, "| {name} | {} | {rate} | {ci} | {clearance} | {failures} | {latency} |", s.label(key)).unwrap();
        }
    }
    o
}

/// Per scenario and grasp source: trials, their summed wall time, and the rate one worker
/// runs them at (`--jobs J` runs J workers; a trial is single-threaded).
pub fn wall_table(by_scenario: &[(String, Vec<Record>)]) -> String {
    let mut o = String::from(
        "| scenario | grasp source | trials | wall time, worker-hours | s per trial | trials per hour per worker |\n\
         |---|---|---|---|---|---|\n",
    );
    for (name, records) in by_scenario {
        let mut sources: Vec<&str> = records.iter().map(|r| r.grasp.as_str()).collect();
        sources.sort();
        sources.dedup();
        for g in sources {
            let (n, s) = records.iter().filter(|r| r.grasp == g).fold((0usize, 0.0f64), |(n, s), r| (n + 1, s + r.wall_s));
            let per = s / n.max(1) as f64;
            let rate = if per > 0.0 { format!("{:.0}", 3600.0 / per) } else { "—".into() };
            writeln!(o, "| {name} | {g} | {n} | {:.2} | {per:.1} | {rate} |", s / 3600.0).unwrap();
        }
    }
    o
}

/// What goes between a block's markers for `paths`: a benchmark results directory (its
/// scenarios in suite order), or results files and directories of them (each file a row group
/// named by its stem).
pub fn block(paths: &[PathBuf]) -> Result<String, String> {
    if paths.is_empty() {
        return Err("no results given for the table".into());
    }
    let shown = |p: &Path| format!("`{}`", p.display());
    if let [dir] = paths {
        if let Some(paper) = super::papers::Paper::of(dir)? {
            return super::papers::table(dir, &paper);
        }
        if let Some(study) = super::label_study::LabelStudy::of(dir)? {
            return super::label_study::table(dir, &study);
        }
        if let Some(m) = Manifest::read(dir)? {
            let suite = Suite::find(&m.suite).map_err(|e| format!("{}: {e}", dir.join(results::MANIFEST).display()))?;
            let by_scenario = scenario_records(&suite, dir)?;
            let mut o = format!("_{}: suite `{}`, {} seeds", shown(dir), suite.name, m.seeds);
            if m.is_dev() {
                o.push_str(" (DEVELOPMENT: tuning only, not for reporting)");
            }
            if let Some(n) = m.max_trials {
                write!(o, "; smoke run, at most {n} trials per scenario and source").unwrap();
            }
            o.push_str(". Regenerate with `make tables`._\n\n");
            o.push_str(&scenario_table(&by_scenario));
            o.push_str("\nWall time (each trial timed alone; a worker runs one trial at a time):\n\n");
            o.push_str(&wall_table(&by_scenario));
            return Ok(o);
        }
    }
    if paths.len() > 1 {
        let studies: Vec<Option<super::label_study::LabelStudy>> =
            paths.iter().map(|p| super::label_study::LabelStudy::of(p)).collect::<Result<_, _>>()?;
        if studies.iter().all(Option::is_some) {
            let dirs: Vec<&Path> = paths.iter().map(PathBuf::as_path).collect();
            return super::label_study::runs_table(&dirs, &studies.into_iter().flatten().collect::<Vec<_>>());
        }
        if studies.iter().any(Option::is_some) {
            let names: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
            return Err(format!("{}: a table of several label-study runs takes only label-study directories", names.join(", ")));
        }
    }
    let mut files = Vec::new();
    for p in paths {
        if p.is_dir() {
            files.extend(jsonl_in(p)?);
        } else {
            files.push(p.clone());
        }
    }
    let names: Vec<String> = paths.iter().map(|p| shown(p)).collect();
    Ok(format!("_From {}. Regenerate with `make tables`._\n\n{}", names.join(", "), scenario_table(&groups(&files)?)))
}

/// The results files in `dir`, sorted.
pub fn jsonl_in(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|f| f.extension().is_some_and(|x| x == "jsonl"))
        .collect();
    files.sort();
    Ok(files)
}

/// Each file's records, as a row group named by the file's stem.
pub fn groups(files: &[PathBuf]) -> Result<Vec<(String, Vec<Record>)>, String> {
    files
        .iter()
        .map(|f| Ok((f.file_stem().map_or(String::new(), |s| s.to_string_lossy().into_owned()), results::records(f)?)))
        .collect()
}

/// A table block in a document.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Block {
    /// Line number of the opening marker.
    pub line: usize,
    /// The marker's paths, as written.
    pub args: String,
    /// Whether the text between the markers differs from what the results give.
    pub stale: bool,
}

/// Regenerate every block of `doc` (paths relative to the current directory); with `write`,
/// rewrite the stale ones in place.
pub fn refresh(doc: &Path, write: bool) -> Result<Vec<Block>, String> {
    let name = doc.display();
    let text = std::fs::read_to_string(doc).map_err(|e| format!("{name}: {e}"))?;
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let mut out = String::with_capacity(text.len());
    let mut blocks = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i];
        out.push_str(line);
        let t = line.trim();
        if let Some(rest) = t.strip_prefix(OPEN) {
            let args = rest
                .strip_suffix("-->")
                .ok_or_else(|| format!("{name}:{}: table marker without a closing `-->`", i + 1))?
                .trim()
                .to_string();
            let end = (i + 1..lines.len())
                .find(|&j| lines[j].trim() == CLOSE)
                .ok_or_else(|| format!("{name}:{}: `{OPEN} {args} -->` without `{CLOSE}`", i + 1))?;
            let paths: Vec<PathBuf> = args.split_whitespace().map(PathBuf::from).collect();
            let new = block(&paths).map_err(|e| format!("{name}:{}: {e}", i + 1))?;
            let old: String = lines[i + 1..end].concat();
            blocks.push(Block { line: i + 1, args, stale: old != new });
            out.push_str(&new);
            out.push_str(lines[end]);
            i = end + 1;
            continue;
        }
        i += 1;
    }
    if write && blocks.iter().any(|b| b.stale) {
        std::fs::write(doc, out).map_err(|e| format!("{name}: {e}"))?;
    }
    Ok(blocks)
}
