//! Direct convolution on the host for stride-1 layers with few output channels (GG-CNN2's), with
//! no column matrix: each output row is cut into strips of `T` SIMD vectors, and a strip's `O`
//! output channels accumulate in registers over every (input channel, tap), reading the padded
//! input in place.
//!
//! Why: with 16–32 output channels, im2col + GEMM does 16–32 multiply-adds per column element it
//! writes, and writing, packing and reading the columns cost as much as the arithmetic. Here a
//! strip's input window and the block's weights stay in L1 while the FMAs run.
//!
//! The SIMD width comes from `pulp` at run time (AVX-512, AVX2 + FMA, or scalar). Each output
//! is the same fused multiply-add chain in the same order on every path, so the result is the
//! same to the bit on every CPU (unlike a GEMM, whose blocking follows the CPU).

use burn::tensor::Tensor;
use pulp::{bytemuck, Simd, WithSimd};
use rayon::prelude::*;

/// Output channels per register block.
const O: usize = 4;

/// Stride-1 convolution `x [n, c, h, w]` ⊛ `w [co, c, kh, kw]` + `b [co]`, zero padding `pad`
/// ((top, bottom), (left, right)), dilation `dil`, then ReLU if `relu`.
pub fn conv2d_direct(x: Tensor<4>, w: Tensor<4>, b: Tensor<1>, pad: [(usize, usize); 2], dil: usize, relu: bool) -> Tensor<4> {
    conv2d_direct_on(Isa::Widest, x, w, b, pad, dil, relu)
}

/// Which instructions the kernel runs on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Isa {
    /// The widest SIMD this CPU has.
    Widest,
    /// One lane, no SIMD (what a CPU without AVX2 runs; [`dispatch`] falls back to it by
    /// itself, the tests ask for it).
    #[cfg_attr(not(test), allow(dead_code))]
    Scalar,
}

fn conv2d_direct_on(isa: Isa, x: Tensor<4>, w: Tensor<4>, b: Tensor<1>, pad: [(usize, usize); 2], dil: usize, relu: bool) -> Tensor<4> {
    let device = x.device();
    let [n, c, h, wd] = x.dims();
    let [co, ci, kh, kw] = w.dims();
    assert_eq!(c, ci, "conv2d_direct: the input has {c} channels, the weight {ci}");
    let span = [dil * (kh - 1), dil * (kw - 1)];
    let (Some(oh), Some(ow)) = ((h + pad[0].0 + pad[0].1).checked_sub(span[0]), (wd + pad[1].0 + pad[1].1).checked_sub(span[1])) else {
        return Tensor::zeros([n, co, 0, 0], &device);
    };
    if n == 0 || co == 0 || oh == 0 || ow == 0 {
        return Tensor::zeros([n, co, oh, ow], &device);
    }
    if c * h * wd == 0 {
        // An empty input, padded: every tap reads padding, so each output is its channel's bias.
        let bias = super::host::values(b);
        let plane = oh * ow;
        let mut out = vec![0.0f32; n * co * plane];
        for (i, dst) in out.chunks_exact_mut(plane).enumerate() {
            let v = super::host::slice(&bias)[i % co];
            dst.fill(if relu { v.max(0.0) } else { v });
        }
        return super::host::tensor(out, [n, co, oh, ow], &device);
    }
    let lanes = lanes(isa);
    let t = strip_vectors(ow, lanes);
    let strip = t * lanes;
    let g = Geom { c, kh, kw, dil, oh, hp: oh + span[0], wp: ow.div_ceil(strip) * strip + span[1], t };
    let xd = super::host::values(x);
    let xp = padded(super::host::slice(&xd), [c, h, wd], pad, &g);
    drop(xd);
    let wr = blocked_weights(super::host::slice(&super::host::values(w)), co, c * kh * kw);
    let bias = super::host::values(b);
    let bias = super::host::slice(&bias);
    // One job per (image, block of O output channels): the block's planes are contiguous in
    // the output, which the strips write in place.
    let mut out = vec![0.0f32; n * co * oh * ow];
    let image_len = c * g.hp * g.wp;
    let taps = c * kh * kw;
    out.par_chunks_mut(co * oh * ow)
        .enumerate()
        .flat_map(|(img, planes)| planes.par_chunks_mut(O * oh * ow).enumerate().map(move |(blk, dst)| (img, blk, dst)))
        .for_each(|(img, blk, dst)| {
            let mut b = [0.0f32; O];
            for (o, v) in b.iter_mut().enumerate() {
                *v = bias.get(blk * O + o).copied().unwrap_or(0.0);
            }
            let image = &xp[img * image_len..][..image_len];
            let wb = &wr[blk * taps * O..][..taps * O];
            run_block(isa, Block { g: &g, image, wb, bias: b, relu, ow, out: dst });
        });
    super::host::tensor(out, [n, co, oh, ow], &device)
}

