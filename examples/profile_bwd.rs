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
        let convs = [("conv1", 1, 32, 9, 3, 3, 300), ("conv2", 32, 16, 5, 2, 2, 100), ("heads", 32, 4, 2, 1, 0, 301)];
        for (name, ci, co, k, s, p, h) in convs {
            let (x, w, b) = (r([8, ci, h, h]), r([co, ci, k, k]), r1(co));
            let spec = ConvSpec { stride: s, padding: p, dilation: 1, relu: false };
            let f = fb(|| ops::conv2d_fast(x.clone(), w.clone(), b.clone(), spec));
            let st = fb(|| ops::conv2d_stock(x.clone(), w.clone(), b.clone(), spec));
            println!("{name}: fast fwd {:.0} bwd {:.0} | stock fwd {:.0} bwd {:.0}", f.0, f.1, st.0, st.1);
        }
        let (x, w, b) = (r([8, 16, 100, 100]), r([16, 32, 9, 9]), r1(32));
        let spec = ConvTSpec { stride: 3, padding: 3, output_padding: 1, relu: false };
        let f = fb(|| ops::conv_transpose2d_fast(x.clone(), w.clone(), b.clone(), spec));
        let st = fb(|| ops::conv_transpose2d_stock(x.clone(), w.clone(), b.clone(), spec));
        println!("t3: fast fwd {:.0} bwd {:.0} | stock fwd {:.0} bwd {:.0}", f.0, f.1, st.0, st.1);
    });
}
