//! Max pooling on the host (inference on the CPU's Flex device): output rows in parallel, and
//! for the non-overlapping windows every net here uses without padding (`k == stride`), the
//! window's rows reduced first, element by element (which vectorises), then across the row.

use burn::tensor::Tensor;
use rayon::prelude::*;

use super::host::{slice, tensor, values};

/// Output values a pool job makes at least: below this, a job costs more than it saves.
const JOB_FLOATS: usize = 1 << 14;

/// Max pooling of `x [n, c, h, w]`, kernel `k`, stride, `-inf` padding: what Burn's
/// `max_pool2d` gives, bit for bit.
pub fn max_pool2d(x: Tensor<4>, k: usize, stride: usize, pad: usize) -> Tensor<4> {
    let device = x.device();
    let [n, c, h, w] = x.dims();
    let out_side = |side: usize| if side + 2 * pad < k { 0 } else { (side + 2 * pad - k) / stride + 1 };
    let (oh, ow) = (out_side(h), out_side(w));
    if n * c * oh * ow == 0 {
        return tensor(Vec::new(), [n, c, oh, ow], &device);
    }
    let data = values(x);
    let x = slice(&data);
    // Zeros come from the allocator as fresh pages; every value is written below.
    let mut out = vec![0.0f32; n * c * oh * ow];
    // Jobs of whole output rows; a row knows its plane and its row in the plane.
    let rows_per_job = (JOB_FLOATS / ow).max(1);
    out.par_chunks_mut(rows_per_job * ow).enumerate().for_each(|(job, dst)| {
        let mut strip = vec![f32::NEG_INFINITY; w];
        for (i, drow) in dst.chunks_exact_mut(ow).enumerate() {
            let row = job * rows_per_job + i;
            let plane = &x[(row / oh) * h * w..][..h * w];
            pool_row(plane, [h, w], row % oh, k, stride, pad, drow, &mut strip);
        }
    });
    tensor(out, [n, c, oh, ow], &device)
}

/// Output row `r` of one plane into `drow`; `strip` is scratch of width `w`.
#[allow(clippy::too_many_arguments)]
fn pool_row(plane: &[f32], [h, w]: [usize; 2], r: usize, k: usize, stride: usize, pad: usize, drow: &mut [f32], strip: &mut [f32]) {
    let r0 = (r * stride) as isize - pad as isize;
    let rows = (r0.max(0) as usize)..((r0 + k as isize).max(0) as usize).min(h);
    if pad == 0 && stride == k {
        // The window's rows, element by element, then each run of k across.
        let mut rows = rows.map(|sr| &plane[sr * w..][..w]);
        let first = rows.next().expect("a window without padding has rows");
        strip.copy_from_slice(first);
        for src in rows {
            for (s, v) in strip.iter_mut().zip(src) {
                *s = s.max(*v);
            }
        }
        for (d, win) in drow.iter_mut().zip(strip.chunks_exact(k)) {
            *d = win.iter().fold(f32::NEG_INFINITY, |m, v| m.max(*v));
        }
        return;
    }
    drow.fill(f32::NEG_INFINITY);
    for sr in rows {
        let srow = &plane[sr * w..][..w];
        for (cix, d) in drow.iter_mut().enumerate() {
            let c0 = (cix * stride) as isize - pad as isize;
            let lo = c0.max(0) as usize;
            let hi = ((c0 + k as isize).max(0) as usize).min(w);
            *d = srow[lo..hi].iter().fold(*d, |m, v| m.max(*v));
        }
    }
}
