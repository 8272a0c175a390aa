//! `sim benchmark`: the standard suite's seed rules, bad suites and results directories as
//! one-line errors, a smoke run's report and resume, and the latency histograms.
use std::path::{Path, PathBuf};

use graspsim::benchmark::suite::{SeedRange, Suite, DATASET_SEEDS};
use graspsim::trial::latency::Histogram;
use serde_json::Value;

mod common;

use common::{one_line_error, sim};


fn tmp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("graspsim-benchmark-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}


fn standard() -> Suite {
    Suite::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("benchmarks/standard.json")).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_standard_suite_keeps_test_development_and_dataset_seeds_apart() {
    let s = standard();
    assert!(!s.test_seeds.overlaps(s.development_seeds));
    assert!(!s.test_seeds.overlaps(DATASET_SEEDS) && !s.development_seeds.overlaps(DATASET_SEEDS));
    // The seeds trials were tuned on (0..100) are development seeds.
    assert!(s.development_seeds.contains(SeedRange { start: 0, end: 100 }));
    let names: Vec<&str> = s.scenarios.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["single-seen", "single-unseen", "single-unseen-moved", "single-unseen-randomised", "clutter-6-seen", "clutter-6-unseen", "clutter-12", "bin"]);
    for c in &s.scenarios {
        assert!(s.test_seeds.contains(c.seeds(false)) && s.development_seeds.contains(c.seeds(true)), "{}", c.name);
        if c.not_runnable.is_none() {
            let cfg = graspsim::benchmark::BenchmarkConfig::new(s.clone(), &["oracle"], "unused");
            graspsim::batch::plan(&cfg.batch(c)).unwrap_or_else(|e| panic!("{}: {e}", c.name));
        }
    }
    // The moved-object scenario runs the static one's scenes.
    let (a, b) = (&s.scenarios[1], &s.scenarios[2]);
    assert_eq!((a.test_seed, a.split, a.trials), (b.test_seed, b.split, b.trials));
    // The randomised one runs them too (and 100 more), randomised.
    let r = &s.scenarios[3];
    assert_eq!((r.test_seed, r.split, r.randomise, a.randomise), (a.test_seed, a.split, true, false));
    let cfg = graspsim::benchmark::BenchmarkConfig::new(s.clone(), &["oracle"], "unused");
    assert!(cfg.batch(r).randomise && !cfg.batch(a).randomise);
}

/// The standard suite's JSON, changed by `edit`, written to `dir/NAME.json`.
fn suite_file(dir: &Path, name: &str, edit: impl Fn(&mut Value)) -> String {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("benchmarks/standard.json")).unwrap();
    let mut v: Value = serde_json::from_str(&text).unwrap();
    v["name"] = name.into();
    edit(&mut v);
    let path = dir.join(format!("{name}.json"));
    std::fs::write(&path, v.to_string()).unwrap();
    path.to_str().unwrap().to_string()
}

