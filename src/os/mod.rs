//! The operating system, beyond what `std` offers: stopping a sweep cleanly on SIGINT/SIGTERM,
//! write errors instead of death when a file-size limit is hit, and the process's peak memory.
//! Like `mujoco/`, this is an FFI layer: every `unsafe` block of the crate outside `mujoco/`
//! lives here.
pub mod memory;
pub mod signals;
