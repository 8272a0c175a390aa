//! How far the robot trusts its wrist camera's mounting (`--hand-eye`).
use serde::{Deserialize, Serialize};

/// `nominal` places grasps with the mounting the robot was calibrated with and descends to the
/// height the depth gives. `self-correct` is what an arm does that cannot trust that to a
/// millimetre (the hand–eye error `--randomise` draws): every frame re-levels the camera on
/// the table plane (`robot::table_calibration`), and the descent aims `TOUCH_OVERTRAVEL` lower
/// and stops where the fingers first press on something (a wrist force reading).
/// `self-correct` is the default: it is what a real arm with a wrist force reading does, and it
/// is what development seeds favoured (docs/sensors.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum HandEye {
    Nominal,
    #[default]
    SelfCorrect,
}

impl HandEye {
    /// What a result line without the field means: it was written before `--hand-eye`
    /// existed or while `nominal` was the default, which never wrote the field.
    pub fn absent() -> Self {
        HandEye::Nominal
    }
}

/// Guarded descent: how far below the depth's grasp height the approach aims, metres (the
/// ±3 mm height error `--randomise` draws, and a share of the tilt's).
pub const TOUCH_OVERTRAVEL: f64 = 0.004;
/// The wrist force (N, fingers and pads on anything not the robot) that counts as touching.
pub const TOUCH_FORCE: f64 = 2.0;
/// After touching, the pads go back up this far before closing, metres.
pub const TOUCH_BACKOFF: f64 = 0.0005;
