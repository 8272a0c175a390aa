//! Clutter scene benchmark: settle time per scene and physics steps per second with 6 and
//! 12 tools (one thread). `cargo bench --bench scenes [-- SEEDS]` (default 10 seeds).
use std::time::Instant;

use graspsim::scenes::{Generated, World, SceneOptions};

fn gen(w: &World) -> &Generated {
    w.generated.as_ref().expect("a generated scene")
}

fn main() {
    let seeds: u64 = std::env::args().skip(1).find_map(|a| a.parse().ok()).unwrap_or(10);
    println!("clutter benchmark, {seeds} seeds per size, timestep 2 ms, one thread");
    println!("{:>7} {:>5} {:>10} {:>8} {:>9} {:>12} {:>11} {:>6}", "objects", "seed", "settle_s", "steps", "wall_s", "settle_st/s", "rest_st/s", "ncon");
    for n in [6usize, 12] {
        let mut settle = Vec::new();
        let mut walls = Vec::new();
        let mut fall_rate = Vec::new();
        let mut rest_rate = Vec::new();
        for seed in 1..=seeds {
            let t0 = Instant::now();
            let mut s = World::generate("clutter", seed, &SceneOptions { objects: Some(n), ..Default::default() })
                .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
            let total = t0.elapsed().as_secs_f64();
            let r = gen(&s).settle.clone().unwrap();
            // Stepping the settled pile (the state a grasp episode starts from).
            let k = 1000;
            let t1 = Instant::now();
            for _ in 0..k {
                s.step_held().unwrap();
            }
            let rest = k as f64 / t1.elapsed().as_secs_f64();
            println!(
                "{:>7} {:>5} {:>10.3} {:>8} {:>9.3} {:>12.0} {:>11.0} {:>6}",
                n, seed, r.sim_time_s, r.steps, total, r.steps_per_s, rest, s.data.ncon()
            );
            settle.push(r.sim_time_s);
            walls.push(total);
            fall_rate.push(r.steps_per_s);
            rest_rate.push(rest);
        }
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        let max = |v: &[f64]| v.iter().cloned().fold(f64::MIN, f64::max);
        println!(
            "SUMMARY objects={n}: settle {:.2} s simulated (max {:.2}), {:.2} s wall incl. compile (max {:.2}); {:.0} steps/s while settling, {:.0} steps/s settled",
            mean(&settle), max(&settle), mean(&walls), max(&walls), mean(&fall_rate), mean(&rest_rate)
        );
    }
}
