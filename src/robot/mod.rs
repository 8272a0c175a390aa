//! The arm + 2F-85 as the controller sees it: joint and actuator indices, the low-level joint
//! servo (position targets, gravity compensation, velocity feed-forward) and the gripper drive.
//! The arm is whatever chain of hinge and slide joints carries the `flange` site: the UR5 of
//! models/ur5_2f85.xml, or an arm composed from URDF (see `arm`).
use nalgebra::{Matrix3, Point3, Rotation3, Vector3};

use crate::mujoco::{Data, MjError, Model, ObjKind};

pub mod arm;
pub mod camera;
pub mod gripper;
pub mod table_calibration;
pub mod urdf;

pub use gripper::MAX_OPENING;

pub const UR5_JOINTS: [&str; 6] = ["shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"];
/// The UR5's arm pose with the gripper pointing straight down, fingers closing along world x, and the
/// wrist camera 0.45 m above the centre of the work area (0.5, 0) on the table (solved by IK
/// for the TCP at (0.5, 0.05, 0.36)).
pub const HOME_Q: [f64; 6] = [-0.119293428, -1.548255557, 1.373371989, -1.395912758, -1.570796324, -1.690089754];
/// Centre of the work area on the table, where scenes place objects.
pub const WORK_CENTER: [f64; 2] = [0.5, 0.0];
/// Joint speed limit of the UR5 (180 deg/s), derated for the controller.
pub const MAX_JOINT_SPEED: f64 = 2.0;
/// Model data (`<custom><numeric>`) by which a composed arm states its home pose and its
/// joint speed limit; models/ur5_2f85.xml states neither and gets `HOME_Q` and `MAX_JOINT_SPEED`.
pub const HOME_NUMERIC: &str = "graspsim_home_q";
pub const SPEED_NUMERIC: &str = "graspsim_max_joint_speed";
/// Finger-drive command that saturates the force limit: "close with full force".
const CLOSE_COMMAND: f64 = -0.02;

/// Indices of everything the controller touches, looked up by name once.
#[derive(Debug, Clone)]
pub struct Robot {
    /// Per arm joint, base to flange.
    pub qpos_adr: Vec<usize>,
    pub dof_adr: Vec<usize>,
    pub act: Vec<usize>,
    pub limits: Vec<(f64, f64)>,
    /// The joints' viscous damping in the model, which the servo feeds forward.
    pub damping: Vec<f64>,
    /// Where trials start: the gripper pointing down over the work area.
    pub home_q: Vec<f64>,
    /// Joint speed limit of the controller, rad/s.
    pub max_joint_speed: f64,
    pub gripper_act: usize,
    pub finger_qpos: [usize; 2],
    pub finger_dof: [usize; 2],
    pub tcp_site: usize,
    pub flange_site: usize,
    pub pad_geoms: [usize; 2],
    pub finger_bodies: [usize; 2],
    pub robot_bodies: Vec<usize>,
}

impl Robot {
    /// The robot in a compiled model: the arm joints are the hinges and slides on the way from
    /// the world to the `flange` site, each driven by the actuator of the same name.
    pub fn for_model(model: &Model) -> Result<Robot, MjError> {
        let flange_site = model.id(ObjKind::Site, "flange")?;
        let flange_body = model.site_body(flange_site);
        let mut chain = Vec::new();
        let mut b = flange_body;
        while b != 0 {
            chain.push(b);
            b = model.body_parent(b);
        }
        let base = *chain.last().ok_or_else(|| MjError::MissingName { kind: ObjKind::Body, name: "a body carrying the flange site".into() })?;
        let joints: Vec<usize> = (0..model.njnt()).filter(|&j| matches!(model.jnt_type(j), 2 | 3) && chain.contains(&model.jnt_body(j))).collect();
        let mut robot = Robot {
            qpos_adr: Vec::new(),
            dof_adr: Vec::new(),
            act: Vec::new(),
            limits: Vec::new(),
            damping: Vec::new(),
            home_q: Vec::new(),
            max_joint_speed: model.numeric(SPEED_NUMERIC).and_then(|v| v.first().copied()).unwrap_or(MAX_JOINT_SPEED),
            gripper_act: model.id(ObjKind::Actuator, "gripper")?,
            finger_qpos: [0; 2],
            finger_dof: [0; 2],
            tcp_site: model.id(ObjKind::Site, "tcp")?,
            flange_site,
            pad_geoms: [model.id(ObjKind::Geom, "left_pad")?, model.id(ObjKind::Geom, "right_pad")?],
            finger_bodies: [model.id(ObjKind::Body, "left_finger")?, model.id(ObjKind::Body, "right_finger")?],
            robot_bodies: (0..model.nbody()).filter(|&b| is_descendant(model, b, base)).collect(),
        };
        for &j in &joints {
            let dof = model.jnt_dofadr(j);
            robot.qpos_adr.push(model.jnt_qposadr(j));
            robot.dof_adr.push(dof);
            robot.act.push(model.id(ObjKind::Actuator, model.name(ObjKind::Joint, j))?);
            robot.limits.push(model.jnt_range(j).unwrap_or((-f64::INFINITY, f64::INFINITY)));
            robot.damping.push(model.dof_damping(dof));
        }
        let names: Vec<&str> = joints.iter().map(|&j| model.name(ObjKind::Joint, j)).collect();
        robot.home_q = match model.numeric(HOME_NUMERIC) {
            Some(q) if q.len() == joints.len() => q.to_vec(),
            _ if names == UR5_JOINTS => HOME_Q.to_vec(),
            _ => return Err(MjError::MissingName { kind: ObjKind::Numeric, name: format!("{HOME_NUMERIC} (the home pose of arm joints {})", names.join(", ")) }),
        };
        let lf = model.id(ObjKind::Joint, "left_finger_slide")?;
        let rf = model.id(ObjKind::Joint, "right_finger_slide")?;
        robot.finger_qpos = [model.jnt_qposadr(lf), model.jnt_qposadr(rf)];
        robot.finger_dof = [model.jnt_dofadr(lf), model.jnt_dofadr(rf)];
        Ok(robot)
    }

