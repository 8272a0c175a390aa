//! Per-layer timing of the convolution formulations on the nets' layer shapes (1 thread, min of 7).
//! `cargo run --release --example micro [NAME]`: only the layers whose names contain NAME.
use std::time::Instant;
use burn::tensor::{Device, Distribution, Tensor};
use graspsim::nets::ops::{conv2d_im2col, conv2d_shift, conv2d_stock, conv_transpose2d_fast, conv_transpose2d_stock, ConvSpec, ConvTSpec};

fn tm<F: FnMut() -> Tensor<4>>(mut f: F) -> f64 {
    let _ = f().into_data();
    let mut v = vec![];
    for _ in 0..7 { let s = Instant::now(); let _ = f().into_data(); v.push(s.elapsed().as_secs_f64()*1e3); }
    v.sort_by(|a,b| a.total_cmp(b)); v[0]
}

fn conv(d: &Device, name: &str, cin: usize, cout: usize, k: usize, s: usize, p: usize, dil: usize, h: usize) {
    if !selected(name) {
        return;
    }
    let x = Tensor::<4>::random([1, cin, h, h], Distribution::Default, d);
    let w = Tensor::<4>::random([cout, cin, k, k], Distribution::Default, d);
    let b = Tensor::<1>::zeros([cout], d);
    let spec = ConvSpec { stride: s, padding: p, dilation: dil, relu: false };
    let st = tm(|| conv2d_stock(x.clone(), w.clone(), b.clone(), spec));
    let im = tm(|| conv2d_im2col(x.clone(), w.clone(), b.clone(), s, [(p, p), (p, p)], dil));
    let sh = if s == 1 && dil == 1 { tm(|| conv2d_shift(x.clone(), w.clone(), b.clone(), [(p, p), (p, p)])) } else { f64::NAN };
    let fa = tm(|| graspsim::nets::ops::conv2d_fast(x.clone(), w.clone(), b.clone(), spec));
    let di = if s == 1 { tm(|| graspsim::nets::direct::conv2d_direct(x.clone(), w.clone(), b.clone(), [(p, p), (p, p)], dil, false)) } else { f64::NAN };
    let wi = if k == 3 && s == 1 && dil == 1 {
        let wt = graspsim::nets::winograd::Weights::new(w.clone(), b.clone());
        tm(|| graspsim::nets::winograd::conv2d(x.clone(), &wt, [(p, p), (p, p)], false))
    } else {
        f64::NAN
    };
    println!("{name:<14} backend {st:7.2}  im2col {im:7.2}  shift {sh:7.2}  direct {di:7.2}  winograd {wi:7.2}  chosen {fa:7.2} ms");
}

fn convt(d: &Device, name: &str, cin: usize, cout: usize, k: usize, s: usize, p: usize, op: usize, h: usize) {
    if !selected(name) {
        return;
    }
    let x = Tensor::<4>::random([1, cin, h, h], Distribution::Default, d);
    let w = Tensor::<4>::random([cin, cout, k, k], Distribution::Default, d);
    let b = Tensor::<1>::zeros([cout], d);
    let spec = ConvTSpec { stride: s, padding: p, output_padding: op, relu: false };
    let st = tm(|| conv_transpose2d_stock(x.clone(), w.clone(), b.clone(), spec));
    let f = tm(|| conv_transpose2d_fast(x.clone(), w.clone(), b.clone(), spec));
    println!("{name:<14} stock   {st:7.2}  fast   {f:7.2} ms");
}

/// The layers whose names contain the first argument (all without one).
fn selected(name: &str) -> bool {
    std::env::args().nth(1).is_none_or(|f| name.contains(&f))
}

fn main() {
    let d = Device::flex();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    pool.install(|| {
        conv(&d, "g.conv1", 1, 32, 9, 3, 3, 1, 300);
        conv(&d, "g.conv2", 32, 16, 5, 2, 2, 1, 100);
        conv(&d, "g.conv3", 16, 8, 3, 2, 1, 1, 50);
        convt(&d, "g.t1", 8, 8, 3, 2, 1, 1, 25);
        convt(&d, "g.t2", 8, 16, 5, 2, 2, 1, 50);
        convt(&d, "g.t3", 16, 32, 9, 3, 3, 1, 100);
        conv(&d, "g.heads", 32, 4, 2, 1, 0, 1, 301);
        conv(&d, "g2.f0", 1, 16, 11, 1, 5, 1, 300);
        conv(&d, "g2.f2", 16, 16, 5, 1, 2, 1, 300);
        conv(&d, "g2.f5", 16, 16, 5, 1, 2, 1, 150);
        conv(&d, "g2.f10", 16, 32, 5, 1, 4, 2, 75);
        conv(&d, "g2.f12", 32, 32, 5, 1, 8, 4, 75);
        conv(&d, "g2.f15", 32, 16, 3, 1, 1, 1, 150);
        conv(&d, "g2.f18", 16, 16, 3, 1, 1, 1, 300);
        conv(&d, "g2.heads", 16, 4, 1, 1, 0, 1, 300);
        conv(&d, "hs.dense", 120, 18, 3, 1, 1, 1, 25);
        convt(&d, "hs.t4", 8, 4, 9, 3, 3, 1, 100);
        conv(&d, "h.dense", 480, 72, 3, 1, 1, 1, 25);
        conv(&d, "h.dense.last", 1208, 72, 3, 1, 1, 1, 25);
        conv(&d, "h.convt1", 1280, 128, 3, 1, 1, 1, 25);
        conv(&d, "gr.res", 128, 128, 3, 1, 1, 1, 75);
        conv(&d, "gr.conv1", 1, 32, 9, 1, 4, 1, 300);
        conv(&d, "gr.conv6", 32, 32, 9, 1, 4, 1, 300);
        conv(&d, "hs.convt1", 320, 32, 3, 1, 1, 1, 25);
        conv(&d, "r.c2", 32, 64, 3, 1, 1, 1, 112);
        conv(&d, "r.c3", 64, 128, 3, 1, 1, 1, 56);
        conv(&d, "r.c4", 128, 256, 3, 1, 1, 1, 28);
        conv(&d, "r.c5", 256, 512, 3, 1, 1, 1, 14);
        conv(&d, "r.c6", 512, 1024, 3, 1, 1, 1, 7);
    });
}
