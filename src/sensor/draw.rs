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
    Noise = 4,
    Flying = 5,
    Rgb = 6,
    Exposure = 7,
}

impl Draws {
    pub fn new(frame_seed: u64) -> Draws {
        Draws { seed: frame_seed }
    }

    /// The draws of one stream.
    pub fn stream(&self, stream: Stream) -> StreamDraws {
        StreamDraws { key: mix(self.seed ^ (stream as u64) << 56) }
    }
}

/// One stream's draws, indexed by pixel (or block): one hash each.
#[derive(Debug, Clone, Copy)]
pub struct StreamDraws {
    key: u64,
}

impl StreamDraws {
    fn hash(&self, i: usize) -> u64 {
        mix(self.key ^ (i as u64).wrapping_mul(0xd6e8_feb8_6659_fd93))
    }

    /// Uniform in [0, 1).
    pub fn uniform(&self, i: usize) -> f64 {
        (self.hash(i) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Approximately standard normal: the sum of four 16-bit uniforms from one hash, scaled
    /// to unit variance (Irwin–Hall; bounded at ±3.46σ, which sensor noise can spare).
    pub fn normal(&self, i: usize) -> f64 {
        let h = self.hash(i);
        let sum = (h & 0xffff) + (h >> 16 & 0xffff) + (h >> 32 & 0xffff) + (h >> 48);
        // Each lane is uniform on [0, 65535]: mean 32767.5, variance (65536² − 1) / 12.
        (sum as f64 - 4.0 * 32767.5) * (3.0f64.sqrt() / 65536.0)
    }
}

/// A standard normal draw from a seeded generator (Box–Muller).
pub fn gaussian<R: rand::Rng>(rng: &mut R) -> f32 {
    let u1: f32 = rng.gen_range(f32::EPSILON..1.0);
    let u2: f32 = rng.gen();
    (-2.0 * u1.ln()).sqrt() * (std::f32::consts::TAU * u2).cos()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_are_uniform_and_normal() {
        let d = Draws::new(frame_seed(7, 3));
        let n = 20_000;
        let mean_u: f64 = (0..n).map(|i| d.stream(Stream::Dropout).uniform(i)).sum::<f64>() / n as f64;
        assert!((mean_u - 0.5).abs() < 0.01, "{mean_u}");
        let xs: Vec<f64> = (0..n).map(|i| d.stream(Stream::Noise).normal(i)).collect();
        let m = xs.iter().sum::<f64>() / n as f64;
        let v = xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n as f64;
        assert!(m.abs() < 0.03 && (v - 1.0).abs() < 0.04, "{m} {v}");
        assert_ne!(frame_seed(7, 3), frame_seed(7, 4));
        assert_ne!(frame_seed(7, 3), frame_seed(8, 3));
    }
}
