//! Host-memory kernels for training on the CPU: the backward of the convolutions, and batch
//! normalisation with batch statistics, forward and backward.
//!
//! The convolutions' gradients come from column matrices (`host::Geom`) and the GEMM (`os::gemm`, on
//! slices: the gradients and inputs read in place, no copy into tensors and out).
//! For `y = conv(x, w) + b`, stride 1 with no more output than input channels (most layers),
//! the columns `G` of `∂y` for the adjoint conv give both `∂x = W̃ · G` and `∂W̃ = G · xᵀ`;
//! otherwise the columns `C` of `x` give `∂w = ∂y · Cᵀ` and `∂x = col2im(wᵀ · ∂y)`. Where the adjoint
//! conv is a shape the direct kernel takes (few channels, large images: GG-CNN2's), `∂x` is that
//! conv run forward on it, and the columns serve `∂w` alone, in cache-sized bands; where the
//! forward ran on the Winograd kernel, its input transform gives `∂w` too (`winograd::weight_grad`). A transposed
//! conv is differentiated through the conv its forward runs (sub-pixel, or flipped at stride 1).
//! Images run in parallel on the thread pool; within an image, bands of rows bound the column
//! matrix (`BAND_FLOATS`) while keeping the GEMMs' inner dimension long.

use burn::tensor::{Device, Tensor};
use rayon::prelude::*;

use super::host::{tensor, values, zeroed, Geom};
use crate::os::gemm::{matmul_f32_strided, Product};

/// Columns per band, at most (32 MiB): HGG-CNN's 25×25 layers take one band per image, GG-CNN2's
/// 300×300 ones two or three, and every band's GEMM still runs over thousands of pixels.
const BAND_FLOATS: usize = 1 << 23;
/// Columns per band, at most, when they feed only the weight gradient: 1 MiB, so a band is read
/// from cache right after it is written.
const DW_BAND_FLOATS: usize = 1 << 18;

fn device() -> Device {
    Device::flex()
}

impl Geom {
    /// The adjoint of [`Geom::fill_cols`] without its row of ones: adds the columns `cols`
    /// (`[rows − 1, (r1 − r0)·ow]`) of output rows `r0..r1` back onto the image `x [c, h, w]`.
    pub fn scatter_cols(&self, cols: &[f32], r0: usize, r1: usize, x: &mut [f32]) {
        let stride = self.stride;
        self.for_each_run(r0, r1, |col, dst, n| {
            let src = &cols[col..col + n];
            if stride == 1 {
                x[dst..dst + n].iter_mut().zip(src).for_each(|(d, v)| *d += *v);
            } else {
                x[dst..].iter_mut().step_by(stride).zip(src).for_each(|(d, v)| *d += *v);
            }
        });
    }

    /// Output rows per band: `BAND_FLOATS` of columns where they feed both gradients (the ∂x
    /// GEMM wants long rows), `DW_BAND_FLOATS` where they feed ∂w alone (its GEMM's inner
    /// dimension is the band, so a cache-resident band loses nothing).
    fn band(&self, need_x: bool) -> usize {
        let floats = if need_x { BAND_FLOATS } else { DW_BAND_FLOATS };
        (floats / (self.rows() * self.ow.max(1))).clamp(1, self.oh.max(1))
    }
}

/// Gradients of one convolution.
pub struct ConvGrads {
    /// `∂x` in `x`'s layout, when asked for.
    pub x: Option<Vec<f32>>,
    /// `∂w [co, ci, kh, kw]`.
    pub w: Vec<f32>,
    /// `∂b [co]`.
    pub b: Vec<f32>,
}

