//! The learning rate over a run: constant (as GG-CNN was trained), or cosine-annealed from the
//! base rate to zero over the run's steps, which settles the weights at the end instead of
//! leaving them where the last large step threw them (validation at a constant 1e-3 swings by
//! tens of points from one epoch to the next).
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum LrSchedule {
    #[default]
    Constant,
    Cosine,
}

impl LrSchedule {
    /// The rate of step `step` (0-based) of a run of `total` steps that starts at `base`.
    pub fn rate(self, base: f64, step: usize, total: usize) -> f64 {
        match self {
            LrSchedule::Constant => base,
            // Evaluated at the middle of the step, so the first step is just below `base` and
            // the last just above zero (a step at exactly zero would be wasted).
            LrSchedule::Cosine => {
                let t = (step as f64 + 0.5) / total.max(1) as f64;
                0.5 * base * (1.0 + (std::f64::consts::PI * t.min(1.0)).cos())
            }
        }
    }
}

impl std::fmt::Display for LrSchedule {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            LrSchedule::Constant => "constant",
            LrSchedule::Cosine => "cosine",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::LrSchedule;

    #[test]
    fn constant_keeps_the_base_rate() {
        assert!((0..10).all(|s| LrSchedule::Constant.rate(1e-3, s, 10) == 1e-3));
    }

    #[test]
    fn cosine_falls_from_the_base_rate_to_near_zero_halfway_at_half() {
        let r: Vec<f64> = (0..100).map(|s| LrSchedule::Cosine.rate(1e-3, s, 100)).collect();
        assert!(r.windows(2).all(|w| w[1] < w[0]), "not falling: {r:?}");
        assert!(r[0] < 1e-3 && r[0] > 0.999e-3, "first {}", r[0]);
        assert!(r[99] > 0.0 && r[99] < 1e-6, "last {}", r[99]);
        assert!((LrSchedule::Cosine.rate(1e-3, 50, 101) - 0.5e-3).abs() < 1e-12);
    }
}
