//! Placing a pixel grasp in the world from the depth image alone: the pads' fit.
//!
//! A network's grasp is a centre, an angle and a width; the gripper needs more — how low the
//! pads may go and whether they can get there. Along the closing axis the depth image gives a
//! height profile (the highest reading across the pads' width at each step). From it:
//! - the floor is the lowest strip of the profile within the gripper's reach (the table, or
//!   the tool the grasped one lies on);
//! - the grasped part is everything standing more than `RAISED` above the floor within the
//!   predicted opening, gaps included (the pads close on its outside, as the oracle's labels
//!   do); the grasp is re-centred on that part and the opening set to its extent plus
//!   `OPENING_MARGIN`;
//! - the pads come down just outside it, from the opening to their own thickness beyond it:
//!   that strip must be free (nothing above the floor by more than `RAISED`), or the pads
//!   would land on another part of the tool — a ring handle, the other arm — and close over
//!   the part instead of around it. Such grasps are refused, and the next peak is tried; so
//!   are strips outside the image or without a reading (an unseen strip taken as clear cost
//!   whole clutter scenes: the arm stalled on tools it never saw).
//! - in a pile no grasp may pass that; `to_world_relaxed`, the selector's fallback, lets the
//!   pads come down on the tool under the grasped one when the grasped one stands
//!   `RELAXED_PINCH` above it.
//! The same check the oracle makes with segmentation, made here with depth a real wrist
//! camera gives.
use nalgebra::Vector3;

use super::maps::GraspCandidate;
use super::oracle::{MIN_PINCH, OPENING_MARGIN, PAD_THICKNESS, PAD_WIDTH};
use super::select::WorldGrasp;
use crate::camera::Frame;
use crate::robot::MAX_OPENING;

/// A reading this far above the floor is something the pads cannot pass, metres.
pub const RAISED: f64 = 0.001;
/// In a pile, the pads may come down on the tool below the grasped one if the grasped one
/// stands this far above it, metres (pads resting on a ring handle beside a shaft, its own
/// height, get less and close over the shaft).
pub const RELAXED_PINCH: f64 = 0.003;

/// How a pixel grasp is turned into a world grasp.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Placement {
    /// Re-centre, re-size and check the pads' landing strips against the depth image.
    #[default]
    PadFit,
    /// GG-CNN as published: the predicted centre and width; the pads go down to the highest
    /// surface under their footprint that lies below the grasp's top.
    AsPredicted,
}

impl Placement {
    pub fn as_str(self) -> &'static str {
        match self {
            Placement::PadFit => "pad-fit",
            Placement::AsPredicted => "as-predicted",
        }
    }
}

/// Heights (world z) along the closing axis through a pixel, one per pixel step from −reach
/// to +reach, each the highest reading across the pads' width; +∞ where a step has no depth
/// reading, None where it leaves the image.
struct Profile {
    heights: Vec<Option<f64>>,
    /// Index of the grasp centre in `heights`.
    mid: usize,
}

impl Profile {
    fn along(frame: &Frame, col: f64, row: f64, axis: (f64, f64), reach_px: usize, half_width_px: f64) -> Profile {
        let across = (-axis.1, axis.0);
        let n_across = (2.0 * half_width_px).ceil().max(1.0) as usize;
        let heights = (-(reach_px as i64)..=reach_px as i64)
            .map(|t| {
                let mut top: Option<f64> = None;
                for j in 0..=n_across {
                    let a = -half_width_px + 2.0 * half_width_px * j as f64 / n_across as f64;
                    let u = col + t as f64 * axis.0 + a * across.0;
                    let v = row + t as f64 * axis.1 + a * across.1;
                    let (ur, vr) = (u.round(), v.round());
                    if ur < 0.0 || vr < 0.0 || ur >= frame.width() as f64 || vr >= frame.height() as f64 {
                        return None;
                    }
                    // No reading inside the image is something nearer than the camera's
                    // minimum range (or the gripper itself): an obstacle, infinitely high.
                    let z = frame.deproject(ur as usize, vr as usize).map_or(f64::INFINITY, |p| p.z);
                    top = Some(top.map_or(z, |h: f64| h.max(z)));
                }
                top
            })
            .collect();
        Profile { heights, mid: reach_px }
    }

