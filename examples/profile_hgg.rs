//! Stage timing of an HGG-CNN configuration (1 thread, min of 7): `cargo run --release --example profile_hgg -- hggcnn-s`
use burn::tensor::activation::relu;
use burn::tensor::module::max_pool2d;
use burn::tensor::ops::MaxPoolOptions;
use burn::tensor::{Device, Distribution, Tensor};
use graspsim::nets::{registry, AnyNet};
use std::time::Instant;

fn tm<F: FnMut() -> Tensor<4>>(mut f: F) -> f64 {
    let _ = f().into_data();
    let mut v = vec![];
    for _ in 0..25 {
        let s = Instant::now();
        let _ = f().into_data();
        v.push(s.elapsed().as_secs_f64() * 1e3);
    }
    v.sort_by(|a, b| a.total_cmp(b));
    v[0]
}

fn main() {
    let name = std::env::args().nth(1).unwrap_or("hggcnn-s".into());
    let d = Device::flex();
    let net = registry::build(&name, &d, 0).unwrap();
    let AnyNet::Hggcnn(h) = &net.model else { panic!("not an HGG-CNN") };
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    pool.install(|| {
        let x = Tensor::<4>::random([1, 1, 300, 300], Distribution::Default, &d);
        let x0 = h.norm0.forward(x.clone());
        let inc = h.inception.as_ref().unwrap();
        println!("norm0 {:.2}", tm(|| h.norm0.forward(x.clone())));
        println!(
            "inception b1 {:.2} b3 {:.2} b5 {:.2} bp {:.2}",
            tm(|| inc.b1.forward(x0.clone(), true)),
            tm(|| inc.b3.forward(x0.clone(), true)),
            tm(|| inc.b5.forward(x0.clone(), true)),
            tm(|| inc.bp.forward(
                max_pool2d(x0.clone(), MaxPoolOptions::new([3, 3]).with_stride([3, 3]).with_padding([1, 1])),
                true
            ))
        );
        let x1 = Tensor::cat(
            vec![
                inc.b1.forward(x0.clone(), true),
                inc.b3.forward(x0.clone(), true),
                inc.b5.forward(x0.clone(), true),
                inc.bp.forward(
                    max_pool2d(x0.clone(), MaxPoolOptions::new([3, 3]).with_stride([3, 3]).with_padding([1, 1])),
                    true,
                ),
            ],
            1,
        );
        println!("norm1 {:.2}", tm(|| h.norm1.forward(x1.clone())));
        let x2 = graspsim::nets::ops::max_pool2d(h.norm1.forward(x1.clone()), 4, 4, 0);
        let dense = || {
            let mut x = x2.clone();
            for layer in &h.dense {
                let y = layer.conv.forward(graspsim::nets::ops::batch_norm(&layer.norm, x.clone(), true), false);
                x = Tensor::cat(vec![x, y], 1);
            }
            x
        };
        println!("dense {:.2}", tm(dense));
        let x3 = h.norm2.forward(dense());
        let t1 = h.convt1.forward(x3.clone(), true);
        let t2 = h.convt2.forward(t1.clone(), true);
        let t3 = h.convt3.forward(t2.clone(), true);
        let t4 = h.convt4.forward(t3.clone(), true);
        println!(
            "t1 {:.2} t2 {:.2} t3 {:.2} t4 {:.2} heads {:.2}",
            tm(|| h.convt1.forward(x3.clone(), true)),
            tm(|| h.convt2.forward(t1.clone(), true)),
            tm(|| h.convt3.forward(t2.clone(), true)),
            tm(|| h.convt4.forward(t3.clone(), true)),
            tm(|| graspsim::nets::layers::fused_heads(
                &[&h.pos_output, &h.cos_output, &h.sin_output, &h.width_output],
                t4.clone()
            ))
        );
        println!("maxpool {:.2}", tm(|| graspsim::nets::ops::max_pool2d(h.norm1.forward(x1.clone()), 4, 4, 0)));
        let xd = dense();
        println!("norm2 {:.2}", tm(|| h.norm2.forward(xd.clone())));
        if let (Some(se), Some(n3)) = (&h.se, &h.norm3) {
            println!("se+norm3 {:.2}", tm(|| n3.forward(se.forward(x3.clone()))));
        }
        println!("encode {:.2}", tm(|| h.encode(x.clone())));
        let e = h.encode(x.clone());
        println!("decode {:.2}", tm(|| h.decode(e.clone())));
        println!("total {:.2}", tm(|| h.forward(x.clone())));
    });
}
