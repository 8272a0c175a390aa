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
//!   are strips outside the image or, on exact depth, without a reading (an unseen strip
//!   taken as clear cost whole clutter scenes: the arm stalled on tools it never saw).
//! - in a pile no grasp may pass that; `to_world_relaxed`, the selector's fallback, lets the
//!   pads come down on the tool under the grasped one when the grasped one stands
//!   `RELAXED_PINCH` above it.
//!
//! The same check the oracle makes with segmentation, made here with depth a real wrist
//! camera gives.
//!
//! With a real sensor (`DepthNoise` not exact) the depth is noisy, quantised and has holes, so
//! the fit reads it robustly: the frame is median-filtered over valid readings first (which
//! fills isolated holes and cuts the noise to ~0.42σ); "raised" means above the floor by
//! more than one depth quantum's ¾ plus `NOISE_SIGMAS` filtered σ at that depth (never less
//! than `RAISED`); a step across the pads with no reading is unseen, not an obstacle, and a
//! landing strip is blocked only by a raised reading or when less than half of it is seen;
//! the floor is the lowest step's median, and the pads stop at the mean of the unfiltered
//! readings in their clear landing strips (hundreds of readings whose noise dithers the
//! quantisation, so the mean lands within a fraction of a unit of the surface: the 0.3 mm
//! pad clearance stays).
use nalgebra::Vector3;

use super::maps::GraspCandidate;
use super::oracle::{MIN_PINCH, OPENING_MARGIN};
use super::world_grasp::WorldGrasp;
use crate::robot::camera::Frame;
use crate::robot::gripper::{MAX_OPENING, PAD_THICKNESS, PAD_WIDTH};
use crate::sensor::spec::{Noise, SensorSpec};

/// A reading this far above the floor is something the pads cannot pass, metres.
pub const RAISED: f64 = 0.001;
/// In a pile, the pads may come down on the tool below the grasped one if the grasped one
/// stands this far above it, metres (pads resting on a ring handle beside a shaft, its own
/// height, get less and close over the shaft).
pub const RELAXED_PINCH: f64 = 0.003;
/// How many (median-filtered) standard deviations above the floor a reading must stand to be
/// taken as raised: with ~500 readings per landing strip, 2.5σ keeps false obstacles rare.
pub const NOISE_SIGMAS: f64 = 2.5;
/// σ of a 3×3 median of Gaussian readings over σ of one reading (1.2533 / √9).
const MEDIAN_GAIN: f64 = 0.42;

/// What the placement knows of its depth sensor's errors (from its data sheet, the sensor
/// file): the depth unit and the axial noise.
#[derive(Debug, Clone, PartialEq)]
pub struct DepthNoise {
    pub unit_m: f64,
    pub noise: Noise,
    /// Exact depth (the `ideal` sensor): the fit reads it as it is.
    pub exact: bool,
}

impl DepthNoise {
    pub const EXACT: DepthNoise = DepthNoise { unit_m: 0.0, noise: Noise::None, exact: true };

    pub fn of(spec: &SensorSpec) -> DepthNoise {
        DepthNoise { unit_m: spec.depth_unit_m, noise: spec.noise.clone(), exact: spec.is_ideal() }
    }

    /// σ of one reading at depth z, seen head on.
    fn sigma(&self, z: f64) -> f64 {
        SensorSpec::noise_sigma(&self.noise, z, 0.0)
    }

    /// Height above the floor a filtered reading must exceed to count as raised.
    fn raised(&self, z: f64) -> f64 {
        if self.exact {
            return RAISED;
        }
        RAISED.max(0.75 * self.unit_m + NOISE_SIGMAS * MEDIAN_GAIN * self.sigma(z))
    }
}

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
    /// The PyBullet reproduction's rule (paper 003): the predicted centre, the width widened by
    /// 10 pixels, and the grasp at half the height the depth image gives at the centre: the
    /// pads' lower edges go to half the tool's top above the table, whatever lies under them.
    ZHalf,
}

