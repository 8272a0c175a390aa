//! Host-memory kernels for inference on the CPU backend: the data movement around the GEMMs
//! (column packing, shifted-window sums, pixel shuffle, bias and ReLU), each done in one pass
//! over a plain slice instead of a chain of Burn ops that each allocate and make a strided
//! pass. The GEMMs stay the backend's matmul.
//!
//! Flex tensors move to and from host memory without a copy when they are contiguous and not
//! shared (`into_data` / `from_data` hand the buffer over). These kernels run only where
//! [`enabled`] says so: `Kernels::Fast`, on the non-autodiff Flex device; CPU training runs them
//! as the forward of its custom autodiff ops (`trainable.rs`). wgpu keeps the Burn-op formulations
//! in `ops.rs`, and the tests compare them all (`tests/nets_ops.rs`, `tests/nets_fastpath.rs`).

use std::sync::Arc;

use burn::tensor::{Device, Tensor, TensorData};
use rayon::prelude::*;

use crate::os::gemm::Product;

/// Whether tensors on `device` take the host kernels in the forward pass under way.
pub fn enabled(device: &Device) -> bool {
    super::kernels::Kernels::active() == super::kernels::Kernels::Fast && !device.is_autodiff() && *device == Device::flex()
}

/// The tensor's values, row-major (no copy when the tensor is contiguous and unshared).
pub(super) fn values<const D: usize>(t: Tensor<D>) -> TensorData {
    t.into_data()
}

/// A tensor's values to read, in place where the tensor is contiguous, even while it is shared:
/// a training op keeps its input for the backward pass, so [`values`] would copy it.
pub(super) enum Read {
    InPlace(burn::backend::flex::FlexTensor),
    Copied(TensorData),
}

impl Read {
    pub fn of<const D: usize>(t: Tensor<D>) -> Read {
        let p = t.try_into_primitive::<burn::backend::Flex>().expect("the host kernels run on Flex tensors");
        if p.as_slice::<f32>().is_some() {
            Read::InPlace(p)
        } else {
            Read::Copied(p.into_data())
        }
    }

    pub fn slice(&self) -> &[f32] {
        match self {
            Read::InPlace(p) => p.as_slice::<f32>().expect("checked contiguous f32 in `of`"),
            Read::Copied(d) => slice(d),
        }
    }
}

pub(super) fn slice(d: &TensorData) -> &[f32] {
    d.as_slice::<f32>().expect("the nets compute in f32")
}

/// A zeroed buffer of `len` floats, zeroed on the thread pool when it is large. Freed memory
/// stays mapped while training (`os::allocator::keep_freed_memory`), so a large `vec![0.0; len]`
/// is a memset on the calling thread, which the other threads wait on: 6.5 % of a GG-CNN
/// training step's CPU time on the main thread, against 2 % on the other.
pub(super) fn zeroed(len: usize) -> Vec<f32> {
    if len < 1 << 18 {
        return vec![0.0f32; len];
    }
    (0..len).into_par_iter().map(|_| 0.0f32).collect()
}

pub(super) fn tensor<const D: usize>(v: Vec<f32>, shape: [usize; D], device: &Device) -> Tensor<D> {
    Tensor::from_data(TensorData::new(v, shape), device)
}

/// The geometry of one convolution: input `c`×`h`×`w`, kernel, stride, padding, dilation.
#[derive(Clone, Copy, Debug)]
pub(super) struct Geom {
    pub c: usize,
    pub h: usize,
    pub w: usize,
    pub k: [usize; 2],
    pub stride: usize,
    pub pad: [(usize, usize); 2],
    pub dil: usize,
    pub oh: usize,
    pub ow: usize,
}

impl Geom {
    pub fn new(dims: [usize; 4], k: [usize; 2], stride: usize, pad: [(usize, usize); 2], dil: usize) -> Self {
        let [_, c, h, w] = dims;
        let oh = (h + pad[0].0 + pad[0].1 - dil * (k[0] - 1) - 1) / stride + 1;
        let ow = (w + pad[1].0 + pad[1].1 - dil * (k[1] - 1) - 1) / stride + 1;
        Self { c, h, w, k, stride, pad, dil, oh, ow }
    }

