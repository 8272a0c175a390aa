//! Stage timing of the direct-regression net at 300×300 (min of 15), at 1 and 2 threads, frozen
//! as a grasp source runs it: `cargo run --release --example profile_regressor`
use burn::tensor::{Device, Distribution, Tensor};
use graspsim::nets::layers::conv_bn;
use graspsim::nets::{ops, registry, AnyNet};
use std::time::Instant;

/// Fastest of 15 runs of `f` (after one), ms; `done` reads the result back.
fn tm<T, F: FnMut() -> T>(mut f: F, done: impl Fn(T)) -> f64 {
    done(f());
    let mut v: Vec<f64> = (0..15)
        .map(|_| {
            let s = Instant::now();
            done(f());
            s.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    v.sort_by(|a, b| a.total_cmp(b));
    v[0]
}

fn main() {
    let d = Device::flex();
    let net = registry::build("regressor", &d, 0).unwrap().freeze();
    let AnyNet::Regressor(r) = &net.model else { panic!("not the regressor") };
    let frozen = std::sync::Arc::new(graspsim::nets::frozen::Frozen::default());
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let x = Tensor::<4>::random([1, 1, 300, 300], Distribution::Default, &d);
            let d4 = |t: Tensor<4>| drop(t.into_data());
            let d2 = |t: Tensor<2>| drop(t.into_data());
            let whole = tm(|| net.forward(x.clone()), d4);
            let code = r.encode(x.clone());
            let head = tm(|| r.head(code.clone()), d2);
            let mut line = format!("{threads} thread(s): whole {whole:.2} head {head:.2} |");
            let mut y = graspsim::nets::host::resize_align_corners(x.clone(), [224, 224]);
            for (i, (conv, norm)) in r.convs.iter().zip(&r.norms).enumerate() {
                let layer = || frozen.run(|| conv_bn(conv, norm, y.clone(), true));
                line += &format!(" conv{i} {:.2}", tm(layer, d4));
                y = layer();
                if i + 1 < r.convs.len() {
                    // A fresh (unshared) input each time, as in the forward: a shared one is copied.
                    let fresh = || Tensor::<4>::from_data(y.to_data(), &d);
                    let copy = tm(fresh, d4);
                    line += &format!(" pool{i} {:.2}", tm(|| ops::max_pool2d(fresh(), 2, 2, 0), d4) - copy);
                    y = ops::max_pool2d(y, 2, 2, 0);
                }
            }
            println!("{line}");
        });
    }
}
