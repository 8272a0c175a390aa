//! FNV-1a 64: the fingerprint sweeps and reports record of the files that decide a result
//! (weights, sensor files, suites), so a resume or merge with other files is refused.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3))
}
