use std::time::Instant;
use burn::tensor::{Device, Tensor, s};
use burn::tensor::ops::PadMode;

fn t<F: FnMut() -> Tensor<3>>(name: &str, mut f: F, flops: f64) {
    let _ = f().into_data();
    let mut v = vec![];
    for _ in 0..9 { let s = Instant::now(); let _ = f().into_data(); v.push(s.elapsed().as_secs_f64()*1e3); }
    v.sort_by(|a,b| a.total_cmp(b));
    println!("{name}: min {:.2} ms med {:.2}  {:.1} GFLOP/s", v[0], v[4], flops / (v[0]*1e6));
}

fn main() {
    let d = Device::flex();
    let pool1 = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    pool1.install(|| {
    let w = Tensor::<3>::ones([1, 288, 144], &d);
    let x = Tensor::<3>::ones([1, 144, 10404], &d);
    t("matmul 288x144x10404", || w.clone().matmul(x.clone()), 2.0*288.0*144.0*10404.0);
    let w2 = Tensor::<2>::ones([288, 144], &d);
    let x2 = Tensor::<2>::ones([144, 10404], &d);
    t("matmul2d", || w2.clone().matmul(x2.clone()).unsqueeze(), 2.0*288.0*144.0*10404.0);
    let xi = Tensor::<4>::ones([1, 16, 100, 100], &d);
    t("pad", || xi.clone().pad([(2, 2), (2, 2)], PadMode::Constant(0.0)).reshape([1, 16, 104*104]), 1.0);
    let xp = Tensor::<4>::ones([1, 16, 104, 104], &d);
    t("cat taps", || {
        let mut taps = vec![];
        for i in 0..3 { for j in 0..3 { taps.push(xp.clone().slice(s![.., .., i..i+102, j..j+102]).reshape([1, 16, 1, 10404])); } }
        Tensor::cat(taps, 2).reshape([1, 144, 10404])
    }, 1.0);
    let z = Tensor::<3>::ones([1, 288, 10404], &d);
    let b = Tensor::<3>::ones([1, 288, 1], &d);
    t("bias add", || z.clone() + b.clone(), 1.0);
    let z4 = Tensor::<4>::ones([1, 288, 102, 102], &d);
    t("pixel shuffle", || z4.clone().reshape([1, 32, 3, 3, 102, 102]).permute([0, 1, 4, 2, 5, 3]).reshape([1, 32, 306*306]), 1.0);
    let y = Tensor::<4>::ones([1, 32, 306, 306], &d);
    t("crop", || y.clone().slice([0..1, 0..32, 3..304, 3..304]).reshape([1, 32, 301*301]), 1.0);
    t("relu", || burn::tensor::activation::relu(y.clone()).reshape([1, 32, 306*306]), 1.0);
    });
}
