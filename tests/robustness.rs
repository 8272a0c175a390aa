//! Determinism, MuJoCo errors and warnings surfaced as Rust errors, and bad input.
mod common;

use std::process::Command;

use graspsim::control::motion::{hold, move_joints};
use graspsim::mujoco::{Data, MjError, Model};
use graspsim::robot::HOME_Q;
use graspsim::scenes::World;

fn scripted_run() -> Vec<f64> {
    let mut sim = World::from_model(graspsim::assets::load_scene("bar").unwrap()).unwrap();
    let robot = sim.robot.clone();
    let mut goal = HOME_Q;
    goal[0] += 0.3;
    goal[2] -= 0.2;
    move_joints(&mut sim.data, &robot, &goal, 0.5).unwrap();
    robot.command_close(&mut sim.data);
    hold(&mut sim.data, &robot, 0.3).unwrap();
    sim.data.qpos().to_vec()
}

#[test]
fn same_motion_gives_bit_identical_qpos() {
    let a = scripted_run();
    let b = scripted_run();
    assert_eq!(a.iter().map(|x| x.to_bits()).collect::<Vec<_>>(), b.iter().map(|x| x.to_bits()).collect::<Vec<_>>());
}

#[test]
fn malformed_mjcf_names_the_file_and_mujocos_reason() {
    let dir = std::env::temp_dir().join(format!("graspsim-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("broken.xml");
    std::fs::write(&path, "<mujoco><worldbody><geom type=\"box\" size=\"1 1\"</worldbody></mujoco>").unwrap();
    let err = Model::from_file(&path).err().expect("malformed XML must not load");
    let msg = err.to_string();
    assert!(msg.contains("broken.xml"), "{msg}");
    assert!(msg.len() > "broken.xml: ".len() + 5, "no reason given: {msg}");
    let err = Model::from_xml_str("<mujoco><worldbody><body><joint type=\"nonsense\"/></body></worldbody></mujoco>", "inline.xml").err().unwrap();
    assert!(err.to_string().contains("inline.xml"), "{err}");
    let err = Model::from_file(dir.join("missing.xml")).err().unwrap();
    assert!(err.to_string().contains("missing.xml"), "{err}");
}

#[test]
fn missing_names_are_reported_by_kind() {
    let model = graspsim::assets::load_scene("empty").unwrap();
    let e = model.id(graspsim::mujoco::ObjKind::Camera, "no_such_cam").unwrap_err();
    assert_eq!(e.to_string(), "model has no camera named 'no_such_cam'");
    let e = model.id(graspsim::mujoco::ObjKind::Body, "ghost").unwrap_err();
    assert_eq!(e.to_string(), "model has no body named 'ghost'");
}

#[test]
fn unknown_scene_is_an_error() {
    let e = graspsim::assets::load_scene("moon").err().unwrap();
    assert!(e.to_string().contains("unknown scene 'moon'"), "{e}");
}

#[test]
fn instability_becomes_an_error_not_a_crash() {
    let model = common::scene_with(r#"<body name="ball" pos="0.5 0 0.3"><freejoint/><geom type="sphere" size="0.02"/></body>"#);
    let mut data = Data::new(model.clone()).unwrap();
    data.forward().unwrap();
    let n = model.nv();
    data.qvel_mut()[n - 6] = 1e200; // a ball flung at absurd speed
    let mut result = Ok(());
    for _ in 0..10 {
        result = data.step();
        if result.is_err() {
            break;
        }
    }
    assert!(matches!(result, Err(MjError::Unstable { .. })), "{result:?}");
}

#[test]
fn a_scene_that_outgrows_its_buffers_says_which_and_how_to_fix_it() {
    // Four blocks on the table need more than 3 contacts (and 9 constraint rows).
    let root = graspsim::assets::asset_root();
    let blocks: String = (0..4).map(|i| format!(r#"<body pos="0.5 {} 0.011"><freejoint/><geom type="box" size="0.01 0.01 0.01"/></body>"#, 0.05 * i as f64)).collect();
    for (size, expect) in [(r#"nconmax="3" njmax="500""#, "contact buffer full"), (r#"nconmax="100" njmax="9""#, "constraint buffer full")] {
        let xml = format!(
            r#"<mujoco><include file="{r}/models/table.xml"/><include file="{r}/models/ur5_2f85.xml"/><size {size}/><worldbody>{blocks}</worldbody></mujoco>"#,
            r = root.display()
        );
        let model = std::sync::Arc::new(Model::from_xml_str(&xml, "small-buffers.xml").unwrap());
        let mut data = Data::new(model).unwrap();
        let result = (0..50).try_for_each(|_| data.step());
        let err = result.expect_err("the buffers are too small").to_string();
        assert!(err.contains(expect) && err.contains("njmax") && err.contains("<size>"), "{err}");
    }
}

#[test]
fn mujoco_fatal_errors_are_trapped() {
    // MuJoCo's mju_error must come back as Err (twice: the trap re-arms), not exit the process.
    for msg in ["first trapped error", "second trapped error"] {
        let err = graspsim::mujoco::check_error_trap(msg).unwrap_err();
        assert!(matches!(err, MjError::Fatal(_)) && err.to_string().contains(msg), "{err}");
    }
    // Loading a model whose stack is too small fails with MuJoCo's own message.
    let xml = format!(
        r#"<mujoco><include file="{root}/models/table.xml"/><include file="{root}/models/ur5_2f85.xml"/><size nstack="20"/></mujoco>"#,
        root = graspsim::assets::asset_root().display()
    );
    let err = Model::from_xml_str(&xml, "tiny-stack.xml").err().expect("must not load");
    assert!(err.to_string().contains("tiny-stack.xml") && err.to_string().contains("Stack overflow"), "{err}");
    assert!(!std::path::Path::new("MUJOCO_LOG.TXT").exists(), "MuJoCo wrote its log file");
}

fn sim(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_sim")).args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

#[test]
fn cli_bad_input_gives_one_line_errors() {
    let tmp = std::env::temp_dir().join(format!("graspsim-cli-{}", std::process::id()));
    let tmp = tmp.to_str().unwrap();
    for (args, needle) in [
        (vec!["render", "--scene", "moon", "--out", tmp], "unknown scene 'moon'"),
        (vec!["render", "--scene", "bar", "--size", "0", "--out", tmp], "--size 0"),
        (vec!["render", "--scene", "bar", "--camera", "nope", "--out", tmp], "no camera named 'nope'"),
        (vec!["info", "--scene", "moon"], "unknown scene 'moon'"),
    ] {
        let (code, _, err) = sim(&args);
        assert_ne!(code, 0, "{args:?} should fail");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: not one line: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn cli_render_writes_pictures_and_intrinsics() {
    let dir = std::env::temp_dir().join(format!("graspsim-render-{}", std::process::id()));
    let (code, _, err) = sim(&["render", "--scene", "bar", "--size", "120", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    for f in ["depth.png", "depth_vis.png", "rgb.png", "camera.json"] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    let cam: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("camera.json")).unwrap()).unwrap();
    assert_eq!(cam["width"], 120);
    assert_eq!(cam["pose"].as_array().unwrap().len(), 4);
    let depth = image::open(dir.join("depth.png")).unwrap().into_luma16();
    // The wrist camera at home is 0.452 m above the table; the bar is 2 mm nearer.
    let corner = depth.get_pixel(5, 5).0[0] as i32;
    let centre = depth.get_pixel(60, 60).0[0] as i32;
    assert!((corner - 452).abs() <= 1, "table at {corner} mm");
    assert!((centre - 450).abs() <= 1, "bar at {centre} mm");
}
