//! Closed-loop grasping with the oracle and the shipped `hggcnn-s`: success rates over seeded
//! trials, the dynamic experiment, determinism and failure reporting.
//!
//! Every floor sits more than two binomial standard deviations (σ = √(n·p·(1−p)) at the
//! measured rate p) below what was measured on the same seeds, so float-level changes that
//! reshuffle a few chaotic trials pass and a real regression does not. The seeds are
//! development seeds (docs/benchmark.md): tuning may look at them. They were measured on exact
//! depth, so these trials run with `--sensor ideal` (`run_many_in`) unless a test says otherwise;
//! the default sensor's own test is `shipped_hggcnn_s_on_the_d435_sensor`.
mod common;

use graspsim::cli::run::{trial, RunArgs};
use graspsim::trial::{Reason, TrialResult};

fn successes(results: &[TrialResult]) -> usize {
    results.iter().filter(|r| r.attempts.first().map_or(false, |a| a.success)).count()
}

fn run_many(seeds: std::ops::Range<u64>, f: impl Fn(&mut RunArgs) + Sync) -> Vec<TrialResult> {
    run_many_in("single", "oracle", seeds, f)
}

fn run_many_in(scene: &str, grasp: &str, seeds: std::ops::Range<u64>, f: impl Fn(&mut RunArgs) + Sync) -> Vec<TrialResult> {
    common::trials(scene, grasp, seeds, f)
}

/// Measured 54/60 (seeds 1-60; failures: no_grasp 4, missed 2): p 0.90, σ 2.3 trials, so the
/// floor of 49 is 2.2σ below; a drop to 75 % (45 expected) fails.
#[test]
fn oracle_single_seen_tools_succeed_at_least_80_percent() {
    let results = run_many(1..61, |_| {});
    let ok = successes(&results);
    assert!(ok >= 49, "{ok}/60 single-tool trials succeeded (measured 54/60)");
    for r in &results {
        let a = &r.attempts[0];
        assert!(a.sim_time_s > 0.0 && a.control_steps > 0);
        if a.success {
            assert!(a.reason.is_none());
        }
    }
}

/// Measured 11/18 tools cleared over seeds 3-5 (6/6, 1/6, 4/6; 13/18 with `--hand-eye nominal`,
/// the default before): p 0.61, σ 2.1 tools, floor 6 is 2.4σ below (tools of one pile do not
/// fail independently, so the real spread is wider and this floor looser still); losing two
/// thirds of the tools fails.
#[test]
fn oracle_clutter_clears_at_least_a_third_of_three_piles() {
    let results = run_many_in("clutter", "oracle", 3..6, |_| {});
    assert!(results.iter().all(|r| r.objects == 6));
    let cleared: usize = results.iter().map(|r| r.cleared).sum();
    let why: Vec<_> = results.iter().map(|r| (r.seed, r.attempts.iter().map(|a| (a.tool.clone(), a.reason)).collect::<Vec<_>>())).collect();
    assert!(cleared >= 6, "cleared {cleared}/18 (measured 11/18): {why:?}");
}

/// The shipped `hggcnn-s` on unseen tools and exact depth, seeds 0-15: measured 16/16 with the
/// d435-trained weights, as with the exact-depth ones before them. At a rate of 0.96, 16 trials
/// expect 15.4 with σ 0.78, so the floor of 13 is 3σ below; at 70 % (11 expected) it usually fails.
#[test]
fn shipped_hggcnn_s_grasps_unseen_single_tools() {
    let weights = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("weights/hggcnn-s.bpk");
    let results = run_many_in("single", "hggcnn-s", 0..16, |a| {
        a.src.split = Some(graspsim::tools::Split::Unseen);
        a.weights = Some(weights.clone());
    });
    let ok = successes(&results);
    let failed: Vec<_> = results.iter().filter(|r| !r.attempts[0].success).map(|r| (r.seed, r.attempts[0].reason)).collect();
    assert!(ok >= 13, "{ok}/16 succeeded (measured 16/16): {failed:?}");
}

