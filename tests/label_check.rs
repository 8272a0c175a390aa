//! The physics label checker (issue 19): the 2F-85 alone on its gantry (`--robot hand`) holds
//! a steel bar grasped at its middle, not one grasped off its end, and gives the same verdict
//! for the same candidate and seed.
use graspsim::grasp::world_grasp::WorldGrasp;
use graspsim::scenes::cli::SceneSource;
use graspsim::scenes::World;
use graspsim::trial::label_check::{check, CheckConfig};

fn bar_with_hand() -> World {
    let src = SceneSource { scene: "bar".into(), robot: "hand".parse().unwrap(), ..Default::default() };
    World::open(&src).unwrap()
}

/// Across the bar (150 mm long, lying along y at x = 0.5), `along` metres from its middle.
fn across_bar(along: f64) -> WorldGrasp {
    WorldGrasp { position: [0.5, along, 0.002], yaw: 0.0, opening: 0.03, floor_z: 0.0, quality: 1.0, pixel: Default::default() }
}

#[test]
fn the_hand_holds_a_bar_grasped_at_its_middle_and_not_off_its_end() {
    let world = bar_with_hand();
    assert_eq!(world.robot.dof(), 4);
    let cfg = CheckConfig::default();
    // Measured: 5/5 at the middle, 0/5 with the 22 mm pads 4 mm beyond the bar's end.
    let middle = check(&world, &across_bar(0.0), 0, 1, &cfg).unwrap();
    assert!(middle.held[0] && middle.quality() >= 0.8, "middle: {:?}", middle.held);
    let off_end = check(&world, &across_bar(0.09), 0, 1, &cfg).unwrap();
    assert!(!off_end.held[0] && off_end.quality() <= 0.2, "off the end: {:?}", off_end.held);
}

#[test]
fn the_same_candidate_and_seed_give_the_same_verdict() {
    let world = bar_with_hand();
    // Where the pads half overlap the bar's end the tries disagree (3/5 measured on seed 1), so the
    // verdict depends on every perturbation and every step.
    let cfg = CheckConfig::default();
    let a = check(&world, &across_bar(0.085), 0, 7, &cfg).unwrap();
    let b = check(&world, &across_bar(0.085), 0, 7, &cfg).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.held.len(), cfg.tries);
}

#[test]
fn the_oracles_labels_on_single_tools_mostly_hold() {
    use graspsim::dataset::label_precision::{run, summarize, PrecisionSpec};
    // Training-set seeds (those `sim dataset` uses), not the benchmark's. Measured on scenes
    // 1,000,000..1,000,010: 49 of 50 labels held as labelled.
    let spec = PrecisionSpec {
        scene: "single".into(),
        split: graspsim::tools::Split::Seen,
        objects: None,
        seed: 1_000_000,
        scenes: 2,
        per_image: 5,
        check: CheckConfig { tries: 2, ..Default::default() },
        jobs: 2,
        verified: None,
    };
    let scenes = run(&spec, &|| {}).unwrap();
    let s = summarize(&scenes);
    assert_eq!((s.scenes, s.scenes_failed, s.labels), (2, 0, 10));
    assert!(s.as_labelled >= 0.7, "{s:?}");
    // Scene order and verdicts do not depend on the number of jobs.
    let one = run(&PrecisionSpec { jobs: 1, ..spec }, &|| {}).unwrap();
    assert_eq!(serde_json::to_string(&one).unwrap(), serde_json::to_string(&scenes).unwrap());
}

#[test]
fn verified_labels_hold_when_checked_again() {
    use graspsim::dataset::label_precision::{run, summarize, PrecisionSpec};
    use graspsim::dataset::verify::VerifyConfig;
    // Each label is re-derived from its rectangle as written, placed again and tried with seeds
    // other than the ones that verified it. Measured on scenes 1,000,000..1,000,020: see
    // results/labels/single-seen-verified.jsonl.
    let spec = PrecisionSpec {
        scene: "single".into(),
        split: graspsim::tools::Split::Seen,
        objects: None,
        seed: 1_000_001,
        scenes: 2,
        per_image: 3,
        check: CheckConfig { tries: 2, ..Default::default() },
        jobs: 2,
        verified: Some(VerifyConfig::default()),
    };
    let s = summarize(&run(&spec, &|| {}).unwrap());
    assert_eq!((s.scenes, s.scenes_failed), (2, 0));
    assert!(s.labels >= 4, "{s:?}");
    assert!(s.as_labelled >= 0.75, "{s:?}");
}
