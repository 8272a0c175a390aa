use std::time::Instant;
use burn::tensor::{Device, Tensor, Distribution, s};
use burn::tensor::ops::PadMode;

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
        t("pad", || x.clone().pad([(2, 2), (2, 2)], PadMode::Constant(0.0)));
        let xp = x.clone().pad([(2, 2), (2, 2)], PadMode::Constant(0.0));
        let xp = Tensor::<4>::from_data(xp.into_data(), &d);
        t("cat", || {
            let mut taps = vec![];
            for i in 0..3 { for j in 0..3 { taps.push(xp.clone().slice(s![.., .., i..i + 102, j..j + 102]).reshape([1, 16, 1, 10404])); } }
            Tensor::cat(taps, 2).reshape([1, 144, 10404])
        });
        let mut taps = vec![];
        for i in 0..3 { for j in 0..3 { taps.push(xp.clone().slice(s![.., .., i..i + 102, j..j + 102]).reshape([1, 16, 1, 10404])); } }
        let cols = Tensor::<3>::from_data(Tensor::cat(taps, 2).reshape([1, 144, 10404]).into_data(), &d);
        let w = Tensor::<3>::random([1, 288, 144], Distribution::Default, &d);
        t("matmul", || w.clone().matmul(cols.clone()));
        let z = w.clone().matmul(cols.clone());
        let z = Tensor::<3>::from_data(z.into_data(), &d);
        let b = Tensor::<3>::random([1, 288, 1], Distribution::Default, &d);
        t("bias", || z.clone() + b.clone());
        let z4 = z.clone().reshape([1, 288, 102, 102]);
        t("shuffle", || z4.clone().reshape([1, 32, 3, 3, 102, 102]).permute([0, 1, 4, 2, 5, 3]).reshape([1, 32, 306, 306]));
        t("relu", || burn::tensor::activation::relu(z4.clone()));
        t("pad+cat+matmul", || {
            let xp = x.clone().pad([(2, 2), (2, 2)], PadMode::Constant(0.0));
            let mut taps = vec![];
            for i in 0..3 { for j in 0..3 { taps.push(xp.clone().slice(s![.., .., i..i + 102, j..j + 102]).reshape([1, 16, 1, 10404])); } }
            w.clone().matmul(Tensor::cat(taps, 2).reshape([1, 144, 10404]))
        });
    });
}
