//! Every tool's `grasp_hint` is a pinch that holds: a bare two-pad rig with the 2F-85's pad
//! geometry (22 mm wide, 19 mm tall, 8 mm thick), pad contact parameters (friction 1.0,
//! condim 4) and grip force (~60 N per pad), placed at the hint, closes, lifts the tool
//! 10 cm and holds it for 2 s, by contact and friction alone. (The full UR5 grasp test
//! belongs to the grasp controller.)
//!
//! Thin tools need the pads' lower edges at the table (here 0.2 mm above it) and a closing
//! speed like the real gripper's (~0.1 m/s, 0.2 mm per step): with the pads 1 mm up or
//! closing at 0.4 m/s, MuJoCo resolves the pad/blade overlap vertically and the pad rides
//! up over a 2 mm forceps arm.
use std::sync::Arc;

use graspsim::mujoco::{Data, Model, ObjKind};
use graspsim::assets::asset_root;
use graspsim::tools::{self, Tool};

fn rig_xml(t: &Tool) -> String {
    let g = &t.grasp;
    let (gx, gy) = (0.5 + g.pos_mm[0] * 1e-3, g.pos_mm[1] * 1e-3);
    let (c, s) = ((0.5 * g.yaw_rad).cos(), (0.5 * g.yaw_rad).sin());
    let root = asset_root().canonicalize().unwrap().display().to_string();
    let pad = r#"type="box" size="0.004 0.011 0.0095" contype="2" conaffinity="0" friction="1.0 0.005 0.0001" condim="4" solref="0.004 1" solimp="0.95 0.99 0.001""#;
    format!(
        r#"<mujoco model="pinch">
  <include file="{root}/models/table.xml"/>
  <worldbody>
    {tool}
    <body name="rig" pos="{gx} {gy} 0.0097" quat="{c} 0 0 {s}">
      <joint name="lift" type="slide" axis="0 0 1" damping="300"/>
      <inertial pos="0 0 0" mass="0.5" diaginertia="1e-3 1e-3 1e-3"/>
      <body name="lf">
        <joint name="lf" type="slide" axis="-1 0 0" range="0 0.045" damping="600"/>
        <inertial pos="0.0465 0 0" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
        <geom name="lpad" pos="0.0465 0 0" {pad}/>
      </body>
      <body name="rf">
        <joint name="rf" type="slide" axis="1 0 0" range="0 0.045" damping="600"/>
        <inertial pos="-0.0465 0 0" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
        <geom name="rpad" pos="-0.0465 0 0" {pad}/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="lift" joint="lift" kp="20000"/>
    <position name="lf" joint="lf" kp="3000" forcelimited="true" forcerange="-60 60"/>
    <position name="rf" joint="rf" kp="3000" forcelimited="true" forcerange="-60 60"/>
  </actuator>
</mujoco>"#,
        tool = t.body_xml("tool", [0.5, 0.0, 0.0005], [1.0, 0.0, 0.0, 0.0], "")
    )
}

/// Pads start fully open (inner faces 42.5 mm from the centre) around the hint; finger qpos
/// is the closing travel.
fn pinch(t: &Tool) -> Result<(), String> {
    let m = Arc::new(Model::from_xml_str(&rig_xml(t), &t.name).map_err(|e| e.to_string())?);
    let mut d = Data::new(m.clone()).unwrap();
    let body = m.id(ObjKind::Body, "tool").unwrap();
    let lift = m.jnt_qposadr(m.id(ObjKind::Joint, "lift").unwrap());
    let dt = m.timestep();
    let z = |d: &Data| d.xpos()[3 * body + 2];
    let step = |d: &mut Data, secs: f64, ctrl: &dyn Fn(f64) -> [f64; 3]| -> Result<(), String> {
        let n = (secs / dt).round() as usize;
        for i in 0..n {
            let c = ctrl(i as f64 * dt);
            d.ctrl_mut().copy_from_slice(&c);
            d.step().map_err(|e| e.to_string())?;
        }
        Ok(())
    };
    // The tool rests; the fingers close with the drive saturated (as the 2F-85's "close").
    step(&mut d, 0.2, &|_| [0.0, 0.0, 0.0])?;
    let z0 = z(&d);
    step(&mut d, 0.8, &|_| [0.0, 0.045, 0.045])?;
    if std::env::var("PINCH_DEBUG").is_ok() {
        let lf = m.jnt_qposadr(m.id(ObjKind::Joint, "lf").unwrap());
        let rf = m.jnt_qposadr(m.id(ObjKind::Joint, "rf").unwrap());
        eprintln!("{}: fingers {:.4} {:.4} hint {:?} tool z {:.4}", t.name, d.qpos()[lf], d.qpos()[rf], t.grasp, z(&d));
        let lp = m.id(ObjKind::Geom, "lpad").unwrap();
        eprintln!("   lpad at {:?}", &d.geom_xpos()[3 * lp..3 * lp + 3]);
        for g in 0..m.ngeom() { if m.geom_body(g) == body { let p = &d.geom_xpos()[3*g..3*g+3]; if (p[0] - d.geom_xpos()[3*lp]).abs() < 0.02 { eprintln!("   {} at {:?} size {:?}", m.name(ObjKind::Geom, g), p, m.geom_size(g)); } } }
        for c in d.contacts() {
            eprintln!("   {} {} d={:.5} f={:.2} pos={:?}", m.name(ObjKind::Geom, c.geom1), m.name(ObjKind::Geom, c.geom2), c.dist, c.force[0], c.pos);
        }
    }
    let close = |lz: f64| [lz, 0.045, 0.045];
    step(&mut d, 1.0, &|t| close(0.1 * t.min(1.0)))?;
    let z_lift = z(&d);
    step(&mut d, 2.0, &|_| close(0.1))?;
    let z_end = z(&d);
    let rig_z = d.qpos()[lift];
    if z_end - z0 < 0.095 || (z_lift - z_end).abs() > 0.005 {
        return Err(format!(
            "{}: tool rose {:.1} mm (rig {:.1} mm), slipped {:.1} mm during the hold",
            t.name,
            (z_end - z0) * 1e3,
            rig_z * 1e3,
            (z_lift - z_end) * 1e3
        ));
    }
    Ok(())
}

fn check(chunk: usize) {
    let cat = tools::builtin_catalog();
    let failures: Vec<String> =
        cat.iter().skip(9 * chunk).take(9).filter_map(|t| pinch(t).err()).collect();
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn grasp_hints_hold_chunk0() {
    check(0);
}
#[test]
fn grasp_hints_hold_chunk1() {
    check(1);
}
#[test]
fn grasp_hints_hold_chunk2() {
    check(2);
}
#[test]
fn grasp_hints_hold_chunk3() {
    check(3);
}
