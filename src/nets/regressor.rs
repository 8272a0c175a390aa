//! The single-grasp direct-regression net of the third paper this project follows
//! (`../shared/papers/002_52225dd1f184e665.txt`): a Darknet-19-derived backbone that regresses
//! one grasp rectangle (x, y, θ, w, h) from the whole image, trained against one of the image's
//! rectangles drawn at random every step.
//!
//! ```text
//! bilinear resize to 224×224
//! → conv 3×3 (32) BN ReLU → max-pool 2 → conv 3×3 (64) BN ReLU → pool → conv 3×3 (128) BN ReLU
//! → pool → conv 3×3 (256) BN ReLU → pool → conv 3×3 (512) BN ReLU → pool → conv 3×3 (1024) BN ReLU
//! → flatten 7×7×1024 → FC 1024 ReLU, dropout 0.5 → FC 512 ReLU, dropout 0.5 → FC 5
//! ```
//!
//! The paper states: Darknet-19 with its 1×1 compression convolutions and the extra 3×3 ones
//! pruned, six convolution layers with a max-pool after each but the last, FC layers of 1024,
//! 512 and 5 neurons, dropout 0.5 between them, a 224×224 input. Its formulas and Figure 8 did
//! not survive into the text, so two choices are ours: the channel counts are Darknet-19's
//! stages (32 … 1024, each with batch norm), and the activation is ReLU, which the paper argues
//! for, rather than Darknet's leaky ReLU. Every convolution keeps its bias, as all nets here do.
//!
//! ```text
//! convolutions Σ cin·cout·9 + cout    6,287,616 (depth) / 6,288,192 (RGB)
//! batch norms 2·(32+64+…+1024)           4,032
//! FC 50,176·1024+1024               51,381,248
//! FC 1024·512+512                      524,800
//! FC 512·5+5                             2,565
//! total                             58,200,261 (depth) / 58,200,837 (RGB) / 58,201,125 (RGB-D)
//! ```
//!
//! The five outputs: the centre's row and column relative to the image centre and the opening
//! and jaw breadth, as fractions of the image side, and the grasp angle in radians (the grasp
//! maps' convention). The paper's loss (its eqs. 6–7 as the text describes them): squared
//! errors in its 224-pixel units, weighted 0.1 on the four coordinates and 10 on the angle. The
//! angle error is wrapped to a half turn, since a rectangle turned by π is the same rectangle;
//! that is what the paper's limit on the angle's range is for, without losing part of the range.
//!
//! As a grasp source the one rectangle becomes grasp maps ([`Regressor::forward`]): a Gaussian
//! quality blob at its centre and its angle and opening everywhere, so the selector, the
//! placement and the rectangle metric treat it exactly as a map-making net's single best peak.
//! The jaw breadth is trained but not used: graspsim's predicted rectangles take half the
//! opening, for every net.

use std::f32::consts::PI;

use burn::module::Module;
use burn::nn::{BatchNorm, BatchNormConfig, Dropout, DropoutConfig};
use burn::tensor::activation::relu;
use burn::tensor::{Tensor, TensorData};
use rayon::prelude::*;

use super::ggcnn2::resize_align_corners;
use super::init::Init;
use super::layers::{conv_bn, Conv, Fc};
use super::ops;
use super::registry::INPUT_SIZE;

/// The paper's input side.
pub const SIDE: usize = 224;
/// Channels of the six convolutions (Darknet-19's stages).
const CHANNELS: [usize; 6] = [32, 64, 128, 256, 512, 1024];
/// The backbone's output side: 224 halved by five max-pools.
const GRID: usize = SIDE / 32;
/// The paper's loss weights: coordinates (in its 224-px units) and angle.
pub const COORD_WEIGHT: f32 = 0.1;
pub const ANGLE_WEIGHT: f32 = 10.0;
/// Standard deviation of the quality blob a rectangle becomes, pixels: after the selector's
/// σ = 2 blur its peak is 25/29 ≈ 0.86, well above the 0.2 threshold.
const BLOB_SIGMA: f32 = 5.0;
/// Outputs per rectangle, and the targets' extra column (1 where the image has a rectangle).
pub const OUTPUTS: usize = 5;
pub const TARGET_COLUMNS: usize = OUTPUTS + 1;

