//! `sim batch`, `sim merge`, `sim report` with the real simulator: determinism across
//! `--jobs`, resume after a kill, shards, Wilson intervals and bad input.
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use graspsim::batch::{self, BatchConfig, Shard};
use serde_json::Value;

mod common;

use common::{one_line_error, sim};

const SIM: &str = env!("CARGO_BIN_EXE_sim");

fn tmp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("graspsim-batch-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

use common::results;

fn trial_indices(path: &Path) -> Vec<u64> {
    let mut t: Vec<u64> = std::fs::read_to_string(path).unwrap().lines().map(|l| serde_json::from_str::<Value>(l).unwrap()["trial"].as_u64().unwrap()).collect();
    t.sort();
    t
}

/// The small oracle sweep the resume and shard tests compare against: 3 single-tool trials.
fn oracle_cfg(out: &Path) -> BatchConfig {
    let mut cfg = BatchConfig::new("single", 3, 10, &["oracle"], out);
    cfg.progress = false;
    cfg
}

fn reference() -> &'static Vec<Value> {
    static REF: OnceLock<Vec<Value>> = OnceLock::new();
    REF.get_or_init(|| {
        let out = tmp_dir("reference").join("ref.jsonl");
        let o = batch::run_batch(&oracle_cfg(&out)).unwrap();
        assert_eq!((o.ran, o.skipped), (3, 0));
        let r = results(&out);
        assert_eq!(r.len(), 3);
        r
    })
}


#[test]
fn jobs_1_and_jobs_2_give_identical_results_with_oracle_and_a_net() {
    let dir = tmp_dir("jobs");
    let run = |jobs: usize, name: &str| {
        let out = dir.join(name);
        let mut cfg = BatchConfig::new("single", 2, 3, &["oracle", "ggcnn"], &out);
        cfg.random_weights = true;
        cfg.jobs = jobs;
        cfg.progress = false;
        let o = batch::run_batch(&cfg).unwrap();
        assert_eq!(o.ran, 4);
        results(&out)
    };
    let one = run(1, "j1.jsonl");
    let two = run(2, "j2.jsonl");
    assert_eq!(one, two);
    // Trial k: source k / 2, seed 3 + k % 2; the net ran (and recorded its weights).
    let keys: Vec<(String, u64)> = one.iter().map(|v| (v["grasp"].as_str().unwrap().to_string(), v["seed"].as_u64().unwrap())).collect();
    assert_eq!(keys, [("oracle".into(), 3), ("oracle".into(), 4), ("ggcnn".into(), 3), ("ggcnn".into(), 4)]);
    assert_eq!(one[2]["weights"], "random");
    assert!(one.iter().all(|v| v["attempts"][0]["control_steps"].as_u64().unwrap() > 0 && v.get("error").is_none()));
    assert!(one.iter().all(|v| !v["attempts"][0]["tool_type"].as_str().unwrap().is_empty()));
    // The same tool layouts for both sources.
    assert_eq!(one[0]["attempts"][0]["tool_type"], one[2]["attempts"][0]["tool_type"]);
}

