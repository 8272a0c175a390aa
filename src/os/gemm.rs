//! A checked face on the `gemm` crate's matrix product (the GEMM Burn's CPU backend runs), so
//! the nets' host kernels can call it on plain slices and choose its threading per call: Burn's
//! `matmul` threads every product above 192³ multiply-adds, also inside the kernels' own
//! parallel bands, where the two levels of threads only contend.

/// `out [m, n] = lhs [m, k] · rhs [k, n]`, all row-major and contiguous; `threaded` lets the GEMM
/// split the product over the rayon pool.
///
/// # Panics
/// When a slice is shorter than its shape says.
pub fn matmul_f32(m: usize, n: usize, k: usize, lhs: &[f32], rhs: &[f32], out: &mut [f32], threaded: bool) {
    assert!(lhs.len() >= m * k && rhs.len() >= k * n && out.len() >= m * n, "matmul_f32: a slice is shorter than [{m}, {k}] · [{k}, {n}]");
    if m == 0 || n == 0 {
        return;
    }
    let parallelism = if threaded { gemm::Parallelism::Rayon(0) } else { gemm::Parallelism::None };
    // SAFETY: with the lengths checked above, every element `gemm` touches — lhs[i·k + l],
    // rhs[l·n + j] and out[i·n + j] for i < m, j < n, l < k (column stride 1, row strides k, n
    // and n) — lies inside its slice; `out` is a unique borrow, so it aliases neither input;
    // `read_dst = false` means `out`'s old contents (any f32) are never read.
    unsafe {
        gemm::gemm(
            m,
            n,
            k,
            out.as_mut_ptr(),
            1,
            n as isize,
            false,
            lhs.as_ptr(),
            1,
            k as isize,
            rhs.as_ptr(),
            1,
            n as isize,
            0.0f32,
            1.0f32,
            false,
            false,
            false,
            parallelism,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::matmul_f32;

    #[test]
    fn matches_the_schoolbook_product_threaded_or_not() {
        let (m, n, k) = (7, 300, 13);
        let lhs: Vec<f32> = (0..m * k).map(|i| ((i * 37 % 11) as f32 - 5.0) * 0.25).collect();
        let rhs: Vec<f32> = (0..k * n).map(|i| ((i * 13 % 17) as f32 - 8.0) * 0.5).collect();
        let mut want = vec![0.0f32; m * n];
        for i in 0..m {
            for j in 0..n {
                want[i * n + j] = (0..k).map(|l| lhs[i * k + l] * rhs[l * n + j]).sum();
            }
        }
        for threaded in [false, true] {
            let mut out = vec![f32::NAN; m * n];
            matmul_f32(m, n, k, &lhs, &rhs, &mut out, threaded);
            let worst = out.iter().zip(&want).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
            assert!(worst < 1e-4, "threaded {threaded}: off by {worst}");
        }
    }

    #[test]
    #[should_panic(expected = "shorter")]
    fn refuses_a_short_slice() {
        let mut out = vec![0.0f32; 3];
        matmul_f32(2, 2, 2, &[1.0; 4], &[1.0; 4], &mut out, false);
    }
}
