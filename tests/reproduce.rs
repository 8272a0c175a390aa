//! The papers' reproduce scripts run end to end on a tiny configuration, and their results
//! directories render as the paper's table.
use std::path::Path;
use std::process::Command;

mod common;

#[test]
fn reproduce_002_runs_end_to_end_and_renders_the_papers_table() {
    let root = std::env::temp_dir().join(format!("graspsim-reproduce-002-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let out = root.join("out");
    let status = Command::new("scripts/reproduce-002.sh")
        .arg(&out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("SIM", env!("CARGO_BIN_EXE_sim"))
        .envs([("COUNT", "8"), ("UNSEEN", "4"), ("EPOCHS", "1"), ("STEPS", "2"), ("BATCH", "2"), ("TRIALS", "2"), ("JOBS", "1")])
        .env("DATA", root.join("data"))
        .env("WEIGHTS", root.join("weights"))
        .status()
        .unwrap();
    assert!(status.success(), "scripts/reproduce-002.sh failed: {status}");
    for f in ["eval-image.json", "eval-object.json", "train-state.json", "paper.json", "single-unseen.jsonl"] {
        assert!(out.join(f).exists(), "no {f}");
    }
    assert_eq!(common::results(&out.join("single-unseen.jsonl")).len(), 2);
    let table = graspsim::benchmark::tables::block(&[out.clone()]).unwrap();
    for says in ["paper 002", "| image-wise | 88.7 % |", "| object-wise | 87.2 % | ", "/4 (", "Training: 1 epochs, 2 steps", "| single-unseen | regressor |", "| `results/standard/single-unseen` | hggcnn-s |"] {
        assert!(table.contains(says), "the table lacks {says:?}:\n{table}");
    }
    // A paper file with a field the format does not have is an error naming the file.
    std::fs::write(out.join("paper.json"), r#"{"paper": "002", "titel": "x"}"#).unwrap();
    let e = graspsim::benchmark::tables::block(&[out.clone()]).err().unwrap();
    assert!(e.contains("paper.json") && e.contains("titel"), "{e}");
    assert!(Path::new(env!("CARGO_MANIFEST_DIR")).join("benchmarks/papers/002.json").exists());
}

#[test]
fn reproduce_003_runs_end_to_end_and_renders_the_papers_table() {
    let out = std::env::temp_dir().join(format!("graspsim-reproduce-003-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let status = Command::new("scripts/reproduce-003.sh")
        .arg(&out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("SIM", env!("CARGO_BIN_EXE_sim"))
        .envs([("TRIALS", "1"), ("GRADED", "1"), ("JOBS", "2")])
        .status()
        .unwrap();
    assert!(status.success(), "scripts/reproduce-003.sh failed: {status}");
    for f in ["open-loop-z-half.jsonl", "closed-loop-z-half.jsonl", "graded-open-loop-z-half.jsonl"] {
        let lines = common::results(&out.join(f));
        assert_eq!(lines.len(), 2, "{f}: one trial per net");
        assert!(lines.iter().all(|l| l["placement"] == "z-half"), "{f}");
    }
    assert!(common::results(&out.join("open-loop-z-half.jsonl")).iter().all(|l| l["open_loop"] == true));
    let graded = common::results(&out.join("graded-closed-loop.jsonl"));
    assert_eq!(graded.len(), 4, "ggcnn, ggcnn2, hggcnn-s and the verified oracle");
    // Seed 560000 is object 560000 mod 49 = 28 of A0..G6: difficulty E, complexity 0.
    assert!(graded.iter().all(|l| l["split"] == "graded" && l["seed"] == 560000), "{graded:?}");
    let table = graspsim::benchmark::tables::block(&[out.clone()]).unwrap();
    for says in [
        "paper 003",
        "83.9 % / 93.7 %",
        "| open-loop-z-half | ggcnn2",
        "| closed-loop-z-half | ggcnn |",
        "| `results/standard/single-unseen` | ggcnn |",
        "`graded-closed-loop`, `ggcnn2`: first-attempt success per object",
        "| A | 0/0 | 0/0 | 0/0 | 0/0 | 0/0 | 0/0 | 0/0 | — | — |",
    ] {
        assert!(table.contains(says), "the table lacks {says:?}:\n{table}");
    }
    // One grid per file and source, each with the one trial in object E0's cell (whatever it
    // found to aim at).
    let e_rows: Vec<&str> = table.lines().filter(|l| l.starts_with("| E | ")).collect();
    assert_eq!(e_rows.len(), 6, "{table}");
    assert!(e_rows.iter().all(|l| l.contains("/1 | 0/0 | 0/0 | 0/0 | 0/0 | 0/0 | 0/0 |")), "{table}");
}

#[test]
fn reproduce_000_runs_end_to_end_and_renders_the_ablation_table() {
    let root = std::env::temp_dir().join(format!("graspsim-reproduce-000-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let out = root.join("out");
    // Two of the five nets: the table still lists all five, the others "not run".
    let status = Command::new("scripts/reproduce-000.sh")
        .arg(&out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("SIM", env!("CARGO_BIN_EXE_sim"))
        .envs([("COUNT", "8"), ("UNSEEN", "4"), ("EPOCHS", "1"), ("STEPS", "1"), ("BATCH", "2"), ("CROP", "96"), ("JOBS", "1")])
        .env("NETS", "ggcnn hggcnn")
        .env("DATA", root.join("data"))
        .env("WEIGHTS", root.join("weights"))
        .status()
        .unwrap();
    assert!(status.success(), "scripts/reproduce-000.sh failed: {status}");
    for net in ["ggcnn", "hggcnn"] {
        for f in [format!("eval-image-{net}.json"), format!("eval-object-{net}.json"), format!("train-state-{net}.json")] {
            assert!(out.join(&f).exists(), "no {f}");
        }
    }
    let table = graspsim::benchmark::tables::block(&[out.clone()]).unwrap();
    for says in [
        "paper 000",
        "| `ggcnn` | image-wise | 83.8 % | ",
        "| `hggcnn` | object-wise | 92.5 % | ",
        "| `dense-ggcnn` | object-wise | 92.1 % | not run |",
        "Object-wise, by tool type (images, then accuracy per net):",
        "| tool type | images | `ggcnn` | `hggcnn` |",
        "Training `hggcnn`: 1 epochs, 1 steps",
    ] {
        assert!(table.contains(says), "the table lacks {says:?}:\n{table}");
    }
    assert!(Path::new(env!("CARGO_MANIFEST_DIR")).join("benchmarks/papers/000.json").exists());
}

#[test]
fn reproduce_001_runs_end_to_end_and_renders_the_encoder_decoder_table() {
    let root = std::env::temp_dir().join(format!("graspsim-reproduce-001-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let out = root.join("out");
    let script = |variants: &str| {
        Command::new("scripts/reproduce-001.sh")
            .arg(&out)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .env("SIM", env!("CARGO_BIN_EXE_sim"))
            .envs([("COUNT", "8"), ("UNSEEN", "4"), ("EPOCHS", "1"), ("STEPS", "1"), ("BATCH", "2"), ("CROP", "96")])
            .envs([("TRIALS", "1"), ("CLUTTER", "0"), ("JOBS", "2")])
            .env("VARIANTS", variants)
            .env("DATA", root.join("data"))
            .env("WEIGHTS", root.join("weights"))
            .output()
            .unwrap()
    };
    // A variant the script does not know stops it before any work, naming the variant.
    let bad = script("ggcnn-rgb ggcnn-rgb-sharp");
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("'ggcnn-rgb-sharp'"), "{bad:?}");
    assert!(!root.join("data").exists());

    // Four of the fourteen: the two RGB nets the closed loop runs, a depth net and a penalty.
    let run = script("ggcnn-rgb ggcnn2-rgb ggcnn-depth ggcnn-rgb-vae");
    assert!(run.status.success(), "scripts/reproduce-001.sh failed: {}", String::from_utf8_lossy(&run.stderr));
    for v in ["ggcnn-rgb", "ggcnn2-rgb", "ggcnn-depth", "ggcnn-rgb-vae"] {
        for f in [format!("eval-object-{v}.json"), format!("train-state-{v}.json")] {
            assert!(out.join(&f).exists(), "no {f}");
        }
    }
    // The closed loop's two nets are kept with the results; the others are not.
    let kept: Vec<String> = std::fs::read_dir(out.join("weights")).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    assert_eq!(kept.len(), 2, "{kept:?}");
    assert!(kept.contains(&"ggcnn.bpk".into()) && kept.contains(&"ggcnn2.bpk".into()), "{kept:?}");
    let state: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("train-state-ggcnn-rgb.json")).unwrap()).unwrap();
    assert_eq!(state["steps"], 1, "{state}");
    for pipeline in ["open-loop", "closed-loop"] {
        for scenario in ["single-seen", "single-unseen"] {
            let lines = common::results(&out.join(format!("{scenario}-rgb-colour-seg-{pipeline}.jsonl")));
            assert_eq!(lines.len(), 2, "{scenario} {pipeline}: one trial per net");
            assert!(lines.iter().all(|l| l["height"] == "colour-seg" && l["open_loop"] == (pipeline == "open-loop")), "{lines:?}");
        }
    }
    let table = graspsim::benchmark::tables::block(&[out.clone()]).unwrap();
    for says in [
        "paper 001",
        "| `ggcnn-rgb` | object-wise | 79.0 % | ",
        "| `ggcnn2-rgb-contractive` | object-wise | 98.0 % | not run |",
        "| `ggcnn-depth` | object-wise | — | ",
        "Training `ggcnn-rgb-vae`: 1 epochs, 1 steps",
        "| single-unseen-rgb-colour-seg-open-loop | ggcnn2 |",
        "| `results/standard/clutter-6-unseen` | hggcnn-s |",
    ] {
        assert!(table.contains(says), "the table lacks {says:?}:\n{table}");
    }
    assert!(!table.contains("by tool type"), "paper 001's table has no per-type breakdown:\n{table}");

    // A second run finds every variant's results and trains nothing again.
    let log = || std::fs::read_to_string(out.join("train-ggcnn-rgb.log")).unwrap();
    let before = log();
    let again = script("ggcnn-rgb ggcnn2-rgb ggcnn-depth ggcnn-rgb-vae");
    assert!(again.status.success(), "{}", String::from_utf8_lossy(&again.stderr));
    assert_eq!(log(), before, "the second run trained ggcnn-rgb again");

    // Without the kept weights the closed loop cannot run, and says what to do.
    std::fs::remove_file(out.join("weights/ggcnn2.bpk")).unwrap();
    let missing = script("ggcnn-rgb");
    assert_eq!(missing.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("weights/ggcnn2.bpk"), "{missing:?}");
}

#[test]
fn reproduce_labels_trains_on_both_labellings_of_the_same_images_and_renders_the_study() {
    let root = std::env::temp_dir().join(format!("graspsim-reproduce-labels-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let (out, data) = (root.join("out"), root.join("data"));
    let status = Command::new("scripts/reproduce-labels.sh")
        .arg(&out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("SIM", env!("CARGO_BIN_EXE_sim"))
        .envs([("COUNT", "5"), ("UNSEEN", "4"), ("EPOCHS", "1"), ("STEPS", "1"), ("BATCH", "2"), ("CROP", "96"), ("JOBS", "1")])
        .envs([("NETS", "ggcnn"), ("TRIALS", "1"), ("SETS", "2"), ("EMA", "0.9"), ("WIDTH_WEIGHT", "4"), ("WIDTH_LOSS", "grasps"), ("MAX_VAL", "1")])
        .env("DATA", &data)
        .env("WEIGHTS", root.join("weights"))
        .status()
        .unwrap();
    assert!(status.success(), "scripts/reproduce-labels.sh failed: {status}");
    for set in ["single-seen", "single-unseen"] {
        // The two labellings are of the same images, to the bit; only the verified index says
        // what its checker did.
        let (oracle, verified) = (data.join("oracle").join(set), data.join("verified").join(set));
        for view in 0..4 {
            let seed = if set == "single-seen" { 1_000_000 } else { 2_000_000 };
            let name = format!("s{seed:08}v{view}d.tiff");
            assert_eq!(std::fs::read(oracle.join(&name)).unwrap(), std::fs::read(verified.join(&name)).unwrap(), "{set}/{name}");
        }
        let index = |dir: &Path| -> serde_json::Value { serde_json::from_str(&std::fs::read_to_string(dir.join("index.json")).unwrap()).unwrap() };
        assert!(index(&oracle)["verify"].is_null(), "{set}");
        assert!(index(&verified)["verify"]["candidates"].as_u64().unwrap() > 0, "{set}");
    }
    // A second training set, from its own scene seeds, for both labellings, and both sets trained on.
    for labels in ["oracle", "verified"] {
        assert!(data.join(labels).join("single-seen-2").join("s01100000v0d.tiff").exists(), "{labels}: no second set");
    }
    let log = std::fs::read_to_string(out.join("train-ggcnn-verified.log")).unwrap();
    assert!(log.contains("trained ggcnn on 8 images"), "{log}");
    assert!(log.contains("(1 validating)"), "MAX_VAL=1 did not reach sim train: {log}");
    let study = std::fs::read_to_string(out.join("study.json")).unwrap();
    assert!(study.contains("on the first 1 held-out images"), "the study does not say how many images validated: {study}");
    for f in ["eval-dev-ggcnn-verified.json", "eval-object-ggcnn-oracle-on-oracle.json", "eval-object-ggcnn-oracle-on-verified.json", "eval-object-ggcnn-verified-on-oracle.json", "eval-object-ggcnn-verified-on-verified.json", "eval-object-ggcnn-verified-on-verified-fresh.json", "eval-object-ggcnn-verified-on-verified-fresh-dihedral.json", "eval-object-ggcnn-verified-on-verified-fresh2-dihedral.json", "train-state-ggcnn-verified.json", "single-unseen-ggcnn-oracle.jsonl", "single-unseen-ggcnn-verified.jsonl", "study.json"] {
        assert!(out.join(f).exists(), "no {f}");
    }
    let table = graspsim::benchmark::tables::block(&[out.clone()]).unwrap();
    for says in [
        "issue 19's label study",
        "| net | trained on | object-wise, `oracle` labels | 95 % CI | object-wise, `verified` labels | 95 % CI |",
        "| `ggcnn` | `verified` | ",
        "seen single-tool set (d435 depth, 2 sets of 5 images, each from its own scenes)",
        "seed 1, 1 epochs, the width map's error weighted 4× and averaged over the labelled grasp pixels only,",
        "the best-validating epoch of the weights' moving average (EMA, decay 0.9 per step)",
        "Training `ggcnn` on `oracle` labels: 1 epochs, 1 steps",
        "Closed loop (each row group a results file of this directory, by its name)",
        "single-unseen-ggcnn-verified",
    ] {
        assert!(table.contains(says), "the table lacks {says:?}:\n{table}");
    }
    let state = std::fs::read_to_string(out.join("train-state-ggcnn-verified.json")).unwrap();
    assert!(state.contains("\"ema\": 0.9") && state.contains("val_live"), "not trained with an average:\n{state}");
    assert!(state.contains("\"width_pixels\": \"grasps\""), "WIDTH_LOSS=grasps did not reach sim train:\n{state}");
    assert!(!table.contains("`hggcnn-s`"), "a net this run did not train is in its table:\n{table}");
    // Several runs of the study: a row per run and net, with the settings its checkpoint recorded.
    let runs = graspsim::benchmark::tables::block(&[out.clone(), out.clone()]).unwrap();
    let row = "| out | `ggcnn` | `verified` | 1 | 4, grasp pixels | EMA 0.9 | 1, 1 | ";
    assert_eq!(runs.matches(&format!("{row}1 | ")).count(), 2, "no row {row:?} per run:\n{runs}");
    assert_eq!(runs.matches(&format!("{row}8 (dihedral) | ")).count(), 2, "no row of the 8 views' scores per run:\n{runs}");
    assert!(!runs.contains("4 (flips)"), "a row of views the run was not scored with:\n{runs}");
    let tta: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("eval-object-ggcnn-verified-on-verified-dihedral.json")).unwrap()).unwrap();
    assert_eq!((tta["views"].as_str(), tta["nets"].as_u64()), (Some("dihedral"), Some(1)), "{tta}");
    assert!(runs.contains("| development, image-wise |") && runs.contains("right but for the opening"), "{runs}");
    // The fresh test sets' scores, a column pair per set and labelling, on every row of the run.
    for set in ["fresh", "fresh2"] {
        assert!(runs.contains(&format!(" set `{set}`, `oracle` labels | 95 % CI | set `{set}`, `verified` labels | 95 % CI |")), "no columns of set {set}:\n{runs}");
    }
    let dihedral_row = runs.lines().find(|l| l.starts_with(&format!("{row}8 (dihedral) | "))).unwrap();
    assert_eq!(dihedral_row.matches("not run").count(), 0, "a score of the 8 views is missing: {dihedral_row}");
    assert_eq!(dihedral_row.matches(" | ").count(), runs.lines().nth(2).unwrap().matches(" | ").count(), "the row's cells do not fill the header's columns:\n{runs}");
    let e = graspsim::benchmark::tables::block(&[out.clone(), root.join("data")]).err().expect("a directory that is no run");
    assert!(e.contains("label-study directories"), "{e}");
    std::fs::write(out.join("study.json"), r#"{"title": "x", "recipe": "y", "nets": [], "labels": []}"#).unwrap();
    let e = graspsim::benchmark::tables::block(&[out.clone()]).err().unwrap();
    assert!(e.contains("study.json") && e.contains("nets"), "{e}");
}
