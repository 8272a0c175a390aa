//! Trial videos: the arm and the table seen from the overview camera, with the wrist camera's
//! depth, the quality map and the chosen grasp inset, and what the attempt is doing (then how
//! it ended) written along the bottom; an animated GIF.
//!
//! Nothing is rendered while the trial runs, so recording cannot change its outcome: the trial
//! keeps joint positions (`Data::start_recording`), the per-step wrist pictures (shrunk) and the
//! captions, and the video is rendered afterwards by replaying the positions through
//! kinematics in a separate `Data`.
use std::path::Path;
use std::sync::Arc;

use image::{imageops, Rgb, RgbImage};

use crate::images::font;
use crate::mujoco::{Data, Model, Trajectory};
use crate::robot::camera::Renderer;

/// Video frames per second of simulated time; played back in real time.
pub const FPS: f64 = 10.0;
/// Video size in pixels.
pub const WIDTH: usize = 480;
pub const HEIGHT: usize = 360;
const INSET: u32 = 150;
const CAPTION_H: u32 = 34;

/// What a trial keeps for its video while it runs.
#[derive(Debug, Default)]
pub struct VideoLog {
    /// The wrist picture of the latest network update, shrunk, from this simulated time on.
    insets: Vec<(f64, Arc<RgbImage>)>,
    /// Captions from this simulated time on.
    captions: Vec<(f64, String)>,
    /// The title: scene, seed and grasp source.
    pub title: String,
}

impl VideoLog {
    pub fn new(title: String) -> VideoLog {
        VideoLog { title, ..Default::default() }
    }

    /// Whether a wrist picture at `time` would be kept (at most one per video frame).
    pub fn wants_inset(&self, time: f64) -> bool {
        self.insets.last().is_none_or(|(t, _)| time >= t + 1.0 / FPS - 1e-9)
    }

    /// Keep the wrist picture (the `--frames` overlay) shown from `time` on.
    pub fn inset(&mut self, time: f64, picture: &RgbImage) {
        let small = imageops::resize(picture, INSET, INSET, imageops::FilterType::Triangle);
        self.insets.push((time, Arc::new(small)));
    }

    /// Show `text` from `time` on. Times stay in order even when MuJoCo resets an unstable
    /// simulation's clock to 0: the caption then follows the one before.
    pub fn caption(&mut self, time: f64, text: impl Into<String>) {
        let time = self.captions.last().map_or(time, |(t, _)| time.max(*t));
        self.captions.push((time, text.into()));
    }
}

/// A recorded trial: its joint positions over time and what to draw over them.
#[derive(Debug)]
pub struct Recording {
    pub trajectory: Trajectory,
    pub log: VideoLog,
}

/// The latest entry at or before `time`.
fn at<T>(items: &[(f64, T)], time: f64) -> Option<&T> {
    let n = items.partition_point(|(t, _)| *t <= time + 1e-9);
    n.checked_sub(1).map(|i| &items[i].1)
}

/// Render `rec` from `model`'s overview camera and write it to `path` as an animated GIF.
pub fn write_gif(model: &Arc<Model>, rec: &Recording, path: &Path) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    if rec.trajectory.samples.is_empty() {
        return Err(err(&"the trial recorded no motion"));
    }
    let mut data = Data::new(model.clone()).map_err(|e| err(&e))?;
    let mut renderer = Renderer::new(model, WIDTH, HEIGHT).map_err(|e| err(&e))?;
    crate::files::create_parent(path).map_err(|e| err(&e))?;
    let file = std::fs::File::create(path).map_err(|e| err(&e))?;
    let mut gif = GifWriter::new(std::io::BufWriter::new(file), WIDTH as u16, HEIGHT as u16).map_err(|e| err(&e))?;
    let samples = &rec.trajectory.samples;
    let t0 = samples[0].0;
    let frame_cs = (100.0 / FPS).round() as u16;
    for (k, (time, qpos)) in samples.iter().enumerate() {
        data.qpos_mut().copy_from_slice(qpos);
        data.kinematics();
        let view = renderer.render(&mut data, "overview").map_err(|e| err(&e))?;
        let mut img = RgbImage::from_raw(WIDTH as u32, HEIGHT as u32, view.rgb).expect("renderer gives WIDTH x HEIGHT RGB");
        if let Some(inset) = at(&rec.log.insets, *time) {
            let x = WIDTH as u32 - INSET - 6;
            draw_box(&mut img, x - 1, 5, INSET + 2, INSET + 2, Rgb([255, 255, 255]));
            imageops::replace(&mut img, inset.as_ref(), x as i64, 6);
        }
        // The last frame holds, with how the trial ended (its final caption).
        let last = k + 1 == samples.len();
        let caption = if last { rec.log.captions.last().map(|(_, c)| c) } else { at(&rec.log.captions, *time) };
        draw_caption(&mut img, &rec.log.title, time - t0, caption.map(String::as_str).unwrap_or(""));
        gif.frame(&img, if last { FINAL_HOLD_CS } else { frame_cs }).map_err(|e| err(&e))?;
    }
    gif.finish().map_err(|e| err(&e))
}

/// How long the last frame shows, centiseconds.
const FINAL_HOLD_CS: u16 = 250;

fn draw_box(img: &mut RgbImage, x: u32, y: u32, w: u32, h: u32, colour: Rgb<u8>) {
    for dy in 0..h {
        for dx in 0..w {
            if let Some(p) = img.get_pixel_mut_checked(x + dx, y + dy) {
                *p = colour;
            }
        }
    }
}

