//! The grasp-source interface the trial runner calls every control step.
use super::maps::GraspMaps;
use super::oracle::{GroundTruth, Oracle};
use crate::robot::camera::Frame;

/// What a grasp source sees: the wrist camera's frame as its sensor reports it and, for the
/// oracle only, the simulator's ground truth (exact depth among it).
pub struct Observation<'a> {
    pub frame: &'a Frame,
    pub truth: Option<GroundTruth<'a>>,
}

pub trait GraspSource {
    fn name(&self) -> &str;
    /// Does this source read `Observation::truth` (a segmentation render every step)?
    fn needs_truth(&self) -> bool {
        false
    }
    fn maps(&mut self, obs: &Observation) -> Result<GraspMaps, String>;
}

impl GraspSource for Oracle {
    fn name(&self) -> &str {
        "oracle"
    }
    fn needs_truth(&self) -> bool {
        true
    }
    fn maps(&mut self, obs: &Observation) -> Result<GraspMaps, String> {
        let truth = obs.truth.as_ref().ok_or("the oracle needs ground truth")?;
        Ok(Oracle::maps(self, truth.exact, truth))
    }
}
