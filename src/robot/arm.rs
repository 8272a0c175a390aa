//! Which arm carries the 2F-85 and its wrist camera. The UR5 is models/ur5_2f85.xml as it
//! stands. Any other arm is read from URDF (`--robot panda` is models/panda/panda.urdf;
//! `--robot FILE.urdf` is the user's own) and carries the 2F-85 taken out of that
//! same file, so every arm carries one and the same gripper, camera and finger drive.
//! `--robot hand` is the 2F-85 alone on an ideal gantry (x, y, z slides and a yaw hinge): no
//! arm to reach around, collide or run out of joint range, for checking grasps by physics.
//! The composition itself (home pose by inverse kinematics, the scene text) is
//! `scenes::arm`, above the controller's layer.
use std::path::{Path, PathBuf};

use super::urdf::{ArmMjcf, UrdfError, HAND_MOUNT};
use super::{HOME_NUMERIC, SPEED_NUMERIC};
use crate::assets::asset_root;

/// The UR5 + 2F-85 model, relative to the asset root; scenes include it.
pub const UR5_MODEL: &str = "models/ur5_2f85.xml";
/// The shipped second arm, relative to the asset root.
pub const PANDA_URDF: &str = "models/panda/panda.urdf";
/// Where a composed arm's home pose puts the TCP, pointing down with the fingers closing
/// along world x: the UR5's home (see `HOME_Q`), the wrist camera 0.45 m above the work area.
pub const HOME_TCP: [f64; 3] = [0.5, 0.05, 0.36];
/// The UR5's rated joint speed (180 deg/s), of which `MAX_JOINT_SPEED` is the derated share;
/// a URDF arm's slowest joint is derated alike.
pub const UR5_RATED_JOINT_SPEED: f64 = std::f64::consts::PI;

#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum Arm {
    #[default]
    Ur5,
    Urdf { name: String, path: PathBuf },
    Hand,
}

impl Arm {
    pub fn name(&self) -> &str {
        match self {
            Arm::Ur5 => "ur5",
            Arm::Urdf { name, .. } => name,
            Arm::Hand => "hand",
        }
    }

    pub fn is_ur5(&self) -> bool {
        *self == Arm::Ur5
    }
}

impl std::str::FromStr for Arm {
    type Err = String;

    fn from_str(s: &str) -> Result<Arm, String> {
        match s {
            "ur5" => Ok(Arm::Ur5),
            "hand" => Ok(Arm::Hand),
            "panda" => Ok(Arm::Urdf { name: "panda".into(), path: asset_root().join(PANDA_URDF) }),
            // Read when a scene is composed, so a missing file is an error naming it then.
            _ if s.ends_with(".urdf") => {
                let path = PathBuf::from(s);
                let name = path.file_stem().map_or("urdf".into(), |f| f.to_string_lossy().into_owned());
                Ok(Arm::Urdf { name, path })
            }
            _ => Err(format!("unknown robot '{s}' (ur5, panda, hand, or a .urdf file)")),
        }
    }
}

