//! Faults during long runs, each tried for real on the `sim` binary: a results file that hits a
//! size limit, SIGTERM and SIGINT mid-sweep, two sweeps on one results file, training killed
//! while writing a checkpoint, weights changed between a sweep and its resume, and a trial that
//! runs past the wall-clock guard. The goal each time: nothing finished is lost.
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use serde_json::Value;

mod common;

use common::{one_line_error, sim};

const SIM: &str = env!("CARGO_BIN_EXE_sim");
const SWEEP: [&str; 9] = ["batch", "--scene", "single", "--trials", "3", "--seed", "10", "--grasp", "oracle"];

fn tmp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("graspsim-faults-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn sweep_cmd(out: &Path) -> Command {
    let mut c = Command::new(SIM);
    c.args(SWEEP).args(["--quiet", "--out"]).arg(out);
    c
}

/// The lines of a results file, the last one checked whole, without wall-clock timings.
fn results(path: &Path) -> Vec<Value> {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.is_empty() || text.ends_with('\n'), "{} ends in a partial line", path.display());
    common::results(path)
}

/// The uninterrupted sweep, and the exact text of its first line.
fn reference() -> &'static (Vec<Value>, String) {
    static REF: OnceLock<(Vec<Value>, String)> = OnceLock::new();
    REF.get_or_init(|| {
        let out = tmp_dir("reference").join("ref.jsonl");
        let o = sweep_cmd(&out).args(["--jobs", "1"]).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let r = results(&out);
        assert_eq!(r.len(), 3);
        let first = std::fs::read_to_string(&out).unwrap().lines().next().unwrap().to_string();
        (r, first)
    })
}

fn finish(out: &Path) -> Output {
    let o = sweep_cmd(out).output().unwrap();
    assert!(o.status.success(), "resume failed: {}", String::from_utf8_lossy(&o.stderr));
    o
}

