use graspsim::tools;
fn main() {
    let cat = tools::catalog();
    let dir = std::path::PathBuf::from("/tmp/tools_gen");
    tools::write_all(&dir).unwrap();
    for t in &cat {
        let i = t.info();
        let m = graspsim::mujoco::Model::from_file(dir.join(format!("{}.xml", t.name)));
        let (mj, ng) = match &m { Ok(m) => (m.body_mass(1), m.ngeom()), Err(e) => { println!("ERR {}: {e}", t.name); (0.0, 0) } };
        let mind = t.parts.iter().map(|p| p.shape.min_dim()).fold(f64::MAX, f64::min);
        println!("{:<24} L{:>6.1} W{:>5.1} T{:>5.2} m{:>7.2}g mj{:>7.2}g ng{} min{:.2} grasp {:?} w{}", t.name, i.length_mm, i.width_mm, i.thickness_mm, i.mass_kg*1000.0, mj*1000.0, ng, mind, i.grasp_hint.pos_mm, i.grasp_hint.width_mm);
    }
}
