//! `sim benchmark`: a suite of named scenarios (`benchmarks/NAME.json`) run through the batch
//! machinery on held-out test seeds (or, for tuning, development seeds), one resumable JSONL
//! per scenario in a results directory, and one report; `sim tables` keeps the tables in the
//! README and docs equal to what the committed results say, a paper's table and the label study
//! among them.
pub mod grid;
pub mod label_study;
pub mod machine;
pub mod papers;
pub mod results;
pub mod run;
pub mod suite;
pub mod tables;

pub use run::{run_benchmark, BenchmarkConfig, BenchmarkOutcome};
pub use suite::{Scenario, SeedRange, Suite};
