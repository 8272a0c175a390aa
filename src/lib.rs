pub mod nets;

// Process-wide allocator (see Cargo.toml): applies to the `sim` binary, tests and benches.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;
