//! The oracle grasp source: analytic antipodal grasp maps from the simulator's ground truth.
//!
//! For every pixel of a graspable object (from a segmentation render) and each of `ANGLES`
//! closing directions it measures the object's outer extent through the pixel (the pads
//! close on the outside of the object), then keeps the
//! direction whose chord is narrowest and checks that the grasp is physically sound:
//! - the chord fits the gripper's stroke with room to open around it;
//! - the pixel lies in the central third of the chord (GG-CNN's label convention);
//! - both contacts are antipodal: the object's outward boundary normal at each end lies within
//!   the friction cone around the closing direction;
//! - the pads' sweep, from fully open to the contacts, crosses no other part of the same tool
//!   (ring handles, the other arm), and the pads, which come down to the highest surface under
//!   it (the table, or a tool the grasped one lies on), still close on the part's sides: it
//!   stands at least `MIN_PINCH` above that surface.
//! Quality then falls off with distance from the object's centre of mass (in the world, from
//! the simulator), because long steel tools held far from it twist out of the pads.
use std::f32::consts::PI;

use nalgebra::Point3;

use super::maps::{GraspCandidate, GraspMaps};
use crate::robot::camera::Frame;
use crate::robot::gripper::{MAX_OPENING, PAD_THICKNESS, PAD_WIDTH};

pub const ANGLES: usize = 12;
/// Friction coefficient assumed for the antipodal test (below the pads' 1.0, for margin).
pub const FRICTION: f32 = 1.0;
/// Opening added around the object's width before closing, metres.
pub const OPENING_MARGIN: f64 = 0.02;
/// Scale of the centre-of-mass preference, metres.
pub const COM_SCALE: f64 = 0.05;
/// The grasped part must rise this far above the surface the pads come down to, metres.
pub const MIN_PINCH: f32 = 0.0015;

/// What the oracle may know about the scene: the exact depth (the sensor's range limits
/// only), which object each pixel shows and where each object's centre of mass is.
pub struct GroundTruth<'a> {
    pub exact: &'a Frame,
    /// Per pixel: object index (into `com`), or -1 for table, robot and background.
    pub labels: &'a [i32],
    pub com: &'a [Point3<f64>],
}

pub struct Oracle;

impl Oracle {
    pub fn maps(&self, frame: &Frame, truth: &GroundTruth) -> GraspMaps {
        let (w, h) = (frame.width(), frame.height());
        let n = w * h;
        let mut maps = GraspMaps { size: w, quality: vec![0.0; n], angle: vec![0.0; n], width_px: vec![0.0; n] };
        let dirs = directions();
        let ctx = Ctx { frame, labels: truth.labels, w, h };
        for row in 0..h {
            for col in 0..w {
                let Some(Chord { label, z, px_per_m, k, plus, minus }) = ctx.chord_at(&dirs, col, row) else { continue };
                let chord = plus + minus;
                if (plus - minus).abs() > chord / 3.0 + 1.0 {
                    continue; // outside the chord's central third
                }
                let (dx, dy) = dirs[k];
                let (c, r) = (col as f32, row as f32);
                let end_plus = (c + dx * plus, r + dy * plus);
                let end_minus = (c - dx * minus, r - dy * minus);
                if !ctx.within_cone(end_plus, (dx, dy), label) || !ctx.within_cone(end_minus, (-dx, -dy), label) {
                    continue;
                }
                let opening_m = ((chord / px_per_m) as f64 + OPENING_MARGIN).min(MAX_OPENING);
                let opening_px = opening_m as f32 * px_per_m;
                if !ctx.pads_clear((c, r), (dx, dy), chord, opening_px, px_per_m, z, label) {
                    continue;
                }
                let Some(p) = frame.deproject(col, row) else { continue };
                let i = row * w + col;
                maps.quality[i] = com_preference(&p, &truth.com[label as usize]);
                maps.angle[i] = angle_of(k);
                maps.width_px[i] = opening_px;
            }
        }
        maps
    }
}

