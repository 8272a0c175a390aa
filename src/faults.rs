//! A hook for the fault-tolerance tests: with `GRASPSIM_CRASH_AT=<point>` in the environment,
//! the process dies at that named point the way a `kill -9` there would, so a test can check
//! what a crash at an awkward moment leaves behind. Unset, it costs one environment lookup.
pub fn crash_point(point: &str) {
    if std::env::var_os("GRASPSIM_CRASH_AT").is_some_and(|v| v == point) {
        std::process::abort();
    }
}
