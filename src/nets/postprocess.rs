//! GG-CNN's post-processing of the four raw network maps into grasp maps.
pub use crate::grasp::maps::*;

/// Raw network maps (`[4, size, size]` row-major: quality, cos 2φ, sin 2φ, width/150) to
/// blurred grasp maps.
///
/// GG-CNN blurs the angle map itself (σ = 2), which averages grasps at +89° and −89° — the same
/// grasp — into one at 0°, the worst possible answer, wherever the predicted axis is near
/// vertical. Here the blur (same σ) acts on cos 2φ and sin 2φ, and the angle is taken after it.
pub fn postprocess(raw: &[f32], size: usize) -> GraspMaps {
    let n = size * size;
    let (q, rest) = raw.split_at(n);
    let (cos, rest) = rest.split_at(n);
    let (sin, width) = rest.split_at(n);
    let (cos, sin) = (gaussian_blur(cos, size, size, 2.0), gaussian_blur(sin, size, size, 2.0));
    let angle: Vec<f32> = cos.iter().zip(&sin).map(|(&c, &s)| s.atan2(c) / 2.0).collect();
    let width: Vec<f32> = width[..n].iter().map(|&v| v * WIDTH_SCALE).collect();
    GraspMaps {
        size,
        quality: gaussian_blur(q, size, size, 2.0),
        angle,
        width_px: gaussian_blur(&width, size, size, 1.0),
    }
}
