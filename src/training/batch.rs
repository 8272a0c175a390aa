//! Training batches: augmented images, pre-processed as at inference, with GG-CNN's target maps
//! and, for the single-grasp regressor, one of each image's rectangles drawn at random.
use burn::tensor::{Device, Tensor, TensorData};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use crate::dataset::augment::{augment, AugmentConfig};
use crate::dataset::cornell::{Sample, SIDE};
use crate::dataset::targets::targets_of_quality;
use crate::nets::input::{assemble, rgb_planes, Input};
use crate::nets::regressor::{target_row, NO_TARGET, TARGET_COLUMNS};

/// One training batch.
pub struct Batch {
    /// `[n, channels, c, c]`.
    pub input: Tensor<4>,
    /// GG-CNN's target maps `[n, 4, c, c]`.
    pub maps: Tensor<4>,
    /// One rectangle per image, drawn at random, `[n, 6]` (`regressor::target_row`).
    pub rect: Tensor<2>,
}

/// The seed of one sample's augmentation: a function of the run seed, the epoch and the
/// sample's position in that epoch only, so a resumed run draws the same augmentations.
pub fn sample_seed(seed: u64, epoch: usize, position: usize) -> u64 {
    seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ ((epoch as u64) << 40) ^ position as u64
}

/// The batch of `samples`, the k-th augmented (and its rectangle drawn) with `seeds[k]`;
/// samples must carry colour when `input` uses it (`check_colour`).
pub fn make_batch(samples: &[&Sample], seeds: &[u64], input: Input, cfg: &AugmentConfig, device: &Device) -> Batch {
    let c = cfg.crop;
    let ch = input.channels();
    // Samples in parallel (each seeded on its own), concatenated in order.
    let parts: Vec<(Vec<f32>, Vec<f32>, [f32; TARGET_COLUMNS])> = samples
        .par_iter()
        .zip(seeds)
        .map(|(s, &seed)| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let colour = input.uses_rgb().then(|| rgb_planes(s.rgb.as_deref().expect("colour checked at load"), SIDE));
            let a = augment(&s.depth, colour.as_deref(), SIDE, &s.rects, cfg, &mut rng);
            let pick = match a.rects.len() {
                0 => NO_TARGET,
                n => {
                    let r = a.rects[rng.gen_range(0..n)];
                    target_row([r.row, r.col, r.angle, r.length, r.breadth], c)
                }
            };
            let quality: Vec<f32> = a.sources.iter().map(|&i| s.quality_of(i)).collect();
            (assemble(input, &a.depth, a.rgb.as_deref().unwrap_or(&[]), c), targets_of_quality(&a.rects, &quality, c, c), pick)
        })
        .collect();
    let mut x = Vec::with_capacity(samples.len() * ch * c * c);
    let mut t = Vec::with_capacity(samples.len() * 4 * c * c);
    let mut r = Vec::with_capacity(samples.len() * TARGET_COLUMNS);
    for (xs, ts, rs) in parts {
        x.extend(xs);
        t.extend(ts);
        r.extend(rs);
    }
    let n = samples.len();
    Batch {
        input: Tensor::from_data(TensorData::new(x, [n, ch, c, c]), device),
        maps: Tensor::from_data(TensorData::new(t, [n, 4, c, c]), device),
        rect: Tensor::from_data(TensorData::new(r, [n, TARGET_COLUMNS]), device),
    }
}
