use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(name = "sim", about = "MuJoCo-native closed-loop robotic grasp simulator")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// List the grasp networks with parameter counts and MACs at 300x300.
    Nets(graspsim::nets::cli::NetsArgs),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.cmd {
        Cmd::Nets(args) => graspsim::nets::cli::run(&args).map_err(|e| e.to_string()),
    };
    if let Err(e) = result {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}
