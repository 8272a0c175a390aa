//! Physics and rendering speed of the simulation core: `cargo bench --bench core`.
fn main() {
    for scene in ["empty", "bar"] {
        match graspsim::bench::core(scene, 20_000, 300, 200, &graspsim::sensor::SensorSpec::resolve(graspsim::sensor::DEFAULT_SENSOR).unwrap()) {
            Ok(r) => println!(
                "{:<6} {:>8.0} steps/s ({:.1}x real time)  {:.2} ms per 300x300 depth+RGB frame",
                r.scene, r.physics_steps_per_s, r.real_time_factor, r.ms_per_depth_rgb_frame
            ),
            Err(e) => eprintln!("{scene}: {e}"),
        }
    }
}
