//! SIGINT and SIGTERM during a sweep: the process exits at once, but never in the middle of
//! appending a results line, so every line in the file is whole and a rerun resumes.
//!
//! The handler and the writers meet through two atomics (the Dekker pattern, all `SeqCst`):
//! the handler sets `STOP` then reads `WRITING`; a writer raises `WRITING` then reads `STOP`.
//! Whichever comes second sees the other: either the handler sees no write under way and
//! exits, or the writer sees the stop before writing and exits instead, or the handler sees a
//! write under way and leaves the exit to the writer once its line is down.
use std::sync::atomic::{AtomicBool, AtomicI32, AtomicUsize, Ordering::SeqCst};

static STOP: AtomicI32 = AtomicI32::new(0);
static WRITING: AtomicUsize = AtomicUsize::new(0);
static INSTALLED: AtomicBool = AtomicBool::new(false);
static MESSAGE: std::sync::OnceLock<Vec<u8>> = std::sync::OnceLock::new();

fn exit_now(signal: i32) -> ! {
    if let Some(m) = MESSAGE.get() {
        // SAFETY: write(2) and _exit(2) are async-signal-safe; `m` is never freed or changed
        // once set.
        unsafe { libc::write(2, m.as_ptr().cast(), m.len()) };
    }
    // SAFETY: as above. _exit skips atexit handlers and destructors, which are not
    // signal-safe; the results file needs no flush (each line is one write).
    unsafe { libc::_exit(128 + signal) }
}

extern "C" fn on_signal(signal: libc::c_int) {
    STOP.store(signal, SeqCst);
    if WRITING.load(SeqCst) == 0 {
        exit_now(signal);
    }
}

/// From now on SIGINT and SIGTERM end the process with status 128 + signal after printing
/// `message` (one line), as soon as no `Write` guard is held.
pub fn exit_cleanly_on_interrupt(message: &str) {
    let _ = MESSAGE.set(format!("\n{message}\n").into_bytes());
    if INSTALLED.swap(true, SeqCst) {
        return;
    }
    for signal in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: a zeroed sigaction with a handler that only touches atomics and calls
        // async-signal-safe functions; SA_RESTART so interrupted system calls resume.
        unsafe {
            let mut action: libc::sigaction = std::mem::zeroed();
            action.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
            action.sa_flags = libc::SA_RESTART;
            libc::sigemptyset(&mut action.sa_mask);
            libc::sigaction(signal, &action, std::ptr::null_mut());
        }
    }
}

/// Held while a results line is written: a signal that arrives meanwhile takes effect when
/// it drops. If a stop is already pending, `begin` exits instead of letting the write start.
pub struct Write(());

impl Write {
    pub fn begin() -> Write {
        WRITING.fetch_add(1, SeqCst);
        let pending = STOP.load(SeqCst);
        if pending != 0 {
            exit_now(pending);
        }
        Write(())
    }
}

impl Drop for Write {
    fn drop(&mut self) {
        if WRITING.fetch_sub(1, SeqCst) == 1 {
            let s = STOP.load(SeqCst);
            if s != 0 {
                exit_now(s);
            }
        }
    }
}

/// A file-size limit (`ulimit -f`) then makes writes fail with "File too large" instead of
/// killing the process with SIGXFSZ, so the error is reported like a full disk.
pub fn file_size_limit_is_an_error() {
    // SAFETY: ignoring a signal has no preconditions.
    unsafe { libc::signal(libc::SIGXFSZ, libc::SIG_IGN) };
}

/// Writing to a closed pipe ends the process quietly, as it does other Unix tools
/// (`sim tools list | head`), instead of panicking in `println!`. Rust ignores SIGPIPE by
/// default; results files are regular files, which never raise it.
pub fn closed_pipe_ends_quietly() {
    // SAFETY: restores the default disposition of one signal; called at start-up, before any
    // other thread exists.
    unsafe { libc::signal(libc::SIGPIPE, libc::SIG_DFL) };
}