    /// Column-matrix rows: one per (tap, channel), plus the row of ones.
    pub fn rows(&self) -> usize {
        self.k[0] * self.k[1] * self.c + 1
    }

    /// Every run of the columns of output rows `r0..r1` (`[rows, (r1 − r0)·ow]`) that reads inside
    /// one image `x [c, h, w]`: `f(col, src, n)` says that columns `col..col + n` (flat) read
    /// `x[src + t·stride]` for `t < n`. Everything else reads padding.
    pub fn for_each_run(&self, r0: usize, r1: usize, mut f: impl FnMut(usize, usize, usize)) {
        let Geom { c, h, w, k: [kh, kw], stride, pad, dil, ow, .. } = *self;
        let len = (r1 - r0) * ow;
        for i in 0..kh {
            for j in 0..kw {
                // Output columns whose source column lies inside the image.
                let off = (j * dil) as isize - pad[1].0 as isize;
                let c_lo = if off >= 0 { 0 } else { ((-off) as usize).div_ceil(stride) };
                let c_hi = if w as isize > off { ((w as isize - off) as usize).div_ceil(stride).min(ow) } else { 0 };
                if c_lo >= c_hi {
                    continue;
                }
                let s0 = ((c_lo * stride) as isize + off) as usize;
                for ch in 0..c {
                    let row = ((i * kw + j) * c + ch) * len;
                    for r in r0..r1 {
                        let sr = (r * stride + i * dil) as isize - pad[0].0 as isize;
                        if sr >= 0 && sr < h as isize {
                            f(row + (r - r0) * ow + c_lo, ch * h * w + sr as usize * w + s0, c_hi - c_lo);
                        }
                    }
                }
            }
        }
    }

    /// Fills `cols` (`[rows, (r1 − r0)·ow]`, zeroed) with the columns of output rows `r0..r1`
    /// of one image `x [c, h, w]`.
    pub fn fill_cols(&self, x: &[f32], r0: usize, r1: usize, cols: &mut [f32]) {
        let stride = self.stride;
        self.for_each_run(r0, r1, |col, src, n| {
            let dst = &mut cols[col..col + n];
            if stride == 1 {
                dst.copy_from_slice(&x[src..src + n]);
            } else {
                for (d, s) in dst.iter_mut().zip(x[src..].iter().step_by(stride)) {
                    *d = *s;
                }
            }
        });
        let len = (r1 - r0) * self.ow;
        cols[(self.rows() - 1) * len..][..len].fill(1.0);
    }
}

/// How much of the column matrix [`conv2d_columns`] packs at a time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bands {
    /// The whole matrix, one GEMM (small matrices: the GEMM runs best on long rows).
    Whole,
    /// Bands of output rows of at most 1 MiB of columns (half this core's L2), so a band stays in
    /// cache between its packing and its GEMM; the bands run on the thread pool.
    Cached,
}

const BAND_FLOATS: usize = 1 << 18;

/// A matrix in host memory, row-major, that clones without copying its values (a frozen net
/// keeps its convolutions' weight matrices so: a shared tensor would be copied on every read).
#[derive(Clone, Debug)]
pub struct HostMatrix {
    values: Arc<TensorData>,
    pub rows: usize,
}

impl HostMatrix {
    pub fn new(t: Tensor<2>) -> Self {
        let [rows, _] = t.dims();
        Self { values: Arc::new(values(t)), rows }
    }

    pub fn values(&self) -> &[f32] {
        slice(&self.values)
    }
}

