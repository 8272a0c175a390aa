//! Stage timing of GG-CNN at 300×300 (1 thread, min of 9): `cargo run --release --example profile_ggcnn`
use burn::tensor::{Device, Distribution, Tensor};
use graspsim::nets::layers::convt_then_heads;
use graspsim::nets::{registry, AnyNet};
use std::time::Instant;

fn tm<F: FnMut() -> Tensor<4>>(mut f: F) -> f64 {
    let _ = f().into_data();
    let mut v = vec![];
    for _ in 0..9 {
        let s = Instant::now();
        let _ = f().into_data();
        v.push(s.elapsed().as_secs_f64() * 1e3);
    }
    v.sort_by(|a, b| a.total_cmp(b));
    v[0]
}

fn main() {
    let d = Device::flex();
    let net = registry::build("ggcnn", &d, 0).unwrap();
    let AnyNet::Ggcnn(g) = &net.model else { panic!("not GG-CNN") };
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    pool.install(|| {
        let x = Tensor::<4>::random([1, 1, 300, 300], Distribution::Default, &d);
        let c1 = g.conv1.forward(x.clone(), true);
        let c2 = g.conv2.forward(c1.clone(), true);
        let c3 = g.conv3.forward(c2.clone(), true);
        let t1 = g.convt1.forward(c3.clone(), true);
        let t2 = g.convt2.forward(t1.clone(), true);
        println!(
            "conv1 {:.2} conv2 {:.2} conv3 {:.2} convt1 {:.2} convt2 {:.2}",
            tm(|| g.conv1.forward(x.clone(), true)),
            tm(|| g.conv2.forward(c1.clone(), true)),
            tm(|| g.conv3.forward(c2.clone(), true)),
            tm(|| g.convt1.forward(c3.clone(), true)),
            tm(|| g.convt2.forward(t1.clone(), true))
        );
        let heads = [&g.pos_output, &g.cos_output, &g.sin_output, &g.width_output];
        println!("convt3+heads {:.2}", tm(|| convt_then_heads(&g.convt3, &heads, t2.clone())));
        println!("total {:.2}", tm(|| g.forward(x.clone())));
    });
}
