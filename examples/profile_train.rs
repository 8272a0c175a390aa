//! Splits one training step (batch 8, 300×300) into forward, backward and Adam, in process CPU ms.
//! `cargo run --release --example profile_train -- ggcnn [stock|burn-ops|fast] [THREADS] [STEPS]` (default:
//! `fast`, the custom autodiff ops of `nets/trainable.rs`, on one thread), and `STEPS` (default 3)
//! after them, e.g. for `perf` past the first step's page faults.
use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::{Device, Distribution, Tensor};
use graspsim::nets::{registry, train, Kernels};

fn cpu_ms() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 * 1e3 + ts.tv_nsec as f64 / 1e6
}

fn main() {
    let name = std::env::args().nth(1).unwrap_or("ggcnn".into());
    let kernels = match std::env::args().nth(2).as_deref() {
        Some("stock") => Kernels::Stock,
        Some("burn-ops") => Kernels::FastBurnOps,
        _ => Kernels::Fast,
    };
    graspsim::os::allocator::keep_freed_memory(); // as `sim train` does
    let d = Device::flex().autodiff();
    let threads = std::env::args().nth(3).and_then(|t| t.parse().ok()).unwrap_or(1);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| kernels.run(|| {
        let mut model = registry::build(&name, &d, 0).unwrap().model;
        let x = Tensor::<4>::random([8, 1, 300, 300], Distribution::Default, &d);
        let t = Tensor::<4>::random([8, 4, 300, 300], Distribution::Default, &d);
        let mut opt = AdamConfig::new().init();
        let steps = std::env::args().nth(4).and_then(|t| t.parse().ok()).unwrap_or(3);
        for it in 0..steps {
            let c0 = cpu_ms();
            let l = train::loss(model.forward(x.clone()), t.clone());
            let v = l.clone().into_scalar::<f32>();
            let c1 = cpu_ms();
            let grads = GradientsParams::from_grads(l.backward(), &model);
            let c2 = cpu_ms();
            model = opt.step(1e-3, model, grads);
            let _ = model.forward(x.clone().slice([0..1, 0..1, 0..64, 0..64])).into_data();
            let c3 = cpu_ms();
            println!("{name} step {it}: forward+loss {:.0} backward {:.0} adam {:.0} ms CPU (loss {v:.4})", c1 - c0, c2 - c1, c3 - c2);
        }
    }));
}