#[test]
fn killed_sweep_resumes_to_the_uninterrupted_result() {
    let dir = tmp_dir("resume");
    let out = dir.join("r.jsonl");
    let mut child = Command::new(SIM)
        .args(["batch", "--scene", "single", "--trials", "3", "--seed", "10", "--grasp", "oracle", "--quiet", "--out"])
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        let lines = std::fs::read_to_string(&out).map(|t| t.lines().count()).unwrap_or(0);
        if lines >= 1 {
            break;
        }
        assert!(child.try_wait().unwrap().is_none(), "sim batch ended before writing a line");
        assert!(start.elapsed() < Duration::from_secs(120), "no result line after 2 minutes");
        std::thread::sleep(Duration::from_millis(50));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let written = trial_indices(&out);
    assert!(!written.is_empty() && written.len() < 3, "killed after {written:?}");
    // A write cut short by the kill.
    let mut text = std::fs::read_to_string(&out).unwrap();
    text.push_str(r#"{"sweep":{"version":2,"scene":"single","seed":10,"tri"#);
    std::fs::write(&out, text).unwrap();

    let o = batch::run_batch(&oracle_cfg(&out)).unwrap();
    assert_eq!(o.skipped, written.len());
    assert_eq!(o.ran, 3 - written.len());
    assert!(o.half_written.is_some());
    assert_eq!(trial_indices(&out), [0, 1, 2], "a trial is missing or duplicated");
    assert_eq!(&results(&out), reference());

    // A complete file: nothing to do, nothing appended.
    let before = std::fs::read_to_string(&out).unwrap();
    let o = batch::run_batch(&oracle_cfg(&out)).unwrap();
    assert_eq!((o.ran, o.skipped), (0, 3));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), before);
    assert_eq!(o.summary.trials, 3);
}

