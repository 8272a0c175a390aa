use std::time::Instant;
use burn::tensor::{Device, Tensor, Distribution};

fn t<const D: usize, F: FnMut() -> Tensor<D>>(name: &str, mut f: F, fl: f64) {
    let _ = f().into_data();
    let mut v = vec![];
    for _ in 0..7 { let s = Instant::now(); let _ = f().into_data(); v.push(s.elapsed().as_secs_f64()*1e3); }
    v.sort_by(|a,b| a.total_cmp(b));
    println!("{name}: min {:.2} ms {:.1} GFLOP/s", v[0], fl / (v[0] * 1e6));
}

fn main() {
    let d = Device::flex();
    let th: usize = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(1);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(th).build().unwrap();
    pool.install(|| {
        let fl = 2.0 * 288.0 * 144.0 * 10404.0;
        let w = Tensor::<3>::random([1, 288, 144], Distribution::Default, &d);
        let x = Tensor::<3>::random([1, 144, 10404], Distribution::Default, &d);
        t("matmul rand 3d", || w.clone().matmul(x.clone()), fl);
        let w2 = Tensor::<2>::random([288, 144], Distribution::Default, &d);
        let x2 = Tensor::<2>::random([144, 10404], Distribution::Default, &d);
        t("matmul rand 2d", || w2.clone().matmul(x2.clone()), fl);
        let xt = Tensor::<2>::random([10404, 144], Distribution::Default, &d);
        let wt = Tensor::<2>::random([144, 288], Distribution::Default, &d);
        t("matmul rand 2d NHWC", || xt.clone().matmul(wt.clone()), fl);
        let x1 = Tensor::<2>::random([144, 2601], Distribution::Default, &d);
        t("matmul rand 2d N=2601", || w2.clone().matmul(x1.clone()), fl / 4.0);
    });
}
