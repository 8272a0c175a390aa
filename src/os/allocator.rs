//! Tuning of the process allocator (mimalloc, the crate's global allocator: `lib.rs`).

use std::ffi::{c_int, c_long};

extern "C" {
    // mimalloc's `void mi_option_set(mi_option_t option, long value)`, linked through the
    // `mimalloc` crate's static library.
    fn mi_option_set(option: c_int, value: c_long);
}

/// `mi_option_purge_delay`: its position in mimalloc v3's `mi_option_t` (`mimalloc.h`), the
/// version `libmimalloc-sys` builds by default.
const MI_OPTION_PURGE_DELAY: c_int = 15;

/// Keeps freed memory mapped instead of handing it back to the OS after mimalloc's purge delay.
/// Training frees and reallocates the same large activations, columns and gradients every step,
/// and every page handed back and touched again is zeroed by the kernel: 12–14 % of an HGG-CNN or
/// GG-CNN2 training step (`examples/profile_train.rs`, `MIMALLOC_PURGE_DELAY=-1` against the
/// default). The price is a resident size that stays at its peak.
pub fn keep_freed_memory() {
    // SAFETY: `mi_option_set` takes any option index and value (an index it does not know is
    // ignored) and may be called at any time from any thread; mimalloc is linked in as the
    // global allocator, so the symbol exists.
    unsafe { mi_option_set(MI_OPTION_PURGE_DELAY, -1) }
}
