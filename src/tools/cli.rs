//! `sim tools ...` as library functions with clap argument structs, to mount in src/main.rs:
//!
//! ```ignore
//! #[derive(Subcommand)] enum Commands { Tools(graspsim::tools::cli::ToolsArgs), ... }
//! Commands::Tools(a) => graspsim::tools::cli::run(&a)?,
//! ```
use std::path::PathBuf;

use clap::{Args, Subcommand};

use super::{catalog, tools_dir, write_all, Split, ToolInfo};

#[derive(Debug, Args, Clone)]
pub struct ToolsArgs {
    #[command(subcommand)]
    pub cmd: ToolsCmd,
}

#[derive(Debug, Subcommand, Clone)]
pub enum ToolsCmd {
    /// Print the tool library: name, type, split, length, thickness, mass.
    List {
        /// Print a JSON list of objects instead of a table.
        #[arg(long)]
        json: bool,
        /// Only tools of this split.
        #[arg(long, value_enum)]
        split: Option<Split>,
    },
    /// Regenerate models/tools/*.xml and index.json (byte-identical for the fixed catalogue).
    Generate {
        /// Write into this directory instead of models/tools/.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Write nothing; fail if the committed files differ from what would be generated.
        #[arg(long)]
        check: bool,
    },
}

#[derive(Debug, thiserror::Error)]
pub enum ToolsError {
    #[error("{0}")]
    Io(String),
    #[error("models/tools is out of date ({0}); run `sim tools generate`")]
    Stale(String),
}

/// Run a `sim tools` subcommand, printing to stdout.
pub fn run(args: &ToolsArgs) -> Result<(), ToolsError> {
    match &args.cmd {
        ToolsCmd::List { json, split } => {
            print!("{}", list(*json, *split));
            Ok(())
        }
        ToolsCmd::Generate { out, check } => {
            if *check {
                let stale = check_generated();
                if stale.is_empty() {
                    println!("models/tools is up to date ({} files)", super::generated_files().len());
                    Ok(())
                } else {
                    Err(ToolsError::Stale(stale.join(", ")))
                }
            } else {
                let dir = out.clone().unwrap_or_else(tools_dir);
                let written = write_all(&dir).map_err(|e| ToolsError::Io(format!("{}: {e}", dir.display())))?;
                println!("wrote {} files to {}", written.len(), dir.display());
                Ok(())
            }
        }
    }
}

/// The library listing: a table, or (json) a JSON list of index entries.
pub fn list(json: bool, split: Option<Split>) -> String {
    let infos: Vec<ToolInfo> =
        catalog().iter().filter(|t| split.is_none_or(|s| t.split == s)).map(|t| t.info()).collect();
    if json {
        let mut s = serde_json::to_string_pretty(&infos).expect("index serialises");
        s.push('\n');
        return s;
    }
    let mut s = format!(
        "{:<24} {:<20} {:<7} {:>10} {:>8} {:>13} {:>8}  {}\n",
        "name", "type", "split", "length_mm", "width_mm", "thickness_mm", "mass_g", "style"
    );
    for i in &infos {
        s.push_str(&format!(
            "{:<24} {:<20} {:<7} {:>10.1} {:>8.1} {:>13.2} {:>8.1}  {}\n",
            i.name,
            i.kind.as_str(),
            i.split.as_str(),
            i.length_mm,
            i.width_mm,
            i.thickness_mm,
            i.mass_kg * 1000.0,
            i.style
        ));
    }
    let seen = infos.iter().filter(|i| i.split == Split::Seen).count();
    s.push_str(&format!("{} tools ({} seen, {} unseen)\n", infos.len(), seen, infos.len() - seen));
    s
}

/// Names of committed files under models/tools/ that differ from (or are missing against)
/// what the generator produces now.
pub fn check_generated() -> Vec<String> {
    let dir = tools_dir();
    super::generated_files()
        .into_iter()
        .filter(|(name, text)| std::fs::read_to_string(dir.join(name)).map_or(true, |t| t != *text))
        .map(|(name, _)| name)
        .collect()
}
