use std::time::Instant;
use burn::tensor::{Device, Distribution, Tensor};
use graspsim::nets::{registry, AnyNet, host, ops};
fn tm<const D: usize, F: FnMut() -> Tensor<D>>(mut f: F) -> f64 {
    let _ = f().into_data();
    let mut v = vec![];
    for _ in 0..15 { let s = Instant::now(); let _ = f().into_data(); v.push(s.elapsed().as_secs_f64() * 1e3); }
    v.sort_by(|a, b| a.total_cmp(b)); v[0]
}
fn main() {
    let d = Device::flex();
    let name = std::env::args().nth(1).unwrap_or("hggcnn-s".into());
    let net = registry::build(&name, &d, 0).unwrap();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    pool.install(|| {
        let (t, heads) = match &net.model { AnyNet::Hggcnn(h) => (&h.convt4, [&h.pos_output, &h.cos_output, &h.sin_output, &h.width_output]), AnyNet::Ggcnn(g) => (&g.convt3, [&g.pos_output, &g.cos_output, &g.sin_output, &g.width_output]), _ => panic!() };
        let [ci, ct, k, _] = t.weight.dims();
        let s = t.stride; let tt = k.div_ceil(s);
        let x = Tensor::<4>::random([1, ci, 100, 100], Distribution::Default, &d);
        let wk = Tensor::<4>::random([ct * s * s, ci, tt, tt], Distribution::Default, &d);
        let bk = Tensor::<1>::random([ct * s * s], Distribution::Default, &d);
        println!("ci {ci} ct {ct} k {k}");
        println!("phase conv {:.3}", tm(|| ops::conv2d_padded(x.clone(), wk.clone(), bk.clone(), 1, [(tt - 1, 2), (tt - 1, 2)], 1)));
        println!("im2col {:.3}", tm(|| host::im2col(x.clone(), [tt, tt], 1, [(tt - 1, 2), (tt - 1, 2)], 1)));
        let z = ops::conv2d_padded(x.clone(), wk.clone(), bk.clone(), 1, [(tt - 1, 2), (tt - 1, 2)], 1);
        let [_, _, zh, zw] = z.dims();
        println!("relu {:.3}", tm(|| host::relu(z.clone())));
        let wh = Tensor::cat(heads.iter().map(|h| h.weight.val()).collect(), 0);
        let taps = wh.permute([2, 3, 0, 1]).reshape([1, 16, ct]);
        println!("heads gemm {:.3}", tm(|| taps.clone().matmul(z.clone().reshape([1, ct, s * s * zh * zw]))));
        let y = taps.clone().matmul(z.clone().reshape([1, ct, s * s * zh * zw]));
        let bh = Tensor::<1>::zeros([4], &d);
        println!("phase_heads {:.3}", tm(|| host::phase_heads(y.clone(), s, [zh, zw], [2, 2], 4, 0, [300, 300], bh.clone())));
        println!("all {:.3}", tm(|| graspsim::nets::layers::convt_then_heads(t, &heads, x.clone())));
    });
}
