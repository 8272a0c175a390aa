//! Training-time augmentation: a random rotation, zoom and crop (one affine map, bilinear,
//! edge-clamped) applied to the depth image, the colour planes and the rectangles alike, then
//! depth sensor noise and, on colour, a brightness change and a per-channel colour jitter.
use rand::Rng;

use super::rect::{wrap_half_turn, GraspRect};

#[derive(Clone, Copy, Debug)]
pub struct AugmentConfig {
    /// Output side (a crop smaller than the image trains the fully convolutional nets faster).
    pub crop: usize,
    /// Random rotation in ±this, radians.
    pub max_rotation: f32,
    /// Zoom factor range: a window of `zoom × crop` pixels is resampled to `crop`.
    pub zoom: (f32, f32),
    /// Per-pixel Gaussian depth noise, standard deviation drawn in [0, this), metres.
    pub noise_m: f32,
    /// Share of pixels dropped (set invalid, later in-painted), drawn in [0, this).
    pub dropout: f32,
    /// Colour images are scaled by a gain drawn in [1 − this, 1 + this].
    pub brightness: f32,
    /// Each colour channel is further scaled by its own gain in [1 − this, 1 + this].
    pub jitter: f32,
}

/// An augmented image: depth, colour planes (when the input had them) and rectangles.
#[derive(Debug, Clone)]
pub struct Augmented {
    pub depth: Vec<f32>,
    pub rgb: Option<Vec<f32>>,
    pub rects: Vec<GraspRect>,
    /// Per kept rectangle, its index in the input's (the rest fell outside the crop).
    pub sources: Vec<usize>,
}

impl AugmentConfig {
    pub fn new(crop: usize) -> Self {
        Self { crop, max_rotation: std::f32::consts::PI, zoom: (0.8, 1.0), noise_m: 0.002, dropout: 0.01, brightness: 0.3, jitter: 0.1 }
    }

    /// No augmentation: the image as it is (for validation).
    pub fn none(side: usize) -> Self {
        Self { crop: side, max_rotation: 0.0, zoom: (1.0, 1.0), noise_m: 0.0, dropout: 0.0, brightness: 0.0, jitter: 0.0 }
    }
}

/// Augments a `side`×`side` depth image (metres, no invalid pixels), its colour planes
/// (three `side`² planes in [0, 1], if any) and its rectangles.
pub fn augment<R: Rng>(depth: &[f32], rgb: Option<&[f32]>, side: usize, rects: &[GraspRect], cfg: &AugmentConfig, rng: &mut R) -> Augmented {
    let c = cfg.crop;
    let theta: f32 = if cfg.max_rotation > 0.0 { rng.gen_range(-cfg.max_rotation..cfg.max_rotation) } else { 0.0 };
    let zoom: f32 = if cfg.zoom.1 > cfg.zoom.0 { rng.gen_range(cfg.zoom.0..cfg.zoom.1) } else { cfg.zoom.0 };
    // Centre of the sampled window in the input: near a random rectangle, else the image centre.
    let mid = side as f32 / 2.0 - 0.5;
    let (mut cr, mut cc) = (mid, mid);
    if c < side {
        if let Some(r) = (!rects.is_empty()).then(|| rects[rng.gen_range(0..rects.len())]) {
            let j = c as f32 * 0.3;
            cr = r.row + rng.gen_range(-j..j);
            cc = r.col + rng.gen_range(-j..j);
        }
        let half = c as f32 * zoom / 2.0;
        cr = cr.clamp(half, side as f32 - half);
        cc = cc.clamp(half, side as f32 - half);
    }
    let (s, co) = theta.sin_cos();
    let out_mid = c as f32 / 2.0 - 0.5;
    let warp = |img: &[f32]| {
        let mut out = vec![0.0f32; c * c];
        for r in 0..c {
            for k in 0..c {
                // Output offset in (x right, y up), scaled to input pixels, rotated back by -θ.
                let (x, y) = ((k as f32 - out_mid) * zoom, -(r as f32 - out_mid) * zoom);
                let (xi, yi) = (co * x + s * y, -s * x + co * y);
                out[r * c + k] = bilinear(img, side, cr - yi, cc + xi);
            }
        }
        out
    };
    let mut out = warp(depth);
    let mut colour: Option<Vec<f32>> = rgb.map(|p| p.chunks_exact(side * side).take(3).flat_map(|plane| warp(plane)).collect());
    if cfg.noise_m > 0.0 || cfg.dropout > 0.0 {
        let sigma = if cfg.noise_m > 0.0 { rng.gen_range(0.0..cfg.noise_m) } else { 0.0 };
        let drop = if cfg.dropout > 0.0 { rng.gen_range(0.0..cfg.dropout) } else { 0.0 };
        for v in &mut out {
            if drop > 0.0 && rng.gen::<f32>() < drop {
                *v = 0.0;
            } else if sigma > 0.0 {
                *v += sigma * gaussian(rng);
            }
        }
    }
    if let Some(planes) = colour.as_mut() {
        let gain = if cfg.brightness > 0.0 { rng.gen_range(1.0 - cfg.brightness..1.0 + cfg.brightness) } else { 1.0 };
        for plane in planes.chunks_exact_mut(c * c) {
            let g = gain * if cfg.jitter > 0.0 { rng.gen_range(1.0 - cfg.jitter..1.0 + cfg.jitter) } else { 1.0 };
            for v in plane {
                *v = (*v * g).clamp(0.0, 1.0);
            }
        }
    }
    let (sources, moved): (Vec<usize>, Vec<GraspRect>) = rects
        .iter()
        .enumerate()
        .map(|(i, g)| {
            let (x, y) = (g.col - cc, -(g.row - cr));
            let (xo, yo) = ((co * x - s * y) / zoom, (s * x + co * y) / zoom);
            let moved = GraspRect {
                row: out_mid - yo,
                col: out_mid + xo,
                angle: wrap_half_turn(g.angle + theta),
                length: g.length / zoom,
                breadth: g.breadth / zoom,
            };
            (i, moved)
        })
        .filter(|(_, g)| g.row >= 0.0 && g.col >= 0.0 && g.row < c as f32 && g.col < c as f32)
        .unzip();
    Augmented { depth: out, rgb: colour, rects: moved, sources }
}

