use std::time::Instant;
use graspsim::nets::postprocess::{find_grasps, postprocess, PeakParams};
use graspsim::nets::preprocess::prepare;
use graspsim::nets::{Backend, NetGraspSource};

fn main() {
    let mut src = NetGraspSource::new("ggcnn", None, Backend::Cpu).unwrap();
    let depth = vec![0.5f32; 300 * 300];
    let _ = src.raw(&depth).unwrap();
    let t = Instant::now();
    let x = prepare(&depth, 300);
    let t_pre = t.elapsed().as_secs_f64() * 1e3;
    let t = Instant::now();
    let raw = src.raw(&depth).unwrap();
    let t_raw = t.elapsed().as_secs_f64() * 1e3;
    let t = Instant::now();
    let maps = postprocess(&raw, 300);
    let t_post = t.elapsed().as_secs_f64() * 1e3;
    let t = Instant::now();
    let g = find_grasps(&maps, &PeakParams::default());
    let t_peaks = t.elapsed().as_secs_f64() * 1e3;
    println!("prepare {t_pre:.2} raw(prepare+forward) {t_raw:.2} postprocess {t_post:.2} peaks {t_peaks:.2} ms ({} grasps, {})", g.len(), x.len());
}
