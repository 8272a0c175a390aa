//! Domain randomisation (`--randomise`): lights, the tools' and the table's look (colour and
//! surface texture, `table_texture.rs`), the wrist
//! camera's mounting, and the tools' friction and mass, drawn from the scene's seed and applied
//! to the compiled model before anything simulates or renders it. What was drawn is recorded.
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::robot::camera::WRIST_CAMERA;
use crate::mujoco::{Model, ObjKind};

use super::table_texture::{self, TableTexture};

/// Ranges drawn from (uniformly).
pub const LIGHT_TILT_DEG: f64 = 35.0;
pub const LIGHT_DIFFUSE: (f32, f32) = (0.35, 0.85);
/// Steel stays grey (what makes it steel); its brightness and a slight tint vary.
pub const TOOL_GREY: (f32, f32) = (0.6, 0.92);
pub const TOOL_TINT: f32 = 0.03;
pub const TOOL_REFLECTANCE: (f32, f32) = (0.1, 0.3);
/// The table keeps a colour (saturation 0.25–0.5, any hue): colour segmentation needs tools and
/// table to differ, as the surgical-tool paper's white surface does.
pub const TABLE_SATURATION: (f32, f32) = (0.25, 0.5);
pub const TABLE_VALUE: (f32, f32) = (0.4, 0.75);
/// Wrist camera mounting error: per axis, millimetres and degrees.
pub const CAMERA_OFFSET_MM: f64 = 3.0;
pub const CAMERA_TILT_DEG: f64 = 1.0;
pub const FRICTION_SCALE: (f64, f64) = (0.7, 1.3);
pub const MASS_SCALE: (f64, f64) = (0.8, 1.2);

/// What one scene's randomisation drew.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Randomisation {
    pub seed: u64,
    /// Direction of the top light (unit vector, pointing from the light).
    pub light_dir: [f64; 3],
    pub light_diffuse: f32,
    pub tool_rgb: [f32; 3],
    pub tool_reflectance: f32,
    pub table_rgb: [f32; 3],
    /// The wrist camera's true pose in its nominal frame (OpenCV axes): millimetres, and a
    /// rotation vector in degrees. The robot still believes the nominal mounting.
    pub camera_offset_mm: [f64; 3],
    pub camera_rotation_deg: [f64; 3],
    /// Per tool, in the scene's order: sliding friction and mass (with inertia) multipliers.
    pub friction_scale: Vec<f64>,
    pub mass_scale: Vec<f64>,
    /// The table's surface pattern (absent from results written before it was drawn).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table_texture: Option<TableTexture>,
}

impl Randomisation {
    /// The camera's true pose relative to the pose the robot believes (OpenCV camera axes).
    pub fn camera_error(&self) -> Isometry3<f64> {
        let t = Vector3::from(self.camera_offset_mm) * 1e-3;
        let r = Vector3::from(self.camera_rotation_deg).map(f64::to_radians);
        Isometry3::from_parts(Translation3::from(t), UnitQuaternion::from_scaled_axis(r))
    }
}

fn hsv_to_rgb(h: f32, s: f32, v: f32) -> [f32; 3] {
    let c = v * s;
    let hp = (h * 6.0) % 6.0;
    let x = c * (1.0 - ((hp % 2.0) - 1.0).abs());
    let (r, g, b) = match hp as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = v - c;
    [r + m, g + m, b + m]
}

