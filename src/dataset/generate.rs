//! `sim dataset`: labelled grasp images rendered from settled scenes, labelled by the oracle.
//!
//! Each scene is generated and settled from its own seed, then seen by the wrist camera from
//! `views` arm poses: the home pose the trials start from, and poses the approach passes
//! through (the camera 0.18–0.46 m above the table, over a tool, at a random yaw), reached by
//! inverse kinematics on the real arm. Every view's oracle maps are sampled into positive
//! rectangles. With `verify`, the labels are instead the physics-verified grasps of the scene
//! (`super::verify`), projected into each view. In one scene of every `check_every`, the home
//! view's best rectangle is executed by the robot (open loop: approach, close, lift, hold); a
//! label that fails is removed. A verified label is executed as the world grasp that was
//! verified; an oracle label from its pixel, as the dataset's sensor sees it.
use std::path::Path;

use nalgebra::Point3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::cornell::Sample;
use super::error::{file_err, DataError};
use super::index::{CheckStats, ImageEntry, Index, ToolEntry, INDEX_FORMAT};
use super::loader::Layout;
use super::verify::{project, verify_scene, VerifyConfig, VerifyStats};
use super::rect::GraspRect;
use crate::robot::camera::WRIST_CAMERA;
use crate::grasp::maps::{GraspCandidate, GraspMaps};
use crate::grasp::oracle::{GroundTruth, Oracle};
use crate::grasp::source::{GraspSource, Source};
use crate::robot::camera::Frame;
use crate::control::kinematics::solve_ik;
use crate::robot::{top_down_rotation, MAX_OPENING};
use crate::scenes::cli::SceneSource;
use crate::tools::Split;
use crate::sensor::SensorSpec;
use crate::trial::sensing::WristSensing;
use crate::trial::hand_eye::HandEye;
use crate::scenes::World;
use crate::trial::{run_attempt, AttemptConfig};

/// Side of the rendered images.
pub const SIDE: usize = 300;
/// At most this many rectangles per image, at least this far apart (pixels).
pub const MAX_RECTS: usize = 40;
pub const RECT_SPACING: f32 = 4.0;
/// Oracle quality a pixel needs to become a rectangle.
pub const MIN_QUALITY: f32 = 0.1;
/// Camera heights above the table of the extra views, metres.
pub const VIEW_HEIGHTS: (f64, f64) = (0.18, 0.46);
/// The extra views' optical axes meet the table at most this far (per axis) from a tool's centre
/// of mass, metres.
pub const VIEW_OFFSET: f64 = 0.06;
/// How far above its minimum range the sensor must be held over the table: a tool's top (the
/// tallest stands about 2 cm) must still be in range.
pub const RANGE_CLEARANCE: f64 = 0.03;

/// The height an extra view drawn at `drawn` is taken from: no lower than the sensor's minimum
/// range plus [`RANGE_CLEARANCE`]. Below it a d435's image of the table is blank (its minimum
/// range, 0.195 m, lies above the lowest view), yet the view was labelled. The draw is raised,
/// not redrawn, so every view that was in range stays the same image.
pub fn view_height(drawn: f64, sensor: &SensorSpec) -> f64 {
    drawn.max(sensor.min_range_m + RANGE_CLEARANCE)
}

#[derive(Clone, Debug)]
pub struct GenSpec {
    pub scene: String,
    pub count: usize,
    pub seed: u64,
    pub split: Split,
    pub objects: Option<usize>,
    pub rgb: bool,
    pub views: usize,
    pub check_every: usize,
    /// The sensor the images come from (labels always come from exact geometry).
    pub sensor: SensorSpec,
    /// Domain randomisation per scene, drawn from the scene's seed.
    pub randomise: bool,
    /// Label with physics-verified grasps instead of the oracle's maps.
    pub verify: Option<VerifyConfig>,
    /// The layout the samples are written in (Cornell's or Jacquard's).
    pub layout: Layout,
}

#[cfg(test)]
mod view_height_tests {
    use super::{view_height, RANGE_CLEARANCE};
    use crate::sensor::SensorSpec;

