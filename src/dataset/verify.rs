//! A dataset's physics-verified labels (issue 19): the scene's verified grasps
//! (`trial::verify`), each view getting the ones it sees, projected into its image.
use super::rect::{wrap_half_turn, GraspRect};
use crate::robot::camera::Frame;
pub use crate::trial::verify::{place, verify_scene, VerifiedGrasp, VerifyConfig, VerifyStats};

/// A verified label as one view sees it.
#[derive(Debug, Clone, Copy)]
pub struct ViewLabel {
    pub rect: GraspRect,
    /// The verified grasp it shows.
    pub grasp: crate::grasp::world_grasp::WorldGrasp,
    pub target: usize,
    pub quality: f64,
}

/// The verified grasps `frame` sees: the label's centre projects into the image onto its own
/// tool (within a pixel; elsewhere it is hidden by another tool or out of view). The rectangle
/// is the verified candidate (`VerifiedGrasp::label`: the chord's midpoint, chord plus margin
/// long) across the closing direction, its breadth half its length.
pub fn project(verified: &[VerifiedGrasp], frame: &Frame, labels: &[i32]) -> Vec<ViewLabel> {
    let (w, h) = (frame.width() as i64, frame.height() as i64);
    let mut out = Vec::new();
    for v in verified {
        let g = &v.grasp;
        let c = v.label.centre;
        let p = nalgebra::Point3::new(c[0], c[1], c[2]);
        let d = nalgebra::Vector3::new(g.yaw.cos(), g.yaw.sin(), 0.0) * (0.5 * v.label.opening);
        let (Some((u, r)), Some(a), Some(b)) = (frame.project(&p), frame.project(&(p + d)), frame.project(&(p - d))) else { continue };
        let (ui, ri) = (u.round() as i64, r.round() as i64);
        let seen = (-1..=1).any(|dr| {
            (-1..=1).any(|dc| {
                let (rr, cc) = (ri + dr, ui + dc);
                rr >= 0 && cc >= 0 && rr < h && cc < w && labels[(rr * w + cc) as usize] == v.target as i32
            })
        });
        if !seen {
            continue;
        }
        let (dcol, drow) = (a.0 - b.0, a.1 - b.1);
        let length = dcol.hypot(drow) as f32;
        let angle = wrap_half_turn((-drow).atan2(dcol) as f32);
        out.push(ViewLabel {
            rect: GraspRect { row: r as f32, col: u as f32, angle, length, breadth: length / 2.0 },
            grasp: v.grasp,
            target: v.target,
            quality: v.quality,
        });
    }
    out
}
