//! A benchmark suite file (`benchmarks/NAME.json`): named scenarios, each a batch sweep with
//! its trial count and seeds, and the two seed ranges that keep tuning and reporting apart:
//! development seeds for tuning, test seeds for reporting only (docs/benchmark.md).
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::grasp::placement::Placement;
use crate::tools::Split;

/// Seeds `start..end` (end excluded).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeedRange {
    pub start: u64,
    pub end: u64,
}

impl SeedRange {
    pub fn overlaps(self, other: SeedRange) -> bool {
        self.start < other.end && other.start < self.end
    }

    pub fn contains(self, inner: SeedRange) -> bool {
        self.start <= inner.start && inner.end <= self.end
    }
}

impl std::fmt::Display for SeedRange {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.end == u64::MAX {
            write!(f, "{}..", self.start)
        } else {
            write!(f, "{}..{}", self.start, self.end)
        }
    }
}

/// The seeds datasets use (`sim dataset` starts at 1,000,000; weights/README.md's sets and the
/// tests' fresh sets lie above it). No benchmark seed may fall here.
pub const DATASET_SEEDS: SeedRange = SeedRange { start: 1_000_000, end: u64::MAX };

/// Scenes a scenario can run on (what `sim batch` takes).
pub const RUNNABLE_SCENES: [&str; 4] = ["single", "clutter", "bin", "graded"];

/// One scenario: a sweep of `trials` trials per grasp source, on seeds `test_seed..+trials`
/// (reporting) or `development_seed..+trials` (tuning).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub name: String,
    pub description: String,
    pub scene: String,
    pub split: Split,
    /// Tools in clutter (the scene's default when absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub objects: Option<usize>,
    #[serde(default)]
    pub move_object: bool,
    #[serde(default)]
    pub open_loop: bool,
    #[serde(default)]
    pub placement: Placement,
    /// Domain randomisation (`--randomise`) in every trial of the scenario.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub randomise: bool,
    pub trials: usize,
    pub test_seed: u64,
    pub development_seed: u64,
    /// Why the scenario cannot run yet; it is listed in the report as not run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub not_runnable: Option<String>,
}

impl Scenario {
    /// The seeds this scenario runs: its test seeds, or with `dev` its development seeds.
    pub fn seeds(&self, dev: bool) -> SeedRange {
        let start = if dev { self.development_seed } else { self.test_seed };
        SeedRange { start, end: start.saturating_add(self.trials as u64) }
    }
}

#[derive(Debug, Clone)]
pub struct Suite {
    pub name: String,
    pub description: String,
    pub development_seeds: SeedRange,
    pub test_seeds: SeedRange,
    pub scenarios: Vec<Scenario>,
    /// The file it was read from.
    pub path: PathBuf,
    /// FNV-1a hash of the file's bytes.
    pub hash: String,
}

/// Where suites live: `benchmarks/` of the source tree.
pub fn suites_dir() -> PathBuf {
    crate::assets::asset_root().join("benchmarks")
}

