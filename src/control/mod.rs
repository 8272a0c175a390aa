//! Resolved-rate Cartesian control: a clipped P-control twist towards a top-down target pose,
//! mapped to joint velocities by damped least squares on MuJoCo's site Jacobian, integrated
//! into the joint servo's position targets over the physics substeps of each control step.
pub mod kinematics;
pub mod motion;

use nalgebra::{Point3, Vector6};

use crate::control::kinematics::{arm_jacobian, dls, null_space_pull, pose_error};
use crate::mujoco::{Data, MjError};
use crate::robot::{top_down_rotation, Robot};

/// A gripper pose pointing straight down: TCP position and the fingers' closing direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TopDownPose {
    pub position: Point3<f64>,
    pub yaw: f64,
}

#[derive(Debug, Clone, Copy)]
pub struct ControllerConfig {
    /// Control rate in Hz; physics substeps per control step follow from the model timestep.
    pub rate_hz: f64,
    /// Proportional gains on position (1/s) and orientation (1/s) error.
    pub gain_linear: f64,
    pub gain_angular: f64,
    /// Speed limits of the commanded twist (m/s, rad/s), as in the closed-loop GG-CNN work.
    pub max_linear_speed: f64,
    pub max_angular_speed: f64,
    /// DLS damping near singularities.
    pub lambda_max: f64,
    pub sigma_min: f64,
    /// Stop a joint this close (rad) to its limit from moving further towards it.
    pub limit_margin: f64,
    /// Gain (1/s) of a redundant arm's null-space pull towards its home pose.
    pub posture_gain: f64,
}

impl Default for ControllerConfig {
    fn default() -> Self {
        ControllerConfig {
            rate_hz: 50.0,
            gain_linear: 4.0,
            gain_angular: 4.0,
            max_linear_speed: 0.25,
            max_angular_speed: 1.5,
            lambda_max: 0.05,
            sigma_min: 0.02,
            limit_margin: 0.05,
            posture_gain: 1.0,
        }
    }
}

/// Where the gripper is relative to its target after a control step.
#[derive(Debug, Clone, Copy)]
pub struct Tracking {
    pub position_error: f64,
    pub angle_error: f64,
}

pub struct ResolvedRate {
    pub config: ControllerConfig,
    q_ref: Vec<f64>,
}

impl ResolvedRate {
    /// Start from the servo's current targets, so control takes over without a jump.
    pub fn new(config: ControllerConfig, data: &Data, robot: &Robot) -> ResolvedRate {
        ResolvedRate { config, q_ref: robot.arm_ctrl(data) }
    }

    pub fn substeps(&self, timestep: f64) -> usize {
        (1.0 / (self.config.rate_hz * timestep)).round().max(1.0) as usize
    }

    /// The clipped twist (linear; angular, world frame) towards `target`.
    pub fn twist(&self, data: &Data, robot: &Robot, target: &TopDownPose) -> (Vector6<f64>, Tracking) {
        let p = robot.tcp_position(data);
        let r = robot.tcp_rotation(data);
        let e = pose_error(&p, &r, &target.position, &top_down_rotation(target.yaw));
        let c = &self.config;
        let mut v = e.fixed_rows::<3>(0) * c.gain_linear;
        let mut w = e.fixed_rows::<3>(3) * c.gain_angular;
        if v.norm() > c.max_linear_speed {
            v *= c.max_linear_speed / v.norm();
        }
        if w.norm() > c.max_angular_speed {
            w *= c.max_angular_speed / w.norm();
        }
        let tracking = Tracking { position_error: e.fixed_rows::<3>(0).norm(), angle_error: e.fixed_rows::<3>(3).norm() };
        (Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z), tracking)
    }

    /// Joint velocities for a twist: DLS, then joint-limit blocking and uniform speed clipping.
    pub fn joint_velocity(&self, data: &Data, robot: &Robot, twist: &Vector6<f64>) -> Result<Vec<f64>, MjError> {
        let j = arm_jacobian(data, robot, robot.tcp_site)?;
        let q = robot.arm_q(data);
        let mut dq = dls(&j, twist, self.config.lambda_max, self.config.sigma_min);
        if robot.dof() > 6 {
            dq += null_space_pull(&j, &q, &robot.home_q, self.config.posture_gain);
        }
        let mut out = vec![0.0; robot.dof()];
        for i in 0..robot.dof() {
            let (lo, hi) = robot.limits[i];
            let m = self.config.limit_margin;
            let blocked = (q[i] <= lo + m && dq[i] < 0.0) || (q[i] >= hi - m && dq[i] > 0.0);
            out[i] = if blocked { 0.0 } else { dq[i] };
        }
        let fastest = out.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        if fastest > robot.max_joint_speed {
            out.iter_mut().for_each(|v| *v *= robot.max_joint_speed / fastest);
        }
        Ok(out)
    }

    /// One control step: compute joint velocities from the current state, then run the physics
    /// substeps integrating them into servo targets. `before_substep` runs before every physics
    /// step (for example to move an object); the gripper keeps its command.
    pub fn step(
        &mut self,
        data: &mut Data,
        robot: &Robot,
        target: &TopDownPose,
        mut before_substep: impl FnMut(&mut Data),
    ) -> Result<Tracking, MjError> {
        let (twist, tracking) = self.twist(data, robot, target);
        let qdot = self.joint_velocity(data, robot, &twist)?;
        let dt = data.model().timestep();
        for _ in 0..self.substeps(dt) {
            for i in 0..robot.dof() {
                let (lo, hi) = robot.limits[i];
                self.q_ref[i] = (self.q_ref[i] + qdot[i] * dt).clamp(lo, hi);
            }
            robot.command_arm(data, &self.q_ref, &qdot);
            before_substep(data);
            data.step()?;
        }
        Ok(tracking)
    }

    /// Servo to `target` until within `tol_pos` metres and `tol_angle` radians, or `timeout` s.
    pub fn converge(
        &mut self,
        data: &mut Data,
        robot: &Robot,
        target: &TopDownPose,
        tol_pos: f64,
        tol_angle: f64,
        timeout: f64,
    ) -> Result<Option<Tracking>, MjError> {
        let t_end = data.time() + timeout;
        while data.time() < t_end {
            let t = self.step(data, robot, target, |_| {})?;
            if t.position_error < tol_pos && t.angle_error < tol_angle {
                return Ok(Some(t));
            }
        }
        Ok(None)
    }
}

/// The yaw equivalent to `yaw` for a two-finger gripper (symmetric under a half turn) that is
/// nearest to `current`.
pub fn nearest_gripper_yaw(yaw: f64, current: f64) -> f64 {
    let pi = std::f64::consts::PI;
    let mut y = yaw;
    while y - current > pi / 2.0 {
        y -= pi;
    }
    while y - current < -pi / 2.0 {
        y += pi;
    }
    y
}

/// The yaw of the fingers' closing direction for a TCP rotation (angle of its x axis).
pub fn gripper_yaw(robot: &Robot, data: &Data) -> f64 {
    let x = robot.tcp_rotation(data) * nalgebra::Vector3::x();
    x.y.atan2(x.x)
}
