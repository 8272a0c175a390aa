//! The `sim` command line: its subcommands, their `--help` examples, and the dispatch to the
//! library functions that do the work. `main` only parses and prints the error.
use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

use super::CliResult;

#[derive(Parser)]
#[command(name = "sim", about = "MuJoCo-native closed-loop robotic grasp simulator")]
pub struct Cli {
    #[command(subcommand)]
    pub cmd: Cmd,
}

#[derive(Subcommand)]
pub enum Cmd {
    /// Render what a camera sees: depth (16-bit mm), a depth preview, RGB and camera.json.
    #[command(after_help = examples::RENDER)]
    Render(super::render::RenderArgs),
    /// List a scene's bodies, joints, actuators and cameras.
    #[command(after_help = examples::INFO)]
    Info(super::info::InfoArgs),
    /// The surgical-tool library: list or regenerate it.
    #[command(after_help = examples::TOOLS)]
    Tools(crate::tools::cli::ToolsArgs),
    /// Build, settle, save or load a generated scene.
    #[command(after_help = examples::SCENE)]
    Scene(crate::scenes::cli::SceneArgs),
    /// Pictures of a scene from all its cameras (overview, top, oblique, wrist).
    #[command(after_help = examples::VIEWS)]
    Views(crate::scenes::cli::RenderArgs),
    /// Run one closed-loop grasp trial.
    #[command(after_help = examples::RUN)]
    Run(super::run::RunArgs),
    /// Headless batch trials in parallel, appended to a resumable JSONL file, with a summary.
    #[command(after_help = examples::BATCH)]
    Batch(super::batch::BatchArgs),
    /// Summarise batch results: success with Wilson 95% intervals, CSV, markdown, PNG chart.
    #[command(after_help = examples::REPORT)]
    Report(super::batch::ReportArgs),
    /// Combine the shards of a batch sweep into one results file.
    #[command(after_help = examples::MERGE)]
    Merge(super::batch::MergeArgs),
    /// Run a benchmark suite (benchmarks/NAME.json) on its test seeds, one results file per scenario, and report.
    #[command(after_help = examples::BENCHMARK)]
    Benchmark(super::benchmark::BenchmarkArgs),
    /// Regenerate the `<!-- table: … -->` blocks of the README and docs from committed results.
    #[command(after_help = examples::TABLES)]
    Tables(super::benchmark::TablesArgs),
    /// Measure physics and rendering speed.
    #[command(after_help = examples::BENCH)]
    Bench(super::bench::BenchArgs),
    /// The grasp networks: parameters and MACs, a forward pass, PyTorch weight import.
    #[command(after_help = examples::NETS)]
    Nets(crate::nets::cli::NetsArgs),
    /// Render a labelled grasp dataset (Cornell layout) from generated scenes.
    #[command(after_help = examples::DATASET)]
    Dataset(super::dataset::DatasetArgs),
    /// Train a grasp network on grasp datasets (checkpointed, resumable).
    #[command(after_help = examples::TRAIN)]
    Train(super::train::TrainArgs),
    /// Rectangle-metric (IoU) accuracy of a network's weights on a dataset.
    #[command(after_help = examples::EVAL)]
    Eval(super::eval::EvalArgs),
    /// Execute the oracle's dataset labels with the 2F-85 alone (the physics label checker): how many hold.
    #[command(after_help = examples::LABELS)]
    Labels(super::labels::LabelsArgs),
}

/// Every subcommand's examples, as `--help` prints them after the options. Each line that
/// starts with `sim ` parses (a unit test checks), so they cannot drift from the flags.
mod examples {
    pub const RENDER: &str = "Examples:
  sim render --scene clutter --seed 3 --out out/render
  sim render --scene single --tool scalpel_s01 --sensor ideal --out out/exact";
    pub const INFO: &str = "Examples:
  sim info --list
  sim info --scene bar";
    pub const TOOLS: &str = "Examples:
  sim tools list --split unseen
  sim tools list --json
  sim tools generate --check
  sim tools import models/tools/examples/ring_elevator.stl --name my_elevator";
    pub const SCENE: &str = "Examples:
  sim scene --scene clutter --objects 12 --seed 7 --save out/pile.json
  sim scene --load out/pile.json --json
  sim scene --scene bin --xml out/bin.xml";
    pub const VIEWS: &str = "Examples:
  sim views --scene clutter --seed 3
  sim views --scene bin --camera overview --width 1280 --height 960 --out out/views";
    pub const LABELS: &str = "Examples:
  sim labels --scene single --split unseen --scenes 20 --jobs 2
  sim labels --scene clutter --objects 6 --seed 1000000 --scenes 10 --per-image 10 --out out/labels.jsonl";
    pub const RUN: &str = "Examples:
  sim run --scene clutter
  sim run --scene single --split unseen --seed 42 --grasp hggcnn-s --json
  sim run --scene single --tool scalpel_s01 --grasp ggcnn --sensor ideal --frames out/frames
  sim run --scene clutter --grasp hggcnn-s --height colour-seg --randomise
  sim run --scene single --seed 7 --grasp hggcnn-s --video out/trial.gif
  sim run --scene single --seed 7 --grasp onnx:my-ggcnn.onnx
  sim run --scene clutter --grasp hggcnn-s --robot panda";
    pub const BATCH: &str = "Examples:
  sim batch --scene single --split unseen --trials 100 --grasp oracle,hggcnn-s --jobs 2 --out results/unseen.jsonl
  sim batch --scene clutter --objects 6 --trials 10 --grasp ggcnn --move-object --out results/moved.jsonl
  sim batch --scene single --trials 200 --grasp ggcnn2 --shard 1/4 --out results/shard1.jsonl
  sim batch --scene clutter --trials 10 --grasp hggcnn-s --video-failures out/failures --out results/clutter.jsonl
  sim batch --scene single --split unseen --trials 50 --grasp hggcnn-s --robot my_arm.urdf --out results/my_arm.jsonl";
    pub const REPORT: &str = "Examples:
  sim report results/unseen.jsonl
  sim report results/a.jsonl results/b.jsonl --out results/both";
    pub const MERGE: &str = "Examples:
  sim merge results/shard1.jsonl results/shard2.jsonl --out results/all.jsonl";
    pub const BENCHMARK: &str = "Examples:
  sim benchmark --grasp oracle,hggcnn-s,ggcnn,ggcnn2 --jobs 2 --out results/standard
  sim benchmark --scenario clutter-12 --grasp hggcnn-s --out results/standard
  sim benchmark --dev --max-trials 20 --grasp ggcnn --out results/dev";
    pub const TABLES: &str = "Examples:
  sim tables
  sim tables --check README.md";
    pub const BENCH: &str = "Examples:
  sim bench
  sim bench --scene clutter --frames 100 --sensor d435 --json";
    pub const NETS: &str = "Examples:
  sim nets
  sim nets --run hggcnn-s --weights weights/hggcnn-s.bpk
  sim nets --import ggcnn_epoch_23.pt --net ggcnn --out weights/ggcnn-cornell.bpk
  sim nets --export hggcnn-s --out out/hggcnn-s.onnx";
    pub const DATASET: &str = "Examples:
  sim dataset --scene single --count 500 --seed 1000000 --out data/single-seen
  sim dataset --scene clutter --split unseen --count 100 --seed 2000000 --rgb --out data/clutter-unseen
  sim dataset --scene clutter --count 40 --seed 3000000 --verify --format jacquard --out data/clutter-verified";
    pub const TRAIN: &str = "Examples:
  sim train --net hggcnn-s --data data/single-seen --epochs 10 --out weights/hggcnn-s.bpk
  sim train --net ggcnn --input rgb --data data/single-seen --data data/clutter-seen --out out/ggcnn-rgb.bpk";
    pub const EVAL: &str = "Examples:
  sim eval --net hggcnn-s --weights weights/hggcnn-s.bpk --data data/single-unseen
  sim eval --net ggcnn --weights weights/ggcnn.bpk --data cornell --split object --json";
}