/// f32 lanes of the SIMD `isa` runs on.
fn lanes(isa: Isa) -> usize {
    struct Lanes;
    impl WithSimd for Lanes {
        type Output = usize;
        #[inline(always)]
        fn with_simd<S: Simd>(self, _: S) -> usize {
            S::F32_LANES
        }
    }
    dispatch(isa, Lanes)
}

/// Runs `op` on the widest SIMD this CPU has (pulp's `Arch` would need its `x86-v3` feature
/// for AVX2; this asks for each level itself).
pub(super) fn widest<Op: WithSimd>(op: Op) -> Op::Output {
    dispatch(Isa::Widest, op)
}

/// Runs `op` on `isa`.
fn dispatch<Op: WithSimd>(isa: Isa, op: Op) -> Op::Output {
    #[cfg(target_arch = "x86_64")]
    if isa == Isa::Widest {
        if let Some(s) = pulp::x86::V4::try_new() {
            return Simd::vectorize(s, op);
        }
        if let Some(s) = pulp::x86::V3::try_new() {
            return Simd::vectorize(s, op);
        }
    }
    Simd::vectorize(pulp::Scalar::new(), op)
}

/// Vectors per strip: two (eight accumulators with their loads and broadcast: three spill once
/// the tap loop is unrolled, measured on GG-CNN2's layers), one where the row is short enough
/// that a second vector would mostly compute padding.
fn strip_vectors(ow: usize, lanes: usize) -> usize {
    if ow <= lanes { 1 } else { 2 }
}

/// Shapes of the padded problem: the input padded to `hp`×`wp`, its rows long enough for whole
/// strips, so every strip reads inside it.
struct Geom {
    c: usize,
    kh: usize,
    kw: usize,
    dil: usize,
    oh: usize,
    hp: usize,
    wp: usize,
    t: usize,
}

/// `x [n, c, h, w]` (its `n·c` planes) copied into zeros `[n, c, hp, wp]` at offset (top, left).
fn padded(x: &[f32], [c, h, w]: [usize; 3], pad: [(usize, usize); 2], g: &Geom) -> Vec<f32> {
    let planes = x.len() / (h * w);
    debug_assert_eq!(planes % c, 0);
    let mut xp = vec![0.0f32; planes * g.hp * g.wp];
    for (plane, src) in x.chunks_exact(h * w).enumerate() {
        let dst = &mut xp[plane * g.hp * g.wp..][..g.hp * g.wp];
        for (r, src_row) in src.chunks_exact(w).enumerate() {
            // Rows and columns past the padded extent are never read by a valid output.
            let (pr, pc) = (r + pad[0].0, pad[1].0);
            if pr < g.hp {
                let len = w.min(g.wp.saturating_sub(pc));
                dst[pr * g.wp + pc..][..len].copy_from_slice(&src_row[..len]);
            }
        }
    }
    xp
}

/// `w [co, taps]` as blocks of `O` output channels, each `[taps][O]` (zeros past `co`).
fn blocked_weights(w: &[f32], co: usize, taps: usize) -> Vec<f32> {
    let blocks = co.div_ceil(O);
    let mut wr = vec![0.0f32; blocks * taps * O];
    for o in 0..co {
        let (blk, lane) = (o / O, o % O);
        for tap in 0..taps {
            wr[(blk * taps + tap) * O + lane] = w[o * taps + tap];
        }
    }
    wr
}

