//! A depth sensor's description: the data file (`models/sensors/NAME.json`) and its checks.
use std::path::Path;

use serde::{Deserialize, Serialize};

/// The sensors graspsim ships, by name; their files are compiled in so `sim` finds them from
/// any directory. Anything else given to `--sensor` is read as a path to a sensor file.
const SHIPPED: &[(&str, &str)] = &[
    ("d435", include_str!("../../models/sensors/d435.json")),
    ("ideal", include_str!("../../models/sensors/ideal.json")),
    ("kinect2", include_str!("../../models/sensors/kinect2.json")),
];

/// The sensor trials, datasets and renders use unless told otherwise.
pub const DEFAULT_SENSOR: &str = "d435";

pub fn shipped_names() -> Vec<&'static str> {
    SHIPPED.iter().map(|(n, _)| *n).collect()
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    Ideal,
    ActiveStereo,
    TimeOfFlight,
}

/// Random error along the optical axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Noise {
    None,
    /// Active stereo: RMS_z = z² · subpixel / (focal_px · baseline_m), with the sensor's own
    /// focal length (its disparity resolution), not the rendered image's.
    Stereo { subpixel: f64, focal_px: f64, baseline_m: f64 },
    /// Time of flight (Fankhauser et al. 2015): σ = c0 + c1·z + c2·z² + angle·z^1.5·θ²/(π/2 − θ)² mm.
    Tof { c0_mm: f64, c1_mm_per_m: f64, c2_mm_per_m2: f64, angle_mm: f64 },
}

/// What happens at depth discontinuities.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Edges {
    None,
    /// The second imager does not see the background beside a nearer surface: no depth there
    /// (on the side away from it). Block matching also fails beside any jump larger than
    /// `jump_m`, with probability `edge_dropout` per pixel.
    StereoShadow { baseline_m: f64, second_imager: Side, jump_m: f64, edge_dropout: f64 },
    /// Mixed returns beside a jump larger than `jump_m`: with `probability` a pixel takes a
    /// depth between the two surfaces.
    FlyingPixels { jump_m: f64, probability: f64 },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Side {
    Left,
    Right,
}

