//! The fast convolution paths agree with Burn's stock ops (values and gradients).

use burn::tensor::{Device, Tensor, TensorData};
use graspsim::nets::ops::{conv_transpose2d, conv_transpose2d_fast, conv_transpose2d_stock, ConvTSpec};
use graspsim::nets::Kernels;
use rand::{Rng, SeedableRng};

fn rand_t<const D: usize>(shape: [usize; D], seed: u64, d: &Device) -> Tensor<D> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let n = shape.iter().product();
    let v: Vec<f32> = (0..n).map(|_| rng.gen_range(-1.0..1.0)).collect();
    Tensor::from_data(TensorData::new(v, shape), d)
}

fn max_abs_diff(a: Tensor<4>, b: Tensor<4>) -> f32 {
    assert_eq!(a.dims(), b.dims());
    let a = a.into_data().try_into_vec::<f32>().unwrap();
    let b = b.into_data().try_into_vec::<f32>().unwrap();
    a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f32::max)
}

// (cin, cout, k, stride, padding, output_padding, input side): GG-CNN's, HGG-CNN's and odd cases.
const CASES: &[(usize, usize, usize, usize, usize, usize, usize)] = &[
    (8, 8, 3, 2, 1, 1, 7),
    (8, 16, 5, 2, 2, 1, 9),
    (16, 32, 9, 3, 3, 1, 10),
    (6, 5, 3, 1, 1, 0, 8),
    (3, 4, 4, 2, 1, 0, 5),
    (2, 3, 7, 3, 0, 2, 6),
];

#[test]
fn subpixel_transposed_conv_matches_stock() {
    let d = Device::flex();
    for (i, &(cin, cout, k, s, p, op, n)) in CASES.iter().enumerate() {
        let x = rand_t([2, cin, n, n + 1], 10 + i as u64, &d);
        let w = rand_t([cin, cout, k, k], 20 + i as u64, &d);
        let b = rand_t([cout], 30 + i as u64, &d);
        let spec = ConvTSpec { stride: s, padding: p, output_padding: op, relu: false };
        let a = conv_transpose2d_fast(x.clone(), w.clone(), b.clone(), spec);
        let r = conv_transpose2d_stock(x, w, b, spec);
        let diff = max_abs_diff(a, r);
        assert!(diff < 1e-4, "case {i}: max abs diff {diff}");
    }
}

/// Every training path: the custom autodiff ops on the host (`Fast`) and Burn's autodiff of the
/// Burn-op formulations (`FastBurnOps`).
const TRAINING: [Kernels; 2] = [Kernels::Fast, Kernels::FastBurnOps];

#[test]
fn subpixel_transposed_conv_gradients_match_stock() {
    let d = Device::flex().autodiff();
    for kernels in TRAINING {
        for (i, &(cin, cout, k, s, p, op, n)) in CASES.iter().enumerate() {
            // ReLU on every other case: the custom op's mask.
            let spec = ConvTSpec { stride: s, padding: p, output_padding: op, relu: i % 2 == 1 };
            let mk = || {
                (
                    rand_t([2, cin, n, n + 1], 40 + i as u64, &d).require_grad(),
                    rand_t([cin, cout, k, k], 50 + i as u64, &d).require_grad(),
                    rand_t([cout], 60 + i as u64, &d).require_grad(),
                )
            };
            let (x1, w1, b1) = mk();
            let (x2, w2, b2) = mk();
            let y1 = kernels.run(|| conv_transpose2d(x1.clone(), w1.clone(), b1.clone(), spec));
            let y2 = Kernels::Stock.run(|| conv_transpose2d(x2.clone(), w2.clone(), b2.clone(), spec));
            assert!(max_abs_diff(y1.clone(), y2.clone()) < 1e-4, "{kernels:?} case {i}: outputs differ");
            let g1 = (y1.clone() * y1).sum().backward();
            let g2 = (y2.clone() * y2).sum().backward();
            let gx = max_abs_diff(x1.grad(&g1).unwrap(), x2.grad(&g2).unwrap());
            let gw = max_abs_diff(w1.grad(&g1).unwrap(), w2.grad(&g2).unwrap());
            let gb = max_abs_diff(
                b1.grad(&g1).unwrap().reshape([1, 1, 1, cout]),
                b2.grad(&g2).unwrap().reshape([1, 1, 1, cout]),
            );
            let scale = 1.0 + w2.grad(&g2).unwrap().abs().max().into_scalar::<f32>();
            assert!(
                gx / scale < 1e-4 && gw / scale < 1e-4 && gb / scale < 1e-4,
                "{kernels:?} case {i}: grad diffs x {gx} w {gw} b {gb}"
            );
        }
    }
}

