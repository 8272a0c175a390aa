use clap::Args;

use super::CliResult;
use crate::mujoco::{Model, ObjKind};
use crate::assets;

#[derive(Args, Debug)]
pub struct InfoArgs {
    /// Scene name.
    #[arg(long, required_unless_present = "list")]
    pub scene: Option<String>,
    /// List the known scenes instead.
    #[arg(long)]
    pub list: bool,
}

pub fn run(args: &InfoArgs) -> CliResult {
    if args.list {
        for (name, what) in assets::FILE_SCENES {
            println!("{name:<10} {what}");
        }
        return Ok(());
    }
    let name = args.scene.as_deref().unwrap_or_default();
    let model = assets::load_scene(name)?;
    println!("scene {name}: MuJoCo {}, timestep {} s, nq {}, nv {}", crate::mujoco::version(), model.timestep(), model.nq(), model.nv());
    print_names(&model, ObjKind::Body, "bodies");
    print_names(&model, ObjKind::Joint, "joints");
    print_names(&model, ObjKind::Actuator, "actuators");
    print_names(&model, ObjKind::Camera, "cameras");
    print_names(&model, ObjKind::Site, "sites");
    Ok(())
}

fn print_names(model: &Model, kind: ObjKind, label: &str) {
    let names: Vec<String> = model.names(kind).into_iter().filter(|n| !n.is_empty()).collect();
    println!("{label} ({}): {}", names.len(), names.join(", "));
}
