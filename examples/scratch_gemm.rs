use std::time::Instant;
use burn::tensor::{Device, Distribution, Tensor, activation::relu};
fn tm<const D: usize, F: FnMut() -> Tensor<D>>(mut f: F) -> f64 {
    let _ = f().into_data();
    let mut v = vec![];
    for _ in 0..9 { let s = Instant::now(); let _ = f().into_data(); v.push(s.elapsed().as_secs_f64() * 1e3); }
    v.sort_by(|a, b| a.total_cmp(b)); v[0]
}
fn main() {
    let d = Device::flex();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    pool.install(|| {
        let w = Tensor::<3>::random([1, 288, 145], Distribution::Default, &d);
        let c = Tensor::<3>::random([1, 145, 10404], Distribution::Default, &d);
        let g = tm(|| w.clone().matmul(c.clone()));
        println!("gemm 288x145x10404 {:.2} ms = {:.1} GFLOP/s", g, 2.0*288.0*145.0*10404.0/g/1e6);
        let x = Tensor::<4>::random([1, 16, 102, 102], Distribution::Default, &d);
        println!("im2col slices+cat {:.2}", tm(|| { let mut t = vec![]; for i in 0..3 { for j in 0..3 { t.push(x.clone().slice([0..1,0..16,i..i+100,j..j+100]).reshape([1, 160000])); } } Tensor::cat(t, 1).reshape([1, 144, 10000]) }));
        let z = Tensor::<4>::random([1, 288, 102, 102], Distribution::Default, &d);
        println!("relu {:.2}", tm(|| relu(z.clone())));
        let h = Tensor::<3>::random([1, 16, 32], Distribution::Default, &d);
        println!("heads gemm {:.2}", tm(|| h.clone().matmul(z.clone().reshape([1, 32, 9*102*102]))));
        let y = Tensor::<4>::random([1, 16, 9, 10404], Distribution::Default, &d);
        println!("one slice+add {:.3}", tm(|| y.clone().slice([0..1, 0..4, 0..1, 0..10000]) + y.clone().slice([0..1, 4..8, 1..2, 0..10000])));
        let o = Tensor::<4>::random([1, 4, 9, 10000], Distribution::Default, &d);
        println!("shuffle 4ch {:.3}", tm(|| o.clone().reshape([1,4,3,3,100,100]).permute([0,1,4,2,5,3]).reshape([1,4,300,300])));
        let o = Tensor::<4>::random([1, 288, 100, 100], Distribution::Default, &d);
        println!("shuffle 32ch {:.3}", tm(|| o.clone().reshape([1,32,3,3,100,100]).permute([0,1,4,2,5,3]).reshape([1,32,300,300])));
    });
}
