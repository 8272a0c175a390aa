//! A layout composed into MJCF text with the table, robot, bin and cameras.

use crate::assets::asset_root;
use crate::tools;
use std::fmt::Write;

use super::*;

/// The scene's MJCF text (includes by absolute path, so it compiles from a string).
pub fn compose(spec: &SceneSpec) -> Result<String, ScenesError> {
    let cfg = config(&spec.scene)?;
    let root = asset_root();
    let root = root.canonicalize().unwrap_or(root);
    let mut s = String::new();
    writeln!(s, "<!-- graspsim generated scene '{}', seed {} ({} split, {} tools). -->", spec.scene, spec.seed, spec.split, spec.objects.len()).unwrap();
    writeln!(s, r#"<mujoco model="{}_seed{}">"#, spec.scene, spec.seed).unwrap();
    for inc in &cfg.includes {
        writeln!(s, r#"  <include file="{}"/>"#, root.join(inc).display()).unwrap();
    }
    writeln!(s, r#"  <size nconmax="{}" njmax="{}"/>"#, cfg.size.nconmax, cfg.size.njmax).unwrap();
    if spec.randomise.is_some() {
        // White until domain randomisation paints it (see table_texture.rs).
        let n = super::table_texture::TEXTURE_SIZE;
        let name = super::table_texture::TABLE_TEXTURE;
        writeln!(s, r#"  <asset><texture name="{name}" type="2d" builtin="flat" rgb1="1 1 1" width="{n}" height="{n}"/></asset>"#).unwrap();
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
        let t = tools::find(&o.tool).ok_or_else(|| ScenesError::UnknownTool(o.tool.clone()))?;
        s.push_str(&t.body_xml(&o.instance, o.pos, o.quat, "    "));
    }
    writeln!(s, "  </worldbody>\n</mujoco>").unwrap();
    Ok(s)
}
