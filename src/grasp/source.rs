//! What decides the grasp every control step. A perception source (a network, or anything
//! else a user plugs in) implements `GraspSource` and is handed the sensor's frame and nothing
//! else; the oracle is the one source the trial hands the simulator's truth (`GroundTruth`),
//! and the type of `Source` says which is which.
use super::maps::GraspMaps;
use super::oracle::{GroundTruth, Oracle};
use super::world_grasp::WorldGrasp;
use crate::robot::camera::Frame;

pub trait GraspSource {
    fn name(&self) -> &str;
    /// Grasp maps for the frame the wrist sensor reported.
    fn maps(&mut self, frame: &Frame) -> Result<GraspMaps, String>;
    /// Does it read the frame's colour? Without, the trial renders no colour pass and hands it
    /// frames whose `rgb` is empty.
    fn wants_rgb(&self) -> bool {
        true
    }
}

/// A trial's grasp source.
pub enum Source {
    /// Sees what the sensor reports.
    Perception(Box<dyn GraspSource>),
    /// Sees the simulator's truth: exact depth, which object each pixel shows, centres of mass.
    Oracle(Oracle),
    /// The ceiling: sees the truth and tries its candidates with the free gripper in a copy of
    /// the scene until one holds (`trial::verified_oracle`); it chooses world grasps, not maps.
    VerifiedOracle,
    /// One world grasp on one object, executed as given and carried with the object if it
    /// moves (a verified dataset label's arm check).
    Fixed { grasp: WorldGrasp, object: usize },
}

/// The grasp sources that are not perception: they need no weights.
pub const ORACLES: [&str; 2] = ["oracle", VERIFIED_ORACLE];
pub const VERIFIED_ORACLE: &str = "oracle-verified";

impl Source {
    pub fn name(&self) -> &str {
        match self {
            Source::Perception(s) => s.name(),
            Source::Oracle(_) => "oracle",
            Source::VerifiedOracle => VERIFIED_ORACLE,
            Source::Fixed { .. } => "label",
        }
    }

    /// Does this source read the frames' colour?
    pub fn wants_rgb(&self) -> bool {
        match self {
            Source::Perception(s) => s.wants_rgb(),
            Source::Oracle(_) | Source::VerifiedOracle | Source::Fixed { .. } => false,
        }
    }

    /// Does this source need the truth rendered (a segmentation render every step)?
    pub fn needs_truth(&self) -> bool {
        matches!(self, Source::Oracle(_) | Source::VerifiedOracle)
    }

    /// This step's grasp maps. `truth` goes to the oracle only; a perception source gets the
    /// frame alone.
    pub fn maps(&mut self, frame: &Frame, truth: Option<GroundTruth>) -> Result<GraspMaps, String> {
        match self {
            Source::Perception(s) => s.maps(frame),
            Source::Oracle(o) => {
                let t = truth.ok_or("the oracle needs ground truth")?;
                Ok(o.maps(t.exact, &t))
            }
            Source::VerifiedOracle | Source::Fixed { .. } => Err(format!("{} gives world grasps, not maps", self.name())),
        }
    }
}