/// Backward of `y = conv(x, w) + b` (`x [n, ci, h, w]`, `w [co, ci, kh, kw]`, any stride,
/// padding and dilation) given `gy = ∂y [n, co, oh, ow]`.
#[allow(clippy::too_many_arguments)]
pub fn conv2d_backward(
    x: &[f32],
    dims: [usize; 4],
    w: &[f32],
    k: [usize; 2],
    stride: usize,
    pad: [(usize, usize); 2],
    dil: usize,
    gy: &[f32],
    co: usize,
    need_x: bool,
) -> ConvGrads {
    let g = Geom::new(dims, k, stride, pad, dil);
    let reach = [dil * (k[0] - 1), dil * (k[1] - 1)];
    let adjoint_pad = [(reach[0].checked_sub(pad[0].0), reach[0].checked_sub(pad[0].1)), (reach[1].checked_sub(pad[1].0), reach[1].checked_sub(pad[1].1))];
    let db = bias_grad(gy, co, g.oh * g.ow);
    let ci = dims[1];
    match adjoint_pad {
        [(Some(t), Some(b)), (Some(l), Some(r))]
            if stride == 1
                && need_x
                && k[0] == k[1]
                && (super::ops::takes_direct(co, ci, k[0], 1, dil, dims[2] * dims[3]) || super::winograd::takes(co, ci, k[0], 1, dil, dims[2] * dims[3])) =>
        {
            // ∂x is the adjoint conv run forward, on the direct kernel or the Winograd one (no
            // column matrix); ∂w from the Winograd transforms where the forward took them, else
            // from columns in cache-sized bands.
            let adjoint = [(t, b), (l, r)];
            let dx = input_grad_adjoint(gy, [dims[0], co, g.oh, g.ow], w, [co, ci, k[0], k[1]], adjoint, dil);
            let dw = if k[0] == 3 && super::winograd::takes(ci, co, 3, 1, dil, g.oh * g.ow) {
                super::winograd::weight_grad(x, dims, gy, co, pad)
            } else if co <= ci {
                conv2d_backward_adjoint(x, dims, w, k, adjoint, dil, gy, co, false).0
            } else {
                conv2d_backward_columns(x, dims, w, g, gy, co, false).0
            };
            ConvGrads { x: Some(dx), w: dw, b: db }
        }
        [(Some(t), Some(b)), (Some(l), Some(r))] if stride == 1 && co <= ci => {
            let (dw, dx) = conv2d_backward_adjoint(x, dims, w, k, [(t, b), (l, r)], dil, gy, co, need_x);
            ConvGrads { x: dx, w: dw, b: db }
        }
        _ => {
            let (dw, dx) = conv2d_backward_columns(x, dims, w, g, gy, co, need_x);
            ConvGrads { x: dx, w: dw, b: db }
        }
    }
}

/// `∂x` of a stride-1 convolution as the adjoint convolution `∂y ⊛ w̃`, `w̃[c, o, i, j] =
/// w[o, c, kh−1−i, kw−1−j]`, padding `dil·(k−1) − p` (`adjoint_pad`), on the Winograd kernel
/// where its shape takes it (HGG-CNN's dense layers, 72 → up to 1208 channels), else on the
/// direct one.
fn input_grad_adjoint(
    gy: &[f32],
    gy_dims: [usize; 4],
    w: &[f32],
    [co, ci, kh, kw]: [usize; 4],
    adjoint_pad: [(usize, usize); 2],
    dil: usize,
) -> Vec<f32> {
    let taps = kh * kw;
    let mut wt = vec![0.0f32; ci * co * taps];
    for o in 0..co {
        for c in 0..ci {
            for t in 0..taps {
                wt[(c * co + o) * taps + taps - 1 - t] = w[(o * ci + c) * taps + t];
            }
        }
    }
    let d = device();
    let (wt, zero) = (tensor(wt, [ci, co, kh, kw], &d), tensor(vec![0.0f32; ci], [ci], &d));
    let [n, _, h, w] = gy_dims;
    let (oh, ow) = ((h + adjoint_pad[0].0 + adjoint_pad[0].1 + 1).saturating_sub(kh), (w + adjoint_pad[1].0 + adjoint_pad[1].1 + 1).saturating_sub(kw));
    if kh == kw && super::winograd::takes(co, ci, kh, 1, dil, oh * ow) {
        // On slices: no copy of ∂y into a tensor and out again.
        let mut dx = zeroed(n * ci * oh * ow);
        super::winograd::conv2d_into(gy, gy_dims, &super::winograd::Weights::new(wt, zero), adjoint_pad, false, &mut dx, ci * oh * ow);
        dx
    } else {
        to_vec(super::direct::conv2d_direct(tensor(gy.to_vec(), gy_dims, &d), wt, zero, adjoint_pad, dil, false))
    }
}

