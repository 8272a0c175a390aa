//! What a net's labels change (issue 19): the same images labelled two ways — by the analytic
//! oracle and by physics-verified grasps (`sim dataset --verify`) — each net trained on each
//! labelling under one recipe and scored with the rectangle metric against each.
//! `scripts/reproduce-labels.sh` copies `benchmarks/studies/labels.json` as `study.json` into
//! its results directory beside `eval-object-NET-TRAIN-on-TEST.json` (as `sim eval --json`
//! writes them), `train-state-NET-TRAIN.json` and closed-loop results (`*.jsonl`); a
//! `<!-- table: DIR -->` block renders them; a block naming several such directories
//! (`<!-- table: DIR DIR… -->`, runs of the study under different settings or seeds) renders one
//! row per run and net instead (`runs_table`).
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

/// One row per (directory, net, training labels): the run's settings as its checkpoint
/// recorded them (seed, width weight, weight average, schedule), the epoch it kept, its
/// development score (`eval-dev-NET-TRAIN.json`: image-wise, the training set's held-out images)
/// and its object-wise scores on each labelling of the test set, with how many of its misses on
/// those were right but for the opening; a further row per run for each set of test-time views
/// it was also scored with (`eval-…-dihedral.json`, `sim eval --views dihedral`). Scores on
/// other test sets (`eval-object-NET-TRAIN-on-TEST-SET[-VIEWS].json`, as
/// `scripts/rescore-labels.sh` names them with `TAG=-SET`) get a column pair each, per labelling,
/// where any of the runs has one.
pub fn runs_table(dirs: &[&Path], studies: &[LabelStudy]) -> Result<String, String> {
    let first = &studies[0];
    let mut labels: Vec<&Labels> = Vec::new();
    for l in studies.iter().flat_map(|s| &s.labels) {
        if !labels.iter().any(|k| k.name == l.name) {
            labels.push(l);
        }
    }
    let names: Vec<String> = dirs.iter().map(|d| format!("`{}`", d.display())).collect();
    let mut o = format!(
        "_Runs of {}, one row per results directory and net ({}). {} A run's settings are its checkpoint's. Regenerate with `make tables`._\n\n",
        first.title,
        names.join(", "),
        first.recipe
    );
    o.push_str("| run | net | trained on | seed | width weight | weight average | epochs, kept | test-time views | development, image-wise |");
    for l in &labels {
        write!(o, " object-wise, `{}` labels | 95 % CI | of its misses, right but for the opening |", l.name).unwrap();
    }
    let others = other_sets(dirs, studies, &labels)?;
    for (set, l) in &others {
        write!(o, " set `{set}`, `{}` labels | 95 % CI |", l.name).unwrap();
    }
    writeln!(o, "\n|---|---|---|---|---|---|---|---|---|{}{}", "---|---|---|".repeat(labels.len()), "---|---|".repeat(others.len())).unwrap();
    for (dir, study) in dirs.iter().zip(studies) {
        let run = dir.file_name().map_or_else(|| dir.display().to_string(), |n| n.to_string_lossy().into_owned());
        for net in &study.nets {
            for train in &study.labels {
                let state = dir.join(format!("train-state-{net}-{}.json", train.name));
                if !state.exists() {
                    continue;
                }
                let s: crate::training::checkpoint::State = read(&state)?;
                let f = &s.fingerprint;
                let seed = f["seed"].as_u64().map_or("—".into(), |v| v.to_string());
                let width = f["width_weight"].as_f64().unwrap_or(1.0);
                let width = if f["width_pixels"] == "grasps" { format!("{width}, grasp pixels") } else { width.to_string() };
                let ema = f["ema"].as_f64().map_or("none".into(), |d| format!("EMA {d}"));
                let schedule = f["schedule"]["kind"].as_str().map_or(String::new(), |k| format!(", {k}"));
                let kept = s.best.map_or("last".into(), |(e, _)| e.to_string());
                for (views, tail) in VIEWS {
                    let dev_path = dir.join(format!("eval-dev-{net}-{}{tail}.json", train.name));
                    let test_path = |test: &Labels| dir.join(format!("eval-object-{net}-{}-on-{}{tail}.json", train.name, test.name));
                    if !tail.is_empty() && !dev_path.exists() && !labels.iter().any(|&t| test_path(t).exists()) {
                        continue;
                    }
                    let dev = if dev_path.exists() { read::<Eval>(&dev_path)?.overall.shown().0 } else { "not run".into() };
                    write!(o, "| {run} | `{net}` | `{}` | {seed} | {width} | {ema} | {}{schedule}, {kept} | {views} | {dev} |", train.name, s.epochs_done).unwrap();
                    for test in &labels {
                        let path = test_path(test);
                        if path.exists() {
                        let e: Misses = read(&path)?;
                        let (rate, ci) = read::<Eval>(&path)?.overall.shown();
                        let width_only = if e.misses.iter().all(|m| m.width_only.is_some()) {
                            format!("{} of {}", e.misses.iter().filter(|m| m.width_only == Some(true)).count(), e.misses.len())
                        } else {
                            "not recorded".into()
                        };
                        write!(o, " {rate} | {ci} | {width_only} |").unwrap();
                        } else {
                            o.push_str(" not run | — | — |");
                        }
                    }
                    for (set, test) in &others {
                        let path = dir.join(format!("eval-object-{net}-{}-on-{}-{set}{tail}.json", train.name, test.name));
                        let (rate, ci) = if path.exists() { read::<Eval>(&path)?.overall.shown() } else { ("not run".into(), "—".into()) };
                        write!(o, " {rate} | {ci} |").unwrap();
                    }
                    o.push('\n');
                }
            }
        }
    }
    Ok(o)
}