impl Placement {
    pub fn as_str(self) -> &'static str {
        match self {
            Placement::PadFit => "pad-fit",
            Placement::AsPredicted => "as-predicted",
            Placement::ZHalf => "z-half",
        }
    }
}

/// The readings across the pads' width at one step along the closing axis (world z).
#[derive(Debug, Clone, Copy)]
struct Step {
    /// Highest reading; on exact depth a missing reading counts as +∞ (something nearer than
    /// the camera's minimum range, or the gripper itself); on a real sensor it is skipped.
    max: f64,
    /// Median of the readings (exact depth: `max`).
    median: f64,
    /// Any reading at all (exact depth: always).
    seen: bool,
    /// The unfiltered readings' heights (a real sensor's; empty on exact depth).
    raw_sum: f64,
    raw_n: usize,
}

/// Steps along the closing axis through a pixel, one per pixel from −reach to +reach; None
/// where a step leaves the image.
struct Profile {
    steps: Vec<Option<Step>>,
    /// Index of the grasp centre in `steps`.
    mid: usize,
}

impl Profile {
    /// `frame` is what the fit reads (on a real sensor, median-filtered); `raw`, the frame as
    /// the sensor gave it, only feeds the floor's mean height.
    fn along(frame: &Frame, raw: &Frame, exact: bool, centre: (f64, f64), axis: (f64, f64), reach_px: usize, half_width_px: f64) -> Profile {
        let across = (-axis.1, axis.0);
        let n_across = (2.0 * half_width_px).ceil().max(1.0) as usize;
        let mut readings = Vec::with_capacity(n_across + 1);
        let steps = (-(reach_px as i64)..=reach_px as i64)
            .map(|t| {
                readings.clear();
                let (mut raw_sum, mut raw_n) = (0.0, 0);
                for j in 0..=n_across {
                    let a = -half_width_px + 2.0 * half_width_px * j as f64 / n_across as f64;
                    let u = centre.0 + t as f64 * axis.0 + a * across.0;
                    let v = centre.1 + t as f64 * axis.1 + a * across.1;
                    let (ur, vr) = (u.round(), v.round());
                    if ur < 0.0 || vr < 0.0 || ur >= frame.width() as f64 || vr >= frame.height() as f64 {
                        return None;
                    }
                    match frame.deproject(ur as usize, vr as usize) {
                        Some(p) => readings.push(p.z),
                        None if exact => readings.push(f64::INFINITY),
                        None => {}
                    }
                    if !exact {
                        if let Some(p) = raw.deproject(ur as usize, vr as usize) {
                            raw_sum += p.z;
                            raw_n += 1;
                        }
                    }
                }
                if readings.is_empty() {
                    return Some(Step { max: f64::NEG_INFINITY, median: f64::NEG_INFINITY, seen: false, raw_sum, raw_n });
                }
                let max = readings.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let median = if exact {
                    max
                } else {
                    readings.sort_by(f64::total_cmp);
                    readings[readings.len() / 2]
                };
                Some(Step { max, median, seen: true, raw_sum, raw_n })
            })
            .collect();
        Profile { steps, mid: reach_px }
    }

    /// The step at signed offset `t` px from the centre (None outside the image).
    fn at(&self, t: i64) -> Option<Step> {
        let i = self.mid as i64 + t;
        if i < 0 || i >= self.steps.len() as i64 {
            return None;
        }
        self.steps[i as usize]
    }

    /// Highest seen reading at the centre (a real sensor's: within 2 px of it).
    fn top(&self, exact: bool) -> Option<f64> {
        let r = if exact { 0 } else { 2 };
        (-r..=r).filter_map(|t| self.at(t)).filter(|s| s.seen && s.max.is_finite()).map(|s| s.max).reduce(f64::max)
    }

