#![allow(dead_code)]
use std::sync::Arc;

use graspsim::mujoco::{Data, Model};
use graspsim::scene::asset_root;

/// An MJCF scene with the shared table + robot and extra world-body XML, compiled from memory.
pub fn scene_with(extra_worldbody: &str) -> Arc<Model> {
    let root = asset_root();
    let xml = format!(
        r#"<mujoco model="test">
  <include file="{}/models/table.xml"/>
  <include file="{}/models/ur5_2f85.xml"/>
  <worldbody>{extra_worldbody}</worldbody>
</mujoco>"#,
        root.display(),
        root.display()
    );
    Arc::new(Model::from_xml_str(&xml, "test scene").unwrap_or_else(|e| panic!("{e}")))
}

pub fn body_pos(d: &Data, b: usize) -> nalgebra::Point3<f64> {
    let p = &d.xpos()[3 * b..3 * b + 3];
    nalgebra::Point3::new(p[0], p[1], p[2])
}