/// The suite files there, by name.
pub fn known() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(suites_dir())
        .map(|d| {
            d.filter_map(|e| e.ok())
                .filter_map(|e| e.file_name().to_str().and_then(|n| n.strip_suffix(".json")).map(str::to_string))
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

impl Suite {
    /// `--suite NAME` (benchmarks/NAME.json) or `--suite FILE.json`.
    pub fn find(name_or_path: &str) -> Result<Suite, String> {
        if name_or_path.ends_with(".json") {
            return Suite::load(Path::new(name_or_path));
        }
        let path = suites_dir().join(format!("{name_or_path}.json"));
        if !path.is_file() {
            return Err(format!("unknown suite '{name_or_path}': {} not found (known: {})", path.display(), known().join(", ")));
        }
        Suite::load(&path)
    }

    /// Read and validate a suite file; every problem is one line naming the file and field.
    pub fn load(path: &Path) -> Result<Suite, String> {
        let file = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| format!("{file}: {e}"))?;
        let v: Value = serde_json::from_slice(&bytes).map_err(|e| format!("{file}: not JSON ({e})"))?;
        let obj = v.as_object().ok_or_else(|| format!("{file}: not a JSON object"))?;
        for k in obj.keys() {
            if !["name", "description", "development_seeds", "test_seeds", "scenarios"].contains(&k.as_str()) {
                return Err(format!("{file}: unknown field `{k}`"));
            }
        }
        let field = |name: &str| obj.get(name).ok_or_else(|| format!("{file}: missing field `{name}`"));
        let string = |name: &str| {
            field(name)?.as_str().map(str::to_string).ok_or_else(|| format!("{file}: `{name}` is not a string"))
        };
        let range = |name: &str| -> Result<SeedRange, String> {
            let r: SeedRange = serde_json::from_value(field(name)?.clone()).map_err(|e| format!("{file}: `{name}`: {e}"))?;
            if r.start >= r.end {
                return Err(format!("{file}: `{name}`: empty range {r}"));
            }
            Ok(r)
        };
        let name = string("name")?;
        let description = string("description")?;
        let development_seeds = range("development_seeds")?;
        let test_seeds = range("test_seeds")?;
        let list = field("scenarios")?.as_array().ok_or_else(|| format!("{file}: `scenarios` is not a list"))?;
        let mut scenarios = Vec::new();
        for (i, s) in list.iter().enumerate() {
            let label = match s.get("name").and_then(Value::as_str) {
                Some(n) => format!("scenarios[{i}] ({n})"),
                None => format!("scenarios[{i}]"),
            };
            let sc: Scenario = serde_json::from_value(s.clone()).map_err(|e| format!("{file}: `{label}`: {e}"))?;
            scenarios.push(sc);
        }
        let suite = Suite {
            name,
            description,
            development_seeds,
            test_seeds,
            scenarios,
            path: path.to_path_buf(),
            hash: format!("fnv1a64:{:016x}", crate::fingerprint::fnv1a64(&bytes)),
        };
        suite.validate()?;
        Ok(suite)
    }

    fn validate(&self) -> Result<(), String> {
        let file = self.path.display();
        let stem = self.path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        if self.name != stem {
            return Err(format!("{file}: `name` '{}' is not the file's name '{stem}'", self.name));
        }
        let (dev, test) = (self.development_seeds, self.test_seeds);
        if dev.overlaps(test) {
            return Err(format!("{file}: `test_seeds` {test} overlaps `development_seeds` {dev}"));
        }
        for (field, r) in [("development_seeds", dev), ("test_seeds", test)] {
            if r.overlaps(DATASET_SEEDS) {
                return Err(format!("{file}: `{field}` {r} overlaps the dataset seeds {DATASET_SEEDS} (sim dataset)"));
            }
        }
        if self.scenarios.is_empty() {
            return Err(format!("{file}: `scenarios` is empty"));
        }
        for (i, s) in self.scenarios.iter().enumerate() {
            let at = format!("{file}: `scenarios[{i}]`");
            if s.name.is_empty() || !s.name.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-') {
                return Err(format!("{at}.name '{}': use lowercase letters, digits and '-'", s.name));
            }
            if self.scenarios[..i].iter().any(|o| o.name == s.name) {
                return Err(format!("{at}.name '{}' appears twice", s.name));
            }
            if s.trials == 0 {
                return Err(format!("{at}.trials must be at least 1"));
            }
            if s.not_runnable.is_none() && !RUNNABLE_SCENES.contains(&s.scene.as_str()) {
                return Err(format!("{at}.scene '{}' cannot run (runnable: {})", s.scene, RUNNABLE_SCENES.join(", ")));
            }
            if s.objects.is_some() && !crate::scenes::takes_objects(&s.scene) {
                return Err(format!("{at}.objects is for scene clutter or bin"));
            }
            for (field, seeds, range, range_name) in
                [("test_seed", s.seeds(false), test, "test_seeds"), ("development_seed", s.seeds(true), dev, "development_seeds")]
            {
                if !range.contains(seeds) {
                    let n = s.trials;
                    return Err(format!("{at}.{field}: its {n} trials use seeds {seeds}, outside `{range_name}` {range}"));
                }
            }
        }
        Ok(())
    }

    pub fn scenario(&self, name: &str) -> Result<&Scenario, String> {
        self.scenarios.iter().find(|s| s.name == name).ok_or_else(|| {
            let names: Vec<&str> = self.scenarios.iter().map(|s| s.name.as_str()).collect();
            format!("unknown scenario '{name}' in --scenario ({} has: {})", self.name, names.join(", "))
        })
    }
}
