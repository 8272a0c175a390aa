//! PNG export of camera frames: 16-bit millimetre depth, colour-mapped depth preview, RGB;
//! and the bitmap font charts and videos write their labels with.
use std::path::Path;

pub mod font;

use image::{ImageBuffer, Luma, Rgb, RgbImage};

use crate::robot::camera::Frame;

#[derive(Debug, thiserror::Error)]
#[error("{path}: {message}")]
pub struct ImageError {
    pub path: String,
    pub message: String,
}

fn save_err(path: &Path, e: impl std::fmt::Display) -> ImageError {
    ImageError { path: path.display().to_string(), message: e.to_string() }
}

/// Depth as 16-bit unsigned millimetres (0 = no reading), the format depth cameras write.
pub fn save_depth_mm(frame: &Frame, path: &Path) -> Result<(), ImageError> {
    let (w, h) = (frame.width() as u32, frame.height() as u32);
    let img: ImageBuffer<Luma<u16>, Vec<u16>> = ImageBuffer::from_fn(w, h, |x, y| {
        let z = frame.depth_at(x as usize, y as usize);
        Luma([(z * 1000.0).round().clamp(0.0, 65535.0) as u16])
    });
    img.save(path).map_err(|e| save_err(path, e))
}

/// Depth preview: near is warm, far is cool, invalid pixels black. The colour range spans the
/// frame's own valid depths.
pub fn save_depth_preview(frame: &Frame, path: &Path) -> Result<(), ImageError> {
    depth_preview(frame).save(path).map_err(|e| save_err(path, e))
}

pub fn depth_preview(frame: &Frame) -> RgbImage {
    let valid = frame.depth.iter().copied().filter(|z| *z > 0.0);
    let (lo, hi) = valid.fold((f32::MAX, f32::MIN), |(lo, hi), z| (lo.min(z), hi.max(z)));
    let span = (hi - lo).max(1e-6);
    RgbImage::from_fn(frame.width() as u32, frame.height() as u32, |x, y| {
        let z = frame.depth_at(x as usize, y as usize);
        if z <= 0.0 {
            Rgb([0, 0, 0])
        } else {
            Rgb(colormap(1.0 - (z - lo) / span))
        }
    })
}

/// A perceptually ordered blue → cyan → yellow → red ramp for t in [0, 1].
pub fn colormap(t: f32) -> [u8; 3] {
    let t = t.clamp(0.0, 1.0);
    let stops = [[48.0, 18.0, 59.0], [40.0, 150.0, 230.0], [90.0, 240.0, 110.0], [250.0, 200.0, 40.0], [180.0, 20.0, 10.0]];
    let x = t * (stops.len() - 1) as f32;
    let i = (x.floor() as usize).min(stops.len() - 2);
    let f = x - i as f32;
    let mut out = [0u8; 3];
    for c in 0..3 {
        out[c] = (stops[i][c] * (1.0 - f) + stops[i + 1][c] * f).round() as u8;
    }
    out
}

pub fn save_rgb(frame: &Frame, path: &Path) -> Result<(), ImageError> {
    let img = RgbImage::from_raw(frame.width() as u32, frame.height() as u32, frame.rgb.clone())
        .ok_or_else(|| save_err(path, "RGB buffer has the wrong size"))?;
    img.save(path).map_err(|e| save_err(path, e))
}
