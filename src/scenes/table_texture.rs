//! The randomised table's surface texture: wood grain, speckled laminate or woven cloth, drawn
//! from a seed as a brightness pattern over the table's colour (its hue and saturation stay,
//! so colour segmentation still tells tools from table).
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// The texture the composer adds to a randomised scene (white until `paint` fills it).
pub const TABLE_TEXTURE: &str = "table_surface";
/// Texels per side; at 1 mm a texel the pattern repeats every 256 mm.
pub const TEXTURE_SIZE: usize = 256;
pub const TEXELS_PER_M: f32 = 1000.0;
/// Ranges drawn from (uniformly).
pub const CONTRAST: (f32, f32) = (0.1, 0.35);
pub const PERIOD_MM: (f32, f32) = (2.0, 12.0);


#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Pattern {
    /// Long streaks along one direction with fine cross variation.
    Grain,
    /// Isotropic blotches.
    Speckle,
    /// Two crossed sets of threads.
    Weave,
}

/// What was drawn for the table's surface.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TableTexture {
    pub pattern: Pattern,
    /// Largest darkening of the table's colour (0: flat).
    pub contrast: f32,
    /// Size of the pattern's features, millimetres.
    pub period_mm: f32,
    /// Direction of the grain in texel steps (x, y): whole steps, so that the pattern tiles.
    pub grain_direction: [i32; 2],
    /// Seed of the texel noise.
    pub noise_seed: u64,
}

impl TableTexture {
    pub fn draw(rng: &mut ChaCha8Rng) -> TableTexture {
        const GRAIN_DIRECTIONS: [(i32, i32); 8] = [(1, 0), (0, 1), (1, 1), (1, -1), (2, 1), (1, 2), (2, -1), (1, -2)];
        let pattern = [Pattern::Grain, Pattern::Speckle, Pattern::Weave][rng.gen_range(0..3)];
        TableTexture {
            pattern,
            contrast: rng.gen_range(CONTRAST.0..CONTRAST.1),
            period_mm: rng.gen_range(PERIOD_MM.0..PERIOD_MM.1),
            grain_direction: {
                let (a, b) = GRAIN_DIRECTIONS[rng.gen_range(0..GRAIN_DIRECTIONS.len())];
                [a, b]
            },
            noise_seed: rng.gen(),
        }
    }

    /// Brightness per texel, in (0, 1], row-major over `size` × `size` texels of 1 mm. The
    /// pattern wraps at the texture's edges (MuJoCo tiles it across the table).
    pub fn brightness(&self, size: usize) -> Vec<f32> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.noise_seed);
        let tau = std::f32::consts::TAU;
        // Lattice noise with a whole number of cells across the texture, so it tiles.
        let cells = |period: f32| ((size as f32 / period).round() as usize).clamp(1, size);
        let fine = Lattice::new(&mut rng, cells(self.period_mm), cells(self.period_mm));
        let coarse = Lattice::new(&mut rng, cells(4.0 * self.period_mm), cells(4.0 * self.period_mm));
        let streaks = Lattice::new(&mut rng, cells(self.period_mm / 2.0), cells(10.0 * self.period_mm));
        let [a, b] = self.grain_direction.map(|k| k as f32);
        let turns = (size as f32 / (2.0 * self.period_mm)).round().max(1.0);
        let mut out = Vec::with_capacity(size * size);
        for y in 0..size {
            for x in 0..size {
                let (u, v) = (x as f32 / size as f32, y as f32 / size as f32);
                let n = match self.pattern {
                    // Streaks: noise varying fast across the grain and slowly along it.
                    Pattern::Grain => {
                        // Whole-number combinations of u and v: the streaks tile too.
                        let (across, along) = (a * u + b * v, -b * u + a * v);
                        0.7 * streaks.at(across, along) + 0.3 * coarse.at(u, v)
                    }
                    Pattern::Speckle => 0.6 * fine.at(u, v) + 0.4 * coarse.at(u, v),
                    Pattern::Weave => {
                        let threads = (0.5 + 0.5 * (tau * turns * u).sin()) * (0.5 + 0.5 * (tau * turns * v).cos());
                        0.75 * threads + 0.25 * fine.at(u, v)
                    }
                };
                out.push(1.0 - self.contrast * n.clamp(0.0, 1.0));
            }
        }
        out
    }
}

