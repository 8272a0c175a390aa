//! One grasp attempt: servo to the grasp regenerated every control step, close, lift, check.
use std::path::PathBuf;
use std::time::Instant;

use nalgebra::{Point3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};

use super::frames::{overlay, save_frame, Pictures};
use super::latency::Latency;
use super::report::{Attempt, Cause, Reason, StepTimes};
use super::judge::{held_object, nearest_object, robot_collides, stall_cause};
use super::hand_eye::{HandEye, TOUCH_BACKOFF, TOUCH_FORCE, TOUCH_OVERTRAVEL};
use super::sensing::{finger_force, WristSensing};
use super::verified_oracle::{self, Tracked};
use crate::scenes::World;
use crate::robot::camera::Frame;
use crate::robot::table_calibration;
use crate::control::{gripper_yaw, nearest_gripper_yaw, ControllerConfig, ResolvedRate, TopDownPose};
use crate::grasp::colour_seg::HeightSource;
use crate::grasp::maps::PeakParams;
use crate::grasp::oracle::GroundTruth;
use crate::grasp::select::{peaks, DepthNoise, Placement, Selector};
use crate::grasp::world_grasp::WorldGrasp;
use crate::grasp::source::Source;
use crate::grasp::workspace;
use crate::mujoco::MjError;
use crate::robot::MAX_OPENING;
use crate::sensor::SensorSpec;

use crate::robot::gripper::GRASP_TCP_ABOVE_FLOOR;
pub const LIFT_HEIGHT: f64 = 0.15;
pub const SUCCESS_HEIGHT: f64 = 0.10;

#[derive(Debug, Clone)]
pub struct AttemptConfig {
    pub open_loop: bool,
    /// Seed of the object push, if the object is moved during the approach.
    pub move_object: Option<u64>,
    pub frames_dir: Option<PathBuf>,
    pub frame_size: usize,
    pub approach_timeout_s: f64,
    pub controller: ControllerConfig,
    pub peaks: PeakParams,
    pub placement: Placement,
    /// The wrist camera's sensor model.
    pub sensor: SensorSpec,
    /// Where grasp heights come from.
    pub height: HeightSource,
    /// Wall-clock guard: an attempt still approaching after this many real seconds ends as a
    /// `timeout` (cause `wall_clock`), so a hang cannot stall a batch. Far above any normal
    /// attempt (seconds), so it never decides a result that a slower machine would not.
    pub wall_limit_s: f64,
    /// How far the robot trusts its camera's mounting.
    pub hand_eye: HandEye,
    /// Grasps outside this (world x-y) are dropped (`grasp::workspace`).
    pub workspace: Option<crate::scenes::Region>,
    /// Seed of the verified oracle's checks in this attempt.
    pub seed: u64,
}

/// The default wall-clock guard per attempt, seconds.
pub const DEFAULT_WALL_LIMIT_S: f64 = 600.0;

impl Default for AttemptConfig {
    fn default() -> Self {
        AttemptConfig {
            open_loop: false,
            move_object: None,
            frames_dir: None,
            frame_size: 300,
            approach_timeout_s: 8.0,
            controller: ControllerConfig::default(),
            peaks: PeakParams { min_distance: 10, threshold: 0.05, max_peaks: 10, exclude_border: false },
            placement: Placement::default(),
            sensor: SensorSpec::resolve(crate::sensor::DEFAULT_SENSOR).expect("the shipped default sensor parses"),
            height: HeightSource::Depth,
            wall_limit_s: DEFAULT_WALL_LIMIT_S,
            hand_eye: HandEye::default(),
            workspace: None,
            seed: 0,
        }
    }
}

struct Clock {
    times: StepTimes,
    steps: usize,
    latency: Latency,
    /// When the approach step under way began.
    step_start: Option<Instant>,
}

impl Clock {
    fn new() -> Clock {
        Clock { times: StepTimes::default(), steps: 0, latency: Latency::default(), step_start: None }
    }
    /// Record the approach step under way, if any, and start timing the next one.
    fn next_step(&mut self) {
        self.end_step();
        self.step_start = Some(Instant::now());
    }
    fn end_step(&mut self) {
        if let Some(t) = self.step_start.take() {
            self.latency.step.add_since(t);
        }
    }
    fn add(t: &mut f64, since: Instant) {
        *t += since.elapsed().as_secs_f64() * 1e3;
    }
    fn mean(&self) -> StepTimes {
        let n = self.steps.max(1) as f64;
        StepTimes {
            render_ms: self.times.render_ms / n,
            grasp_source_ms: self.times.grasp_source_ms / n,
            control_ms: self.times.control_ms / n,
            physics_ms: self.times.physics_ms / n,
        }
    }
}