/// Convolution as zero-padded im2col + GEMM, for any stride and dilation: `wm [co, kh·kw·c + 1]`
/// is the weight permuted to (tap, channel) order with the bias as its last column (the
/// columns end with a row of ones).
pub fn conv2d_columns(
    x: Tensor<4>,
    wm: &HostMatrix,
    k: [usize; 2],
    stride: usize,
    pad: [(usize, usize); 2],
    dil: usize,
    bands: Bands,
) -> Tensor<4> {
    let device = x.device();
    let g = Geom::new(x.dims(), k, stride, pad, dil);
    let n = x.dims()[0];
    let co = wm.rows;
    if g.oh == 0 || g.ow == 0 {
        return Tensor::zeros([n, co, g.oh, g.ow], &device);
    }
    let rows = g.rows();
    let band = match bands {
        Bands::Whole => g.oh,
        Bands::Cached => (BAND_FLOATS / (rows * g.ow)).clamp(1, g.oh),
    };
    let wm = wm.values();
    let data = Read::of(x);
    let x = data.slice();
    let img = co * g.oh * g.ow;
    // The product of image `b`'s output rows `r0..` (one band) written into `out [co, len]` whose
    // rows lie `out_rs` apart.
    let band_into = |b: usize, r0: usize, out: &mut [f32], out_rs: usize, threaded: bool| {
        let r1 = (r0 + band).min(g.oh);
        let len = (r1 - r0) * g.ow;
        let mut cols = vec![0.0f32; rows * len];
        g.fill_cols(&x[b * g.c * g.h * g.w..][..g.c * g.h * g.w], r0, r1, &mut cols);
        let p = Product { m: co, n: len, k: rows, lhs_rs: rows, rhs_rs: len, out_rs, rhs_transposed: false, accumulate: false, threaded };
        crate::os::gemm::matmul_f32_strided(p, wm, &cols, out);
    };
    if n > 1 && n >= rayon::current_num_threads() {
        // Enough images to keep every thread busy: each image's bands run in turn, their GEMMs
        // writing straight into the image's output rows (the same products as below, so the
        // same values, without a band's copy).
        let mut out = zeroed(n * img);
        out.par_chunks_mut(img).enumerate().for_each(|(b, ob)| {
            for r0 in (0..g.oh).step_by(band) {
                band_into(b, r0, &mut ob[r0 * g.ow..], g.oh * g.ow, false);
            }
        });
        return tensor(out, [n, co, g.oh, g.ow], &device);
    }
    // Otherwise the bands run on the thread pool and are copied into place in order. With
    // several bands each GEMM runs on one thread (threads inside threads only contend: measured
    // 3–10 % slower at 2 threads); a lone band lets the GEMM thread itself.
    let jobs: Vec<(usize, usize)> =
        (0..n).flat_map(|b| (0..g.oh).step_by(band).map(move |r0| (b, r0))).collect();
    let threaded = jobs.len() == 1;
    let bands: Vec<Vec<f32>> = jobs
        .par_iter()
        .map(|&(b, r0)| {
            let len = ((r0 + band).min(g.oh) - r0) * g.ow;
            let mut y = vec![0.0f32; co * len];
            band_into(b, r0, &mut y, len, threaded);
            y
        })
        .collect();
    let mut out = zeroed(n * img);
    for (&(b, r0), y) in jobs.iter().zip(&bands) {
        let len = ((r0 + band).min(g.oh) - r0) * g.ow;
        for (o, src) in y.chunks_exact(len).enumerate() {
            out[((b * co + o) * g.oh + r0) * g.ow..][..len].copy_from_slice(src);
        }
    }
    tensor(out, [n, co, g.oh, g.ow], &device)
}

/// Convolution as one GEMM per tap followed by a shifted-window sum: `y = wt · x` with
/// `wt [kh·kw·co, c]` (tap-major), then
/// `out[o, r, c] = bias[o] + Σ_taps y[tap·co + o, r + i − pt, c + j − pl]`, reading zeros outside
/// `h`×`w`, for `r < oh`, `c < ow`. Images run on the thread pool, each with its own GEMM output
/// (a lone image threads its GEMM instead), so no batch-sized GEMM output is allocated, zeroed and
/// copied on the calling thread.
pub fn shift_conv(x: Tensor<4>, wt: Tensor<2>, k: [usize; 2], pad: (usize, usize), out_size: [usize; 2], bias: Tensor<1>) -> Tensor<4> {
    let device = x.device();
    let [n, c, h, w] = x.dims();
    let [t, _] = wt.dims();
    let co = bias.dims()[0];
    debug_assert_eq!(t, k[0] * k[1] * co);
    let [oh, ow] = out_size;
    let (bias, wt, data) = (values(bias), values(wt), Read::of(x));
    let (bias, wt, x) = (slice(&bias), slice(&wt), data.slice());
    let image = |b: usize, ob: &mut [f32], threaded: bool| {
        let mut y = vec![0.0f32; t * h * w];
        crate::os::gemm::matmul_f32(t, h * w, c, wt, &x[b * c * h * w..][..c * h * w], &mut y, threaded);
        shift_sum_image(&y, [h, w], k, pad, ow, bias, ob);
    };
    let mut out = zeroed(n * co * oh * ow);
    if n == 1 {
        image(0, &mut out, true);
    } else {
        out.par_chunks_exact_mut(co * oh * ow).enumerate().for_each(|(b, ob)| image(b, ob, false));
    }
    tensor(out, [n, co, oh, ow], &device)
}

