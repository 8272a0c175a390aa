//! The `sim` command's subcommands, as library functions so tests can call them too.
pub mod batch;
pub mod bench;
pub mod command;
pub mod conditions;
pub mod benchmark;
pub mod dataset;
pub mod eval;
pub mod info;
pub mod labels;
pub mod progress;
pub mod render;
pub mod run;
pub mod tools;
pub mod train;

/// Errors reported to the user as one line.
pub type CliResult = Result<(), Box<dyn std::error::Error>>;
