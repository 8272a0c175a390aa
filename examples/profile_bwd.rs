//! Forward+backward CPU ms per layer shape at batch 8 (1 thread), fast vs stock paths.
use burn::tensor::{Device, Distribution, Tensor};
use graspsim::nets::ops::{self, ConvSpec, ConvTSpec};

fn cpu_ms() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 * 1e3 + ts.tv_nsec as f64 / 1e6
}

fn fb<F: Fn() -> Tensor<4>>(f: F) -> (f64, f64) {
    let mut best = (f64::MAX, f64::MAX);
    for _ in 0..3 {
        let c0 = cpu_ms();
        let y = f();
        let l = (y.clone() * y).mean();
        let _ = l.clone().into_scalar::<f32>();
        let c1 = cpu_ms();
        let _g = l.backward();
        let c2 = cpu_ms();
        best = (best.0.min(c1 - c0), best.1.min(c2 - c1));
    }
    best
}

fn main() {
    let d = Device::flex().autodiff();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    pool.install(|| {
        let r = |s: [usize; 4]| Tensor::<4>::random(s, Distribution::Default, &d).require_grad();
        let r1 = |n: usize| Tensor::<1>::random([n], Distribution::Default, &d).require_grad();
        // Direct formulations regardless of the training-time path choice:
        {
            let (x, w, b) = (r([8, 1, 300, 300]), r([32, 1, 9, 9]), r1(32));
            let f = fb(|| ops::conv2d_im2col(x.clone(), w.clone(), b.clone(), 3, [(3, 3), (3, 3)], 1));
            println!("conv1 as im2col: fwd {:.0} bwd {:.0}", f.0, f.1);
        }
        if std::env::args().any(|a| a == "wino") {
            // The layers the Winograd path takes, at batch 8: HGG-CNN's dense block and first
            // transposed conv at a 192 px crop (16 px) and at 300 px (25 px), GR-ConvNet's blocks.
            for (name, ci, co, h) in [("h.dense@192", 480, 72, 16), ("h.dense.last@192", 1208, 72, 16), ("h.convt1@192", 1280, 128, 16), ("h.dense@300", 480, 72, 25), ("h.dense.last@300", 1208, 72, 25), ("gr.res@192", 128, 128, 48)] {
                let (x, w, b) = (r([8, ci, h, h]), r([co, ci, 3, 3]), r1(co));
                let spec = ConvSpec { stride: 1, padding: 1, dilation: 1, relu: false };
                let f = fb(|| ops::conv2d_fast(x.clone(), w.clone(), b.clone(), spec));
                let (xs, gs) = (x.clone().into_data().to_vec::<f32>().unwrap(), Tensor::<4>::random([8, co, h, h], Distribution::Default, &d).into_data().to_vec::<f32>().unwrap());
                let mut dw = f64::MAX;
                for _ in 0..3 {
                    let c0 = cpu_ms();
                    std::hint::black_box(graspsim::nets::winograd::weight_grad(&xs, [8, ci, h, h], &gs, co, [(1, 1), (1, 1)]));
                    dw = dw.min(cpu_ms() - c0);
                }
                println!("{name}: fast fwd {:.0} bwd {:.0} (winograd ∂w alone {dw:.0})", f.0, f.1);
            }
            return;
        }
        let only_g2 = std::env::args().any(|a| a == "g2");
        let convs: Vec<(&str, usize, usize, usize, usize, usize, usize)> = if only_g2 {
            vec![("g2.f0", 1, 16, 11, 1, 5, 300), ("g2.f18", 16, 16, 3, 1, 1, 300), ("g2.f15", 32, 16, 3, 1, 1, 150)]
        } else {
            vec![("conv1", 1, 32, 9, 3, 3, 300), ("conv2", 32, 16, 5, 2, 2, 100), ("heads", 32, 4, 2, 1, 0, 301)]
        };
        for (name, ci, co, k, s, p, h) in convs {
            let (x, w, b) = (r([if only_g2 { 2 } else { 8 }, ci, h, h]), r([co, ci, k, k]), r1(co));
            let spec = ConvSpec { stride: s, padding: p, dilation: 1, relu: false };
            let f = fb(|| ops::conv2d_fast(x.clone(), w.clone(), b.clone(), spec));
            let st = fb(|| ops::conv2d_stock(x.clone(), w.clone(), b.clone(), spec));
            let s2 = if only_g2 { fb(|| ops::conv2d_s2d(x.clone(), w.clone(), b.clone())) } else { (f64::NAN, f64::NAN) };
            println!("{name}: fast fwd {:.0} bwd {:.0} | stock fwd {:.0} bwd {:.0} | s2d fwd {:.0} bwd {:.0}", f.0, f.1, st.0, st.1, s2.0, s2.1);
        }
        if only_g2 {
            let x = r([2, 16, 300, 300]);
            let p = fb(|| burn::tensor::module::max_pool2d(x.clone(), burn::tensor::ops::MaxPoolOptions::new([2, 2]).with_stride([2, 2])));
            println!("pool 16x300: fwd {:.0} bwd {:.0}", p.0, p.1);
            let x = r([2, 32, 75, 75]);
            let u = fb(|| graspsim::nets::ggcnn2::upsample2_align_corners(x.clone()));
            println!("upsample 32x75: fwd {:.0} bwd {:.0}", u.0, u.1);
            let x = r([2, 16, 150, 150]);
            let u = fb(|| graspsim::nets::ggcnn2::upsample2_align_corners(x.clone()));
            println!("upsample 16x150: fwd {:.0} bwd {:.0}", u.0, u.1);
            return;
        }
        let (x, w, b) = (r([8, 16, 100, 100]), r([16, 32, 9, 9]), r1(32));
        let spec = ConvTSpec { stride: 3, padding: 3, output_padding: 1, relu: false };
        let f = fb(|| ops::conv_transpose2d_fast(x.clone(), w.clone(), b.clone(), spec));
        let st = fb(|| ops::conv_transpose2d_stock(x.clone(), w.clone(), b.clone(), spec));
        println!("t3: fast fwd {:.0} bwd {:.0} | stock fwd {:.0} bwd {:.0}", f.0, f.1, st.0, st.1);
    });
}
