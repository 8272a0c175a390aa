use std::time::Instant;
use burn::tensor::{Device, Distribution, Tensor};
use graspsim::nets::ops;
fn tm<F: FnMut() -> Tensor<4>>(mut f: F) -> f64 {
    let _ = f().into_data();
    let mut v = vec![];
    for _ in 0..11 { let s = Instant::now(); let _ = f().into_data(); v.push(s.elapsed().as_secs_f64() * 1e3); }
    v.sort_by(|a, b| a.total_cmp(b)); v[0]
}
fn main() {
    let d = Device::flex();
    // name, cin, cout, k, stride, pad, dil, side
    let layers = [("gg conv1", 1, 32, 9, 3, 3, 1, 300), ("gg conv2", 32, 16, 5, 2, 2, 1, 100), ("gg conv3", 16, 8, 3, 2, 1, 1, 50),
        ("gg t3 phase", 16, 288, 3, 1, 2, 1, 100), ("gg t2 phase", 16, 64, 3, 1, 2, 1, 50),
        ("g2 f0", 1, 16, 11, 1, 5, 1, 300), ("g2 f2", 16, 16, 5, 1, 2, 1, 300), ("g2 f5", 16, 16, 5, 1, 2, 1, 150),
        ("g2 f10", 16, 32, 5, 1, 4, 2, 75), ("g2 f12", 32, 32, 5, 1, 8, 4, 75), ("g2 f15", 32, 16, 3, 1, 1, 1, 150), ("g2 f18", 16, 16, 3, 1, 1, 1, 300),
        ("hgg inc", 1, 24, 5, 3, 2, 1, 300), ("hgg t3 phase", 8, 32, 3, 1, 2, 1, 50), ("hgg t4 phase", 8, 36, 3, 1, 2, 1, 100)];
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    pool.install(|| {
        for (name, ci, co, k, s, p, dl, side) in layers {
            let x = Tensor::<4>::random([1, ci, side, side], Distribution::Default, &d);
            let w = Tensor::<4>::random([co, ci, k, k], Distribution::Default, &d);
            let b = Tensor::<1>::random([co], Distribution::Default, &d);
            let t = tm(|| ops::conv2d_padded(x.clone(), w.clone(), b.clone(), s, [(p, p), (p, p)], dl));
            println!("{name:14} {t:.2}");
        }
    });
}
