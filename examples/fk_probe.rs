use graspsim::mujoco::*;
use std::sync::Arc;
fn main() {
    let m = Arc::new(Model::from_file(graspsim::scene::asset_root().join("scenes/empty.xml")).unwrap());
    let mut d = Data::new(m.clone()).unwrap();
    println!("nq {} njnt {} joints {:?}", m.nq(), m.njnt(), m.names(ObjKind::Joint));
    let poses: Vec<Vec<f64>> = vec![vec![0.0;6], vec![0.0,-1.5708,0.0,-1.5708,0.0,0.0], vec![0.0,1.5708,0.0,1.5708,0.0,0.0], vec![0.0,-1.5708,0.0,0.0,0.0,0.0]];
    for p in poses {
        d.reset();
        for i in 0..6 { d.qpos_mut()[i] = p[i]; }
        d.forward().unwrap();
        print!("{:?}:", p);
        for b in ["upper_arm_link","forearm_link","wrist_1_link","wrist_3_link","left_finger"] {
            let id = m.id(ObjKind::Body, b).unwrap();
            let x = &d.xpos()[3*id..3*id+3];
            print!(" {b}=({:.2},{:.2},{:.2})", x[0], x[1], x[2]);
        }
        println!();
    }
}
