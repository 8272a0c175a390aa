//! A/B of single formulations at batch 1 (1 thread, min of 11, interleaved).
use std::time::Instant;
use burn::tensor::{Device, Distribution, Tensor};
use graspsim::nets::ops::{self, ConvTSpec};

fn tm<F: FnMut() -> Tensor<4>>(f: &mut F) -> f64 {
    let s = Instant::now();
    let _ = f().into_data();
    s.elapsed().as_secs_f64() * 1e3
}

fn ab<A: FnMut() -> Tensor<4>, B: FnMut() -> Tensor<4>>(name: &str, mut a: A, mut b: B) {
    let (mut ta, mut tb) = (f64::MAX, f64::MAX);
    for _ in 0..11 {
        ta = ta.min(tm(&mut a));
        tb = tb.min(tm(&mut b));
    }
    println!("{name}: A {ta:.2} ms  B {tb:.2} ms");
}

fn main() {
    let d = Device::flex();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    pool.install(|| {
        let r = |s: [usize; 4]| Tensor::<4>::random(s, Distribution::Default, &d);
        let r1 = |n: usize| Tensor::<1>::random([n], Distribution::Default, &d);
        let (x, w, b) = (r([1, 32, 100, 100]), r([16, 32, 5, 5]), r1(16));
        ab("conv2 polyphase(A) vs backend(B)",
            || ops::conv2d_polyphase(x.clone(), w.clone(), b.clone(), 2, [(2, 2), (2, 2)]),
            || ops::conv2d_stock(x.clone(), w.clone(), b.clone(), ops::ConvSpec { stride: 2, padding: 2, dilation: 1, relu: false }));
        let (x, w, b) = (r([1, 16, 100, 100]), r([16, 32, 9, 9]), r1(32));
        let (hw, hb) = (r([4, 32, 2, 2]), r1(4));
        let spec = ConvTSpec { stride: 3, padding: 3, output_padding: 1, relu: true };
        ab("t3+heads loose(A) vs cropped(B)",
            || { let (y, v) = ops::conv_transpose2d_loose(x.clone(), w.clone(), b.clone(), spec); ops::conv2d_shift_valid(y, hw.clone(), hb.clone(), [(0, 0), (0, 0)], v) },
            || { let y = ops::conv_transpose2d(x.clone(), w.clone(), b.clone(), spec); ops::conv2d_shift(y, hw.clone(), hb.clone(), [(0, 0), (0, 0)]) });
        ab("t3+heads phase-space(A) vs loose(B)",
            || ops::conv_transpose2d_then_shift(x.clone(), w.clone(), b.clone(), spec, hw.clone(), hb.clone()).unwrap(),
            || { let (y, v) = ops::conv_transpose2d_loose(x.clone(), w.clone(), b.clone(), spec); ops::conv2d_shift_valid(y, hw.clone(), hb.clone(), [(0, 0), (0, 0)], v) });
        let (x, w, b) = (r([1, 16, 300, 300]), r([16, 16, 5, 5]), r1(16));
        let (x2, w2, b2) = (r([1, 64, 150, 150]), r([64, 64, 3, 3]), r1(64));
        ab("g2.f2 backend 16ch 5x5 @300 (A) vs backend 64ch 3x3 @150 (B)",
            || ops::conv2d_stock(x.clone(), w.clone(), b.clone(), ops::ConvSpec { stride: 1, padding: 2, dilation: 1, relu: false }),
            || ops::conv2d_stock(x2.clone(), w2.clone(), b2.clone(), ops::ConvSpec { stride: 1, padding: 1, dilation: 1, relu: false }));
        let (x, w, b) = (r([1, 32, 150, 150]), r([16, 32, 3, 3]), r1(16));
        ab("g2.f15 shift(A) vs backend(B)",
            || ops::conv2d_shift(x.clone(), w.clone(), b.clone(), [(1, 1), (1, 1)]),
            || ops::conv2d_stock(x.clone(), w.clone(), b.clone(), ops::ConvSpec { stride: 1, padding: 1, dilation: 1, relu: false }));
    });
}
