//! GG-CNN's training targets from grasp rectangles: quality 1 (or the rectangle's own) in the central third of each
//! rectangle (along the closing axis), its angle as cos 2φ and sin 2φ, its length in pixels
//! clipped to 150 and divided by 150. Later rectangles overwrite earlier ones where they overlap.
use super::rect::GraspRect;
use crate::grasp::maps::WIDTH_SCALE;

/// What a labelled pixel's quality target is.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum QualityTarget {
    /// 1, as GG-CNN.
    #[default]
    One,
    /// The share of the physics checker's tries its label held (verified sets): where the
    /// checker holds a part only sometimes, the net learns a lower quality there.
    Held,
}

/// `[4, h, w]` row-major: quality, cos 2φ, sin 2φ, width / 150.
pub fn targets(rects: &[GraspRect], h: usize, w: usize) -> Vec<f32> {
    targets_of_quality(rects, &vec![1.0; rects.len()], h, w)
}

/// As `targets`, the quality map set to each rectangle's `quality` (e.g. the share of the
/// physics checker's tries it held) instead of 1.
pub fn targets_of_quality(rects: &[GraspRect], quality: &[f32], h: usize, w: usize) -> Vec<f32> {
    assert_eq!(rects.len(), quality.len(), "one quality per rectangle");
    let n = h * w;
    let mut t = vec![0.0f32; 4 * n];
    let mut angle = vec![0.0f32; n];
    for (rect, &q) in rects.iter().zip(quality) {
        let core = rect.central(1.0 / 3.0);
        let width = rect.length.clamp(0.0, WIDTH_SCALE) / WIDTH_SCALE;
        // Only the rectangle's bounding box can hold pixels inside it.
        let reach = (core.length.hypot(core.breadth) / 2.0).ceil() + 1.0;
        let r0 = (core.row - reach).floor().max(0.0) as usize;
        let r1 = ((core.row + reach).ceil().max(0.0) as usize).min(h.saturating_sub(1));
        let c0 = (core.col - reach).floor().max(0.0) as usize;
        let c1 = ((core.col + reach).ceil().max(0.0) as usize).min(w.saturating_sub(1));
        for r in r0..=r1 {
            for c in c0..=c1 {
                if core.contains(r as f32, c as f32) {
                    let i = r * w + c;
                    t[i] = q;
                    angle[i] = rect.angle;
                    t[3 * n + i] = width;
                }
            }
        }
    }
    for i in 0..n {
        t[n + i] = (2.0 * angle[i]).cos();
        t[2 * n + i] = (2.0 * angle[i]).sin();
    }
    t
}
