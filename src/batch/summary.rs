//! The summary of finished trials: success rates with Wilson 95% intervals per net × scene ×
//! split × tool type, clutter clearance, failure reasons and control-step timing.
use std::collections::BTreeMap;
use std::fmt::Write;

use super::jsonl::{AttemptRecord, Record};
use crate::trial::latency::{Latency, Percentiles};

/// z for a two-sided 95% interval.
pub const Z95: f64 = 1.959_963_984_540_054;

/// Wilson score interval for `k` successes in `n` trials at normal quantile `z`; (0, 1) for n = 0.
pub fn wilson(k: usize, n: usize, z: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = z * z;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denom;
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// A proportion with its Wilson 95% interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rate {
    pub k: usize,
    pub n: usize,
    pub rate: f64,
    pub lo: f64,
    pub hi: f64,
}

impl Rate {
    pub fn new(k: usize, n: usize) -> Rate {
        let (lo, hi) = wilson(k, n, Z95);
        Rate { k, n, rate: if n == 0 { 0.0 } else { k as f64 / n as f64 }, lo, hi }
    }
}

/// What a summary row is about: the grasp source, scene and split, and every other setting of
/// its sweep that changes what a trial does. Rows of different experiments never merge.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Key {
    pub net: String,
    pub scene: String,
    pub split: String,
    /// `(field, value)` by field: the sweep's fields except those that only enumerate trials
    /// or name the sources, plus this source's weights.
    pub settings: Vec<(String, String)>,
}

impl Key {
    pub fn setting(&self, field: &str) -> Option<&str> {
        self.settings.iter().find(|(f, _)| f == field).map(|(_, v)| v.as_str())
    }
}

/// Sweep fields that are not settings of the experiment: they enumerate its trials (seeds,
/// counts, the list of sources and their weights, the format), or are columns of their own.
const NOT_SETTINGS: [&str; 7] = ["version", "seed", "trials", "grasp", "weights", "scene", "split"];