/// A planned push of the target object during the approach.
struct Push {
    object: usize,
    shift: Vector3<f64>,
    turn: f64,
    steps_left: usize,
}

/// A push lasts this many control steps (0.5 s at 50 Hz).
const PUSH_STEPS: usize = 25;

/// Run one attempt from the arm's current pose; its pictures (if asked for) go to `pictures`.
pub fn run_attempt(
    world: &mut World,
    camera: &mut WristSensing,
    source: &mut Source,
    cfg: &AttemptConfig,
    pictures: &mut Pictures,
) -> Attempt {
    let t_start = world.data.time();
    let mut clock = Clock::new();
    let result = approach_and_grasp(world, camera, source, cfg, pictures, &mut clock);
    let (tool, success, reason, cause, grasp, detail) = match result {
        Ok(o) => (o.tool, o.reason.is_none(), o.reason, o.cause, o.grasp, o.detail),
        Err(e) => {
            // Every MuJoCo error inside a trial (instability, full buffers, engine errors) ends
            // the attempt as unstable; the message says which.
            (String::new(), false, Some(Reason::Unstable), None, None, e.to_string())
        }
    };
    let tool_type = match world.objects.iter().find(|o| o.name == tool) {
        Some(o) => o.tool_type.clone(),
        None if world.objects.len() == 1 => world.objects[0].tool_type.clone(),
        None => String::new(),
    };
    let sim_time_s = world.data.time() - t_start;
    let (control_steps, step_times, latency) = (clock.steps, clock.mean(), clock.latency);
    Attempt { tool, tool_type, success, reason, cause, sim_time_s, control_steps, step_times, latency, grasp, detail }
}

struct Outcome {
    tool: String,
    reason: Option<Reason>,
    cause: Option<Cause>,
    grasp: Option<WorldGrasp>,
    detail: String,
}

fn fail(reason: Reason, tool: String, grasp: Option<WorldGrasp>, detail: impl Into<String>) -> Result<Outcome, MjError> {
    Ok(Outcome { tool, reason: Some(reason), cause: None, grasp, detail: detail.into() })
}

fn unreachable(cause: Cause, tool: String, grasp: WorldGrasp, detail: impl Into<String>) -> Result<Outcome, MjError> {
    Ok(Outcome { tool, reason: Some(Reason::Unreachable), cause: Some(cause), grasp: Some(grasp), detail: detail.into() })
}

