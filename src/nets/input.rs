//! What a net sees: depth (GG-CNN's input), colour, or both, and how each image becomes the
//! net's input planes.
use serde::{Deserialize, Serialize};

use super::preprocess::prepare;

/// A net's input modality. Weight files record it; nets default to depth.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Input {
    /// One plane: depth, in-painted, mean subtracted, clipped (GG-CNN).
    #[default]
    Depth,
    /// Three planes: red, green, blue in [0, 1], each minus its image mean.
    Rgb,
    /// Four planes: the depth plane, then the three colour planes.
    Rgbd,
}

impl Input {
    pub fn channels(self) -> usize {
        match self {
            Input::Depth => 1,
            Input::Rgb => 3,
            Input::Rgbd => 4,
        }
    }

    pub fn uses_depth(self) -> bool {
        self != Input::Rgb
    }

    pub fn uses_rgb(self) -> bool {
        self != Input::Depth
    }

    pub fn as_str(self) -> &'static str {
        match self {
            Input::Depth => "depth",
            Input::Rgb => "rgb",
            Input::Rgbd => "rgbd",
        }
    }
}

impl std::fmt::Display for Input {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Interleaved 8-bit RGB (`side`² × 3 bytes) as three planes in [0, 1].
pub fn rgb_planes(rgb: &[u8], side: usize) -> Vec<f32> {
    let n = side * side;
    let mut planes = vec![0.0f32; 3 * n];
    for (i, px) in rgb.chunks_exact(3).take(n).enumerate() {
        for c in 0..3 {
            planes[c * n + i] = px[c] as f32 / 255.0;
        }
    }
    planes
}

/// The net's input planes (channel-major, `channels() × side²`) from a depth image in metres and
/// colour planes in [0, 1] (`rgb_planes`); the images the modality does not use may be empty.
pub fn assemble(input: Input, depth: &[f32], rgb: &[f32], side: usize) -> Vec<f32> {
    let n = side * side;
    let mut x = Vec::with_capacity(input.channels() * n);
    if input.uses_depth() {
        x.extend(prepare(depth, side));
    }
    if input.uses_rgb() {
        for plane in rgb.chunks_exact(n).take(3) {
            let mean = plane.iter().map(|&v| v as f64).sum::<f64>() / n as f64;
            x.extend(plane.iter().map(|&v| v - mean as f32));
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn planes_follow_the_modality() {
        let side = 2;
        let depth = [0.5, 0.5, 0.7, 0.7];
        let rgb = rgb_planes(&[255, 0, 0, 255, 0, 0, 0, 0, 255, 0, 0, 255], side);
        let d = assemble(Input::Depth, &depth, &[], side);
        assert!(d.iter().zip([-0.1, -0.1, 0.1, 0.1]).all(|(a, b)| (a - b).abs() < 1e-6), "{d:?}");
        let x = assemble(Input::Rgbd, &depth, &rgb, side);
        assert_eq!(x.len(), 16);
        // Red: two full, two empty pixels -> ±0.5 about its mean; green is all zero.
        assert_eq!(&x[4..8], &[0.5, 0.5, -0.5, -0.5]);
        assert_eq!(&x[8..12], &[0.0; 4]);
        assert_eq!(&x[12..16], &[-0.5, -0.5, 0.5, 0.5]);
        assert_eq!(assemble(Input::Rgb, &depth, &rgb, side), x[4..].to_vec());
    }
}
