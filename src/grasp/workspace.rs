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