    /// The lowest step: its highest reading on exact depth, its median on a real sensor.
    fn floor(&self) -> f64 {
        self.steps.iter().flatten().filter(|s| s.seen).map(|s| s.median).fold(f64::INFINITY, f64::min)
    }
}

/// For piles, where every grasp's pads would land on another tool: the pad fit that lets the
/// pads come down on what lies under the grasped part when it stands `RELAXED_PINCH` above it.
/// The selector falls back to it when `to_world` places none of a frame's grasps.
pub fn to_world_relaxed(view: &DepthView, g: &GraspCandidate, noise: &DepthNoise) -> Option<WorldGrasp> {
    pad_fit(view.filtered, view.raw, g, true, noise)
}

/// A frame as the placement reads it: as the sensor gave it, and median-filtered (the same
/// frame on exact depth).
pub struct DepthView<'a> {
    pub raw: &'a Frame,
    pub filtered: &'a Frame,
}

impl<'a> DepthView<'a> {
    pub fn exact(frame: &'a Frame) -> DepthView<'a> {
        DepthView { raw: frame, filtered: frame }
    }
}

/// The world grasp for a pixel grasp, or None where the frame has no depth to place it or, with
/// `PadFit`, where the pads cannot close around the part. On a real sensor `frame` is the
/// median-filtered frame (`median_filtered`).
pub fn to_world(view: &DepthView, g: &GraspCandidate, placement: Placement, noise: &DepthNoise) -> Option<WorldGrasp> {
    match placement {
        Placement::PadFit => pad_fit(view.filtered, view.raw, g, false, noise),
        Placement::AsPredicted => as_predicted(view.filtered, g, noise),
        Placement::ZHalf => z_half(view.filtered, g, noise),
    }
}

/// The 3×3 median of each pixel's valid readings where at least 5 of the 9 are valid (so
/// isolated holes are filled and larger ones kept), no reading elsewhere.
pub fn median_filtered(frame: &Frame) -> Frame {
    let (w, h) = (frame.width(), frame.height());
    let mut depth = vec![0.0f32; w * h];
    for row in 0..h {
        for col in 0..w {
            let interior = row > 0 && col > 0 && row + 1 < h && col + 1 < w;
            let full = interior.then(|| {
                let at = |r: usize, c: usize| frame.depth[r * w + c];
                [
                    at(row - 1, col - 1), at(row - 1, col), at(row - 1, col + 1),
                    at(row, col - 1), at(row, col), at(row, col + 1),
                    at(row + 1, col - 1), at(row + 1, col), at(row + 1, col + 1),
                ]
            });
            depth[row * w + col] = match full {
                // Most pixels: nine valid readings, a sorting network instead of a sort.
                Some(v) if v.iter().all(|&z| z > 0.0) => median9(v),
                _ => median_of_valid(&frame.depth, w, h, row, col),
            };
        }
    }
    Frame { intrinsics: frame.intrinsics, pose: frame.pose, depth, rgb: Vec::new() }
}

/// The median of the valid readings in the 3×3 window at (row, col), 0 with fewer than 5.
fn median_of_valid(depth: &[f32], w: usize, h: usize, row: usize, col: usize) -> f32 {
    let mut window = [0.0f32; 9];
    let mut n = 0;
    for r in row.saturating_sub(1)..(row + 2).min(h) {
        for c in col.saturating_sub(1)..(col + 2).min(w) {
            let z = depth[r * w + c];
            if z > 0.0 {
                window[n] = z;
                n += 1;
            }
        }
    }
    if n < 5 {
        return 0.0;
    }
    let vals = &mut window[..n];
    vals.sort_by(f32::total_cmp);
    vals[n / 2]
}

/// The median of nine positive readings by the 19-exchange selection network (Paeth's, as in
/// Devillard's "Fast median search"): the same element a sort puts in the middle.
#[allow(unused_assignments)] // the last exchanges leave values nothing reads
fn median9(p: [f32; 9]) -> f32 {
    let [mut p0, mut p1, mut p2, mut p3, mut p4, mut p5, mut p6, mut p7, mut p8] = p;
    // Branch-free exchanges: min and max pick the same elements a comparison would (no NaN).
    macro_rules! exchange {
        ($($a:ident $b:ident),*) => {$(
            let lo = $a.min($b);
            $b = $a.max($b);
            $a = lo;
        )*};
    }
    exchange!(p1 p2, p4 p5, p7 p8, p0 p1, p3 p4, p6 p7, p1 p2, p4 p5, p7 p8, p0 p3, p5 p8, p4 p7, p3 p6, p1 p4, p2 p5, p4 p7, p4 p2, p6 p4, p4 p2);
    p4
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
    /// Highest level in the pads' landing strips: +∞ where a strip leaves the image (or, on a
    /// real sensor, is mostly unseen); a step's highest reading where it is raised, its
    /// median where it is not.
    landing: f64,
    /// Mean unfiltered height of the landing strips' steps that are not raised (a real
    /// sensor's; NaN on exact depth or when there are none): where the pads stop, to a
    /// fraction of the depth unit, as the readings' noise dithers their quantisation.
    landing_mean: f64,
}

fn fit_at(profile: &Profile, base: f64, raise: f64, limit: i64, px_per_m: f64) -> Option<Fit> {
    let raised = |t: i64| profile.at(t).map(|s| s.seen && s.max > base + raise);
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
    let (mut sum, mut n) = (0.0, 0);
    for side in [-1.0, 1.0] {
        let from = (shift + side * (0.5 * chord_px + 1.0)).round() as i64;
        let to = (shift + side * (half_open_px + pad_px)).round() as i64;
        let (mut seen, mut unseen) = (0, 0);
        // A strip the camera does not see (outside the image) counts as blocked: near the
        // image's edge the wrist camera, offset from the fingers, may never see it.
        for t in from.min(to)..=from.max(to) {
            match profile.at(t) {
                None => landing = f64::INFINITY,
                Some(s) if !s.seen => unseen += 1,
                Some(s) => {
                    seen += 1;
                    if s.max > base + raise {
                        landing = landing.max(s.max);
                    } else {
                        landing = landing.max(s.median);
                        sum += s.raw_sum;
                        n += s.raw_n;
                    }
                }
            }
        }
        if unseen > seen {
            landing = f64::INFINITY;
        }
    }
    Some(Fit { shift, opening, landing, landing_mean: if n > 0 { sum / n as f64 } else { f64::NAN } })
}

fn pad_fit(frame: &Frame, raw: &Frame, g: &GraspCandidate, relaxed: bool, noise: &DepthNoise) -> Option<WorldGrasp> {
    let z_cam = centre_depth(frame, g, noise)?;
    let px_per_m = frame.intrinsics.fx / z_cam;
    let (axis, yaw) = closing_axis(frame, g.angle);
    let reach_px = ((0.5 * MAX_OPENING + PAD_THICKNESS) * px_per_m).ceil() as usize + 2;
    let centre = (g.col as f64, g.row as f64);
    let profile = Profile::along(frame, raw, noise.exact, centre, axis, reach_px, 0.5 * PAD_WIDTH * px_per_m);
    let top = profile.top(noise.exact)?;
    let floor = profile.floor();
    if !floor.is_finite() {
        return None;
    }
    let raise = noise.raised(z_cam);
    if top - floor < (MIN_PINCH as f64).max(raise) {
        return None; // nothing to pinch here
    }
    let limit = ((0.5 * g.width_px as f64).round() as i64).clamp(1, reach_px as i64);
    // The level the pads stop at: the floor; in a pile (`relaxed`), raised to what the pads
    // would land on until the part and its landing strips agree.
    let mut base = floor;
    let mut fit = fit_at(&profile, base, raise, limit, px_per_m)?;
    for _ in 0..8 {
        if fit.landing <= base + raise {
            break;
        }
        if !relaxed || top - fit.landing < RELAXED_PINCH {
            return None; // the pads would land on something
        }
        base = fit.landing;
        fit = fit_at(&profile, base, raise, limit, px_per_m)?;
    }
    if fit.landing > base + raise {
        return None;
    }
    // Where the strips are clear, the pads stop at their mean height (a real sensor's).
    let landing = if fit.landing_mean.is_finite() && fit.landing <= base + raise { fit.landing_mean } else { fit.landing.max(base) };
    let (shift, opening) = (fit.shift, fit.opening);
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

/// Depth at the grasp's pixel; on a real sensor, where that pixel has no reading, the median
/// of the readings within 3 px.
fn centre_depth(frame: &Frame, g: &GraspCandidate, noise: &DepthNoise) -> Option<f64> {
    let z = frame.depth_at(g.col, g.row) as f64;
    if z > 0.0 || noise.exact {
        return (z > 0.0).then_some(z);
    }
    let (w, h) = (frame.width(), frame.height());
    let mut near: Vec<f32> = (g.row.saturating_sub(3)..(g.row + 4).min(h))
        .flat_map(|r| (g.col.saturating_sub(3)..(g.col + 4).min(w)).map(move |c| (r, c)))
        .map(|(r, c)| frame.depth_at(c, r))
        .filter(|&z| z > 0.0)
        .collect();
    if near.is_empty() {
        return None;
    }
    near.sort_by(f32::total_cmp);
    Some(near[near.len() / 2] as f64)
}

fn as_predicted(frame: &Frame, g: &GraspCandidate, noise: &DepthNoise) -> Option<WorldGrasp> {
    let z = centre_depth(frame, g, noise)?;
    let centre = frame.pose * frame.intrinsics.deproject(g.col as f64, g.row as f64, z);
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

/// Pixels the z/2 rule widens the predicted width by (paper 003: "increased the predicted grasp
/// width in pixel by 10 pixels").
pub const Z_HALF_EXTRA_WIDTH_PX: f64 = 10.0;

fn z_half(frame: &Frame, g: &GraspCandidate, noise: &DepthNoise) -> Option<WorldGrasp> {
    let z = centre_depth(frame, g, noise)?;
    let centre = frame.pose * frame.intrinsics.deproject(g.col as f64, g.row as f64, z);
    let px_per_m = frame.intrinsics.fx / z;
    let (_, yaw) = closing_axis(frame, g.angle);
    let opening = ((g.width_px as f64 + Z_HALF_EXTRA_WIDTH_PX) / px_per_m).clamp(0.0, MAX_OPENING);
    // The table top is world z = 0; the pads stop PAD_CLEARANCE above `floor_z`.
    let floor_z = 0.5 * centre.z - crate::robot::gripper::PAD_CLEARANCE;
    Some(WorldGrasp { position: [centre.x, centre.y, centre.z], yaw, opening, floor_z, quality: g.quality, pixel: *g })
}

#[cfg(test)]
mod tests {
    use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

    use super::*;
    use crate::robot::camera::Intrinsics;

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

    /// The sorting network gives the sort's median, value for value, on frames full of ties
    /// and holes.
    #[test]
    fn the_median_network_equals_sorting() {
        let mut f = frame(&[]);
        let mut state = 12345u64;
        for z in f.depth.iter_mut() {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let r = (state >> 33) as u32;
            // A few levels (ties) and 10 % holes.
            *z = if r % 10 == 0 { 0.0 } else { 0.3 + (r % 7) as f32 * 1e-3 + ((r >> 8) % 3) as f32 * 1e-7 };
        }
        let got = median_filtered(&f);
        let (w, h) = (f.width(), f.height());
        for row in 0..h {
            for col in 0..w {
                let want = median_of_valid(&f.depth, w, h, row, col);
                assert_eq!(got.depth[row * w + col].to_bits(), want.to_bits(), "({row}, {col})");
            }
        }
        for _ in 0..2000 {
            let mut v = [0.0f32; 9];
            for z in v.iter_mut() {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                *z = 0.2 + ((state >> 40) % 5) as f32 * 0.01;
            }
            let mut sorted = v;
            sorted.sort_by(f32::total_cmp);
            assert_eq!(median9(v), sorted[4], "{v:?}");
        }
    }

    #[test]
    fn z_half_grasps_at_half_the_height_with_ten_pixels_more() {
        let f = frame(&[147..=152]);
        let g = to_world(&DepthView::exact(&f), &candidate(148), Placement::ZHalf, &DepthNoise::EXACT).unwrap();
        let px_per_m = f.intrinsics.fx / (CAMERA_HEIGHT as f64 - 0.005);
        assert!((g.opening - 40.0 / px_per_m).abs() < 1e-9, "opening {}", g.opening);
        // Pads' lower edges (PAD_CLEARANCE above floor_z) at half the bar's 5 mm.
        assert!((g.floor_z + crate::robot::gripper::PAD_CLEARANCE - 0.0025).abs() < 1e-6, "{g:?}");
    }

    #[test]
    fn pad_fit_centres_on_the_part_and_sizes_the_opening_to_it() {
        let f = frame(&[147..=152]);
        let g = to_world(&DepthView::exact(&f), &candidate(148), Placement::PadFit, &DepthNoise::EXACT).expect("a free bar is graspable");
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
        assert!(to_world(&DepthView::exact(&f), &candidate(148), Placement::PadFit, &DepthNoise::EXACT).is_none());
        // As published, GG-CNN's placement takes it, with the pads stopping on that part.
        let g = to_world(&DepthView::exact(&f), &candidate(148), Placement::AsPredicted, &DepthNoise::EXACT).expect("as predicted places it");
        assert!(g.floor_z.is_finite());
        // Far enough out, the pads land on the table again.
        let f = frame(&[147..=152, 185..=190]);
        assert!(to_world(&DepthView::exact(&f), &candidate(148), Placement::PadFit, &DepthNoise::EXACT).is_some());
    }

    #[test]
    fn pad_fit_refuses_pads_it_cannot_see_land() {
        // A bar at the image's edge: the far pad's strip is outside the view.
        let f = frame(&[290..=295]);
        assert!(to_world(&DepthView::exact(&f), &candidate(292), Placement::PadFit, &DepthNoise::EXACT).is_none());
        // No depth where a pad comes down: something nearer than the camera's minimum range.
        let mut f = frame(&[147..=152]);
        for row in 0..300 {
            for col in 165..=170 {
                f.depth[row * 300 + col] = 0.0;
            }
        }
        assert!(to_world(&DepthView::exact(&f), &candidate(148), Placement::PadFit, &DepthNoise::EXACT).is_none());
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
        assert!(to_world(&DepthView::exact(&f), &candidate(148), Placement::PadFit, &DepthNoise::EXACT).is_none());
        let g = to_world_relaxed(&DepthView::exact(&f), &candidate(148), &DepthNoise::EXACT).expect("the bar stands 4 mm above the tool under it");
        assert!((g.floor_z - 0.005).abs() < 1e-6 && (g.position[2] - 0.009).abs() < 1e-6, "{g:?}");
        // A ring handle's side beside a shaft, both on the table, gives too little to pinch.
        let f = frame(&[147..=152, 165..=170]);
        assert!(to_world_relaxed(&DepthView::exact(&f), &candidate(148), &DepthNoise::EXACT).is_none());
    }

    #[test]
    fn pad_fit_refuses_a_grasp_on_the_bare_table() {
        assert!(to_world(&DepthView::exact(&frame(&[])), &candidate(148), Placement::PadFit, &DepthNoise::EXACT).is_none());
    }
}
