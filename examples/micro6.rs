use std::time::Instant;
use burn::tensor::{Device, Tensor, Distribution, s};
use burn::tensor::ops::PadMode;
use graspsim::nets::ops::conv2d_im2col;

fn t<const D: usize, F: FnMut() -> Tensor<D>>(name: &str, mut f: F) {
    let _ = f().into_data();
    let mut v = vec![];
    for _ in 0..7 { let s = Instant::now(); let _ = f().into_data(); v.push(s.elapsed().as_secs_f64()*1e3); }
    v.sort_by(|a,b| a.total_cmp(b));
    println!("{name}: min {:.2} ms", v[0]);
}

fn main() {
    let d = Device::flex();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    pool.install(|| {
        let x = Tensor::<4>::random([1, 16, 100, 100], Distribution::Default, &d);
        let wr = Tensor::<4>::random([288, 16, 3, 3], Distribution::Default, &d);
        let bk = Tensor::<1>::zeros([288], &d);
        t("conv2d_im2col", || conv2d_im2col(x.clone(), wr.clone(), bk.clone(), 1, [(2, 2), (2, 2)], 1));
        let cols = || {
            let xp = x.clone().pad([(2, 2), (2, 2)], PadMode::Constant(0.0));
            let mut taps = vec![];
            for i in 0..3 { for j in 0..3 { taps.push(xp.clone().slice(s![.., .., i..i + 102, j..j + 102]).reshape([1, 16, 1, 10404])); } }
            Tensor::cat(taps, 2).reshape([1, 144, 10404])
        };
        t("inline nobias", || wr.clone().reshape([1, 288, 144]).matmul(cols()));
        t("inline bias", || wr.clone().reshape([1, 288, 144]).matmul(cols()) + bk.clone().reshape([1, 288, 1]));
        t("inline bias reshape4", || (wr.clone().reshape([1, 288, 144]).matmul(cols()) + bk.clone().reshape([1, 288, 1])).reshape([1, 288, 102, 102]));
        let w3 = Tensor::<3>::random([1, 288, 144], Distribution::Default, &d);
        t("inline w3", || w3.clone().matmul(cols()));
    });
}
