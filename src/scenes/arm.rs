//! Composing an arm other than the UR5 into a scene: the arm's MJCF sections with its home
//! pose found by inverse kinematics on the composed model (see `robot::arm` for the pieces),
//! and file scenes with those sections in place of the UR5 model they include.
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};

use nalgebra::Point3;

use super::ScenesError;
use crate::assets::{asset_root, scene_path};
use crate::control::kinematics::solve_ik;
use crate::mujoco::{Data, Model};
use crate::robot::arm::{gantry, text, Arm, ArmError, Hand, HOME_TCP, UR5_MODEL, UR5_RATED_JOINT_SPEED};
use crate::robot::urdf::{self, ArmMjcf};
use crate::robot::{top_down_rotation, Robot, MAX_JOINT_SPEED};

/// The arm's MJCF sections (defaults, model data, bodies, contact exclusion, equality,
/// actuators) that a scene holds in place of the UR5 model's include; None for the UR5.
/// Composed once per file and process.
pub fn sections(arm: &Arm) -> Result<Option<String>, ArmError> {
    let path = match arm {
        Arm::Ur5 => return Ok(None),
        Arm::Urdf { path, .. } => path.clone(),
        Arm::Hand => PathBuf::from("hand"),
    };
    let path = &path;
    static CACHE: OnceLock<Mutex<HashMap<PathBuf, String>>> = OnceLock::new();
    let cache = CACHE.get_or_init(Default::default);
    if let Some(s) = cache.lock().unwrap_or_else(|e| e.into_inner()).get(path) {
        return Ok(Some(s.clone()));
    }
    let s = match arm {
        Arm::Hand => compose(gantry(), "hand")?,
        _ => compose(urdf::read(path)?, &path.display().to_string())?,
    };
    cache.lock().unwrap_or_else(|e| e.into_inner()).insert(path.clone(), s.clone());
    Ok(Some(s))
}

fn wrap(name: &str, sections: &str) -> String {
    format!("<mujoco model=\"{name}_2f85\">\n  <compiler angle=\"radian\" autolimits=\"true\"/>\n{sections}</mujoco>\n")
}

fn compose(arm: ArmMjcf, file: &str) -> Result<String, ArmError> {
    let file = file.to_string();
    let hand = Hand::from_ur5_model(&asset_root().join(UR5_MODEL))?;
    let slowest = arm.joint_speed.iter().copied().filter(|&v| v > 0.0).fold(f64::INFINITY, f64::min);
    let max_speed = if slowest.is_finite() { slowest * MAX_JOINT_SPEED / UR5_RATED_JOINT_SPEED } else { MAX_JOINT_SPEED };
    let fail = |m: String| ArmError::Compose(file.clone(), m);
    // The home pose by inverse kinematics from the middle of the joint ranges, on the composed
    // model itself (with a placeholder home until it is known).
    let draft = text(&arm, &hand, &vec![0.0; arm.joint_speed.len()], max_speed);
    let model = Model::from_xml_str(&wrap(&arm.name, &draft), &file).map_err(|e| fail(e.to_string()))?;
    let robot = Robot::for_model(&model).map_err(|e| fail(e.to_string()))?;
    let seed: Vec<f64> = robot.limits.iter().map(|&(lo, hi)| if lo.is_finite() && hi.is_finite() { 0.5 * (lo + hi) } else { 0.0 }).collect();
    let mut scratch = Data::new(Arc::new(model)).map_err(|e| fail(e.to_string()))?;
    let target = Point3::from(HOME_TCP);
    let home = solve_ik(&mut scratch, &robot, robot.tcp_site, &target, &top_down_rotation(0.0), &seed)
        .map_err(|e| fail(format!("cannot reach the home pose (gripper down, TCP at {HOME_TCP:?}): {e}")))?;
    Ok(text(&arm, &hand, &home, max_speed))
}


/// A file scene with `arm` in place of the UR5 model it includes: the file's text with that
/// include replaced by the arm's sections and its other includes made absolute (MuJoCo
/// resolves them against the top file's folder, which a model compiled from text lacks).
pub fn load_file_scene(name: &str, arm: &Arm) -> Result<Model, ScenesError> {
    let path = scene_path(name)?;
    let Some(sections) = sections(arm)? else { return Ok(crate::assets::load_scene(name)?) };
    let file = path.display().to_string();
    let fail = |m: String| ScenesError::ArmScene(format!("{file}: {m}"));
    let xml = std::fs::read_to_string(&path).map_err(|e| fail(e.to_string()))?;
    let doc = roxmltree::Document::parse(&xml).map_err(|e| fail(e.to_string()))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let ur5 = asset_root().join(UR5_MODEL);
    let same = |a: &Path, b: &Path| a.canonicalize().ok().is_some_and(|a| b.canonicalize().ok() == Some(a));
    let mut out = String::new();
    let mut at = 0;
    let mut replaced = false;
    for inc in doc.descendants().filter(|n| n.has_tag_name("include")) {
        let Some(f) = inc.attribute("file") else { continue };
        let target = dir.join(f);
        out.push_str(&xml[at..inc.range().start]);
        if same(&target, &ur5) {
            out.push_str(&sections);
            replaced = true;
        } else {
            out.push_str(&format!(r#"<include file="{}"/>"#, target.canonicalize().unwrap_or(target).display()));
        }
        at = inc.range().end;
    }
    out.push_str(&xml[at..]);
    if !replaced {
        return Err(fail(format!("includes no {UR5_MODEL} to put --robot {arm} in place of")));
    }
    Ok(Model::from_xml_str(&out, &file)?)
}
