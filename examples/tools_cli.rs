//! A stand-in for `sim` until src/main.rs mounts these subcommands (see TOOLS_CLI.md):
//! `cargo run --release --example tools_cli -- tools list`, `-- scene --scene clutter --seed 1`,
//! `-- render --scene clutter --seed 1 --out out`.
use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(name = "sim")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// The surgical-tool library.
    Tools(graspsim::tools::cli::ToolsArgs),
    /// Build, settle, save or load a generated scene.
    Scene(graspsim::scenes::cli::SceneArgs),
    /// Render a scene's cameras to PNG.
    Render(graspsim::scenes::cli::RenderArgs),
}

fn main() {
    let cli = Cli::parse();
    let res: Result<(), String> = match cli.cmd {
        Cmd::Tools(a) => graspsim::tools::cli::run(&a).map_err(|e| e.to_string()),
        Cmd::Scene(a) => graspsim::scenes::cli::run_scene(&a).map(|s| print!("{s}")).map_err(|e| e.to_string()),
        Cmd::Render(a) => graspsim::scenes::cli::run_render(&a)
            .map(|v| v.iter().for_each(|p| println!("wrote {}", p.display())))
            .map_err(|e| e.to_string()),
    };
    if let Err(e) = res {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}