/// `∂b[o] = Σ gy[·, o, ·, ·]`: each plane summed on the pool (in lanes, which vectorise), the
/// planes added in image order, so the sum does not depend on the number of threads.
fn bias_grad(gy: &[f32], co: usize, plane: usize) -> Vec<f32> {
    let sums: Vec<f64> = gy.par_chunks_exact(plane.max(1)).map(|p| lane_sum(p, |v| v)).collect();
    let mut db = vec![0.0f64; co];
    for (bo, s) in sums.into_iter().enumerate() {
        db[bo % co] += s;
    }
    db.into_iter().map(|v| v as f32).collect()
}

/// Stride 1 with no more output than input channels: the columns `G` of `∂y` for the adjoint
/// conv (kernel flipped, padding `dil·(k−1) − p`, one row per (flipped tap, output channel))
/// give both gradients, `∂x = W̃ · G` and `∂W̃ = G · xᵀ`, and are `co/ci` the size of `x`'s columns.
#[allow(clippy::too_many_arguments)]
fn conv2d_backward_adjoint(
    x: &[f32],
    dims: [usize; 4],
    w: &[f32],
    k: [usize; 2],
    adjoint_pad: [(usize, usize); 2],
    dil: usize,
    gy: &[f32],
    co: usize,
    need_x: bool,
) -> (Vec<f32>, Option<Vec<f32>>) {
    let [n, ci, h, wd] = dims;
    let reach = [dil * (k[0] - 1), dil * (k[1] - 1)];
    let (oh, ow) = (h + reach[0] - adjoint_pad[0].0 - adjoint_pad[0].1, wd + reach[1] - adjoint_pad[1].0 - adjoint_pad[1].1);
    let ga = Geom::new([n, co, oh, ow], k, 1, adjoint_pad, dil);
    debug_assert_eq!([ga.oh, ga.ow], [h, wd]);
    let taps = k[0] * k[1];
    let kr = taps * co;
    // Row (flipped tap t', o) of G meets w[o, ·, tap taps−1−t'].
    let flipped = |t: usize| taps - 1 - t;
    let wa: Option<Vec<f32>> = need_x.then(|| {
        let mut v = vec![0.0f32; ci * kr];
        for c in 0..ci {
            for t in 0..taps {
                for o in 0..co {
                    v[c * kr + t * co + o] = w[(o * ci + c) * taps + flipped(t)];
                }
            }
        }
        v
    });
    let (img, out) = (ci * h * wd, co * oh * ow);
    let band = ga.band(need_x);
    let (dwa, dx) = per_image(n, img, kr * ci, need_x, |b, mut dx| {
        let xb = &x[b * img..][..img];
        let gb = &gy[b * out..][..out];
        let mut dwa = vec![0.0f32; kr * ci];
        for r0 in (0..h).step_by(band) {
            let r1 = (r0 + band).min(h);
            let len = (r1 - r0) * wd;
            let mut cols = vec![0.0f32; ga.rows() * len];
            ga.fill_cols(gb, r0, r1, &mut cols);
            let cols = &cols[..kr * len];
            if let (Some(dx), Some(wa)) = (dx.as_deref_mut(), wa.as_deref()) {
                // Straight into ∂x's rows r0..r1, channel `c`'s at `c·h·w + r0·w`.
                let p = Product { m: ci, n: len, k: kr, lhs_rs: kr, rhs_rs: len, out_rs: h * wd, rhs_transposed: false, accumulate: false, threaded: false };
                matmul_f32_strided(p, wa, cols, &mut dx[r0 * wd..]);
            }
            // ∂W̃ += G · xᵀ, x's rows r0..r1 read in place and transposed.
            let p = Product { m: kr, n: ci, k: len, lhs_rs: len, rhs_rs: h * wd, out_rs: ci, rhs_transposed: true, accumulate: true, threaded: false };
            matmul_f32_strided(p, cols, &xb[r0 * wd..], &mut dwa);
        }
        dwa
    });
    let mut dw = vec![0.0f32; co * ci * taps];
    for o in 0..co {
        for c in 0..ci {
            for t in 0..taps {
                dw[(o * ci + c) * taps + flipped(t)] = dwa[(t * co + o) * ci + c];
            }
        }
    }
    (dw, dx)
}

