//! Counter-based random draws: each pixel's draw depends only on (frame seed, stream, pixel),
//! so a frame's noise is the same whatever order, thread or job count computes it.

/// SplitMix64's finaliser: a bijective 64-bit mix.
pub fn mix(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    x ^ (x >> 31)
}

/// The seed of frame `frame` of the trial or scene seeded `seed`.
pub fn frame_seed(seed: u64, frame: u64) -> u64 {
    mix(mix(seed ^ 0x5e45_0a0d_0000_0000) ^ frame)
}

/// Independent streams of draws for one frame.
#[derive(Debug, Clone, Copy)]
pub struct Draws {
    seed: u64,
}

/// Which effect a draw is for, so effects never share draws.
#[derive(Debug, Clone, Copy)]
#[repr(u64)]
pub enum Stream {
    Edge = 1,
    Specular = 2,
    Dropout = 3,
    NoiseA = 4,
    NoiseB = 5,
    Flying = 6,
    RgbA = 7,
    RgbB = 8,
    Exposure = 9,
}

impl Draws {
    pub fn new(frame_seed: u64) -> Draws {
        Draws { seed: frame_seed }
    }

    /// Uniform in [0, 1).
    pub fn uniform(&self, stream: Stream, i: usize) -> f64 {
        let h = mix(self.seed ^ mix((stream as u64) << 40 ^ i as u64));
        (h >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Standard normal (Box–Muller on two streams).
    pub fn normal(&self, a: Stream, b: Stream, i: usize) -> f64 {
        let u1 = self.uniform(a, i).max(1e-300);
        let u2 = self.uniform(b, i);
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_are_uniform_and_normal() {
        let d = Draws::new(frame_seed(7, 3));
        let n = 20_000;
        let mean_u: f64 = (0..n).map(|i| d.uniform(Stream::Dropout, i)).sum::<f64>() / n as f64;
        assert!((mean_u - 0.5).abs() < 0.01, "{mean_u}");
        let xs: Vec<f64> = (0..n).map(|i| d.normal(Stream::NoiseA, Stream::NoiseB, i)).collect();
        let m = xs.iter().sum::<f64>() / n as f64;
        let v = xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n as f64;
        assert!(m.abs() < 0.03 && (v - 1.0).abs() < 0.04, "{m} {v}");
        assert_ne!(frame_seed(7, 3), frame_seed(7, 4));
        assert_ne!(frame_seed(7, 3), frame_seed(8, 3));
    }
}