/// Holes on reflective (metal) surfaces, by the angle θ between the surface normal and the
/// view ray: `peak` · exp(−½ (θ / cone_deg)²) near the mirror direction (the projector's and
/// the room's light glints into the lens), rising to `grazing` from `grazing_deg` to 90°
/// (too little light returns). Scaled by the surface's reflectance over
/// `reference_reflectance`; drawn per `block_px` square, as stereo matching fails per block.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Specular {
    pub peak: f64,
    pub cone_deg: f64,
    pub grazing_deg: f64,
    pub grazing: f64,
    pub block_px: usize,
    pub reference_reflectance: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rgb {
    /// Per-pixel Gaussian noise, 8-bit counts.
    pub noise_sigma: f64,
    /// Per-frame exposure gain drawn uniformly in 1 ± exposure.
    pub exposure: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorSpec {
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub kind: Kind,
    pub min_range_m: f64,
    pub max_range_m: f64,
    /// Depth is reported in multiples of this (0: not quantised).
    pub depth_unit_m: f64,
    pub noise: Noise,
    pub edges: Edges,
    pub specular: Specular,
    /// Isolated missing pixels anywhere, per pixel.
    pub random_dropout: f64,
    pub rgb: Rgb,
}

impl SensorSpec {
    /// A shipped sensor by name, or a sensor file by path.
    pub fn resolve(name_or_path: &str) -> Result<SensorSpec, String> {
        if let Some((_, text)) = SHIPPED.iter().find(|(n, _)| *n == name_or_path) {
            return SensorSpec::parse(text, &format!("models/sensors/{name_or_path}.json"));
        }
        let path = Path::new(name_or_path);
        if path.extension().is_some_and(|e| e == "json") || path.is_file() {
            let text = std::fs::read_to_string(path).map_err(|e| format!("sensor file {}: {e}", path.display()))?;
            return SensorSpec::parse(&text, &path.display().to_string());
        }
        Err(format!("unknown --sensor '{name_or_path}' (known: {}, or a path to a sensor .json file)", shipped_names().join(", ")))
    }

    /// Parse and check a sensor file; `label` names it in errors.
    pub fn parse(text: &str, label: &str) -> Result<SensorSpec, String> {
        let spec: SensorSpec = serde_json::from_str(text).map_err(|e| format!("sensor file {label}: {e}"))?;
        spec.check().map_err(|e| format!("sensor file {label}: {e}"))?;
        Ok(spec)
    }

    fn check(&self) -> Result<(), String> {
        let bad = |field: &str, why: &str| Err(format!("field `{field}` {why}"));
        if self.name.trim().is_empty() {
            return bad("name", "is empty");
        }
        if !(self.min_range_m >= 0.0 && self.max_range_m > self.min_range_m) {
            return bad("max_range_m", "must exceed min_range_m >= 0");
        }
        if !(self.depth_unit_m >= 0.0 && self.depth_unit_m < 0.1) {
            return bad("depth_unit_m", "must be in [0, 0.1) m");
        }
        let prob = |v: f64| (0.0..=1.0).contains(&v);
        match &self.noise {
            Noise::Stereo { subpixel, focal_px, baseline_m } if !(*subpixel >= 0.0 && *focal_px > 0.0 && *baseline_m > 0.0) => {
                return bad("noise", "needs subpixel >= 0, focal_px > 0 and baseline_m > 0")
            }
            _ => {}
        }
        match &self.edges {
            Edges::StereoShadow { baseline_m, jump_m, edge_dropout, .. } if !(*baseline_m > 0.0 && *jump_m > 0.0 && prob(*edge_dropout)) => {
                return bad("edges", "needs baseline_m > 0, jump_m > 0 and edge_dropout in [0, 1]")
            }
            Edges::FlyingPixels { jump_m, probability } if !(*jump_m > 0.0 && prob(*probability)) => {
                return bad("edges", "needs jump_m > 0 and probability in [0, 1]")
            }
            _ => {}
        }
        let s = &self.specular;
        if !(prob(s.peak) && prob(s.grazing) && s.cone_deg > 0.0 && (0.0..=90.0).contains(&s.grazing_deg)) {
            return bad("specular", "needs peak and grazing in [0, 1], cone_deg > 0, grazing_deg in [0, 90]");
        }
        if s.block_px == 0 || s.reference_reflectance <= 0.0 {
            return bad("specular", "needs block_px >= 1 and reference_reflectance > 0");
        }
        if !prob(self.random_dropout) {
            return bad("random_dropout", "must be in [0, 1]");
        }
        if !(self.rgb.noise_sigma >= 0.0 && (0.0..1.0).contains(&self.rgb.exposure)) {
            return bad("rgb", "needs noise_sigma >= 0 and exposure in [0, 1)");
        }
        Ok(())
    }

    /// Standard deviation of the axial error at depth `z` (m) for a surface seen at incidence
    /// `theta` (radians from its normal), metres.
    pub fn axial_sigma(&self, z: f64, theta: f64) -> f64 {
        SensorSpec::noise_sigma(&self.noise, z, theta)
    }

    /// `axial_sigma` for a noise model alone.
    pub fn noise_sigma(noise: &Noise, z: f64, theta: f64) -> f64 {
        match noise {
            Noise::None => 0.0,
            Noise::Stereo { subpixel, focal_px, baseline_m } => z * z * subpixel / (focal_px * baseline_m),
            Noise::Tof { c0_mm, c1_mm_per_m, c2_mm_per_m2, angle_mm } => {
                let t = theta.min(1.5);
                let a = t * t / (std::f64::consts::FRAC_PI_2 - t).powi(2);
                (c0_mm + c1_mm_per_m * z + c2_mm_per_m2 * z * z + angle_mm * z.powf(1.5) * a).max(0.0) * 1e-3
            }
        }
    }

    /// Does the model need to know which pixels are reflective (a segmentation render)?
    pub fn needs_materials(&self) -> bool {
        self.specular.peak > 0.0 || self.specular.grazing > 0.0
    }

    pub fn is_ideal(&self) -> bool {
        self.kind == Kind::Ideal
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_sensors_parse() {
        for name in shipped_names() {
            let s = SensorSpec::resolve(name).unwrap();
            assert_eq!(s.name, name);
        }
    }

    #[test]
    fn d435_noise_matches_the_published_worked_example() {
        // Intel's worked example: f = 424 px, s = 0.08, B = 50 mm gives ≈ 0.34 mm at 0.3 m.
        let s = SensorSpec::resolve("d435").unwrap();
        assert!((s.axial_sigma(0.3, 0.0) - 0.34e-3).abs() < 0.01e-3, "{}", s.axial_sigma(0.3, 0.0));
    }

    #[test]
    fn bad_names_and_files_are_one_line_errors() {
        let e = SensorSpec::resolve("realsense9000").unwrap_err();
        assert!(e.contains("unknown --sensor 'realsense9000'") && !e.contains('\n'), "{e}");
        let text = include_str!("../../models/sensors/d435.json").replace("\"depth_unit_m\": 0.001", "\"depth_unit_m\": -1");
        let e = SensorSpec::parse(&text, "x.json").unwrap_err();
        assert!(e.contains("x.json") && e.contains("depth_unit_m") && !e.contains('\n'), "{e}");
        let e = SensorSpec::parse("{\"name\": \"a\"}", "y.json").unwrap_err();
        assert!(e.contains("y.json") && e.contains("missing field"), "{e}");
    }
}
