//! Test-time augmentation: a net's raw maps averaged over views of the image under the square's
//! symmetries (row and column flips, transposition), and over several nets' weights.
//!
//! A view's maps are brought back to the image's frame before they are averaged: each pixel goes
//! back to where it came from, and the angle maps change with the mirror. In Cornell's convention
//! (`dataset::rect`: the closing axis is (−sin φ, cos φ) in (row, col)), a row or column flip
//! mirrors φ to −φ, which negates sin 2φ, and a transposition mirrors it about the diagonal,
//! φ to ±90° − φ, which negates cos 2φ. Quality and width do not change.
use serde::{Deserialize, Serialize};

/// Which views of each image a prediction averages.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Views {
    /// The image as it is.
    #[default]
    One,
    /// The image and its row, column and double flips (4 views).
    Flips,
    /// The square's 8 symmetries: the flips, each also transposed (8 views).
    Dihedral,
}

/// One symmetry of the square: flip rows and/or columns, then transpose.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct View {
    pub flip_rows: bool,
    pub flip_cols: bool,
    pub transpose: bool,
}

impl Views {
    pub fn views(self) -> Vec<View> {
        let flips = [(false, false), (true, false), (false, true), (true, true)];
        let transposes: &[bool] = match self {
            Views::One => return vec![View { flip_rows: false, flip_cols: false, transpose: false }],
            Views::Flips => &[false],
            Views::Dihedral => &[false, true],
        };
        transposes
            .iter()
            .flat_map(|&transpose| flips.iter().map(move |&(flip_rows, flip_cols)| View { flip_rows, flip_cols, transpose }))
            .collect()
    }

    /// Its name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Views::One => "one",
            Views::Flips => "flips",
            Views::Dihedral => "dihedral",
        }
    }

    pub fn count(self) -> usize {
        self.views().len()
    }

    /// The image as it is (for `skip_serializing_if`: results without test-time views read as
    /// before).
    pub fn is_one(&self) -> bool {
        *self == Views::One
    }
}

impl View {
    /// The image pixel (row-major index) that this view shows at (row, col).
    fn source(self, side: usize, row: usize, col: usize) -> usize {
        let (r, c) = if self.transpose { (col, row) } else { (row, col) };
        let r = if self.flip_rows { side - 1 - r } else { r };
        let c = if self.flip_cols { side - 1 - c } else { c };
        r * side + c
    }

    /// Signs the view puts on cos 2φ and sin 2φ (each its own inverse).
    fn angle_signs(self) -> (f32, f32) {
        let cos = if self.transpose { -1.0 } else { 1.0 };
        let sin = if self.flip_rows != self.flip_cols { -1.0 } else { 1.0 };
        (cos, sin)
    }

    /// Planes `[c, side, side]` as this view sees them.
    pub fn apply(self, planes: &[f32], side: usize) -> Vec<f32> {
        let n = side * side;
        let mut out = vec![0.0; planes.len()];
        for (src, dst) in planes.chunks_exact(n).zip(out.chunks_exact_mut(n)) {
            for r in 0..side {
                for c in 0..side {
                    dst[r * side + c] = src[self.source(side, r, c)];
                }
            }
        }
        out
    }

    /// Adds raw maps `[4, side, side]` predicted on this view, brought back to the image's frame,
    /// to `sum`.
    pub fn add_back(self, maps: &[f32], side: usize, sum: &mut [f32]) {
        let n = side * side;
        let (cos, sin) = self.angle_signs();
        for (ch, sign) in [1.0, cos, sin, 1.0].into_iter().enumerate() {
            let (src, dst) = (&maps[ch * n..(ch + 1) * n], &mut sum[ch * n..(ch + 1) * n]);
            for r in 0..side {
                for c in 0..side {
                    dst[self.source(side, r, c)] += sign * src[r * side + c];
                }
            }
        }
    }
}