impl std::fmt::Display for Arm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[derive(Debug, thiserror::Error)]
pub enum ArmError {
    #[error(transparent)]
    Urdf(#[from] UrdfError),
    #[error("{0}: {1}")]
    Compose(String, String),
}

/// Servo gains of the gantry (N/m for the slides, N m/rad for the yaw hinge): stiff enough that
/// a held tool and a shake barely deflect it.
const GANTRY_KP: [f64; 2] = [5000.0, 300.0];

/// The hand's gantry: slides along world x, y and z and a yaw hinge, the flange turned to face
/// down at the end.
pub fn gantry() -> ArmMjcf {
    let [kp_slide, kp_yaw] = GANTRY_KP;
    let joint = |name: &str, kind: &str, axis: &str, range: &str, kp: f64, armature: f64| {
        format!(r#"<joint name="{name}" type="{kind}" axis="{axis}" range="{range}" damping="{}" armature="{armature}"/>"#, 0.025 * kp)
    };
    let inertial = r#"<inertial pos="0 0 0" mass="1" diaginertia="0.001 0.001 0.001"/>"#;
    let bodies = format!(
        r#"    <body name="hand_x">
      {inertial}
      {jx}
      <body name="hand_y">
        {inertial}
        {jy}
        <body name="hand_z">
          {inertial}
          {jz}
          <body name="hand_yaw">
            {inertial}
            {jyaw}
            <body name="hand_flange" quat="0 1 0 0">
              <site name="flange" pos="0 0 0" size="0.005"/>
              {HAND_MOUNT}
            </body>
          </body>
        </body>
      </body>
    </body>
"#,
        jx = joint("hand_x", "slide", "1 0 0", "-1 2", kp_slide, 0.0),
        jy = joint("hand_y", "slide", "0 1 0", "-1.5 1.5", kp_slide, 0.0),
        jz = joint("hand_z", "slide", "0 0 1", "0 1.5", kp_slide, 0.0),
        jyaw = joint("hand_yaw", "hinge", "0 0 1", "-6.2832 6.2832", kp_yaw, 0.01),
    );
    let actuators = ["hand_x", "hand_y", "hand_z", "hand_yaw"]
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let kp = if i < 3 { kp_slide } else { kp_yaw };
            format!("    <position name=\"{j}\" joint=\"{j}\" kp=\"{kp}\" forcelimited=\"true\" forcerange=\"{} {}\"/>\n", -0.2 * kp, 0.2 * kp)
        })
        .collect();
    ArmMjcf { name: "hand".into(), root: "hand_x".into(), bodies, actuators, joint_speed: vec![UR5_RATED_JOINT_SPEED; 4] }
}

/// The sections for `arm` carrying `hand`, with its home pose and joint speed limit stated.
pub fn text(arm: &ArmMjcf, hand: &Hand, home: &[f64], max_speed: f64) -> String {
    let list = |v: &[f64]| v.iter().map(|x| format!("{x}")).collect::<Vec<_>>().join(" ");
    let bodies = arm.bodies.replacen(HAND_MOUNT, &hand.body, 1);
    format!(
        r#"  <!-- Arm '{name}' from URDF with the 2F-85 of {UR5_MODEL} at its flange (src/robot/arm.rs). -->
  <default>
    {defaults}
  </default>
  <custom>
    <numeric name="{HOME_NUMERIC}" data="{home}"/>
    <numeric name="{SPEED_NUMERIC}" data="{max_speed}"/>
  </custom>
  <worldbody>
{bodies}  </worldbody>
  <contact>
    <exclude body1="world" body2="{root}"/>
  </contact>
  {equality}
  <actuator>
{actuators}    {gripper}
  </actuator>
"#,
        name = arm.name,
        defaults = hand.defaults,
        home = list(home),
        root = arm.root,
        equality = hand.equality,
        actuators = arm.actuators,
        gripper = hand.actuator,
    )
}

/// The 2F-85's pieces, verbatim from the UR5 model: its default class, its body (camera and
/// TCP included), the finger coupling and the finger drive.
pub struct Hand {
    defaults: String,
    body: String,
    equality: String,
    actuator: String,
}

impl Hand {
    pub fn from_ur5_model(path: &Path) -> Result<Hand, ArmError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ArmError::Compose(file.clone(), e.to_string()))?;
        let doc = roxmltree::Document::parse(&text).map_err(|e| ArmError::Compose(file.clone(), e.to_string()))?;
        let element = |tag: &str, attr: Option<(&str, &str)>| {
            doc.descendants()
                .find(|n| n.has_tag_name(tag) && attr.is_none_or(|(k, v)| n.attribute(k) == Some(v)))
                .map(|n| text[n.range()].to_string())
                .ok_or_else(|| ArmError::Compose(file.clone(), format!("no <{tag}> {} to take the 2F-85 from", attr.map_or(String::new(), |(k, v)| format!("with {k}=\"{v}\"")))))
        };
        Ok(Hand {
            defaults: element("default", Some(("class", "gripper")))?,
            body: element("body", Some(("name", "gripper")))?,
            equality: element("equality", None)?,
            actuator: element("position", Some(("name", "gripper")))?,
        })
    }
}
