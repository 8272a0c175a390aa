//! Winograd convolution F(2×2, 3×3) on the host, for stride-1, undilated 3×3 layers with many
//! channels (HGG-CNN's dense block and its first transposed convolution, GR-ConvNet's residual
//! blocks, the regressor's 3×3 layers).
//!
//! Why: those layers are GEMM-bound at the core's speed, so the only way left to make them
//! faster is fewer multiplies. Each 2×2 output tile is computed from a 4×4 input tile as
//! `Y = Aᵀ [Σ_c (G g_c Gᵀ) ⊙ (Bᵀ d_c B)] A`: 16 multiplies per (input, output channel) pair
//! and tile instead of 36, i.e. 16 GEMMs of `[co, c] · [c, tiles]`, one per point ξ of the 4×4
//! transform domain, between an input and an output transform that cost a few additions per
//! element. On a 25×25 dense-block layer (13 rows of 13 tiles, and a spare tile per row, see
//! [`block`]) that is 1.9× fewer multiply-adds, on GR-ConvNet's 75×75 blocks 2.1×.
//!
//! The transforms are Lavin & Gray's (2016) for F(2, 3), on the points 0, ±1 and ∞. Their
//! rounding error is of the order of a direct convolution's; the results differ from the other
//! paths in their last bits (`tests/nets_ops.rs` bounds it).

use std::sync::Arc;

use burn::tensor::Tensor;
use pulp::{Simd, WithSimd};
use rayon::prelude::*;

use super::host;
use crate::os::gemm::{matmul_f32_strided, Product};

/// Points of the transform domain (4×4).
const XI: usize = 16;

/// How the work is cut: blocks of tile rows, chunks of channels.
#[derive(Clone, Copy, Debug)]
struct Sizes {
    /// About how many floats of transformed input a chunk of channels holds.
    chunk_floats: usize,
    /// At least this many tiles per block of tile rows.
    min_tiles: usize,
}

/// A chunk's transformed input stays in cache (1 MiB, half this core's L2) from its transform
/// through its GEMMs; blocks of fewer than 128 tiles make the GEMMs short and read the weights
/// (up to 5.6 MB in a dense-block layer) once per few tiles.
const SIZES: Sizes = Sizes { chunk_floats: 1 << 18, min_tiles: 128 };


/// Whether a convolution of this shape runs here: 3×3, stride 1, no dilation, and enough
/// channels for its 16 GEMMs to stay efficient. Measured per layer at one thread
/// (`examples/micro.rs`, ms, against the path the layer took before): HGG-CNN's dense layers
/// 480 → 72 at 25 px 3.5 against 4.6 (shift GEMM), 1208 → 72 9.1 against 11.5, its first
/// transposed conv 1280 → 128 14.8 against 23.1; GR-ConvNet's residual convs 128 → 128 at
/// 75 px 12.2 against 24.7 (banded im2col 20); the regressor's 32 → 64 at 112 px to 256 → 512
/// at 14 px 1.3–2.0× faster. It loses with few output channels: `hggcnn-s`'s dense layers
/// (→ 18) 0.47 against 0.43, its 320 → 32 transposed conv 1.60 against 1.44, GG-CNN2's
/// 16- and 32-channel layers against the direct kernel (f18 10.9 against 7.8). And it loses
/// where the weights outweigh the pixels (fewer than 100 output pixels), since its transformed
/// weights are 16/9 the size: the regressor's 512 → 1024 at 7 × 7 px (34 MB against 19) 9.5
/// against 6.7 ms in the frozen net (`examples/profile_regressor.rs`).
pub fn takes(cin: usize, cout: usize, k: usize, stride: usize, dil: usize, out_px: usize) -> bool {
    k == 3 && stride == 1 && dil == 1 && cin >= 32 && cout >= 48 && out_px >= 100
}

/// A layer's weights in the transform domain, `U[ξ][o][c] = (G g_{o,c} Gᵀ)[ξ]`, and its bias.
#[derive(Clone, Debug)]
pub struct Weights {
    u: Arc<Vec<f32>>,
    bias: Arc<Vec<f32>>,
    co: usize,
    c: usize,
}

impl Weights {
    /// From a weight `[co, c, 3, 3]` and a bias `[co]`.
    pub fn new(w: Tensor<4>, b: Tensor<1>) -> Self {
        let [co, c, kh, kw] = w.dims();
        assert!(kh == 3 && kw == 3, "winograd::Weights: a {kh}×{kw} kernel is not 3×3");
        let wd = host::values(w);
        let bd = host::values(b);
        Self::from_slices(host::slice(&wd), host::slice(&bd), co, c)
    }

