//! Grasp rectangles in Cornell's convention and the rectangle (IoU) metric.
//!
//! A rectangle's first edge (corner 0 → corner 1) runs along the gripper's closing axis; its
//! length is the opening in pixels, the second edge (1 → 2) the jaw's breadth. Angles follow the
//! grasp maps: radians in [-π/2, π/2), counter-clockwise from the column axis with rows pointing
//! up, as GG-CNN reads Cornell's `cpos.txt`.
use std::f32::consts::PI;

use crate::grasp::maps::GraspCandidate;

/// IoU a prediction must exceed to match a ground-truth rectangle.
pub const IOU_THRESHOLD: f32 = 0.25;
/// Largest angle difference of a match, radians (30°).
pub const MAX_ANGLE_DIFF: f32 = PI / 6.0;

#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct GraspRect {
    /// Centre, (row, col) in pixels.
    pub row: f32,
    pub col: f32,
    pub angle: f32,
    /// Along the closing axis (the opening), pixels.
    pub length: f32,
    /// Across it (the jaw), pixels.
    pub breadth: f32,
}

pub use crate::grasp::maps::{angle_diff, wrap_half_turn};

impl GraspRect {
    /// The pixel grasp this rectangle labels in a `side`×`side` image: its centre (rounded, in
    /// the image), its angle, its length as the opening.
    pub fn pixel_grasp(&self, side: usize) -> crate::grasp::maps::GraspCandidate {
        let (row, col) = (self.row.round().max(0.0) as usize, self.col.round().max(0.0) as usize);
        crate::grasp::maps::GraspCandidate { row: row.min(side - 1), col: col.min(side - 1), angle: self.angle, width_px: self.length, quality: 1.0 }
    }

    /// From four corners `(row, col)`, in Cornell's order.
    pub fn from_corners(p: &[(f32, f32); 4]) -> GraspRect {
        let (dy, dx) = (p[1].0 - p[0].0, p[1].1 - p[0].1);
        let row = p.iter().map(|q| q.0).sum::<f32>() / 4.0;
        let col = p.iter().map(|q| q.1).sum::<f32>() / 4.0;
        GraspRect {
            row,
            col,
            angle: wrap_half_turn((-dy).atan2(dx)),
            length: dx.hypot(dy),
            breadth: (p[2].0 - p[1].0).hypot(p[2].1 - p[1].1),
        }
    }

    /// GG-CNN's rectangle for a predicted grasp: breadth half the length.
    pub fn from_candidate(g: &GraspCandidate) -> GraspRect {
        GraspRect { row: g.row as f32, col: g.col as f32, angle: g.angle, length: g.width_px, breadth: g.width_px / 2.0 }
    }

    /// Corners `(row, col)` in Cornell's order (first edge along the closing axis).
    pub fn corners(&self) -> [(f32, f32); 4] {
        let (s, c) = self.angle.sin_cos();
        let (hl, hb) = (self.length / 2.0, self.breadth / 2.0);
        // Closing axis in (row, col) with rows growing downwards: (-sin, cos); across: (cos, sin).
        let (ar, ac) = (-s * hl, c * hl);
        let (nr, nc) = (c * hb, s * hb);
        let (r, k) = (self.row, self.col);
        [(r - ar + nr, k - ac + nc), (r + ar + nr, k + ac + nc), (r + ar - nr, k + ac - nc), (r - ar - nr, k - ac - nc)]
    }

    /// The same rectangle shrunk to the central `fraction` of its length (GG-CNN's quality
    /// label is its central third).
    pub fn central(&self, fraction: f32) -> GraspRect {
        GraspRect { length: self.length * fraction, ..*self }
    }

    pub fn area(&self) -> f32 {
        self.length * self.breadth
    }

    /// Intersection over union with another rectangle (exact polygon clipping).
    pub fn iou(&self, other: &GraspRect) -> f32 {
        let inter = polygon_area(&clip(&self.corners(), &other.corners()));
        let union = self.area() + other.area() - inter;
        if union <= 0.0 {
            0.0
        } else {
            inter / union
        }
    }

    /// Whether this prediction matches `truth` under the rectangle metric.
    pub fn matches(&self, truth: &GraspRect) -> bool {
        angle_diff(self.angle, truth.angle) <= MAX_ANGLE_DIFF + 1e-6 && self.iou(truth) > IOU_THRESHOLD
    }

    /// True when pixel centre (row, col) lies inside.
    pub fn contains(&self, row: f32, col: f32) -> bool {
        let (s, c) = self.angle.sin_cos();
        let (dr, dc) = (row - self.row, col - self.col);
        let along = -s * dr + c * dc;
        let across = c * dr + s * dc;
        along.abs() <= self.length / 2.0 && across.abs() <= self.breadth / 2.0
    }
}

/// Twice the signed area of a polygon (positive counter-clockwise in (x, y) = (col, row)).
fn signed_area2(p: &[(f32, f32)]) -> f32 {
    let n = p.len();
    (0..n).map(|i| {
        let (a, b) = (p[i], p[(i + 1) % n]);
        a.1 * b.0 - b.1 * a.0
    }).sum()
}

fn polygon_area(p: &[(f32, f32)]) -> f32 {
    if p.len() < 3 {
        return 0.0;
    }
    signed_area2(p).abs() / 2.0
}

/// Sutherland–Hodgman: the part of convex polygon `subject` inside convex polygon `clipper`.
fn clip(subject: &[(f32, f32)], clipper: &[(f32, f32)]) -> Vec<(f32, f32)> {
    let orient = signed_area2(clipper).signum();
    // Point on the inner side of edge a→b (or on it).
    let inside = |p: (f32, f32), a: (f32, f32), b: (f32, f32)| {
        let cross = (b.1 - a.1) * (p.0 - a.0) - (b.0 - a.0) * (p.1 - a.1);
        cross * orient >= 0.0
    };
    let intersect = |p: (f32, f32), q: (f32, f32), a: (f32, f32), b: (f32, f32)| {
        let (x1, y1, x2, y2) = (p.1, p.0, q.1, q.0);
        let (x3, y3, x4, y4) = (a.1, a.0, b.1, b.0);
        let den = (x1 - x2) * (y3 - y4) - (y1 - y2) * (x3 - x4);
        if den.abs() < 1e-12 {
            return p;
        }
        let t = ((x1 - x3) * (y3 - y4) - (y1 - y3) * (x3 - x4)) / den;
        (y1 + t * (y2 - y1), x1 + t * (x2 - x1))
    };
    let mut out: Vec<(f32, f32)> = subject.to_vec();
    for i in 0..clipper.len() {
        if out.is_empty() {
            break;
        }
        let (a, b) = (clipper[i], clipper[(i + 1) % clipper.len()]);
        let input = std::mem::take(&mut out);
        for j in 0..input.len() {
            let (cur, prev) = (input[j], input[(j + input.len() - 1) % input.len()]);
            match (inside(cur, a, b), inside(prev, a, b)) {
                (true, true) => out.push(cur),
                (true, false) => {
                    out.push(intersect(prev, cur, a, b));
                    out.push(cur);
                }
                (false, true) => out.push(intersect(prev, cur, a, b)),
                (false, false) => {}
            }
        }
    }
    out
}
