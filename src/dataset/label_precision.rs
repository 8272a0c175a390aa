//! `sim labels`: how many of a dataset's labels hold when the physics label checker executes
//! them (issue 19's "label precision"). Each scene is generated and settled as `sim dataset`
//! makes it; the home view's labels are made as the dataset's are (the oracle's maps sampled, or
//! with `verified` the scene's verified grasps projected into the view), placed in the world on
//! exact depth from the label as written, and each of the best few is tried by the 2F-85 alone
//! on its gantry in that same pile, with seeds of its own.
use rayon::prelude::*;
use serde::Serialize;

use super::generate::{sample_rects, scene_seed, SIDE};
use crate::grasp::maps::GraspCandidate;
use crate::grasp::oracle::{GroundTruth, Oracle};
use super::verify::{place, project, verify_scene, VerifyConfig};
use crate::grasp::placement::{DepthNoise, DepthView};
use crate::grasp::world_grasp::WorldGrasp;
use crate::robot::arm::Arm;
use crate::scenes::cli::SceneSource;
use crate::scenes::World;
use crate::sensor::SensorSpec;
use crate::tools::Split;
use crate::trial::label_check::{check, CheckConfig};
use crate::trial::sensing::WristSensing;

#[derive(Debug, Clone)]
pub struct PrecisionSpec {
    pub scene: String,
    pub split: Split,
    pub objects: Option<usize>,
    /// Scene k uses seed `seed + k`, as `sim dataset`.
    pub seed: u64,
    pub scenes: usize,
    /// The best labels of each home view that are checked.
    pub per_image: usize,
    pub check: CheckConfig,
    pub jobs: usize,
    /// Check verified labels (`sim dataset --verify`) made with these settings, not the oracle's.
    pub verified: Option<VerifyConfig>,
}

/// One checked label.
#[derive(Debug, Clone, Serialize)]
pub struct CheckedLabel {
    pub scene_seed: u64,
    /// Its rank among the view's labels (0: the oracle's best).
    pub rank: usize,
    /// The tool instance under the label's centre.
    pub tool: String,
    pub pixel: GraspCandidate,
    /// Where it was tried (None: the placement finds no room for the pads; it counts as not
    /// holding).
    pub grasp: Option<WorldGrasp>,
    pub held: Vec<bool>,
    pub outcomes: Vec<crate::trial::label_check::TryOutcome>,
    pub quality: f64,
}

/// What a scene gave: its checked labels, or why it gave none.
#[derive(Debug, Clone, Serialize)]
pub struct SceneLabels {
    pub scene_seed: u64,
    pub labels: Vec<CheckedLabel>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// Check the scenes, `jobs` at a time; the result is in scene order whatever `jobs` is.
pub fn run(spec: &PrecisionSpec, progress: &(dyn Fn() + Sync)) -> Result<Vec<SceneLabels>, String> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(spec.jobs.max(1)).build().map_err(|e| e.to_string())?;
    Ok(pool.install(|| {
        (0..spec.scenes)
            .into_par_iter()
            .map(|k| {
                let seed = scene_seed(spec.seed, k);
                let out = match check_scene(spec, seed) {
                    Ok(labels) => SceneLabels { scene_seed: seed, labels, error: None },
                    Err(e) => SceneLabels { scene_seed: seed, labels: Vec::new(), error: Some(e) },
                };
                progress();
                out
            })
            .collect()
    }))
}

fn check_scene(spec: &PrecisionSpec, seed: u64) -> Result<Vec<CheckedLabel>, String> {
    let src = SceneSource { scene: spec.scene.clone(), seed, objects: spec.objects, split: Some(spec.split), ..Default::default() };
    let mut world = World::open(&src).map_err(|e| e.to_string())?;
    // Labels come from exact geometry whatever sensor renders a dataset's images.
    let ideal = SensorSpec::resolve("ideal")?;
    let mut camera = WristSensing::new(&world, &ideal, SIDE, seed).map_err(|e| e.to_string())?;
    let capture = camera.capture(&mut world, true, true).map_err(|e| e.to_string())?;
    let exact = &capture.exact;
    let labels = capture.labels.as_deref().expect("labels were asked for");
    let cands = match &spec.verified {
        None => {
            let coms = world.coms();
            let maps = Oracle.maps(exact, &GroundTruth { exact, labels, com: &coms });
            // An oracle label grasps the tool under its centre.
            sample_rects(&maps).1.into_iter().map(|g| (g, labels[g.row * SIDE + g.col])).collect::<Vec<_>>()
        }
        Some(cfg) => {
            let (grasps, _) = verify_scene(&world, exact, labels, cfg, seed)?;
            // A verified one, the tool it was verified on (its centre, rounded, may fall a pixel
            // off a thin shaft).
            project(&grasps, exact, labels).iter().map(|l| (l.rect.pixel_grasp(SIDE), l.target as i32)).collect()
        }
    };
    let hand = world.with_arm(&Arm::Hand).map_err(|e| e.to_string())?;
    let noise = DepthNoise::of(&ideal);
    let mut out = Vec::new();
    for (rank, (g, target)) in cands.into_iter().take(spec.per_image).enumerate() {
        let grasp = place(&DepthView::exact(exact), &g, &noise);
        let (held, outcomes) = match (&grasp, usize::try_from(target)) {
            (Some(wg), Ok(t)) => {
                let v = check(&hand, wg, t, seed.wrapping_mul(1000).wrapping_add(rank as u64), &spec.check).map_err(|e| e.to_string())?;
                (v.held, v.outcomes)
            }
            _ => (vec![false; spec.check.tries], Vec::new()),
        };
        let quality = held.iter().filter(|&&h| h).count() as f64 / held.len().max(1) as f64;
        let tool = usize::try_from(target).ok().map_or(String::new(), |t| world.objects[t].name.clone());
        out.push(CheckedLabel { scene_seed: seed, rank, tool, pixel: g, grasp, held, outcomes, quality });
    }
    Ok(out)
}

/// Shares over every checked label: first tries that held (the label as labelled), all tries
/// that held, and labels with a quality of at least one half.
#[derive(Debug, Clone, Serialize)]
pub struct PrecisionSummary {
    pub scenes: usize,
    pub scenes_failed: usize,
    pub labels: usize,
    pub as_labelled: f64,
    pub tries_held: f64,
    pub quality_at_least_half: f64,
    /// Of the best label of each scene.
    pub best_as_labelled: f64,
}

pub fn summarize(scenes: &[SceneLabels]) -> PrecisionSummary {
    let all: Vec<&CheckedLabel> = scenes.iter().flat_map(|s| &s.labels).collect();
    let share = |n: usize, d: usize| if d == 0 { 0.0 } else { n as f64 / d as f64 };
    let tries: usize = all.iter().map(|l| l.held.len()).sum();
    let held: usize = all.iter().map(|l| l.held.iter().filter(|&&h| h).count()).sum();
    let best: Vec<&&CheckedLabel> = all.iter().filter(|l| l.rank == 0).collect();
    PrecisionSummary {
        scenes: scenes.len(),
        scenes_failed: scenes.iter().filter(|s| s.error.is_some()).count(),
        labels: all.len(),
        as_labelled: share(all.iter().filter(|l| l.held.first() == Some(&true)).count(), all.len()),
        tries_held: share(held, tries),
        quality_at_least_half: share(all.iter().filter(|l| l.quality >= 0.5).count(), all.len()),
        best_as_labelled: share(best.iter().filter(|l| l.held.first() == Some(&true)).count(), best.len()),
    }
}