/// Measured 20/20 on these seeds with the d435 model, with the d435-trained weights and with the
/// exact-depth ones before them (18/20 with `--hand-eye nominal`: p = 0.9, σ = 1.3, so the floor
/// of 14 is 3σ below even that).
#[test]
fn shipped_hggcnn_s_on_the_d435_sensor() {
    let weights = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("weights/hggcnn-s.bpk");
    let results = run_many_in("single", "hggcnn-s", 0..20, |a| {
        a.src.split = Some(graspsim::tools::Split::Unseen);
        a.weights = Some(weights.clone());
        a.sensing = graspsim::sensor::cli::SensorArgs { sensor: "d435".into() };
    });
    assert!(results.iter().all(|r| r.sensor == "d435"));
    let ok = successes(&results);
    let failed: Vec<_> = results.iter().filter(|r| !r.attempts[0].success).map(|r| (r.seed, r.attempts[0].reason)).collect();
    assert!(ok >= 14, "{ok}/20 succeeded (measured 20/20): {failed:?}");
}

#[test]
fn closed_loop_beats_open_loop_when_the_object_moves() {
    let closed = successes(&run_many(1..21, |a| a.options.move_object = true));
    let open = successes(&run_many(1..21, |a| {
        a.options.move_object = true;
        a.options.open_loop = true;
    }));
    // Measured closed 17/20 (σ 1.6: floor 13 is 2.5σ below) and open 1/20; the measured gap of
    // 16 has σ 1.9, so requiring 6 leaves 5σ.
    assert!(closed >= 13, "closed loop with moving object: {closed}/20 (measured 17/20)");
    assert!(closed >= open + 6, "closed {closed}/20 vs open {open}/20: not 30 points better");
}

fn without_timings(r: &TrialResult) -> serde_json::Value {
    let mut v = serde_json::to_value(r).unwrap();
    for a in v["attempts"].as_array_mut().unwrap() {
        a.as_object_mut().unwrap().remove("step_times");
        a.as_object_mut().unwrap().remove("latency");
    }
    v
}

#[test]
fn same_seed_same_json_apart_from_timings() {
    let a = trial(&RunArgs::new("single", 4, "oracle")).unwrap();
    let b = trial(&RunArgs::new("single", 4, "oracle")).unwrap();
    assert_eq!(without_timings(&a), without_timings(&b));
    let c = trial(&RunArgs::new("single", 5, "oracle")).unwrap();
    assert_ne!(without_timings(&a), without_timings(&c));
}

#[test]
fn unknown_grasp_source_is_a_clear_error() {
    let e = trial(&RunArgs::new("single", 1, "telepathy")).err().unwrap();
    assert!(e.to_string().contains("unknown --grasp 'telepathy'"), "{e}");
}

#[test]
fn a_tool_out_of_reach_ends_as_unreachable() {
    use graspsim::grasp::oracle::Oracle;
    use graspsim::scenes::World;
    use graspsim::trial::{run_trial, AttemptConfig, TrialSpec};
    // The bar scene with the arm looking down from the edge of its reach and the bar on the
    // table further out, in view but beyond any top-down grasp.
    let src = graspsim::scenes::cli::SceneSource { scene: "bar".into(), seed: 0, objects: None, tool: None, split: None, load: None, randomise: false, robot: Default::default() };
    let mut world = World::open(&src).unwrap();
    let robot = world.robot.clone();
    let mut scratch = graspsim::mujoco::Data::new(world.model.clone()).unwrap();
    let down = graspsim::robot::top_down_rotation(0.0);
    let ik = |s: &mut graspsim::mujoco::Data, x: f64, z: f64| {
        graspsim::control::kinematics::solve_ik(s, &robot, robot.tcp_site, &nalgebra::Point3::new(x, 0.05, z), &down, &graspsim::robot::HOME_Q).ok()
    };
    let (look_x, look) = (0..40).map(|i| 0.95 - 0.01 * i as f64).find_map(|x| ik(&mut scratch, x, 0.35).map(|q| (x, q))).unwrap();
    // The nearest such spot, so the pads' strips around the bar stay in the picture.
    let bar_x = (10..=20).map(|k| look_x + 0.01 * k as f64).find(|&x| ik(&mut scratch, x, 0.0098).is_none()).expect("a spot out of reach");
    let bar = world.objects[0].clone();
    world.data.qpos_mut()[bar.qpos_adr] = bar_x;
    world.data.qpos_mut()[bar.qpos_adr + 1] = 0.0;
    robot.set_arm_q(&mut world.data, &look);
    world.data.forward().unwrap();
    let spec = TrialSpec { scene: "bar-far", seed: 0, clutter: false, attempt: AttemptConfig::default() };
    let r = run_trial(&mut world, &mut graspsim::grasp::source::Source::Oracle(Oracle), &spec).unwrap();
    assert_eq!(r.attempts[0].reason, Some(Reason::Unreachable), "{:?}", r.attempts[0]);
    assert_eq!(r.attempts[0].cause, Some(graspsim::trial::report::Cause::IkResidual), "{:?}", r.attempts[0]);
}