/// The version line: the crate's, and the MuJoCo library and Burn it runs on.
pub fn version() -> String {
    format!(
        "{} (MuJoCo {}, Burn {})",
        env!("CARGO_PKG_VERSION"),
        crate::mujoco::version(),
        env!("GRASPSIM_BURN_VERSION")
    )
}

/// The clap command, with the version that is only known at run time.
pub fn command() -> clap::Command {
    // clap keeps a borrowed version string for the command's lifetime; there is one per process.
    let version: &'static str = Box::leak(version().into_boxed_str());
    Cli::command().version(version)
}

/// Parse the process arguments; `--help`, `--version` and usage errors exit here as clap does.
pub fn parse() -> Cli {
    let matches = command().get_matches();
    Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit())
}

/// Run one parsed subcommand.
pub fn dispatch(cmd: Cmd) -> CliResult {
    match cmd {
        Cmd::Render(args) => super::render::run(&args),
        Cmd::Info(args) => super::info::run(&args),
        Cmd::Bench(args) => super::bench::run(&args),
        Cmd::Run(args) => super::run::run(args),
        Cmd::Dataset(args) => super::dataset::run(&args),
        Cmd::Train(args) => super::train::run(&args),
        Cmd::Eval(args) => super::eval::run(&args),
        Cmd::Labels(args) => super::labels::run_labels(&args),
        Cmd::Batch(args) => super::batch::run_batch(&args),
        Cmd::Report(args) => super::batch::run_report(&args),
        Cmd::Merge(args) => super::batch::run_merge(&args),
        Cmd::Benchmark(args) => super::benchmark::run_benchmark(&args),
        Cmd::Tables(args) => super::benchmark::run_tables(&args),
        Cmd::Nets(args) => crate::nets::cli::run(&args).map_err(Into::into),
        Cmd::Tools(args) => super::tools::run(&args).map_err(Into::into),
        Cmd::Scene(args) => crate::scenes::cli::run_scene(&args).map(|s| print!("{s}")).map_err(Into::into),
        Cmd::Views(args) => crate::scenes::cli::run_render(&args)
            .map(|v| v.iter().for_each(|p| println!("wrote {}", p.display())))
            .map_err(Into::into),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_subcommand_has_examples_that_parse() {
        let cmd = command();
        for sub in cmd.get_subcommands() {
            let help = sub.get_after_help().map(|h| h.to_string()).unwrap_or_default();
            assert!(help.starts_with("Examples:"), "`sim {}` has no examples", sub.get_name());
            let lines: Vec<&str> = help.lines().map(str::trim).filter(|l| l.starts_with("sim ")).collect();
            assert!(!lines.is_empty(), "`sim {}` lists no example commands", sub.get_name());
            for line in lines {
                assert!(line.starts_with(&format!("sim {} ", sub.get_name())) || line == format!("sim {}", sub.get_name()),
                    "example under `sim {}` runs another subcommand: {line}", sub.get_name());
                if let Err(e) = command().try_get_matches_from(line.split_whitespace()) {
                    panic!("example `{line}` does not parse: {e}");
                }
            }
        }
    }

    #[test]
    fn version_names_mujoco_and_burn() {
        let v = version();
        assert!(v.starts_with(env!("CARGO_PKG_VERSION")), "{v}");
        assert!(v.contains("MuJoCo 2.2"), "{v}");
        assert!(v.contains("Burn 0.22"), "{v}");
    }
}
