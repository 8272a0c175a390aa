//! The summary of finished trials: success rates with Wilson 95% intervals per net × scene ×
//! split × tool type, clutter clearance, failure reasons and control-step timing.
use std::collections::BTreeMap;
use std::fmt::Write;

use super::jsonl::Record;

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

/// Net, scene, split.
pub type Key = (String, String, String);

/// Success of grasp attempts on one tool type (`all`: every type).
#[derive(Debug, Clone, PartialEq)]
pub struct SuccessRow {
    pub key: Key,
    pub tool_type: String,
    pub rate: Rate,
}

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
    /// Per key: failure reason → count (`error` for trials that could not run).
    pub failures: BTreeMap<Key, BTreeMap<String, usize>>,
    pub timing: Vec<TimingRow>,
}

fn key(r: &Record) -> Key {
    let grasp = match r.sweep.placement {
        crate::grasp::placement::Placement::PadFit => r.grasp.clone(),
        other => format!("{} ({})", r.grasp, other.as_str()),
    };
    (grasp, r.scene.clone(), r.split.clone().unwrap_or_else(|| r.sweep.split.to_string()))
}

/// Per-attempt success by tool type; attempts are the unit (in `single`, one per trial).
pub fn summarize<'a>(records: impl IntoIterator<Item = &'a Record>) -> Summary {
    let mut s = Summary::default();
    let mut by_type: BTreeMap<(Key, String), (usize, usize)> = BTreeMap::new();
    let mut clutter: BTreeMap<Key, (usize, usize, usize, usize)> = BTreeMap::new();
    let mut timing: BTreeMap<Key, [f64; 5]> = BTreeMap::new();
    for r in records {
        s.trials += 1;
        let k = key(r);
        if let Some(_e) = &r.error {
            s.errors += 1;
            *s.failures.entry(k).or_default().entry("error".into()).or_default() += 1;
            continue;
        }
        for a in &r.attempts {
            let ty = if a.tool_type.is_empty() { "unknown".to_string() } else { a.tool_type.clone() };
            for t in [ty, "all".to_string()] {
                let e = by_type.entry((k.clone(), t)).or_default();
                e.0 += a.success as usize;
                e.1 += 1;
            }
            if !a.success {
                let reason = a.reason.clone().unwrap_or_else(|| "unknown".into());
                *s.failures.entry(k.clone()).or_default().entry(reason).or_default() += 1;
            }
            let t = timing.entry(k.clone()).or_default();
            let n = a.control_steps as f64;
            t[0] += n;
            t[1] += n * a.step_times.render_ms;
            t[2] += n * a.step_times.grasp_source_ms;
            t[3] += n * a.step_times.control_ms;
            t[4] += n * a.step_times.physics_ms;
        }
        if r.stopped.is_some() {
            *s.failures.entry(k.clone()).or_default().entry("stopped (between attempts)".into()).or_default() += 1;
        }
        if r.scene == "clutter" {
            let c = clutter.entry(k.clone()).or_default();
            c.0 += 1;
            c.1 += r.objects;
            c.2 += r.cleared;
            c.3 += r.attempts.len();
        }
        s.failures.entry(k).or_default();
    }
    // "all" first within each key, then the types alphabetically.
    let mut rows: Vec<SuccessRow> =
        by_type.into_iter().map(|((key, tool_type), (k, n))| SuccessRow { key, tool_type, rate: Rate::new(k, n) }).collect();
    rows.sort_by(|a, b| (&a.key, a.tool_type != "all", &a.tool_type).cmp(&(&b.key, b.tool_type != "all", &b.tool_type)));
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
        .map(|(key, t)| {
            let n = t[0].max(1.0);
            TimingRow {
                key,
                control_steps: t[0] as usize,
                render_ms: t[1] / n,
                grasp_source_ms: t[2] / n,
                control_ms: t[3] / n,
                physics_ms: t[4] / n,
            }
        })
        .collect();
    s
}

impl Summary {
    /// Plain-text tables for the terminal.
    pub fn to_text(&self) -> String {
        let mut o = String::new();
        writeln!(o, "{} trials ({} could not run)", self.trials, self.errors).unwrap();
        writeln!(o, "\nsuccess per attempt (Wilson 95% interval)").unwrap();
        writeln!(o, "  {:<16} {:<8} {:<7} {:<20} {:>9} {:>6}  {:<15}", "net", "scene", "split", "tool type", "k/n", "rate", "95% CI").unwrap();
        for r in &self.success {
            let (net, scene, split) = &r.key;
            writeln!(
                o,
                "  {:<16} {:<8} {:<7} {:<20} {:>9} {:>6.3}  [{:.3}, {:.3}]",
                net,
                scene,
                split,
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
                let (net, _, split) = &c.key;
                writeln!(
                    o,
                    "  {:<16} {:<7} {} trials: cleared {}/{} = {:.3} [{:.3}, {:.3}], {:.2} attempts per object",
                    net, split, c.trials, c.clearance.k, c.clearance.n, c.clearance.rate, c.clearance.lo, c.clearance.hi, c.attempts_per_object
                )
                .unwrap();
            }
        }
        writeln!(o, "\nfailure reasons").unwrap();
        for ((net, scene, split), reasons) in &self.failures {
            let list: Vec<String> = reasons.iter().map(|(r, n)| format!("{r} {n}")).collect();
            writeln!(o, "  {:<16} {:<8} {:<7} {}", net, scene, split, if list.is_empty() { "none".into() } else { list.join(", ") }).unwrap();
        }
        writeln!(o, "\nmean control step, ms (render + grasp source + control + physics)").unwrap();
        for t in &self.timing {
            let (net, scene, split) = &t.key;
            writeln!(
                o,
                "  {:<16} {:<8} {:<7} {:>7.2} = {:.2} + {:.2} + {:.2} + {:.2}  ({} steps)",
                net,
                scene,
                split,
                t.total_ms(),
                t.render_ms,
                t.grasp_source_ms,
                t.control_ms,
                t.physics_ms,
                t.control_steps
            )
            .unwrap();
        }
        o
    }
}