/// One block of output channels of one image: `out` holds its planes (`O`, or fewer in the
/// last block), `[planes, oh, ow]`.
struct Block<'a> {
    g: &'a Geom,
    image: &'a [f32],
    wb: &'a [f32],
    bias: [f32; O],
    relu: bool,
    ow: usize,
    out: &'a mut [f32],
}

/// [`Block`] with its strip width `T` and kernel width `KW` (0: known at run time) fixed, as
/// its own SIMD operation: each variant is compiled into a function of its own. Inlined into one
/// function together, the variants left register allocation at the mercy of the build: one build
/// kept an accumulator of the run-time-width loop on the stack, a store and reload per FMA, and
/// GR-ConvNet's 9×9 layers ran 2.4× slower, GG-CNN2's 11×11 one 2.3×.
struct Kernel<'a, const T: usize, const KW: usize>(Block<'a>);

impl<const T: usize, const KW: usize> WithSimd for Kernel<'_, T, KW> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, s: S) {
        self.0.run::<S, T, KW>(s)
    }
}

/// Runs one block on `isa`, on the variant of its strip and kernel widths; widths without a
/// variant of their own (an unrolled tap loop) take the run-time-width one.
fn run_block(isa: Isa, b: Block<'_>) {
    match (b.g.t, b.g.kw) {
        (1, _) => dispatch(isa, Kernel::<1, 0>(b)),
        (_, 3) => dispatch(isa, Kernel::<2, 3>(b)),
        (_, 5) => dispatch(isa, Kernel::<2, 5>(b)),
        (_, 7) => dispatch(isa, Kernel::<2, 7>(b)),
        (_, 9) => dispatch(isa, Kernel::<2, 9>(b)),
        (_, 11) => dispatch(isa, Kernel::<2, 11>(b)),
        _ => dispatch(isa, Kernel::<2, 0>(b)),
    }
}

impl Block<'_> {
    #[inline(always)]
    fn run<S: Simd, const T: usize, const KW: usize>(mut self, s: S) {
        let strip = T * S::F32_LANES;
        for y in 0..self.g.oh {
            for x0 in (0..self.ow).step_by(strip) {
                let acc = strip_block::<S, T, KW>(s, self.g, self.image, self.wb, self.bias, y, x0);
                self.store::<S, T>(s, acc, y, x0);
            }
        }
    }

    /// Writes a strip's outputs (those inside the row), through the ReLU on request.
    #[inline(always)]
    fn store<S: Simd, const T: usize>(&mut self, s: S, mut acc: [[S::f32s; T]; O], y: usize, x0: usize) {
        let (oh, ow) = (self.g.oh, self.ow);
        let len = (T * S::F32_LANES).min(ow - x0);
        let planes = self.out.len() / (oh * ow);
        for (o, lanes) in acc.iter_mut().enumerate().take(planes) {
            if self.relu {
                for v in lanes.iter_mut() {
                    *v = s.max_f32s(*v, s.splat_f32s(0.0));
                }
            }
            let vals: &[f32] = bytemuck::cast_slice(&lanes[..]);
            self.out[(o * oh + y) * ow + x0..][..len].copy_from_slice(&vals[..len]);
        }
    }
}

#[inline(always)]
fn load<S: Simd>(v: &[f32]) -> S::f32s {
    bytemuck::pod_read_unaligned(bytemuck::cast_slice(&v[..S::F32_LANES]))
}

