//! The workspace crop: a scene may say where its tools can be (the pick bin's interior), and
//! grasps outside it are dropped before peak picking, as a real bin-picking cell crops its
//! camera to the bin it knows. Without it a net reads the bin's rim as a long thin tool edge,
//! and the rim's peaks crowd out the tools'.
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

/// Zero the quality of every pixel that looks outside the rectangle of world x-y `center` and
/// full `size` (m).
pub fn crop(maps: &mut GraspMaps, frame: &Frame, center: [f64; 2], size: [f64; 2]) {
    if maps.size != frame.width() || maps.size != frame.height() {
        return;
    }
    let half = [0.5 * size[0], 0.5 * size[1]];
    for v in 0..maps.size {
        for u in 0..maps.size {
            let inside = seen_at(frame, u, v)
                .is_some_and(|p| (p.x - center[0]).abs() <= half[0] && (p.y - center[1]).abs() <= half[1]);
            if !inside {
                maps.quality[v * maps.size + u] = 0.0;
            }
        }
    }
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
        crop(&mut maps, frame, [0.5, 0.0], [size, size]);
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
}