fn bilinear(img: &[f32], side: usize, r: f32, c: f32) -> f32 {
    let max = (side - 1) as f32;
    let (r, c) = (r.clamp(0.0, max), c.clamp(0.0, max));
    let (r0, c0) = (r.floor() as usize, c.floor() as usize);
    let (r1, c1) = ((r0 + 1).min(side - 1), (c0 + 1).min(side - 1));
    let (fr, fc) = (r - r0 as f32, c - c0 as f32);
    let top = img[r0 * side + c0] * (1.0 - fc) + img[r0 * side + c1] * fc;
    let bottom = img[r1 * side + c0] * (1.0 - fc) + img[r1 * side + c1] * fc;
    top * (1.0 - fr) + bottom * fr
}

pub use crate::sensor::draw::gaussian;

#[cfg(test)]
mod tests {
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    use super::*;

    #[test]
    fn colour_follows_the_warp_and_brightness_stays_in_range() {
        let side = 8;
        let depth = vec![0.5f32; side * side];
        // Red ramps along columns; green and blue are constant.
        let mut rgb = vec![0.0f32; 3 * side * side];
        for i in 0..side * side {
            rgb[i] = (i % side) as f32 / (side - 1) as f32;
            rgb[side * side + i] = 0.5;
            rgb[2 * side * side + i] = 1.0;
        }
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let same = augment(&depth, Some(&rgb), side, &[], &AugmentConfig::none(side), &mut rng);
        assert_eq!(same.rgb.as_deref(), Some(rgb.as_slice()));
        assert_eq!(same.depth, depth);

        // Brightness and jitter scale each plane by one gain, clamped to [0, 1].
        let cfg = AugmentConfig { max_rotation: 0.0, brightness: 0.3, jitter: 0.1, ..AugmentConfig::none(side) };
        let a = augment(&depth, Some(&rgb), side, &[], &cfg, &mut rng);
        let planes: Vec<&[f32]> = a.rgb.as_deref().unwrap().chunks(side * side).collect();
        let g = planes[1][0] / 0.5;
        assert!((0.6..=1.4).contains(&g), "gain {g}");
        assert!(planes[1].iter().all(|&v| (v - planes[1][0]).abs() < 1e-6));
        assert!(planes[2].iter().all(|&v| (0.0..=1.0).contains(&v)), "clamped to [0, 1]");
        assert!(planes[0][side - 1] > planes[0][0], "ramp kept its direction");
    }

    #[test]
    fn each_kept_rectangle_names_the_input_one_it_came_from() {
        let side = 100;
        let depth = vec![0.5f32; side * side];
        let at = |row: f32, col: f32| GraspRect { row, col, angle: 0.0, length: 20.0, breadth: 10.0 };
        // A 40 px crop, unrotated and unzoomed, centred near one of the rectangles: the far
        // corner one falls outside it.
        let rects = [at(50.0, 50.0), at(2.0, 2.0), at(52.0, 48.0)];
        let cfg = AugmentConfig { crop: 40, max_rotation: 0.0, ..AugmentConfig::none(side) };
        let a = augment(&depth, None, side, &rects, &cfg, &mut ChaCha8Rng::seed_from_u64(3));
        assert_eq!(a.sources, vec![0, 2]);
        assert_eq!(a.rects.len(), 2);
        assert!((a.rects[1].row - a.rects[0].row - 2.0).abs() < 1e-4 && (a.rects[0].col - a.rects[1].col - 2.0).abs() < 1e-4);
    }
}
