//! Convolution entry points used by every net, with two implementations:
//!
//! * `stock`: Burn's own `conv2d` / `conv_transpose2d`.
//! * `fast` (default): per layer shape, the cheapest of
//!   - sub-pixel transposed convolution: a stride-`s` `k`×`k` transposed conv is `s²` phase convs
//!     with `ceil(k/s)`-tap kernels, run as one conv with `s²·out` channels and a pixel shuffle
//!     (no zero insertion), optionally without the final crop ([`conv_transpose2d_loose`]);
//!   - im2col + one GEMM (input-light layers), bias folded into the GEMM;
//!   - polyphase (strided, input-heavy layers): phases as channels, then a stride-1 conv;
//!   - shift GEMM (output-light layers, e.g. the heads): one GEMM for all taps, shifted sums;
//!   - the backend's conv2d.
//!
//! These are Burn tensor ops, so every backend and Burn's autodiff get the same paths;
//! [`choose_path`] holds the measured rules. On the CPU, inference swaps the data movement for the
//! host kernels of `host.rs`, and training (`Kernels::Fast` on the autodiff Flex device) runs each
//! convolution and batch norm as one custom autodiff op (`trainable.rs`). A net built with
//! `Kernels::Stock` runs the stock path (equivalence tests, benchmarks).

use super::direct;
use super::frozen;
use super::host;
use super::trainable;
use super::kernels::Kernels;
use super::winograd;

use burn::tensor::activation::relu;
use burn::tensor::module::{conv2d as burn_conv2d, conv_transpose2d as burn_conv_transpose2d};
use burn::tensor::ops::PadMode;
use burn::tensor::ops::{ConvOptions, ConvTransposeOptions};
use burn::tensor::{s, Tensor, TensorData};

/// Whether the forward pass under way takes the fast formulations (see `Kernels`).
pub fn fast() -> bool {
    Kernels::active() != Kernels::Stock
}

#[derive(Clone, Copy, Debug)]
pub struct ConvSpec {
    pub stride: usize,
    pub padding: usize,
    pub dilation: usize,
    pub relu: bool,
}

#[derive(Clone, Copy, Debug)]
pub struct ConvTSpec {
    pub stride: usize,
    pub padding: usize,
    pub output_padding: usize,
    pub relu: bool,
}

pub fn conv2d(x: Tensor<4>, w: Tensor<4>, b: Tensor<1>, s: ConvSpec) -> Tensor<4> {
    if trainable::enabled(&x.device()) {
        return trainable::conv2d(x, w, b, s.stride, [(s.padding, s.padding); 2], s.dilation, s.relu);
    }
    let [co, ci, k, _] = w.dims();
    let [_, _, h, wd] = x.dims();
    let p = (s.padding, s.padding);
    let out_px = out_len(h, p, k, s.stride, s.dilation) * out_len(wd, p, k, s.stride, s.dilation);
    if fast() && host::enabled(&x.device()) && winograd::takes(ci, co, k, s.stride, s.dilation, out_px) {
        let wt = frozen::derive("winograd", w.dims(), || winograd::Weights::new(w, b));
        return winograd::conv2d(x, &wt, [p, p], s.relu);
    }
    if fast() && host::enabled(&x.device()) && takes_direct(ci, co, k, s.stride, s.dilation, out_px) {
        // The direct kernel applies the ReLU as it writes its output.
        return direct::conv2d_direct(x, w, b, [(s.padding, s.padding); 2], s.dilation, s.relu);
    }
    let y = if fast() { conv2d_fast(x, w, b, s) } else { conv2d_stock(x, w, b, s) };
    activate(y, s.relu)
}

/// A convolution's output length along one axis: `n` samples padded by `pad`, a `k`-tap
/// kernel dilated by `dil`, stride `stride`; 0 where the kernel does not fit.
fn out_len(n: usize, pad: (usize, usize), k: usize, stride: usize, dil: usize) -> usize {
    (n + pad.0 + pad.1).checked_sub(dil * (k - 1) + 1).map_or(0, |span| span / stride + 1)
}

/// ReLU on request; in place on the host where the host kernels run.
fn activate<const D: usize>(y: Tensor<D>, on: bool) -> Tensor<D> {
    match on {
        false => y,
        true if host::enabled(&y.device()) => host::relu(y),
        true => relu(y),
    }
}