    /// Height at signed offset `t` px from the centre.
    fn at(&self, t: i64) -> Option<f64> {
        let i = self.mid as i64 + t;
        if i < 0 || i >= self.heights.len() as i64 {
            return None;
        }
        self.heights[i as usize]
    }
}

/// For piles, where every grasp's pads would land on another tool: the pad fit that lets the
/// pads come down on what lies under the grasped part when it stands `RELAXED_PINCH` above it.
/// The selector falls back to it when `to_world` places none of a frame's grasps.
pub fn to_world_relaxed(frame: &Frame, g: &GraspCandidate) -> Option<WorldGrasp> {
    pad_fit(frame, g, true)
}

/// The world grasp for a pixel grasp, or None where the frame has no depth to place it or, with
/// `PadFit`, where the pads cannot close around the part.
pub fn to_world(frame: &Frame, g: &GraspCandidate, placement: Placement) -> Option<WorldGrasp> {
    match placement {
        Placement::PadFit => pad_fit(frame, g, false),
        Placement::AsPredicted => as_predicted(frame, g),
    }
}

fn closing_axis(frame: &Frame, angle: f32) -> ((f64, f64), f64) {
    // Closing direction: image axis (cos a, −sin a) in (col, row) = camera (x, y).
    let (s, c) = (angle as f64).sin_cos();
    let dir_world = frame.pose.rotation * Vector3::new(c, -s, 0.0);
    ((c, -s), dir_world.y.atan2(dir_world.x))
}

/// Where the part standing above `base` lies on the profile and where the pads come down.
struct Fit {
    /// Offset (px) from the pixel to the part's middle along the closing axis.
    shift: f64,
    opening: f64,
    /// Highest reading in the pads' landing strips (+∞ where a strip leaves the image or has
    /// no reading).
    landing: f64,
}

fn fit_at(profile: &Profile, base: f64, limit: i64, px_per_m: f64) -> Option<Fit> {
    let raised = |t: i64| profile.at(t).map(|h| h > base + RAISED);
    // The part's outer extent on each side within the predicted opening (gaps spanned).
    let extent = |side: i64| (1..=limit).filter(|&t| raised(side * t) == Some(true)).max().unwrap_or(0);
    let (plus, minus) = (extent(1), extent(-1));
    let chord_px = (plus + minus) as f64 + 1.0;
    let opening = chord_px / px_per_m + OPENING_MARGIN;
    if opening > MAX_OPENING {
        return None;
    }
    // Re-centre on the part: the pads close symmetrically about the TCP.
    let shift = 0.5 * (plus - minus) as f64;
    let half_open_px = 0.5 * opening * px_per_m;
    let pad_px = PAD_THICKNESS * px_per_m;
    let mut landing = f64::NEG_INFINITY;
    for side in [-1.0, 1.0] {
        let from = (shift + side * (0.5 * chord_px + 1.0)).round() as i64;
        let to = (shift + side * (half_open_px + pad_px)).round() as i64;
        // A strip the camera does not see (outside the image) counts as blocked: near the
        // image's edge the wrist camera, offset from the fingers, may never see it.
        for t in from.min(to)..=from.max(to) {
            landing = landing.max(profile.at(t).unwrap_or(f64::INFINITY));
        }
    }
    Some(Fit { shift, opening, landing })
}

