//! A sweep's identity and its trial set: which trials exist, which seed and net each one
//! uses, and which share of them a shard runs.
use std::path::{Path, PathBuf};
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::grasp::placement::Placement;
use crate::trial::hand_eye::HandEye;
use crate::tools::Split;

/// Bumped when the meaning of a sweep's fields or of its trial numbering changes.
pub const SWEEP_VERSION: u32 = 3;

/// What identifies a sweep. Every JSONL line carries it, so resume and merge can tell lines
/// of another sweep apart. Two sweeps are the same when these are equal.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Sweep {
    pub version: u32,
    pub scene: String,
    /// Base seed: trial k uses seed `seed + k % trials`.
    pub seed: u64,
    /// Trials per grasp source.
    pub trials: usize,
    pub split: Split,
    /// Number of tools in clutter (None: the scene's default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub objects: Option<usize>,
    /// Grasp sources, in the order given.
    pub grasp: Vec<String>,
    /// Per grasp source: `none` (oracle), `random` (seeded random weights) or
    /// `FILE@fnv1a64:HASH` (weight file name and a hash of its bytes).
    pub weights: Vec<String>,
    pub open_loop: bool,
    pub move_object: bool,
    /// How pixel grasps are placed in the world (version 1 sweeps had no choice: as
    /// predicted).
    #[serde(default = "placement_before_v2")]
    pub placement: Placement,
    /// The wrist sensor: a shipped sensor's name, or `FILE@fnv1a64:HASH` for a sensor file
    /// (sweeps before version 3 had exact depth: `ideal`).
    #[serde(default = "sensor_before_v3")]
    pub sensor: String,
    /// Where grasp heights come from (depth unless `--height colour-seg`).
    #[serde(default, skip_serializing_if = "is_depth")]
    pub height: crate::grasp::colour_seg::HeightSource,
    /// Domain randomisation (`--randomise`), drawn from each trial's seed.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub randomise: bool,
    /// How far the robot trusts its camera's mounting (`--hand-eye`; absent: nominal).
    #[serde(default = "crate::trial::hand_eye::HandEye::absent")]
    pub hand_eye: HandEye,
    /// The arm (`--robot`; absent: the UR5).
    #[serde(default = "ur5", skip_serializing_if = "is_ur5")]
    pub robot: String,
    /// The networks' test-time views (`--views`; absent: one).
    #[serde(default, skip_serializing_if = "crate::nets::views::Views::is_one")]
    pub views: crate::nets::views::Views,
}

fn ur5() -> String {
    "ur5".into()
}

fn is_ur5(robot: &str) -> bool {
    robot == "ur5"
}

fn is_depth(h: &crate::grasp::colour_seg::HeightSource) -> bool {
    *h == crate::grasp::colour_seg::HeightSource::Depth
}

fn placement_before_v2() -> Placement {
    Placement::AsPredicted
}

fn sensor_before_v3() -> String {
    "ideal".into()
}

/// One trial of a sweep.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TrialId {
    /// Index in the sweep, 0..trials × grasp sources.
    pub index: usize,
    /// Which grasp source (index into `Sweep::grasp`).
    pub net: usize,
    pub seed: u64,
}

impl Sweep {
    pub fn is_ur5(&self) -> bool {
        is_ur5(&self.robot)
    }

    /// What `--sensor` takes to run this sweep's sensor again.
    pub fn sensor_arg(&self) -> String {
        self.sensor.split_once("@fnv1a64:").map_or(self.sensor.clone(), |(file, _)| file.to_string())
    }

