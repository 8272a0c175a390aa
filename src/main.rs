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
    /// Run one closed-loop grasp trial.
    Run(cli::run::RunArgs),
    /// Measure physics and rendering speed.
    Bench(cli::bench::BenchArgs),
}

fn main() -> ExitCode {
    let result = match Cli::parse().cmd {
        Cmd::Render(args) => cli::render::run(&args),
        Cmd::Info(args) => cli::info::run(&args),
        Cmd::Bench(args) => cli::bench::run(&args),
        Cmd::Run(args) => cli::run::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
