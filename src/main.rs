use std::process::ExitCode;

use clap::{Parser, Subcommand};
use graspsim::cli;

#[derive(Parser)]
#[command(name = "sim", version, about = "MuJoCo-native closed-loop robotic grasp simulator")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Render what a camera sees: depth (16-bit mm), a depth preview, RGB and camera.json.
    Render(cli::render::RenderArgs),
    /// List a scene's bodies, joints, actuators and cameras.
    Info(cli::info::InfoArgs),
    /// The surgical-tool library: list or regenerate it.
    Tools(graspsim::tools::cli::ToolsArgs),
    /// Build, settle, save or load a generated scene.
    Scene(graspsim::scenes::cli::SceneArgs),
    /// Pictures of a scene from all its cameras (overview, top, oblique, wrist).
    Views(graspsim::scenes::cli::RenderArgs),
    /// Run one closed-loop grasp trial.
    Run(cli::run::RunArgs),
    /// Headless batch trials in parallel, appended to a resumable JSONL file, with a summary.
    Batch(cli::batch::BatchArgs),
    /// Summarise batch results: success with Wilson 95% intervals, CSV, markdown, PNG chart.
    Report(cli::batch::ReportArgs),
    /// Combine the shards of a batch sweep into one results file.
    Merge(cli::batch::MergeArgs),
    /// Run a benchmark suite (benchmarks/NAME.json) on its test seeds, one results file per scenario, and report.
    Benchmark(cli::benchmark::BenchmarkArgs),
    /// Regenerate the `<!-- table: … -->` blocks of the README and docs from committed results.
    Tables(cli::benchmark::TablesArgs),
    /// Measure physics and rendering speed.
    Bench(cli::bench::BenchArgs),
    /// The grasp networks: parameters and MACs, a forward pass, PyTorch weight import.
    Nets(graspsim::nets::cli::NetsArgs),
    /// Render a labelled grasp dataset (Cornell layout) from generated scenes.
    Dataset(cli::dataset::DatasetArgs),
    /// Train a grasp network on grasp datasets (checkpointed, resumable).
    Train(cli::train::TrainArgs),
    /// Rectangle-metric (IoU) accuracy of a network's weights on a dataset.
    Eval(cli::eval::EvalArgs),
}

fn main() -> ExitCode {
    graspsim::os::signals::file_size_limit_is_an_error();
    if let Some(w) = graspsim::assets::other_checkout_warning() {
        eprintln!("{w}");
    }
    let result = match Cli::parse().cmd {
        Cmd::Render(args) => cli::render::run(&args),
        Cmd::Info(args) => cli::info::run(&args),
        Cmd::Bench(args) => cli::bench::run(&args),
        Cmd::Run(args) => cli::run::run(args),
        Cmd::Dataset(args) => cli::dataset::run(&args),
        Cmd::Train(args) => cli::train::run(&args),
        Cmd::Eval(args) => cli::eval::run(&args),
        Cmd::Batch(args) => cli::batch::run_batch(&args),
        Cmd::Report(args) => cli::batch::run_report(&args),
        Cmd::Merge(args) => cli::batch::run_merge(&args),
        Cmd::Benchmark(args) => cli::benchmark::run_benchmark(&args),
        Cmd::Tables(args) => cli::benchmark::run_tables(&args),
        Cmd::Nets(args) => graspsim::nets::cli::run(&args).map_err(Into::into),
        Cmd::Tools(args) => graspsim::tools::cli::run(&args).map_err(Into::into),
        Cmd::Scene(args) => graspsim::scenes::cli::run_scene(&args).map(|s| print!("{s}")).map_err(Into::into),
        Cmd::Views(args) => graspsim::scenes::cli::run_render(&args)
            .map(|v| v.iter().for_each(|p| println!("wrote {}", p.display())))
            .map_err(Into::into),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
