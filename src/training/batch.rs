//! Training batches: augmented images, pre-processed as at inference, with GG-CNN targets.
use burn::tensor::{Device, Tensor, TensorData};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use crate::dataset::augment::{augment, AugmentConfig};
use crate::dataset::cornell::{Sample, SIDE};
use crate::dataset::targets::targets;
use crate::nets::input::{assemble, rgb_planes, Input};

/// The seed of one sample's augmentation: a function of the run seed, the epoch and the
/// sample's position in that epoch only, so a resumed run draws the same augmentations.
pub fn sample_seed(seed: u64, epoch: usize, position: usize) -> u64 {
    seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ ((epoch as u64) << 40) ^ position as u64
}

/// `(input [n,ch,c,c], target [n,4,c,c])` for `samples`, the k-th augmented with `seeds[k]`;
/// samples must carry colour when `input` uses it (`check_colour`).
pub fn make_batch(samples: &[&Sample], seeds: &[u64], input: Input, cfg: &AugmentConfig, device: &Device) -> (Tensor<4>, Tensor<4>) {
    let c = cfg.crop;
    let ch = input.channels();
    // Samples in parallel (each seeded on its own), concatenated in order.
    let parts: Vec<(Vec<f32>, Vec<f32>)> = samples
        .par_iter()
        .zip(seeds)
        .map(|(s, &seed)| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let colour = input.uses_rgb().then(|| rgb_planes(s.rgb.as_deref().expect("colour checked at load"), SIDE));
            let a = augment(&s.depth, colour.as_deref(), SIDE, &s.rects, cfg, &mut rng);
            (assemble(input, &a.depth, a.rgb.as_deref().unwrap_or(&[]), c), targets(&a.rects, c, c))
        })
        .collect();
    let mut x = Vec::with_capacity(samples.len() * ch * c * c);
    let mut t = Vec::with_capacity(samples.len() * 4 * c * c);
    for (xs, ts) in parts {
        x.extend(xs);
        t.extend(ts);
    }
    let n = samples.len();
    (
        Tensor::from_data(TensorData::new(x, [n, ch, c, c]), device),
        Tensor::from_data(TensorData::new(t, [n, 4, c, c]), device),
    )
}