fn wait_for_lines(out: &Path, child: &mut std::process::Child, n: usize) {
    let start = Instant::now();
    while std::fs::read_to_string(out).map(|t| t.lines().count()).unwrap_or(0) < n {
        assert!(child.try_wait().unwrap().is_none(), "sim batch ended before writing {n} line(s)");
        assert!(start.elapsed() < Duration::from_secs(180), "no result line after 3 minutes");
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn a_results_file_that_hits_a_size_limit_keeps_every_whole_line_and_resumes() {
    let (reference, first) = reference();
    let dir = tmp_dir("fsize");
    let out = dir.join("r.jsonl");
    // Room for the first line and half of the next: the second write fails part-way.
    let limit = (first.len() + 1 + first.len() / 2) as u64;
    let mut cmd = sweep_cmd(&out);
    // SAFETY: setrlimit is async-signal-safe and touches only the child's own limits.
    unsafe {
        cmd.pre_exec(move || {
            let l = libc::rlimit { rlim_cur: limit, rlim_max: limit };
            if libc::setrlimit(libc::RLIMIT_FSIZE, &l) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    let o = cmd.output().unwrap();
    let err = one_line_error(&o);
    assert!(err.contains("r.jsonl") && err.contains("File too large") && err.contains("1 trial lines before it are kept"), "{err}");
    let kept = results(&out);
    assert_eq!(kept.len(), 1, "the whole first line, and nothing of the second");
    assert_eq!(kept[0], reference[0]);
    finish(&out);
    assert_eq!(&results(&out), reference);
    // A full device is no place for results: refused before any trial runs.
    let err = one_line_error(&sweep_cmd(Path::new("/dev/full")).output().unwrap());
    assert!(err.contains("/dev/full") && err.contains("not a regular file"), "{err}");
}

#[test]
fn sigterm_and_sigint_mid_sweep_leave_whole_lines_and_a_resume_finishes() {
    let (reference, _) = reference();
    for (signal, name) in [(libc::SIGTERM, "term"), (libc::SIGINT, "int")] {
        let dir = tmp_dir(name);
        let out = dir.join("r.jsonl");
        let mut child = sweep_cmd(&out).stdout(Stdio::null()).stderr(Stdio::piped()).spawn().unwrap();
        wait_for_lines(&out, &mut child, 1);
        // SAFETY: kill(2) on our own child's pid.
        assert_eq!(unsafe { libc::kill(child.id() as i32, signal) }, 0);
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(128 + signal), "{name}: {:?}", o.status);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("interrupted") && err.contains("resume") && !err.contains("panicked"), "{err}");
        let kept = results(&out);
        assert!(!kept.is_empty() && kept.len() < 3, "{name}: {} lines", kept.len());
        finish(&out);
        assert_eq!(&results(&out), reference, "{name}: resumed sweep differs");
    }
}

#[test]
fn a_second_sweep_on_the_same_results_file_is_refused() {
    let (reference, _) = reference();
    let dir = tmp_dir("lock");
    let out = dir.join("r.jsonl");
    let mut first = sweep_cmd(&out).stdout(Stdio::null()).stderr(Stdio::null()).spawn().unwrap();
    let start = Instant::now();
    while !out.exists() {
        assert!(first.try_wait().unwrap().is_none() && start.elapsed() < Duration::from_secs(60));
        std::thread::sleep(Duration::from_millis(10));
    }
    let err = one_line_error(&sweep_cmd(&out).output().unwrap());
    assert!(err.contains("r.jsonl") && err.contains("locked"), "{err}");
    assert!(first.wait().unwrap().success());
    assert_eq!(&results(&out), reference, "the refused sweep left its mark");
}

#[test]
fn weights_changed_between_a_sweep_and_its_resume_are_refused_by_hash() {
    let dir = tmp_dir("weights");
    std::fs::create_dir_all(dir.join("w")).unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::fs::copy(root.join("weights/ggcnn.bpk"), dir.join("w/ggcnn.bpk")).unwrap();
    let args = ["batch", "--scene", "single", "--trials", "1", "--seed", "10", "--grasp", "ggcnn", "--weights-dir", "w", "--quiet", "--out", "r.jsonl"];
    let o = sim(&args, &dir);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let before = std::fs::read_to_string(dir.join("r.jsonl")).unwrap();
    // The same net and weights, re-tagged: a valid file with other bytes.
    let dev = burn::tensor::Device::flex();
    let mut net = graspsim::nets::weights::load("ggcnn", &dir.join("w/ggcnn.bpk"), &dev).unwrap();
    net.trained_on = Some("elsewhere".into());
    graspsim::nets::weights::save(&net, &dir.join("w/ggcnn.bpk")).unwrap();
    let err = one_line_error(&sim(&args, &dir));
    assert!(err.contains("r.jsonl:1") && err.contains("another sweep") && err.contains("weights"), "{err}");
    assert_eq!(std::fs::read_to_string(dir.join("r.jsonl")).unwrap(), before);
}

#[test]
fn training_killed_while_writing_a_checkpoint_resumes_from_the_previous_one() {
    let dir = tmp_dir("train");
    let g = graspsim::dataset::generate::GenSpec {
        scene: "single".into(),
        count: 4,
        seed: 1_000_900,
        split: graspsim::tools::Split::Seen,
        objects: None,
        rgb: false,
        views: 2,
        check_every: 0,
        sensor: graspsim::sensor::SensorSpec::resolve("d435").unwrap(),
        randomise: false,
        verify: None,
        layout: graspsim::dataset::loader::Layout::Cornell,
    };
    graspsim::dataset::generate::generate(&g, &dir.join("data"), &|_| {}).unwrap();
    let train = |epochs: &str, crash: Option<&str>| {
        let mut c = Command::new(SIM);
        c.args(["train", "--net", "ggcnn", "--data", "data", "--batch", "2", "--crop", "96", "--steps-per-epoch", "2", "--max-val", "2"])
            .args(["--epochs", epochs, "--out", "w.bpk"])
            .current_dir(&dir);
        if let Some(point) = crash {
            c.env("GRASPSIM_CRASH_AT", point);
        }
        c.output().unwrap()
    };
    let o = train("1", None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let best_after_1 = std::fs::read(dir.join("w.bpk")).unwrap();
    // Killed after writing epoch 2's model, before its optimiser and state.
    let o = train("2", Some("checkpoint-model-written"));
    assert!(!o.status.success(), "the crash hook did not fire");
    let ck = graspsim::training::checkpoint::Checkpoint::for_output(&dir.join("w.bpk"));
    let state = ck.load_state().unwrap();
    assert_eq!(state.epochs_done, 1, "the checkpoint must still name epoch 1");
    graspsim::nets::weights::load("ggcnn", &ck.model_path(&state), &burn::tensor::Device::flex()).expect("epoch 1's model loads");
    graspsim::nets::weights::load("ggcnn", &dir.join("w.bpk"), &burn::tensor::Device::flex()).expect("--out still loads");
    assert_eq!(std::fs::read(dir.join("w.bpk")).unwrap(), best_after_1, "--out changed by a run that died before validating");
    // The rerun resumes from epoch 1 and finishes.
    let o = train("2", None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout).to_string() + &String::from_utf8_lossy(&o.stderr);
    assert!(text.contains("resumed after epoch 1"), "{text}");
    assert_eq!(ck.load_state().unwrap().epochs_done, 2);
    let files: Vec<String> = std::fs::read_dir(&ck.dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert!(!files.iter().any(|f| f.contains(".e1.")), "epoch 1's files not cleaned up: {files:?}");
}

#[test]
fn an_attempt_past_the_wall_clock_guard_is_a_timeout_and_the_batch_goes_on() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let o = sim(&["run", "--scene", "single", "--seed", "10", "--grasp", "oracle", "--wall-limit", "0.001", "--json"], root);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let a = &v["attempts"][0];
    assert_eq!((a["reason"].as_str(), a["cause"].as_str()), (Some("timeout"), Some("wall_clock")), "{a}");
    let dir = tmp_dir("wall");
    let o = sim(&["batch", "--scene", "single", "--trials", "2", "--seed", "10", "--grasp", "oracle", "--wall-limit", "0.001", "--quiet", "--out", "r.jsonl"], &dir);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let lines = results(&dir.join("r.jsonl"));
    assert_eq!(lines.len(), 2);
    for l in &lines {
        assert_eq!(l["attempts"][0]["cause"], "wall_clock", "{l}");
    }
    let err = one_line_error(&sim(&["run", "--scene", "single", "--grasp", "oracle", "--wall-limit", "0"], root));
    assert!(err.contains("--wall-limit"), "{err}");
}