    fn from_slices(w: &[f32], bias: &[f32], co: usize, c: usize) -> Self {
        let mut u = vec![0.0f32; XI * co * c];
        for o in 0..co {
            for ch in 0..c {
                let g = &w[(o * c + ch) * 9..][..9];
                // G g: 4×3, rows g0, (g0+g1+g2)/2, (g0−g1+g2)/2, g2 (g's rows).
                let mut gg = [[0.0f32; 3]; 4];
                for j in 0..3 {
                    let (a, m, z) = (g[j], g[3 + j], g[6 + j]);
                    gg[0][j] = a;
                    gg[1][j] = 0.5 * (a + m + z);
                    gg[2][j] = 0.5 * (a - m + z);
                    gg[3][j] = z;
                }
                // (G g) Gᵀ: the same on each row's three entries.
                for (i, row) in gg.iter().enumerate() {
                    let (a, m, z) = (row[0], row[1], row[2]);
                    let t = [a, 0.5 * (a + m + z), 0.5 * (a - m + z), z];
                    for (j, v) in t.into_iter().enumerate() {
                        u[((i * 4 + j) * co + o) * c + ch] = v;
                    }
                }
            }
        }
        Self { u: Arc::new(u), bias: Arc::new(bias.to_vec()), co, c }
    }

    pub fn out_channels(&self) -> usize {
        self.co
    }
}

/// The convolution `x [n, c, h, w]` ⊛ 3×3 + bias, zero padding `pad` ((top, bottom), (left,
/// right)), then ReLU if `relu`: `[n, co, h + pt + pb − 2, w + pl + pr − 2]`.
pub fn conv2d(x: Tensor<4>, wt: &Weights, pad: [(usize, usize); 2], relu: bool) -> Tensor<4> {
    let device = x.device();
    let dims = x.dims();
    let g = Geom::new(dims, pad);
    let n = dims[0];
    let mut out = vec![0.0f32; n * wt.co * g.oh * g.ow];
    let data = host::values(x);
    conv2d_into(host::slice(&data), dims, wt, pad, relu, &mut out, wt.co * g.oh * g.ow);
    host::tensor(out, [n, wt.co, g.oh, g.ow], &device)
}

/// [`conv2d`] on slices: the output planes of image `b` go to `dst[b·dst_image..]`, one
/// `oh·ow` plane after another (so a dense block can write its layer's output after the
/// channels it read).
pub fn conv2d_into(
    x: &[f32],
    dims: [usize; 4],
    wt: &Weights,
    pad: [(usize, usize); 2],
    relu: bool,
    dst: &mut [f32],
    dst_image: usize,
) {
    conv2d_into_sized(x, dims, wt, pad, relu, dst, dst_image, SIZES);
}

#[allow(clippy::too_many_arguments)]
fn conv2d_into_sized(
    x: &[f32],
    dims: [usize; 4],
    wt: &Weights,
    pad: [(usize, usize); 2],
    relu: bool,
    dst: &mut [f32],
    dst_image: usize,
    sizes: Sizes,
) {
    let [n, c, h, w] = dims;
    assert_eq!(c, wt.c, "winograd::conv2d: the input has {c} channels, the weight {}", wt.c);
    let g = Geom::new(dims, pad);
    let plane = g.oh * g.ow;
    if n == 0 || wt.co == 0 || plane == 0 {
        return;
    }
    assert!(dst_image >= wt.co * plane && dst.len() >= (n - 1) * dst_image + wt.co * plane, "winograd::conv2d_into: dst is too short");
    // Blocks of whole tile rows, balanced, of at least min_tiles tiles (one block below that).
    let blocks = (g.th * g.tw / sizes.min_tiles).clamp(1, g.th);
    let rows = g.th.div_ceil(blocks);
    let blocks = g.th.div_ceil(rows);
    let band = 2 * rows * g.ow;
    // Several blocks per thread: blocks run in parallel, each on one thread; otherwise each
    // block's transforms and GEMMs spread over the pool.
    let inner = n * blocks < 2 * rayon::current_num_threads();
    // Per block, its band of rows of every output plane (safe disjoint borrows).
    let mut jobs: Vec<(usize, usize, Vec<&mut [f32]>)> = Vec::with_capacity(n * blocks);
    for (b, image) in dst.chunks_mut(dst_image).take(n).enumerate() {
        let mut per_block: Vec<Vec<&mut [f32]>> = (0..blocks).map(|_| Vec::with_capacity(wt.co)).collect();
        for p in image[..wt.co * plane].chunks_exact_mut(plane) {
            for (blk, part) in p.chunks_mut(band).enumerate() {
                per_block[blk].push(part);
            }
        }
        jobs.extend(per_block.into_iter().enumerate().map(|(blk, d)| (b, blk, d)));
    }
    let image_len = c * h * w;
    jobs.into_par_iter().with_min_len(if inner { usize::MAX } else { 1 }).for_each(|(b, blk, mut d)| {
        let ty0 = blk * rows;
        let ty1 = (ty0 + rows).min(g.th);
        block(&x[b * image_len..][..image_len], &g, ty0, ty1, wt, relu, &mut d, inner, sizes.chunk_floats);
    });
}

