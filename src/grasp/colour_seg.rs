//! The surgical-tool paper's colour-segmentation depth (papers/001): segment the tools against
//! the table by colour (HSV), and take each tool's height from the average valid depth inside
//! its segment, or from the table plane and a nominal thickness where the segment has none.
//! The result is a clean depth frame — the table plane outside the segments, one depth per
//! segment inside — which the pad fit then reads as exact depth.
use crate::robot::camera::Frame;

/// Steel is grey: low saturation. The table (and any coloured surface) is above this.
pub const MAX_SATURATION: f32 = 0.14;
/// Shadows and dark robot parts are below this value (brightness, 0–1).
pub const MIN_VALUE: f32 = 0.35;
/// A segment with no valid depth is taken to stand this far above the table, metres (the
/// middle of the tool library's 2–5 mm thicknesses).
pub const NOMINAL_THICKNESS: f64 = 0.003;
/// Segments smaller than this are noise, pixels.
pub const MIN_SEGMENT_PX: usize = 6;

/// Which height a grasp is placed at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum HeightSource {
    /// The depth image, as the sensor gives it.
    #[default]
    Depth,
    /// Colour segmentation with the segment's average depth (papers/001).
    ColourSeg,
}

/// Per pixel: is it a tool, by colour?
pub fn tool_mask(rgb: &[u8], width: usize, height: usize) -> Vec<bool> {
    (0..width * height)
        .map(|i| {
            let (r, g, b) = (rgb[3 * i] as f32, rgb[3 * i + 1] as f32, rgb[3 * i + 2] as f32);
            let max = r.max(g).max(b);
            let min = r.min(g).min(b);
            let value = max / 255.0;
            let saturation = if max > 0.0 { (max - min) / max } else { 0.0 };
            value >= MIN_VALUE && saturation <= MAX_SATURATION
        })
        .collect()
}

/// 8-connected segments of `mask` (at least `MIN_SEGMENT_PX`): per pixel its segment or -1.
fn segments(mask: &[bool], w: usize, h: usize) -> (Vec<i32>, usize) {
    let mut label = vec![-1i32; w * h];
    let mut n = 0;
    let mut stack = Vec::new();
    let mut members = Vec::new();
    for start in 0..w * h {
        if !mask[start] || label[start] >= 0 {
            continue;
        }
        members.clear();
        stack.push(start);
        label[start] = n as i32;
        while let Some(i) = stack.pop() {
            members.push(i);
            let (r, c) = ((i / w) as i64, (i % w) as i64);
            for dr in -1..=1 {
                for dc in -1..=1 {
                    let (rr, cc) = (r + dr, c + dc);
                    if rr < 0 || cc < 0 || rr >= h as i64 || cc >= w as i64 {
                        continue;
                    }
                    let j = rr as usize * w + cc as usize;
                    if mask[j] && label[j] < 0 {
                        label[j] = n as i32;
                        stack.push(j);
                    }
                }
            }
        }
        if members.len() < MIN_SEGMENT_PX {
            for &i in &members {
                label[i] = -2; // seen, too small: not a tool
            }
        } else {
            n += 1;
        }
    }
    for l in &mut label {
        if *l == -2 {
            *l = -1;
        }
    }
    (label, n)
}

/// Least-squares plane z = a·u + b·v + c through the valid depth outside the segments; None
/// with too few readings.
fn table_plane(frame: &Frame, label: &[i32]) -> Option<[f64; 3]> {
    let (w, h) = (frame.width(), frame.height());
    // Normal equations, accumulated on every other pixel (the plane has three unknowns).
    let mut m = nalgebra::Matrix3::<f64>::zeros();
    let mut rhs = nalgebra::Vector3::<f64>::zeros();
    let mut count = 0;
    for row in (0..h).step_by(2) {
        for col in (0..w).step_by(2) {
            let i = row * w + col;
            let z = frame.depth[i] as f64;
            if label[i] >= 0 || z <= 0.0 {
                continue;
            }
            let x = nalgebra::Vector3::new(col as f64, row as f64, 1.0);
            m += x * x.transpose();
            rhs += x * z;
            count += 1;
        }
    }
    if count < 30 {
        return None;
    }
    let p = m.lu().solve(&rhs)?;
    Some([p[0], p[1], p[2]])
}

/// The frame's depth as colour segmentation sees it (RGB needed). None when the frame has no
/// colour or too little table to fit its plane.
pub fn segmented_depth(frame: &Frame) -> Option<Frame> {
    let (w, h) = (frame.width(), frame.height());
    if frame.rgb.len() != 3 * w * h {
        return None;
    }
    let (label, n) = segments(&tool_mask(&frame.rgb, w, h), w, h);
    let plane = table_plane(frame, &label)?;
    let table_at = |i: usize| plane[0] * (i % w) as f64 + plane[1] * (i / w) as f64 + plane[2];
    let (mut sum, mut valid, mut table_sum, mut size) = (vec![0.0; n], vec![0usize; n], vec![0.0; n], vec![0usize; n]);
    for i in 0..w * h {
        if label[i] < 0 {
            continue;
        }
        let s = label[i] as usize;
        size[s] += 1;
        table_sum[s] += table_at(i);
        if frame.depth[i] > 0.0 {
            sum[s] += frame.depth[i] as f64;
            valid[s] += 1;
        }
    }
    // The segment's depth: its readings' mean, or the table under it less a nominal thickness.
    // (Depth along the optical axis; the wrist camera looks straight down at grasp time.)
    let seg_depth: Vec<f64> =
        (0..n).map(|s| if valid[s] > 0 { sum[s] / valid[s] as f64 } else { table_sum[s] / size[s] as f64 - NOMINAL_THICKNESS }).collect();
    let depth = (0..w * h).map(|i| if label[i] >= 0 { seg_depth[label[i] as usize] as f32 } else { table_at(i) as f32 }).collect();
    Some(Frame { intrinsics: frame.intrinsics, pose: frame.pose, depth, rgb: frame.rgb.clone() })
}