    #[test]
    fn views_below_the_sensors_range_are_raised_and_the_rest_kept() {
        let d435 = SensorSpec::resolve("d435").unwrap();
        assert_eq!(view_height(0.30, &d435), 0.30);
        assert!((view_height(0.18, &d435) - (d435.min_range_m + RANGE_CLEARANCE)).abs() < 1e-12);
        assert_eq!(view_height(0.18, &SensorSpec::resolve("ideal").unwrap()), 0.18);
    }
}

/// One rendered, labelled view.
struct View {
    sample: Sample,
    entry: ImageEntry,
}

/// Generates `spec.count` images into `out` (created; must be empty or absent).
pub fn generate(spec: &GenSpec, out: &Path, progress: &(dyn Fn(usize) + Sync)) -> Result<Index, DataError> {
    if spec.views == 0 || spec.count == 0 {
        return Err(DataError::Other("--count and --views must be at least 1".into()));
    }
    if out.exists() && std::fs::read_dir(out).map_err(|e| file_err(out, e))?.next().is_some() {
        return Err(file_err(out, "exists and is not empty (choose a new --out)"));
    }
    std::fs::create_dir_all(out).map_err(|e| file_err(out, e))?;
    let done = std::sync::atomic::AtomicUsize::new(0);
    let mut images = Vec::new();
    let mut skipped = Vec::new();
    let mut verified = spec.verify.map(|_| VerifyStats::default());
    let mut next = 0;
    // Scenes that fail to settle are skipped (and counted); rounds of scenes continue, in seed
    // order, until enough views exist, so the result does not depend on the thread count.
    while images.len() < spec.count {
        let scenes = (spec.count - images.len()).div_ceil(spec.views);
        let round: Vec<Result<(Vec<View>, VerifyStats), DataError>> = (next..next + scenes)
            .into_par_iter()
            .map(|k| {
                let (views, stats) = match scene_views(spec, k) {
                    Ok(v) => v,
                    Err(SceneFailure::Unusable) => return Ok((Vec::new(), VerifyStats::default())),
                    Err(SceneFailure::Fatal(e)) => return Err(e),
                };
                for v in &views {
                    write(spec, out, &v.sample)?;
                }
                progress(done.fetch_add(views.len(), std::sync::atomic::Ordering::Relaxed) + views.len());
                Ok((views, stats))
            })
            .collect();
        for (k, r) in (next..next + scenes).zip(round) {
            let (views, stats) = r?;
            if let Some(v) = &mut verified {
                v.add(&stats);
            }
            if views.is_empty() {
                skipped.push(scene_seed(spec.seed, k));
            }
            images.extend(views.into_iter().map(|v| v.entry));
        }
        next += scenes;
        if skipped.len() > 10 + next / 2 {
            return Err(DataError::Other(format!("{} of {next} scenes unusable (seeds {:?}…)", skipped.len(), &skipped[..5])));
        }
    }
    // Surplus views of the last scene are dropped so the count is exact.
    for e in images.drain(spec.count.min(images.len())..) {
        for p in spec.layout.paths(out, &e.id) {
            let _ = std::fs::remove_file(p);
        }
    }
    let check = CheckStats {
        every: spec.check_every,
        checked: images.iter().filter(|e| e.checked).count(),
        rejected: images.iter().map(|e| e.rejected).sum(),
    };
    let index = Index {
        format: INDEX_FORMAT,
        scene: spec.scene.clone(),
        seed: spec.seed,
        split: spec.split.to_string(),
        views_per_scene: spec.views,
        skipped_scenes: skipped,
        check,
        sensor: spec.sensor.name.clone(),
        verify: verified,
        images,
    };
    index.save(out)?;
    Ok(index)
}

fn write(spec: &GenSpec, out: &Path, s: &Sample) -> Result<(), DataError> {
    match spec.layout {
        Layout::Cornell => super::cornell::write_sample(out, s),
        Layout::Jacquard => super::jacquard::write_sample(out, s, spec.sensor.is_ideal()),
    }
}

/// The seed of scene `k` of a dataset.
pub fn scene_seed(seed: u64, k: usize) -> u64 {
    seed.wrapping_add(k as u64)
}

/// Why a scene gave no views: it did not settle or went unstable (skipped, its seed recorded),
/// or the run cannot go on.
enum SceneFailure {
    Unusable,
    Fatal(DataError),
}

impl From<DataError> for SceneFailure {
    fn from(e: DataError) -> Self {
        SceneFailure::Fatal(e)
    }
}

