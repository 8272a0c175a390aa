//! Options shared by the sweep commands.
use clap::Args;

/// What a sweep's trials see and how they place grasps, shared by `sim batch` and `sim benchmark`.
#[derive(Args, Debug, Clone)]
pub struct SweepConditions {
    #[command(flatten)]
    pub sensing: crate::sensor::cli::SensorArgs,
    /// Grasp heights from the depth image, or from colour segmentation (see `sim run --height`).
    #[arg(long, value_enum, default_value_t = crate::grasp::colour_seg::HeightSource::Depth)]
    pub height: crate::grasp::colour_seg::HeightSource,
    /// Domain randomisation drawn from each trial's seed (see `sim run --randomise`).
    #[arg(long)]
    pub randomise: bool,
    /// The arm: ur5, panda, or your own FILE.urdf (see `sim run --robot`).
    #[arg(long, default_value = "ur5")]
    pub robot: crate::robot::arm::Arm,
}