/// One image's convolution geometry.
#[derive(Clone, Copy, Debug)]
struct Geom {
    c: usize,
    h: usize,
    w: usize,
    pt: usize,
    pl: usize,
    oh: usize,
    ow: usize,
    /// Tile rows and columns (2×2 outputs each).
    th: usize,
    tw: usize,
}

impl Geom {
    fn new([_, c, h, w]: [usize; 4], pad: [(usize, usize); 2]) -> Self {
        let oh = (h + pad[0].0 + pad[0].1).saturating_sub(2);
        let ow = (w + pad[1].0 + pad[1].1).saturating_sub(2);
        Self { c, h, w, pt: pad[0].0, pl: pad[1].0, oh, ow, th: oh.div_ceil(2), tw: ow.div_ceil(2) }
    }
}

/// Tile rows `ty0..ty1` of one image: the input transform, the 16 GEMMs, the output transform
/// into `dst` (per output channel, this band's rows). `par`: spread each stage over the pool.
///
/// Tiles are numbered row by row with one spare tile per row (`tw + 1` a row), so that each
/// transform is a handful of long contiguous vector operations over all the block's tiles
/// rather than short ones per tile row; the spare tiles compute garbage that nothing reads.
///
/// The transform domain's 16 points split into four groups by the row of `Bᵀ` they take
/// (ξ = 4r + j), and each group's input transform reads only its own two input rows per tile,
/// so the groups run apart: each transforms a chunk of channels (about `chunk_floats`) and
/// accumulates its four GEMMs over the chunks, in the same order whatever the threads.
#[allow(clippy::too_many_arguments)]
fn block(x: &[f32], g: &Geom, ty0: usize, ty1: usize, wt: &Weights, relu: bool, dst: &mut [&mut [f32]], par: bool, chunk_floats: usize) {
    let (c, co) = (g.c, wt.co);
    let b = Band::new(g, ty0, ty1);
    let tiles = b.tiles;
    let min_len = if par { 1 } else { usize::MAX };
    let chunks = c.div_ceil((chunk_floats / (4 * tiles)).clamp(1, c));
    let cb = c.div_ceil(chunks);
    // M[ξ][o][t], the products summed over the channels.
    let mut m = vec![0.0f32; XI * co * tiles];
    m.par_chunks_mut(4 * co * tiles).with_min_len(min_len).enumerate().for_each(|(r, mr)| {
        let mut v = vec![0.0f32; 4 * cb * tiles];
        let mut scratch = Scratch::new(&b);
        for c0 in (0..c).step_by(cb) {
            let nc = cb.min(c - c0);
            let v = &mut v[..4 * nc * tiles];
            super::direct::widest(InputOp { x, g, b: &b, r, chans: c0..c0 + nc, v: &mut *v, s: &mut scratch });
            for j in 0..4 {
                let xi = 4 * r + j;
                let p = Product { m: co, n: tiles, k: nc, lhs_rs: c, rhs_rs: tiles, out_rs: tiles, rhs_transposed: false, accumulate: c0 > 0, threaded: false };
                matmul_f32_strided(p, &wt.u[xi * co * c + c0..], &v[j * nc * tiles..][..nc * tiles], &mut mr[j * co * tiles..][..co * tiles]);
            }
        }
    });
    dst.par_iter_mut().with_min_len(min_len).enumerate().for_each(|(o, d)| {
        super::direct::widest(OutputOp { m: &m, g, b: &b, o, co, bias: wt.bias[o], relu, d });
    });
}

/// A block's tile rows and their numbering: tile `(i, tx)` of the block is `i·(tw + 1) + tx`.
#[derive(Clone, Copy, Debug)]
struct Band {
    ty0: usize,
    rows: usize,
    /// Tiles per row with the spare one, `tw + 1`.
    stride: usize,
    /// `rows · stride`.
    tiles: usize,
}

impl Band {
    fn new(g: &Geom, ty0: usize, ty1: usize) -> Self {
        let (rows, stride) = (ty1 - ty0, g.tw + 1);
        Self { ty0, rows, stride, tiles: rows * stride }
    }
}