#[derive(Module, Debug)]
pub struct Regressor {
    pub convs: Vec<Conv>,
    pub norms: Vec<BatchNorm>,
    pub fc1: Fc,
    pub fc2: Fc,
    pub fc3: Fc,
    pub drop: Dropout,
}

impl Regressor {
    /// With `cin` input planes.
    pub fn new(init: &mut Init, cin: usize) -> Self {
        let mut convs = Vec::new();
        let mut norms = Vec::new();
        let mut c = cin;
        for &co in &CHANNELS {
            convs.push(Conv::new(init, c, co, 3, 1, 1));
            norms.push(BatchNormConfig::new(co).init(init.device()));
            c = co;
        }
        Self {
            convs,
            norms,
            fc1: Fc::new(init, c * GRID * GRID, 1024),
            fc2: Fc::new(init, 1024, 512),
            fc3: Fc::new(init, 512, OUTPUTS),
            drop: DropoutConfig::new(0.5).init(),
        }
    }

    /// `[n, cin, h, w]` → the backbone's features `[n, 1024, 7, 7]`.
    pub fn encode(&self, x: Tensor<4>) -> Tensor<4> {
        let [_, _, h, w] = x.dims();
        let mut x = if [h, w] == [SIDE, SIDE] { x } else { resize_align_corners(x, [SIDE, SIDE]) };
        let last = self.convs.len() - 1;
        for (i, (conv, norm)) in self.convs.iter().zip(&self.norms).enumerate() {
            x = conv_bn(conv, norm, x, true);
            if i < last {
                x = ops::max_pool2d(x, 2, 2, 0);
            }
        }
        x
    }

    /// Features → `[n, 5]` rectangles (see the module's documentation for their units).
    pub fn head(&self, code: Tensor<4>) -> Tensor<2> {
        let [n, c, h, w] = code.dims();
        let x = code.reshape([n, c * h * w]);
        let x = self.drop.forward(relu(self.fc1.forward(x)));
        let x = self.drop.forward(relu(self.fc2.forward(x)));
        self.fc3.forward(x)
    }

    /// `[n, cin, h, w]` → `[n, 5]`.
    pub fn regress(&self, x: Tensor<4>) -> Tensor<2> {
        self.head(self.encode(x))
    }

    /// `[n, cin, h, w]` → `[n, 4, h, w]` grasp maps drawn from the one regressed rectangle.
    pub fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        let [_, _, h, w] = x.dims();
        let device = x.device();
        let rects = self.regress(x);
        render(rects, [h, w], &device)
    }

    /// Maps at the nets' input size from features `encode` made.
    pub fn decode(&self, code: Tensor<4>) -> Tensor<4> {
        let device = code.device();
        render(self.head(code), [INPUT_SIZE, INPUT_SIZE], &device)
    }

    /// Multiply-accumulates for an `h`×`w` input: the resize, the convolutions, the FC layers.
    pub fn macs(&self, h: usize, w: usize) -> u64 {
        let cin = self.convs[0].weight.lazy_shape().dims::<4>()[1];
        let resize = if [h, w] == [SIDE, SIDE] { 0 } else { (cin * (h * w * SIDE + SIDE * h * SIDE)) as u64 };
        let mut side = SIDE;
        let mut m = resize;
        for (i, conv) in self.convs.iter().enumerate() {
            m += conv.macs(side, side);
            if i + 1 < self.convs.len() {
                side /= 2;
            }
        }
        m + self.fc1.macs() + self.fc2.macs() + self.fc3.macs()
    }
}

