//! `sim tools ...` as library functions with clap argument structs, to mount in src/main.rs:
//!
//! ```ignore
//! #[derive(Subcommand)] enum Commands { Tools(graspsim::tools::cli::ToolsArgs), ... }
//! Commands::Tools(a) => graspsim::tools::cli::run(&a)?,
//! ```
use std::path::PathBuf;

use clap::{Args, Subcommand};

use super::import::{import, write, ImportOptions};
use super::mesh::decompose::DecomposeOptions;
use super::mesh::frame::Orient;
use super::mesh::Unit;
use super::{catalog, tools_dir, write_all, Split, ToolInfo, ToolKind};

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
    /// Add your own instrument from a mesh (STL or OBJ): convex decomposition, mass
    /// properties from the mesh, a grasp hint, and a physics check that the UR5 + 2F-85 can
    /// lift it. It joins the catalogue (models/tools/imported/NAME.json) for --tool, clutter
    /// (--split imported), datasets and trials.
    #[command(after_help = "Examples:\n  sim tools import models/tools/examples/ring_elevator.stl --name my_elevator\n  sim tools import scan.obj --name kelly_clamp --type hemostat --unit m\nThen: sim run --tool my_elevator --grasp oracle; sim run --scene clutter --split imported")]
    Import {
        /// The mesh: .stl (binary or ASCII) or .obj; one closed surface gives exact mass properties.
        file: PathBuf,
        /// Catalogue name of the new tool (lower-case letters, digits, '_').
        #[arg(long)]
        name: String,
        /// Instrument type recorded in results (scalpel, thumb_forceps, ..., probe, other).
        #[arg(long = "type", default_value = "other", value_parser = parse_kind)]
        kind: ToolKind,
        /// Pool the tool joins. `imported` (default) leaves every seeded scene and dataset of
        /// the built-in seen/unseen splits as they were; seen or unseen changes them.
        #[arg(long, value_enum, default_value = "imported")]
        split: Split,
        /// Density, kg/m^3 (stainless steel: 7900).
        #[arg(long, default_value_t = super::STEEL_DENSITY)]
        density: f64,
        /// Length unit of the file.
        #[arg(long, value_enum, default_value = "mm")]
        unit: Unit,
        /// Keep the file's axes (z up) instead of turning the mesh onto its principal axes.
        #[arg(long)]
        keep_frame: bool,
        /// Voxels along the longest side for the convex decomposition.
        #[arg(long, default_value_t = DecomposeOptions::default().resolution)]
        resolution: u32,
        /// Most convex hulls to keep.
        #[arg(long, default_value_t = DecomposeOptions::default().max_hulls)]
        max_hulls: u32,
        /// Write into this directory instead of models/tools/imported/ (the catalogue reads
        /// only the latter); implies --no-check.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Skip the physics check.
        #[arg(long)]
        no_check: bool,
    },
}

fn parse_kind(s: &str) -> Result<ToolKind, String> {
    ToolKind::parse(s).ok_or_else(|| {
        let all: Vec<&str> = ToolKind::ALL.iter().map(|k| k.as_str()).chain(["other"]).collect();
        format!("unknown type '{s}' (known: {})", all.join(", "))
    })
}

#[derive(Debug, thiserror::Error)]
pub enum ToolsError {
    #[error("{0}")]
    Io(String),
    #[error(transparent)]
    Import(#[from] super::import::ImportError),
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
        ToolsCmd::Import { file, name, kind, split, density, unit, keep_frame, resolution, max_hulls, out, .. } => {
            let opts = ImportOptions {
                file: file.clone(),
                name: name.clone(),
                kind: *kind,
                split: *split,
                density_kg_m3: *density,
                unit: *unit,
                orient: if *keep_frame { Orient::Keep } else { Orient::Principal },
                decompose: DecomposeOptions { resolution: *resolution, max_hulls: *max_hulls, ..Default::default() },
            };
            // The physics check (`--no-check` skips it) drives the robot, so it runs a layer up,
            // in src/cli/tools.rs, after this has written the record.
            run_import(&opts, out.as_deref())
        }
    }
}

fn run_import(opts: &ImportOptions, out: Option<&std::path::Path>) -> Result<(), ToolsError> {
    let imported = import(opts)?;
    let dir = out.map(PathBuf::from).unwrap_or_else(super::imported::imported_dir);
    let written = write(&imported, &dir)?;
    let rec = &imported.record;
    let tool = rec.tool();
    let info = tool.info();
    println!(
        "{}: {} triangles{} -> {} convex pieces ({} boxes, {} meshes); {:.1} x {:.1} x {:.2} mm, {:.1} g ({} kg/m^3)",
        rec.name,
        rec.source.triangles,
        if rec.source.closed { ", closed".to_string() } else { format!(", {} open edges: mass from the hulls", imported.open_edges) },
        rec.boxes.len() + rec.hulls.len(),
        rec.boxes.len(),
        rec.hulls.len(),
        info.length_mm,
        info.width_mm,
        info.thickness_mm,
        rec.inertial.mass_kg * 1000.0,
        rec.density_kg_m3
    );
    let volumes = if rec.source.closed {
        format!(
            "volume {:.1} mm^3 (hulls together {:.1}, {:+.1} %)",
            imported.mesh_volume_mm3,
            imported.hull_volume_mm3,
            100.0 * (imported.hull_volume_mm3 / imported.mesh_volume_mm3 - 1.0)
        )
    } else {
        format!("volume of the hulls {:.1} mm^3 (an open mesh has no volume of its own)", imported.hull_volume_mm3)
    };
    println!(
        "  {volumes}; grasp hint at ({:.1}, {:.1}) mm, {:.1} mm across",
        rec.grasp_hint.pos_mm[0],
        rec.grasp_hint.pos_mm[1],
        rec.grasp_hint.width_mm
    );
    if !rec.source.closed {
        println!(
            "  warning: the mesh is not one closed surface; the decomposition fills it from its surface and may miss \
             parts of its inside: close the mesh first for exact mass and hulls"
        );
    }
    for p in &written {
        println!("  wrote {}", p.display());
    }
    Ok(())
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
    let count = |sp: Split| infos.iter().filter(|i| i.split == sp).count();
    let mut line = format!("{} tools ({} seen, {} unseen", infos.len(), count(Split::Seen), count(Split::Unseen));
    for extra in [Split::Graded, Split::Imported] {
        if count(extra) > 0 {
            line.push_str(&format!(", {} {extra}", count(extra)));
        }
    }
    s.push_str(&format!("{line})\n"));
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
