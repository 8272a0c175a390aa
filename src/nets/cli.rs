//! `sim nets`: list the nets, run one once, import PyTorch weights, export ONNX.

use std::path::{Path, PathBuf};

use burn::tensor::Device;

use super::{Backend, NetGraspSource};

use super::registry;
use super::NetError;

/// Prints every registered net with its parameter count and MACs at 300×300.
pub fn list(json: bool) -> Result<(), NetError> {
    let device = Device::flex();
    let rows: Vec<registry::NetInfo> =
        registry::names().into_iter().map(|n| registry::info(n, &device)).collect::<Result<_, _>>()?;
    if json {
        println!("{}", serde_json::to_string_pretty(&rows).expect("NetInfo serialises"));
    } else {
        println!("{:<16} {:>10} {:>14}", "name", "params", "macs@300");
        for r in &rows {
            let mark = if r.name == registry::DEFAULT_NET { " (default)" } else { "" };
            println!("{:<16} {:>10} {:>14}{}", r.name, r.params, r.macs, mark);
        }
    }
    Ok(())
}

/// Arguments of `sim nets`.
#[derive(Debug, clap::Args)]
pub struct NetsArgs {
    /// Print a JSON list of {name, params, macs}.
    #[arg(long)]
    pub json: bool,
    /// Run this net (or onnx:FILE.onnx) once on a synthetic depth image and print its best
    /// grasps and timing.
    #[arg(long, value_name = "NET")]
    pub run: Option<String>,
    /// Backend for --run.
    #[arg(long, value_enum, default_value = "cpu")]
    pub backend: Backend,
    /// Weights for --run (a graspsim .bpk file); seeded random weights when absent.
    #[arg(long, value_name = "PATH")]
    pub weights: Option<PathBuf>,
    /// Convert a PyTorch state dict (.pt; dougsm/ggcnn's or GR-ConvNet's layout) for --net into
    /// a graspsim weight file --out.
    #[arg(long, value_name = "PT", requires_all = ["net", "out"])]
    pub import: Option<PathBuf>,
    /// Net of --import (ggcnn, ggcnn2 or grconvnet).
    #[arg(long)]
    pub net: Option<String>,
    /// Output path of --import or --export.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Export this net as ONNX to --out (with --weights, else its shipped weights/NET.bpk), for
    /// onnxruntime, tract, OpenCV or TensorRT; `--grasp onnx:FILE` runs it back in trials.
    #[arg(long, value_name = "NET", requires = "out", conflicts_with = "import")]
    pub export: Option<String>,
    /// Export seeded random weights instead (speed comparisons of nets with no weights shipped).
    #[arg(long, value_name = "SEED", requires = "export", conflicts_with = "weights")]
    pub seeded: Option<u64>,
}

/// Entry point for the `nets` subcommand.
pub fn run(args: &NetsArgs) -> Result<(), NetError> {
    if let (Some(pt), Some(net), Some(out)) = (&args.import, &args.net, &args.out) {
        let device = Device::flex();
        let n = super::import::import_pytorch(net, pt, &device)?;
        super::weights::save(&n, out)?;
        println!("imported {} into {}", pt.display(), out.display());
        return Ok(());
    }
    if let (Some(name), Some(out)) = (&args.export, &args.out) {
        let (net, from) = match args.seeded {
            Some(seed) => (registry::build(name, &Device::flex(), seed)?, format!("seeded random weights, seed {seed}")),
            None => {
                let weights = args.weights.clone().unwrap_or_else(|| crate::assets::shipped_weights().join(format!("{name}.bpk")));
                (super::weights::load(name, &weights, &Device::flex())?, weights.display().to_string())
            }
        };
        crate::files::write(out, &super::onnx::to_onnx(&net)).map_err(|e| NetError::Io { path: out.clone(), source: e })?;
        println!("exported {name} ({from}) to {}", out.display());
        return Ok(());
    }
    if let Some(name) = &args.run {
        return run_once(name, args.backend, args.weights.as_deref());
    }
    list(args.json)
}

/// One synthetic forward: a table-top with a box, 0.5 m away. `name` may be `onnx:FILE`.
fn run_once(name: &str, backend: Backend, weights: Option<&Path>) -> Result<(), NetError> {
    let s = super::INPUT_SIZE;
    let mut depth = vec![0.5f32; s * s];
    for r in 120..180 {
        for c in 130..170 {
            depth[r * s + c] = 0.45;
        }
    }
    depth[0] = f32::NAN;
    let mut predict: Box<dyn FnMut() -> Result<super::GraspMaps, NetError>> = match super::onnx::file_of(name) {
        Some(file) => {
            let net = super::onnx::OnnxNet::load(file).map_err(NetError::Onnx)?;
            let depth = depth.clone();
            Box::new(move || {
                let raw = net.raw_image(&depth, None).map_err(NetError::Onnx)?;
                Ok(super::postprocess::postprocess(&raw, s))
            })
        }
        None => {
            let mut src = NetGraspSource::new(name, weights, backend)?;
            let depth = depth.clone();
            Box::new(move || src.predict(&depth))
        }
    };
    let _ = predict()?;
    let t = std::time::Instant::now();
    let maps = predict()?;
    let ms = t.elapsed().as_secs_f64() * 1e3;
    let grasps = super::postprocess::find_grasps(&maps, &super::PeakParams::default());
    let on = if super::onnx::file_of(name).is_some() { "tract" } else { backend.name() };
    println!("{name} on {on}: {ms:.1} ms (forward + post-processing)");
    for g in grasps.iter().take(5) {
        println!(
            "  grasp row {} col {} angle {:.3} rad width {:.1} px quality {:.3}",
            g.row, g.col, g.angle, g.width_px, g.quality
        );
    }
    Ok(())
}
