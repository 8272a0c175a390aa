//! Stage timing of GG-CNN or an HGG-CNN configuration at 300×300 (1 thread, min of 25):
//! `cargo run --release --example profile_stages -- hggcnn-s` (or `-- ggcnn`)
use burn::tensor::module::max_pool2d;
use burn::tensor::ops::MaxPoolOptions;
use burn::tensor::{Device, Distribution, Tensor};
use graspsim::nets::layers::convt_then_heads;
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
    if let AnyNet::Ggcnn(g) = &net.model {
        return ggcnn_stages(g, &d);
    }
    let AnyNet::Hggcnn(h) = &net.model else { panic!("not GG-CNN or an HGG-CNN") };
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

fn ggcnn_stages(g: &graspsim::nets::ggcnn::GgCnn, d: &Device) {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    pool.install(|| {
        let x = Tensor::<4>::random([1, 1, 300, 300], Distribution::Default, d);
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