/// The test sets other than the standard one that any run was scored on, each with a labelling
/// it was scored against, in name order: read off the names of the runs' score files.
fn other_sets<'a>(dirs: &[&Path], studies: &[LabelStudy], labels: &[&'a Labels]) -> Result<Vec<(String, &'a Labels)>, String> {
    let mut found: Vec<(String, usize)> = Vec::new();
    for (dir, study) in dirs.iter().zip(studies) {
        // Every score file name this run's nets and labellings can give, up to the set's name.
        let prefixes: Vec<(String, usize)> = study
            .nets
            .iter()
            .flat_map(|net| study.labels.iter().map(move |train| format!("eval-object-{net}-{}-on-", train.name)))
            .flat_map(|run| labels.iter().enumerate().map(move |(i, test)| (format!("{run}{}-", test.name), i)))
            .collect();
        let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        for entry in entries {
            let name = entry.map_err(|e| format!("{}: {e}", dir.display()))?.file_name().to_string_lossy().into_owned();
            let Some(stem) = name.strip_suffix(".json") else { continue };
            let stem = VIEWS.iter().filter(|(_, t)| !t.is_empty()).find_map(|(_, t)| stem.strip_suffix(t)).unwrap_or(stem);
            for (prefix, i) in &prefixes {
                match stem.strip_prefix(prefix.as_str()) {
                    Some(set) if !set.is_empty() && !found.iter().any(|(s, j)| s == set && j == i) => found.push((set.to_string(), *i)),
                    _ => {}
                }
            }
        }
    }
    found.sort();
    Ok(found.into_iter().map(|(set, i)| (set, labels[i])).collect())
}

/// The test-time views a runs table shows (`sim eval --views`) and its files' name endings; a
/// row for views other than one only where a score with them exists.
const VIEWS: [(&str, &str); 3] = [("1", ""), ("4 (flips)", "-flips"), ("8 (dihedral)", "-dihedral")];

/// The misses of a `sim eval --json` file, as far as the runs table reads them (files written
/// before `width_only` existed lack it).
#[derive(Deserialize)]
struct Misses {
    misses: Vec<MissFlags>,
}

#[derive(Deserialize)]
struct MissFlags {
    width_only: Option<bool>,
}