/// Uniform random values on an `nx` × `ny` grid over the unit square, bilinearly interpolated
/// and wrapping at the edges.
struct Lattice {
    nx: usize,
    ny: usize,
    v: Vec<f32>,
}

impl Lattice {
    fn new(rng: &mut ChaCha8Rng, nx: usize, ny: usize) -> Lattice {
        Lattice { nx, ny, v: (0..nx * ny).map(|_| rng.gen_range(0.0..1.0)).collect() }
    }

    fn at(&self, u: f32, v: f32) -> f32 {
        let (x, y) = (u.rem_euclid(1.0) * self.nx as f32, v.rem_euclid(1.0) * self.ny as f32);
        let (x0, y0) = (x.floor() as usize % self.nx, y.floor() as usize % self.ny);
        let (x1, y1) = ((x0 + 1) % self.nx, (y0 + 1) % self.ny);
        let (fx, fy) = (x - x.floor(), y - y.floor());
        let g = |i: usize, j: usize| self.v[j * self.nx + i];
        let top = g(x0, y0) * (1.0 - fx) + g(x1, y0) * fx;
        let bottom = g(x0, y1) * (1.0 - fx) + g(x1, y1) * fx;
        top * (1.0 - fy) + bottom * fy
    }
}

/// Paint a drawn texture into the model's `TABLE_TEXTURE` and put it on material `mat`, tiled
/// at `TEXELS_PER_M`. A model without the texture (composed without `--randomise`) is left as is.
pub fn paint(model: &mut crate::mujoco::Model, mat: usize, t: &TableTexture) {
    let Ok(tex) = model.id(crate::mujoco::ObjKind::Texture, TABLE_TEXTURE) else { return };
    let (w, h, rgb) = model.tex_rgb_mut(tex);
    assert_eq!((w, h), (TEXTURE_SIZE, TEXTURE_SIZE), "{TABLE_TEXTURE} as composed");
    for (px, b) in rgb.chunks_exact_mut(3).zip(t.brightness(TEXTURE_SIZE)) {
        px.fill((255.0 * b).round() as u8);
    }
    let (texid, uniform, repeat) = model.mat_texture_mut();
    texid[mat] = tex as i32;
    uniform[mat] = 1;
    repeat[2 * mat..2 * mat + 2].fill(TEXELS_PER_M / TEXTURE_SIZE as f32);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_pattern_darkens_within_its_contrast_and_varies() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for pattern in [Pattern::Grain, Pattern::Speckle, Pattern::Weave] {
            let t = TableTexture { pattern, ..TableTexture::draw(&mut rng) };
            let b = t.brightness(64);
            let (lo, hi) = b.iter().fold((f32::MAX, f32::MIN), |(lo, hi), &x| (lo.min(x), hi.max(x)));
            assert!(lo >= 1.0 - t.contrast - 1e-6 && hi <= 1.0, "{pattern:?}: {lo}..{hi}");
            assert!(hi - lo > 0.3 * t.contrast, "{pattern:?} is nearly flat: {lo}..{hi} of contrast {}", t.contrast);
            assert_eq!(b, t.brightness(64), "seeded");
            // It tiles: the step across the wrap is no bigger than the largest step inside.
            let step = |i: usize, j: usize| (b[i] - b[j]).abs();
            let inside = (0..64).flat_map(|y| (0..63).map(move |x| (y, x))).map(|(y, x)| step(y * 64 + x, y * 64 + x + 1)).fold(0.0, f32::max);
            let wrap = (0..64).map(|y| step(y * 64 + 63, y * 64)).fold(0.0, f32::max);
            assert!(wrap <= inside * 1.5 + 1e-6, "{pattern:?}: seam {wrap} vs steps {inside}");
        }
    }
}