/// The input transform of one group and chunk, as a pulp operation: its loops are compiled
/// for the widest SIMD this CPU has (AVX2 + FMA or AVX-512) and vectorise 8 or 16 lanes wide
/// instead of the baseline's 4 (SSE2).
struct InputOp<'a> {
    x: &'a [f32],
    g: &'a Geom,
    b: &'a Band,
    r: usize,
    chans: std::ops::Range<usize>,
    v: &'a mut [f32],
    s: &'a mut Scratch,
}

impl WithSimd for InputOp<'_> {
    type Output = ();
    #[inline(always)]
    fn with_simd<S: Simd>(self, _: S) {
        transform_input(self);
    }
}

/// The output transform of one output channel, likewise.
struct OutputOp<'a> {
    m: &'a [f32],
    g: &'a Geom,
    b: &'a Band,
    o: usize,
    co: usize,
    bias: f32,
    relu: bool,
    d: &'a mut [f32],
}

impl WithSimd for OutputOp<'_> {
    type Output = ();
    #[inline(always)]
    fn with_simd<S: Simd>(self, _: S) {
        transform_output(self);
    }
}

/// One channel's input rows for a block, zero-padded, split four ways by the parity of their
/// row and column: `planes[2·(q % 2) + p % 2][(q / 2)·stride + p / 2]` holds the block's input
/// row `q` at padded column `p`. Then tile `t`'s input `d[a][b]` is plane `2·(a % 2) + b % 2` at
/// `t + (a / 2)·stride + b / 2`: every operand of the transform is one contiguous run.
struct Scratch {
    planes: [Vec<f32>; 4],
    /// A combination of two rows of `d`, its even and odd columns.
    even: Vec<f32>,
    odd: Vec<f32>,
}

impl Scratch {
    fn new(b: &Band) -> Self {
        // Rows q < 2·rows + 2, i.e. rows + 1 of each parity, and room for the last tile's reach.
        let len = (b.rows + 2) * b.stride;
        // Zeros outside the image stay zeros: every channel writes the same places.
        let plane = || vec![0.0f32; len];
        Self { planes: [plane(), plane(), plane(), plane()], even: vec![0.0; b.tiles + 1], odd: vec![0.0; b.tiles + 1] }
    }

    /// Channel `ch`'s input rows for the block.
    #[inline(always)]
    fn load(&mut self, x: &[f32], g: &Geom, b: &Band, ch: usize) {
        let top = (2 * b.ty0) as isize - g.pt as isize;
        for q in 0..2 * b.rows + 2 {
            let r = top + q as isize;
            if r < 0 || r >= g.h as isize {
                continue;
            }
            let src = &x[(ch * g.h + r as usize) * g.w..][..g.w];
            let at = (q / 2) * b.stride;
            let [p0, p1] = if q.is_multiple_of(2) { [0, 1] } else { [2, 3] };
            // Source column x lands at padded column pl + x: the parity of pl says which plane
            // takes the even source columns.
            let (first, second) = if g.pl.is_multiple_of(2) { (p0, p1) } else { (p1, p0) };
            let (f0, s0) = (at + g.pl / 2, at + g.pl.div_ceil(2));
            let (fp, sp) = pick_two(&mut self.planes, first, second);
            for ((d0, d1), s) in fp[f0..].iter_mut().zip(sp[s0..].iter_mut()).zip(src.chunks_exact(2)) {
                *d0 = s[0];
                *d1 = s[1];
            }
            if g.w % 2 == 1 {
                fp[f0 + g.w / 2] = src[g.w - 1];
            }
        }
    }
}

/// Entries `i` and `j` (distinct) of `planes`, mutably.
fn pick_two(planes: &mut [Vec<f32>], i: usize, j: usize) -> (&mut Vec<f32>, &mut Vec<f32>) {
    debug_assert_ne!(i, j);
    let (lo, hi) = planes.split_at_mut(i.max(j));
    if i < j {
        (&mut lo[i], &mut hi[0])
    } else {
        (&mut hi[0], &mut lo[j])
    }
}