/// The shifted-window sum of [`shift_conv`] for one image's GEMM output `y [kh·kw·co, h, w]` into `out [co, oh, ow]`
/// (`co` = `bias.len()`, `oh` from `out`'s length).
fn shift_sum_image(
    y: &[f32],
    [h, w]: [usize; 2],
    [kh, kw]: [usize; 2],
    pad: (usize, usize),
    ow: usize,
    bias: &[f32],
    out: &mut [f32],
) {
    let co = bias.len();
    let oh = out.len() / (co * ow);
    for (o, plane) in out.chunks_exact_mut(oh * ow).enumerate() {
        plane.fill(bias[o]);
        for i in 0..kh {
            for j in 0..kw {
                let src = &y[((i * kw + j) * co + o) * h * w..][..h * w];
                let off = j as isize - pad.1 as isize;
                let c_lo = (-off).max(0) as usize;
                let c_hi = ((w as isize - off).max(0) as usize).min(ow);
                if c_lo >= c_hi {
                    continue;
                }
                for r in 0..oh {
                    let sr = (r + i) as isize - pad.0 as isize;
                    if sr < 0 || sr >= h as isize {
                        continue;
                    }
                    let s = &src[sr as usize * w..(sr as usize + 1) * w];
                    let s = &s[(c_lo as isize + off) as usize..(c_hi as isize + off) as usize];
                    for (d, v) in plane[r * ow + c_lo..r * ow + c_hi].iter_mut().zip(s) {
                        *d += *v;
                    }
                }
            }
        }
    }
}

/// Pixel shuffle of sub-pixel phases with a crop and optional ReLU:
/// `z [n, co·s·s, zh, zw]` → `out[o, qh·s + rh − p, qw·s + rw − p] = z[o·s² + rh·s + rw, qh, qw]`
/// for output positions inside `oh`×`ow`.
pub fn pixel_shuffle(z: Tensor<4>, s: usize, p: usize, out_size: [usize; 2], relu: bool) -> Tensor<4> {
    let device = z.device();
    let [n, c, zh, zw] = z.dims();
    let co = c / (s * s);
    let [oh, ow] = out_size;
    let data = values(z);
    let z = slice(&data);
    let mut out = zeroed(n * co * oh * ow);
    out.par_chunks_exact_mut(oh * ow).enumerate().for_each(|(bo, plane)| {
        let (b, o) = (bo / co, bo % co);
        for rh in 0..s {
            for rw in 0..s {
                let src = &z[(b * c + o * s * s + rh * s + rw) * zh * zw..][..zh * zw];
                for qh in 0..zh {
                    let r = (qh * s + rh) as isize - p as isize;
                    if r < 0 || r >= oh as isize {
                        continue;
                    }
                    let row = &mut plane[r as usize * ow..(r as usize + 1) * ow];
                    let srow = &src[qh * zw..(qh + 1) * zw];
                    // Columns qw with 0 <= qw·s + rw − p < ow.
                    let q_lo = p.saturating_sub(rw).div_ceil(s);
                    let q_hi = (ow + p - rw).div_ceil(s).min(zw);
                    for qw in q_lo..q_hi {
                        let v = srow[qw];
                        row[qw * s + rw - p] = if relu { v.max(0.0) } else { v };
                    }
                }
            }
        }
    });
    tensor(out, [n, co, oh, ow], &device)
}

/// ReLU in place (no copy when the tensor is contiguous and unshared).
pub fn relu<const D: usize>(x: Tensor<D>) -> Tensor<D> {
    let device = x.device();
    let mut data = values(x);
    data.as_mut_slice::<f32>().expect("the nets compute in f32").iter_mut().for_each(|v| *v = v.max(0.0));
    Tensor::from_data(data, &device)
}