#[test]
fn bad_suites_and_results_directories_are_one_line_errors() {
    let dir = tmp_dir("bad");
    let run = |extra: &[&str]| {
        let mut a = vec!["benchmark", "--grasp", "oracle", "--quiet", "--max-trials", "1", "--scenario", "single-seen"];
        a.extend(extra);
        sim(&a, &dir)
    };
    let err = one_line_error(&run(&["--suite", "nonesuch", "--out", "r"]));
    assert!(err.contains("unknown suite 'nonesuch'") && err.contains("nonesuch.json") && err.contains("standard"), "{err}");

    let mut a = vec!["benchmark", "--grasp", "oracle", "--scenario", "single-seen,telekinesis", "--out", "r"];
    let err = one_line_error(&sim(&a, &dir));
    assert!(err.contains("unknown scenario 'telekinesis'") && err.contains("single-seen"), "{err}");
    a[2] = "oracle,telepathy";
    a[4] = "single-seen";
    let err = one_line_error(&sim(&a, &dir));
    assert!(err.contains("telepathy"), "{err}");

    let missing = suite_file(&dir, "missing", |v| {
        v["scenarios"][3].as_object_mut().unwrap().remove("trials");
    });
    let err = one_line_error(&run(&["--suite", &missing, "--out", "r"]));
    assert!(err.contains("missing.json") && err.contains("scenarios[3] (single-unseen-randomised)") && err.contains("missing field `trials`"), "{err}");

    let top = suite_file(&dir, "top", |v| {
        v.as_object_mut().unwrap().remove("test_seeds");
    });
    let err = one_line_error(&run(&["--suite", &top, "--out", "r"]));
    assert!(err.contains("top.json") && err.contains("missing field `test_seeds`"), "{err}");

    let overlap = suite_file(&dir, "overlap", |v| v["test_seeds"] = serde_json::json!({"start": 5000, "end": 600000}));
    let err = one_line_error(&run(&["--suite", &overlap, "--out", "r"]));
    assert!(err.contains("overlap.json") && err.contains("`test_seeds` 5000..600000 overlaps `development_seeds` 0..10000"), "{err}");

    let datasets = suite_file(&dir, "datasets", |v| v["test_seeds"] = serde_json::json!({"start": 500000, "end": 2000000}));
    let err = one_line_error(&run(&["--suite", &datasets, "--out", "r"]));
    assert!(err.contains("datasets.json") && err.contains("`test_seeds`") && err.contains("dataset seeds 1000000.."), "{err}");

    let outside = suite_file(&dir, "outside", |v| v["scenarios"][0]["test_seed"] = 599_900.into());
    let err = one_line_error(&run(&["--suite", &outside, "--out", "r"]));
    assert!(err.contains("outside.json") && err.contains("scenarios[0]`.test_seed") && err.contains("599900..600100"), "{err}");

    let renamed = suite_file(&dir, "renamed", |v| v["name"] = "other".into());
    let err = one_line_error(&run(&["--suite", &renamed, "--out", "r"]));
    assert!(err.contains("renamed.json") && err.contains("`name` 'other'"), "{err}");

    // A results directory of another suite, of development seeds, or with a field missing.
    std::fs::create_dir_all(dir.join("other")).unwrap();
    std::fs::write(dir.join("other/benchmark.json"), r#"{"suite": "quick", "seeds": "test", "max_trials": 1}"#).unwrap();
    let err = one_line_error(&run(&["--out", "other"]));
    assert!(err.contains("other/benchmark.json") && err.contains("`suite` is 'quick'"), "{err}");
    std::fs::write(dir.join("other/benchmark.json"), r#"{"suite": "standard", "seeds": "development", "max_trials": 1}"#).unwrap();
    let err = one_line_error(&run(&["--out", "other"]));
    assert!(err.contains("other/benchmark.json") && err.contains("`seeds`"), "{err}");
    std::fs::write(dir.join("other/benchmark.json"), r#"{"seeds": "test", "max_trials": 1}"#).unwrap();
    let err = one_line_error(&run(&["--out", "other"]));
    assert!(err.contains("other/benchmark.json") && err.contains("missing field `suite`"), "{err}");
    assert!(!dir.join("r").exists() && !dir.join("other/single-seen.jsonl").exists());
}

#[test]
fn a_smoke_run_reports_what_it_was_and_resumes() {
    let dir = tmp_dir("smoke");
    let args = ["benchmark", "--scenario", "single-seen", "--grasp", "oracle", "--max-trials", "1", "--quiet", "--out", "r"];
    let out = sim(&args, &dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let lines = std::fs::read_to_string(dir.join("r/single-seen.jsonl")).unwrap();
    let line: Value = serde_json::from_str(lines.lines().next().unwrap()).unwrap();
    assert_eq!(line["seed"], 500_000, "test seeds");
    let latency = &line["attempts"][0]["latency"];
    assert!(latency["step"]["count"].as_u64().unwrap() > 0 && latency["source"]["count"].as_u64().unwrap() > 0, "{latency}");
    let count = |stage: &str| latency[stage]["count"].as_u64().unwrap_or_else(|| panic!("no stage {stage}: {latency}"));
    // The net and the placement run on exactly the steps that ran the source; every step renders.
    assert_eq!((count("net"), count("placement")), (count("source"), count("source")), "{latency}");
    assert!(count("render") >= count("source") && count("control") > 0 && count("physics") > 0, "{latency}");
    let md = std::fs::read_to_string(dir.join("r/report.md")).unwrap();
    for want in ["# Benchmark `standard`: test seeds", "**Smoke run:** at most 1 trials", "| commit |", "| sensor |", "| machine |", "| weights | oracle: none |", "| single-seen | oracle | ", "## Control step by stage"] {
        assert!(md.contains(want), "no '{want}' in {md}");
    }
    assert!(md.contains("`bin` | not run yet"), "{md}");
    for f in ["report.csv", "report_timing.csv", "report.png", "benchmark.json"] {
        assert!(dir.join("r").join(f).is_file(), "{f}");
    }
    let again = sim(&args, &dir);
    assert!(String::from_utf8_lossy(&again.stdout).contains("single-seen: ran 0 trial(s), skipped 1"), "{}", String::from_utf8_lossy(&again.stdout));
    // The same directory for development seeds, or without the cap: refused.
    let mut dev = args.to_vec();
    dev.push("--dev");
    let err = one_line_error(&sim(&dev, &dir));
    assert!(err.contains("r/benchmark.json") && err.contains("`seeds`"), "{err}");
    let err = one_line_error(&sim(&["benchmark", "--scenario", "single-seen", "--grasp", "oracle", "--quiet", "--out", "r"], &dir));
    assert!(err.contains("`max_trials`"), "{err}");
    // Development seeds in their own directory, and a report that says so.
    *dev.iter_mut().find(|a| **a == "r").unwrap() = "d";
    let out = sim(&dev, &dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let md = std::fs::read_to_string(dir.join("d/report.md")).unwrap();
    assert!(md.starts_with("# Benchmark `standard` — DEVELOPMENT SEEDS, NOT FOR REPORTING"), "{md}");
    let line: Value = serde_json::from_str(std::fs::read_to_string(dir.join("d/single-seen.jsonl")).unwrap().lines().next().unwrap()).unwrap();
    assert_eq!(line["seed"], 0);
}

#[test]
fn latency_histograms_merge_and_give_percentiles_within_their_bins() {
    let mut whole = Histogram::default();
    let (mut a, mut b) = (Histogram::default(), Histogram::default());
    for i in 1..=1000 {
        let ms = i as f64 * 0.1;
        whole.add(ms);
        if i % 3 == 0 { a.add(ms) } else { b.add(ms) }
    }
    a.merge(&b);
    assert_eq!(a.bins, whole.bins);
    assert_eq!((a.count, a.max_ms), (1000, 100.0));
    assert!((a.sum_ms - whole.sum_ms).abs() < 1e-9);
    // A bin spans 10^(1/40) = 5.9 %: a percentile is within 3 % of the exact value.
    for (q, exact) in [(0.5, 50.0), (0.95, 95.0), (0.01, 1.0)] {
        let got = whole.quantile(q);
        assert!((got / exact - 1.0).abs() < 0.03, "q {q}: {got} vs {exact}");
    }
    assert_eq!(whole.quantile(1.0), 100.0);
    assert_eq!(Histogram::default().quantile(0.5), 0.0);
    // Tiny and zero times land in the first bin, not a panic.
    let mut h = Histogram::default();
    h.add(0.0);
    h.add(1e-9);
    assert_eq!(h.bins, [(0, 2)]);
}
