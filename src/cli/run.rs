use super::CliResult;
use crate::trial::TrialResult;
pub use crate::trial::request::{make_source, trial, RunArgs};

/// `sim run`. A network without `--weights` runs the shipped `weights/NET.bpk` (as `sim batch`
/// does), unless `--random-weights` asks for seeded random ones.
pub fn run(mut args: RunArgs) -> CliResult {
    if args.weights.is_none() {
        let w = crate::batch::Weights::resolve(&args.grasp, &crate::assets::shipped_weights(), args.random_weights, "--weights FILE")?;
        if let crate::batch::Weights::File(f) = w {
            args.weights = Some(f);
        }
    }
    let args = &args;
    let result = trial(args)?;
    if let Some(path) = &args.save {
        crate::files::write(path, serde_json::to_string_pretty(&result)? + "\n").map_err(|e| format!("{}: {e}", path.display()))?;
    }
    if args.json {
        println!("{}", serde_json::to_string(&result)?);
    } else {
        print_summary(&result);
    }
    Ok(())
}

pub fn print_summary(r: &TrialResult) {
    println!(
        "{} seed {} with {} ({} sensor){}{}: cleared {}/{} in {} attempt(s)",
        r.scene,
        r.seed,
        r.grasp,
        r.sensor,
        if r.open_loop { " (open loop)" } else { "" },
        if r.move_object { " (object moved)" } else { "" },
        r.cleared,
        r.objects,
        r.attempts.len()
    );
    for (i, a) in r.attempts.iter().enumerate() {
        let t = a.step_times;
        println!(
            "  #{i}: {:<24} {:<12} {:>5.2} s sim, {} steps; ms/step render {:.2}, grasp {:.2}, control {:.2}, physics {:.2}  {}",
            a.tool,
            a.reason.map_or("success", |r| r.as_str()),
            a.sim_time_s,
            a.control_steps,
            t.render_ms,
            t.grasp_source_ms,
            t.control_ms,
            t.physics_ms,
            a.detail
        );
    }
    if let Some(why) = &r.stopped {
        println!("  stopped: {why}");
    }
}