pub fn conv_transpose2d(x: Tensor<4>, w: Tensor<4>, b: Tensor<1>, s: ConvTSpec) -> Tensor<4> {
    if trainable::enabled(&x.device()) {
        return trainable::conv_transpose2d(x, w, b, s);
    }
    if s.stride > 1 && host::enabled(&x.device()) {
        return conv_transpose2d_subpixel_host(x, w, b, s);
    }
    let y = if fast() { conv_transpose2d_fast(x, w, b, s) } else { conv_transpose2d_stock(x, w, b, s) };
    if s.relu {
        relu(y)
    } else {
        y
    }
}

/// Burn's own convolution (no activation).
pub fn conv2d_stock(x: Tensor<4>, w: Tensor<4>, b: Tensor<1>, s: ConvSpec) -> Tensor<4> {
    let opts = ConvOptions::new([s.stride; 2], [s.padding; 2], [s.dilation; 2], 1);
    burn_conv2d(x, w, Some(b), opts)
}

/// The fast convolution (no activation): picks the cheapest formulation for the layer's shape.
pub fn conv2d_fast(x: Tensor<4>, w: Tensor<4>, b: Tensor<1>, s: ConvSpec) -> Tensor<4> {
    let p = [(s.padding, s.padding), (s.padding, s.padding)];
    conv2d_padded(x, w, b, s.stride, p, s.dilation)
}

/// Which formulation a convolution of this shape runs as.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConvPath {
    /// Burn's conv2d (the backend's own kernels).
    Backend,
    /// Taps stacked into columns, one GEMM.
    Im2col,
    /// One GEMM of all taps' weights with the input, then the taps' shifted outputs summed.
    Shift,
    /// Stride s: the input's s² phases stacked as channels, then a stride-1 conv.
    Polyphase,
    /// Stride 1, "same" padding, large kernel on few channels: space-to-depth by 2, a 3×3-ish
    /// conv on 4× the channels at half resolution (the backend's GEMM is far more efficient
    /// there), then depth-to-space.
    SpaceToDepth,
}

/// Picks the formulation for a `cin`→`cout`, `k`×`k` convolution with `out_px` output pixels.
pub fn choose_path(cin: usize, cout: usize, k: usize, stride: usize, dil: usize, out_px: usize) -> ConvPath {
    if stride == 1 && dil == 1 && k > 1 && 2 * k * k * cout <= 9 * cin {
        // Output-light (the 2x2 heads, dense layers): the per-tap GEMM outputs are fewer than the
        // input copies im2col would make. Measured per layer with examples/micro.rs.
        ConvPath::Shift
    } else if cin * k * k <= 256 && cin * k * k * out_px <= 4 << 20 {
        // Input-light (first layers, sub-pixel phases): a small column matrix, one big GEMM.
        ConvPath::Im2col
    } else if stride == 1 && dil == 1 && k >= 5 && k % 2 == 1 && (4..=16).contains(&cin) && out_px >= 100 * 100 {
        // GG-CNN2's 16-channel 5×5 convs at 150–300 px: f2 76 -> 32 ms, f5 16 -> 7.6 ms
        // (examples/micro.rs). Not for 1-channel inputs (f0), where the backend is faster.
        ConvPath::SpaceToDepth
    } else if stride > 1 && dil == 1 {
        // Strided and input-heavy (GG-CNN's conv2): a stride-1 conv on s²·in channels avoids
        // strided column copies, which are slow.
        ConvPath::Polyphase
    } else {
        ConvPath::Backend
    }
}

/// Whether a host convolution runs as the direct kernel (`direct.rs`): stride 1 with few output
/// channels, GG-CNN2's layers (f2 23 -> 18 ms, f18 9.9 -> 7.9, f0 7.7 -> 5.8, f15 5.7 -> 3.6 at
/// one thread, examples/micro.rs), except the output-light shapes the shift GEMM does better
/// (HGG-CNN's dense layers: 4.7 ms against 10.3) and 1×1 convs, a plain GEMM. At 128 channels
/// (GR-ConvNet's residual blocks) the GEMM wins (22 against 31 ms). Below 64 × 64 output pixels
/// (the sub-pixel phases of GG-CNN's and `hggcnn-s`'s small transposed convs) it gained nothing,
/// and leaving those layers alone keeps those nets' outputs as they were.
pub fn takes_direct(cin: usize, cout: usize, k: usize, stride: usize, dil: usize, out_px: usize) -> bool {
    stride == 1 && k > 1 && cout <= 32 && out_px >= 64 * 64 && !(dil == 1 && 2 * k * k * cout <= 9 * cin)
}