/// One strip: outputs `x0..x0 + T·lanes` of row `y` for the block's `O` channels (those past
/// the row are padding, not stored).
#[inline(always)]
fn strip_block<S: Simd, const T: usize, const KW: usize>(s: S, g: &Geom, image: &[f32], wb: &[f32], bias: [f32; O], y: usize, x0: usize) -> [[S::f32s; T]; O] {
    let l = S::F32_LANES;
    // A known kernel width (KW > 0) lets the compiler unroll the tap loop.
    let kw = if KW == 0 { g.kw } else { KW };
    let reach = g.dil * (kw - 1) + T * l;
    let mut acc = [[s.splat_f32s(0.0); T]; O];
    for o in 0..O {
        for t in 0..T {
            acc[o][t] = s.splat_f32s(bias[o]);
        }
    }
    let mut xs = [s.splat_f32s(0.0); T];
    for ic in 0..g.c {
        for ky in 0..g.kh {
            let row = &image[(ic * g.hp + y + ky * g.dil) * g.wp + x0..][..reach];
            let wk = &wb[(ic * g.kh + ky) * kw * O..][..kw * O];
            for (kx, wv) in wk.chunks_exact(O).enumerate() {
                // One bounds check per tap: the window's length is a constant, so the loads'
                // checks fold away (with a run-time kernel width they did not, and the extra
                // live values pushed an accumulator onto the stack).
                let win = &row[kx * g.dil..][..T * l];
                for t in 0..T {
                    xs[t] = load::<S>(&win[t * l..]);
                }
                for o in 0..O {
                    let wo = s.splat_f32s(wv[o]);
                    for t in 0..T {
                        acc[o][t] = s.mul_add_f32s(wo, xs[t], acc[o][t]);
                    }
                }
            }
        }
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::{conv2d_direct_on, Isa};
    use burn::tensor::{Device, Tensor, TensorData};

    /// The SIMD and scalar paths run the same fused multiply-add chains, so they agree to the
    /// bit (the claim that a direct layer's output does not depend on the CPU).
    #[test]
    fn simd_and_scalar_paths_agree_to_the_bit() {
        let d = Device::flex();
        let t = |shape: [usize; 4], k: u32| {
            let n: usize = shape.iter().product();
            let v: Vec<f32> = (0..n as u32).map(|i| ((i.wrapping_mul(2654435761).wrapping_add(k) >> 8) % 2001) as f32 / 1000.0 - 1.0).collect();
            Tensor::<4>::from_data(TensorData::new(v, shape), &d)
        };
        let x = t([1, 6, 21, 37], 1);
        let w = t([10, 6, 5, 5], 2);
        let b = Tensor::<1>::from_data(TensorData::new((0..10).map(|i| i as f32 * 0.1 - 0.4).collect::<Vec<_>>(), [10]), &d);
        let run = |isa| conv2d_direct_on(isa, x.clone(), w.clone(), b.clone(), [(4, 4), (4, 4)], 2, true).into_data().try_into_vec::<f32>().unwrap();
        let (simd, scalar) = (run(Isa::Widest), run(Isa::Scalar));
        assert_eq!(simd.len(), 10 * 21 * 37);
        assert!(simd.iter().zip(&scalar).all(|(a, b)| a.to_bits() == b.to_bits()), "the SIMD and scalar outputs differ");
        assert!(simd.iter().any(|&v| v > 0.0) && simd.iter().any(|&v| v == 0.0), "ReLU left nothing or everything");
    }

    /// An input without rows (or columns), padded, reads only padding: the bias, through the ReLU.
    #[test]
    fn an_empty_padded_input_gives_the_bias() {
        let d = Device::flex();
        let w = Tensor::<4>::ones([3, 2, 3, 3], &d);
        let b = Tensor::<1>::from_data(TensorData::new(vec![0.5f32, -1.0, 2.0], [3]), &d);
        for (shape, relu) in [([1, 2, 0, 5], true), ([2, 2, 4, 0], false)] {
            let x = Tensor::<4>::zeros(shape, &d);
            let y = conv2d_direct_on(Isa::Widest, x, w.clone(), b.clone(), [(2, 2), (2, 2)], 1, relu);
            let [n, _, h, wd] = shape;
            assert_eq!(y.dims(), [n, 3, h + 2, wd + 2]);
            let v = y.into_data().try_into_vec::<f32>().unwrap();
            let plane = (h + 2) * (wd + 2);
            for (i, got) in v.iter().enumerate() {
                let want = [0.5f32, if relu { 0.0 } else { -1.0 }, 2.0][(i / plane) % 3];
                assert_eq!(*got, want, "{shape:?}, output {i}");
            }
        }
    }
}