/// Row `r` of `Bᵀ d B` for every tile of the block and the chunk's channels: into `v`,
/// `[j][ch][t]` for ξ = 4r + j.
#[inline(always)]
fn transform_input(op: InputOp<'_>) {
    let InputOp { x, g, b, r, chans, v, s } = op;
    let n = b.tiles;
    let plane = chans.len() * n;
    // Bᵀ's row r combines rows ia and ib of d: d0 − d2, d1 + d2, d2 − d1, d1 − d3.
    let (ia, ib, sign) = [(0, 2, -1.0f32), (1, 2, 1.0), (2, 1, -1.0), (1, 3, -1.0)][r];
    let (oa, ob) = ((ia / 2) * b.stride, (ib / 2) * b.stride);
    for (k, ch) in chans.enumerate() {
        s.load(x, g, b, ch);
        let [p0, p1, p2, p3] = &s.planes;
        let rows = [[p0, p1], [p2, p3]];
        for (t, col) in [(&mut s.even, 0), (&mut s.odd, 1)] {
            let (a, bb) = (&rows[ia % 2][col][oa..][..n + 1], &rows[ib % 2][col][ob..][..n + 1]);
            for (t, (a, bb)) in t.iter_mut().zip(a.iter().zip(bb)) {
                *t = a + sign * bb;
            }
        }
        // Along the row, tile t reads columns even[t], odd[t], even[t + 1], odd[t + 1].
        let (e0, e1, o0, o1) = (&s.even[..n], &s.even[1..], &s.odd[..n], &s.odd[1..]);
        let at = k * n;
        for (d, (a, bb)) in v[at..][..n].iter_mut().zip(e0.iter().zip(e1)) {
            *d = a - bb;
        }
        for (d, (a, bb)) in v[plane + at..][..n].iter_mut().zip(o0.iter().zip(e1)) {
            *d = a + bb;
        }
        for (d, (a, bb)) in v[2 * plane + at..][..n].iter_mut().zip(e1.iter().zip(o0)) {
            *d = a - bb;
        }
        for (d, (a, bb)) in v[3 * plane + at..][..n].iter_mut().zip(o0.iter().zip(o1)) {
            *d = a - bb;
        }
    }
}

/// `Aᵀ M A + bias` (then ReLU) of output channel `o` for the block, into `d` (the band of its
/// plane the block covers). `Aᵀ`'s rows are m0 + m1 + m2 and m1 − m2 − m3.
#[inline(always)]
fn transform_output(op: OutputOp<'_>) {
    let OutputOp { m, g, b, o, co, bias, relu, d } = op;
    let n = b.tiles;
    let row = |xi: usize| &m[(xi * co + o) * n..][..n];
    // Down the columns first, s[i][j] = (Aᵀ M)[i][j], then along the rows: y[i][jj].
    let mut s = vec![0.0f32; 8 * n];
    let (s0, s1) = s.split_at_mut(4 * n);
    for j in 0..4 {
        let (m0, m1, m2, m3) = (row(j), row(4 + j), row(8 + j), row(12 + j));
        for (t, ((a, bb), c)) in s0[j * n..][..n].iter_mut().zip(m0.iter().zip(m1).zip(m2)) {
            *t = a + bb + c;
        }
        for (t, ((bb, c), e)) in s1[j * n..][..n].iter_mut().zip(m1.iter().zip(m2).zip(m3)) {
            *t = bb - c - e;
        }
    }
    let mut y = vec![0.0f32; 4 * n];
    for (i, si) in [&*s0, &*s1].into_iter().enumerate() {
        let (q0, q1, q2, q3) = (&si[..n], &si[n..2 * n], &si[2 * n..3 * n], &si[3 * n..]);
        let (y0, y1) = y[2 * i * n..][..2 * n].split_at_mut(n);
        for (t, ((a, bb), c)) in y0.iter_mut().zip(q0.iter().zip(q1).zip(q2)) {
            *t = relu_if(a + bb + c + bias, relu);
        }
        for (t, ((bb, c), e)) in y1.iter_mut().zip(q1.iter().zip(q2).zip(q3)) {
            *t = relu_if(bb - c - e + bias, relu);
        }
    }
    let ow = g.ow;
    for i in 0..b.rows {
        for half in 0..2 {
            let r = 2 * i + half;
            if 2 * b.ty0 + r >= g.oh {
                break;
            }
            let (y0, y1) = (&y[(2 * half) * n + i * b.stride..][..g.tw], &y[(2 * half + 1) * n + i * b.stride..][..g.tw]);
            for (pair, (a, bb)) in d[r * ow..][..ow].chunks_mut(2).zip(y0.iter().zip(y1)) {
                pair[0] = *a;
                if let Some(p) = pair.get_mut(1) {
                    *p = *bb;
                }
            }
        }
    }
}

