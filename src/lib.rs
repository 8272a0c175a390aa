//! graspsim: a MuJoCo-native closed-loop robotic grasp simulator.
pub mod mujoco;
pub mod camera;
pub mod images;
pub mod scene;
pub mod tools;
pub mod scenes;