#[test]
fn merged_shards_equal_the_unsharded_sweep_and_overlaps_are_refused() {
    let dir = tmp_dir("shards");
    let mut paths = Vec::new();
    for i in 1..=2 {
        let p = dir.join(format!("s{i}.jsonl"));
        let mut cfg = oracle_cfg(&p);
        cfg.shard = Shard { index: i, count: 2 };
        let o = batch::run_batch(&cfg).unwrap();
        assert_eq!(o.ran, if i == 1 { 2 } else { 1 });
        paths.push(p);
    }
    assert_eq!(trial_indices(&paths[0]), [0, 2]);
    assert_eq!(trial_indices(&paths[1]), [1]);
    let all = dir.join("all.jsonl");
    let s = |p: &Path| p.to_str().unwrap().to_string();
    let out = sim(&["merge", &s(&paths[1]), &s(&paths[0]), "--out", &s(&all)], &dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(&results(&all), reference());
    assert_eq!(trial_indices(&all), [0, 1, 2]);

    // The same shard twice, or a shard with the merged file: overlapping.
    let err = one_line_error(&sim(&["merge", &s(&paths[0]), &s(&all), "--out", &s(&dir.join("x.jsonl"))], &dir));
    assert!(err.contains("overlapping") && err.contains("all.jsonl:1"), "{err}");
    assert!(!dir.join("x.jsonl").exists());

    // A shard of another sweep (another base seed).
    let other = dir.join("other.jsonl");
    let text = std::fs::read_to_string(&paths[1]).unwrap().replace(r#""seed":10,"trials":3"#, r#""seed":11,"trials":3"#);
    std::fs::write(&other, text).unwrap();
    let err = one_line_error(&sim(&["merge", &s(&paths[0]), &s(&other), "--out", &s(&dir.join("y.jsonl"))], &dir));
    assert!(err.contains("other.jsonl:1") && err.contains("another sweep") && err.contains("seed"), "{err}");
}

/// A hand-made results line of a sweep of `trials` single-tool oracle trials.
fn hand_line(trial: usize, trials: usize, tool_type: &str, success: bool) -> String {
    hand_line_with(trial, trials, tool_type, success, |_| {})
}

/// `hand_line`, its JSON changed by `edit` first.
fn hand_line_with(trial: usize, trials: usize, tool_type: &str, success: bool, edit: impl Fn(&mut Value)) -> String {
    let reason = if success { Value::Null } else { Value::from("missed") };
    let v = serde_json::json!({
        "sweep": {"version": 2, "scene": "single", "seed": 0, "trials": trials, "split": "seen", "grasp": ["oracle"], "placement": "pad-fit", "sensor": "d435",
                  "weights": ["none"], "open_loop": false, "move_object": false, "hand_eye": "self-correct"},
        "trial": trial, "scene": "single", "seed": trial, "grasp": "oracle", "split": "seen", "open_loop": false,
        "move_object": false, "objects": 1, "cleared": success as usize,
        "attempts": [{"tool": format!("obj0_{tool_type}_s00"), "tool_type": tool_type, "success": success, "reason": reason,
                      "sim_time_s": 5.0, "control_steps": 100,
                      "step_times": {"render_ms": 2.0, "grasp_source_ms": 10.0, "control_ms": 0.5, "physics_ms": 1.5},
                      "grasp": null, "detail": ""}],
        "weights": null, "wall_s": 1.0
    });
    let mut v = v;
    edit(&mut v);
    v.to_string()
}

#[test]
fn summary_intervals_match_hand_computed_wilson_intervals() {
    // Hand computation, z = 1.96: 8/10 -> p 0.8, centre (0.8 + z²/20) / (1 + z²/10) = 0.71674,
    // half z·sqrt(0.016 + z²/400) / (1 + z²/10) = 0.22658 -> [0.4902, 0.9433];
    // 0/5 -> [0, 0.4345]; 5/5 -> [0.5655, 1]; 13/20 over both types -> [0.4329, 0.8188].
    let dir = tmp_dir("wilson");
    let path = dir.join("hand.jsonl");
    let mut lines = Vec::new();
    for i in 0..10 {
        lines.push(hand_line(i, 20, "hemostat", i < 8));
    }
    for i in 10..15 {
        lines.push(hand_line(i, 20, "probe", false));
    }
    for i in 15..20 {
        lines.push(hand_line(i, 20, "scalpel", true));
    }
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();

    let out = sim(&["report", path.to_str().unwrap()], &dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let csv = std::fs::read_to_string(dir.join("hand.csv")).unwrap();
    let row = |ty: &str| -> Vec<f64> {
        let l = csv.lines().find(|l| l.split(',').nth(4) == Some(ty)).unwrap_or_else(|| panic!("no {ty} row in {csv}"));
        l.split(',').skip(5).map(|x| x.parse().unwrap()).collect()
    };
    let close = |got: &[f64], want: [f64; 5]| {
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-4, "{got:?} vs {want:?}");
        }
    };
    close(&row("hemostat"), [8.0, 10.0, 0.8, 0.4902, 0.9433]);
    close(&row("probe"), [0.0, 5.0, 0.0, 0.0, 0.4345]);
    close(&row("scalpel"), [5.0, 5.0, 1.0, 0.5655, 1.0]);
    close(&row("all"), [13.0, 20.0, 0.65, 0.4329, 0.8188]);
    let failures = std::fs::read_to_string(dir.join("hand_failures.csv")).unwrap();
    assert!(failures.contains("oracle,single,seen,,missed,7"), "{failures}");
    let timing = std::fs::read_to_string(dir.join("hand_timing.csv")).unwrap();
    // Lines without latency histograms: means only, the percentile columns (step, source and the
    // five stages, four each) empty.
    let means_only = format!("oracle,single,seen,,2000,14.0000,2.0000,10.0000,0.5000,1.5000{}\n", ",".repeat(28));
    assert!(timing.contains(&means_only), "{timing}");
    assert!(!std::fs::read_to_string(dir.join("hand.md")).unwrap().contains("by stage"), "no stage table without stage histograms");
    let md = std::fs::read_to_string(dir.join("hand.md")).unwrap();
    assert!(md.contains("| oracle | single | seen | hemostat | 8/10 | 0.800 | [0.490, 0.943] |"), "{md}");
    let png = image::open(dir.join("hand.png")).unwrap();
    assert!(png.width() > 300 && png.height() > 300);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("[0.490, 0.943]"), "{stdout}");

    // The library agrees; edge cases.
    let (lo, hi) = batch::wilson(8, 10, batch::summary::Z95);
    assert!((lo - 0.4902).abs() < 5e-5 && (hi - 0.9433).abs() < 5e-5);
    assert_eq!(batch::wilson(0, 0, batch::summary::Z95), (0.0, 1.0));
}