fn scene_views(spec: &GenSpec, k: usize) -> Result<(Vec<View>, VerifyStats), SceneFailure> {
    let seed = scene_seed(spec.seed, k);
    let src = SceneSource { scene: spec.scene.clone(), seed, objects: spec.objects, tool: None, split: Some(spec.split), load: None, randomise: spec.randomise, robot: Default::default() };
    let mut world = World::open(&src).map_err(|e| match e {
        crate::scenes::ScenesError::NotSettled(_) | crate::scenes::ScenesError::Mujoco(_) => SceneFailure::Unusable,
        e => SceneFailure::Fatal(DataError::Other(format!("scene {} seed {seed}: {e}", spec.scene))),
    })?;
    let sim_err = |_: crate::mujoco::MjError| SceneFailure::Unusable;
    let mut camera = WristSensing::new(&world, &spec.sensor, SIDE, seed).map_err(sim_err)?;
    let tools: Vec<ToolEntry> = world
        .objects
        .iter()
        .map(|o| ToolEntry {
            instance: o.name.clone(),
            tool: o.kind.clone(),
            kind: crate::tools::find(&o.kind).map(|t| t.kind.to_string()).unwrap_or_default(),
        })
        .collect();
    // The settled state the trials start from. Placing the camera for a view moves the arm and
    // commands its servos (and the gripper's drive) to hold the new pose, so the commands are
    // part of what the arm check must start from again.
    let settled = (world.data.qpos().to_vec(), world.data.qvel().to_vec(), world.data.ctrl().to_vec(), world.data.qacc_warmstart().to_vec());
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed_da7a);
    let mut views = Vec::new();
    let mut verified = None;
    // The home view's best verified label as the world grasp it is (for the arm check).
    let mut home_best: Option<(crate::grasp::world_grasp::WorldGrasp, usize)> = None;
    let mut stats = VerifyStats::default();
    for v in 0..spec.views {
        if v > 0 && !place_camera(&mut world, &mut rng, &spec.sensor) {
            continue;
        }
        world.data.forward().map_err(sim_err)?;
        let capture = camera.capture(&mut world, true, true).map_err(sim_err)?;
        let (frame, exact) = (&capture.frame, &capture.exact);
        let labels = capture.labels.as_deref().expect("labels were asked for");
        if let (Some(cfg), 0) = (&spec.verify, v) {
            let (grasps, s) = verify_scene(&world, exact, labels, cfg, seed).map_err(|e| SceneFailure::Fatal(DataError::Other(format!("scene {} seed {seed}: {e}", spec.scene))))?;
            verified = Some(grasps);
            stats = s;
        }
        let (rects, rect_tools, rect_quality) = match &verified {
            Some(grasps) => {
                let seen = project(grasps, exact, labels);
                if v == 0 {
                    home_best = seen.first().map(|l| (l.grasp, l.target));
                }
                (seen.iter().map(|l| l.rect).collect(), seen.iter().map(|l| l.target).collect(), seen.iter().map(|l| l.quality).collect())
            }
            None => {
                let coms = world.coms();
                let maps = Oracle.maps(exact, &GroundTruth { exact, labels, com: &coms });
                let (rects, cands) = sample_rects(&maps);
                let tools = cands.iter().map(|g| labels[g.row * SIDE + g.col].max(0) as usize).collect();
                (rects, tools, Vec::new())
            }
        };
        let id = format!("s{seed:08}v{v}");
        views.push(View {
            sample: Sample { id: id.clone(), depth: frame.depth.clone(), rgb: spec.rgb.then(|| frame.rgb.clone()), rects, rect_quality: Vec::new() },
            entry: ImageEntry {
                id,
                scene_seed: seed,
                view: v,
                camera_height: frame.pose.translation.vector.z,
                split: spec.split.to_string(),
                tools: tools.clone(),
                rect_tools,
                rect_quality,
                checked: false,
                check: None,
                rejected: 0,
            },
        });
    }
    // Back to the settled state the trials start from.
    world.data.qpos_mut().copy_from_slice(&settled.0);
    world.data.qvel_mut().copy_from_slice(&settled.1);
    world.data.ctrl_mut().copy_from_slice(&settled.2);
    world.data.qacc_warmstart_mut().copy_from_slice(&settled.3);
    world.data.forward().map_err(sim_err)?;
    if spec.check_every > 0 && k % spec.check_every == 0 {
        let home = views.iter_mut().find(|v| v.entry.view == 0);
        if let Some((best, home)) = home.and_then(|h| Some((best_label(&h.sample)?, h))) {
            home.entry.checked = true;
            let outcome = match home_best {
                // A verified label is a world grasp the free gripper held: the arm executes that
                // grasp, so the check measures the label, not the sensor or the placement.
                Some((grasp, object)) => physics_check(&mut world, &mut camera, Source::Fixed { grasp, object }, &spec.sensor),
                None => physics_check(&mut world, &mut camera, Source::Perception(Box::new(FixedGrasp(best))), &spec.sensor),
            };
            let failed = outcome.is_some();
            home.entry.check = Some(outcome.unwrap_or_else(|| "success".into()));
            if failed {
                home.sample.rects.remove(0);
                home.entry.rect_tools.remove(0);
                if !home.entry.rect_quality.is_empty() {
                    home.entry.rect_quality.remove(0);
                }
                home.entry.rejected = 1;
            }
        }
    }
    Ok((views, stats))
}