/// The weight gradient of [`conv2d`]: `∂w [co, c, 3, 3]`, summed over the images, of
/// `y = x ⊛ w + b` (`x [n, c, h, w]`, padding `pad`) given `gy = ∂y [n, co, oh, ow]`.
///
/// `Y` is linear in the transformed weights `U = G g Gᵀ`, so `∂U[ξ][o][c] = Σ_tiles (A ∂Y Aᵀ)[ξ] ·
/// (Bᵀ d B)[ξ]`: 16 GEMMs `[co, tiles] · [tiles, c]` on the forward's own input transform, then
/// `∂g = Gᵀ ∂U G`; 16 multiplies per (channel pair, tile) against the column path's 36. Output
/// positions past the edge (odd sides, the spare tile of each row) take a zero gradient. The four
/// groups of ξ run in parallel, each over the images and tiles in order, so the sums do not
/// depend on the number of threads.
pub fn weight_grad(x: &[f32], dims: [usize; 4], gy: &[f32], co: usize, pad: [(usize, usize); 2]) -> Vec<f32> {
    weight_grad_sized(x, dims, gy, co, pad, SIZES.chunk_floats)
}

fn weight_grad_sized(x: &[f32], dims: [usize; 4], gy: &[f32], co: usize, pad: [(usize, usize); 2], chunk_floats: usize) -> Vec<f32> {
    let [n, c, h, w] = dims;
    let g = Geom::new(dims, pad);
    let plane = g.oh * g.ow;
    assert!(x.len() >= n * c * h * w && gy.len() >= n * co * plane, "winograd::weight_grad: a slice is shorter than its shape");
    let mut du = vec![0.0f32; XI * co * c];
    if n > 0 && plane > 0 && c > 0 {
        // Blocks of tile rows whose transformed output gradient (4·co per tile) stays near 1 MiB:
        // the GEMMs' inner dimension is the block's tiles, so long blocks waste nothing.
        let rows = (chunk_floats / (4 * co.max(1) * (g.tw + 1))).clamp(1, g.th);
        du.par_chunks_mut(4 * co * c).enumerate().for_each(|(r, dur)| {
            for b in 0..n {
                let (xb, gb) = (&x[b * c * h * w..][..c * h * w], &gy[b * co * plane..][..co * plane]);
                for ty0 in (0..g.th).step_by(rows) {
                    let band = Band::new(&g, ty0, (ty0 + rows).min(g.th));
                    let tiles = band.tiles;
                    let z = transform_output_grad(gb, &g, &band, co, r);
                    let cb = (chunk_floats / (4 * tiles)).clamp(1, c);
                    let mut v = vec![0.0f32; 4 * cb * tiles];
                    let mut scratch = Scratch::new(&band);
                    for c0 in (0..c).step_by(cb) {
                        let nc = cb.min(c - c0);
                        let v = &mut v[..4 * nc * tiles];
                        super::direct::widest(InputOp { x: xb, g: &g, b: &band, r, chans: c0..c0 + nc, v: &mut *v, s: &mut scratch });
                        for j in 0..4 {
                            let p = Product { m: co, n: nc, k: tiles, lhs_rs: tiles, rhs_rs: tiles, out_rs: c, rhs_transposed: true, accumulate: true, threaded: false };
                            matmul_f32_strided(p, &z[j * co * tiles..][..co * tiles], &v[j * nc * tiles..][..nc * tiles], &mut dur[j * co * c + c0..]);
                        }
                    }
                }
            }
        });
    }
    // ∂g = Gᵀ ∂U G, along each (ξ, o) row of ∂U (contiguous in c); Gᵀ's rows are
    // (1, ½, ½, 0), (0, ½, −½, 0), (0, ½, ½, 1).
    let gt = [[1.0f32, 0.5, 0.5, 0.0], [0.0, 0.5, -0.5, 0.0], [0.0, 0.5, 0.5, 1.0]];
    let mut dw = vec![0.0f32; co * c * 9];
    let mut t = vec![0.0f32; 12 * c];
    let mut e = vec![0.0f32; c];
    for (o, dwo) in dw.chunks_exact_mut(c * 9).enumerate() {
        // t[a][j] = Σ_i Gᵀ[a][i] ∂U[4i + j][o].
        t.fill(0.0);
        for (a, ga) in gt.iter().enumerate() {
            for j in 0..4 {
                let tj = &mut t[(4 * a + j) * c..][..c];
                for (i, &gi) in ga.iter().enumerate().filter(|(_, g)| **g != 0.0) {
                    tj.iter_mut().zip(&du[((4 * i + j) * co + o) * c..][..c]).for_each(|(d, v)| *d += gi * v);
                }
            }
        }
        // ∂g[a][b] = Σ_j t[a][j] Gᵀ[b][j].
        for a in 0..3 {
            for (bb, gb) in gt.iter().enumerate() {
                e.fill(0.0);
                for (j, &gj) in gb.iter().enumerate().filter(|(_, g)| **g != 0.0) {
                    e.iter_mut().zip(&t[(4 * a + j) * c..][..c]).for_each(|(d, v)| *d += gj * v);
                }
                for (ch, v) in e.iter().enumerate() {
                    dwo[ch * 9 + 3 * a + bb] = *v;
                }
            }
        }
    }
    dw
}