/// Convolution with explicit (possibly asymmetric) padding, via the path `choose_path` picks.
pub fn conv2d_padded(
    x: Tensor<4>,
    w: Tensor<4>,
    b: Tensor<1>,
    stride: usize,
    pad: [(usize, usize); 2],
    dil: usize,
) -> Tensor<4> {
    if trainable::enabled(&x.device()) {
        return trainable::conv2d(x, w, b, stride, pad, dil, false);
    }
    let [co, ci, k, _] = w.dims();
    let [_, _, h, wd] = x.dims();
    let (oh, ow) = (out_len(h, pad[0], k, stride, dil), out_len(wd, pad[1], k, stride, dil));
    let mut path = choose_path(ci, co, k, stride, dil, oh * ow);
    if host::enabled(&x.device()) && winograd::takes(ci, co, k, stride, dil, oh * ow) {
        let wt = frozen::derive("winograd", w.dims(), || winograd::Weights::new(w, b));
        return winograd::conv2d(x, &wt, pad, false);
    }
    if host::enabled(&x.device()) && takes_direct(ci, co, k, stride, dil, oh * ow) {
        return direct::conv2d_direct(x, w, b, pad, dil, false);
    }
    if host::enabled(&x.device()) && matches!(path, ConvPath::Backend | ConvPath::SpaceToDepth) && k > 1 {
        // On the host the shapes left to the backend pack their columns band by band (no
        // column matrix beyond a band) for one GEMM per band: GG-CNN2's f0 13 -> 6 ms, f18
        // 20 -> 7.7 ms, f2 29 -> 24 ms, f12 5.9 -> 4.1 ms (examples/micro.rs shapes, 1 thread).
        let wm = frozen::derive("tap-major", w.dims(), || host::HostMatrix::new(tap_major(w, b)));
        return host::conv2d_columns(x, &wm, [k, k], stride, pad, dil, host::Bands::Cached);
    }
    if x.device().is_autodiff() && matches!(path, ConvPath::Im2col | ConvPath::Polyphase) && k > 1 {
        // In training (batch 8) these two lose to the backend: the backward of k² (or s²)
        // slices of one tensor materialises that many input-sized gradients
        // (examples/profile_bwd.rs). The sub-pixel and shift paths win in both.
        path = if stride == 1 && cin_light_subpixel(ci, k) { ConvPath::Im2col } else { ConvPath::Backend };
    }
    match path {
        ConvPath::Shift => conv2d_shift(x, w, b, pad),
        ConvPath::Im2col => conv2d_im2col(x, w, b, stride, pad, dil),
        ConvPath::Polyphase => conv2d_polyphase(x, w, b, stride, pad),
        ConvPath::SpaceToDepth if pad == [(k / 2, k / 2); 2] && h % 2 == 0 && wd % 2 == 0 => conv2d_s2d(x, w, b),
        ConvPath::SpaceToDepth => {
            let opts = ConvOptions::new_with_padding([stride; 2], pad, [dil; 2], 1);
            burn_conv2d(x, w, Some(b), opts)
        }
        ConvPath::Backend => {
            let opts = ConvOptions::new_with_padding([stride; 2], pad, [dil; 2], 1);
            burn_conv2d(x, w, Some(b), opts)
        }
    }
}