/// One regressed grasp in pixels of an `h`×`w` image (its breadth is not used, see above).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Regressed {
    pub row: f32,
    pub col: f32,
    pub angle: f32,
    pub length: f32,
}

impl Regressed {
    pub fn from_outputs(o: &[f32], [h, w]: [usize; 2]) -> Self {
        let side = h.min(w) as f32;
        Regressed {
            row: (h as f32 - 1.0) / 2.0 + o[0] * side,
            col: (w as f32 - 1.0) / 2.0 + o[1] * side,
            angle: o[2],
            length: o[3] * side,
        }
    }
}

/// Grasp maps (quality, cos 2φ, sin 2φ, width/150) of each rectangle in `rects` `[n, 5]`.
fn render(rects: Tensor<2>, size: [usize; 2], device: &burn::tensor::Device) -> Tensor<4> {
    let [n, _] = rects.dims();
    let v = rects.into_data().try_into_vec::<f32>().expect("the nets compute in f32");
    Tensor::from_data(TensorData::new(maps_of(&v, size), [n, 4, size[0], size[1]]), device)
}

/// [`render`] on the host: the `[n, 4, h, w]` maps (row-major) of `n` rectangles' outputs.
pub fn maps_of(outputs: &[f32], [h, w]: [usize; 2]) -> Vec<f32> {
    let plane = h * w;
    let mut maps = vec![0.0f32; outputs.len() / OUTPUTS * 4 * plane];
    for (o, m) in outputs.chunks_exact(OUTPUTS).zip(maps.chunks_exact_mut(4 * plane)) {
        let r = Regressed::from_outputs(o, [h, w]);
        let (quality, rest) = m.split_at_mut(plane);
        let (row, col) = (r.row.clamp(0.0, (h - 1) as f32), r.col.clamp(0.0, (w - 1) as f32));
        // Row by row on the pool (the net's output is one rectangle; this is 90,000 exponentials).
        quality.par_chunks_mut(w).enumerate().for_each(|(i, qrow)| {
            let dr = i as f32 - row;
            for (j, q) in qrow.iter_mut().enumerate() {
                let dc = j as f32 - col;
                *q = (-(dr * dr + dc * dc) / (2.0 * BLOB_SIGMA * BLOB_SIGMA)).exp();
            }
        });
        rest[..plane].fill((2.0 * r.angle).cos());
        rest[plane..2 * plane].fill((2.0 * r.angle).sin());
        rest[2 * plane..].fill(r.length.max(0.0) / 150.0);
    }
    maps
}

/// One row of the targets `[n, 6]` of [`loss`]: a rectangle in pixels of a `side`×`side`
/// image (centre row and column, angle, opening, jaw breadth) in the outputs' units, then 1.
pub fn target_row([row, col, angle, length, breadth]: [f32; OUTPUTS], side: usize) -> [f32; TARGET_COLUMNS] {
    let s = side as f32;
    let mid = (s - 1.0) / 2.0;
    [(row - mid) / s, (col - mid) / s, angle, length / s, breadth / s, 1.0]
}

/// The target row of an image without a rectangle: it adds nothing to the loss.
pub const NO_TARGET: [f32; TARGET_COLUMNS] = [0.0; TARGET_COLUMNS];

/// The paper's loss on `pred` `[n, 5]` against `target` `[n, 6]` (see [`target_row`]): the mean
/// over images with a rectangle of 0.1 · Σ (coordinate error in 224-px units)² + 10 · (angle
/// error wrapped to a half turn)².
pub fn loss(pred: Tensor<2>, target: Tensor<2>) -> Tensor<1> {
    let [n, _] = pred.dims();
    let device = pred.device();
    let valid = target.clone().slice([0..n, OUTPUTS..TARGET_COLUMNS]);
    let d = pred - target.slice([0..n, 0..OUTPUTS]);
    // The whole turns to take off each angle error, from its value (they carry no gradient).
    let da = d.clone().slice([0..n, 2..3]);
    let turns: Vec<f32> = da.clone().into_data().try_into_vec::<f32>().expect("f32").iter().map(|a| (a / PI).round() * PI).collect();
    let da = da - Tensor::<2>::from_data(TensorData::new(turns, [n, 1]), &device);
    let coords = Tensor::cat(vec![d.clone().slice([0..n, 0..2]), d.slice([0..n, 3..OUTPUTS])], 1).mul_scalar(SIDE as f32);
    let per_image = (coords.clone() * coords).sum_dim(1).mul_scalar(COORD_WEIGHT) + (da.clone() * da).mul_scalar(ANGLE_WEIGHT);
    let count = valid.clone().sum().clamp_min(1.0);
    (per_image * valid).sum() / count
}