use graspsim::nets::ops::{choose_path, conv2d, conv2d_fast, conv2d_stock, ConvPath, ConvSpec};

// (cin, cout, k, stride, padding, dilation, side): one per path and GG-CNN/GG-CNN2 layer kind.
const CONV_CASES: &[(usize, usize, usize, usize, usize, usize, usize)] = &[
    (1, 8, 9, 3, 3, 1, 20),  // GG-CNN conv1: im2col
    (32, 4, 2, 1, 0, 1, 11), // fused heads: shift
    (3, 5, 3, 1, 1, 2, 9),   // dilated im2col
    (16, 8, 5, 2, 2, 1, 12), // GG-CNN conv2: polyphase
    (12, 6, 5, 3, 1, 1, 13), // polyphase, odd sizes
    (16, 16, 5, 1, 2, 1, 10), // small side: backend
    (12, 4, 5, 1, 2, 1, 100), // GG-CNN2 f2-like: space-to-depth
    (8, 3, 7, 1, 3, 1, 100),  // space-to-depth, k=7
    (16, 4, 1, 1, 0, 1, 7),  // 1x1
    (16, 8, 5, 1, 4, 2, 40),  // dilated, input-heavy: backend (on the host: three bands of columns)
    (64, 48, 3, 1, 1, 1, 11), // Winograd forward, input gradient and weight gradient (dense-block-like)
    (48, 64, 3, 1, 1, 1, 10), // the same with more output than input channels
];

#[test]
fn fast_convolutions_match_stock() {
    let d = Device::flex();
    let mut paths = Vec::new();
    for (i, &(cin, cout, k, s, p, dil, n)) in CONV_CASES.iter().enumerate() {
        paths.push(choose_path(cin, cout, k, s, dil, (n * n) / (s * s)));
        let x = rand_t([2, cin, n, n + 2], 70 + i as u64, &d);
        let w = rand_t([cout, cin, k, k], 80 + i as u64, &d);
        let b = rand_t([cout], 90 + i as u64, &d);
        let spec = ConvSpec { stride: s, padding: p, dilation: dil, relu: false };
        let diff = max_abs_diff(conv2d_fast(x.clone(), w.clone(), b.clone(), spec), conv2d_stock(x, w, b, spec));
        assert!(diff < 1e-4, "conv case {i}: max abs diff {diff}");
    }
    for p in [ConvPath::Im2col, ConvPath::Shift, ConvPath::Backend, ConvPath::Polyphase, ConvPath::SpaceToDepth] {
        assert!(paths.contains(&p), "no case takes {p:?}");
    }
}

#[test]
fn fast_convolution_gradients_match_stock() {
    let d = Device::flex().autodiff();
    for kernels in TRAINING {
        for (i, &(cin, cout, k, s, p, dil, n)) in CONV_CASES.iter().enumerate() {
            let spec = ConvSpec { stride: s, padding: p, dilation: dil, relu: i % 2 == 0 };
            // The first case's input needs no gradient, as a net's input image does.
            let x_grad = i != 0;
            let mk = || {
                let x = rand_t([2, cin, n, n + 1], 100 + i as u64, &d);
                (
                    if x_grad { x.require_grad() } else { x },
                    rand_t([cout, cin, k, k], 110 + i as u64, &d).require_grad(),
                    rand_t([cout], 120 + i as u64, &d).require_grad(),
                )
            };
            let (x1, w1, b1) = mk();
            let (x2, w2, b2) = mk();
            let y1 = kernels.run(|| conv2d(x1.clone(), w1.clone(), b1.clone(), spec));
            let y2 = Kernels::Stock.run(|| conv2d(x2.clone(), w2.clone(), b2.clone(), spec));
            assert!(max_abs_diff(y1.clone(), y2.clone()) < 1e-4, "{kernels:?} conv case {i}: outputs differ");
            let g1 = (y1.clone() * y1).sum().backward();
            let g2 = (y2.clone() * y2).sum().backward();
            let scale = 1.0 + w2.grad(&g2).unwrap().abs().max().into_scalar::<f32>();
            let gx = match x_grad {
                true => max_abs_diff(x1.grad(&g1).unwrap(), x2.grad(&g2).unwrap()) / scale,
                false => {
                    assert!(x1.grad(&g1).is_none(), "{kernels:?}: a gradient for an input that needs none");
                    0.0
                }
            };
            let gw = max_abs_diff(w1.grad(&g1).unwrap(), w2.grad(&g2).unwrap()) / scale;
            let gb = max_abs_diff(
                b1.grad(&g1).unwrap().reshape([1, 1, 1, cout]),
                b2.grad(&g2).unwrap().reshape([1, 1, 1, cout]),
            ) / scale;
            assert!(
                gx < 1e-4 && gw < 1e-4 && gb < 1e-4,
                "{kernels:?} conv case {i}: grad diffs x {gx} w {gw} b {gb}"
            );
        }
    }
}