/// An image's first (best) rectangle as the pixel grasp it came from.
fn best_label(s: &Sample) -> Option<GraspCandidate> {
    Some(s.rects.first()?.pixel_grasp(SIDE))
}

/// Moves the arm (kinematically) so the wrist camera looks down from a random height over a
/// tool (within [`VIEW_OFFSET`] of its centre of mass), at a random yaw. The camera, not the
/// gripper, is put over the point: the camera sits 5 cm off the gripper's axis, which would
/// otherwise shift every extra view's tool the same way across the image (80 px at the lowest
/// views, so that their tools' far ends left the frame). False when inverse kinematics finds
/// no pose.
fn place_camera(world: &mut World, rng: &mut ChaCha8Rng, sensor: &SensorSpec) -> bool {
    let robot = world.robot.clone();
    world.data.kinematics();
    let cam = world.model.id(crate::mujoco::ObjKind::Camera, WRIST_CAMERA).expect("robot has a wrist camera");
    let cam_pos = crate::robot::camera::camera_pose(&world.data, cam).translation.vector;
    // The camera's place in the TCP's frame: fixed by the gripper model.
    let camera_in_tcp = robot.tcp_rotation(&world.data).inverse() * (cam_pos - robot.tcp_position(&world.data).coords);
    let on_table: Vec<usize> = (0..world.objects.len()).filter(|&i| crate::trial::judge::on_table(world, i)).collect();
    for _ in 0..8 {
        let centre = match on_table.len() {
            0 => Point3::new(crate::robot::WORK_CENTER[0], crate::robot::WORK_CENTER[1], 0.0),
            n => world.object_com(on_table[rng.gen_range(0..n)]),
        };
        let h = view_height(rng.gen_range(VIEW_HEIGHTS.0..VIEW_HEIGHTS.1), sensor);
        let over = Point3::new(centre.x + rng.gen_range(-VIEW_OFFSET..VIEW_OFFSET), centre.y + rng.gen_range(-VIEW_OFFSET..VIEW_OFFSET), h);
        let yaw = rng.gen_range(-std::f64::consts::PI..std::f64::consts::PI);
        let rotation = top_down_rotation(yaw);
        let target = over - rotation * camera_in_tcp;
        let seed_q = robot.arm_q(&world.data);
        if let Ok(q) = solve_ik(&mut world.scratch, &robot, robot.tcp_site, &target, &rotation, &seed_q) {
            robot.set_arm_q(&mut world.data, &q);
            robot.set_opening(&mut world.data, MAX_OPENING);
            return true;
        }
    }
    false
}

/// Positive rectangles from the oracle's maps: the best pixels first, at least `RECT_SPACING`
/// apart. Returns the rectangles and the pixel grasps they came from.
pub fn sample_rects(maps: &GraspMaps) -> (Vec<GraspRect>, Vec<GraspCandidate>) {
    let s = maps.size;
    let mut order: Vec<usize> = (0..s * s).filter(|&i| maps.quality[i] >= MIN_QUALITY && maps.width_px[i] > 0.0).collect();
    order.sort_by(|&a, &b| maps.quality[b].total_cmp(&maps.quality[a]).then(a.cmp(&b)));
    let mut cands: Vec<GraspCandidate> = Vec::new();
    for i in order {
        if cands.len() >= MAX_RECTS {
            break;
        }
        let (r, c) = (i / s, i % s);
        let far = cands.iter().all(|g| ((g.row as f32 - r as f32).powi(2) + (g.col as f32 - c as f32).powi(2)).sqrt() >= RECT_SPACING);
        if far {
            cands.push(GraspCandidate { row: r, col: c, angle: maps.angle[i], width_px: maps.width_px[i], quality: maps.quality[i] });
        }
    }
    (cands.iter().map(GraspRect::from_candidate).collect(), cands)
}