/// Any stride: the columns `C` of `x` (as the forward packs them), `∂wm = ∂y · Cᵀ` and
/// `∂x = col2im(wmᵀ · ∂y)`.
fn conv2d_backward_columns(
    x: &[f32],
    dims: [usize; 4],
    w: &[f32],
    g: Geom,
    gy: &[f32],
    co: usize,
    need_x: bool,
) -> (Vec<f32>, Option<Vec<f32>>) {
    let [n, ci, h, wd] = dims;
    let (rows, taps) = (g.rows(), g.k[0] * g.k[1]);
    let plane = g.oh * g.ow;
    let (img, out) = (ci * h * wd, co * plane);
    // wmᵀ without its bias row, [taps·ci, co] in (tap, channel) order.
    let wmt: Option<Vec<f32>> = need_x.then(|| {
        let mut v = vec![0.0f32; co * taps * ci];
        for o in 0..co {
            for c in 0..ci {
                for t in 0..taps {
                    v[(t * ci + c) * co + o] = w[(o * ci + c) * taps + t];
                }
            }
        }
        v
    });
    let band = g.band(need_x);
    let (dwm, dx) = per_image(n, img, co * (rows - 1), need_x, |b, mut dx| {
        let xb = &x[b * img..][..img];
        let gb = &gy[b * out..][..out];
        let mut dwm = vec![0.0f32; co * (rows - 1)];
        // Overwritten by every band's product, so allocated once.
        let mut dcols = if need_x { vec![0.0f32; (rows - 1) * band.min(g.oh) * g.ow] } else { Vec::new() };
        for r0 in (0..g.oh).step_by(band) {
            let r1 = (r0 + band).min(g.oh);
            let len = (r1 - r0) * g.ow;
            let mut cols = vec![0.0f32; rows * len];
            g.fill_cols(xb, r0, r1, &mut cols);
            // ∂y's rows r0..r1, `[co, len]` read in place: channel `o`'s at `o·plane + r0·ow`.
            let gband = &gb[r0 * g.ow..];
            if let (Some(dx), Some(wmt)) = (dx.as_deref_mut(), wmt.as_deref()) {
                let dcols = &mut dcols[..(rows - 1) * len];
                let p = Product { m: (rows - 1), n: len, k: co, lhs_rs: co, rhs_rs: plane, out_rs: len, rhs_transposed: false, accumulate: false, threaded: false };
                matmul_f32_strided(p, wmt, gband, dcols);
                g.scatter_cols(dcols, r0, r1, dx);
            }
            // ∂W̃ += ∂y_band · colsᵀ (the columns without their row of ones, read transposed).
            let p = Product { m: co, n: rows - 1, k: len, lhs_rs: plane, rhs_rs: len, out_rs: rows - 1, rhs_transposed: true, accumulate: true, threaded: false };
            matmul_f32_strided(p, gband, &cols[..(rows - 1) * len], &mut dwm);
        }
        dwm
    });
    let mut dw = vec![0.0f32; co * ci * taps];
    for o in 0..co {
        for c in 0..ci {
            for t in 0..taps {
                dw[(o * ci + c) * taps + t] = dwm[o * (rows - 1) + t * ci + c];
            }
        }
    }
    (dw, dx)
}