/// The heads of [`super::ops::conv_transpose2d_then_shift`] in phase space:
/// `y [n, kh·kw·co, s, s, zh, zw]` (the heads' per-tap GEMM on the transposed conv's phases)
/// → `out[o, R, C] = bias[o] + Σ_{di,dj} y[(di·kw + dj)·co + o, (R+di) mod s, (C+dj) mod s,
/// q0 + (R+di) div s, q0 + (C+dj) div s]` for `R < hh`, `C < hw`. Sums run per output phase
/// on contiguous rows; one shuffle writes the image.
#[allow(clippy::too_many_arguments)]
pub fn phase_heads(
    y: Tensor<3>,
    s: usize,
    grid: [usize; 2],
    k: [usize; 2],
    co: usize,
    q0: usize,
    out_size: [usize; 2],
    bias: Tensor<1>,
) -> Tensor<4> {
    let device = y.device();
    let [n, t, _] = y.dims();
    let [zh, zw] = grid;
    let plane = zh * zw;
    let bias = values(bias);
    let data = values(y);
    let y = slice(&data);
    let out = phase_space(n, co, s, k, q0, out_size, slice(&bias), |acc, b, o, tap, r, q, lw| {
        let src = &y[((b * t + tap * co + o) * s * s + r[0] * s + r[1]) * plane..][..plane];
        add_window(acc, src, zw, q, lw, 1.0);
    });
    tensor(out, [n, co, out_size[0], out_size[1]], &device)
}

/// The loop both phase-space head kernels share: for every image `b`, head channel `o` and
/// output phase `(ph, pw)`, the bias plus `taps(acc, b, o, tap, (rh, rw), (qh, qw), lw)` for each
/// head tap `(di, dj)` — which reads phase `(rh, rw) = ((ph + di) mod s, (pw + dj) mod s)` from
/// grid position `q0 + (ph + di) div s`, `q0 + (pw + dj) div s` — scattered into the image.
#[allow(clippy::too_many_arguments)]
fn phase_space(
    n: usize,
    co: usize,
    s: usize,
    k: [usize; 2],
    q0: usize,
    out_size: [usize; 2],
    bias: &[f32],
    mut taps: impl FnMut(&mut [f32], usize, usize, usize, [usize; 2], [usize; 2], usize),
) -> Vec<f32> {
    let [kh, kw] = k;
    let [hh, hw] = out_size;
    let (lh, lw) = (hh.div_ceil(s), hw.div_ceil(s));
    let mut out = vec![0.0f32; n * co * hh * hw];
    let mut acc = vec![0.0f32; lh * lw];
    for b in 0..n {
        for o in 0..co {
            let dst = &mut out[(b * co + o) * hh * hw..][..hh * hw];
            for ph in 0..s {
                for pw in 0..s {
                    acc.fill(bias[o]);
                    for di in 0..kh {
                        for dj in 0..kw {
                            let r = [(ph + di) % s, (pw + dj) % s];
                            let q = [q0 + (ph + di) / s, q0 + (pw + dj) / s];
                            taps(&mut acc, b, o, di * kw + dj, r, q, lw);
                        }
                    }
                    scatter_phase(&acc, lw, dst, [hh, hw], s, [ph, pw]);
                }
            }
        }
    }
    out
}

/// Adds `w ·` the window of `acc`'s shape at row `q[0]`, column `q[1]` of a `zw`-wide plane.
fn add_window(acc: &mut [f32], plane: &[f32], zw: usize, q: [usize; 2], lw: usize, w: f32) {
    for (a, arow) in acc.chunks_exact_mut(lw).enumerate() {
        let srow = &plane[(q[0] + a) * zw + q[1]..][..lw];
        for (d, v) in arow.iter_mut().zip(srow) {
            *d += w * *v;
        }
    }
}