/// Draw from `seed` and apply to `model`; `tool_bodies` are the scene's tools in order.
pub fn apply(model: &mut Model, seed: u64, tool_bodies: &[usize]) -> Randomisation {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xd0a1_2a4d_0000_0001);
    let tilt = rng.gen_range(0.0..LIGHT_TILT_DEG).to_radians();
    let azimuth = rng.gen_range(0.0..std::f64::consts::TAU);
    let light_dir = [tilt.sin() * azimuth.cos(), tilt.sin() * azimuth.sin(), -tilt.cos()];
    let light_diffuse = rng.gen_range(LIGHT_DIFFUSE.0..LIGHT_DIFFUSE.1);
    let grey = rng.gen_range(TOOL_GREY.0..TOOL_GREY.1);
    let tool_rgb = [0, 1, 2].map(|_| (grey + rng.gen_range(-TOOL_TINT..TOOL_TINT)).clamp(0.0, 1.0));
    let tool_reflectance = rng.gen_range(TOOL_REFLECTANCE.0..TOOL_REFLECTANCE.1);
    let table_rgb = hsv_to_rgb(rng.gen_range(0.0..1.0), rng.gen_range(TABLE_SATURATION.0..TABLE_SATURATION.1), rng.gen_range(TABLE_VALUE.0..TABLE_VALUE.1));
    let camera_offset_mm = [0, 1, 2].map(|_| rng.gen_range(-CAMERA_OFFSET_MM..CAMERA_OFFSET_MM));
    let camera_rotation_deg = [0, 1, 2].map(|_| rng.gen_range(-CAMERA_TILT_DEG..CAMERA_TILT_DEG));
    let friction_scale: Vec<f64> = tool_bodies.iter().map(|_| rng.gen_range(FRICTION_SCALE.0..FRICTION_SCALE.1)).collect();
    let mass_scale: Vec<f64> = tool_bodies.iter().map(|_| rng.gen_range(MASS_SCALE.0..MASS_SCALE.1)).collect();
    // Drawn last, so that the draws above are what they were before textures existed.
    let table_texture = Some(TableTexture::draw(&mut rng));
    let r = Randomisation {
        seed,
        light_dir,
        light_diffuse,
        tool_rgb,
        tool_reflectance,
        table_rgb,
        camera_offset_mm,
        camera_rotation_deg,
        friction_scale,
        mass_scale,
        table_texture,
    };

    for l in 0..model.nlight() {
        model.light_dir_mut()[3 * l..3 * l + 3].copy_from_slice(&r.light_dir);
        model.light_diffuse_mut()[3 * l..3 * l + 3].copy_from_slice(&[r.light_diffuse; 3]);
    }
    let tool_of_geom: Vec<Option<usize>> = (0..model.ngeom()).map(|g| tool_bodies.iter().position(|&b| b == model.geom_body(g))).collect();
    let tool_mats: Vec<i32> = (0..model.ngeom()).filter(|&g| tool_of_geom[g].is_some()).map(|g| model.geom_matid(g)).filter(|&m| m >= 0).collect();
    let table_mat = model.id(ObjKind::Geom, "table").ok().map(|g| model.geom_matid(g)).filter(|&m| m >= 0);
    for m in 0..model.nmat() as i32 {
        if tool_mats.contains(&m) {
            model.mat_rgba_mut()[4 * m as usize..4 * m as usize + 3].copy_from_slice(&r.tool_rgb);
            model.mat_reflectance_mut()[m as usize] = r.tool_reflectance;
        } else if table_mat == Some(m) {
            model.mat_rgba_mut()[4 * m as usize..4 * m as usize + 3].copy_from_slice(&r.table_rgb);
        }
    }
    if let (Some(m), Some(t)) = (table_mat, &r.table_texture) {
        table_texture::paint(model, m as usize, t);
    }
    for (g, tool) in tool_of_geom.iter().enumerate() {
        if let Some(t) = tool {
            model.geom_friction_mut()[3 * g] *= r.friction_scale[*t];
        }
    }
    for (t, &b) in tool_bodies.iter().enumerate() {
        let (mass, inertia) = model.body_mass_inertia_mut();
        mass[b] *= r.mass_scale[t];
        for k in 0..3 {
            inertia[3 * b + k] *= r.mass_scale[t];
        }
    }
    if let Ok(cam) = model.id(ObjKind::Camera, WRIST_CAMERA) {
        // The camera's local pose in MuJoCo axes (−z forward, y up) becomes local · F·E·F, with E
        // the error in OpenCV axes and F the axis flip between the two (its own inverse).
        let (pos, quat) = model.cam_pose_mut();
        let local = Isometry3::from_parts(
            Translation3::new(pos[3 * cam], pos[3 * cam + 1], pos[3 * cam + 2]),
            UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(quat[4 * cam], quat[4 * cam + 1], quat[4 * cam + 2], quat[4 * cam + 3])),
        );
        let flip = Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
        let moved = local * flip * r.camera_error() * flip;
        let (t, q) = (moved.translation.vector, moved.rotation.into_inner());
        pos[3 * cam..3 * cam + 3].copy_from_slice(&[t.x, t.y, t.z]);
        quat[4 * cam..4 * cam + 4].copy_from_slice(&[q.w, q.i, q.j, q.k]);
    }
    r
}
