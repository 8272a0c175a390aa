//! Re-estimating the wrist camera's tilt and height from the table, frame by frame.
//!
//! The robot stands on the table, so the table top is the plane z = 0 in its base frame. A
//! hand–eye calibration error (the mounting `--randomise` draws: ±3 mm, ±1°) shows up in the
//! depth as that plane tilted and shifted. Fitting the plane the depth shows (least squares on
//! the lowest surface, tools trimmed off as points above it) and moving the believed camera pose
//! until the plane is z = 0 again removes the error's tilt and height; its sideways offset and
//! yaw are not observable from a plane and stay.
use nalgebra::{Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector3};

use super::camera::Frame;

/// Every this many pixels in each direction is sampled.
const STRIDE: usize = 3;
/// Points within this of the plane are the table, metres (noise and the 1 mm depth unit).
const INLIER_M: f64 = 0.0015;
/// The fit is refused with fewer table points than this share of the valid ones, or than
/// `MIN_POINTS`, or a correction larger than the limits (then the frame keeps its pose).
const MIN_SHARE: f64 = 0.25;
const MIN_POINTS: usize = 300;
const MAX_TILT_DEG: f64 = 3.0;
const MAX_SHIFT_M: f64 = 0.015;

/// The correction one frame's table fit made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableFit {
    /// Tilt of the table plane as the believed pose saw it, degrees.
    pub tilt_deg: f64,
    /// Height of that plane under the camera, metres (0 for a correct pose).
    pub height_m: f64,
    /// Share of the valid sampled readings that lie on the plane.
    pub table_share: f64,
}

/// The frame's pose corrected so that the table it sees lies at z = 0, and the fit; None where
/// the frame shows too little table to tell (then keep the pose it has).
pub fn levelled_pose(frame: &Frame) -> Option<(Isometry3<f64>, TableFit)> {
    let mut points = Vec::new();
    for v in (0..frame.height()).step_by(STRIDE) {
        for u in (0..frame.width()).step_by(STRIDE) {
            if let Some(p) = frame.deproject(u, v) {
                points.push(p);
            }
        }
    }
    if points.len() < MIN_POINTS {
        return None;
    }
    // Start level at the lower readings (tools lie on the table, above it), then refine.
    let mut z: Vec<f64> = points.iter().map(|p| p.z).collect();
    z.sort_by(f64::total_cmp);
    let mut plane = [z[z.len() / 4], 0.0, 0.0];
    let mut inliers = 0;
    for _ in 0..5 {
        let (fitted, n) = fit_plane(&points, &plane)?;
        plane = fitted;
        inliers = n;
    }
    let share = inliers as f64 / points.len() as f64;
    let [a, b, c] = plane;
    let normal = Vector3::new(-b, -c, 1.0).normalize();
    let tilt = normal.z.acos();
    let cam = Point3::from(frame.pose.translation.vector);
    let under = a + b * cam.x + c * cam.y;
    if share < MIN_SHARE || inliers < MIN_POINTS || tilt.to_degrees() > MAX_TILT_DEG || under.abs() > MAX_SHIFT_M {
        return None;
    }
    // Turn about the camera until the plane is level, then lower it onto z = 0.
    let turn = UnitQuaternion::rotation_between(&normal, &Vector3::z()).unwrap_or_else(UnitQuaternion::identity);
    let foot = Point3::new(cam.x, cam.y, under);
    let foot_turned = cam + turn * (foot - cam);
    let about_cam = Isometry3::from_parts(Translation3::from(cam.coords - turn * cam.coords), turn);
    let lower = Isometry3::translation(0.0, 0.0, -foot_turned.z);
    Some((lower * about_cam * frame.pose, TableFit { tilt_deg: tilt.to_degrees(), height_m: under, table_share: share }))
}

/// Least squares z = a + b·x + c·y over the points within `INLIER_M` of `plane`; None if too
/// few or degenerate.
fn fit_plane(points: &[Point3<f64>], plane: &[f64; 3]) -> Option<([f64; 3], usize)> {
    let (mut m, mut r, mut n) = (Matrix3::zeros(), Vector3::zeros(), 0);
    for p in points {
        if (p.z - (plane[0] + plane[1] * p.x + plane[2] * p.y)).abs() < INLIER_M {
            let row = Vector3::new(1.0, p.x, p.y);
            m += row * row.transpose();
            r += row * p.z;
            n += 1;
        }
    }
    if n < MIN_POINTS {
        return None;
    }
    let s = m.try_inverse()? * r;
    Some(([s[0], s[1], s[2]], n))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::camera::Intrinsics;

    /// A camera `height` m over a flat table, looking straight down, with a tool-like bar.
    fn table_frame(height: f64) -> Frame {
        let intrinsics = Intrinsics::from_fovy(120, 120, 58.0);
        let mut depth = vec![height as f32; 120 * 120];
        for row in 50..60 {
            for col in 10..110 {
                depth[row * 120 + col] = (height - 0.004) as f32;
            }
        }
        let pose = Isometry3::from_parts(Translation3::new(0.5, 0.0, height), UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
        Frame { intrinsics, pose, depth, rgb: Vec::new() }
    }

    #[test]
    fn a_tilted_and_raised_belief_is_levelled_onto_the_table() {
        let truth = table_frame(0.3);
        // The robot believes the camera 2 mm lower and tilted 0.8° about x.
        let error = Isometry3::from_parts(Translation3::new(0.0, 0.0, -0.002), UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.8f64.to_radians()));
        let believed = Frame { pose: error * truth.pose, ..truth.clone() };
        let (pose, fit) = levelled_pose(&believed).expect("the table fills the view");
        let fixed = Frame { pose, ..believed };
        assert!((fit.tilt_deg - 0.8).abs() < 0.05, "{fit:?}");
        // Every table pixel now deprojects onto z = 0, to a fraction of a millimetre.
        for (u, v) in [(5, 5), (115, 5), (5, 115), (115, 115), (60, 20)] {
            let z = fixed.deproject(u, v).unwrap().z;
            assert!(z.abs() < 2e-4, "pixel ({u}, {v}) at z = {z}");
        }
        // The bar stands 4 mm above it.
        assert!((fixed.deproject(60, 55).unwrap().z - 0.004).abs() < 3e-4);
    }

    #[test]
    fn a_correct_pose_stays_put_and_a_view_without_table_is_left_alone() {
        let f = table_frame(0.3);
        let (pose, fit) = levelled_pose(&f).unwrap();
        let fixed = Frame { pose, ..f.clone() };
        assert!(fit.tilt_deg < 1e-6 && fit.height_m.abs() < 1e-6, "{fit:?}");
        assert!((fixed.pose.translation.vector - f.pose.translation.vector).norm() < 1e-6);
        let blank = Frame { depth: vec![0.0; 120 * 120], ..f };
        assert!(levelled_pose(&blank).is_none());
    }
}