/// A grasp source that always proposes one fixed pixel grasp.
struct FixedGrasp(GraspCandidate);

impl GraspSource for FixedGrasp {
    fn name(&self) -> &str {
        "label"
    }
    fn wants_rgb(&self) -> bool {
        false
    }
    fn maps(&mut self, frame: &Frame) -> Result<GraspMaps, String> {
        let s = frame.width();
        let mut m = GraspMaps { size: s, quality: vec![0.0; s * s], angle: vec![0.0; s * s], width_px: vec![0.0; s * s] };
        // A 7×7 patch, so the peak survives the selector's blur.
        for r in self.0.row.saturating_sub(3)..(self.0.row + 4).min(s) {
            for c in self.0.col.saturating_sub(3)..(self.0.col + 4).min(s) {
                let i = r * s + c;
                m.quality[i] = 1.0;
                m.angle[i] = self.0.angle;
                m.width_px[i] = self.0.width_px;
            }
        }
        Ok(m)
    }
}

/// Executes a label from the home pose with the real robot: None when the tool is lifted and
/// held, else why not.
fn physics_check(world: &mut World, camera: &mut WristSensing, mut source: Source, sensor: &SensorSpec) -> Option<String> {
    // A label's height is exact geometry, so there is no camera error to correct; nominal also
    // keeps datasets made before self-correct became the default reproducible.
    let cfg = AttemptConfig { open_loop: true, sensor: sensor.clone(), hand_eye: HandEye::Nominal, ..Default::default() };
    let mut pictures = crate::trial::frames::Pictures::default();
    let a = run_attempt(world, camera, &mut source, &cfg, &mut pictures);
    a.reason.map(|r| format!("{}: {}", r.as_str(), a.detail))
}

#[cfg(test)]
mod place_camera_tests {
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    use super::{place_camera, VIEW_HEIGHTS, VIEW_OFFSET};
    use crate::robot::camera::WRIST_CAMERA;
    use crate::scenes::cli::SceneSource;
    use crate::scenes::World;
    use crate::sensor::SensorSpec;
    use crate::tools::Split;

    /// Every extra view's camera stands over a point within the offset of the tool's centre of
    /// mass, looking straight down, at a height in the drawn range.
    #[test]
    fn the_camera_not_the_gripper_stands_over_the_tool() {
        let src = SceneSource { scene: "single".into(), seed: 2_000_003, split: Some(Split::Unseen), ..Default::default() };
        let mut world = World::open(&src).unwrap();
        let d435 = SensorSpec::resolve("d435").unwrap();
        let com = world.object_com(0);
        let cam = world.model.id(crate::mujoco::ObjKind::Camera, WRIST_CAMERA).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut worst: f64 = 0.0;
        for _ in 0..6 {
            assert!(place_camera(&mut world, &mut rng, &d435));
            world.data.kinematics();
            let pose = crate::robot::camera::camera_pose(&world.data, cam);
            let p = pose.translation.vector;
            let off = (p[0] - com.x).abs().max((p[1] - com.y).abs());
            worst = worst.max(off);
            assert!(off <= VIEW_OFFSET + 2e-3, "camera {:.3} m from the tool's centre of mass along an axis", off);
            assert!(p[2] > VIEW_HEIGHTS.0 - 2e-3 && p[2] < VIEW_HEIGHTS.1 + 2e-3, "camera at {:.3} m", p[2]);
            // OpenCV axes: the optical axis is the camera's +z, which must point straight down.
            let axis_z = (pose.rotation * nalgebra::Vector3::z()).z;
            assert!(axis_z < -0.999, "the optical axis is not vertical: {axis_z}");
        }
        assert!(worst > 0.01, "the offsets were not drawn: at most {worst:.4} m");
    }
}
