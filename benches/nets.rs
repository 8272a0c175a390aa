//! Forward and training-step timings of every grasp net at 300×300 (median of N runs).
//!
//! `cargo bench --bench nets [-- [--backend cpu|wgpu] [--nets a,b] [--threads 1,2] [--stock] [--train] [--train-nets a,b] [--runs N] [--peer PEER.json]]`
//! Plain std::time; no assertions. Thread counts run inside a dedicated rayon pool. `--peer`
//! takes the medians `benches/peer_onnxruntime.py` wrote (`benches/compare_peer.sh` runs both)
//! and adds our time over ONNX Runtime's for the same net and thread count.

use std::time::Instant;

use burn::tensor::{Device, Tensor, TensorData};
use graspsim::nets::registry::{self, Net};
use graspsim::nets::train::{Trainer, WidthLoss};
use graspsim::training::batch::Batch;
use graspsim::training::objective::{objective, Penalties};
use graspsim::nets::{Backend, Kernels, INPUT_SIZE};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn input(n: usize, d: &Device) -> Tensor<4> {
    let s = INPUT_SIZE;
    let v: Vec<f32> = (0..n * s * s).map(|i| ((i % 977) as f32 * 0.013).sin() * 0.2).collect();
    Tensor::from_data(TensorData::new(v, [n, 1, s, s]), d)
}

/// CPU time of the whole process (all threads), ms.
fn cpu_ms() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 * 1e3 + ts.tv_nsec as f64 / 1e6
}

/// (median wall ms, median CPU ms) per forward.
fn time_forward(net: &Net, d: &Device, runs: usize) -> (f64, f64) {
    for _ in 0..2 {
        let _ = net.forward(input(1, d)).into_data();
    }
    let (mut ts, mut cs) = (Vec::new(), Vec::new());
    for _ in 0..runs {
        let x = input(1, d);
        let (t, c) = (Instant::now(), cpu_ms());
        let _ = net.forward(x).into_data();
        cs.push(cpu_ms() - c);
        ts.push(t.elapsed().as_secs_f64() * 1e3);
    }
    (median(ts), median(cs))
}

fn time_train(name: &str, d: &Device, runs: usize) -> f64 {
    graspsim::os::allocator::keep_freed_memory(); // as `sim train` does
    let d = d.clone().autodiff();
    let mut model = registry::build(name, &d, 0).unwrap().model;
    let x = input(8, &d);
    let t = Tensor::<4>::zeros([8, 4, INPUT_SIZE, INPUT_SIZE], &d);
    // The regressor's target: one rectangle per image (`regressor::target_row`'s units).
    let rect = Tensor::<2>::from_data(TensorData::new([0.05f32, -0.1, 0.3, 0.15, 0.07, 1.0].repeat(8), [8, 6]), &d);
    let batch = || Batch { input: x.clone(), maps: t.clone(), rect: rect.clone() };
    let mut tr = Trainer::adam(1e-3);
    let mut ts = Vec::new();
    for i in 0..runs + 1 {
        let s = Instant::now();
        let (m, _) = tr.step_on(model, |m| objective(m, batch(), &Penalties::default(), WidthLoss::default()));
        model = m;
        if i > 0 {
            ts.push(s.elapsed().as_secs_f64() * 1e3);
        }
    }
    median(ts)
}

fn arg(args: &[String], key: &str) -> Option<String> {
    args.iter().position(|a| a == key).and_then(|i| args.get(i + 1).cloned())
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let nets: Vec<String> = arg(&args, "--nets")
        .map(|s| s.split(',').map(String::from).collect())
        .unwrap_or_else(|| registry::names().into_iter().map(String::from).collect());
    let threads: Vec<usize> = arg(&args, "--threads")
        .map(|s| s.split(',').map(|t| t.parse().unwrap()).collect())
        .unwrap_or(vec![1, 2]);
    let runs: usize = arg(&args, "--runs").map(|s| s.parse().unwrap()).unwrap_or(15);
    let modes: Vec<bool> = if args.iter().any(|a| a == "--stock") { vec![false, true] } else { vec![true] };
    let train = args.iter().any(|a| a == "--train");
    let thawed = args.iter().any(|a| a == "--thawed");
    let backend: Backend = arg(&args, "--backend").unwrap_or("cpu".into()).parse().unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2)
    });
    let d = backend.device().unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2)
    });
    let peer: serde_json::Value = match arg(&args, "--peer") {
        Some(p) => std::fs::read_to_string(&p).ok().and_then(|t| serde_json::from_str(&t).ok()).unwrap_or_else(|| {
            eprintln!("error: {p}: not a readable peer results file (JSON)");
            std::process::exit(2)
        }),
        None => serde_json::Value::Null,
    };
    let bname = match backend {
        Backend::Cpu => "cpu (flex)",
        Backend::Wgpu => "wgpu",
    };

    println!("| net | backend | path | threads | ms/forward (wall) | CPU ms/forward | GMAC | GFLOP/s (wall) | ONNX Runtime ms | ours / ORT |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for name in &nets {
        for &fast in &modes {
            // Frozen, as a grasp source runs it (`--thawed`: each pass derives its operands again).
            let net = registry::build(name, &d, 0).unwrap();
            let mut net = if thawed { net } else { net.freeze() };
            let macs = net.model.macs(INPUT_SIZE, INPUT_SIZE) as f64;
            net.kernels = if fast { Kernels::Fast } else { Kernels::Stock };
            for &th in &threads {
                let pool = rayon::ThreadPoolBuilder::new().num_threads(th).build().unwrap();
                let (ms, cpu) = pool.install(|| time_forward(&net, &d, runs));
                let ort = peer[name.as_str()][th.to_string()].as_f64();
                let (ort_ms, ratio) = ort.map_or(("-".into(), "-".into()), |o| (format!("{o:.1}"), format!("{:.2}", ms / o)));
                println!(
                    "| {name} | {bname} | {} | {th} | {ms:.1} | {cpu:.1} | {:.3} | {:.1} | {ort_ms} | {ratio} |",
                    if fast { "fast" } else { "stock" },
                    macs / 1e9,
                    2.0 * macs / (ms * 1e6)
                );
            }
        }
    }
    if train {
        println!();
        println!("| net | path | threads | ms/train step (batch 8, 300x300, fwd+loss+bwd+Adam) |");
        println!("|---|---|---|---|");
        let train_nets: Vec<String> = arg(&args, "--train-nets")
            .map(|s| s.split(',').map(String::from).collect())
            .unwrap_or_else(|| vec!["ggcnn".into(), "ggcnn2".into(), registry::SHIPPED_HGGCNN.into()]);
        // With --stock also the Burn-op formulations under Burn's autodiff (training before the
        // custom autodiff ops of nets/trainable.rs).
        let train_kernels: Vec<(Kernels, &str)> = if modes.len() > 1 {
            vec![(Kernels::Fast, "fast"), (Kernels::FastBurnOps, "burn-ops"), (Kernels::Stock, "stock")]
        } else {
            vec![(Kernels::Fast, "fast")]
        };
        for name in &train_nets {
            for &(kernels, label) in &train_kernels {
                for &th in &threads {
                    let pool = rayon::ThreadPoolBuilder::new().num_threads(th).build().unwrap();
                    let ms = pool.install(|| kernels.run(|| time_train(name, &d, 3)));
                    println!("| {name} | {label} | {th} | {ms:.0} |");
                }
            }
        }
    }
}