/// Candidates for the physics label checker (issue 19): on a grid of `stride` pixels over
/// every tool, the narrowest chord through the pixel within the gripper's stroke, centred on
/// the chord, opened `OPENING_MARGIN` wider than it. None of the oracle's antipodal and pad
/// tests are made: the checker decides. Each comes with its object index; quality is the
/// oracle's centre-of-mass preference (an order, not a verdict). Candidates whose centre lies
/// within `stride / 2` px of an earlier one at a similar angle (15°) are dropped.
pub fn chord_candidates(frame: &Frame, truth: &GroundTruth, stride: usize) -> Vec<(GraspCandidate, usize)> {
    let (w, h) = (frame.width(), frame.height());
    let ctx = Ctx { frame, labels: truth.labels, w, h };
    let dirs = directions();
    let stride = stride.max(1);
    let mut out: Vec<(GraspCandidate, usize)> = Vec::new();
    for row in (stride / 2..h).step_by(stride) {
        for col in (stride / 2..w).step_by(stride) {
            let Some(Chord { label, px_per_m, k, plus, minus, .. }) = ctx.chord_at(&dirs, col, row) else { continue };
            let a = angle_of(k);
            let shift = 0.5 * (plus - minus);
            let (c, r) = ((col as f32 + a.cos() * shift).round(), (row as f32 - a.sin() * shift).round());
            if c < 0.0 || r < 0.0 || c >= w as f32 || r >= h as f32 {
                continue;
            }
            let (c, r) = (c as usize, r as usize);
            let near = out.iter().any(|(g, _)| {
                let d = ((g.row as f32 - r as f32).powi(2) + (g.col as f32 - c as f32).powi(2)).sqrt();
                d < 0.5 * stride as f32 && super::maps::angle_diff(g.angle, a) < 15f32.to_radians()
            });
            if near {
                continue;
            }
            let opening_m = (((plus + minus) / px_per_m) as f64 + OPENING_MARGIN).min(MAX_OPENING);
            let quality = frame.deproject(col, row).map_or(0.0, |p| com_preference(&p, &truth.com[label as usize]));
            let g = GraspCandidate { row: r, col: c, angle: a, width_px: opening_m as f32 * px_per_m, quality };
            out.push((g, label as usize));
        }
    }
    out
}

/// The oracle's quality: falls off with horizontal distance from the tool's centre of mass.
fn com_preference(p: &Point3<f64>, com: &Point3<f64>) -> f32 {
    let d = ((p.x - com.x).powi(2) + (p.y - com.y).powi(2)).sqrt();
    (1.0 / (1.0 + (d / COM_SCALE).powi(2))) as f32
}

/// The narrowest chord through a pixel of a tool.
struct Chord {
    label: i32,
    /// Exact depth at the pixel, m.
    z: f32,
    px_per_m: f32,
    /// Closing direction index (`angle_of`) and the chord's extents either side, pixels.
    k: usize,
    plus: f32,
    minus: f32,
}

/// The grasp angle of closing direction `k` of `ANGLES`.
fn angle_of(k: usize) -> f32 {
    -PI / 2.0 + PI * k as f32 / ANGLES as f32
}

/// The closing directions in (col, row): row grows downwards, angles count counter-clockwise.
fn directions() -> Vec<(f32, f32)> {
    (0..ANGLES).map(|k| (angle_of(k).cos(), -angle_of(k).sin())).collect()
}

struct Ctx<'a> {
    frame: &'a Frame,
    labels: &'a [i32],
    w: usize,
    h: usize,
}

