//! The verified oracle (`--grasp oracle-verified`, issue 19) in closed loop: it searches each
//! attempt's scene for a candidate the free gripper holds and servos to it, carrying the grasp
//! with its tool. Development seeds (docs/benchmark.md), exact depth. Each floor sits more than
//! its sampling error below what was measured.
mod common;

use graspsim::cli::run::{trial, RunArgs};
use graspsim::trial::{Reason, TrialResult};

fn run(scene: &str, seeds: std::ops::Range<u64>, f: impl Fn(&mut RunArgs) + Sync) -> Vec<TrialResult> {
    common::trials(scene, "oracle-verified", seeds, f)
}

fn successes(results: &[TrialResult]) -> usize {
    results.iter().filter(|r| r.attempts.first().is_some_and(|a| a.success)).count()
}

fn failures(results: &[TrialResult]) -> Vec<(u64, Option<Reason>, String)> {
    results.iter().filter(|r| !r.attempts[0].success).map(|r| (r.seed, r.attempts[0].reason, r.attempts[0].detail.clone())).collect()
}

/// Measured 60/60 on seeds 1-60 (the analytic oracle: 54/60, `closed_loop.rs`). At a rate of
/// 0.97, 20 trials have σ 0.76, so the floor of 18 is 2.6σ below; at the oracle's 90 % it fails
/// about half the time, at 80 % nearly always.
#[test]
fn verified_oracle_grasps_seen_single_tools() {
    let results = run("single", 1..21, |_| {});
    let ok = successes(&results);
    assert!(ok >= 18, "{ok}/20 succeeded (measured 20/20): {:?}", failures(&results));
    assert!(results.iter().all(|r| r.grasp == "oracle-verified"));
}

/// The grasp is kept in its tool's frame, so a tool slid 3-8 cm and turned up to 30° during the
/// approach is still grasped; predicted once (open loop) it is not. Measured 10/10 closed and
/// 1/10 open on seeds 1-10 (20/20 closed on seeds 1-20).
#[test]
fn verified_grasps_follow_a_moved_tool() {
    let closed = run("single", 1..11, |a| {
        a.src.split = Some(graspsim::tools::Split::Unseen);
        a.options.move_object = true;
    });
    let open = run("single", 1..11, |a| {
        a.src.split = Some(graspsim::tools::Split::Unseen);
        a.options.move_object = true;
        a.options.open_loop = true;
    });
    let (c, o) = (successes(&closed), successes(&open));
    assert!(c >= 8, "closed loop, tool moved: {c}/10 (measured 10/10): {:?}", failures(&closed));
    assert!(c >= o + 4, "closed {c}/10 against open {o}/10 (measured 10 against 1)");
}

/// Clutter of 6 on two of the seeds of `oracle_clutter_clears_at_least_a_third_of_three_piles`,
/// where the analytic oracle cleared 7/12 (6/6, 1/6). Measured 12/12 (and 6/6 on seed 5); piles
/// fail together, so the floor of 9 leaves room for a pile losing three and still sits above
/// the analytic oracle.
#[test]
fn verified_oracle_clears_clutter() {
    let results = run("clutter", 3..5, |_| {});
    let cleared: usize = results.iter().map(|r| r.cleared).sum();
    let why: Vec<_> = results.iter().map(|r| (r.seed, r.attempts.iter().map(|a| (a.tool.clone(), a.reason, a.detail.clone())).collect::<Vec<_>>())).collect();
    assert!(cleared >= 9, "cleared {cleared}/12 (measured 12/12): {why:?}");
    // It never gives up on a pile that still has a tool it could hold: a no-grasp attempt says
    // that every candidate was tried.
    for r in &results {
        for a in r.attempts.iter().filter(|a| a.reason == Some(Reason::NoGrasp)) {
            assert!(a.detail.starts_with("no candidate held"), "seed {}: {}", r.seed, a.detail);
        }
    }
}

#[test]
fn same_seed_same_verified_grasp() {
    let a = trial(&RunArgs::new("single", 4, "oracle-verified")).unwrap();
    let b = trial(&RunArgs::new("single", 4, "oracle-verified")).unwrap();
    let (ga, gb) = (a.attempts[0].grasp.expect("a grasp"), b.attempts[0].grasp.expect("a grasp"));
    assert_eq!(ga.position, gb.position);
    assert_eq!((ga.yaw, ga.opening, ga.floor_z), (gb.yaw, gb.opening, gb.floor_z));
    assert_eq!(a.attempts[0].success, b.attempts[0].success);
}

#[test]
fn a_fixed_mjcf_scene_is_a_clear_error() {
    let e = trial(&RunArgs::new("bar", 0, "oracle-verified")).err().expect("a fixed scene is refused").to_string();
    assert!(e.contains("oracle-verified") && e.contains("bar") && !e.contains('\n'), "{e}");
}