    /// Number of arm joints.
    pub fn dof(&self) -> usize {
        self.qpos_adr.len()
    }

    pub fn arm_q(&self, data: &Data) -> Vec<f64> {
        let q = data.qpos();
        self.qpos_adr.iter().map(|&a| q[a]).collect()
    }

    pub fn arm_qdot(&self, data: &Data) -> Vec<f64> {
        let v = data.qvel();
        self.dof_adr.iter().map(|&a| v[a]).collect()
    }

    /// The arm servo's current position targets.
    pub fn arm_ctrl(&self, data: &Data) -> Vec<f64> {
        self.act.iter().map(|&a| data.ctrl()[a]).collect()
    }

    /// Teleport the arm (and hold it there): qpos, zero velocity, matching servo targets.
    pub fn set_arm_q(&self, data: &mut Data, q: &[f64]) {
        for i in 0..self.dof() {
            data.qpos_mut()[self.qpos_adr[i]] = q[i];
            data.qvel_mut()[self.dof_adr[i]] = 0.0;
            data.ctrl_mut()[self.act[i]] = q[i];
        }
    }

    /// Set the finger opening instantly (for scene setup), and command the drive to hold it.
    pub fn set_opening(&self, data: &mut Data, opening: f64) {
        let half = (0.5 * opening).clamp(0.0, 0.5 * MAX_OPENING);
        for (&q, &v) in self.finger_qpos.iter().zip(&self.finger_dof) {
            data.qpos_mut()[q] = half;
            data.qvel_mut()[v] = 0.0;
        }
        data.ctrl_mut()[self.gripper_act] = half;
    }

    /// Command the joint servo: position targets `q_ref` moving at `qdot_ref`. Adds gravity
    /// and Coriolis compensation and a feed-forward for the joints' viscous damping, so the
    /// arm tracks without steady-state lag, like the UR controller's internal loop.
    pub fn command_arm(&self, data: &mut Data, q_ref: &[f64], qdot_ref: &[f64]) {
        let bias: Vec<f64> = self.dof_adr.iter().map(|&a| data.qfrc_bias()[a]).collect();
        for i in 0..self.dof() {
            let q = q_ref[i].clamp(self.limits[i].0, self.limits[i].1);
            data.ctrl_mut()[self.act[i]] = q;
            data.qfrc_applied_mut()[self.dof_adr[i]] = bias[i] + self.damping[i] * qdot_ref[i];
        }
    }

    /// Drive the fingers towards an opening (metres between the pads).
    pub fn command_opening(&self, data: &mut Data, opening: f64) {
        data.ctrl_mut()[self.gripper_act] = (0.5 * opening).clamp(0.0, 0.5 * MAX_OPENING);
    }

    /// Close with the drive's full (limited) force, whatever is between the pads.
    pub fn command_close(&self, data: &mut Data) {
        data.ctrl_mut()[self.gripper_act] = CLOSE_COMMAND;
    }

    /// Current opening between the pads, metres.
    pub fn opening(&self, data: &Data) -> f64 {
        let q = data.qpos();
        q[self.finger_qpos[0]] + q[self.finger_qpos[1]]
    }

    pub fn tcp_position(&self, data: &Data) -> Point3<f64> {
        site_position(data, self.tcp_site)
    }

    pub fn tcp_rotation(&self, data: &Data) -> Rotation3<f64> {
        site_rotation(data, self.tcp_site)
    }

    /// Is body `b` part of the robot?
    pub fn owns_body(&self, b: usize) -> bool {
        self.robot_bodies.contains(&b)
    }
}

fn is_descendant(model: &Model, mut b: usize, ancestor: usize) -> bool {
    loop {
        if b == ancestor {
            return true;
        }
        if b == 0 {
            return false;
        }
        b = model.body_parent(b);
    }
}

pub fn site_position(data: &Data, site: usize) -> Point3<f64> {
    let p = &data.site_xpos()[3 * site..3 * site + 3];
    Point3::new(p[0], p[1], p[2])
}

pub fn site_rotation(data: &Data, site: usize) -> Rotation3<f64> {
    let m = &data.site_xmat()[9 * site..9 * site + 9];
    Rotation3::from_matrix_unchecked(Matrix3::new(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8]))
}

/// Gripper orientation pointing straight down (approach = world -z) with the fingers closing
/// along the horizontal direction at angle `yaw` from world x.
pub fn top_down_rotation(yaw: f64) -> Rotation3<f64> {
    let x = Vector3::new(yaw.cos(), yaw.sin(), 0.0);
    let z = Vector3::new(0.0, 0.0, -1.0);
    let y = z.cross(&x);
    Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]))
}
