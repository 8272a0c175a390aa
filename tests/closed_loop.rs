//! Closed-loop grasping with the oracle: success rates over seeded trials (floors, not the
//! measured numbers), the dynamic experiment, determinism and failure reporting.
use graspsim::cli::run::{trial, RunArgs};
use graspsim::trial::{Reason, TrialResult};

fn successes(results: &[TrialResult]) -> usize {
    results.iter().filter(|r| r.attempts.first().map_or(false, |a| a.success)).count()
}

fn run_many(seeds: std::ops::Range<u64>, f: impl Fn(&mut RunArgs) + Sync) -> Vec<TrialResult> {
    // Two worker threads, each with its own renderer: the test machine has two cores.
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
                            let mut args = RunArgs::new("single", seed, "oracle");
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

#[test]
fn oracle_single_seen_tools_succeed_at_least_90_percent() {
    let results = run_many(1..31, |_| {});
    let ok = successes(&results);
    assert!(ok >= 27, "{ok}/30 single-tool trials succeeded");
    for r in &results {
        let a = &r.attempts[0];
        assert!(a.sim_time_s > 0.0 && a.control_steps > 0);
        if a.success {
            assert!(a.reason.is_none());
        }
    }
}

#[test]
fn oracle_clutter_clears_at_least_four_of_six() {
    let r = trial(&RunArgs::new("clutter", 3, "oracle")).unwrap();
    assert_eq!(r.objects, 6);
    assert!(r.cleared >= 4, "cleared {}/6: {:?}", r.cleared, r.attempts.iter().map(|a| (a.tool.clone(), a.reason)).collect::<Vec<_>>());
}

#[test]
fn closed_loop_beats_open_loop_when_the_object_moves() {
    let closed = successes(&run_many(1..21, |a| a.move_object = true));
    let open = successes(&run_many(1..21, |a| {
        a.move_object = true;
        a.open_loop = true;
    }));
    assert!(closed >= 16, "closed loop with moving object: {closed}/20");
    assert!(closed >= open + 6, "closed {closed}/20 vs open {open}/20: not 30 points better");
}

fn without_timings(r: &TrialResult) -> serde_json::Value {
    let mut v = serde_json::to_value(r).unwrap();
    for a in v["attempts"].as_array_mut().unwrap() {
        a.as_object_mut().unwrap().remove("step_times");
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
    use graspsim::trial::{run_trial, AttemptConfig, TrialSpec, World};
    // The bar scene with the arm looking down from the edge of its reach and the bar on the
    // table further out, in view but beyond any top-down grasp.
    let src = graspsim::scenes::cli::SceneSource { scene: "bar".into(), seed: 0, objects: None, tool: None, split: None, load: None };
    let mut world = World::open(&src).unwrap();
    let robot = world.robot.clone();
    let mut scratch = graspsim::mujoco::Data::new(world.model.clone()).unwrap();
    let down = graspsim::robot::top_down_rotation(0.0);
    let ik = |s: &mut graspsim::mujoco::Data, x: f64, z: f64| {
        graspsim::kinematics::solve_ik(s, &robot, robot.tcp_site, &nalgebra::Point3::new(x, 0.05, z), &down, &graspsim::robot::HOME_Q).ok()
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
    let r = run_trial(&mut world, &mut Oracle, &spec).unwrap();
    assert_eq!(r.attempts[0].reason, Some(Reason::Unreachable), "{:?}", r.attempts[0]);
}

#[test]
fn an_unstable_simulation_ends_the_trial_as_unstable() {
    use graspsim::grasp::oracle::Oracle;
    use graspsim::trial::{run_trial, AttemptConfig, TrialSpec, World};
    let src = graspsim::scenes::cli::SceneSource { scene: "bar".into(), seed: 0, objects: None, tool: None, split: None, load: None };
    let mut world = World::open(&src).unwrap();
    let bar = world.objects[0].clone();
    world.data.qvel_mut()[bar.dof_adr + 2] = 1e200;
    let spec = TrialSpec { scene: "bar", seed: 0, clutter: false, attempt: AttemptConfig::default() };
    let r = run_trial(&mut world, &mut Oracle, &spec).unwrap();
    let a = &r.attempts[0];
    assert_eq!(a.reason, Some(Reason::Unstable), "{a:?}");
    assert!(a.detail.contains("unstable"), "{}", a.detail);
}
