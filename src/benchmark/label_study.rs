//! What a net's labels change (issue 19): the same images labelled two ways — by the analytic
//! oracle and by physics-verified grasps (`sim dataset --verify`) — each net trained on each
//! labelling under one recipe and scored with the rectangle metric against each.
//! `scripts/reproduce-labels.sh` copies `benchmarks/studies/labels.json` as `study.json` into
//! its results directory beside `eval-object-NET-TRAIN-on-TEST.json` (as `sim eval --json`
//! writes them), `train-state-NET-TRAIN.json` and closed-loop results (`*.jsonl`); a
//! `<!-- table: DIR -->` block renders them.
use std::fmt::Write;
use std::path::Path;

use serde::Deserialize;

use super::papers::{read, training_line, Eval};

/// The file a results directory names its study in.
pub const STUDY_FILE: &str = "study.json";

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LabelStudy {
    pub title: String,
    /// The images, the recipe and what is held out, as one sentence.
    pub recipe: String,
    pub nets: Vec<String>,
    /// Label sets, by the name their files carry, each with what it is.
    pub labels: Vec<Labels>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Labels {
    pub name: String,
    pub what: String,
}

impl LabelStudy {
    /// The study a results directory names, if it names one.
    pub fn of(dir: &Path) -> Result<Option<LabelStudy>, String> {
        let path = dir.join(STUDY_FILE);
        if !path.exists() {
            return Ok(None);
        }
        let study: LabelStudy = read(&path)?;
        if study.labels.is_empty() || study.nets.is_empty() {
            return Err(format!("{}: `nets` and `labels` must each name at least one", path.display()));
        }
        Ok(Some(study))
    }
}

/// One row per (net, training labels), a column pair (accuracy, interval) per test labels; then
/// how long each trained, and the closed-loop table of the directory's results files.
pub fn table(dir: &Path, study: &LabelStudy) -> Result<String, String> {
    let mut o = format!("_`{}`: {}. {} Regenerate with `make tables`._\n\n", dir.display(), study.title, study.recipe);
    for l in &study.labels {
        writeln!(o, "- `{}` labels: {}", l.name, l.what).unwrap();
    }
    o.push_str("\n| net | trained on |");
    for l in &study.labels {
        write!(o, " object-wise, `{}` labels | 95 % CI |", l.name).unwrap();
    }
    writeln!(o, "\n|---|---|{}", "---|---|".repeat(study.labels.len())).unwrap();
    let mut training = String::new();
    for net in &study.nets {
        for train in &study.labels {
            write!(o, "| `{net}` | `{}` |", train.name).unwrap();
            for test in &study.labels {
                let path = dir.join(format!("eval-object-{net}-{}-on-{}.json", train.name, test.name));
                let (rate, ci) = if path.exists() { read::<Eval>(&path)?.overall.shown() } else { ("not run".into(), "—".into()) };
                write!(o, " {rate} | {ci} |").unwrap();
            }
            o.push('\n');
            let state = dir.join(format!("train-state-{net}-{}.json", train.name));
            if state.exists() {
                training.push_str(&training_line(&state, &format!(" `{net}` on `{}` labels", train.name))?);
            }
        }
    }
    o.push_str(&training);
    let groups = super::tables::groups(&super::tables::jsonl_in(dir)?)?;
    if !groups.is_empty() {
        o.push_str("\nClosed loop (each row group a results file of this directory, by its name):\n\n");
        o.push_str(&super::tables::scenario_table(&groups));
    }
    Ok(o)
}
