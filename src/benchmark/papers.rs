//! A paper's own numbers beside ours. `benchmarks/papers/NNN.json` holds what a paper reports;
//! its reproduce script (`scripts/reproduce-NNN.sh`) copies it as `paper.json` into a results
//! directory with its outputs — rectangle-metric evaluations (`eval-image.json`,
//! `eval-object.json`, as `sim eval --json` writes them; `eval-SPLIT-NET.json` where the paper
//! compares several nets), the training's progress (`train-state.json`, or
//! `train-state-NET.json`) and closed-loop results (`*.jsonl`) — and a `<!-- table: DIR -->`
//! block on that directory renders them as one table.
use std::fmt::Write;
use std::path::Path;

use serde::Deserialize;

use crate::batch::summary::Rate;

/// The file a results directory names its paper in.
pub const PAPER_FILE: &str = "paper.json";

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Paper {
    /// Its number under `../shared/papers/`.
    pub paper: String,
    pub title: String,
    /// The registered net that reproduces it.
    pub net: String,
    /// What the paper measured on.
    pub data: String,
    /// What we measure on.
    pub ours: String,
    /// Its rectangle-metric accuracies, by split, beside ours (`eval-SPLIT.json`).
    #[serde(default)]
    pub rectangle: Vec<Published>,
    /// Other numbers it reports, as it states them.
    #[serde(default)]
    pub facts: Vec<Fact>,
    /// Committed results files (paths from the checkout's root) whose rows join the closed-loop
    /// table: what the reproduction compares with.
    #[serde(default)]
    pub compare: Vec<String>,
    /// Whether the table breaks object-wise accuracy down by tool type, a column per net.
    #[serde(default = "yes")]
    pub by_tool_type: bool,
}

