use graspsim::scenes::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let seed: u64 = args[1].parse().unwrap();
    let n: usize = args[2].parse().unwrap();
    let split = if args.len() > 3 { Some(graspsim::tools::Split::Unseen) } else { None };
    let spec = layout("clutter", seed, &SceneOptions { objects: Some(n), split, ..Default::default() }).unwrap();
    let mut s = Scene::build(spec).unwrap();
    for k in 0..5000 {
        s.step_held().unwrap(); s.cap_speeds();
        if k % 500 == 499 {
            print!("t={:.1} ncon {}:", s.data.time(), s.data.ncon());
            let v = s.data.qvel().to_vec();
            for (i, o) in s.objects.iter().enumerate() {
                let d = &v[o.dof_adr..o.dof_adr + 6];
                let l = (d[0]*d[0]+d[1]*d[1]+d[2]*d[2]).sqrt(); let w = (d[3]*d[3]+d[4]*d[4]+d[5]*d[5]).sqrt();
                if l > 1e-3 || w > 0.05 { let p = s.object_pos(i); print!(" [{} v={:.4} w={:.3} z={:.3}]", o.instance, l, w, p[2]); }
            }
            println!();
        }
    }
}
