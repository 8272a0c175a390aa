//! What a trial reports: per attempt, success or the reason it failed, and where time went.
use serde::{Deserialize, Serialize};

use crate::grasp::world_grasp::WorldGrasp;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reason {
    NoGrasp,
    Missed,
    Slipped,
    Collision,
    Unreachable,
    Timeout,
    Unstable,
}

impl Reason {
    pub fn as_str(self) -> &'static str {
        match self {
            Reason::NoGrasp => "no_grasp",
            Reason::Missed => "missed",
            Reason::Slipped => "slipped",
            Reason::Collision => "collision",
            Reason::Unreachable => "unreachable",
            Reason::Timeout => "timeout",
            Reason::Unstable => "unstable",
        }
    }
}

/// What stopped an arm short of its grasp (`unreachable` attempts).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Cause {
    /// Inverse kinematics found no arm pose within tolerance of the grasp.
    IkResidual,
    /// The approach stalled with an arm joint at its limit.
    JointLimit,
    /// The approach stalled with a finger or pad pressing on something before closing (in
    /// clutter, usually a neighbouring tool).
    FingerContact,
    /// The approach stalled for another reason.
    Other,
    /// A `timeout` from the wall-clock guard: the attempt ran longer in real time than the
    /// guard allows (a hang, not a slow approach in simulated time).
    WallClock,
}

impl Cause {
    pub fn as_str(self) -> &'static str {
        match self {
            Cause::IkResidual => "ik_residual",
            Cause::JointLimit => "joint_limit",
            Cause::FingerContact => "finger_contact",
            Cause::Other => "other",
            Cause::WallClock => "wall_clock",
        }
    }
}

/// Mean wall-clock milliseconds per control step.
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize)]
pub struct StepTimes {
    pub render_ms: f64,
    pub grasp_source_ms: f64,
    pub control_ms: f64,
    pub physics_ms: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct Attempt {
    /// Instance name of the tool grasped (or aimed at).
    pub tool: String,
    /// Type of that tool (`scalpel`, `hemostat`, ...); with no target but a single object in
    /// the scene, that object's type; empty when unknown.
    pub tool_type: String,
    pub success: bool,
    pub reason: Option<Reason>,
    /// For `unreachable`: what stopped the arm; for a `timeout` from the wall-clock guard,
    /// `wall_clock`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cause: Option<Cause>,
    pub sim_time_s: f64,
    pub control_steps: usize,
    pub step_times: StepTimes,
    /// Per-step wall-clock times as histograms (percentiles across trials).
    pub latency: super::latency::Latency,
    pub grasp: Option<WorldGrasp>,
    pub detail: String,
}

#[derive(Debug, Clone, Serialize)]
pub struct TrialResult {
    pub scene: String,
    pub seed: u64,
    pub grasp: String,
    /// The tool split of a generated scene.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub split: Option<crate::tools::Split>,
    pub open_loop: bool,
    pub move_object: bool,
    pub placement: crate::grasp::placement::Placement,
    /// How far the robot trusted its camera's mounting (absent: nominal).
    #[serde(default = "crate::trial::hand_eye::HandEye::absent")]
    pub hand_eye: crate::trial::hand_eye::HandEye,
    /// The wrist camera's sensor model (`ideal`: exact depth).
    pub sensor: String,
    /// Where grasp heights came from (`depth`, or `colour-seg`).
    #[serde(default)]
    pub height: crate::grasp::colour_seg::HeightSource,
    /// What domain randomisation drew (absent without `--randomise`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub randomisation: Option<crate::scenes::randomise::Randomisation>,
    pub objects: usize,
    pub cleared: usize,
    pub attempts: Vec<Attempt>,
    /// Why a trial ended before its attempts ran out, when the simulation failed between
    /// attempts (the attempts before it are kept).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stopped: Option<String>,
    /// The most MuJoCo's fixed buffers held over the settle and the trial: what `<size>` must
    /// leave room for.
    #[serde(default)]
    pub buffers: crate::mujoco::BufferUse,
    /// The arm, when it is not the UR5.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robot: Option<String>,
    /// A network's test-time views (absent: one, the frame as it is).
    #[serde(skip_serializing_if = "crate::nets::views::Views::is_one")]
    pub views: crate::nets::views::Views,
}