/// Bilinear resampling of `x [n, c, h, w]` to `[oh, ow]` with aligned corners, separably (two
/// taps per axis), with the weights of `ggcnn2::interp_matrix`. The matrix products the Burn
/// formulation runs cost GG-CNN2 324 M multiply-adds for its two upsamplings, mostly by zeros.
pub fn resize_align_corners(x: Tensor<4>, [oh, ow]: [usize; 2]) -> Tensor<4> {
    let device = x.device();
    let [n, c, h, w] = x.dims();
    let (rows, cols) = (taps(h, oh), taps(w, ow));
    let data = values(x);
    let x = slice(&data);
    let mut out = zeroed(n * c * oh * ow);
    out.par_chunks_mut(oh * ow).zip(x.par_chunks(h * w)).for_each(|(dst, plane)| {
        // Along the rows first (h × ow), then between rows.
        let mut wide = vec![0.0f32; h * ow];
        for (src, drow) in plane.chunks_exact(w).zip(wide.chunks_exact_mut(ow)) {
            for (d, &(i0, i1, a, b)) in drow.iter_mut().zip(&cols) {
                *d = a * src[i0] + b * src[i1];
            }
        }
        for (drow, &(r0, r1, a, b)) in dst.chunks_exact_mut(ow).zip(&rows) {
            let (s0, s1) = (&wide[r0 * ow..][..ow], &wide[r1 * ow..][..ow]);
            for ((d, u), v) in drow.iter_mut().zip(s0).zip(s1) {
                *d = a * u + b * v;
            }
        }
    });
    tensor(out, [n, c, oh, ow], &device)
}

/// Per output index: the two source indices and their weights (the second 0 at the last index).
fn taps(inp: usize, out: usize) -> Vec<(usize, usize, f32, f32)> {
    let m = super::ggcnn2::interp_matrix(inp, out);
    (0..out)
        .map(|o| {
            let row = &m[o * inp..][..inp];
            let i0 = row.iter().position(|&v| v != 0.0).unwrap_or(0);
            let i1 = (i0 + 1).min(inp - 1);
            (i0, i1, row[i0], if i1 == i0 { 0.0 } else { row[i1] })
        })
        .collect()
}

/// Inference batch norm (running statistics) of `x [n, c, ...]`, then ReLU on request:
/// `y = (x − mean) / sqrt(var + eps) · gamma + beta`.
pub fn batch_norm(x: Tensor<4>, norm: &burn::nn::BatchNorm, relu: bool) -> Tensor<4> {
    let device = x.device();
    let dims = x.dims();
    let plane = dims[2] * dims[3];
    let get = |t: Tensor<1>| values(t).try_into_vec::<f32>().expect("the nets compute in f32");
    let (gamma, beta) = (get(norm.gamma.val()), get(norm.beta.val()));
    let (mean, var) = (get(norm.running_mean.value()), get(norm.running_var.value()));
    let mut data = values(x);
    let v = data.as_mut_slice::<f32>().expect("the nets compute in f32");
    for (i, p) in v.chunks_exact_mut(plane).enumerate() {
        let ch = i % dims[1];
        let scale = gamma[ch] / (var[ch] + norm.epsilon as f32).sqrt();
        let shift = beta[ch] - mean[ch] * scale;
        if relu {
            p.iter_mut().for_each(|x| *x = (*x * scale + shift).max(0.0));
        } else {
            p.iter_mut().for_each(|x| *x = *x * scale + shift);
        }
    }
    Tensor::from_data(data, &device)
}

/// [`phase_heads`] straight from the transposed conv's phases `z [n, ct·s·s, zh, zw]` with
/// the heads' weight `wh [co, ct, kh, kw]`, no GEMM: for few channels (`ct`) the GEMM's output,
/// `kh·kw·co` planes per phase, costs more memory traffic than the multiply-adds it saves.
pub fn phase_heads_direct(
    z: Tensor<4>,
    wh: Tensor<4>,
    s: usize,
    q0: usize,
    out_size: [usize; 2],
    bias: Tensor<1>,
) -> Tensor<4> {
    let device = z.device();
    let [n, c, zh, zw] = z.dims();
    let [co, ct, kh, kw] = wh.dims();
    debug_assert_eq!(c, ct * s * s);
    let plane = zh * zw;
    let wh = values(wh).try_into_vec::<f32>().expect("the nets compute in f32");
    let bias = values(bias);
    let data = values(z);
    let z = slice(&data);
    let out = phase_space(n, co, s, [kh, kw], q0, out_size, slice(&bias), |acc, b, o, tap, r, q, lw| {
        for ch in 0..ct {
            let src = &z[((b * ct + ch) * s * s + r[0] * s + r[1]) * plane..][..plane];
            add_window(acc, src, zw, q, lw, wh[(o * ct + ch) * kh * kw + tap]);
        }
    });
    tensor(out, [n, co, out_size[0], out_size[1]], &device)
}