/// A net's test-time views are a setting of the sweep: recorded in its lines and in each trial,
/// and a sweep with other views is another experiment (its file refuses the first's lines).
#[test]
fn test_time_views_are_recorded_and_keep_sweeps_apart() {
    let dir = tmp_dir("views");
    let out = dir.join("v.jsonl");
    let mut cfg = BatchConfig::new("single", 1, 3, &["ggcnn"], &out);
    cfg.random_weights = true;
    cfg.progress = false;
    cfg.views = graspsim::nets::views::Views::Dihedral;
    assert_eq!(batch::run_batch(&cfg).unwrap().ran, 1);
    let line = &results(&out)[0];
    assert_eq!((line["sweep"]["views"].as_str(), line["views"].as_str()), (Some("dihedral"), Some("dihedral")), "{line}");
    assert!(line.get("error").is_none() && line["attempts"][0]["control_steps"].as_u64().unwrap() > 0, "{line}");
    cfg.views = Default::default();
    let err = batch::run_batch(&cfg).err().expect("a sweep without the views refuses the file");
    assert!(err.to_string().contains("another sweep"), "{err}");
}

#[test]
fn bad_input_is_a_one_line_error() {
    let dir = tmp_dir("bad");
    let base = ["batch", "--scene", "single", "--trials", "2", "--grasp", "oracle", "--quiet", "--out", "r.jsonl"];
    // A line from another sweep in the results file: refused, the file left as it was.
    let foreign = hand_line(0, 5, "probe", true) + "\n";
    std::fs::write(dir.join("r.jsonl"), &foreign).unwrap();
    let err = one_line_error(&sim(&base, &dir));
    assert!(err.contains("r.jsonl:1") && err.contains("another sweep") && err.contains("trials"), "{err}");
    assert_eq!(std::fs::read_to_string(dir.join("r.jsonl")).unwrap(), foreign);
    // A garbled line that is not the last: not a half-written write, refused.
    std::fs::write(dir.join("g.jsonl"), format!("{{\"garbage\n{foreign}")).unwrap();
    let mut args = base.to_vec();
    *args.last_mut().unwrap() = "g.jsonl";
    let err = one_line_error(&sim(&args, &dir));
    assert!(err.contains("g.jsonl:1"), "{err}");

    let with = |extra: &[&str]| {
        let mut a: Vec<&str> = vec!["batch", "--trials", "2", "--quiet", "--out", "n.jsonl"];
        a.extend(extra);
        sim(&a, &dir)
    };
    let err = one_line_error(&with(&["--grasp", "oracle,telepathy", "--random-weights"]));
    assert!(err.contains("unknown net 'telepathy'"), "{err}");
    let err = one_line_error(&with(&["--grasp", "oracle", "--shard", "3/2"]));
    assert!(err.contains("--shard '3/2'"), "{err}");
    let err = one_line_error(&with(&["--grasp", "oracle", "--shard", "0/2"]));
    assert!(err.contains("--shard"), "{err}");
    // A net without weights and without --random-weights.
    let err = one_line_error(&with(&["--grasp", "ggcnn", "--weights-dir", "nowhere"]));
    assert!(err.contains("nowhere/ggcnn.bpk") && err.contains("--random-weights"), "{err}");
    let err = one_line_error(&with(&["--grasp", "ggcnn,oracle", "--random-weights", "--views", "dihedral"]));
    assert!(err.contains("--views dihedral") && err.contains("--grasp oracle"), "{err}");
    let err = one_line_error(&with(&["--grasp", "oracle", "--scene", "bar"]));
    assert!(err.contains("--scene 'bar'"), "{err}");
    assert!(!dir.join("n.jsonl").exists());
}

