use std::time::Instant;
use burn::tensor::{Device, Distribution, Tensor, activation::relu};
use graspsim::nets::{registry, AnyNet};
fn tm<const D: usize, F: FnMut() -> Tensor<D>>(mut f: F) -> f64 {
    let _ = f().into_data();
    let mut v = vec![];
    for _ in 0..15 { let s = Instant::now(); let _ = f().into_data(); v.push(s.elapsed().as_secs_f64() * 1e3); }
    v.sort_by(|a, b| a.total_cmp(b)); v[0]
}
fn main() {
    let d = Device::flex();
    let net = registry::build("hggcnn-s", &d, 0).unwrap();
    let AnyNet::Hggcnn(h) = &net.model else { panic!() };
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    pool.install(|| {
        let l = &h.dense[8];
        let c = l.conv.weight.dims()[1];
        let x = Tensor::<4>::random([1, c, 25, 25], Distribution::Default, &d);
        println!("c={c}");
        println!("bn {:.3}", tm(|| l.norm.forward(x.clone())));
        println!("relu {:.3}", tm(|| relu(x.clone())));
        println!("conv {:.3}", tm(|| l.conv.forward(x.clone(), false)));
        let w = l.conv.weight.val();
        println!("wperm {:.3}", tm(|| w.clone().permute([2, 3, 0, 1]).reshape([1, 9 * 18, c])));
        let wt = w.clone().permute([2, 3, 0, 1]).reshape([1, 9 * 18, c]);
        println!("gemm {:.3}", tm(|| wt.clone().matmul(x.clone().reshape([1, c, 625]))));
        let y = Tensor::<4>::random([1, 18, 25, 25], Distribution::Default, &d);
        println!("cat {:.3}", tm(|| Tensor::cat(vec![x.clone(), y.clone()], 1)));
        println!("layer {:.3}", tm(|| { let y = l.conv.forward(relu(l.norm.forward(x.clone())), false); Tensor::cat(vec![x.clone(), y], 1) }));
    });
}
