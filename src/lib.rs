//! graspsim: a MuJoCo-native closed-loop robotic grasp simulator.
pub mod assets;
pub mod batch;
pub mod bench;
pub mod benchmark;
pub mod cli;
pub mod control;
pub mod dataset;
pub mod faults;
pub mod files;
pub mod fingerprint;
pub mod grasp;
pub mod images;
pub mod mujoco;
pub mod nets;
pub mod os;
pub mod robot;
pub mod scenes;
pub mod sensor;
pub mod tools;
pub mod training;
pub mod trial;

// Process-wide allocator (see Cargo.toml): applies to the `sim` binary, tests and benches.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;