/// Writes one output phase `(ph, pw)` (rows `a·s + ph`, columns `b·s + pw`) of an image.
fn scatter_phase(acc: &[f32], lw: usize, dst: &mut [f32], size: [usize; 2], s: usize, phase: [usize; 2]) {
    let [hh, hw] = size;
    for (a, arow) in acc.chunks_exact(lw).enumerate() {
        let r = a * s + phase[0];
        if r >= hh {
            break;
        }
        let row = &mut dst[r * hw..(r + 1) * hw];
        for (bb, v) in arow.iter().enumerate() {
            let c = bb * s + phase[1];
            if c < hw {
                row[c] = *v;
            }
        }
    }
}

/// A dense block's growing concatenation kept in one host buffer: each layer reads the
/// normalised channels so far and its output is written in place after them, instead of a
/// new concatenation (and a copy of everything before) per layer.
pub struct DenseBuffer {
    v: Vec<f32>,
    n: usize,
    used: usize,
    total: usize,
    hw: [usize; 2],
    device: Device,
}

impl DenseBuffer {
    /// Room for `total` channels, starting with `x [n, c, h, w]`.
    pub fn new(x: Tensor<4>, total: usize) -> Self {
        let device = x.device();
        let [n, c, h, w] = x.dims();
        let data = values(x);
        let x = slice(&data);
        let mut v = vec![0.0f32; n * total * h * w];
        for b in 0..n {
            v[b * total * h * w..][..c * h * w].copy_from_slice(&x[b * c * h * w..][..c * h * w]);
        }
        Self { v, n, used: c, total, hw: [h, w], device }
    }

    /// Batch norm (inference) and ReLU of the channels so far, `[n, used, h, w]`.
    pub fn normalised(&self, norm: &burn::nn::BatchNorm) -> Tensor<4> {
        let [h, w] = self.hw;
        let plane = h * w;
        let mut out = Vec::with_capacity(self.n * self.used * plane);
        for b in 0..self.n {
            out.extend_from_slice(&self.v[b * self.total * plane..][..self.used * plane]);
        }
        let x = tensor(out, [self.n, self.used, h, w], &self.device);
        batch_norm(x, norm, true)
    }

    /// Appends a stride-1 "same" conv's output, given as its per-tap GEMM output
    /// `y [n, kh·kw·co, h, w]` (see [`shift_conv`]) and bias.
    pub fn append_shifted(&mut self, y: Tensor<4>, k: [usize; 2], co: usize, bias: Tensor<1>) {
        let [h, w] = self.hw;
        let t = k[0] * k[1] * co;
        let bias = values(bias);
        let data = values(y);
        let y = slice(&data);
        for b in 0..self.n {
            let dst = &mut self.v[(b * self.total + self.used) * h * w..][..co * h * w];
            shift_sum_image(&y[b * t * h * w..][..t * h * w], [h, w], k, (k[0] / 2, k[1] / 2), w, slice(&bias), dst);
        }
        self.used += co;
    }

    /// Appends a stride-1 "same" 3×3 conv of `a` (the channels so far, normalised), computed
    /// in the Winograd domain straight into the buffer.
    pub fn append_winograd(&mut self, a: Tensor<4>, wt: &super::winograd::Weights) {
        let plane = self.hw[0] * self.hw[1];
        let dims = a.dims();
        let data = values(a);
        let dst = &mut self.v[self.used * plane..];
        super::winograd::conv2d_into(slice(&data), dims, wt, [(1, 1), (1, 1)], false, dst, self.total * plane);
        self.used += wt.out_channels();
    }

    pub fn into_tensor(self) -> Tensor<4> {
        let [h, w] = self.hw;
        debug_assert_eq!(self.used, self.total);
        tensor(self.v, [self.n, self.total, h, w], &self.device)
    }
}
