//! `sim tools`: the library's own subcommands (src/tools/cli.rs), then, after an import, the
//! physics check that the UR5 + 2F-85 can lift the new tool.
use crate::tools::cli::{ToolsArgs, ToolsCmd, ToolsError};
use crate::trial::graspable::{find_grasp, SHIFTS_MM, TURNS_RAD};

pub fn run(args: &ToolsArgs) -> Result<(), ToolsError> {
    crate::tools::cli::run(args)?;
    let ToolsCmd::Import { name, out: None, no_check: false, .. } = &args.cmd else { return Ok(()) };
    crate::tools::imported::reload();
    let tool = crate::tools::find(name).ok_or_else(|| ToolsError::Io(format!("{name}: written but not in the catalogue")))?;
    match find_grasp(&tool, 1) {
        Ok(Some(f)) => println!(
            "  graspable: the UR5 + 2F-85 lifted it 10 cm and held it 2 s ({:+.0} mm along, {:+.1} rad from the hint)",
            f.shift_mm, f.turn_rad
        ),
        Ok(None) => println!(
            "  warning: no scripted grasp near the hint lifted it ({} poses tried); trials may fail on it",
            SHIFTS_MM.len() * TURNS_RAD.len()
        ),
        Err(e) => return Err(ToolsError::Io(format!("{name}: the tool does not simulate: {e}"))),
    }
    Ok(())
}
