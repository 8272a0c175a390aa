//! Rendered depth against geometry: metric depth on a block and the table, deprojection, and
//! the wrist camera's view of the 2 mm bar.
mod common;

use graspsim::robot::camera::Renderer;
use graspsim::mujoco::Data;
use graspsim::scenes::World;
use nalgebra::Point3;

/// A 40 mm block (top at z = 0.040) at (0.5, 0.45), away from the arm, and a camera 0.5 m above the table looking
/// straight down at (0.5, 0.45) (camera x = world x, image down = world -y).
fn block_scene() -> std::sync::Arc<graspsim::mujoco::Model> {
    common::scene_with(
        r#"<body name="block" pos="0.5 0.45 0.02"><geom type="box" size="0.03 0.03 0.02" contype="0" conaffinity="0"/></body>
           <camera name="top" pos="0.5 0.45 0.5" xyaxes="1 0 0 0 1 0" fovy="45"/>"#,
    )
}

#[test]
fn depth_is_metric_on_block_and_table() {
    let model = block_scene();
    let mut data = Data::new(model.clone()).unwrap();
    data.forward().unwrap();
    let mut r = Renderer::new(&model, 300, 300).unwrap();
    let f = r.render(&mut data, "top").unwrap();
    // Centre: block top 0.46 m away. Corner region: table 0.5 m away.
    for (u, v) in [(150, 150), (140, 160), (160, 140)] {
        let z = f.depth_at(u, v) as f64;
        assert!((z - 0.46).abs() < 0.5e-3, "block top at ({u},{v}): {z}");
    }
    for (u, v) in [(10, 10), (290, 20), (15, 280)] {
        let z = f.depth_at(u, v) as f64;
        assert!((z - 0.5).abs() < 0.5e-3, "table at ({u},{v}): {z}");
    }
}

#[test]
fn pixels_deproject_to_their_world_points() {
    let model = block_scene();
    let mut data = Data::new(model.clone()).unwrap();
    data.forward().unwrap();
    let mut r = Renderer::new(&model, 300, 300).unwrap();
    let f = r.render(&mut data, "top").unwrap();
    // Table points project to pixels and come back within 1 mm.
    for world in [Point3::new(0.42, 0.37, 0.0), Point3::new(0.6, 0.55, 0.0), Point3::new(0.55, 0.38, 0.0)] {
        let (u, v) = f.project(&world).expect("in front of the camera");
        let (ui, vi) = (u.round() as usize, v.round() as usize);
        let back = f.deproject(ui, vi).expect("valid depth");
        // Rounding to the pixel centre moves the point by at most half a pixel (~0.5 mm here).
        let pixel_m = 0.5 / f.intrinsics.fx;
        let expected = f.pose * f.intrinsics.deproject(ui as f64, vi as f64, 0.5);
        assert!((back - expected).norm() < 1e-3, "{world:?}: {back:?} vs {expected:?}");
        assert!((back - world).norm() < 1e-3 + pixel_m, "{world:?} came back as {back:?}");
    }
    // The block's top corner region deprojects onto the block top plane.
    let p = f.deproject(150, 150).unwrap();
    assert!((p - Point3::new(0.5, 0.45, 0.04)).norm() < 2e-3, "{p:?}");
}

#[test]
fn wrist_camera_sees_the_thin_bar() {
    let model = graspsim::assets::load_scene("bar").unwrap();
    let mut sim = World::from_model(model).unwrap();
    let mut r = Renderer::new(&sim.model, 300, 300).unwrap();
    let f = r.render(&mut sim.data, graspsim::robot::camera::WRIST_CAMERA).unwrap();
    let bar_top = f.deproject(150, 150).unwrap();
    let table = f.deproject(20, 20).unwrap();
    assert!((bar_top.z - 0.002).abs() < 0.5e-3, "bar top at z = {}", bar_top.z);
    assert!(table.z.abs() < 0.5e-3, "table at z = {}", table.z);
    assert!((bar_top.x - 0.5).abs() < 2e-3 && bar_top.y.abs() < 2e-3);
}

#[test]
fn segmentation_names_the_geom_under_each_pixel() {
    let model = graspsim::assets::load_scene("bar").unwrap();
    let mut sim = World::from_model(model).unwrap();
    let mut r = Renderer::new(&sim.model, 300, 300).unwrap();
    let ids = r.render_geom_ids(&mut sim.data, graspsim::robot::camera::WRIST_CAMERA).unwrap();
    let bar = sim.model.id(graspsim::mujoco::ObjKind::Geom, "bar_geom").unwrap() as i32;
    let table = sim.model.id(graspsim::mujoco::ObjKind::Geom, "table").unwrap() as i32;
    assert_eq!(ids[150 * 300 + 150], bar);
    assert_eq!(ids[20 * 300 + 20], table);
}

/// The segmentation pass gives the colour pass's depth, to the bit, on the thin bar and the
/// table seen from the wrist camera (a step that needs no colour renders once,
/// `Renderer::render_depth_and_geom_ids`).
#[test]
fn the_segmentation_pass_gives_the_colour_pass_depth() {
    let model = graspsim::assets::load_scene("bar").unwrap();
    let mut world = World::from_model(model).unwrap();
    let mut r = Renderer::new(&world.model, 300, 300).unwrap();
    let cam = graspsim::robot::camera::WRIST_CAMERA;
    let colour = r.render(&mut world.data, cam).unwrap();
    let (depth_only, ids) = r.render_depth_and_geom_ids(&mut world.data, cam).unwrap();
    assert!(depth_only.rgb.is_empty() && colour.rgb.len() == 3 * 300 * 300);
    assert_eq!(ids, r.render_geom_ids(&mut world.data, cam).unwrap());
    let seen = colour.depth.iter().filter(|&&z| z > 0.0).count();
    assert!(seen > 300 * 300 / 2, "the wrist camera sees the table ({seen} pixels)");
    let differ = colour.depth.iter().zip(&depth_only.depth).filter(|(a, b)| a.to_bits() != b.to_bits()).count();
    assert_eq!(differ, 0, "{differ} pixels' depth differs between the passes");
}
