//! The operating system, beyond what `std` offers: stopping a sweep cleanly on SIGINT/SIGTERM,
//! write errors instead of death when a file-size limit is hit, the process's peak memory, and the
//! allocator's tuning.
//! Like `mujoco/`, this is an FFI layer: every `unsafe` block of the crate outside `mujoco/`
//! lives here.
pub mod allocator;
pub mod memory;
pub mod signals;