fn approach_and_grasp(
    world: &mut World,
    camera: &mut WristSensing,
    source: &mut Source,
    cfg: &AttemptConfig,
    pictures: &mut Pictures,
    clock: &mut Clock,
) -> Result<Outcome, MjError> {
    let robot = world.robot.clone();
    let mut ctl = ResolvedRate::new(cfg.controller, &world.data, &robot);
    let mut selector = Selector::new(cfg.placement, DepthNoise::of(&cfg.sensor)).with_height(cfg.height);
    let min_range = camera.sensor.min_range();
    let mut target: Option<WorldGrasp> = None;
    let mut target_object: Option<usize> = None;
    let mut frozen = false;
    let mut no_grasp_steps = 0;
    let mut push: Option<Push> = None;
    let start_z = robot.tcp_position(&world.data).z;
    let t_end = world.data.time() + cfg.approach_timeout_s;
    let mut best_err = f64::INFINITY;
    let mut stalled_steps = 0;
    let wall_start = Instant::now();
    let self_correct = cfg.hand_eye == HandEye::SelfCorrect;
    let overtravel = if self_correct { TOUCH_OVERTRAVEL } else { 0.0 };
    let mut hold_z = None;
    let mut tracked: Option<Tracked> = None;
    // Colour is rendered only for a source that reads it, or for the colour-segmentation height.
    let want_rgb = source.wants_rgb() || cfg.height == HeightSource::ColourSeg;

    loop {
        clock.next_step();
        if world.data.time() > t_end {
            let tool = name_of(world, target_object);
            return fail(Reason::Timeout, tool, target, "approach did not reach the grasp in time");
        }
        let wall = wall_start.elapsed().as_secs_f64();
        if wall > cfg.wall_limit_s {
            let detail = format!("wall-clock guard: still approaching after {wall:.1} s of real time (limit {} s)", cfg.wall_limit_s);
            return Ok(Outcome { tool: name_of(world, target_object), reason: Some(Reason::Timeout), cause: Some(Cause::WallClock), grasp: target, detail });
        }
        clock.steps += 1;
        // Sense.
        let t = Instant::now();
        // The verified oracle reads the truth once, when it searches.
        let mut capture = camera.capture(world, source.needs_truth() && !frozen && tracked.is_none(), want_rgb)?;
        if self_correct {
            if let Some((pose, _)) = table_calibration::levelled_pose(&capture.frame) {
                capture.frame.pose = pose;
            }
        }
        let (frame, labels) = (&capture.frame, capture.labels.as_deref());
        Clock::add(&mut clock.times.render_ms, t);
        clock.latency.render.add_since(t);

        // Perceive: regenerate the grasp (closed loop), or predict once (open loop).
        let t = Instant::now();
        let update = !frozen && (!cfg.open_loop || target.is_none());
        let mut shown = None;
        if update && matches!(source, Source::VerifiedOracle | Source::Fixed { .. }) {
            let t = match (tracked, &*source) {
                (Some(t), _) => t,
                (None, Source::Fixed { grasp, object }) => *tracked.insert(Tracked::new(world, *grasp, *object)),
                (None, _) => {
                    let l = labels.ok_or_else(|| MjError::Invalid("the verified oracle needs ground truth".into()))?;
                    let (found, search) = verified_oracle::choose(world, &capture.exact, l, cfg.seed).map_err(MjError::Invalid)?;
                    let Some(t) = found else {
                        let why = format!("no candidate held: {} sampled over the tools, {} placed, {} checked", search.candidates, search.placed, search.checked);
                        return fail(Reason::NoGrasp, String::new(), None, why);
                    };
                    *tracked.insert(t)
                }
            };
            target = Some(t.in_world(world));
            target_object = Some(t.object);
        } else if update {
            let coms = if source.needs_truth() { world.coms() } else { Vec::new() };
            let truth = labels.map(|l| GroundTruth { exact: &capture.exact, labels: l, com: &coms });
            let mask = cfg.workspace.as_ref().map(|ws| workspace::inside(frame, ws.center, ws.size));
            let levelled = mask.as_deref().filter(|_| !source.needs_truth()).map(|m| workspace::levelled(frame, m));
            let t_net = Instant::now();
            let mut maps = source.maps(levelled.as_ref().unwrap_or(frame), truth).map_err(MjError::Invalid)?;
            clock.latency.net.add_since(t_net);
            let t_place = Instant::now();
            if let Some(m) = &mask {
                workspace::crop(&mut maps, m);
            }
            let cands = peaks(&maps, &cfg.peaks);
            let close = target.map_or(false, |g| camera_distance(frame, &g) < 0.3);
            match selector.choose(frame, &cands, close) {
                Some(g) => {
                    target = Some(g);
                    no_grasp_steps = 0;
                    if let Some(l) = labels {
                        let i = g.pixel.row * frame.width() + g.pixel.col;
                        if l[i] >= 0 {
                            target_object = Some(l[i] as usize);
                        }
                    }
                }
                None if target.is_none() => {
                    no_grasp_steps += 1;
                    if no_grasp_steps >= 5 {
                        return fail(Reason::NoGrasp, String::new(), None, "no grasp above threshold in 5 frames");
                    }
                }
                None => {}
            }
            clock.latency.placement.add_since(t_place);
            shown = Some(maps);
        }
        if let Some(g) = target {
            if camera_distance(frame, &g) < min_range + 0.02 {
                frozen = true;
            }
        }
        Clock::add(&mut clock.times.grasp_source_ms, t);
        if update {
            clock.latency.source.add_since(t);
        }
        if let Some(dir) = &cfg.frames_dir {
            save_frame(dir, pictures.next_frame, frame, shown.as_ref(), target.map(|g| in_image(frame, &g)));
            pictures.next_frame += 1;
        }
        if let Some(video) = pictures.video.as_mut().filter(|v| v.wants_inset(world.data.time())) {
            video.inset(world.data.time(), &overlay(frame, shown.as_ref(), target.map(|g| in_image(frame, &g))));
        }

        // Act.
        let t = Instant::now();
        let Some(g) = target else {
            // Nothing to aim at yet: hold still this step.
            let hold = TopDownPose { position: robot.tcp_position(&world.data), yaw: gripper_yaw(&robot, &world.data) };
            let tp = Instant::now();
            ctl.step(&mut world.data, &robot, &hold, |_| {})?;
            Clock::add(&mut clock.times.physics_ms, tp);
            clock.latency.physics.add_since(tp);
            continue;
        };
        if target_object.is_none() {
            target_object = nearest_object(world, &g);
        }
        if clock.steps % 10 == 1 {
            if let Err(e) = reachable(world, &g) {
                let r = (g.position[0].powi(2) + g.position[1].powi(2)).sqrt();
                let why = format!("no arm pose reaches the grasp {r:.3} m from the base axis (IK off by {:.1} mm, {:.1}°)", e.pos_err_mm, e.rot_err_deg);
                return unreachable(Cause::IkResidual, name_of(world, target_object), g, why);
            }
        }
        let tcp = robot.tcp_position(&world.data);
        let depth_z = g.floor_z + GRASP_TCP_ABOVE_FLOOR;
        let goal_z = depth_z - overtravel;
        let xy_err = ((tcp.x - g.position[0]).powi(2) + (tcp.y - g.position[1]).powi(2)).sqrt();
        let yaw = nearest_gripper_yaw(g.yaw, gripper_yaw(&robot, &world.data));
        let yaw_err = (yaw - gripper_yaw(&robot, &world.data)).abs();
        let z_cmd = goal_z + (2.5 * xy_err + 0.1 * yaw_err).min(0.35);
        let pose = TopDownPose { position: Point3::new(g.position[0], g.position[1], z_cmd.min(start_z.max(goal_z))), yaw };
        robot.command_opening(&mut world.data, g.opening.min(MAX_OPENING));
        if push.is_none() && cfg.move_object.is_some() && tcp.z < start_z - 0.08 {
            if let Some(object) = target_object {
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(cfg.move_object.unwrap());
                let dist = rng.gen_range(0.03..0.08);
                let dir = rng.gen_range(0.0..std::f64::consts::TAU);
                let turn = rng.gen_range(-30f64..30.0).to_radians();
                push = Some(Push { object, shift: Vector3::new(dist * dir.cos(), dist * dir.sin(), 0.0), turn, steps_left: PUSH_STEPS });
            }
        }
        Clock::add(&mut clock.times.control_ms, t);
        clock.latency.control.add_since(t);
        let tp = Instant::now();
        let tracking = ctl.step(&mut world.data, &robot, &pose, |_| {})?;
        if let Some(p) = push.as_mut() {
            apply_push(world, p);
        }
        Clock::add(&mut clock.times.physics_ms, tp);
        clock.latency.physics.add_since(tp);

        if robot_collides(world) {
            return fail(Reason::Collision, name_of(world, target_object), Some(g), "the arm or gripper body hit something");
        }
        let aligned = xy_err < 0.0015 && yaw_err < 2f64.to_radians();
        if self_correct && aligned && tcp.z < depth_z + 0.005 && finger_force(world) > TOUCH_FORCE {
            hold_z = Some(robot.tcp_position(&world.data).z + TOUCH_BACKOFF);
            break;
        }
        let at_goal = (tcp.z - goal_z).abs() < 0.0004 && aligned;
        if at_goal && tracking.position_error < 0.002 {
            break;
        }
        if tracking.position_error < best_err - 1e-4 {
            best_err = tracking.position_error;
            stalled_steps = 0;
        } else {
            stalled_steps += 1;
            if stalled_steps > 100 {
                let cause = stall_cause(world, cfg.controller.limit_margin);
                let why = match cause {
                    Cause::FingerContact => "the arm stopped short of the grasp: a finger or pad pressed on something",
                    Cause::JointLimit => "the arm stopped short of the grasp: a joint at its limit",
                    _ => "the arm stopped short of the grasp",
                };
                return unreachable(cause, name_of(world, target_object), g, why);
            }
        }
    }

    let g = target.expect("approach ends with a target");
    let hold_z = hold_z.unwrap_or(g.floor_z + GRASP_TCP_ABOVE_FLOOR - overtravel);
    close_lift_check(world, &mut ctl, g, hold_z, target_object, clock)
}