/// Row `r` of `A ∂Y Aᵀ` (ξ = 4r + j) for every tile of the band and output channel, `[j][o][t]`;
/// zero where a tile's output lies past the edge. `A`'s rows are (1, 0), (1, 1), (1, −1), (0, −1).
fn transform_output_grad(gy: &[f32], g: &Geom, b: &Band, co: usize, r: usize) -> Vec<f32> {
    let n = b.tiles;
    let [a0, a1] = [[1.0f32, 0.0], [1.0, 1.0], [1.0, -1.0], [0.0, -1.0]][r];
    let mut z = vec![0.0f32; 4 * co * n];
    // p[l][t] = a0·∂Y[0][l] + a1·∂Y[1][l] of tile t.
    let mut p = [vec![0.0f32; n], vec![0.0f32; n]];
    for o in 0..co {
        p.iter_mut().for_each(|q| q.fill(0.0));
        for i in 0..b.rows {
            for (k, a) in [(0, a0), (1, a1)] {
                let oy = 2 * (b.ty0 + i) + k;
                if a == 0.0 || oy >= g.oh {
                    continue;
                }
                let src = &gy[(o * g.oh + oy) * g.ow..][..g.ow];
                let at = i * b.stride;
                for (tx, pair) in src.chunks(2).enumerate() {
                    p[0][at + tx] += a * pair[0];
                    if let Some(v) = pair.get(1) {
                        p[1][at + tx] += a * v;
                    }
                }
            }
        }
        // Then along the row: z_j = A[j][0]·p0 + A[j][1]·p1.
        for (j, [c0, c1]) in [[1.0f32, 0.0], [1.0, 1.0], [1.0, -1.0], [0.0, -1.0]].into_iter().enumerate() {
            for (d, (u, v)) in z[(j * co + o) * n..][..n].iter_mut().zip(p[0].iter().zip(&p[1])) {
                *d = c0 * u + c1 * v;
            }
        }
    }
    z
}

