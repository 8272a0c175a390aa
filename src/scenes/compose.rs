//! A layout composed into MJCF text with the table, robot, bin and cameras.

use crate::assets::asset_root;
use crate::robot::arm::{Arm, UR5_MODEL};
use crate::tools;
use std::fmt::Write;

use super::*;

/// The scene's MJCF text (includes by absolute path, so it compiles from a string).
pub fn compose(spec: &SceneSpec) -> Result<String, ScenesError> {
    compose_with_arm(spec, &Arm::Ur5)
}

/// The scene's MJCF text with `arm` in place of the UR5 (the same text for the UR5).
pub fn compose_with_arm(spec: &SceneSpec, arm: &Arm) -> Result<String, ScenesError> {
    let cfg = config(&spec.scene)?;
    let arm_sections = super::arm::sections(arm)?;
    let root = asset_root();
    let root = root.canonicalize().unwrap_or(root);
    let mut s = String::new();
    writeln!(s, "<!-- graspsim generated scene '{}', seed {} ({} split, {} tools). -->", spec.scene, spec.seed, spec.split, spec.objects.len()).unwrap();
    writeln!(s, r#"<mujoco model="{}_seed{}">"#, spec.scene, spec.seed).unwrap();
    for inc in &cfg.includes {
        match &arm_sections {
            Some(sections) if inc == UR5_MODEL => s.push_str(sections),
            _ => writeln!(s, r#"  <include file="{}"/>"#, root.join(inc).display()).unwrap(),
        }
    }
    writeln!(s, r#"  <size nconmax="{}" njmax="{}"/>"#, cfg.size.nconmax, cfg.size.njmax).unwrap();
    if spec.randomise.is_some() {
        // White until domain randomisation paints it (see table_texture.rs).
        let n = super::table_texture::TEXTURE_SIZE;
        let name = super::table_texture::TABLE_TEXTURE;
        writeln!(s, r#"  <asset><texture name="{name}" type="2d" builtin="flat" rgb1="1 1 1" width="{n}" height="{n}"/></asset>"#).unwrap();
    }
    // Look every tool up once; imported ones bring mesh assets (built-in ones none, so their
    // scenes' text is what it always was).
    let mut tools_used: Vec<tools::Tool> = Vec::new();
    for o in &spec.objects {
        if !tools_used.iter().any(|t| t.name == o.tool) {
            tools_used.push(tools::find(&o.tool).ok_or_else(|| ScenesError::UnknownTool(o.tool.clone()))?);
        }
    }
    let meshes: String = tools_used.iter().map(|t| t.asset_xml("    ")).collect();
    if !meshes.is_empty() {
        // MuJoCo collides a mesh with the general convex-convex test (MPR), which makes one
        // contact point per pair; a pad pinching a flat hull then holds it at one point that
        // jumps between the corners of the overlap step to step, rocking the tool out of the
        // grip. multiccd makes the test return several points over the contact patch, as the
        // dedicated box-box test does for the built-in tools. Scenes of built-in tools only are
        // left as they were (multiccd would also change their ellipsoid and cylinder contacts).
        writeln!(s, "  <option><flag multiccd=\"enable\"/></option>").unwrap();
        writeln!(s, "  <asset>\n{meshes}  </asset>").unwrap();
    }
    writeln!(s, "  <worldbody>").unwrap();
    for c in &cfg.cameras {
        writeln!(
            s,
            r#"    <camera name="{}" pos="{} {} {}" xyaxes="{}" fovy="{}"/>"#,
            c.name,
            c.pos[0],
            c.pos[1],
            c.pos[2],
            c.xyaxes(),
            c.fovy
        )
        .unwrap();
    }
    for o in &spec.objects {
        let t = tools_used.iter().find(|t| t.name == o.tool).expect("looked up above");
        s.push_str(&t.body_xml(&o.instance, o.pos, o.quat, "    "));
    }
    writeln!(s, "  </worldbody>\n</mujoco>").unwrap();
    Ok(s)
}
