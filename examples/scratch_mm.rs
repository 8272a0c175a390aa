use std::time::Instant;
use burn::tensor::{Device, Distribution, Tensor};
fn tm<const D: usize, F: FnMut() -> Tensor<D>>(mut f: F) -> f64 {
    let _ = f().into_data();
    let mut v = vec![];
    for _ in 0..11 { let s = Instant::now(); let _ = f().into_data(); v.push(s.elapsed().as_secs_f64() * 1e3); }
    v.sort_by(|a, b| a.total_cmp(b)); v[0]
}
fn main() {
    let d = Device::flex();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    pool.install(|| {
        for (m, k, n) in [(16usize, 401usize, 2400usize), (16, 401, 9000), (16, 401, 30000), (16, 145, 7000), (16, 122, 8000), (288, 145, 10404), (288, 145, 3000), (32, 801, 5625)] {
            let w = Tensor::<2>::random([m, k], Distribution::Default, &d);
            let c = Tensor::<2>::random([k, n], Distribution::Default, &d);
            let a = tm(|| w.clone().matmul(c.clone()));
            let ct = Tensor::<2>::random([n, k], Distribution::Default, &d);
            let wt = Tensor::<2>::random([k, m], Distribution::Default, &d);
            let b = tm(|| ct.clone().matmul(wt.clone()));
            let bt = tm(|| c.clone().transpose().matmul(w.clone().transpose()));
            let g = |t: f64| 2.0 * (m * k * n) as f64 / t / 1e6;
            println!("{m}x{k}x{n}: W·C {a:.2} ms ({:.0} GF/s)  Ct·Wt {b:.2} ms ({:.0})  C^T view {bt:.2} ({:.0})", g(a), g(b), g(bt));
        }
    });
}