impl Ctx<'_> {
    /// The narrowest chord through the pixel, if it shows a tool with depth.
    fn chord_at(&self, dirs: &[(f32, f32)], col: usize, row: usize) -> Option<Chord> {
        let label = self.labels[row * self.w + col];
        let z = self.frame.depth[row * self.w + col];
        if label < 0 || z <= 0.0 {
            return None;
        }
        let px_per_m = self.frame.intrinsics.fx as f32 / z;
        let (k, plus, minus) = self.narrowest_chord(dirs, col, row, label, px_per_m)?;
        Some(Chord { label, z, px_per_m, k, plus, minus })
    }

    /// The narrowest chord of the tool through a pixel within the stroke (less the opening
    /// margin): its direction index and its extents either side of the pixel, in pixels.
    fn narrowest_chord(&self, dirs: &[(f32, f32)], col: usize, row: usize, label: i32, px_per_m: f32) -> Option<(usize, f32, f32)> {
        let max_px = (MAX_OPENING - OPENING_MARGIN) as f32 * px_per_m;
        let mut best: Option<(usize, f32, f32)> = None;
        for (k, &(dx, dy)) in dirs.iter().enumerate() {
            let plus = self.run(col, row, dx, dy, label, max_px);
            let minus = self.run(col, row, -dx, -dy, label, max_px);
            let len = plus + minus;
            if len <= max_px && best.map_or(true, |b| len < b.1 + b.2) {
                best = Some((k, plus, minus));
            }
        }
        best
    }

    fn label_at(&self, x: f32, y: f32) -> i32 {
        let (xi, yi) = (x.round(), y.round());
        if xi < 0.0 || yi < 0.0 || xi >= self.w as f32 || yi >= self.h as f32 {
            return -2;
        }
        self.labels[yi as usize * self.w + xi as usize]
    }

    fn depth_at(&self, x: f32, y: f32) -> Option<f32> {
        let (xi, yi) = (x.round(), y.round());
        if xi < 0.0 || yi < 0.0 || xi >= self.w as f32 || yi >= self.h as f32 {
            return None;
        }
        let z = self.frame.depth[yi as usize * self.w + xi as usize];
        (z > 0.0).then_some(z)
    }

    /// Distance (px) from (x, y) along (dx, dy) to the object's outermost edge within `limit`:
    /// the pads close on the outside of the object, so gaps inside it (between the arms of
    /// forceps, inside a ring handle) are spanned. Stops at another object or the image edge;
    /// returns a value above `limit` if the object reaches past it.
    fn run(&self, x: usize, y: usize, dx: f32, dy: f32, label: i32, limit: f32) -> f32 {
        let mut last = None;
        let mut t = 0.5;
        while t <= limit + 1.0 {
            let l = self.label_at(x as f32 + dx * t, y as f32 + dy * t);
            if l == label {
                last = Some(t);
            } else if l != -1 {
                break;
            }
            t += 1.0;
        }
        match last {
            Some(t) if t > limit => limit + 2.0,
            Some(t) => t + 0.5,
            None => 0.0,
        }
    }

    /// Is the object's outward normal at boundary point `end` within the friction cone
    /// around `dir`? The normal points from the centroid of the object's pixels near `end`.
    fn within_cone(&self, end: (f32, f32), dir: (f32, f32), label: i32) -> bool {
        let (mut sx, mut sy, mut n) = (0.0f32, 0.0f32, 0);
        for oy in -3i32..=3 {
            for ox in -3i32..=3 {
                let (x, y) = (end.0 + ox as f32, end.1 + oy as f32);
                if self.label_at(x, y) == label {
                    sx += ox as f32;
                    sy += oy as f32;
                    n += 1;
                }
            }
        }
        if n == 0 {
            return false;
        }
        let (nx, ny) = (-sx / n as f32, -sy / n as f32);
        let norm = (nx * nx + ny * ny).sqrt();
        if norm < 1e-3 {
            return false;
        }
        let cos = (nx * dir.0 + ny * dir.1) / norm;
        cos >= (1.0 / (1.0 + FRICTION * FRICTION).sqrt())
    }

    /// Pads sweep from the open position to the contacts on both sides. They come down to
    /// the highest surface under that sweep (the table, or a tool the grasped one lies on), and
    /// the grasped part must stand at least `MIN_PINCH` above it, so the pads close on its
    /// sides and not on its top. `z_object` is the object's depth at the grasp centre.
    fn pads_clear(&self, centre: (f32, f32), dir: (f32, f32), chord: f32, opening_px: f32, px_per_m: f32, z_object: f32, label: i32) -> bool {
        let across = (-dir.1, dir.0);
        let half_width = 0.5 * PAD_WIDTH as f32 * px_per_m;
        // Two pixels clear of the contact, so the object's own jagged edge does not count.
        let inner = 0.5 * chord + 2.0;
        let outer = 0.5 * opening_px + PAD_THICKNESS as f32 * px_per_m;
        let mut floor = f32::INFINITY; // nearest reading = highest surface the pads meet
        for side in [1.0f32, -1.0] {
            for i in 0..5 {
                let t = inner + (outer - inner) * i as f32 / 4.0;
                for j in 0..5 {
                    let s = -half_width + 2.0 * half_width * j as f32 / 4.0;
                    let x = centre.0 + side * dir.0 * t + across.0 * s;
                    let y = centre.1 + side * dir.1 * t + across.1 * s;
                    if self.label_at(x, y) == label {
                        return false; // the pads would land on another part of the same tool
                    }
                    match self.depth_at(x, y) {
                        Some(z) => floor = floor.min(z),
                        None => return false,
                    }
                }
            }
        }
        floor - z_object >= MIN_PINCH
    }
}
