use std::time::Instant;
use burn::tensor::{Device, Tensor};
use graspsim::nets::{ops, registry, AnyNet};

fn tm<F: FnMut() -> Tensor<4>>(mut f: F) -> f64 {
    let _ = f().into_data();
    let mut v = vec![];
    for _ in 0..5 { let s = Instant::now(); let _ = f().into_data(); v.push(s.elapsed().as_secs_f64()*1e3); }
    v.sort_by(|a,b| a.total_cmp(b)); v[2]
}

fn main() {
    let d = Device::flex();
    let net = registry::build("ggcnn", &d, 0).unwrap();
    let AnyNet::Ggcnn(g) = &net.model else { panic!() };
    let x0 = Tensor::<4>::ones([1, 1, 300, 300], &d);
    for fast in [false, true] {
        ops::set_fast(fast);
        let x1 = g.conv1.forward(x0.clone(), true);
        let x2 = g.conv2.forward(x1.clone(), true);
        let x3 = g.conv3.forward(x2.clone(), true);
        let t1 = g.convt1.forward(x3.clone(), true);
        let t2 = g.convt2.forward(t1.clone(), true);
        let t3 = g.convt3.forward(t2.clone(), true);
        println!("fast={fast} conv1 {:.2} conv2 {:.2} conv3 {:.2} t1 {:.2} t2 {:.2} t3 {:.2} heads {:.2} | total {:.2}",
            tm(|| g.conv1.forward(x0.clone(), true)), tm(|| g.conv2.forward(x1.clone(), true)),
            tm(|| g.conv3.forward(x2.clone(), true)), tm(|| g.convt1.forward(x3.clone(), true)),
            tm(|| g.convt2.forward(t1.clone(), true)), tm(|| g.convt3.forward(t2.clone(), true)),
            tm(|| graspsim::nets::layers::fused_heads(&[&g.pos_output, &g.cos_output, &g.sin_output, &g.width_output], t3.clone())),
            tm(|| g.forward(x0.clone())));
    }
}
