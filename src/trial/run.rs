//! A whole trial: one attempt in `single`; in clutter, pick → lift → drop into the bin until
//! the table is clear or three attempts in a row fail.
use nalgebra::Point3;

use super::attempt::{run_attempt, AttemptConfig};
use super::frames::Pictures;
use super::video::{Recording, VideoLog};
use super::judge::on_table;
use super::report::TrialResult;
use super::sensing::WristSensing;
use crate::scenes::World;
use crate::control::{gripper_yaw, ResolvedRate, TopDownPose};
use crate::grasp::source::Source;
use crate::control::motion::move_joints;
use crate::mujoco::MjError;
use crate::robot::MAX_OPENING;

pub const MAX_FAILURES_IN_ROW: usize = 3;
/// TCP height at which a carried tool is released over the bin (its walls are 60 mm tall).
const DROP_HEIGHT: f64 = 0.13;

pub struct TrialSpec<'a> {
    pub scene: &'a str,
    pub seed: u64,
    pub clutter: bool,
    pub attempt: AttemptConfig,
}

pub fn run_trial(world: &mut World, source: &mut Source, spec: &TrialSpec) -> Result<TrialResult, MjError> {
    record_trial(world, source, spec, false).map(|(r, _)| r)
}

/// `run_trial`, also keeping what a video of it needs when `video` is set (`trial::video`).
/// Recording reads the simulation and never changes it: the result is the same either way.
pub fn record_trial(world: &mut World, source: &mut Source, spec: &TrialSpec, video: bool) -> Result<(TrialResult, Option<Recording>), MjError> {
    let mut pictures = Pictures::default();
    if video {
        world.data.start_recording(1.0 / super::video::FPS);
        pictures.video = Some(VideoLog::new(format!("{} seed {} - {}", spec.scene, spec.seed, source.name())));
    }
    let result = trial_loop(world, source, spec, &mut pictures);
    let recording = match (world.data.take_recording(), pictures.video) {
        (Some(trajectory), Some(log)) => Some(Recording { trajectory, log }),
        _ => None,
    };
    Ok((result?, recording))
}

fn caption(pictures: &mut Pictures, world: &World, text: String) {
    if let Some(v) = pictures.video.as_mut() {
        v.caption(world.data.time(), text);
    }
}

fn trial_loop(world: &mut World, source: &mut Source, spec: &TrialSpec, pictures: &mut Pictures) -> Result<TrialResult, MjError> {
    let mut camera = WristSensing::new(world, &spec.attempt.sensor, spec.attempt.frame_size, spec.seed)?;
    let on_table_at_start = (0..world.objects.len()).filter(|&i| on_table(world, i)).count();
    let mut attempts = Vec::new();
    let mut failures_in_row = 0;
    let mut stopped = None;
    let max_attempts = if spec.clutter { 2 * on_table_at_start + MAX_FAILURES_IN_ROW } else { 1 };
    while attempts.len() < max_attempts {
        if (0..world.objects.len()).all(|i| !on_table(world, i)) {
            break;
        }
        let mut cfg = spec.attempt.clone();
        cfg.move_object = spec.attempt.move_object.map(|s| s.wrapping_mul(1000).wrapping_add(attempts.len() as u64));
        cfg.seed = spec.seed.wrapping_mul(1000).wrapping_add(attempts.len() as u64);
        caption(pictures, world, format!("attempt {}: approaching", attempts.len() + 1));
        let attempt = run_attempt(world, &mut camera, source, &cfg, pictures);
        let outcome = match attempt.reason {
            None => "success".to_string(),
            Some(r) => r.as_str().to_string(),
        };
        caption(pictures, world, format!("attempt {}: {outcome}  {}", attempts.len() + 1, attempt.detail));
        let success = attempt.success;
        let unstable = attempt.reason == Some(super::Reason::Unstable);
        attempts.push(attempt);
        if unstable {
            break;
        }
        if success {
            failures_in_row = 0;
            if spec.clutter {
                if let Err(e) = drop_in_bin(world) {
                    stopped = Some(format!("carrying to the bin after attempt {}: {e}", attempts.len()));
                    break;
                }
            }
        } else {
            failures_in_row += 1;
            if spec.clutter {
                if let Err(e) = release_and_retreat(world) {
                    stopped = Some(format!("retreating after attempt {}: {e}", attempts.len()));
                    break;
                }
            }
        }
        if failures_in_row >= MAX_FAILURES_IN_ROW {
            break;
        }
    }
    // After a failed simulation MuJoCo has reset the state, so only the attempts count.
    let cleared = if spec.clutter && stopped.is_none() {
        on_table_at_start - (0..world.objects.len()).filter(|&i| on_table(world, i)).count()
    } else {
        attempts.iter().filter(|a| a.success).count()
    };
    if spec.clutter {
        caption(pictures, world, format!("cleared {cleared} of {on_table_at_start} in {} attempts", attempts.len()));
    }
    Ok(TrialResult {
        // The source's views are the request's to record (`trial::request::trial`).
        views: Default::default(),
        scene: spec.scene.into(),
        seed: spec.seed,
        grasp: source.name().into(),
        split: world.split(),
        open_loop: spec.attempt.open_loop,
        move_object: spec.attempt.move_object.is_some(),
        placement: spec.attempt.placement,
        hand_eye: spec.attempt.hand_eye,
        sensor: spec.attempt.sensor.name.clone(),
        height: spec.attempt.height,
        randomisation: world.randomisation().cloned(),
        objects: on_table_at_start,
        cleared,
        attempts,
        stopped,
        buffers: world.data.buffer_use(),
        robot: None,
    })
}

fn servo_to(world: &mut World, pose: TopDownPose, seconds: f64) -> Result<(), MjError> {
    let robot = world.robot.clone();
    let mut ctl = ResolvedRate::new(Default::default(), &world.data, &robot);
    ctl.converge(&mut world.data, &robot, &pose, 0.005, 0.05, seconds)?;
    Ok(())
}

fn drop_in_bin(world: &mut World) -> Result<(), MjError> {
    let robot = world.robot.clone();
    let yaw = gripper_yaw(&robot, &world.data);
    let [x, y] = world.drop_xy;
    // Carry high, then lower into the bin so the tool drops a few centimetres, not bounces out.
    servo_to(world, TopDownPose { position: Point3::new(x, y, 0.3), yaw }, 4.0)?;
    servo_to(world, TopDownPose { position: Point3::new(x, y, DROP_HEIGHT), yaw }, 2.0)?;
    robot.command_opening(&mut world.data, MAX_OPENING);
    servo_to(world, TopDownPose { position: Point3::new(x, y, DROP_HEIGHT), yaw }, 0.6)?;
    servo_to(world, TopDownPose { position: Point3::new(x, y, 0.3), yaw }, 2.0)?;
    go_home(world)
}

fn release_and_retreat(world: &mut World) -> Result<(), MjError> {
    let robot = world.robot.clone();
    robot.command_opening(&mut world.data, MAX_OPENING);
    let p = robot.tcp_position(&world.data);
    let yaw = gripper_yaw(&robot, &world.data);
    servo_to(world, TopDownPose { position: Point3::new(p.x, p.y, p.z.max(0.25)), yaw }, 2.0)?;
    go_home(world)
}

fn go_home(world: &mut World) -> Result<(), MjError> {
    let robot = world.robot.clone();
    move_joints(&mut world.data, &robot, &robot.home_q, 1.5)?;
    crate::control::motion::hold(&mut world.data, &robot, 0.2)
}
