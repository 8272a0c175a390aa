//! The `--sensor` option shared by `sim run`, `sim batch`, `sim dataset` and `sim render`.
use clap::Args;

use super::spec::{SensorSpec, DEFAULT_SENSOR};

#[derive(Args, Debug, Clone)]
pub struct SensorArgs {
    /// Wrist depth sensor model: d435 (RealSense-class active stereo, the default), kinect2
    /// (time of flight), ideal (exact depth), or a path to a sensor .json file.
    #[arg(long, default_value = DEFAULT_SENSOR)]
    pub sensor: String,
}

impl Default for SensorArgs {
    fn default() -> Self {
        SensorArgs { sensor: DEFAULT_SENSOR.into() }
    }
}

impl SensorArgs {
    pub fn ideal() -> Self {
        SensorArgs { sensor: "ideal".into() }
    }

    pub fn spec(&self) -> Result<SensorSpec, String> {
        SensorSpec::resolve(&self.sensor)
    }

    /// What results record: a shipped sensor's name, or a sensor file's path and hash.
    pub fn identity(&self) -> Result<String, String> {
        let spec = self.spec()?;
        if super::spec::shipped_names().contains(&self.sensor.as_str()) {
            return Ok(spec.name);
        }
        let bytes = std::fs::read(&self.sensor).map_err(|e| format!("sensor file {}: {e}", self.sensor))?;
        Ok(format!("{}@fnv1a64:{:016x}", self.sensor, crate::fingerprint::fnv1a64(&bytes)))
    }
}
