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
    matmul_f32_strided(Product { m, n, k, lhs_rs: k, rhs_rs: n, out_rs: n, rhs_transposed: false, accumulate: false, threaded }, lhs, rhs, out);
}

/// The shape and layout of one product for [`matmul_f32_strided`].
#[derive(Clone, Copy, Debug)]
pub struct Product {
    pub m: usize,
    pub n: usize,
    pub k: usize,
    /// Row strides (elements) of `lhs [m, k]`, `rhs [k, n]` and `out [m, n]`; columns are
    /// contiguous. A submatrix's row stride is its parent's width.
    pub lhs_rs: usize,
    pub rhs_rs: usize,
    pub out_rs: usize,
    /// `rhs` is stored as its transpose, `[n, k]` with row stride `rhs_rs`: element `(l, j)`
    /// of `rhs` at `j·rhs_rs + l`.
    pub rhs_transposed: bool,
    /// `out += lhs · rhs` instead of `out = lhs · rhs`.
    pub accumulate: bool,
    /// Let the GEMM split the product over the rayon pool.
    pub threaded: bool,
}

/// `out (+)= lhs · rhs` on row-major matrices with row strides (see [`Product`]).
///
/// # Panics
/// When a slice is shorter than its shape and stride say, or `out`'s rows would overlap
/// (`out_rs < n`).
pub fn matmul_f32_strided(p: Product, lhs: &[f32], rhs: &[f32], out: &mut [f32]) {
    let Product { m, n, k, lhs_rs, rhs_rs, out_rs, rhs_transposed, accumulate, threaded } = p;
    if m == 0 || n == 0 {
        return;
    }
    // The last element a row-major [rows, cols] matrix with row stride rs touches, plus one.
    let span = |rows: usize, cols: usize, rs: usize| if rows == 0 || cols == 0 { 0 } else { (rows - 1) * rs + cols };
    assert!(
        lhs.len() >= span(m, k, lhs_rs) && rhs.len() >= if rhs_transposed { span(n, k, rhs_rs) } else { span(k, n, rhs_rs) } && out.len() >= span(m, n, out_rs),
        "matmul_f32: a slice is shorter than [{m}, {k}] · [{k}, {n}] with row strides {lhs_rs}, {rhs_rs}, {out_rs}"
    );
    assert!(out_rs >= n, "matmul_f32: output rows of {n} with a row stride of {out_rs} overlap");
    let parallelism = if threaded { gemm::Parallelism::Rayon(0) } else { gemm::Parallelism::None };
    // (column, row) strides of rhs as `gemm` takes them.
    let (rhs_cs, rhs_rs) = if rhs_transposed { (rhs_rs as isize, 1) } else { (1, rhs_rs as isize) };
    // SAFETY: with the lengths checked above, every element `gemm` touches — lhs[i·lhs_rs + l],
    // rhs[l·rhs_rs + j] (or rhs[j·rhs_rs + l] when transposed) and out[i·out_rs + j] for i < m,
    // j < n, l < k (column stride 1) — lies
    // inside its slice; out_rs ≥ n makes those output elements distinct, so the GEMM's threads
    // never write one element twice; `out` is a unique borrow, so it aliases neither input.
    // With `read_dst` the old contents of `out` (initialised f32s) are read and kept (alpha 1);
    // without, they are never read.
    unsafe {
        gemm::gemm(
            m,
            n,
            k,
            out.as_mut_ptr(),
            1,
            out_rs as isize,
            accumulate,
            lhs.as_ptr(),
            1,
            lhs_rs as isize,
            rhs.as_ptr(),
            rhs_cs,
            rhs_rs,
            1.0f32,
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
    use super::{matmul_f32, matmul_f32_strided, Product};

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
    fn accumulates_a_strided_submatrix_product() {
        // lhs is the middle two columns of a 3×4 matrix; out is 3×2 inside rows of 3.
        let lhs = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0];
        let rhs = [1.0, 0.0, 0.0, 1.0];
        let mut out = [100.0f32; 9];
        let p = Product { m: 3, n: 2, k: 2, lhs_rs: 4, rhs_rs: 2, out_rs: 3, rhs_transposed: false, accumulate: true, threaded: false };
        matmul_f32_strided(p, &lhs[1..], &rhs, &mut out);
        assert_eq!(out, [102.0, 103.0, 100.0, 106.0, 107.0, 100.0, 110.0, 111.0, 100.0]);
    }

    #[test]
    fn reads_a_transposed_right_hand_side() {
        // rhs [2, 3] = [[1, 2, 3], [4, 5, 6]] stored as its transpose [3, 2] inside rows of 4.
        let rhs_t = [1.0, 4.0, -1.0, -1.0, 2.0, 5.0, -1.0, -1.0, 3.0, 6.0];
        let lhs = [1.0, 10.0];
        let mut out = [0.0f32; 3];
        let p = Product { m: 1, n: 3, k: 2, lhs_rs: 2, rhs_rs: 4, out_rs: 3, rhs_transposed: true, accumulate: false, threaded: false };
        matmul_f32_strided(p, &lhs, &rhs_t, &mut out);
        assert_eq!(out, [41.0, 52.0, 63.0]);
    }

    #[test]
    #[should_panic(expected = "shorter")]
    fn refuses_a_short_slice() {
        let mut out = vec![0.0f32; 3];
        matmul_f32(2, 2, 2, &[1.0; 4], &[1.0; 4], &mut out, false);
    }
}