/// Stride-1 "same" convolution (odd `k`, even sides) at half resolution: input phase `(a, b)`
/// of channel `c` becomes channel `4c + 2a + b`, output phase `(α, β)` of channel `o` channel
/// `4o + 2α + β`, and kernel tap `(u, v)` lands at half-resolution offset
/// `d = (α + u − p) div 2` (the part of the 2×2 block it reads is `(α + u − p) mod 2`).
pub fn conv2d_s2d(x: Tensor<4>, w: Tensor<4>, b: Tensor<1>) -> Tensor<4> {
    let [n, c, h, wd] = x.dims();
    let [co, _, k, _] = w.dims();
    let p = k / 2;
    let (h2, w2) = (h / 2, wd / 2);
    let d_lo = p.div_ceil(2); // -(min d)
    let t = (1 + p) / 2 + d_lo + 1;
    let xs = x.reshape([n, c, h2, 2, w2, 2]).permute([0, 1, 3, 5, 2, 4]).reshape([n, 4 * c, h2, w2]);
    let zero = (co * c * k * k) as i64;
    let mut idx = Vec::with_capacity(4 * co * 4 * c * t * t);
    for o in 0..co {
        for al in 0..2 {
            for be in 0..2 {
                for ci in 0..c {
                    for a in 0..2 {
                        for bb in 0..2 {
                            for dh in 0..t {
                                for dw in 0..t {
                                    // u = 2(dh - d_lo) + a - al + p, likewise v.
                                    let u = (2 * dh + a + p) as isize - (2 * d_lo + al) as isize;
                                    let v = (2 * dw + bb + p) as isize - (2 * d_lo + be) as isize;
                                    let inside = (0..k as isize).contains(&u) && (0..k as isize).contains(&v);
                                    idx.push(if inside {
                                        (((o * c + ci) * k + u as usize) * k + v as usize) as i64
                                    } else {
                                        zero
                                    });
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    let device = w.device();
    let flat = Tensor::cat(vec![w.reshape([co * c * k * k]), Tensor::zeros([1], &device)], 0);
    let idx = Tensor::<1, burn::tensor::Int>::from_data(TensorData::new(idx, [4 * co * 4 * c * t * t]), &device);
    let ws = flat.select(0, idx).reshape([4 * co, 4 * c, t, t]);
    let bs = b.reshape([co, 1]).expand([co, 4]).reshape([4 * co]);
    let pad_hi = t - 1 - d_lo;
    let opts = ConvOptions::new_with_padding([1, 1], [(d_lo, pad_hi), (d_lo, pad_hi)], [1, 1], 1);
    let y = burn_conv2d(xs, ws, Some(bs), opts);
    y.reshape([n, co, 2, 2, h2, w2]).permute([0, 1, 4, 2, 5, 3]).reshape([n, co, h, wd])
}

/// The sub-pixel phase convs (few taps on few channels) keep im2col in training too.
fn cin_light_subpixel(cin: usize, k: usize) -> bool {
    k <= 3 && cin * k * k <= 256
}

/// Stride-`s` convolution as a stride-1 one: phase `(a, b)` of the padded input
/// (`x[a::s, b::s]`) becomes channel block `a·s + b`, and the kernel tap `(u·s + a, v·s + b)`
/// becomes tap `(u, v)` of that block (zero where it falls outside the `k`×`k` kernel).
pub fn conv2d_polyphase(x: Tensor<4>, w: Tensor<4>, b: Tensor<1>, s: usize, pad: [(usize, usize); 2]) -> Tensor<4> {
    let [n, c, h, wd] = x.dims();
    let [co, _, k, _] = w.dims();
    let t = k.div_ceil(s);
    let oh = (h + pad[0].0 + pad[0].1 - k) / s + 1;
    let ow = (wd + pad[1].0 + pad[1].1 - k) / s + 1;
    // Phase images must hold oh + t - 1 rows: pad the bottom/right up to that.
    let (ph, pw) = (oh + t - 1, ow + t - 1);
    let extra_h = (ph * s).saturating_sub(h + pad[0].0 + pad[0].1);
    let extra_w = (pw * s).saturating_sub(wd + pad[1].0 + pad[1].1);
    let x = x.pad([(pad[0].0, pad[0].1 + extra_h), (pad[1].0, pad[1].1 + extra_w)], PadMode::Constant(0.0));
    let mut phases = Vec::with_capacity(s * s);
    for a in 0..s {
        for bb in 0..s {
            phases.push(x.clone().slice(s![.., .., a..a + s * (ph - 1) + 1;s, bb..bb + s * (pw - 1) + 1;s]));
        }
    }
    let xp = Tensor::cat(phases, 1);
    let device = w.device();
    let zero = (co * c * k * k) as i64;
    let mut idx = Vec::with_capacity(co * s * s * c * t * t);
    for o in 0..co {
        for a in 0..s {
            for bb in 0..s {
                for ci in 0..c {
                    for u in 0..t {
                        for v in 0..t {
                            let (i, j) = (u * s + a, v * s + bb);
                            idx.push(if i < k && j < k { (((o * c + ci) * k + i) * k + j) as i64 } else { zero });
                        }
                    }
                }
            }
        }
    }
    let flat = Tensor::cat(vec![w.reshape([co * c * k * k]), Tensor::zeros([1], &device)], 0);
    let idx = Tensor::<1, burn::tensor::Int>::from_data(TensorData::new(idx, [co * s * s * c * t * t]), &device);
    let wp = flat.select(0, idx).reshape([co, s * s * c, t, t]);
    let y = conv2d_padded(xp, wp, b, 1, [(0, 0), (0, 0)], 1);
    let [_, _, yh, yw] = y.dims();
    if (yh, yw) == (oh, ow) {
        y
    } else {
        y.slice([0..n, 0..co, 0..oh, 0..ow])
    }
}

/// Stride-1 convolution as `Y = W_taps · X` (`[k·k·out, in]` × `[in, hp·wp]`) followed by the
/// sum over taps of `Y[tap]` shifted by the tap's offset.
pub fn conv2d_shift(x: Tensor<4>, w: Tensor<4>, b: Tensor<1>, pad: [(usize, usize); 2]) -> Tensor<4> {
    let [_, _, h, wd] = x.dims();
    conv2d_shift_valid(x, w, b, pad, [h, wd])
}

/// [`conv2d_shift`] on the top-left `valid` part of `x` (the rest, if any, is ignored without
/// being copied out: the taps' slices only read the valid window).
pub fn conv2d_shift_valid(
    x: Tensor<4>,
    w: Tensor<4>,
    b: Tensor<1>,
    pad: [(usize, usize); 2],
    valid: [usize; 2],
) -> Tensor<4> {
    let [n, c, h, wd] = x.dims();
    let [co, _, kh, kw] = w.dims();
    let (oh, ow) = (valid[0] + pad[0].0 + pad[0].1 - kh + 1, valid[1] + pad[1].0 + pad[1].1 - kw + 1);
    // [co, c, kh, kw] -> [kh, kw, co, c] -> [kh·kw·co, c]
    let wt = w.permute([2, 3, 0, 1]).reshape([1, kh * kw * co, c]);
    if host::enabled(&x.device()) {
        // No padded copy: the shifted sum reads zeros outside the image.
        return host::shift_conv(x, wt.reshape([kh * kw * co, c]), [kh, kw], (pad[0].0, pad[1].0), [oh, ow], b);
    }
    let x = if pad == [(0, 0), (0, 0)] { x } else { x.pad([pad[0], pad[1]], PadMode::Constant(0.0)) };
    let (hp, wp) = (h + pad[0].0 + pad[0].1, wd + pad[1].0 + pad[1].1);
    let y = wt.matmul(x.reshape([n, c, hp * wp])).reshape([n, kh * kw * co, hp, wp]);
    let mut out: Option<Tensor<4>> = None;
    for i in 0..kh {
        for j in 0..kw {
            let t = (i * kw + j) * co;
            let part = y.clone().slice([0..n, t..t + co, i..i + oh, j..j + ow]);
            out = Some(match out {
                None => part,
                Some(o) => o + part,
            });
        }
    }
    out.expect("kernel has at least one tap") + b.reshape([1, co, 1, 1])
}

/// im2col + one GEMM: every kernel tap is a strided slice of the padded input; the taps are
/// stacked to `[n, c·k·k, oh·ow]` (the order of the weight's flattening) and multiplied by the
/// weight `[out, c·k·k]`, which yields NCHW directly.
pub fn conv2d_im2col(
    x: Tensor<4>,
    w: Tensor<4>,
    b: Tensor<1>,
    stride: usize,
    pad: [(usize, usize); 2],
    dil: usize,
) -> Tensor<4> {
    let [n, c, h, wd] = x.dims();
    let [co, _, kh, kw] = w.dims();
    let hp = h + pad[0].0 + pad[0].1;
    let wp = wd + pad[1].0 + pad[1].1;
    let oh = (hp - dil * (kh - 1) - 1) / stride + 1;
    let ow = (wp - dil * (kw - 1) - 1) / stride + 1;
    if host::enabled(&x.device()) && !(kh == 1 && kw == 1 && stride == 1) {
        let wm = frozen::derive("tap-major", w.dims(), || host::HostMatrix::new(tap_major(w, b)));
        return host::conv2d_columns(x, &wm, [kh, kw], stride, pad, dil, host::Bands::Whole);
    }
    let x = if pad == [(0, 0), (0, 0)] { x } else { x.pad([pad[0], pad[1]], PadMode::Constant(0.0)) };
    let cols = if kh == 1 && kw == 1 && stride == 1 {
        x.reshape([n, c, oh * ow])
    } else {
        let mut taps = Vec::with_capacity(kh * kw);
        for i in 0..kh {
            for j in 0..kw {
                let (r0, c0) = (i * dil, j * dil);
                let t = x.clone().slice(s![
                    ..,
                    ..,
                    r0..r0 + stride * (oh - 1) + 1;stride,
                    c0..c0 + stride * (ow - 1) + 1;stride
                ]);
                taps.push(t.reshape([n, c * oh * ow]));
            }
        }
        // A row of ones folds the bias into the GEMM (saves a pass over the output).
        taps.push(Tensor::ones([n, oh * ow], &x.device()));
        let k_all = c * kh * kw + 1;
        let cols = Tensor::cat(taps, 1).reshape([n, kh * kw * c + 1, oh * ow]);
        return tap_major(w, b).reshape([1, co, k_all]).matmul(cols).reshape([n, co, oh, ow]);
    };
    let wm = w.reshape([1, co, c * kh * kw]);
    let y = wm.matmul(cols) + b.reshape([1, co, 1]);
    y.reshape([n, co, oh, ow])
}

/// The weight `[co, c, kh, kw]` as a GEMM operand for (tap, channel)-ordered columns with a
/// trailing row of ones: `[co, kh·kw·c + 1]`, the bias as its last column.
fn tap_major(w: Tensor<4>, b: Tensor<1>) -> Tensor<2> {
    let [co, c, kh, kw] = w.dims();
    Tensor::cat(vec![w.permute([0, 2, 3, 1]).reshape([co, kh * kw * c]), b.reshape([co, 1])], 1)
}

/// Burn's own transposed convolution (no activation).
pub fn conv_transpose2d_stock(x: Tensor<4>, w: Tensor<4>, b: Tensor<1>, s: ConvTSpec) -> Tensor<4> {
    let opts = ConvTransposeOptions::new([s.stride; 2], [s.padding; 2], [s.output_padding; 2], [1, 1], 1);
    burn_conv_transpose2d(x, w, Some(b), opts)
}

/// The fast transposed convolution (no activation).
pub fn conv_transpose2d_fast(x: Tensor<4>, w: Tensor<4>, b: Tensor<1>, s: ConvTSpec) -> Tensor<4> {
    if s.stride > 1 {
        conv_transpose2d_subpixel(x, w, b, s)
    } else {
        conv_transpose2d_stride1(x, w, b, s)
    }
}

/// Stride 1: a transposed conv is a plain conv with the kernel flipped, in/out swapped and
/// padding `k-1-p`.
fn conv_transpose2d_stride1(x: Tensor<4>, w: Tensor<4>, b: Tensor<1>, s: ConvTSpec) -> Tensor<4> {
    let k = w.dims()[2];
    let wc = w.swap_dims(0, 1).flip([2, 3]);
    let pad = k - 1 - s.padding;
    let p = (pad, pad + s.output_padding);
    conv2d_padded(x, wc, b, 1, [p, p], 1)
}

/// Index table mapping the sub-pixel kernel `[out·s·s, in, t, t]` to entries of the original
/// weight `[in, out, k, k]`; entries that fall outside the kernel point at a trailing zero.
pub fn subpixel_index(cin: usize, cout: usize, k: usize, s: usize, t: usize) -> Vec<i64> {
    let zero = (cin * cout * k * k) as i64;
    let mut idx = Vec::with_capacity(cout * s * s * cin * t * t);
    for co in 0..cout {
        for rh in 0..s {
            for rw in 0..s {
                for ci in 0..cin {
                    for a in 0..t {
                        for bb in 0..t {
                            let kh = rh + (t - 1 - a) * s;
                            let kw = rw + (t - 1 - bb) * s;
                            idx.push(if kh < k && kw < k {
                                (((ci * cout + co) * k + kh) * k + kw) as i64
                            } else {
                                zero
                            });
                        }
                    }
                }
            }
        }
    }
    idx
}

/// Transposed convolution whose result may carry extra rows/columns at the bottom/right: returns
/// the tensor and its valid top-left size. With the fast path and a padding that is a multiple
/// of the stride this skips the crop copy after the pixel shuffle (the next layer reads only the
/// valid part, see [`conv2d_shift_valid`]). Activation included.
pub fn conv_transpose2d_loose(x: Tensor<4>, w: Tensor<4>, b: Tensor<1>, s: ConvTSpec) -> (Tensor<4>, [usize; 2]) {
    if !(fast() && s.stride > 1 && s.padding.is_multiple_of(s.stride)) || trainable::enabled(&x.device()) {
        let y = conv_transpose2d(x, w, b, s);
        let [_, _, h, wd] = y.dims();
        return (y, [h, wd]);
    }
    if host::enabled(&x.device()) {
        let y = conv_transpose2d_subpixel_host(x, w, b, s);
        let [_, _, h, wd] = y.dims();
        return (y, [h, wd]);
    }
    let (z, [oh, ow], [qh, qw]) = subpixel_phases(x, w, b, s);
    let [n, _, zh, zw] = z.dims();
    let st = s.stride;
    let cout = z.dims()[1] / (st * st);
    let q0 = s.padding / st;
    let (lh, lw) = (oh.div_ceil(st), ow.div_ceil(st));
    debug_assert!(q0 + lh <= zh && q0 + lw <= zw && lh <= qh && lw <= qw);
    let z = if s.relu { relu(z) } else { z };
    let y = z
        .reshape([n, cout, st, st, zh, zw])
        .slice([0..n, 0..cout, 0..st, 0..st, q0..q0 + lh, q0..q0 + lw])
        .permute([0, 1, 4, 2, 5, 3])
        .reshape([n, cout, lh * st, lw * st]);
    (y, [oh, ow])
}

/// A transposed conv (+ReLU) followed by a small unpadded stride-1 conv (the heads), computed
/// in the sub-pixel phase space: the heads' per-tap GEMM runs on the phase tensor directly and
/// only the heads' few output channels are pixel-shuffled, instead of the transposed conv's
/// many. `None` when the shapes don't allow it (the caller then runs the two layers apart).
pub fn conv_transpose2d_then_shift(
    x: Tensor<4>,
    wt: Tensor<4>,
    bt: Tensor<1>,
    st: ConvTSpec,
    wh: Tensor<4>,
    bh: Tensor<1>,
) -> Option<Tensor<4>> {
    let s = st.stride;
    // Inference only: in training, the backward of its s²·k² slices of one tensor would write
    // that many tensor-sized gradients.
    if !(fast() && s > 1 && st.padding.is_multiple_of(s)) || x.device().is_autodiff() {
        return None;
    }
    let [co, ct, kh, kw] = wh.dims();
    if wt.dims()[1] != ct || kh > s + 1 || kw > s + 1 {
        return None;
    }
    let (z, [oh, ow], _) = subpixel_phases(x, wt, bt, st);
    let [n, _, zh, zw] = z.dims();
    let (hh, hw) = (oh - kh + 1, ow - kw + 1);
    let (lq_h, lq_w) = (hh.div_ceil(s), hw.div_ceil(s));
    let q0 = st.padding / s;
    if q0 + (s - 1 + kh - 1) / s + lq_h > zh || q0 + (s - 1 + kw - 1) / s + lq_w > zw {
        return None;
    }
    let host = host::enabled(&z.device());
    let z = activate(z, st.relu);
    if host && ct <= 8 {
        return Some(host::phase_heads_direct(z, wh, s, q0, [hh, hw], bh));
    }
    let taps = wh.permute([2, 3, 0, 1]).reshape([1, kh * kw * co, ct]);
    let y = taps.matmul(z.reshape([n, ct, s * s * zh * zw]));
    if host {
        return Some(host::phase_heads(y, s, [zh, zw], [kh, kw], co, q0, [hh, hw], bh));
    }
    let y = y.reshape([n, kh * kw * co, s, s, zh, zw]);
    let mut phases = Vec::with_capacity(s * s);
    for rho_h in 0..s {
        for rho_w in 0..s {
            let mut acc: Option<Tensor<6>> = None;
            for di in 0..kh {
                for dj in 0..kw {
                    let t = (di * kw + dj) * co;
                    let (rh, rw) = ((rho_h + di) % s, (rho_w + dj) % s);
                    let (qh, qw) = (q0 + (rho_h + di) / s, q0 + (rho_w + dj) / s);
                    let part = y.clone().slice([0..n, t..t + co, rh..rh + 1, rw..rw + 1, qh..qh + lq_h, qw..qw + lq_w]);
                    acc = Some(match acc {
                        None => part,
                        Some(a) => a + part,
                    });
                }
            }
            phases.push(acc.expect("at least one tap").reshape([n, co, 1, lq_h * lq_w]));
        }
    }
    let out = Tensor::cat(phases, 2).reshape([n, co, s, s, lq_h, lq_w]).permute([0, 1, 4, 2, 5, 3]).reshape([
        n,
        co,
        lq_h * s,
        lq_w * s,
    ]);
    let out = if (lq_h * s, lq_w * s) == (hh, hw) { out } else { out.slice([0..n, 0..co, 0..hh, 0..hw]) };
    Some(out + bh.reshape([1, co, 1, 1]))
}

/// The sub-pixel convolution before the shuffle: `[n, out·s·s, zh, zw]`, the output size, and
/// the number of phase rows/columns the output needs.
fn subpixel_phases(x: Tensor<4>, w: Tensor<4>, b: Tensor<1>, s: ConvTSpec) -> (Tensor<4>, [usize; 2], [usize; 2]) {
    let [n, _cin_x, ih, iw] = x.dims();
    let [cin, cout, k, _] = w.dims();
    let st = s.stride;
    let t = k.div_ceil(st);
    let oh = (ih - 1) * st + k + s.output_padding - 2 * s.padding;
    let ow = (iw - 1) * st + k + s.output_padding - 2 * s.padding;
    // Phase grid: output o = q*st + r - padding; q runs over 0..qh.
    let qh = (oh + s.padding).div_ceil(st);
    let qw = (ow + s.padding).div_ceil(st);
    let pad_b = qh.saturating_sub(ih);
    let pad_r = qw.saturating_sub(iw);

    // Gather the sub-pixel kernel from the original weight (differentiable: `select`).
    let device = w.device();
    let flat = Tensor::cat(vec![w.reshape([cin * cout * k * k]), Tensor::zeros([1], &device)], 0);
    let idx = subpixel_index(cin, cout, k, st, t);
    let idx_t =
        Tensor::<1, burn::tensor::Int>::from_data(TensorData::new(idx, [cout * st * st * cin * t * t]), &device);
    let wk = flat.select(0, idx_t).reshape([cout * st * st, cin, t, t]);
    let bk = b.reshape([cout, 1]).expand([cout, st * st]).reshape([cout * st * st]);

    let z = conv2d_padded(x, wk, bk, 1, [(t - 1, pad_b), (t - 1, pad_r)], 1);
    let _ = n;
    (z, [oh, ow], [qh, qw])
}

/// [`conv_transpose2d_subpixel`] with the shuffle, crop and ReLU in one host pass.
fn conv_transpose2d_subpixel_host(x: Tensor<4>, w: Tensor<4>, b: Tensor<1>, s: ConvTSpec) -> Tensor<4> {
    let (z, out, _) = subpixel_phases(x, w, b, s);
    host::pixel_shuffle(z, s.stride, s.padding, out, s.relu)
}

fn conv_transpose2d_subpixel(x: Tensor<4>, w: Tensor<4>, b: Tensor<1>, s: ConvTSpec) -> Tensor<4> {
    let n = x.dims()[0];
    let st = s.stride;
    let (z, [oh, ow], _) = subpixel_phases(x, w, b, s);
    let [_, c, zh, zw] = z.dims();
    let cout = c / (st * st);
    // Pixel shuffle: [n, cout, st, st, zh, zw] -> [n, cout, zh, st, zw, st].
    let y = z.reshape([n, cout, st, st, zh, zw]).permute([0, 1, 4, 2, 5, 3]).reshape([n, cout, zh * st, zw * st]);
    y.slice([0..n, 0..cout, s.padding..s.padding + oh, s.padding..s.padding + ow])
}

/// `x [n, in] · wᵀ` for a weight `w [out, in]`. A few rows against a large weight is a
/// matrix-vector product, bound by memory, which the GEMM runs on one thread: on the host the
/// weight's rows are split across the pool, so every core streams its share (the regressor's
/// 206 MB first FC layer: 9.5 -> 5.1 ms at two threads, `examples/profile_regressor.rs`).
pub fn linear(x: Tensor<2>, w: Tensor<2>) -> Tensor<2> {
    use rayon::prelude::*;
    let [n, _] = x.dims();
    let [out, cin] = w.dims();
    let parts = rayon::current_num_threads().min(out);
    if !host::enabled(&x.device()) || n > GEMV_ROWS || out * cin < GEMV_WEIGHTS || parts < 2 {
        return x.matmul(w.transpose());
    }
    let per = out.div_ceil(parts);
    let ys: Vec<Tensor<2>> = (0..out.div_ceil(per))
        .into_par_iter()
        .map(|i| x.clone().matmul(w.clone().slice([i * per..((i + 1) * per).min(out)]).transpose()))
        .collect();
    Tensor::cat(ys, 1)
}

/// Up to how many input rows, and from how many weights, [`linear`] splits the weight.
const GEMV_ROWS: usize = 8;
const GEMV_WEIGHTS: usize = 1 << 20;

/// Max pooling (kernel `k`, stride, `-inf` padding): the host kernel where it runs, else Burn's.
pub fn max_pool2d(x: Tensor<4>, k: usize, stride: usize, pad: usize) -> Tensor<4> {
    if host::enabled(&x.device()) {
        return super::pool::max_pool2d(x, k, stride, pad);
    }
    burn::tensor::module::max_pool2d(
        x,
        burn::tensor::ops::MaxPoolOptions::new([k, k]).with_stride([stride, stride]).with_padding([pad, pad]),
    )
}

/// A batch norm layer, then ReLU on request; one host pass where the host kernels run.
pub fn batch_norm(norm: &burn::nn::BatchNorm, x: Tensor<4>, relu_after: bool) -> Tensor<4> {
    if trainable::enabled(&x.device()) && norm.training.is_enabled() {
        return trainable::batch_norm(norm, x, relu_after);
    }
    if host::enabled(&x.device()) {
        return host::batch_norm(x, norm, relu_after);
    }
    let y = norm.forward(x);
    if relu_after {
        relu(y)
    } else {
        y
    }
}
