//! Headless batch trials (`sim batch`, `sim report`, `sim merge`): a sweep of seeded trials
//! over one scene and several grasp sources, run in parallel, appended to a JSONL file as
//! they finish (resumable, kill-safe), summarised with Wilson intervals and reported as CSV,
//! markdown and a PNG chart. Shards of a sweep can run on different machines and be merged.
pub mod jsonl;
pub mod merge;
pub mod progress;
pub mod report;
pub mod runner;
pub mod summary;
pub mod sweep;

pub use runner::{plan, run_batch, BatchConfig, BatchOutcome};
pub use summary::{summarize, wilson, Summary};
pub use sweep::{Shard, Sweep, TrialId, Weights};