#[test]
fn reports_keep_experiments_apart_and_break_failures_out() {
    let dir = tmp_dir("groups");
    // Static and moved-object sweeps of the same split: two rows, never one.
    let still: Vec<String> = (0..4).map(|i| hand_line(i, 4, "probe", i < 3)).collect();
    let moved: Vec<String> = (0..4)
        .map(|i| {
            hand_line_with(i, 4, "probe", i < 1, |v| {
                v["sweep"]["move_object"] = true.into();
                v["move_object"] = true.into();
                if i >= 1 {
                    v["attempts"][0]["reason"] = "unreachable".into();
                    v["attempts"][0]["cause"] = if i == 1 { "ik_residual" } else { "finger_contact" }.into();
                }
            })
        })
        .collect();
    std::fs::write(dir.join("still.jsonl"), still.join("\n") + "\n").unwrap();
    std::fs::write(dir.join("moved.jsonl"), moved.join("\n") + "\n").unwrap();
    let out = sim(&["report", "still.jsonl", "moved.jsonl", "--out", "both"], &dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let csv = std::fs::read_to_string(dir.join("both.csv")).unwrap();
    assert!(csv.contains("oracle,single,seen,move_object=false,all,3,4,"), "{csv}");
    assert!(csv.contains("oracle,single,seen,move_object=true,all,1,4,"), "{csv}");
    let md = std::fs::read_to_string(dir.join("both.md")).unwrap();
    assert!(md.contains("| oracle (move_object) | single | seen | **all** | 1/4 |"), "{md}");
    assert!(md.contains("| oracle (no move_object) | single | seen | **all** | 3/4 |"), "{md}");
    let failures = std::fs::read_to_string(dir.join("both_failures.csv")).unwrap();
    assert!(failures.contains("oracle,single,seen,move_object=true,unreachable: finger_contact,2"), "{failures}");
    assert!(failures.contains("oracle,single,seen,move_object=true,unreachable: ik_residual,1"), "{failures}");

    // Another split, or weights with another hash for the same net, are other experiments too;
    // a sweep that names the default object count is the same as one that leaves it out.
    let summary_of = |lines: Vec<String>| {
        let path = dir.join("x.jsonl");
        std::fs::write(&path, lines.join("\n") + "\n").unwrap();
        let records: Vec<_> = batch::jsonl::read(&path, None).unwrap().lines.into_iter().map(|l| l.record).collect();
        batch::summarize(&records)
    };
    let net = |hash: &'static str| {
        move |v: &mut Value| {
            v["sweep"]["grasp"] = serde_json::json!(["ggcnn"]);
            v["sweep"]["weights"] = serde_json::json!([format!("ggcnn.bpk@fnv1a64:{hash}")]);
            v["grasp"] = "ggcnn".into();
        }
    };
    let s = summary_of(vec![hand_line_with(0, 1, "probe", true, net("00000000aaaaaaaa"))]);
    let t = summary_of(vec![hand_line_with(0, 1, "probe", true, net("00000000bbbbbbbb"))]);
    assert_ne!(s.success[0].key, t.success[0].key);

    // In clutter, an attempt that found no grasp aimed at no tool: its own row, not a type.
    let clutter = hand_line_with(0, 1, "", false, |v| {
        v["sweep"]["scene"] = "clutter".into();
        v["scene"] = "clutter".into();
        v["objects"] = 6.into();
        v["attempts"][0]["tool"] = "".into();
        v["attempts"][0]["reason"] = "no_grasp".into();
    });
    let named = hand_line_with(0, 1, "", false, |v| {
        v["sweep"]["scene"] = "clutter".into();
        v["sweep"]["objects"] = 6.into();
        v["scene"] = "clutter".into();
        v["objects"] = 6.into();
        v["attempts"][0]["tool"] = "".into();
        v["attempts"][0]["reason"] = "no_grasp".into();
    });
    let s = summary_of(vec![clutter]);
    let types: Vec<&str> = s.success.iter().map(|r| r.tool_type.as_str()).collect();
    assert_eq!(types, ["all", "(no target)"]);
    let t = summary_of(vec![named]);
    assert_eq!(s.success[0].key, t.success[0].key, "objects 6 named or left to the default");
}
