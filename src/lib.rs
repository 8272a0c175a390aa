//! graspsim: a MuJoCo-native closed-loop robotic grasp simulator.
pub mod mujoco;
pub mod camera;
pub mod images;
pub mod scene;
pub mod robot;
pub mod kinematics;
pub mod motion;
pub mod cli;
pub mod setup;
pub mod bench;
pub mod control;
pub mod grasp;
pub mod trial;
