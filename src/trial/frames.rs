//! Per-step pictures: the depth image with the quality map and the chosen grasp drawn over it.
use std::path::Path;

use image::{Rgb, RgbImage};

use crate::robot::camera::Frame;
use crate::grasp::maps::{GraspCandidate, GraspMaps};
use crate::images::depth_preview;

/// The picture for one control step (grey depth, red quality, green grasp rectangle).
pub fn overlay(frame: &Frame, maps: Option<&GraspMaps>, grasp: Option<GraspCandidate>) -> RgbImage {
    let mut img = depth_preview(frame);
    for p in img.pixels_mut() {
        let g = ((p.0[0] as u32 + p.0[1] as u32 + p.0[2] as u32) / 3) as u8;
        *p = Rgb([g, g, g]);
    }
    if let Some(m) = maps {
        let top = m.quality.iter().copied().fold(0.0f32, f32::max).max(1e-6);
        for (i, &q) in m.quality.iter().enumerate() {
            if q > 0.0 {
                let (x, y) = ((i % m.size) as u32, (i / m.size) as u32);
                if x < img.width() && y < img.height() {
                    let a = (q / top).clamp(0.0, 1.0);
                    let p = img.get_pixel_mut(x, y);
                    p.0[0] = (p.0[0] as f32 * (1.0 - a) + 255.0 * a) as u8;
                    p.0[1] = (p.0[1] as f32 * (1.0 - a)) as u8;
                    p.0[2] = (p.0[2] as f32 * (1.0 - a)) as u8;
                }
            }
        }
    }
    if let Some(g) = grasp {
        let c = g.rectangle();
        for k in 0..4 {
            let (a, b) = (c[k], c[(k + 1) % 4]);
            draw_line(&mut img, (a.1, a.0), (b.1, b.0), Rgb([40, 255, 60]));
        }
    }
    img
}

fn draw_line(img: &mut RgbImage, a: (f32, f32), b: (f32, f32), colour: Rgb<u8>) {
    let n = ((b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil() as usize).max(1);
    for i in 0..=n {
        let t = i as f32 / n as f32;
        let (x, y) = (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t);
        if x >= 0.0 && y >= 0.0 && (x as u32) < img.width() && (y as u32) < img.height() {
            img.put_pixel(x as u32, y as u32, colour);
        }
    }
}

/// Where a trial's pictures go: numbered `--frames` PNGs and the video's wrist insets.
#[derive(Debug, Default)]
pub struct Pictures {
    /// Number of the next `frame_NNNNN.png`.
    pub next_frame: usize,
    pub video: Option<super::video::VideoLog>,
}

/// Write `frame_NNNNN.png` into `dir`; failures to write are reported once on stderr and
/// do not stop the trial.
pub fn save_frame(dir: &Path, index: usize, frame: &Frame, maps: Option<&GraspMaps>, grasp: Option<GraspCandidate>) {
    let path = dir.join(format!("frame_{index:05}.png"));
    if let Err(e) = overlay(frame, maps, grasp).save(&path) {
        if index == 0 {
            eprintln!("warning: {}: {e}", path.display());
        }
    }
}
