//! The Jacquard grasp dataset's layout, read and written.
//!
//! Per image `<prefix>` (e.g. `1a2b3c/0_1a2b3c`): `<prefix>_perfect_depth.tiff` (32-bit float
//! depth in metres; `<prefix>_stereo_depth.tiff` when the perfect one is absent),
//! `<prefix>_RGB.png` (colour, optional) and `<prefix>_grasps.txt`: one grasp per line,
//! `x;y;θ;w;h` — centre column and row, angle in degrees (measured the other way round from
//! the grasp maps', as GG-CNN's loader reads it), opening and jaw size, all in pixels of the
//! 1024×1024 images. Images are resized to 300×300 (bilinear), rectangles scaled alike.
//! `sim dataset --format jacquard` writes 300×300 images in this layout: the depth as
//! `_perfect_depth.tiff` when it is exact (`--sensor ideal`), else as `_stereo_depth.tiff`, as
//! Jacquard names its images from a simulated stereo sensor.
use std::path::{Path, PathBuf};

use super::cornell::{prefixes, read_depth_tiff, write_depth_tiff, Sample, SIDE};
use super::error::{file_err, line_err, DataError};
use super::rect::{wrap_half_turn, GraspRect};

const GRASPS: &str = "_grasps.txt";

pub fn grasps_path(root: &Path, id: &str) -> PathBuf {
    root.join(format!("{id}{GRASPS}"))
}
pub fn rgb_path(root: &Path, id: &str) -> PathBuf {
    root.join(format!("{id}_RGB.png"))
}
fn depth_paths(root: &Path, id: &str) -> [PathBuf; 2] {
    [root.join(format!("{id}_perfect_depth.tiff")), root.join(format!("{id}_stereo_depth.tiff"))]
}

/// The files `write_sample` makes for image `id` (those that exist).
pub fn paths(root: &Path, id: &str) -> Vec<PathBuf> {
    let [perfect, stereo] = depth_paths(root, id);
    vec![perfect, stereo, rgb_path(root, id), grasps_path(root, id)]
}

/// Writes one 300×300 sample; `exact` says whether its depth is exact or a sensor's.
pub fn write_sample(root: &Path, s: &Sample, exact: bool) -> Result<(), DataError> {
    let [perfect, stereo] = depth_paths(root, &s.id);
    write_depth_tiff(if exact { &perfect } else { &stereo }, &s.depth, SIDE, SIDE)?;
    if let Some(rgb) = &s.rgb {
        let p = rgb_path(root, &s.id);
        image::save_buffer(&p, rgb, SIDE as u32, SIDE as u32, image::ExtendedColorType::Rgb8).map_err(|e| file_err(&p, e))?;
    }
    write_grasps(&grasps_path(root, &s.id), &s.rects)
}

/// `x;y;θ;w;h` per rectangle: column, row, degrees (the other way round from ours), length,
/// breadth.
pub fn write_grasps(path: &Path, rects: &[GraspRect]) -> Result<(), DataError> {
    let text: String = rects
        .iter()
        .map(|r| format!("{:.3};{:.3};{:.3};{:.3};{:.3}\n", r.col, r.row, -r.angle.to_degrees(), r.length, r.breadth))
        .collect();
    std::fs::write(path, text).map_err(|e| file_err(path, e))
}

/// Image prefixes of the Jacquard layout among `files` (relative paths under the root).
pub fn list(files: &[PathBuf]) -> Vec<String> {
    prefixes(files, &[GRASPS])
}

/// Grasps of one `_grasps.txt`, in the file's pixels.
pub fn read_grasps(path: &Path) -> Result<Vec<GraspRect>, DataError> {
    let text = std::fs::read_to_string(path).map_err(|e| file_err(path, e))?;
    let mut rects = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(';').map(str::trim).collect();
        if f.len() != 5 {
            return Err(line_err(path, i + 1, format!("expected 5 fields x;y;theta;w;h, found {}", f.len())));
        }
        let mut v = [0.0f32; 5];
        for (k, s) in f.iter().enumerate() {
            v[k] = s.parse().map_err(|_| line_err(path, i + 1, format!("'{s}' is not a number")))?;
            if !v[k].is_finite() {
                return Err(line_err(path, i + 1, format!("'{s}' is not a finite number")));
            }
        }
        let [x, y, theta, w, h] = v;
        rects.push(GraspRect { row: y, col: x, angle: wrap_half_turn(-theta.to_radians()), length: w, breadth: h });
    }
    Ok(rects)
}

