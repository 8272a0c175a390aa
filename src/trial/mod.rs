//! Closed-loop grasp trials: the arm servos to a grasp regenerated from every wrist-camera
//! frame, then closes, lifts, holds and is checked; in clutter, picked tools go to the bin.
pub mod attempt;
pub mod frames;
pub mod hand_eye;
pub mod judge;
pub mod label_check;
pub mod latency;
pub mod report;
pub mod graspable;
pub mod request;
pub mod run;
pub mod sensing;
pub mod verified_oracle;
pub mod verify;
pub mod video;

pub use attempt::{run_attempt, AttemptConfig};
pub use report::{Attempt, Reason, StepTimes, TrialResult};
pub use run::{record_trial, run_trial, TrialSpec};