fn draw_caption(img: &mut RgbImage, title: &str, t: f64, text: &str) {
    let y = img.height() - CAPTION_H;
    draw_box(img, 0, y, img.width(), CAPTION_H, Rgb([20, 20, 20]));
    font::draw_text(img, 6, y as i64 + 4, &format!("{title}   t {t:5.1} s"), 1, [200, 200, 200]);
    let colour = if text.contains("success") {
        [90, 230, 90]
    } else if ["missed", "slipped", "no_grasp", "unreachable", "collision", "timeout", "unstable"].iter().any(|w| text.contains(w)) {
        [240, 90, 80]
    } else {
        [255, 255, 255]
    };
    font::draw_text(img, 6, y as i64 + 17, text, 2, colour);
}

/// An animated GIF on a fixed palette (a 6×6×6 colour cube and a 32-step grey ramp), each frame
/// stored as the rectangle that changed since the last, with unchanged pixels transparent.
struct GifWriter<W: std::io::Write> {
    encoder: gif::Encoder<W>,
    previous: Option<Vec<u8>>,
    width: u16,
    height: u16,
}

const TRANSPARENT: u8 = 255;

fn palette() -> Vec<u8> {
    let mut p = Vec::with_capacity(256 * 3);
    for r in 0..6u8 {
        for g in 0..6u8 {
            for b in 0..6u8 {
                p.extend([r * 51, g * 51, b * 51]);
            }
        }
    }
    for k in 0..32u32 {
        let v = (k * 255 / 31) as u8;
        p.extend([v, v, v]);
    }
    p.resize(256 * 3, 0);
    p
}

fn index_of(c: [u8; 3]) -> u8 {
    let (lo, hi) = (c.iter().min().copied().unwrap_or(0), c.iter().max().copied().unwrap_or(0));
    if hi - lo < 16 {
        let grey = (c[0] as u32 + c[1] as u32 + c[2] as u32) / 3;
        return 216 + ((grey * 31 + 127) / 255) as u8;
    }
    let q = |v: u8| (v as u32 + 25) / 51;
    (q(c[0]) * 36 + q(c[1]) * 6 + q(c[2])) as u8
}

impl<W: std::io::Write> GifWriter<W> {
    fn new(out: W, width: u16, height: u16) -> Result<Self, gif::EncodingError> {
        let mut encoder = gif::Encoder::new(out, width, height, &palette())?;
        encoder.set_repeat(gif::Repeat::Infinite)?;
        Ok(GifWriter { encoder, previous: None, width, height })
    }

    fn frame(&mut self, img: &RgbImage, delay_cs: u16) -> Result<(), gif::EncodingError> {
        let (w, h) = (self.width as usize, self.height as usize);
        let indices: Vec<u8> = img.pixels().map(|p| index_of(p.0)).collect();
        // The rectangle that changed (the whole frame the first time).
        let (mut x0, mut y0, mut x1, mut y1) = (0, 0, w - 1, h - 1);
        if let Some(prev) = &self.previous {
            let changed: Vec<usize> = (0..w * h).filter(|&i| prev[i] != indices[i]).collect();
            if changed.is_empty() {
                (x0, y0, x1, y1) = (0, 0, 0, 0);
            } else {
                x0 = changed.iter().map(|i| i % w).min().unwrap_or(0);
                x1 = changed.iter().map(|i| i % w).max().unwrap_or(0);
                y0 = changed[0] / w;
                y1 = changed[changed.len() - 1] / w;
            }
        }
        let mut buffer = Vec::with_capacity((x1 - x0 + 1) * (y1 - y0 + 1));
        for y in y0..=y1 {
            for x in x0..=x1 {
                let i = y * w + x;
                let same = self.previous.as_ref().is_some_and(|p| p[i] == indices[i]);
                buffer.push(if same { TRANSPARENT } else { indices[i] });
            }
        }
        let frame = gif::Frame {
            left: x0 as u16,
            top: y0 as u16,
            width: (x1 - x0 + 1) as u16,
            height: (y1 - y0 + 1) as u16,
            buffer: buffer.into(),
            delay: delay_cs,
            transparent: self.previous.as_ref().map(|_| TRANSPARENT),
            dispose: gif::DisposalMethod::Keep,
            ..Default::default()
        };
        self.encoder.write_frame(&frame)?;
        self.previous = Some(indices);
        Ok(())
    }

    fn finish(self) -> Result<(), String> {
        let mut out = self.encoder.into_inner().map_err(|e| e.to_string())?;
        out.flush().map_err(|e| e.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palette_colours_map_to_themselves_or_a_grey_as_close() {
        let p = palette();
        for i in 0..248usize {
            let c = [p[3 * i], p[3 * i + 1], p[3 * i + 2]];
            let j = index_of(c) as usize;
            for k in 0..3 {
                assert!((p[3 * j + k] as i32 - c[k] as i32).abs() <= 5, "colour {i} {c:?} maps to {j}");
            }
        }
    }

    #[test]
    fn the_latest_entry_at_a_time() {
        let items = [(0.0, 'a'), (1.0, 'b'), (2.0, 'c')];
        assert_eq!(at(&items, -0.5), None);
        assert_eq!(at(&items, 0.0), Some(&'a'));
        assert_eq!(at(&items, 1.5), Some(&'b'));
        assert_eq!(at(&items, 9.0), Some(&'c'));
    }
}
