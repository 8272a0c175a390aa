//! The workspace crop: a scene may say where its tools can be (the pick bin's interior). A net
//! sees the camera image with everything outside it levelled to the workspace's floor, and
//! grasps outside it are dropped before peak picking, as a real bin-picking cell crops its
//! camera to the bin it knows. Without the grasp crop a net reads the bin's rim as a long thin
//! tool edge, and the rim's peaks crowd out the tools'; without the levelled input the walls,
//! 40 mm nearer the camera over a sixth of the image, shift the mean the net's depth input is
//! taken about by millimetres, as much as a tool stands, and the nets place their grasps along
//! the tools instead of across them.
use nalgebra::Point3;

use super::maps::GraspMaps;
use crate::robot::camera::Frame;

/// Where pixel (u, v) looks on the world's x-y plane: its depth reading where it has one, the
/// ray's crossing of the table plane where the sensor lost it.
fn seen_at(frame: &Frame, u: usize, v: usize) -> Option<Point3<f64>> {
    frame.deproject(u, v).or_else(|| {
        let origin = Point3::from(frame.pose.translation.vector);
        let ahead = frame.pose * frame.intrinsics.deproject(u as f64, v as f64, 1.0);
        let dir = ahead - origin;
        (dir.z < -1e-9).then(|| origin + dir * (-origin.z / dir.z))
    })
}

/// For each pixel, whether it looks inside the rectangle of world x-y `center` and full `size`
/// (m); `levelled` and `crop` take it, so one network update computes it once.
pub fn inside(frame: &Frame, center: [f64; 2], size: [f64; 2]) -> Vec<bool> {
    let half = [0.5 * size[0], 0.5 * size[1]];
    let (w, h) = (frame.width(), frame.height());
    (0..h)
        .flat_map(|v| (0..w).map(move |u| (u, v)))
        .map(|(u, v)| seen_at(frame, u, v).is_some_and(|p| (p.x - center[0]).abs() <= half[0] && (p.y - center[1]).abs() <= half[1]))
        .collect()
}

/// Zero the quality of every pixel outside the workspace (`mask`, from `inside`).
pub fn crop(maps: &mut GraspMaps, mask: &[bool]) {
    if maps.quality.len() != mask.len() {
        return;
    }
    for (q, &inside) in maps.quality.iter_mut().zip(mask) {
        if !inside {
            *q = 0.0;
        }
    }
}

/// The frame a net reads: every pixel outside the workspace (`mask`, from `inside`) gets the
/// median of the valid depth readings inside it, and the median colour; holes inside stay
/// holes. The frame unchanged when nothing inside has a reading.
pub fn levelled(frame: &Frame, mask: &[bool]) -> Frame {
    let mut depths: Vec<f32> = frame.depth.iter().zip(mask).filter(|(&z, &i)| i && z > 0.0).map(|(&z, _)| z).collect();
    if depths.is_empty() {
        return frame.clone();
    }
    let mid = depths.len() / 2;
    let floor = *depths.select_nth_unstable_by(mid, f32::total_cmp).1;
    // A frame may come without colour (a depth-only capture); then only depth is levelled.
    let has_rgb = frame.rgb.len() == 3 * frame.depth.len();
    let colour: Vec<u8> = if has_rgb {
        (0..3)
            .map(|c| {
                let mut ch: Vec<u8> = frame.rgb.chunks_exact(3).zip(mask).filter(|(_, &i)| i).map(|(px, _)| px[c]).collect();
                let mid = ch.len() / 2;
                *ch.select_nth_unstable(mid).1
            })
            .collect()
    } else {
        Vec::new()
    };
    let mut out = frame.clone();
    for (i, _) in mask.iter().enumerate().filter(|(_, &i)| !i) {
        out.depth[i] = floor;
        if has_rgb {
            out.rgb[3 * i..3 * i + 3].copy_from_slice(&colour);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::camera::Intrinsics;
    use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

    /// A 300² camera 0.4 m above (0.5, 0) looking straight down (camera z = world -z).
    fn looking_down(depth: f32) -> Frame {
        let rot = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
        let pose = Isometry3::from_parts(Translation3::new(0.5, 0.0, 0.4), rot);
        let n = 300;
        Frame { intrinsics: Intrinsics::from_fovy(n, n, 45.0), pose, depth: vec![depth; n * n], rgb: vec![0; 3 * n * n] }
    }

    fn kept(frame: &Frame, size: f64) -> (usize, bool, bool) {
        let n = frame.width();
        let mut maps = GraspMaps { size: n, quality: vec![1.0; n * n], angle: vec![0.0; n * n], width_px: vec![0.0; n * n] };
        crop(&mut maps, &inside(frame, [0.5, 0.0], [size, size]));
        let centre = maps.quality[150 * n + 150] > 0.0;
        let corner = maps.quality[0] > 0.0;
        (maps.quality.iter().filter(|&&q| q > 0.0).count(), centre, corner)
    }

    #[test]
    fn keeps_the_pixels_that_look_inside_and_uses_the_table_plane_where_depth_is_lost() {
        // The view spans 2·0.4·tan(22.5°) = 0.331 m; a 0.1 m square is (0.1/0.331)² of it.
        for frame in [looking_down(0.4), looking_down(0.0)] {
            let (n, centre, corner) = kept(&frame, 0.1);
            let want = (300.0 * 0.1 / 0.3314_f64).powi(2);
            assert!(centre && !corner && (n as f64 - want).abs() < 0.05 * want, "{n} kept, want about {want:.0}");
        }
        assert_eq!(kept(&looking_down(0.4), 1.0).0, 300 * 300);
    }

    #[test]
    fn levelled_frames_read_the_workspace_median_outside_it() {
        // A 0.1 m square workspace on a table 0.4 m away, with a 40 mm wall all round outside it.
        let mut frame = looking_down(0.4);
        let n = frame.width();
        let mask = inside(&frame, [0.5, 0.0], [0.1, 0.1]);
        for (i, &m) in mask.iter().enumerate() {
            if !m {
                frame.depth[i] = 0.36;
                frame.rgb[3 * i] = 255;
            }
        }
        frame.depth[150 * n + 150] = 0.0; // a hole inside stays a hole
        let out = levelled(&frame, &mask);
        assert_eq!(out.depth[0], 0.4);
        assert_eq!(out.rgb[0], 0);
        assert_eq!(out.depth[150 * n + 150], 0.0);
        assert_eq!(out.depth[150 * n + 151], 0.4);
        assert_eq!(out.pose, frame.pose);
    }
}
