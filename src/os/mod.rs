//! The operating system, beyond what `std` offers: stopping a sweep cleanly on SIGINT/SIGTERM,
//! write errors instead of death when a file-size limit is hit, the process's peak memory, the
//! allocator's tuning, and the GEMM's raw-pointer interface (`gemm`).
//! Like `mujoco/`, this is an FFI layer: every `unsafe` block of the crate outside `mujoco/`
//! lives here.
pub mod allocator;
pub mod gemm;
pub mod memory;
pub mod signals;
