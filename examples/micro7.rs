use std::time::Instant;
use burn::tensor::{Device, Tensor, Distribution, s};
use burn::tensor::ops::PadMode;
use graspsim::nets::ops::conv2d_im2col;

fn t<const D: usize, F: FnMut() -> Tensor<D>>(name: &str, mut f: F) {
    let _ = f().into_data();
    let mut v = vec![];
    for _ in 0..9 { let s = Instant::now(); let _ = f().into_data(); v.push(s.elapsed().as_secs_f64()*1e3); }
    v.sort_by(|a,b| a.total_cmp(b));
    println!("{name}: min {:.2} med {:.2} ms", v[0], v[4]);
}

fn old(x: Tensor<4>, w: Tensor<4>, b: Tensor<1>) -> Tensor<4> {
    let xp = x.pad([(2, 2), (2, 2)], PadMode::Constant(0.0));
    let mut taps = vec![];
    for i in 0..3 { for j in 0..3 { taps.push(xp.clone().slice(s![.., .., i..i + 102, j..j + 102]).reshape([1, 16, 1, 10404])); } }
    let cols = Tensor::cat(taps, 2).reshape([1, 144, 10404]);
    (w.reshape([1, 288, 144]).matmul(cols) + b.reshape([1, 288, 1])).reshape([1, 288, 102, 102])
}

fn main() {
    let d = Device::flex();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    pool.install(|| {
        let x = Tensor::<4>::random([1, 16, 100, 100], Distribution::Default, &d);
        let w = Tensor::<4>::random([288, 16, 3, 3], Distribution::Default, &d);
        let b = Tensor::<1>::random([288], Distribution::Default, &d);
        let wt = Tensor::<4>::random([16, 32, 9, 9], Distribution::Default, &d);
        let bt = Tensor::<1>::random([32], Distribution::Default, &d);
        let spec = graspsim::nets::ops::ConvTSpec { stride: 3, padding: 3, output_padding: 1, relu: false };
        t("t3 fast", || graspsim::nets::ops::conv_transpose2d_fast(x.clone(), wt.clone(), bt.clone(), spec));
        let z = conv2d_im2col(x.clone(), w.clone(), b.clone(), 1, [(2, 2), (2, 2)], 1);
        t("shuffle+crop", || z.clone().reshape([1, 32, 3, 3, 102, 102]).permute([0, 1, 4, 2, 5, 3]).reshape([1, 32, 306, 306]).slice([0..1, 0..32, 3..304, 3..304]));
        t("shuffle", || z.clone().reshape([1, 32, 3, 3, 102, 102]).permute([0, 1, 4, 2, 5, 3]).reshape([1, 32, 306, 306]));
        for _ in 0..1 {
            t("new (bias folded)", || conv2d_im2col(x.clone(), w.clone(), b.clone(), 1, [(2, 2), (2, 2)], 1));
            t("old", || old(x.clone(), w.clone(), b.clone()));
        }
    });
}