#[test]
fn an_unstable_simulation_ends_the_trial_as_unstable() {
    use graspsim::grasp::oracle::Oracle;
    use graspsim::scenes::World;
    use graspsim::trial::{run_trial, AttemptConfig, TrialSpec};
    let src = graspsim::scenes::cli::SceneSource { scene: "bar".into(), seed: 0, objects: None, tool: None, split: None, load: None, randomise: false, robot: Default::default() };
    let mut world = World::open(&src).unwrap();
    let bar = world.objects[0].clone();
    world.data.qvel_mut()[bar.dof_adr + 2] = 1e200;
    let spec = TrialSpec { scene: "bar", seed: 0, clutter: false, attempt: AttemptConfig::default() };
    let r = run_trial(&mut world, &mut graspsim::grasp::source::Source::Oracle(Oracle), &spec).unwrap();
    let a = &r.attempts[0];
    assert_eq!(a.reason, Some(Reason::Unstable), "{a:?}");
    assert!(a.detail.contains("unstable"), "{}", a.detail);
}

/// `--randomise` draws a hand–eye error the robot is not told about; `--hand-eye self-correct`
/// (table levelling and a guarded descent) is what gets the grasps back. Measured on these
/// development seeds (oracle, unseen tools, d435): nominal 3/12, self-correct 9/12 (p 0.75,
/// σ 1.5). The floor of 6 is 2σ below 9; the measured gap of 6 has σ ≈ 2.1, so requiring 2
/// leaves ~1.9σ.
#[test]
fn self_correct_survives_the_hand_eye_error_randomise_draws() {
    use graspsim::trial::hand_eye::HandEye;
    let randomised = |hand_eye: HandEye| {
        move |a: &mut RunArgs| {
            a.src.split = Some(graspsim::tools::Split::Unseen);
            a.src.randomise = true;
            a.sensing = graspsim::sensor::cli::SensorArgs { sensor: "d435".into() };
            a.options.hand_eye = hand_eye;
        }
    };
    let nominal = successes(&run_many(5000..5012, randomised(HandEye::Nominal)));
    let corrected = run_many(5000..5012, randomised(HandEye::SelfCorrect));
    assert!(corrected.iter().all(|r| r.hand_eye == HandEye::SelfCorrect && r.randomisation.is_some()));
    let ok = successes(&corrected);
    assert!(ok >= 6, "self-correct: {ok}/12 (measured 9/12)");
    assert!(ok >= nominal + 2, "self-correct {ok}/12 vs nominal {nominal}/12 (measured 9 vs 3)");
}

/// Picking out of the bin's tray with the shipped `hggcnn-s` (d435, the default sensor):
/// measured 16/24 tools over development seeds 12-15; p 0.67, σ 2.3, so the floor of 11 is 2.1σ
/// below. Without the levelled input it cleared 8/24, nearly every failure `no_grasp` (the walls
/// shift the input's mean by about a tool's height); without the grasp crop, 0 of 18 (seeds 10,
/// 12, 13): the rim's peaks won.
#[test]
fn shipped_hggcnn_s_picks_tools_out_of_the_bin() {
    let weights = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("weights/hggcnn-s.bpk");
    let results = run_many_in("bin", "hggcnn-s", 12..16, |a| {
        a.weights = Some(weights.clone());
        a.sensing = graspsim::sensor::cli::SensorArgs { sensor: "d435".into() };
    });
    assert!(results.iter().all(|r| r.objects == 6));
    let cleared: usize = results.iter().map(|r| r.cleared).sum();
    assert!(cleared >= 11, "cleared {cleared}/24 (measured 16/24)");
}
