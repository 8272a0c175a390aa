//! The physics label checker (issue 19), in the spirit of the Jacquard dataset's simulated
//! trials: a grasp candidate is tried by the 2F-85 alone on its gantry (`--robot hand`: the
//! same gripper, pads and drive as on the arms, and no arm) in the scene as it lies: descend,
//! close, lift, shake. Each candidate is tried several times under small seeded perturbations
//! of its position, angle and opening; its quality is the share of tries that held.
use nalgebra::Point3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::judge::held_object;
use crate::control::kinematics::solve_ik;
use crate::control::motion::{hold, move_joints};
use crate::sensor::draw::gaussian;
use crate::grasp::world_grasp::WorldGrasp;
use crate::mujoco::MjError;
use crate::robot::gripper::GRASP_TCP_ABOVE_FLOOR;
use crate::robot::{top_down_rotation, MAX_OPENING};
use crate::scenes::World;

#[derive(Debug, Clone, Copy)]
pub struct CheckConfig {
    /// Tries per candidate: the first as labelled, the rest perturbed.
    pub tries: usize,
    /// Standard deviations of the perturbations: position (m, each horizontal axis), closing
    /// angle (rad) and opening (m).
    pub shift_m: f64,
    pub turn_rad: f64,
    pub opening_m: f64,
    /// How high the tool is lifted, m; it must come up at least 80 % of this.
    pub lift_m: f64,
    /// Shake it after lifting: ±`shake_m` along the closing direction's normal and back, twice.
    pub shake_m: f64,
}

impl Default for CheckConfig {
    fn default() -> Self {
        CheckConfig { tries: 5, shift_m: 0.002, turn_rad: 0.05, opening_m: 0.003, lift_m: 0.10, shake_m: 0.03 }
    }
}

/// How one try ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TryOutcome {
    /// The tool was between the pads, lifted, after the shake.
    Held,
    /// The pads came up with another tool.
    OtherTool,
    /// The tool was not between the pads at the end (slipped out, or never pinched).
    Dropped,
    /// The gantry cannot reach the pose (outside its travel).
    Unreachable,
}

/// What the checker found for one candidate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    /// Per try, whether the tool was still between the pads, lifted, after the shake.
    pub held: Vec<bool>,
    pub outcomes: Vec<TryOutcome>,
}

impl Verdict {
    /// Share of tries that held.
    pub fn quality(&self) -> f64 {
        if self.held.is_empty() {
            return 0.0;
        }
        self.held.iter().filter(|&&h| h).count() as f64 / self.held.len() as f64
    }
}

/// Try `grasp` on object `target` of `world` (which must carry the hand: `Arm::Hand`). The
/// world is not changed; the same grasp, target and seed give the same verdict.
pub fn check(world: &World, grasp: &WorldGrasp, target: usize, seed: u64, cfg: &CheckConfig) -> Result<Verdict, MjError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut outcomes = Vec::with_capacity(cfg.tries);
    for k in 0..cfg.tries {
        let (dx, dy, dyaw, dopen) = if k == 0 {
            (0.0, 0.0, 0.0, 0.0)
        } else {
            let mut d = || gaussian(&mut rng) as f64;
            (cfg.shift_m * d(), cfg.shift_m * d(), cfg.turn_rad * d(), cfg.opening_m * d())
        };
        let try_grasp = WorldGrasp {
            position: [grasp.position[0] + dx, grasp.position[1] + dy, grasp.position[2]],
            yaw: grasp.yaw + dyaw,
            opening: (grasp.opening + dopen).clamp(0.0, MAX_OPENING),
            ..grasp.clone()
        };
        outcomes.push(try_once(world, &try_grasp, target, cfg)?);
    }
    Ok(Verdict { held: outcomes.iter().map(|&o| o == TryOutcome::Held).collect(), outcomes })
}

fn try_once(world: &World, g: &WorldGrasp, target: usize, cfg: &CheckConfig) -> Result<TryOutcome, MjError> {
    let mut w = world.try_clone()?;
    let robot = w.robot.clone();
    let rot = top_down_rotation(g.yaw);
    let [x, y, _] = g.position;
    let z = g.floor_z + GRASP_TCP_ABOVE_FLOOR;
    let normal = (-g.yaw.sin(), g.yaw.cos());
    let mut targets = vec![(x, y, z.max(0.0) + 0.12), (x, y, z), (x, y, z + cfg.lift_m)];
    for side in [1.0, -1.0, 1.0, -1.0] {
        targets.push((x + side * cfg.shake_m * normal.0, y + side * cfg.shake_m * normal.1, z + cfg.lift_m));
    }
    targets.push((x, y, z + cfg.lift_m));
    let mut qs = Vec::with_capacity(targets.len());
    let mut seed = robot.home_q.clone();
    for (tx, ty, tz) in targets {
        match solve_ik(&mut w.scratch, &robot, robot.tcp_site, &Point3::new(tx, ty, tz), &rot, &seed) {
            Ok(q) => {
                seed = q.clone();
                qs.push(q);
            }
            Err(_) => return Ok(TryOutcome::Unreachable),
        }
    }
    // Start above the grasp, open, at rest: the hand has no arm to bring it there.
    robot.set_arm_q(&mut w.data, &qs[0]);
    robot.set_opening(&mut w.data, g.opening);
    w.data.forward()?;
    let d = &mut w.data;
    move_joints(d, &robot, &qs[1], 0.5)?;
    hold(d, &robot, 0.1)?;
    robot.command_close(d);
    hold(d, &robot, 0.5)?;
    let z0 = w.object_com(target).z;
    move_joints(&mut w.data, &robot, &qs[2], 0.6)?;
    for q in &qs[3..] {
        move_joints(&mut w.data, &robot, q, 0.25)?;
    }
    hold(&mut w.data, &robot, 0.3)?;
    let lifted = w.object_com(target).z - z0 > 0.8 * cfg.lift_m;
    Ok(match held_object(&w) {
        Some(o) if o == target && lifted => TryOutcome::Held,
        Some(o) if o != target => TryOutcome::OtherTool,
        _ => TryOutcome::Dropped,
    })
}