/// A sweep field's value as a label shows it.
fn show(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

fn key_of(r: &Record, default_objects: &mut BTreeMap<String, Option<usize>>) -> Key {
    let mut settings: BTreeMap<String, String> = BTreeMap::new();
    if let Ok(serde_json::Value::Object(fields)) = serde_json::to_value(&r.sweep) {
        for (f, v) in &fields {
            if !NOT_SETTINGS.contains(&f.as_str()) && !v.is_null() {
                settings.insert(f.clone(), show(v));
            }
        }
    }
    // No `objects` means the scene's default count: the same experiment as naming it.
    if !settings.contains_key("objects") {
        let d = default_objects
            .entry(r.sweep.scene.clone())
            .or_insert_with(|| crate::scenes::config(&r.sweep.scene).ok().map(|c| c.objects.default));
        if let Some(n) = d {
            settings.insert("objects".into(), n.to_string());
        }
    }
    let weights = r.sweep.grasp.iter().position(|g| *g == r.grasp).and_then(|i| r.sweep.weights.get(i)).cloned();
    settings.insert("weights".into(), weights.or_else(|| r.weights.clone()).unwrap_or_else(|| "none".into()));
    Key {
        net: r.grasp.clone(),
        scene: r.scene.clone(),
        split: r.split.clone().unwrap_or_else(|| r.sweep.split.to_string()),
        settings: settings.into_iter().collect(),
    }
}

/// Success of grasp attempts on one tool type (`all`: every type).
#[derive(Debug, Clone, PartialEq)]
pub struct SuccessRow {
    pub key: Key,
    pub tool_type: String,
    pub rate: Rate,
}

/// The row of clutter attempts that found no grasp and so aimed at no tool: not a tool type.
pub const NO_TARGET: &str = "(no target)";

#[derive(Debug, Clone, PartialEq)]
pub struct ClutterRow {
    pub key: Key,
    pub trials: usize,
    /// Tools cleared out of tools on the table at the start.
    pub clearance: Rate,
    pub attempts: usize,
    pub attempts_per_object: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct TimingRow {
    pub key: Key,
    pub control_steps: usize,
    pub render_ms: f64,
    pub grasp_source_ms: f64,
    pub control_ms: f64,
    pub physics_ms: f64,
    /// Distribution of the approach steps (sense, perceive, act, physics), from the
    /// attempts' histograms; None when the results predate them.
    pub step: Option<Percentiles>,
    /// Distribution of the grasp source's time on the steps that ran it.
    pub source: Option<Percentiles>,
    /// Distribution of each stage of a step (`latency::STAGES`); None where not recorded.
    pub stages: [Option<Percentiles>; 5],
}

impl TimingRow {
    pub fn total_ms(&self) -> f64 {
        self.render_ms + self.grasp_source_ms + self.control_ms + self.physics_ms
    }
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct Summary {
    pub trials: usize,
    pub errors: usize,
    pub success: Vec<SuccessRow>,
    pub clutter: Vec<ClutterRow>,
    /// Per key: failure reason → count (`error` for trials that could not run; `unreachable`
    /// split by cause where the results record it).
    pub failures: BTreeMap<Key, BTreeMap<String, usize>>,
    pub timing: Vec<TimingRow>,
    /// Settings that tell apart rows otherwise alike (same scene; for weights, same net too),
    /// shown in labels.
    pub shown: Vec<String>,
}

/// The failure as the summary counts it.
fn failure_reason(a: &AttemptRecord) -> String {
    let reason = a.reason.clone().unwrap_or_else(|| "unknown".into());
    match &a.cause {
        Some(c) => format!("{reason}: {c}"),
        None => reason,
    }
}

/// Per-attempt success by tool type; attempts are the unit (in `single`, one per trial).
pub fn summarize<'a>(records: impl IntoIterator<Item = &'a Record>) -> Summary {
    let mut s = Summary::default();
    let mut by_type: BTreeMap<(Key, String), (usize, usize)> = BTreeMap::new();
    let mut clutter: BTreeMap<Key, (usize, usize, usize, usize)> = BTreeMap::new();
    let mut timing: BTreeMap<Key, ([f64; 5], Latency)> = BTreeMap::new();
    let mut default_objects = BTreeMap::new();
    let mut piles: BTreeMap<String, bool> = BTreeMap::new();
    for r in records {
        let pile = *piles.entry(r.scene.clone()).or_insert_with(|| crate::scenes::takes_objects(&r.scene));
        s.trials += 1;
        let k = key_of(r, &mut default_objects);
        if let Some(_e) = &r.error {
            s.errors += 1;
            *s.failures.entry(k).or_default().entry("error".into()).or_default() += 1;
            continue;
        }
        for a in &r.attempts {
            let ty = if a.tool.is_empty() && pile {
                NO_TARGET.to_string()
            } else if a.tool_type.is_empty() {
                "unknown".to_string()
            } else {
                a.tool_type.clone()
            };
            for t in [ty, "all".to_string()] {
                let e = by_type.entry((k.clone(), t)).or_default();
                e.0 += a.success as usize;
                e.1 += 1;
            }
            if !a.success {
                *s.failures.entry(k.clone()).or_default().entry(failure_reason(a)).or_default() += 1;
            }
            let (t, latency) = timing.entry(k.clone()).or_default();
            let n = a.control_steps as f64;
            t[0] += n;
            t[1] += n * a.step_times.render_ms;
            t[2] += n * a.step_times.grasp_source_ms;
            t[3] += n * a.step_times.control_ms;
            t[4] += n * a.step_times.physics_ms;
            if let Some(l) = &a.latency {
                latency.merge(l);
            }
        }
        if r.stopped.is_some() {
            *s.failures.entry(k.clone()).or_default().entry("stopped (between attempts)".into()).or_default() += 1;
        }
        if pile {
            let c = clutter.entry(k.clone()).or_default();
            c.0 += 1;
            c.1 += r.objects;
            c.2 += r.cleared;
            c.3 += r.attempts.len();
        }
        s.failures.entry(k).or_default();
    }
    // "all" first within each key, then the types alphabetically, the no-target row last.
    let order = |r: &SuccessRow| (r.key.clone(), r.tool_type != "all", r.tool_type == NO_TARGET, r.tool_type.clone());
    let mut rows: Vec<SuccessRow> =
        by_type.into_iter().map(|((key, tool_type), (k, n))| SuccessRow { key, tool_type, rate: Rate::new(k, n) }).collect();
    rows.sort_by_key(order);
    s.success = rows;
    s.clutter = clutter
        .into_iter()
        .map(|(key, (trials, objects, cleared, attempts))| ClutterRow {
            key,
            trials,
            clearance: Rate::new(cleared, objects),
            attempts,
            attempts_per_object: if objects == 0 { 0.0 } else { attempts as f64 / objects as f64 },
        })
        .collect();
    s.timing = timing
        .into_iter()
        .map(|(key, (t, latency))| {
            let n = t[0].max(1.0);
            TimingRow {
                key,
                control_steps: t[0] as usize,
                render_ms: t[1] / n,
                grasp_source_ms: t[2] / n,
                control_ms: t[3] / n,
                physics_ms: t[4] / n,
                step: Percentiles::of(&latency.step),
                source: Percentiles::of(&latency.source),
                stages: latency.stages().map(Percentiles::of),
            }
        })
        .collect();
    s.shown = distinguishing(s.failures.keys());
    s
}

/// The settings in which two keys of the same scene differ (weights: of the same net).
fn distinguishing<'a>(keys: impl Iterator<Item = &'a Key>) -> Vec<String> {
    let keys: Vec<&Key> = keys.collect();
    let mut shown = std::collections::BTreeSet::new();
    for (i, a) in keys.iter().enumerate() {
        for b in &keys[i + 1..] {
            if a.scene != b.scene {
                continue;
            }
            let fields: std::collections::BTreeSet<&String> = a.settings.iter().chain(&b.settings).map(|(f, _)| f).collect();
            for f in fields {
                if f == "weights" && a.net != b.net {
                    continue;
                }
                if a.setting(f) != b.setting(f) {
                    shown.insert(f.clone());
                }
            }
        }
    }
    shown.into_iter().collect()
}

/// How a label shows a setting: `field value`, a true flag as its name, a false one as `no
/// field`, a hashed file (`FILE@fnv1a64:HASH`: weights, a sensor file) as its name and the
/// hash's first 8 digits.
fn show_setting(field: &str, value: &str) -> String {
    match value {
        "true" => field.to_string(),
        "false" => format!("no {field}"),
        _ => match value.split_once("@fnv1a64:") {
            Some((file, hash)) => format!("{field} {file}@{}", &hash[..hash.len().min(8)]),
            None => format!("{field} {value}"),
        },
    }
}

impl Summary {
    /// The grasp source with the settings that tell its row apart, e.g. `oracle (move_object)`.
    pub fn label(&self, key: &Key) -> String {
        let parts: Vec<String> = self
            .shown
            .iter()
            .filter_map(|f| key.setting(f).map(|v| show_setting(f, v)))
            .collect();
        if parts.is_empty() {
            key.net.clone()
        } else {
            format!("{} ({})", key.net, parts.join(", "))
        }
    }

    /// The distinguishing settings of `key`, `field=value;…` (for CSV).
    pub fn settings_field(&self, key: &Key) -> String {
        let parts: Vec<String> = self.shown.iter().filter_map(|f| key.setting(f).map(|v| format!("{f}={v}"))).collect();
        parts.join(";")
    }

    /// Settings every row shares (weights aside), `field value`.
    pub fn common_settings(&self) -> Vec<String> {
        let keys: Vec<&Key> = self.failures.keys().collect();
        let Some(first) = keys.first() else { return Vec::new() };
        first
            .settings
            .iter()
            .filter(|(f, v)| f != "weights" && keys.iter().all(|k| k.setting(f) == Some(v.as_str())))
            .map(|(f, v)| format!("{f} {v}"))
            .collect()
    }

    /// Plain-text tables for the terminal.
    pub fn to_text(&self) -> String {
        let mut o = String::new();
        // The source column is as wide as its longest label (an `onnx:PATH` can be long).
        let labels = self.success.iter().map(|r| &r.key).chain(self.clutter.iter().map(|c| &c.key));
        let labels = labels.chain(self.failures.iter().map(|(k, _)| k)).chain(self.timing.iter().map(|t| &t.key));
        let nw = labels.map(|k| self.label(k).chars().count()).max().unwrap_or(0).max(16);
        writeln!(o, "{} trials ({} could not run)", self.trials, self.errors).unwrap();
        writeln!(o, "\nsuccess per attempt (Wilson 95% interval)").unwrap();
        writeln!(o, "  {:<nw$} {:<8} {:<7} {:<20} {:>9} {:>6}  {:<15}", "net", "scene", "split", "tool type", "k/n", "rate", "95% CI").unwrap();
        for r in &self.success {
            writeln!(
                o,
                "  {:<nw$} {:<8} {:<7} {:<20} {:>9} {:>6.3}  [{:.3}, {:.3}]",
                self.label(&r.key),
                r.key.scene,
                r.key.split,
                r.tool_type,
                format!("{}/{}", r.rate.k, r.rate.n),
                r.rate.rate,
                r.rate.lo,
                r.rate.hi
            )
            .unwrap();
        }
        if !self.clutter.is_empty() {
            writeln!(o, "\nclutter").unwrap();
            for c in &self.clutter {
                writeln!(
                    o,
                    "  {:<nw$} {:<7} {} trials: cleared {}/{} = {:.3} [{:.3}, {:.3}], {:.2} attempts per object",
                    self.label(&c.key),
                    c.key.split,
                    c.trials,
                    c.clearance.k,
                    c.clearance.n,
                    c.clearance.rate,
                    c.clearance.lo,
                    c.clearance.hi,
                    c.attempts_per_object
                )
                .unwrap();
            }
        }
        writeln!(o, "\nfailure reasons").unwrap();
        for (k, reasons) in &self.failures {
            let list: Vec<String> = reasons.iter().map(|(r, n)| format!("{r} {n}")).collect();
            let list = if list.is_empty() { "none".into() } else { list.join(", ") };
            writeln!(o, "  {:<nw$} {:<8} {:<7} {}", self.label(k), k.scene, k.split, list).unwrap();
        }
        writeln!(o, "\ncontrol step, ms: mean (render + grasp source + control + physics); approach steps p50 / p95 / max; grasp source p50 / p95 / max")
            .unwrap();
        for t in &self.timing {
            writeln!(
                o,
                "  {:<nw$} {:<8} {:<7} {:>7.2} = {:.2} + {:.2} + {:.2} + {:.2}  ({} steps); {}; {}",
                self.label(&t.key),
                t.key.scene,
                t.key.split,
                t.total_ms(),
                t.render_ms,
                t.grasp_source_ms,
                t.control_ms,
                t.physics_ms,
                t.control_steps,
                show_percentiles(t.step),
                show_percentiles(t.source)
            )
            .unwrap();
        }
        o
    }
}

/// `p50 / p95 / max`, or `-` for results without histograms.
pub fn show_percentiles(p: Option<Percentiles>) -> String {
    p.map_or("-".into(), |p| format!("{:.2} / {:.2} / {:.2}", p.p50, p.p95, p.max))
}
