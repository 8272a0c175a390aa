//! Per-pixel grasp maps (quality, angle, width) as every grasp source produces them, and grasp
//! extraction from quality peaks as GG-CNN does it. Angles follow GG-CNN: radians in
//! [-π/2, π/2], counter-clockwise from the image's column axis with the row axis pointing up.

use serde::Serialize;

/// Width maps are predicted as a fraction of this many pixels.
pub const WIDTH_SCALE: f32 = 150.0;

/// Post-processed, blurred maps, each row-major `size`×`size`.
#[derive(Clone, Debug)]
pub struct GraspMaps {
    pub size: usize,
    pub quality: Vec<f32>,
    /// Grasp angle in radians, in [-π/2, π/2].
    pub angle: Vec<f32>,
    pub width_px: Vec<f32>,
}

/// Wraps an angle into [-π/2, π/2): grasps are symmetric under a half turn.
pub fn wrap_half_turn(a: f32) -> f32 {
    (a + std::f32::consts::PI / 2.0).rem_euclid(std::f32::consts::PI) - std::f32::consts::PI / 2.0
}

/// Smallest difference of two grasp angles, in [0, π/2].
pub fn angle_diff(a: f32, b: f32) -> f32 {
    wrap_half_turn(a - b).abs()
}

/// One grasp: a peak of the quality map.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct GraspCandidate {
    pub row: usize,
    pub col: usize,
    pub angle: f32,
    pub width_px: f32,
    pub quality: f32,
}

impl GraspCandidate {
    /// Corners `(row, col)` of the grasp rectangle: length = width along the grasp axis,
    /// breadth = half the length (GG-CNN's convention).
    pub fn rectangle(&self) -> [(f32, f32); 4] {
        let (cy, cx) = (self.row as f32, self.col as f32);
        let (s, c) = self.angle.sin_cos();
        let (hl, hb) = (self.width_px / 2.0, self.width_px / 4.0);
        // Grasp axis in image coords (row grows downwards): (-sin, cos); normal: (cos, sin).
        let (ax, ay) = (c * hl, -s * hl);
        let (nx, ny) = (s * hb, c * hb);
        [
            (cy + ay + ny, cx + ax + nx),
            (cy - ay + ny, cx - ax + nx),
            (cy - ay - ny, cx - ax - nx),
            (cy + ay - ny, cx + ax - nx),
        ]
    }
}

/// Peak-finding parameters (GG-CNN: min distance 20 px, threshold 0.2).
#[derive(Clone, Copy, Debug)]
pub struct PeakParams {
    pub min_distance: usize,
    pub threshold: f32,
    pub max_peaks: usize,
    /// Skip peaks closer than `min_distance` to the border (skimage's default).
    pub exclude_border: bool,
}

impl Default for PeakParams {
    fn default() -> Self {
        Self { min_distance: 20, threshold: 0.2, max_peaks: 10, exclude_border: true }
    }
}

/// Separable Gaussian blur with edge-clamped borders and a kernel truncated at 4σ
/// (scikit-image's `gaussian` defaults). Loops run tap-outer so the inner loop vectorises.
pub fn gaussian_blur(img: &[f32], h: usize, w: usize, sigma: f32) -> Vec<f32> {
    let r = (4.0 * sigma + 0.5) as usize;
    let mut k: Vec<f32> = (0..=2 * r).map(|i| {
        let d = i as f32 - r as f32;
        (-(d * d) / (2.0 * sigma * sigma)).exp()
    }).collect();
    let s: f32 = k.iter().sum();
    k.iter_mut().for_each(|v| *v /= s);
    let mut tmp = vec![0.0f32; h * w];
    let mut buf = vec![0.0f32; w + 2 * r];
    for y in 0..h {
        let row = &img[y * w..(y + 1) * w];
        buf[..r].fill(row[0]);
        buf[r..r + w].copy_from_slice(row);
        buf[r + w..].fill(row[w - 1]);
        let out = &mut tmp[y * w..(y + 1) * w];
        for (j, &kv) in k.iter().enumerate() {
            for (o, &b) in out.iter_mut().zip(&buf[j..j + w]) {
                *o += kv * b;
            }
        }
    }
    let mut out = vec![0.0f32; h * w];
    for y in 0..h {
        let o = &mut out[y * w..(y + 1) * w];
        for (j, &kv) in k.iter().enumerate() {
            let yy = (y + j).saturating_sub(r).min(h - 1);
            for (a, &b) in o.iter_mut().zip(&tmp[yy * w..(yy + 1) * w]) {
                *a += kv * b;
            }
        }
    }
    out
}


/// Sliding maximum over a (2r+1)-wide window along rows then columns (clamped borders).
fn max_filter(img: &[f32], h: usize, w: usize, r: usize) -> Vec<f32> {
    let mut tmp = vec![f32::NEG_INFINITY; h * w];
    let mut buf = vec![f32::NEG_INFINITY; w + 2 * r];
    for y in 0..h {
        buf[r..r + w].copy_from_slice(&img[y * w..(y + 1) * w]);
        let out = &mut tmp[y * w..(y + 1) * w];
        for j in 0..=2 * r {
            for (o, &b) in out.iter_mut().zip(&buf[j..j + w]) {
                *o = o.max(b);
            }
        }
    }
    let mut out = vec![f32::NEG_INFINITY; h * w];
    for y in 0..h {
        let o = &mut out[y * w..(y + 1) * w];
        for yy in y.saturating_sub(r)..=(y + r).min(h - 1) {
            for (a, &b) in o.iter_mut().zip(&tmp[yy * w..(yy + 1) * w]) {
                *a = a.max(b);
            }
        }
    }
    out
}

/// Local maxima of the quality map, best first, at least `min_distance` apart (Chebyshev).
pub fn find_grasps(maps: &GraspMaps, p: &PeakParams) -> Vec<GraspCandidate> {
    let (s, md) = (maps.size, p.min_distance);
    let mx = max_filter(&maps.quality, s, s, md);
    let border = if p.exclude_border { md } else { 0 };
    let mut cands: Vec<(usize, usize)> = Vec::new();
    for y in border..s.saturating_sub(border) {
        for x in border..s.saturating_sub(border) {
            let v = maps.quality[y * s + x];
            if v >= p.threshold && v >= mx[y * s + x] {
                cands.push((y, x));
            }
        }
    }
    cands.sort_by(|a, b| maps.quality[b.0 * s + b.1].total_cmp(&maps.quality[a.0 * s + a.1]).then(a.cmp(b)));
    let mut out: Vec<GraspCandidate> = Vec::new();
    for (y, x) in cands {
        if out.len() >= p.max_peaks {
            break;
        }
        if out.iter().any(|g| g.row.abs_diff(y) <= md && g.col.abs_diff(x) <= md) {
            continue;
        }
        let i = y * s + x;
        out.push(GraspCandidate {
            row: y,
            col: x,
            angle: maps.angle[i],
            width_px: maps.width_px[i],
            quality: maps.quality[i],
        });
    }
    out
}