/// Runs `job(image, ∂x of that image)` for every image on the thread pool, each writing its input
/// gradient (when asked for, zeroed) in place and returning its part of the weight gradient
/// (`wlen` long); the parts are summed in image order, so the result does not depend on the
/// number of threads.
fn per_image(
    n: usize,
    img: usize,
    wlen: usize,
    need_x: bool,
    job: impl Fn(usize, Option<&mut [f32]>) -> Vec<f32> + Sync,
) -> (Vec<f32>, Option<Vec<f32>>) {
    let mut dx = need_x.then(|| zeroed(n * img));
    let parts: Vec<Vec<f32>> = match dx.as_mut() {
        Some(dx) => dx.par_chunks_mut(img).enumerate().map(|(b, d)| job(b, Some(d))).collect(),
        None => (0..n).into_par_iter().map(|b| job(b, None)).collect(),
    };
    let mut dw = vec![0.0f32; wlen];
    for part in parts {
        dw.iter_mut().zip(part).for_each(|(a, v)| *a += v);
    }
    (dw, dx)
}

/// Gradients of `y = conv_transpose(x, w) + b` (`x [n, ci, h, w]`, `w [ci, co, k, k]`, stride
/// `s`, padding `p`, output padding `op`) given `gy = ∂y [n, co, oh, ow]`: the backward of the
/// conv the forward runs — for `s > 1` the sub-pixel conv (`ops::subpixel_index`) on the
/// un-shuffled `∂y`, for `s = 1` the conv with the kernel flipped — with the weight gradient
/// mapped back onto `w`'s entries.
#[allow(clippy::too_many_arguments)]
pub fn conv_transpose2d_backward(
    x: &[f32],
    dims: [usize; 4],
    w: &[f32],
    co: usize,
    k: usize,
    [s, p, op]: [usize; 3],
    gy: &[f32],
    [oh, ow]: [usize; 2],
    need_x: bool,
) -> ConvGrads {
    let [n, ci, h, wd] = dims;
    if s == 1 {
        let flip = |i: usize, o: usize, a: usize, b: usize| ((i * co + o) * k + k - 1 - a) * k + k - 1 - b;
        let mut wc = vec![0.0f32; co * ci * k * k];
        for (j, v) in wc.iter_mut().enumerate() {
            let (o, i, a, b) = (j / (ci * k * k), j / (k * k) % ci, j / k % k, j % k);
            *v = w[flip(i, o, a, b)];
        }
        let pads = [(k - 1 - p, k - 1 - p + op); 2];
        let g = conv2d_backward(x, dims, &wc, [k, k], 1, pads, 1, gy, co, need_x);
        let mut dw = vec![0.0f32; ci * co * k * k];
        for (j, v) in g.w.iter().enumerate() {
            let (o, i, a, b) = (j / (ci * k * k), j / (k * k) % ci, j / k % k, j % k);
            dw[flip(i, o, a, b)] = *v;
        }
        return ConvGrads { x: g.x, w: dw, b: g.b };
    }
    let t = k.div_ceil(s);
    let (qh, qw) = ((oh + p).div_ceil(s), (ow + p).div_ceil(s));
    let (zh, zw) = (qh.max(h), qw.max(wd));
    let pads = [(t - 1, qh.saturating_sub(h)), (t - 1, qw.saturating_sub(wd))];
    let cz = co * s * s;
    // ∂z: the adjoint of the pixel shuffle and its crop.
    let mut gz = zeroed(n * cz * zh * zw);
    gz.par_chunks_exact_mut(zh * zw).enumerate().for_each(|(bz, plane)| {
        let (b, c) = (bz / cz, bz % cz);
        let (o, rh, rw) = (c / (s * s), c / s % s, c % s);
        let src = &gy[(b * co + o) * oh * ow..][..oh * ow];
        // Columns qc with 0 <= qc·s + rw − p < ow.
        let (q_lo, q_hi) = (p.saturating_sub(rw).div_ceil(s), (ow + p).saturating_sub(rw).div_ceil(s).min(zw));
        if q_lo >= q_hi {
            return;
        }
        for q in 0..zh {
            let r = (q * s + rh) as isize - p as isize;
            if r < 0 || r >= oh as isize {
                continue;
            }
            let srow = &src[r as usize * ow..][..ow];
            let dst = &mut plane[q * zw + q_lo..q * zw + q_hi];
            for (d, v) in dst.iter_mut().zip(srow[q_lo * s + rw - p..].iter().step_by(s)) {
                *d = *v;
            }
        }
    });
    let idx = super::ops::subpixel_index(ci, co, k, s, t);
    let zero = ci * co * k * k;
    let wk: Vec<f32> = idx.iter().map(|&i| if (i as usize) < zero { w[i as usize] } else { 0.0 }).collect();
    let g = conv2d_backward(x, dims, &wk, [t, t], 1, pads, 1, &gz, cz, need_x);
    let mut dw = vec![0.0f32; zero];
    for (&i, v) in idx.iter().zip(&g.w) {
        if (i as usize) < zero {
            dw[i as usize] += *v;
        }
    }
    let db = g.b.chunks_exact(s * s).map(|c| c.iter().sum()).collect();
    ConvGrads { x: g.x, w: dw, b: db }
}