/// Reads one image: depth, colour when present, grasps; resized from its square size to 300.
pub fn read_sample(root: &Path, id: &str) -> Result<Sample, DataError> {
    let gp = grasps_path(root, id);
    let mut rects = read_grasps(&gp)?;
    let [perfect, stereo] = depth_paths(root, id);
    let dp = if perfect.exists() {
        perfect
    } else if stereo.exists() {
        stereo
    } else {
        return Err(file_err(&perfect, "missing (and no _stereo_depth.tiff at the same prefix)"));
    };
    let (depth, w, h) = read_depth_tiff(&dp)?;
    if w != h || w < SIDE {
        return Err(file_err(&dp, format!("image is {w}x{h}; Jacquard images are square (1024x1024) and at least {SIDE} wide")));
    }
    let rp = rgb_path(root, id);
    let rgb = if rp.exists() {
        let img = image::open(&rp).map_err(|e| file_err(&rp, e))?.to_rgb8();
        if (img.width() as usize, img.height() as usize) != (w, h) {
            return Err(file_err(&rp, format!("colour image is {}x{}, depth is {w}x{h}", img.width(), img.height())));
        }
        let raw: Vec<f32> = img.into_raw().into_iter().map(f32::from).collect();
        Some(resize(&raw, w, 3).into_iter().map(|v| v.round().clamp(0.0, 255.0) as u8).collect())
    } else {
        None
    };
    let s = SIDE as f32 / w as f32;
    for r in &mut rects {
        // Pixel centres sit at integers in both images.
        r.row = (r.row + 0.5) * s - 0.5;
        r.col = (r.col + 0.5) * s - 0.5;
        r.length *= s;
        r.breadth *= s;
    }
    Ok(Sample { id: id.to_string(), depth: resize(&depth, w, 1), rgb, rects, rect_quality: Vec::new() })
}

/// Bilinear resize of a square `side`×`side` image with `ch` interleaved channels to 300×300.
/// Invalid depth (0) would bleed into its neighbours; such pixels stay 0 unless all four
/// neighbours are valid.
fn resize(img: &[f32], side: usize, ch: usize) -> Vec<f32> {
    if side == SIDE {
        return img.to_vec();
    }
    let scale = side as f32 / SIDE as f32;
    let max = (side - 1) as f32;
    let mut out = vec![0.0f32; SIDE * SIDE * ch];
    for r in 0..SIDE {
        let y = ((r as f32 + 0.5) * scale - 0.5).clamp(0.0, max);
        let (y0, fy) = (y.floor() as usize, y - y.floor());
        let y1 = (y0 + 1).min(side - 1);
        for c in 0..SIDE {
            let x = ((c as f32 + 0.5) * scale - 0.5).clamp(0.0, max);
            let (x0, fx) = (x.floor() as usize, x - x.floor());
            let x1 = (x0 + 1).min(side - 1);
            for k in 0..ch {
                let at = |yy: usize, xx: usize| img[(yy * side + xx) * ch + k];
                let (a, b, cc, d) = (at(y0, x0), at(y0, x1), at(y1, x0), at(y1, x1));
                out[(r * SIDE + c) * ch + k] = if ch == 1 && [a, b, cc, d].iter().any(|&v| !(v > 0.0)) {
                    0.0
                } else {
                    (a * (1.0 - fx) + b * fx) * (1.0 - fy) + (cc * (1.0 - fx) + d * fx) * fy
                };
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn written_grasps_and_depth_read_back() {
        let dir = std::env::temp_dir().join(format!("graspsim-jacquard-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut depth = vec![0.5f32; SIDE * SIDE];
        depth[SIDE * 10 + 10] = 0.0; // a hole stays a hole, and its neighbours keep their depth
        let rects = vec![
            GraspRect { row: 150.25, col: 80.5, angle: 0.7, length: 42.0, breadth: 21.0 },
            GraspRect { row: 12.0, col: 290.0, angle: -1.2, length: 10.5, breadth: 5.25 },
        ];
        let s = Sample { id: "s1v0".into(), depth, rgb: None, rects, rect_quality: Vec::new() };
        write_sample(&dir, &s, false).unwrap();
        let back = read_sample(&dir, "s1v0").unwrap();
        assert_eq!(back.depth, s.depth);
        assert_eq!(back.rects.len(), 2);
        for (a, b) in back.rects.iter().zip(&s.rects) {
            assert!((a.row - b.row).abs() < 1e-3 && (a.col - b.col).abs() < 1e-3, "{a:?} vs {b:?}");
            assert!((a.angle - b.angle).abs() < 1e-4 && (a.length - b.length).abs() < 1e-3 && (a.breadth - b.breadth).abs() < 1e-3);
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