#[cfg(test)]
mod tests {
    use burn::tensor::{Device, Tensor, TensorData};

    use super::*;
    use crate::nets::postprocess::{find_grasps, postprocess, PeakParams};

    fn rects(rows: Vec<[f32; TARGET_COLUMNS]>) -> Tensor<2> {
        let n = rows.len();
        Tensor::from_data(TensorData::new(rows.concat(), [n, TARGET_COLUMNS]), &Device::flex())
    }

    #[test]
    fn the_drawn_maps_give_back_the_rectangle() {
        let side = INPUT_SIZE;
        let row = target_row([120.0, 181.0, 0.7, 48.0, 20.0], side);
        let out = Tensor::<2>::from_data(TensorData::new(row[..OUTPUTS].to_vec(), [1, OUTPUTS]), &Device::flex());
        let maps = render(out, [side, side], &Device::flex()).into_data().try_into_vec::<f32>().unwrap();
        let peaks = PeakParams { min_distance: 20, threshold: 0.2, max_peaks: 5, exclude_border: true };
        let g = find_grasps(&postprocess(&maps, side), &peaks);
        assert_eq!(g.len(), 1, "{g:?}");
        assert_eq!((g[0].row, g[0].col), (120, 181));
        assert!((g[0].angle - 0.7).abs() < 1e-4 && (g[0].width_px - 48.0).abs() < 1e-3, "{:?}", g[0]);
        assert!(g[0].quality > 0.8, "{:?}", g[0]);
    }

    #[test]
    fn the_loss_is_zero_at_the_target_and_blind_to_half_turns() {
        let target = target_row([100.0, 140.0, 1.2, 40.0, 20.0], INPUT_SIZE);
        let pred = |angle: f32, row_px: f32| {
            let mut p = target;
            p[2] = angle;
            p[0] += row_px / INPUT_SIZE as f32;
            Tensor::<2>::from_data(TensorData::new(p[..OUTPUTS].to_vec(), [1, OUTPUTS]), &Device::flex())
        };
        let value = |p: Tensor<2>, t: Tensor<2>| loss(p, t).into_scalar::<f32>();
        assert!(value(pred(1.2, 0.0), rects(vec![target])) < 1e-9);
        assert!(value(pred(1.2 - PI, 0.0), rects(vec![target])) < 1e-6);
        let turned = value(pred(1.3, 0.0), rects(vec![target]));
        assert!((turned - ANGLE_WEIGHT * 0.01).abs() < 1e-4, "{turned}");
        // 3 px at 300 is 2.24 px in the paper's 224-px units.
        let moved = value(pred(1.2, 3.0), rects(vec![target]));
        let want = COORD_WEIGHT * (3.0 * SIDE as f32 / INPUT_SIZE as f32).powi(2);
        assert!((moved - want).abs() < 1e-3 * want, "{moved} vs {want}");
        // An image without a rectangle adds nothing, and does not dilute the mean.
        let two = Tensor::cat(vec![pred(1.2, 3.0), pred(0.0, 50.0)], 0);
        let both = value(two, rects(vec![target, NO_TARGET]));
        assert!((both - moved).abs() < 1e-4 * moved, "{both} vs {moved}");
    }
}