/// `gy · [y > 0]`: the gradient through a ReLU whose output was `y`, in one parallel pass.
pub fn relu_masked(gy: &[f32], y: &[f32]) -> Vec<f32> {
    let mut out = zeroed(gy.len());
    out.par_chunks_mut(1 << 16).zip(gy.par_chunks(1 << 16).zip(y.par_chunks(1 << 16))).for_each(|(o, (g, y))| {
        // A select rather than a conditional store, so that it vectorises.
        o.iter_mut().zip(g.iter().zip(y)).for_each(|(o, (g, v))| *o = if *v <= 0.0 { 0.0 } else { *g });
    });
    out
}

/// The values of a tensor as a `Vec` (no copy when contiguous and unshared).
pub fn to_vec<const D: usize>(t: Tensor<D>) -> Vec<f32> {
    values(t).try_into_vec::<f32>().unwrap_or_else(|_| panic!("the nets compute in f32"))
}

/// Batch statistics of `x [n, c, h, w]` per channel, as `BatchNorm` in training computes them.
#[derive(Clone, Debug)]
pub struct BatchStats {
    pub mean: Vec<f32>,
    /// Biased (divided by the sample count), the variance Burn's running statistics take.
    pub var: Vec<f32>,
    pub inv_std: Vec<f32>,
}

/// `y = (x − mean)·inv_std·γ + β` with the batch's statistics, then ReLU on request.
pub fn batch_norm_train(x: &[f32], dims: [usize; 4], gamma: &[f32], beta: &[f32], eps: f64, relu: bool) -> (Vec<f32>, BatchStats) {
    let [n, c, h, w] = dims;
    let plane = h * w;
    let count = (n * plane) as f64;
    let stats: Vec<(f32, f32)> = (0..c)
        .into_par_iter()
        .map(|ch| {
            let planes = || (0..n).map(|b| &x[(b * c + ch) * plane..][..plane]);
            let mean = planes().map(|p| lane_sum(p, |v| v)).sum::<f64>() / count;
            let m = mean as f32;
            let var = planes().map(|p| lane_sum(p, |v| (v - m) * (v - m))).sum::<f64>() / count;
            (m, var as f32)
        })
        .collect();
    let mean: Vec<f32> = stats.iter().map(|s| s.0).collect();
    let var: Vec<f32> = stats.iter().map(|s| s.1).collect();
    let inv_std: Vec<f32> = var.iter().map(|&v| (1.0 / (v as f64 + eps).sqrt()) as f32).collect();
    let mut y = zeroed(x.len());
    y.par_chunks_mut(plane).zip(x.par_chunks(plane)).enumerate().for_each(|(bc, (yp, xp))| {
        let ch = bc % c;
        let (scale, shift) = (inv_std[ch] * gamma[ch], beta[ch] - mean[ch] * inv_std[ch] * gamma[ch]);
        for (o, &v) in yp.iter_mut().zip(xp) {
            let t = v * scale + shift;
            *o = if relu { t.max(0.0) } else { t };
        }
    });
    (y, BatchStats { mean, var, inv_std })
}