/// The direct convolution (`nets::direct`) against Burn's conv: odd channel counts (not a
/// multiple of its 4-channel blocks), widths that are not whole strips, dilation, asymmetric
/// padding, ReLU, two images.
#[test]
fn direct_convolution_matches_stock() {
    use burn::tensor::module::conv2d;
    use burn::tensor::ops::ConvOptions;
    let d = Device::flex();
    // (cin, cout, k, pad ((top, bottom), (left, right)), dilation, h, w)
    let cases: &[(usize, usize, usize, [(usize, usize); 2], usize, usize, usize)] = &[
        (1, 16, 11, [(5, 5), (5, 5)], 1, 23, 37),
        (16, 16, 5, [(2, 2), (2, 2)], 1, 20, 61),
        (16, 32, 5, [(4, 4), (4, 4)], 2, 19, 19),
        (3, 5, 3, [(1, 0), (0, 2)], 1, 9, 13),
        (7, 6, 5, [(8, 8), (8, 8)], 4, 11, 30),
        (2, 3, 4, [(0, 0), (0, 0)], 1, 8, 9),
        (4, 4, 3, [(1, 1), (1, 1)], 1, 3, 1),
    ];
    for (i, &(cin, cout, k, pad, dil, h, w)) in cases.iter().enumerate() {
        let x = rand_t([2, cin, h, w], 110 + i as u64, &d);
        let wt = rand_t([cout, cin, k, k], 120 + i as u64, &d);
        let b = rand_t([cout], 130 + i as u64, &d);
        for relu in [false, true] {
            let got = graspsim::nets::direct::conv2d_direct(x.clone(), wt.clone(), b.clone(), pad, dil, relu);
            let mut want = conv2d(x.clone(), wt.clone(), Some(b.clone()), ConvOptions::new_with_padding([1, 1], pad, [dil, dil], 1));
            if relu {
                want = burn::tensor::activation::relu(want);
            }
            let diff = max_abs_diff(got, want);
            assert!(diff < 1e-4, "direct case {i} (relu {relu}): max abs diff {diff}");
        }
    }
}