fn yes() -> bool {
    true
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fact {
    pub measure: String,
    pub paper: String,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Published {
    /// The net it is for, where the paper compares several (its files are `eval-SPLIT-NET.json`).
    #[serde(default)]
    pub net: Option<String>,
    /// `image` (image-wise) or `object` (object-wise).
    pub split: String,
    /// None where the paper has no figure for a variant we train beside its own.
    #[serde(default)]
    pub accuracy: Option<f64>,
}

impl Published {
    fn eval_file(&self) -> String {
        match &self.net {
            Some(net) => format!("eval-{}-{net}.json", self.split),
            None => format!("eval-{}.json", self.split),
        }
    }
}

/// What `sim eval --json` writes, as far as the tables read it.
#[derive(Deserialize)]
pub(super) struct Eval {
    pub overall: Score,
    #[serde(default)]
    pub per_kind: std::collections::BTreeMap<String, Score>,
}

#[derive(Deserialize)]
pub(super) struct Score {
    pub images: usize,
    pub correct: usize,
}

impl Score {
    /// `k/n (p %)` and its Wilson 95 % interval.
    pub fn shown(&self) -> (String, String) {
        let r = Rate::new(self.correct, self.images);
        (format!("{}/{} ({:.1} %)", r.k, r.n, 100.0 * r.rate), format!("[{:.3}, {:.3}]", r.lo, r.hi))
    }
}

pub(super) fn read<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

impl Paper {
    /// The paper a results directory names, if it names one.
    pub fn of(dir: &Path) -> Result<Option<Paper>, String> {
        let path = dir.join(PAPER_FILE);
        if !path.exists() {
            return Ok(None);
        }
        read(&path).map(Some)
    }
}

/// Object-wise accuracy by tool type, a column per net that has its `eval-object-NET.json`.
fn per_kind_table(dir: &Path, paper: &Paper) -> Result<String, String> {
    let mut evals = Vec::new();
    for p in paper.rectangle.iter().filter(|p| p.split == "object") {
        let (Some(net), path) = (&p.net, dir.join(p.eval_file())) else { continue };
        if path.exists() {
            evals.push((net.as_str(), read::<Eval>(&path)?));
        }
    }
    if evals.is_empty() {
        return Ok(String::new());
    }
    let mut kinds: Vec<&String> = evals.iter().flat_map(|(_, e)| e.per_kind.keys()).collect();
    kinds.sort();
    kinds.dedup();
    let mut o = String::from("\nObject-wise, by tool type (images, then accuracy per net):\n\n| tool type | images |");
    for (net, _) in &evals {
        write!(o, " `{net}` |").unwrap();
    }
    writeln!(o, "\n|---|---|{}", "---|".repeat(evals.len())).unwrap();
    for kind in kinds {
        let images = evals.iter().filter_map(|(_, e)| e.per_kind.get(kind)).map(|s| s.images).max().unwrap_or(0);
        write!(o, "| {kind} | {images} |").unwrap();
        for (_, e) in &evals {
            match e.per_kind.get(kind) {
                Some(s) if s.images > 0 => write!(o, " {:.1} % |", 100.0 * s.correct as f64 / s.images as f64).unwrap(),
                _ => o.push_str(" — |"),
            }
        }
        o.push('\n');
    }
    Ok(o)
}

/// `Training WHOSE: E epochs, S steps, T s (R samples/s); weights of epoch B (validation V %).`,
/// from a checkpoint's `state.json`, on a line of its own after a blank one.
pub(super) fn training_line(state: &Path, whose: &str) -> Result<String, String> {
    let s: crate::training::checkpoint::State = read(state)?;
    let seconds: f64 = s.history.iter().map(|e| e.seconds).sum();
    let samples: f64 = s.history.iter().map(|e| e.samples_per_s * e.seconds).sum();
    let best = s.best.map_or(String::new(), |(e, v)| format!("; weights of epoch {e} (validation {:.1} %)", 100.0 * v));
    Ok(format!(
        "\nTraining{whose}: {} epochs, {} steps, {:.0} s ({:.1} samples/s){best}.\n",
        s.epochs_done,
        s.steps,
        seconds,
        samples / seconds.max(1e-9)
    ))
}

/// The block for a paper's results directory: its rectangle-metric numbers beside ours (with
/// Wilson 95 % intervals), how long ours trained, then the closed-loop table of its results.
pub fn table(dir: &Path, paper: &Paper) -> Result<String, String> {
    let shown = format!("`{}`", dir.display());
    let mut o = format!(
        "_{shown}: paper {} ({}), `{}`. Paper: {}. Ours: {}. Regenerate with `make tables`._\n\n",
        paper.paper, paper.title, paper.net, paper.data, paper.ours
    );
    if !paper.facts.is_empty() {
        o.push_str("| the paper reports | |\n|---|---|\n");
        for f in &paper.facts {
            writeln!(o, "| {} | {} |", f.measure, f.paper).unwrap();
        }
    }
    let by_net = paper.rectangle.iter().any(|p| p.net.is_some());
    if !paper.rectangle.is_empty() {
        if !paper.facts.is_empty() {
            o.push('\n');
        }
        o.push_str(if by_net { "| net | rectangle metric | paper | graspsim | 95 % CI |\n|---|---|---|---|---|\n" } else { "| rectangle metric | paper | graspsim | 95 % CI |\n|---|---|---|---|\n" });
    }
    for p in &paper.rectangle {
        let path = dir.join(p.eval_file());
        let ours = if path.exists() {
            read::<Eval>(&path)?.overall.shown()
        } else {
            ("not run".into(), "—".into())
        };
        let net = p.net.as_ref().map_or(String::new(), |n| format!("| `{n}` "));
        let published = p.accuracy.map_or("—".into(), |a| format!("{:.1} %", 100.0 * a));
        writeln!(o, "{net}| {}-wise | {published} | {} | {} |", p.split, ours.0, ours.1).unwrap();
    }
    if by_net && paper.by_tool_type {
        o.push_str(&per_kind_table(dir, paper)?);
    }
    let mut nets: Vec<Option<&str>> = vec![None];
    for p in &paper.rectangle {
        if let Some(n) = p.net.as_deref().filter(|n| !nets.contains(&Some(*n))) {
            nets.push(Some(n));
        }
    }
    for net in nets {
        let state = dir.join(net.map_or("train-state.json".into(), |n| format!("train-state-{n}.json")));
        if state.exists() {
            o.push_str(&training_line(&state, &net.map_or(String::new(), |n| format!(" `{n}`")))?);
        }
    }
    let mut groups = super::tables::groups(&super::tables::jsonl_in(dir)?)?;
    for c in &paper.compare {
        let name = c.strip_suffix(".jsonl").unwrap_or(c);
        groups.push((format!("`{name}`"), super::results::records(Path::new(c))?));
    }
    if !groups.is_empty() {
        o.push_str("\nClosed loop (each row group a results file: this directory's by their names, then those it compares with):\n\n");
        o.push_str(&super::tables::scenario_table(&groups));
    }
    for (name, records) in &groups {
        if let Some(grid) = super::grid::graded_grid(name, records) {
            o.push_str(&grid);
        }
    }
    Ok(o)
}
