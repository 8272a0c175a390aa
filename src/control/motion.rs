//! Scripted motion: smooth joint-space moves and holds executed through the joint servo.
use crate::mujoco::{Data, MjError};
use crate::robot::Robot;

/// Minimum-jerk blend s(t) in [0, 1] and its time derivative, for t in [0, T].
fn min_jerk(t: f64, duration: f64) -> (f64, f64) {
    let x = (t / duration).clamp(0.0, 1.0);
    let s = x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
    let ds = 30.0 * x * x * (1.0 - x) * (1.0 - x) / duration;
    (s, ds)
}

/// Move the arm from its current servo target to `q_goal` over `duration` seconds (minimum-jerk
/// profile), stepping physics; the gripper keeps its current command.
pub fn move_joints(data: &mut Data, robot: &Robot, q_goal: &[f64], duration: f64) -> Result<(), MjError> {
    let n = robot.dof();
    let q_start = robot.arm_ctrl(data);
    let dt = data.model().timestep();
    let steps = (duration / dt).ceil().max(1.0) as usize;
    let mut q = vec![0.0; n];
    let mut qd = vec![0.0; n];
    for k in 1..=steps {
        let (s, ds) = min_jerk(k as f64 * dt, duration);
        for i in 0..n {
            q[i] = q_start[i] + s * (q_goal[i] - q_start[i]);
            qd[i] = ds * (q_goal[i] - q_start[i]);
        }
        robot.command_arm(data, &q, &qd);
        data.step()?;
    }
    Ok(())
}

/// Hold the arm at its current servo target for `duration` seconds.
pub fn hold(data: &mut Data, robot: &Robot, duration: f64) -> Result<(), MjError> {
    let q = robot.arm_ctrl(data);
    let still = vec![0.0; robot.dof()];
    let dt = data.model().timestep();
    for _ in 0..(duration / dt).ceil() as usize {
        robot.command_arm(data, &q, &still);
        data.step()?;
    }
    Ok(())
}
