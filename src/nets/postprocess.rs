//! GG-CNN's post-processing of the four raw network maps into grasp maps.
pub use crate::grasp::maps::*;

/// Raw network maps (`[4, size, size]` row-major: quality, cos 2φ, sin 2φ, width/150) to
/// blurred grasp maps.
pub fn postprocess(raw: &[f32], size: usize) -> GraspMaps {
    let n = size * size;
    let (q, rest) = raw.split_at(n);
    let (cos, rest) = rest.split_at(n);
    let (sin, width) = rest.split_at(n);
    let angle: Vec<f32> = cos.iter().zip(sin).map(|(&c, &s)| s.atan2(c) / 2.0).collect();
    let width: Vec<f32> = width[..n].iter().map(|&v| v * WIDTH_SCALE).collect();
    GraspMaps {
        size,
        quality: gaussian_blur(q, size, size, 2.0),
        angle: gaussian_blur(&angle, size, size, 2.0),
        width_px: gaussian_blur(&width, size, size, 1.0),
    }
}
