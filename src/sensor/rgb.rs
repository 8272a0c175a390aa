//! The colour half of the sensor model: a per-frame exposure gain and per-pixel noise.
use super::draw::{Draws, Stream};
use super::spec::Rgb;

pub fn observe(spec: &Rgb, exact: &[u8], draws: &Draws) -> Vec<u8> {
    if spec.noise_sigma == 0.0 && spec.exposure == 0.0 {
        return exact.to_vec();
    }
    let gain = 1.0 + spec.exposure * (2.0 * draws.stream(Stream::Exposure).uniform(0) - 1.0);
    let noise = draws.stream(Stream::Rgb);
    exact
        .iter()
        .enumerate()
        .map(|(i, &c)| {
            let n = if spec.noise_sigma > 0.0 { spec.noise_sigma * noise.normal(i) } else { 0.0 };
            (c as f64 * gain + n).round().clamp(0.0, 255.0) as u8
        })
        .collect()
}
