use std::time::Instant;
use burn::tensor::{Device, Tensor, s};
use burn::tensor::module::unfold4d;
use burn::tensor::ops::UnfoldOptions;

fn t<F: FnMut() -> Tensor<3>>(name: &str, mut f: F) {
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
    for (c, k, st, hp, name) in [(16usize, 3usize, 1usize, 104usize, "t3-sub"), (32, 5, 2, 103, "conv2"), (1, 9, 3, 306, "conv1")] {
        let o = (hp - k) / st + 1;
        let x = Tensor::<4>::ones([1, c, hp, hp], &d);
        t(&format!("{name} unfold4d"), || unfold4d(x.clone(), [k, k], UnfoldOptions::new([st, st], [0, 0], [1, 1])));
        t(&format!("{name} tensor.unfold"), || x.clone().unfold::<5, _>(2, k, st).unfold::<6, _>(3, k, st).permute([0, 1, 4, 5, 2, 3]).reshape([1, c * k * k, o * o]));
        t(&format!("{name} cat slices"), || {
            let mut taps = vec![];
            for i in 0..k { for j in 0..k { taps.push(x.clone().slice(s![.., .., i..i + st * (o - 1) + 1;st, j..j + st * (o - 1) + 1;st]).reshape([1, c, 1, o * o])); } }
            Tensor::cat(taps, 2).reshape([1, c * k * k, o * o])
        });
        t(&format!("{name} cat slices nostep"), || {
            let mut taps = vec![];
            for i in 0..k { for j in 0..k { taps.push(x.clone().slice(s![.., .., i..i + o, j..j + o]).reshape([1, c, 1, o * o])); } }
            Tensor::cat(taps, 2).reshape([1, c * k * k, o * o])
        });
    }
    });
}
