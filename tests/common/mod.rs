#![allow(dead_code)]
use std::sync::Arc;

use graspsim::mujoco::{Data, Model};
use graspsim::assets::asset_root;

/// An MJCF scene with the shared table + robot and extra world-body XML, compiled from memory.
pub fn scene_with(extra_worldbody: &str) -> Arc<Model> {
    let root = asset_root();
    let xml = format!(
        r#"<mujoco model="test">
  <include file="{}/models/table.xml"/>
  <include file="{}/models/ur5_2f85.xml"/>
  <worldbody>{extra_worldbody}</worldbody>
</mujoco>"#,
        root.display(),
        root.display()
    );
    Arc::new(Model::from_xml_str(&xml, "test scene").unwrap_or_else(|e| panic!("{e}")))
}

pub fn body_pos(d: &Data, b: usize) -> nalgebra::Point3<f64> {
    let p = &d.xpos()[3 * b..3 * b + 3];
    nalgebra::Point3::new(p[0], p[1], p[2])
}

/// Runs the `sim` binary of the test's build in `dir`.
pub fn sim(args: &[&str], dir: &std::path::Path) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_sim")).args(args).current_dir(dir).output().unwrap()
}

/// The one-line `error: …` a failed `sim` printed (asserting it failed, in one line, without a panic).
pub fn one_line_error(out: &std::process::Output) -> String {
    assert!(!out.status.success(), "expected failure, stdout: {}", String::from_utf8_lossy(&out.stdout));
    let err = String::from_utf8_lossy(&out.stderr).trim().to_string();
    assert_eq!(err.lines().count(), 1, "not one line: {err}");
    assert!(err.starts_with("error: ") && !err.contains("panicked"), "{err}");
    err
}

/// The lines of a results file without wall-clock timings (`wall_s`, `step_times`, `latency`),
/// sorted by trial index.
pub fn results(path: &std::path::Path) -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut v: Vec<serde_json::Value> = text
        .lines()
        .map(|l| {
            let mut v: serde_json::Value = serde_json::from_str(l).unwrap_or_else(|e| panic!("{}: {e}: {l}", path.display()));
            v.as_object_mut().unwrap().remove("wall_s");
            for a in v["attempts"].as_array_mut().unwrap() {
                a.as_object_mut().unwrap().remove("step_times");
                a.as_object_mut().unwrap().remove("latency");
            }
            v
        })
        .collect();
    v.sort_by_key(|v| v["trial"].as_u64().unwrap());
    v
}

/// Closed-loop trials of `grasp` on `scene` for each seed, on exact depth unless `f` says
/// otherwise, split over two worker threads (each with its own renderer: the test machine has
/// two cores); results in seed order.
pub fn trials(scene: &str, grasp: &str, seeds: std::ops::Range<u64>, f: impl Fn(&mut graspsim::cli::run::RunArgs) + Sync) -> Vec<graspsim::trial::TrialResult> {
    use graspsim::cli::run::{trial, RunArgs};
    let seeds: Vec<u64> = seeds.collect();
    let chunks: Vec<Vec<u64>> = seeds.chunks(seeds.len().div_ceil(2)).map(|c| c.to_vec()).collect();
    std::thread::scope(|s| {
        let handles: Vec<_> = chunks
            .iter()
            .map(|chunk| {
                let f = &f;
                s.spawn(move || {
                    chunk
                        .iter()
                        .map(|&seed| {
                            let mut args = RunArgs::new(scene, seed, grasp);
                            args.sensing = graspsim::sensor::cli::SensorArgs::ideal();
                            f(&mut args);
                            trial(&args).unwrap_or_else(|e| panic!("seed {seed}: {e}"))
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles.into_iter().flat_map(|h| h.join().unwrap()).collect()
    })
}
