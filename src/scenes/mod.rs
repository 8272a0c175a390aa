//! Generated scenes: seeded tool layouts composed into MJCF with the table, robot and bin,
//! simulated until settled, and saved/restored exactly.
//!
//! A scene kind is described by `scenes/<kind>.json` (format: scenes/README.md). The seed
//! alone determines which tools, their drop poses and therefore the settled state: the
//! layout comes from `ChaCha8Rng::seed_from_u64(seed)`, the MJCF text is a pure function of
//! the layout, and MuJoCo's single-threaded stepping is deterministic.
pub mod cli;
pub mod randomise;

use std::fmt::Write;
use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use nalgebra::{Point3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::mujoco::{Data, MjError, Model, ObjKind};
use crate::scene::asset_root;
use crate::tools::{self, Split, Tool};

/// Generated scene kinds (each has scenes/<kind>.json).
pub const GENERATED_SCENES: &[(&str, &str)] = &[
    ("single", "one tool lying on the table, seeded choice and pose (--tool, --split)"),
    ("clutter", "--objects N tools (1-12, default 6) dropped onto the table and settled"),
];
/// The camera every generated scene adds: straight down over the drop region.
pub const TOP_CAMERA: &str = "scene_top";
/// A close oblique view of the drop region, for pictures.
pub const OBLIQUE_CAMERA: &str = "scene_oblique";

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Region {
    pub center: [f64; 2],
    pub size: [f64; 2],
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ObjectsCfg {
    pub default: usize,
    pub min: usize,
    pub max: usize,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DropCfg {
    /// Lowest underside height above the table, m.
    pub min_height: f64,
    /// Vertical gap between stacked drop boxes, m.
    pub gap: f64,
    /// Largest random tilt about x and y, radians.
    pub max_tilt_rad: f64,
    /// Whether tools may be dropped upside down.
    pub flip: bool,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SettleCfg {
    /// Every tool's linear speed below this (m/s) ...
    pub lin_speed: f64,
    /// ... and angular speed below this (rad/s) ...
    pub ang_speed: f64,
    /// ... for this long (s) counts as settled.
    pub hold_s: f64,
    pub min_s: f64,
    pub max_s: f64,
    /// While settling, tool speeds are capped at these (m/s, rad/s) so that no part moves
    /// more than ~1 mm per step: a 2 mm blade falling at full speed from 0.25 m (2.2 m/s,
    /// 4.4 mm per 2 ms step) would tunnel into the tools below and wedge there.
    pub max_lin_speed: f64,
    pub max_ang_speed: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SizeCfg {
    pub nconmax: usize,
    pub njmax: usize,
}

/// A fixed camera the scene adds, looking from `pos` at `target` (m).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CameraCfg {
    pub name: String,
    pub pos: [f64; 3],
    pub target: [f64; 3],
    pub fovy: f64,
}

impl CameraCfg {
    /// MJCF `xyaxes` (image right, image up) for a camera looking at the target with
    /// the world's z up (or image up = +y when looking straight down).
    pub fn xyaxes(&self) -> String {
        let f = Vector3::from(self.target) - Vector3::from(self.pos);
        let f = f.normalize();
        let mut x = f.cross(&Vector3::z());
        if x.norm() < 1e-9 {
            x = Vector3::x();
        }
        let x = x.normalize();
        let y = x.cross(&f).normalize();
        let v: Vec<String> = x.iter().chain(y.iter()).map(|c| crate::tools::prim::fmt_fixed(*c, 6)).collect();
        v.join(" ")
    }
}

/// The contents of scenes/<kind>.json.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SceneConfig {
    pub scene: String,
    pub description: String,
    /// MJCF files included by absolute path, relative to the asset root.
    pub includes: Vec<String>,
    /// Drop region on the table (centre, full size), m.
    pub region: Region,
    /// Tool centres are drawn within this fraction of the region's half-size.
    pub spread: f64,
    pub objects: ObjectsCfg,
    pub split: Split,
    pub drop: DropCfg,
    pub settle: SettleCfg,
    /// Robot joint positions held while the tools settle (arm out of the way).
    pub arm_hold_qpos: Vec<f64>,
    pub size: SizeCfg,
    /// Cameras added to the scene (the first is the top-down view, `scene_top`).
    pub cameras: Vec<CameraCfg>,
}

#[derive(Debug, thiserror::Error)]
pub enum ScenesError {
    #[error("--objects {0}: must be {1}..={2}")]
    Objects(usize, usize, usize),
    #[error("unknown tool '{0}' (see sim tools list)")]
    UnknownTool(String),
    #[error("--tool {0} is a {1} tool, but --split {2} was asked for")]
    SplitMismatch(String, Split, Split),
    #[error("unknown scene '{0}' (known: {1})")]
    UnknownScene(String, String),
    #[error("{path}: {why}")]
    File { path: String, why: String },
    #[error("scene did not settle within {0} s")]
    NotSettled(f64),
    #[error(transparent)]
    Mujoco(#[from] MjError),
}

impl From<crate::scene::SceneError> for ScenesError {
    fn from(e: crate::scene::SceneError) -> Self {
        match e {
            crate::scene::SceneError::Unknown(n, k) => ScenesError::UnknownScene(n, format!("single, clutter, {k}")),
            crate::scene::SceneError::Mujoco(e) => ScenesError::Mujoco(e),
        }
    }
}

fn file_err(path: &Path, why: impl std::fmt::Display) -> ScenesError {
    ScenesError::File { path: path.display().to_string(), why: why.to_string().replace('\n', " ") }
}

/// Read scenes/<kind>.json.
pub fn config(kind: &str) -> Result<SceneConfig, ScenesError> {
    if !GENERATED_SCENES.iter().any(|(n, _)| *n == kind) {
        let known: Vec<&str> = GENERATED_SCENES.iter().map(|(n, _)| *n).collect();
        return Err(ScenesError::UnknownScene(kind.into(), known.join(", ")));
    }
    let path = asset_root().join("scenes").join(format!("{kind}.json"));
    let text = std::fs::read_to_string(&path).map_err(|e| file_err(&path, e))?;
    serde_json::from_str(&text).map_err(|e| file_err(&path, e))
}

/// One tool instance of a scene: body `instance`, catalogue tool `tool`, initial pose.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Placement {
    pub instance: String,
    pub tool: String,
    /// Body position (m) and orientation (w x y z) before settling.
    pub pos: [f64; 3],
    pub quat: [f64; 4],
}

impl Placement {
    /// A tool lying flat with its underside `height` m above the table at (x, y), turned
    /// `yaw` about z, face up or (turned over about its length) face down.
    pub fn flat(instance: &str, tool: &Tool, xy: [f64; 2], yaw: f64, face_down: bool, height: f64) -> Placement {
        let roll = if face_down { std::f64::consts::PI } else { 0.0 };
        let q = UnitQuaternion::from_euler_angles(roll, 0.0, yaw);
        let z = if face_down { height + tool.bbox().max[2] * 1e-3 } else { height };
        let c = q.into_inner().coords;
        Placement {
            instance: instance.into(),
            tool: tool.name.clone(),
            pos: [round9(xy[0]), round9(xy[1]), round9(z)],
            quat: [round9(c[3]), round9(c[0]), round9(c[1]), round9(c[2])],
        }
    }
}

/// What a scene is made of: enough to recompose its MJCF byte for byte.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct SceneSpec {
    pub scene: String,
    pub seed: u64,
    pub split: Split,
    pub objects: Vec<Placement>,
    /// Seed of the domain randomisation applied to the compiled model, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub randomise: Option<u64>,
}

/// Options for generating a scene (the CLI flags).
#[derive(Debug, Clone, Default)]
pub struct SceneOptions {
    pub objects: Option<usize>,
    pub tool: Option<String>,
    pub split: Option<Split>,
    /// Domain randomisation drawn from the seed.
    pub randomise: bool,
}

fn pool(split: Split) -> Vec<Tool> {
    tools::catalog().into_iter().filter(|t| t.split == split).collect()
}

fn round9(x: f64) -> f64 {
    let r = (x * 1e9).round() / 1e9;
    if r == 0.0 { 0.0 } else { r }
}

/// The seeded layout of a generated scene.
pub fn layout(kind: &str, seed: u64, opts: &SceneOptions) -> Result<SceneSpec, ScenesError> {
    let cfg = config(kind)?;
    let n = opts.objects.unwrap_or(cfg.objects.default);
    if n < cfg.objects.min || n > cfg.objects.max {
        return Err(ScenesError::Objects(n, cfg.objects.min, cfg.objects.max));
    }
    let mut split = opts.split.unwrap_or(cfg.split);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let chosen: Vec<Tool> = if let Some(name) = &opts.tool {
        let t = tools::find(name).ok_or_else(|| ScenesError::UnknownTool(name.clone()))?;
        if let Some(s) = opts.split {
            if s != t.split {
                return Err(ScenesError::SplitMismatch(name.clone(), t.split, s));
            }
        }
        split = t.split;
        vec![t; n]
    } else {
        let mut p = pool(split);
        let mut out = Vec::new();
        while out.len() < n {
            if p.is_empty() {
                p = pool(split);
            }
            let i = rng.gen_range(0..p.len());
            out.push(p.remove(i));
        }
        out
    };

    let half = [0.5 * cfg.region.size[0] * cfg.spread, 0.5 * cfg.region.size[1] * cfg.spread];
    // Drop boxes already placed: (xy min, xy max, top z).
    let mut placed: Vec<([f64; 2], [f64; 2], f64)> = Vec::new();
    let mut objects = Vec::new();
    for (i, t) in chosen.iter().enumerate() {
        let x = cfg.region.center[0] + rng.gen_range(-half[0]..=half[0]);
        let y = cfg.region.center[1] + rng.gen_range(-half[1]..=half[1]);
        let yaw = rng.gen_range(-std::f64::consts::PI..std::f64::consts::PI);
        let flip = cfg.drop.flip && rng.gen_bool(0.5);
        let (tx, ty) = if cfg.drop.max_tilt_rad > 0.0 {
            let m = cfg.drop.max_tilt_rad;
            (rng.gen_range(-m..=m), rng.gen_range(-m..=m))
        } else {
            (0.0, 0.0)
        };
        let roll = tx + if flip { std::f64::consts::PI } else { 0.0 };
        let q = UnitQuaternion::from_euler_angles(roll, ty, yaw);
        // World-aligned box of the turned tool, relative to its body origin.
        let b = t.bbox();
        let mut lo = [f64::MAX; 3];
        let mut hi = [f64::MIN; 3];
        for cx in [b.min[0], b.max[0]] {
            for cy in [b.min[1], b.max[1]] {
                for cz in [b.min[2], b.max[2]] {
                    let p = q * Point3::new(cx, cy, cz) * 1e-3;
                    for k in 0..3 {
                        lo[k] = lo[k].min(p[k]);
                        hi[k] = hi[k].max(p[k]);
                    }
                }
            }
        }
        let (xy_lo, xy_hi) = ([x + lo[0], y + lo[1]], [x + hi[0], y + hi[1]]);
        let mut bottom = cfg.drop.min_height;
        for (plo, phi, top) in &placed {
            let overlap = xy_lo[0] < phi[0] && xy_hi[0] > plo[0] && xy_lo[1] < phi[1] && xy_hi[1] > plo[1];
            if overlap {
                bottom = bottom.max(top + cfg.drop.gap);
            }
        }
        let z = bottom - lo[2];
        placed.push((xy_lo, xy_hi, bottom + hi[2] - lo[2]));
        let qc = q.into_inner().coords; // (i, j, k, w)
        objects.push(Placement {
            instance: format!("obj{i}_{}", t.name),
            tool: t.name.clone(),
            pos: [round9(x), round9(y), round9(z)],
            quat: [round9(qc[3]), round9(qc[0]), round9(qc[1]), round9(qc[2])],
        });
    }
    Ok(SceneSpec { scene: kind.into(), seed, split, objects, randomise: opts.randomise.then_some(seed) })
}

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

/// A tool instance inside a compiled scene.
#[derive(Debug, Clone)]
pub struct SceneObject {
    pub instance: String,
    pub tool: String,
    pub body: usize,
    /// Address of the free joint's 7 qpos and 6 qvel entries.
    pub qpos_adr: usize,
    pub dof_adr: usize,
}

/// How settling went.
#[derive(Debug, Clone, Serialize)]
pub struct SettleReport {
    pub settled: bool,
    /// Simulated time until the settle criterion held, s.
    pub sim_time_s: f64,
    pub steps: usize,
    pub wall_s: f64,
    pub steps_per_s: f64,
    pub max_lin_speed: f64,
    pub max_ang_speed: f64,
    pub ncon: usize,
}

/// A compiled, settled scene.
pub struct Scene {
    pub spec: SceneSpec,
    pub xml: String,
    pub model: Arc<Model>,
    pub data: Data,
    pub objects: Vec<SceneObject>,
    pub report: Option<SettleReport>,
    /// What domain randomisation drew, if it was asked for.
    pub randomisation: Option<randomise::Randomisation>,
    hold: Vec<(usize, usize, f64)>,
    settle_cfg: SettleCfg,
}

impl Scene {
    /// Compile a spec into its initial (unsettled) state, the robot at its hold pose.
    pub fn build(spec: SceneSpec) -> Result<Scene, ScenesError> {
        let cfg = config(&spec.scene)?;
        let xml = compose(&spec)?;
        let mut model = Model::from_xml_str(&xml, &format!("{} seed {}", spec.scene, spec.seed))?;
        let tool_bodies = spec.objects.iter().map(|o| model.id(ObjKind::Body, &o.instance)).collect::<Result<Vec<_>, _>>()?;
        let randomisation = spec.randomise.map(|seed| randomise::apply(&mut model, seed, &tool_bodies));
        let model = Arc::new(model);
        let mut objects = Vec::new();
        for o in &spec.objects {
            let body = model.id(ObjKind::Body, &o.instance)?;
            let j = model.id(ObjKind::Joint, &format!("{}_free", o.instance))?;
            objects.push(SceneObject {
                instance: o.instance.clone(),
                tool: o.tool.clone(),
                body,
                qpos_adr: model.jnt_qposadr(j),
                dof_adr: model.jnt_dofadr(j),
            });
        }
        // Every non-free joint (the robot) is held at the configured pose while settling.
        let mut hold = Vec::new();
        let mut k = 0;
        for j in 0..model.njnt() {
            if model.jnt_type(j) != 0 {
                let q = cfg.arm_hold_qpos.get(k).copied().unwrap_or(0.0);
                hold.push((model.jnt_qposadr(j), model.jnt_dofadr(j), q));
                k += 1;
            }
        }
        let data = Data::new(model.clone())?;
        let mut scene = Scene { spec, xml, model, data, objects, report: None, randomisation, hold, settle_cfg: cfg.settle };
        scene.apply_hold();
        scene.set_hold_ctrl();
        scene.data.forward()?;
        Ok(scene)
    }

    /// Generate (seeded layout), build and settle.
    pub fn generate(kind: &str, seed: u64, opts: &SceneOptions) -> Result<Scene, ScenesError> {
        let mut s = Scene::build(layout(kind, seed, opts)?)?;
        let r = s.settle()?;
        if !r.settled {
            return Err(ScenesError::NotSettled(s.settle_cfg.max_s));
        }
        Ok(s)
    }

    fn apply_hold(&mut self) {
        for &(qa, da, q) in &self.hold {
            self.data.qpos_mut()[qa] = q;
            self.data.qvel_mut()[da] = 0.0;
        }
    }

    /// Point the robot's position servos at the hold pose (arm joints, then the gripper).
    fn set_hold_ctrl(&mut self) {
        let names = self.model.names(ObjKind::Actuator);
        for (a, name) in names.iter().enumerate() {
            if let Ok(j) = self.model.id(ObjKind::Joint, name) {
                let qa = self.model.jnt_qposadr(j);
                if let Some(&(_, _, q)) = self.hold.iter().find(|h| h.0 == qa) {
                    self.data.ctrl_mut()[a] = q;
                }
            }
        }
    }

    /// Largest linear (m/s) and angular (rad/s) speed of any tool.
    pub fn max_speeds(&self) -> (f64, f64) {
        let v = self.data.qvel();
        let mut lin: f64 = 0.0;
        let mut ang: f64 = 0.0;
        for o in &self.objects {
            let d = &v[o.dof_adr..o.dof_adr + 6];
            lin = lin.max((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt());
            ang = ang.max((d[3] * d[3] + d[4] * d[4] + d[5] * d[5]).sqrt());
        }
        (lin, ang)
    }

    /// One physics step with the robot held in place.
    pub fn step_held(&mut self) -> Result<(), MjError> {
        self.apply_hold();
        self.data.step()
    }

    /// Scale down any tool velocity above the settle caps.
    pub fn cap_speeds(&mut self) {
        let (vmax, wmax) = (self.settle_cfg.max_lin_speed, self.settle_cfg.max_ang_speed);
        let adrs: Vec<usize> = self.objects.iter().map(|o| o.dof_adr).collect();
        let v = self.data.qvel_mut();
        for a in adrs {
            for (off, cap) in [(0, vmax), (3, wmax)] {
                let d = &mut v[a + off..a + off + 3];
                let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                if n > cap {
                    let f = cap / n;
                    d.iter_mut().for_each(|x| *x *= f);
                }
            }
        }
    }

    /// Step (robot held) until every tool has been slower than the thresholds for `hold_s`,
    /// or `max_s` of simulated time has passed.
    pub fn settle(&mut self) -> Result<SettleReport, ScenesError> {
        let c = self.settle_cfg.clone();
        let dt = self.model.timestep();
        let hold_steps = (c.hold_s / dt).round() as usize;
        let max_steps = (c.max_s / dt).round() as usize;
        let min_steps = (c.min_s / dt).round() as usize;
        let t0 = Instant::now();
        let mut quiet = 0;
        let mut steps = 0;
        let mut settled = false;
        while steps < max_steps {
            self.step_held()?;
            self.cap_speeds();
            steps += 1;
            let (lin, ang) = self.max_speeds();
            quiet = if lin < c.lin_speed && ang < c.ang_speed { quiet + 1 } else { 0 };
            if quiet >= hold_steps && steps >= min_steps {
                settled = true;
                break;
            }
        }
        self.apply_hold();
        self.forward_fixed()?;
        let wall = t0.elapsed().as_secs_f64();
        let (lin, ang) = self.max_speeds();
        let r = SettleReport {
            settled,
            sim_time_s: steps as f64 * dt,
            steps,
            wall_s: wall,
            steps_per_s: steps as f64 / wall.max(1e-9),
            max_lin_speed: lin,
            max_ang_speed: ang,
            ncon: self.data.ncon(),
        };
        self.report = Some(r.clone());
        Ok(r)
    }

    /// `mj_forward`, repeated until it no longer changes qpos. MuJoCo renormalises the free
    /// joints' quaternions in place, and renormalising is not idempotent in the last bit;
    /// a state at the fixed point restores bit for bit (see `restore`).
    pub fn forward_fixed(&mut self) -> Result<(), MjError> {
        for _ in 0..8 {
            let before: Vec<u64> = self.data.qpos().iter().map(|x| x.to_bits()).collect();
            self.data.forward()?;
            if self.data.qpos().iter().map(|x| x.to_bits()).eq(before) {
                break;
            }
        }
        Ok(())
    }

    /// World position (m) of a tool instance's body origin.
    pub fn object_pos(&self, i: usize) -> [f64; 3] {
        let b = self.objects[i].body;
        let x = self.data.xpos();
        [x[3 * b], x[3 * b + 1], x[3 * b + 2]]
    }

    /// The full simulation state, bit-exact.
    pub fn state(&self) -> SavedState {
        let mut objects = Vec::new();
        for (i, o) in self.objects.iter().enumerate() {
            let q = &self.data.qpos()[o.qpos_adr..o.qpos_adr + 7];
            objects.push(SettledPose {
                instance: o.instance.clone(),
                tool: o.tool.clone(),
                pos: self.object_pos(i),
                quat: [q[3], q[4], q[5], q[6]],
            });
        }
        SavedState {
            format: STATE_FORMAT.into(),
            spec: self.spec.clone(),
            settled: objects,
            time: hex(&[self.data.time()]).remove(0),
            qpos: hex(self.data.qpos()),
            qvel: hex(self.data.qvel()),
            ctrl: hex(self.data.ctrl()),
            qacc_warmstart: hex(self.data.qacc_warmstart()),
        }
    }

    /// Write the state as JSON.
    pub fn save(&self, path: &Path) -> Result<(), ScenesError> {
        let mut text = serde_json::to_string_pretty(&self.state()).map_err(|e| file_err(path, e))?;
        text.push('\n');
        std::fs::write(path, text).map_err(|e| file_err(path, e))
    }

    /// Rebuild the scene a state file describes and restore its exact state.
    pub fn load(path: &Path) -> Result<Scene, ScenesError> {
        let text = std::fs::read_to_string(path).map_err(|e| file_err(path, e))?;
        let st: SavedState = serde_json::from_str(&text).map_err(|e| file_err(path, e))?;
        Scene::restore(&st).map_err(|e| match e {
            ScenesError::File { .. } => e,
            other => file_err(path, other),
        })
    }

    /// Rebuild from a state (see `load`).
    pub fn restore(st: &SavedState) -> Result<Scene, ScenesError> {
        let bad = |why: String| ScenesError::File { path: "state".into(), why };
        if st.format != STATE_FORMAT {
            return Err(bad(format!("format '{}' is not '{STATE_FORMAT}'", st.format)));
        }
        let mut s = Scene::build(st.spec.clone())?;
        let time = unhex(std::slice::from_ref(&st.time)).map_err(bad)?[0];
        let fill = |name: &str, dst: &mut [f64], src: &[String]| -> Result<(), ScenesError> {
            let v = unhex(src).map_err(|e| bad(format!("{name}: {e}")))?;
            if v.len() != dst.len() {
                return Err(bad(format!("{name} has {} values, the scene needs {}", v.len(), dst.len())));
            }
            dst.copy_from_slice(&v);
            Ok(())
        };
        fill("qpos", s.data.qpos_mut(), &st.qpos)?;
        fill("qvel", s.data.qvel_mut(), &st.qvel)?;
        fill("ctrl", s.data.ctrl_mut(), &st.ctrl)?;
        s.data.set_time(time);
        s.data.forward()?;
        // mj_forward renormalises quaternions in qpos and overwrites the solver's warm start
        // with the acceleration it found; put the saved values back so that stepping on
        // repeats the original run bit for bit.
        fill("qpos", s.data.qpos_mut(), &st.qpos)?;
        fill("qacc_warmstart", s.data.qacc_warmstart_mut(), &st.qacc_warmstart)?;
        Ok(s)
    }
}

pub const STATE_FORMAT: &str = "graspsim-scene-state-1";

/// A settled tool pose, for people reading a state file (restoring uses the exact arrays).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SettledPose {
    pub instance: String,
    pub tool: String,
    pub pos: [f64; 3],
    pub quat: [f64; 4],
}

/// A saved scene state. Floats of the simulation state are stored as the 16 hex digits of
/// their IEEE-754 bits so that restoring is bit-exact.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SavedState {
    pub format: String,
    pub spec: SceneSpec,
    pub settled: Vec<SettledPose>,
    pub time: String,
    pub qpos: Vec<String>,
    pub qvel: Vec<String>,
    pub ctrl: Vec<String>,
    pub qacc_warmstart: Vec<String>,
}

fn hex(v: &[f64]) -> Vec<String> {
    v.iter().map(|x| format!("{:016x}", x.to_bits())).collect()
}

fn unhex(v: &[String]) -> Result<Vec<f64>, String> {
    v.iter()
        .map(|s| {
            if s.len() != 16 {
                return Err(format!("'{s}' is not 16 hex digits"));
            }
            u64::from_str_radix(s, 16).map(f64::from_bits).map_err(|_| format!("'{s}' is not 16 hex digits"))
        })
        .collect()
}

/// Tool-table contacts: the deepest penetration (positive metres) per object.
pub fn table_penetration(scene: &Scene) -> Vec<f64> {
    let m = &scene.model;
    let table = m.id(ObjKind::Geom, "table").ok();
    let mut out = vec![0.0f64; scene.objects.len()];
    for c in scene.data.contacts() {
        let (b1, b2) = (m.geom_body(c.geom1), m.geom_body(c.geom2));
        let with_table = Some(c.geom1) == table || Some(c.geom2) == table;
        if !with_table {
            continue;
        }
        for (i, o) in scene.objects.iter().enumerate() {
            if o.body == b1 || o.body == b2 {
                out[i] = out[i].max(-c.dist);
            }
        }
    }
    out
}

/// Unit vector of a tool's local z axis in the world (to tell face up from face down).
pub fn object_up(scene: &Scene, i: usize) -> Vector3<f64> {
    let o = &scene.objects[i];
    let q = &scene.data.qpos()[o.qpos_adr + 3..o.qpos_adr + 7];
    let uq = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]));
    uq * Vector3::z()
}
