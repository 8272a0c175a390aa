//! Tries one world grasp — e.g. the `grasp` of a trial's `sim run --json` — with the physics
//! label checker (the free 2F-85) in the trial's settled scene, as-is and under the checker's
//! seeded perturbations: was the grasp the arm executed one the checker would have labelled?
//!
//! cargo run --release --example check_grasp -- SCENE SPLIT SEED X Y Z YAW OPENING FLOOR_Z [TRIES [SHIFT_MM]]
use graspsim::grasp::world_grasp::WorldGrasp;
use graspsim::robot::arm::Arm;
use graspsim::scenes::cli::SceneSource;
use graspsim::scenes::World;
use graspsim::tools::Split;
use graspsim::trial::label_check::{check, CheckConfig};

const USAGE: &str = "usage: check_grasp SCENE seen|unseen SEED X Y Z YAW OPENING FLOOR_Z [TRIES [SHIFT_MM]] (metres, radians)";

fn main() {
    if let Err(e) = run() {
        eprintln!("check_grasp: {e}");
        std::process::exit(2);
    }
}

fn run() -> Result<(), String> {
    let a: Vec<String> = std::env::args().skip(1).collect();
    if a.len() < 9 {
        return Err(USAGE.into());
    }
    let num = |i: usize| a[i].parse::<f64>().map_err(|_| format!("argument {} '{}' is not a number; {USAGE}", i + 1, a[i]));
    let split = match a[1].as_str() {
        "seen" => Split::Seen,
        "unseen" => Split::Unseen,
        s => return Err(format!("split '{s}' is neither seen nor unseen")),
    };
    let seed = a[2].parse::<u64>().map_err(|_| format!("seed '{}' is not a whole number", a[2]))?;
    let tries = match a.get(9) {
        Some(s) => s.parse::<usize>().ok().filter(|&t| t > 0).ok_or(format!("tries '{s}' is not a positive whole number"))?,
        None => CheckConfig::default().tries,
    };
    let shift_m = match a.get(10) {
        Some(_) => num(10)? * 1e-3,
        None => CheckConfig::default().shift_m,
    };
    let src = SceneSource { scene: a[0].clone(), seed, split: Some(split), ..Default::default() };
    let world = World::open(&src).map_err(|e| e.to_string())?;
    let hand = world.with_arm(&Arm::Hand).map_err(|e| e.to_string())?;
    let grasp = WorldGrasp { position: [num(3)?, num(4)?, num(5)?], yaw: num(6)?, opening: num(7)?, floor_z: num(8)?, quality: 1.0, pixel: Default::default() };
    let cfg = CheckConfig { tries, shift_m, ..Default::default() };
    // The target is the scene's first tool: single-tool scenes have only it.
    let v = check(&hand, &grasp, 0, seed, &cfg).map_err(|e| e.to_string())?;
    println!("{:?} quality {:.2}", v.outcomes, v.quality());
    Ok(())
}