/// Moves the pushed object one control step's share of its shift and turn (kinematically,
/// like a hand sliding it across the table) and zeroes its velocity.
fn apply_push(world: &mut World, p: &mut Push) {
    if p.steps_left == 0 {
        return;
    }
    p.steps_left -= 1;
    let frac = 1.0 / PUSH_STEPS as f64;
    let o = world.objects[p.object].clone();
    let q = world.data.qpos_mut();
    q[o.qpos_adr] += p.shift.x * frac;
    q[o.qpos_adr + 1] += p.shift.y * frac;
    let cur = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[o.qpos_adr + 3], q[o.qpos_adr + 4], q[o.qpos_adr + 5], q[o.qpos_adr + 6]));
    let turned = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), p.turn * frac) * cur;
    q[o.qpos_adr + 3] = turned.w;
    q[o.qpos_adr + 4] = turned.i;
    q[o.qpos_adr + 5] = turned.j;
    q[o.qpos_adr + 6] = turned.k;
    for k in 0..6 {
        world.data.qvel_mut()[o.dof_adr + k] = 0.0;
    }
}

/// Close at TCP height `hold_z`, lift, and judge.
fn close_lift_check(world: &mut World, ctl: &mut ResolvedRate, g: WorldGrasp, hold_z: f64, target_object: Option<usize>, clock: &mut Clock) -> Result<Outcome, MjError> {
    clock.end_step();
    let robot = world.robot.clone();
    // Hold exactly at the grasp height (the approach stops within a fraction of a millimetre).
    let here = Point3::new(g.position[0], g.position[1], hold_z);
    let yaw = gripper_yaw(&robot, &world.data);
    let hold = TopDownPose { position: here, yaw };
    let rate = ctl.config.rate_hz;
    let steps = |s: f64| (s * rate).round() as usize;
    // Let the arm come to rest at the grasp height before the pads move.
    for _ in 0..steps(0.2) {
        clock.steps += 1;
        ctl.step(&mut world.data, &robot, &hold, |_| {})?;
    }
    robot.command_close(&mut world.data);
    for _ in 0..steps(0.6) {
        clock.steps += 1;
        ctl.step(&mut world.data, &robot, &hold, |_| {})?;
    }
    let grasped = held_object(world).or(target_object);
    let tool = name_of(world, grasped);
    let Some(obj) = grasped else {
        return fail(Reason::Missed, tool, Some(g), "nothing between the pads");
    };
    let z0 = world.object_com(obj).z;
    let lifted = TopDownPose { position: Point3::new(here.x, here.y, here.z + LIFT_HEIGHT), yaw };
    let mut max_rise: f64 = 0.0;
    for _ in 0..steps(2.0) {
        clock.steps += 1;
        ctl.step(&mut world.data, &robot, &lifted, |_| {})?;
        max_rise = max_rise.max(world.object_com(obj).z - z0);
    }
    for _ in 0..steps(1.0) {
        clock.steps += 1;
        ctl.step(&mut world.data, &robot, &lifted, |_| {})?;
        max_rise = max_rise.max(world.object_com(obj).z - z0);
    }
    let rise = world.object_com(obj).z - z0;
    let held = held_object(world) == Some(obj);
    if rise >= SUCCESS_HEIGHT && held {
        Ok(Outcome { tool, reason: None, cause: None, grasp: Some(g), detail: format!("lifted {:.0} mm", rise * 1e3) })
    } else if max_rise > 0.03 {
        fail(Reason::Slipped, tool, Some(g), format!("rose {:.0} mm, then slipped", max_rise * 1e3))
    } else {
        fail(Reason::Missed, tool, Some(g), format!("rose {:.0} mm", max_rise * 1e3))
    }
}

