//! `sim nets [--json]`.

use burn::tensor::Device;

use super::registry;
use super::NetError;

/// Prints every registered net with its parameter count and MACs at 300×300.
pub fn list(json: bool) -> Result<(), NetError> {
    let device = Device::flex();
    let rows: Vec<registry::NetInfo> =
        registry::names().into_iter().map(|n| registry::info(n, &device)).collect::<Result<_, _>>()?;
    if json {
        println!("{}", serde_json::to_string_pretty(&rows).expect("NetInfo serialises"));
    } else {
        println!("{:<16} {:>10} {:>14}", "name", "params", "macs@300");
        for r in &rows {
            let mark = if r.name == registry::DEFAULT_NET { " (default)" } else { "" };
            println!("{:<16} {:>10} {:>14}{}", r.name, r.params, r.macs, mark);
        }
    }
    Ok(())
}

/// Arguments of `sim nets`.
#[derive(Debug, clap::Args)]
pub struct NetsArgs {
    /// Print a JSON list of {name, params, macs}.
    #[arg(long)]
    pub json: bool,
}

/// Entry point for the `nets` subcommand.
pub fn run(args: &NetsArgs) -> Result<(), NetError> {
    list(args.json)
}