/// Raw maps `[n, 4, side, side]` of `n` images `[n, channels, side, side]`: every one of `nets`
/// nets on every view of each image, each output brought back to the image's frame, averaged.
/// `forward(net, batch, k)` runs net `net` on a batch of `k` images and returns its raw maps.
pub fn averaged_maps(
    x: Vec<f32>,
    n: usize,
    channels: usize,
    side: usize,
    views: Views,
    nets: usize,
    mut forward: impl FnMut(usize, Vec<f32>, usize) -> Vec<f32>,
) -> Vec<f32> {
    let (plane, image) = (side * side, channels * side * side);
    let views = views.views();
    if views.len() == 1 && nets == 1 {
        // The control step's usual case: the images go to the net as they are, uncopied.
        return forward(0, x, n);
    }
    let batch: Vec<f32> = x.chunks_exact(image).flat_map(|img| views.iter().flat_map(move |v| v.apply(img, side))).collect();
    let mut sum = vec![0.0f32; n * 4 * plane];
    for net in 0..nets {
        let y = forward(net, batch.clone(), n * views.len());
        for (i, out) in sum.chunks_exact_mut(4 * plane).enumerate() {
            for (k, v) in views.iter().enumerate() {
                let at = (i * views.len() + k) * 4 * plane;
                v.add_back(&y[at..at + 4 * plane], side, out);
            }
        }
    }
    let scale = 1.0 / (nets * views.len()) as f32;
    sum.iter_mut().for_each(|v| *v *= scale);
    sum
}

#[cfg(test)]
mod tests {
    use super::{averaged_maps, Views};

    /// A net that is exactly equivariant under the square's symmetries: quality is the image,
    /// the closing axis runs along the image's gradient (central differences), the width is the
    /// image again. Averaging its views must give its single-view maps back.
    fn gradient_net(x: &[f32], side: usize) -> Vec<f32> {
        let at = |r: isize, c: isize| {
            let (r, c) = (r.clamp(0, side as isize - 1) as usize, c.clamp(0, side as isize - 1) as usize);
            x[r * side + c]
        };
        let n = side * side;
        let mut y = vec![0.0; 4 * n];
        for r in 0..side as isize {
            for c in 0..side as isize {
                let (gr, gc) = (at(r + 1, c) - at(r - 1, c), at(r, c + 1) - at(r, c - 1));
                let norm = (gr * gr + gc * gc).max(1e-12);
                let i = r as usize * side + c as usize;
                // φ = atan2(−gr, gc): cos 2φ = (gc² − gr²)/|g|², sin 2φ = −2·gr·gc/|g|².
                y[i] = x[i];
                y[n + i] = (gc * gc - gr * gr) / norm;
                y[2 * n + i] = -2.0 * gr * gc / norm;
                y[3 * n + i] = x[i];
            }
        }
        y
    }

    fn run(x: &[f32], side: usize, views: Views) -> Vec<f32> {
        averaged_maps(x.to_vec(), 1, 1, side, views, 1, |_, batch, k| {
            batch.chunks_exact(side * side).take(k).flat_map(|img| gradient_net(img, side)).collect()
        })
    }

    #[test]
    fn an_equivariant_net_gives_the_same_maps_from_every_view() {
        let side = 7;
        // An asymmetric image, so every view differs and a wrong sign shows.
        let x: Vec<f32> = (0..side * side).map(|i| ((i * i * 7 + 3 * i) % 23) as f32 / 23.0).collect();
        let one = run(&x, side, Views::One);
        for views in [Views::Flips, Views::Dihedral] {
            let avg = run(&x, side, views);
            for (a, b) in one.iter().zip(&avg) {
                assert!((a - b).abs() < 1e-5, "{views:?}: {a} against {b}");
            }
        }
    }

    #[test]
    fn views_are_distinct_symmetries() {
        let side = 5;
        let x: Vec<f32> = (0..side * side).map(|i| i as f32).collect();
        let seen: std::collections::BTreeSet<Vec<i64>> =
            Views::Dihedral.views().iter().map(|v| v.apply(&x, side).iter().map(|&p| p as i64).collect()).collect();
        assert_eq!(seen.len(), 8);
        assert_eq!(Views::Flips.count(), 4);
        assert_eq!(Views::One.count(), 1);
    }

    #[test]
    fn several_nets_are_averaged() {
        let side = 3;
        let x = vec![0.0; side * side];
        let y = averaged_maps(x, 1, 1, side, Views::One, 2, |net, _, _| vec![net as f32 * 2.0; 4 * side * side]);
        assert!(y.iter().all(|&v| (v - 1.0).abs() < 1e-6));
    }
}