/// The Winograd F(2×2, 3×3) path, reached through `ops::conv2d` and `ops::conv2d_padded` (the
/// shapes `winograd::takes`), equals Burn's convolution: odd and even sides, asymmetric padding.
#[test]
fn winograd_convolution_matches_stock() {
    use burn::tensor::module::conv2d;
    use burn::tensor::ops::ConvOptions;
    use graspsim::nets::ops::{self, ConvSpec};
    let d = Device::flex();
    // (cin, cout, pad ((top, bottom), (left, right)), h, w)
    let cases: &[(usize, usize, [(usize, usize); 2], usize, usize)] =
        &[(32, 48, [(1, 1), (1, 1)], 25, 25), (40, 64, [(0, 2), (2, 1)], 13, 30), (64, 48, [(0, 0), (0, 0)], 12, 13)];
    for (i, &(cin, cout, pad, h, w)) in cases.iter().enumerate() {
        assert!(graspsim::nets::winograd::takes(cin, cout, 3, 1, 1, (h + pad[0].0 + pad[0].1 - 2) * (w + pad[1].0 + pad[1].1 - 2)), "case {i} would not take the Winograd path");
        let x = rand_t([2, cin, h, w], 210 + i as u64, &d);
        let wt = rand_t([cout, cin, 3, 3], 220 + i as u64, &d);
        let b = rand_t([cout], 230 + i as u64, &d);
        let want = conv2d(x.clone(), wt.clone(), Some(b.clone()), ConvOptions::new_with_padding([1, 1], pad, [1, 1], 1));
        let got = ops::conv2d_padded(x.clone(), wt.clone(), b.clone(), 1, pad, 1);
        // Sums of 9·cin products of values in [-1, 1]: the error grows with them.
        let diff = max_abs_diff(got, want.clone());
        assert!(diff < 1e-4 * cin as f32, "winograd case {i}: max abs diff {diff}");
        if pad[0].0 == pad[0].1 && pad[1].0 == pad[1].1 && pad[0] == pad[1] {
            let spec = ConvSpec { stride: 1, padding: pad[0].0, dilation: 1, relu: true };
            let diff = max_abs_diff(ops::conv2d(x, wt, b, spec), burn::tensor::activation::relu(want));
            assert!(diff < 1e-4 * cin as f32, "winograd case {i} with ReLU: max abs diff {diff}");
        }
    }
}

/// The host's separable bilinear resampling equals the matrix-product formulation (which the
/// autodiff device runs), upsampling by two and to odd sizes.
#[test]
fn host_resampling_matches_the_matrix_products() {
    use graspsim::nets::ggcnn2::resize_align_corners;
    let d = Device::flex();
    let ad = Device::flex().autodiff();
    for (i, &(h, w, oh, ow)) in [(7, 9, 14, 18), (75, 75, 150, 150), (5, 4, 13, 3), (1, 6, 4, 11)].iter().enumerate() {
        let x = rand_t([2, 3, h, w], 140 + i as u64, &d);
        let host = resize_align_corners(x.clone(), [oh, ow]);
        let burn_ops = resize_align_corners(Tensor::<4>::from_data(x.into_data(), &ad), [oh, ow]);
        let diff = max_abs_diff(host, Tensor::from_data(burn_ops.into_data(), &d));
        assert!(diff < 1e-5, "case {i}: max abs diff {diff}");
    }
}

#[test]
fn host_max_pooling_matches_burns() {
    let d = Device::flex();
    // (channels, height, width, kernel, stride, padding): the nets' pools, odd sides, and
    // more rows than one pool job holds.
    let cases = [(3, 9, 11, 2, 2, 0), (2, 10, 7, 3, 3, 1), (1, 13, 13, 4, 4, 0), (4, 8, 9, 3, 2, 1), (5, 150, 151, 2, 2, 0)];
    for (i, &(c, h, w, k, s, p)) in cases.iter().enumerate() {
        let x = rand_t([2, c, h, w], 40 + i as u64, &d);
        let fast = Kernels::Fast.run(|| graspsim::nets::ops::max_pool2d(x.clone(), k, s, p));
        let stock = Kernels::Stock.run(|| graspsim::nets::ops::max_pool2d(x.clone(), k, s, p));
        assert_eq!(fast.dims(), stock.dims(), "case {i}");
        assert_eq!(max_abs_diff(fast, stock), 0.0, "case {i}: {c}x{h}x{w}, k {k}, stride {s}, pad {p}");
    }
}

#[test]
fn split_matrix_vector_products_match_the_whole() {
    let d = Device::flex();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(3).build().unwrap();
    // Large enough to be split, with an output count the three parts do not divide.
    let w = rand_t([1100, 1000], 50, &d);
    for n in [1, 3] {
        let x = rand_t([n, 1000], 51 + n as u64, &d);
        let split = pool.install(|| Kernels::Fast.run(|| graspsim::nets::ops::linear(x.clone(), w.clone())));
        let whole = x.matmul(w.clone().transpose());
        assert_eq!(split.dims(), [n, 1100]);
        let diff = max_abs_diff(split.unsqueeze(), whole.unsqueeze());
        // Each output is one dot product either way: measured equal to the bit on AVX2.
        assert!(diff < 1e-4, "{n} rows: split and whole differ by {diff}");
    }
}
