//! The colour half of the sensor model: a per-frame exposure gain and per-pixel noise.
use super::draw::{Draws, Stream};
use super::spec::Rgb;

pub fn observe(spec: &Rgb, exact: &[u8], draws: &Draws) -> Vec<u8> {
    if spec.noise_sigma == 0.0 && spec.exposure == 0.0 {
        return exact.to_vec();
    }
    let gain = 1.0 + spec.exposure * (2.0 * draws.uniform(Stream::Exposure, 0) - 1.0);
    exact
        .iter()
        .enumerate()
        .map(|(i, &c)| {
            let noise = if spec.noise_sigma > 0.0 { spec.noise_sigma * draws.normal(Stream::RgbA, Stream::RgbB, i) } else { 0.0 };
            (c as f64 * gain + noise).round().clamp(0.0, 255.0) as u8
        })
        .collect()
}