    /// Number of trials in the whole sweep.
    pub fn len(&self) -> usize {
        self.trials * self.grasp.len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Trial `index`: grasp source `index / trials`, seed `seed + index % trials`. Every source
    /// sees the same `trials` scenes, so nets are compared on identical tool layouts.
    pub fn trial(&self, index: usize) -> TrialId {
        TrialId { index, net: index / self.trials, seed: self.seed.wrapping_add((index % self.trials) as u64) }
    }

    /// The trials of `shard`, in index order.
    pub fn trials_of(&self, shard: Shard) -> Vec<TrialId> {
        (0..self.len()).filter(|&k| shard.contains(k)).map(|k| self.trial(k)).collect()
    }

    /// The first field where `other` differs, for error messages.
    pub fn difference(&self, other: &Sweep) -> Option<String> {
        let a = serde_json::to_value(self).ok()?;
        let b = serde_json::to_value(other).ok()?;
        let (a, b) = (a.as_object()?, b.as_object()?);
        let keys: std::collections::BTreeSet<&String> = a.keys().chain(b.keys()).collect();
        for k in keys {
            let (x, y) = (a.get(k), b.get(k));
            if x != y {
                let show = |v: Option<&serde_json::Value>| v.map_or("none".to_string(), |v| v.to_string());
                return Some(format!("{k} {} vs {}", show(x), show(y)));
            }
        }
        None
    }
}

/// `--shard I/N`: the I-th of N deterministic shares (1-based), trial k belonging to shard
/// `k mod N + 1`. Round robin keeps every shard's mix of nets and seeds even.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    pub fn contains(self, trial: usize) -> bool {
        trial % self.count == self.index - 1
    }
}

impl FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || format!("bad --shard '{s}': expected I/N with 1 <= I <= N (e.g. 2/4)");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// How a grasp source gets its weights.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Weights {
    /// The oracle: no weights.
    None,
    /// Seeded random weights (`--random-weights`).
    Random,
    File(PathBuf),
}

impl Weights {
    /// The rule: the oracle needs none; with `--random-weights` every net runs with seeded
    /// random weights; otherwise net NET needs `DIR/NET.bpk`. `elsewhere` is the flag that
    /// points somewhere else (named in the error).
    pub fn resolve(net: &str, dir: &Path, random: bool, elsewhere: &str) -> Result<Weights, String> {
        if crate::grasp::source::ORACLES.contains(&net) {
            return Ok(Weights::None);
        }
        // An ONNX net carries its weights: the model file is what the sweep fingerprints.
        if let Some(file) = crate::nets::onnx::file_of(net) {
            if !file.is_file() {
                return Err(format!("--grasp {net}: {} not found", file.display()));
            }
            return Ok(Weights::File(file.to_path_buf()));
        }
        let known = crate::nets::registry::names();
        if !known.contains(&net) {
            return Err(format!("unknown net '{net}' in --grasp (known: oracle, oracle-verified, {}, or onnx:FILE.onnx)", known.join(", ")));
        }
        if random {
            return Ok(Weights::Random);
        }
        let file = dir.join(format!("{net}.bpk"));
        if !file.is_file() {
            return Err(format!(
                "no weights for net '{net}': {} not found (pass {elsewhere}, or --random-weights to run with seeded random weights)",
                file.display()
            ));
        }
        Ok(Weights::File(file))
    }

    /// What the sweep records: `none`, `random` or `FILE@fnv1a64:HASH`.
    pub fn identity(&self) -> Result<String, String> {
        Ok(match self {
            Weights::None => "none".into(),
            Weights::Random => "random".into(),
            Weights::File(p) => {
                let bytes = std::fs::read(p).map_err(|e| format!("{}: {e}", p.display()))?;
                let name = p.file_name().map_or(String::new(), |n| n.to_string_lossy().into_owned());
                format!("{name}@fnv1a64:{:016x}", fnv1a64(&bytes))
            }
        })
    }

    /// What each line records: the weight file's path, `random`, or nothing.
    pub fn label(&self) -> Option<String> {
        match self {
            Weights::None => None,
            Weights::Random => Some("random".into()),
            Weights::File(p) => Some(p.display().to_string()),
        }
    }

    pub fn path(&self) -> Option<&Path> {
        match self {
            Weights::File(p) => Some(p),
            _ => None,
        }
    }
}

pub use crate::fingerprint::fnv1a64;
