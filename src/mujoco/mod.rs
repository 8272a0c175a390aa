//! The FFI layer: every `unsafe` block in graspsim lives in this module.
//!
//! Invariants upheld here:
//! - MuJoCo's error/warning handlers are installed (by `ensure_handlers`) before any other
//!   MuJoCo call, so the library never writes MUJOCO_LOG.TXT, waits for input or exits.
//! - Calls that can raise MuJoCo errors go through the C shim's guarded wrappers (`gs_*`),
//!   which turn the error into a return code; no Rust frame is ever unwound by C or jumped over.
//! - Raw pointers are owned by exactly one wrapper (`Model`, `Data`, `GlRenderer`) and freed
//!   once in its Drop; slices handed out have the lengths MuJoCo documents for each array.
//! - `Data` and `GlRenderer` check at run time that they belong to the model they are used with.
mod data;
mod error;
mod gl;
mod model;
mod sys;

use std::ffi::CStr;
use std::sync::Once;

pub use data::{BufferUse, Contact, Data, Trajectory};
pub use error::{MjError, ObjKind};
pub use gl::GlRenderer;
pub use model::Model;

static HANDLERS: Once = Once::new();

/// Install graspsim's MuJoCo error and warning handlers (idempotent, thread-safe).
pub fn ensure_handlers() {
    // SAFETY: assigns two global function pointers once, before other MuJoCo use.
    HANDLERS.call_once(|| unsafe { sys::gs_install_handlers() });
}

fn last_error() -> String {
    // SAFETY: gs_last_error returns a thread-local NUL-terminated buffer.
    let s = unsafe { CStr::from_ptr(sys::gs_last_error()) };
    s.to_string_lossy().trim().to_string()
}

/// The most recent MuJoCo warning text on this thread and how many were raised since the
/// last call; clears the record.
pub fn take_warnings() -> (usize, String) {
    // SAFETY: thread-local counters and buffer in the shim.
    unsafe {
        let n = sys::gs_warning_count() as usize;
        let s = CStr::from_ptr(sys::gs_last_warning()).to_string_lossy().trim().to_string();
        sys::gs_clear_warnings();
        (n, s)
    }
}

/// The MuJoCo library version, e.g. "2.2.2".
pub fn version() -> String {
    ensure_handlers();
    // SAFETY: returns a static NUL-terminated string.
    unsafe { CStr::from_ptr(sys::mj_versionString()).to_string_lossy().into_owned() }
}

/// Raise `message` through MuJoCo's own `mju_error` inside a guarded call and return what the
/// trap caught: a self-check that fatal MuJoCo errors come back as `Err` instead of exiting.
pub fn check_error_trap(message: &str) -> Result<(), MjError> {
    ensure_handlers();
    let c = std::ffi::CString::new(message).map_err(|_| MjError::Invalid("message contains NUL".into()))?;
    // SAFETY: c is NUL-terminated and outlives the call; the shim's guard catches the error.
    let rc = unsafe { sys::gs_raise_error(c.as_ptr()) };
    if rc != 0 { Err(MjError::Fatal(last_error())) } else { Ok(()) }
}