/// Can the arm put the TCP at the grasp, pointing down? (IK from the current joints.)
/// Whether an arm pose puts the TCP at the grasp with the yaw the controller will servo to
/// (of the two equivalent gripper yaws, the one nearest the current).
fn reachable(world: &mut World, g: &WorldGrasp) -> Result<(), crate::control::kinematics::IkError> {
    let goal = Point3::new(g.position[0], g.position[1], g.floor_z + GRASP_TCP_ABOVE_FLOOR);
    let q = world.robot.arm_q(&world.data);
    let yaw = nearest_gripper_yaw(g.yaw, gripper_yaw(&world.robot, &world.data));
    let rot = crate::robot::top_down_rotation(yaw);
    crate::control::kinematics::solve_ik(&mut world.scratch, &world.robot, world.robot.tcp_site, &goal, &rot, &q).map(|_| ())
}

/// The grasp as placed (re-centred, re-sized), drawn back into the frame it came from.
fn in_image(frame: &Frame, g: &WorldGrasp) -> crate::grasp::maps::GraspCandidate {
    let mut px = g.pixel;
    let centre = Point3::from(g.position);
    if let Some((u, v)) = frame.project(&centre) {
        let z = (frame.pose.inverse() * centre).z;
        let (w, h) = (frame.width() as f64 - 1.0, frame.height() as f64 - 1.0);
        px.col = u.round().clamp(0.0, w) as usize;
        px.row = v.round().clamp(0.0, h) as usize;
        px.width_px = (g.opening * frame.intrinsics.fx / z) as f32;
    }
    px
}

fn camera_distance(frame: &Frame, g: &WorldGrasp) -> f64 {
    let cam = frame.pose.translation.vector;
    cam.z - g.position[2]
}

fn name_of(world: &World, obj: Option<usize>) -> String {
    obj.map(|i| world.objects[i].name.clone()).unwrap_or_default()
}