fn pad_fit(frame: &Frame, g: &GraspCandidate, relaxed: bool) -> Option<WorldGrasp> {
    let z_cam = frame.depth_at(g.col, g.row) as f64;
    if z_cam <= 0.0 {
        return None;
    }
    let px_per_m = frame.intrinsics.fx / z_cam;
    let (axis, yaw) = closing_axis(frame, g.angle);
    let reach_px = ((0.5 * MAX_OPENING + PAD_THICKNESS) * px_per_m).ceil() as usize + 2;
    let profile = Profile::along(frame, g.col as f64, g.row as f64, axis, reach_px, 0.5 * PAD_WIDTH * px_per_m);
    let top = profile.at(0).filter(|h| h.is_finite())?;
    let floor = profile.heights.iter().flatten().copied().fold(f64::INFINITY, f64::min);
    if !floor.is_finite() {
        return None;
    }
    if top - floor < MIN_PINCH as f64 {
        return None; // nothing to pinch here
    }
    let limit = ((0.5 * g.width_px as f64).round() as i64).clamp(1, reach_px as i64);
    // The level the pads stop at: the floor; in a pile (`relaxed`), raised to what the pads
    // would land on until the part and its landing strips agree.
    let mut base = floor;
    let mut fit = fit_at(&profile, base, limit, px_per_m)?;
    for _ in 0..8 {
        if fit.landing <= base + RAISED {
            break;
        }
        if !relaxed || top - fit.landing < RELAXED_PINCH {
            return None; // the pads would land on something
        }
        base = fit.landing;
        fit = fit_at(&profile, base, limit, px_per_m)?;
    }
    if fit.landing > base + RAISED {
        return None;
    }
    let (shift, opening, landing) = (fit.shift, fit.opening, fit.landing);
    let centre_px = (g.col as f64 + shift * axis.0, g.row as f64 + shift * axis.1);
    let centre_cam = frame.intrinsics.deproject(centre_px.0, centre_px.1, z_cam);
    let centre = frame.pose * centre_cam;
    Some(WorldGrasp {
        position: [centre.x, centre.y, top],
        yaw,
        opening,
        floor_z: landing.min(top),
        quality: g.quality,
        pixel: *g,
    })
}

fn as_predicted(frame: &Frame, g: &GraspCandidate) -> Option<WorldGrasp> {
    let centre = frame.deproject(g.col, g.row)?;
    let z = frame.depth_at(g.col, g.row) as f64;
    let px_per_m = frame.intrinsics.fx / z;
    let ((c, ms), yaw) = closing_axis(frame, g.angle);
    let s = -ms;
    let opening = (g.width_px as f64 / px_per_m).clamp(0.0, MAX_OPENING);
    // Floor: the highest surface under the pads' footprint (from fully open to just outside
    // the grasped part) that still lies MIN_PINCH below the grasp's top, so the pads close on
    // its sides; higher readings are taken for the grasped tool's own raised parts.
    let reach = 0.5 * opening + PAD_THICKNESS;
    let inner = 0.5 * (g.width_px as f64 / px_per_m - OPENING_MARGIN).max(0.0) + 2.0 / px_per_m;
    let half_width = 0.5 * PAD_WIDTH;
    let pinch_top = centre.z - MIN_PINCH as f64;
    let (mut floor_z, mut lowest) = (f64::NEG_INFINITY, f64::INFINITY);
    for side in [-1.0, 1.0] {
        for i in 0..5 {
            let t = inner + (reach - inner).max(0.0) * i as f64 / 4.0;
            for j in 0..5 {
                let a = -half_width + 2.0 * half_width * j as f64 / 4.0;
                let (du, dv) = (side * t * c - a * s, -side * t * s - a * c);
                let (u, v) = (g.col as f64 + du * px_per_m, g.row as f64 + dv * px_per_m);
                if u < 0.0 || v < 0.0 || u >= frame.width() as f64 - 0.5 || v >= frame.height() as f64 - 0.5 {
                    continue;
                }
                if let Some(p) = frame.deproject(u.round() as usize, v.round() as usize) {
                    lowest = lowest.min(p.z);
                    if p.z <= pinch_top {
                        floor_z = floor_z.max(p.z);
                    }
                }
            }
        }
    }
    if !floor_z.is_finite() {
        floor_z = lowest;
    }
    if !floor_z.is_finite() {
        return None;
    }
    Some(WorldGrasp { position: [centre.x, centre.y, centre.z], yaw, opening, floor_z: floor_z.min(centre.z), quality: g.quality, pixel: *g })
}

#[cfg(test)]
mod tests {
    use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

    use super::*;
    use crate::camera::Intrinsics;

    const CAMERA_HEIGHT: f32 = 0.4;

