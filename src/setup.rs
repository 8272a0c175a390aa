//! Puts a loaded scene into its starting state: the arm at home, the gripper open, physics
//! quantities computed.
use std::sync::Arc;

use crate::mujoco::{Data, MjError, Model};
use crate::robot::{Robot, HOME_Q, MAX_OPENING};

pub struct SimState {
    pub model: Arc<Model>,
    pub data: Data,
    pub robot: Robot,
}

pub fn start(model: Model) -> Result<SimState, MjError> {
    let model = Arc::new(model);
    let robot = Robot::for_model(&model)?;
    let mut data = Data::new(model.clone())?;
    robot.set_arm_q(&mut data, &HOME_Q);
    robot.set_opening(&mut data, MAX_OPENING);
    data.forward()?;
    Ok(SimState { model, data, robot })
}