/// `Σ f(v)` in f64, in eight independent lanes, which the compiler vectorises (a single running
/// sum it may not reorder).
fn lane_sum(v: &[f32], f: impl Fn(f32) -> f32) -> f64 {
    let mut acc = [0.0f64; 8];
    let chunks = v.chunks_exact(8);
    let tail: f64 = chunks.remainder().iter().map(|&x| f(x) as f64).sum();
    for c in chunks {
        for (a, &x) in acc.iter_mut().zip(c) {
            *a += f(x) as f64;
        }
    }
    acc.iter().sum::<f64>() + tail
}

/// `Σ f(a, b)` over two slices, as [`lane_sum`].
fn lane_dot(a: &[f32], b: &[f32], f: impl Fn(f32, f32) -> f32) -> f64 {
    let mut acc = [0.0f64; 8];
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let tail: f64 = ca.remainder().iter().zip(cb.remainder()).map(|(&x, &y)| f(x, y) as f64).sum();
    for (x, y) in ca.zip(cb) {
        for i in 0..8 {
            acc[i] += f(x[i], y[i]) as f64;
        }
    }
    acc.iter().sum::<f64>() + tail
}

/// Gradients of [`batch_norm_train`] (before its ReLU: mask `gy` first) with respect to `x`,
/// `γ` and `β`.
pub fn batch_norm_train_backward(
    x: &[f32],
    dims: [usize; 4],
    gamma: &[f32],
    stats: &BatchStats,
    gy: &[f32],
) -> (Vec<f32>, Vec<f32>, Vec<f32>) {
    let [n, c, h, w] = dims;
    let plane = h * w;
    let count = (n * plane) as f64;
    let sums: Vec<(f64, f64)> = (0..c)
        .into_par_iter()
        .map(|ch| {
            let (m, s) = (stats.mean[ch], stats.inv_std[ch]);
            (0..n).fold((0.0, 0.0), |(sg, sgx), b| {
                let (xp, gp) = (&x[(b * c + ch) * plane..][..plane], &gy[(b * c + ch) * plane..][..plane]);
                (sg + lane_sum(gp, |g| g), sgx + lane_dot(xp, gp, |v, g| g * (v - m)) * s as f64)
            })
        })
        .collect();
    let dbeta: Vec<f32> = sums.iter().map(|s| s.0 as f32).collect();
    let dgamma: Vec<f32> = sums.iter().map(|s| s.1 as f32).collect();
    let mut dx = zeroed(x.len());
    dx.par_chunks_mut(plane).enumerate().for_each(|(bc, dp)| {
        let ch = bc % c;
        let (m, s, gm) = (stats.mean[ch], stats.inv_std[ch], gamma[ch]);
        let (mg, mgx) = ((sums[ch].0 / count) as f32, (sums[ch].1 / count) as f32);
        let (xp, gp) = (&x[bc * plane..][..plane], &gy[bc * plane..][..plane]);
        for ((d, &v), &g) in dp.iter_mut().zip(xp).zip(gp) {
            *d = gm * s * (g - mg - (v - m) * s * mgx);
        }
    });
    (dx, dgamma, dbeta)
}