    /// A camera 0.4 m above a table, looking straight down; `raised` marks columns (all rows)
    /// standing 5 mm above the table.
    fn frame(raised: &[std::ops::RangeInclusive<usize>]) -> Frame {
        let intrinsics = Intrinsics::from_fovy(300, 300, 45.0);
        // Camera x = world x, camera y = world −y, optical axis = world −z.
        let rotation = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
        let pose = Isometry3::from_parts(Translation3::new(0.0, 0.0, CAMERA_HEIGHT as f64), rotation);
        let mut depth = vec![CAMERA_HEIGHT; 300 * 300];
        for row in 0..300 {
            for r in raised {
                for col in r.clone() {
                    depth[row * 300 + col] = CAMERA_HEIGHT - 0.005;
                }
            }
        }
        Frame { intrinsics, pose, depth, rgb: Vec::new() }
    }

    fn candidate(col: usize) -> GraspCandidate {
        GraspCandidate { row: 150, col, angle: 0.0, width_px: 30.0, quality: 0.9 }
    }

    #[test]
    fn pad_fit_centres_on_the_part_and_sizes_the_opening_to_it() {
        let f = frame(&[147..=152]);
        let g = to_world(&f, &candidate(148), Placement::PadFit).expect("a free bar is graspable");
        let px_per_m = f.intrinsics.fx / (CAMERA_HEIGHT as f64 - 0.005);
        // Bar centre: column 149.5, the image centre, so world x = 0.
        assert!(g.position[0].abs() < 0.5 / px_per_m, "x {}", g.position[0]);
        assert!((g.opening - (6.0 / px_per_m + OPENING_MARGIN)).abs() < 1e-9, "opening {}", g.opening);
        assert!(g.floor_z.abs() < 1e-6 && (g.position[2] - 0.005).abs() < 1e-6, "{g:?}");
    }

    #[test]
    fn pad_fit_refuses_pads_landing_on_another_part() {
        // A second part (a ring handle's side) where the pads come down.
        let f = frame(&[147..=152, 165..=170]);
        assert!(to_world(&f, &candidate(148), Placement::PadFit).is_none());
        // As published, GG-CNN's placement takes it, with the pads stopping on that part.
        let g = to_world(&f, &candidate(148), Placement::AsPredicted).expect("as predicted places it");
        assert!(g.floor_z.is_finite());
        // Far enough out, the pads land on the table again.
        let f = frame(&[147..=152, 185..=190]);
        assert!(to_world(&f, &candidate(148), Placement::PadFit).is_some());
    }

    #[test]
    fn pad_fit_refuses_pads_it_cannot_see_land() {
        // A bar at the image's edge: the far pad's strip is outside the view.
        let f = frame(&[290..=295]);
        assert!(to_world(&f, &candidate(292), Placement::PadFit).is_none());
        // No depth where a pad comes down: something nearer than the camera's minimum range.
        let mut f = frame(&[147..=152]);
        for row in 0..300 {
            for col in 165..=170 {
                f.depth[row * 300 + col] = 0.0;
            }
        }
        assert!(to_world(&f, &candidate(148), Placement::PadFit).is_none());
    }

    #[test]
    fn in_a_pile_the_pads_may_land_on_the_tool_below() {
        // A 4 mm bar lying across a wide 5 mm tool: strict fit refuses, relaxed lands on it.
        let mut f = frame(&[]);
        for row in 0..300 {
            for col in 120..=180 {
                f.depth[row * 300 + col] = CAMERA_HEIGHT - 0.005;
            }
            for col in 147..=152 {
                f.depth[row * 300 + col] = CAMERA_HEIGHT - 0.009;
            }
        }
        assert!(to_world(&f, &candidate(148), Placement::PadFit).is_none());
        let g = to_world_relaxed(&f, &candidate(148)).expect("the bar stands 4 mm above the tool under it");
        assert!((g.floor_z - 0.005).abs() < 1e-6 && (g.position[2] - 0.009).abs() < 1e-6, "{g:?}");
        // A ring handle's side beside a shaft, both on the table, gives too little to pinch.
        let f = frame(&[147..=152, 165..=170]);
        assert!(to_world_relaxed(&f, &candidate(148)).is_none());
    }

    #[test]
    fn pad_fit_refuses_a_grasp_on_the_bare_table() {
        assert!(to_world(&frame(&[]), &candidate(148), Placement::PadFit).is_none());
    }
}