#[inline(always)]
fn relu_if(v: f32, on: bool) -> f32 {
    if on {
        v.max(0.0)
    } else {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The direct sum, in f64.
    fn naive(x: &[f32], [n, c, h, w]: [usize; 4], wt: &[f32], bias: &[f32], co: usize, pad: [(usize, usize); 2]) -> Vec<f32> {
        let g = Geom::new([n, c, h, w], pad);
        let mut out = vec![0.0f32; n * co * g.oh * g.ow];
        for b in 0..n {
            for o in 0..co {
                for r in 0..g.oh {
                    for col in 0..g.ow {
                        let mut s = bias[o] as f64;
                        for ch in 0..c {
                            for i in 0..3 {
                                for j in 0..3 {
                                    let (y, xx) = ((r + i) as isize - pad[0].0 as isize, (col + j) as isize - pad[1].0 as isize);
                                    if y >= 0 && xx >= 0 && (y as usize) < h && (xx as usize) < w {
                                        s += (x[((b * c + ch) * h + y as usize) * w + xx as usize] * wt[((o * c + ch) * 3 + i) * 3 + j]) as f64;
                                    }
                                }
                            }
                        }
                        out[((b * co + o) * g.oh + r) * g.ow + col] = s as f32;
                    }
                }
            }
        }
        out
    }

    /// (input dims, output channels, padding): odd and even sides, asymmetric padding, no
    /// padding, several images, many rows of tiles, a single tile.
    const SHAPES: &[([usize; 4], usize, [(usize, usize); 2])] = &[
        ([2, 5, 7, 9], 3, [(1, 1), (1, 1)]),
        ([1, 4, 10, 6], 2, [(0, 0), (0, 0)]),
        ([1, 3, 9, 8], 5, [(2, 0), (0, 2)]),
        ([1, 20, 40, 37], 17, [(1, 1), (1, 1)]),
        ([3, 20, 13, 12], 17, [(1, 1), (1, 1)]),
        ([3, 2, 3, 3], 1, [(1, 1), (1, 1)]),
    ];

    fn values(len: usize, seed: u32) -> Vec<f32> {
        (0..len).map(|i| (((i as u32).wrapping_mul(2654435761).wrapping_add(seed) >> 9) % 2001) as f32 / 1000.0 - 1.0).collect()
    }

    #[test]
    fn matches_the_direct_sum_on_odd_sizes_and_uneven_padding() {
        for &(dims, co, pad) in SHAPES {
            let [n, c, h, w] = dims;
            let x = values(n * c * h * w, 7);
            let wt = values(co * c * 9, 11);
            let bias = values(co, 3);
            let weights = Weights::from_slices(&wt, &bias, co, c);
            let g = Geom::new(dims, pad);
            // The shipped sizes, and tiny ones: many blocks of tile rows, many channel chunks.
            for (relu, sizes) in [(false, SIZES), (true, SIZES), (false, Sizes { chunk_floats: 64, min_tiles: 4 })] {
                let mut out = vec![f32::NAN; n * co * g.oh * g.ow];
                conv2d_into_sized(&x, dims, &weights, pad, relu, &mut out, co * g.oh * g.ow, sizes);
                let want = naive(&x, dims, &wt, &bias, co, pad);
                let worst = out
                    .iter()
                    .zip(&want)
                    .map(|(a, b)| (a - if relu { b.max(0.0) } else { *b }).abs())
                    .fold(0.0f32, f32::max);
                assert!(worst < 1e-4 * (c as f32), "{dims:?} co {co} pad {pad:?} relu {relu} {sizes:?}: off by {worst}");
            }
        }
    }

    /// `∂w[o][c][i][j] = Σ gy[b][o][r][col] · x[b][c][r + i − pt][col + j − pl]`, in f64.
    fn naive_weight_grad(x: &[f32], [n, c, h, w]: [usize; 4], gy: &[f32], co: usize, pad: [(usize, usize); 2]) -> Vec<f32> {
        let g = Geom::new([n, c, h, w], pad);
        let mut dw = vec![0.0f32; co * c * 9];
        for o in 0..co {
            for ch in 0..c {
                for i in 0..3 {
                    for j in 0..3 {
                        let mut s = 0.0f64;
                        for b in 0..n {
                            for r in 0..g.oh {
                                for col in 0..g.ow {
                                    let (y, xx) = ((r + i) as isize - pad[0].0 as isize, (col + j) as isize - pad[1].0 as isize);
                                    if y >= 0 && xx >= 0 && (y as usize) < h && (xx as usize) < w {
                                        s += (gy[((b * co + o) * g.oh + r) * g.ow + col] * x[((b * c + ch) * h + y as usize) * w + xx as usize]) as f64;
                                    }
                                }
                            }
                        }
                        dw[((o * c + ch) * 3 + i) * 3 + j] = s as f32;
                    }
                }
            }
        }
        dw
    }

    #[test]
    fn weight_gradient_matches_the_direct_sum() {
        for &(dims, co, pad) in SHAPES {
            let [n, c, h, w] = dims;
            let g = Geom::new(dims, pad);
            let x = values(n * c * h * w, 13);
            let gy = values(n * co * g.oh * g.ow, 17);
            let want = naive_weight_grad(&x, dims, &gy, co, pad);
            // The shipped chunk, and a tiny one: a block per tile row, a chunk per channel.
            for chunk in [SIZES.chunk_floats, 16] {
                let got = weight_grad_sized(&x, dims, &gy, co, pad, chunk);
                let worst = got.iter().zip(&want).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
                let terms = (n * g.oh * g.ow) as f32;
                assert!(worst < 1e-5 * terms, "{dims:?} co {co} pad {pad:?} chunk {chunk}: off by {worst}");
            }
        }
    }

    #[test]
    fn writes_into_a_wider_buffer_and_leaves_the_rest() {
        let dims = [2, 3, 6, 5];
        let (co, pad) = (2, [(1, 1), (1, 1)]);
        let x = values(2 * 3 * 30, 5);
        let wt = values(co * 3 * 9, 1);
        let weights = Weights::from_slices(&wt, &[0.5, -0.5], co, 3);
        let plane = 30;
        // Each image's slot holds 3 planes; the output takes the last 2 of each.
        let mut buf = vec![9.0f32; 2 * 3 * plane];
        conv2d_into(&x, dims, &weights, pad, false, &mut buf[plane..], 3 * plane);
        let want = naive(&x, dims, &wt, &[0.5, -0.5], co, pad);
        for b in 0..2 {
            assert!(buf[b * 3 * plane..][..plane].iter().all(|&v| v == 9.0), "image {b}'s first plane was touched");
            for (a, w) in buf[(b * 3 + 1) * plane..][..2 * plane].iter().zip(&want[b * 2 * plane..][..2 * plane]) {
                assert!((a - w).abs() < 1e-4, "{a} against {w}");
            }
        }
    }
}
