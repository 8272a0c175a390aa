//! Physics-verified grasps (issue 19), as the Jacquard dataset made its labels: candidates are
//! sampled densely over every tool of the settled scene (the oracle's chord candidates, none of
//! its analytic tests), placed in the world from a view's exact depth as the trials place
//! grasps, and each is tried by the 2F-85 alone (`label_check`) under seeded perturbations.
//! Those that held often enough are verified: a dataset's labels (`dataset::verify`), and the
//! grasps of the verified oracle (`verified_oracle`).
use std::sync::Mutex;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::grasp::maps::GraspCandidate;
use crate::grasp::oracle::{chord_candidates, GroundTruth};
use crate::grasp::placement::{to_world, to_world_relaxed, DepthNoise, DepthView, Placement};
use crate::grasp::world_grasp::WorldGrasp;
use crate::robot::arm::Arm;
use crate::robot::camera::Frame;
use crate::scenes::World;
use crate::sensor::SensorSpec;
use super::label_check::{check, CheckConfig};

#[derive(Debug, Clone, Copy)]
pub struct VerifyConfig {
    /// Grid step of the candidates over each tool, pixels of the home view.
    pub stride_px: usize,
    /// At most this many candidates per tool (those nearest its centre of mass first).
    pub per_tool: usize,
    /// A candidate becomes a label when at least this share of its tries held.
    pub min_quality: f64,
    pub check: CheckConfig,
}

impl Default for VerifyConfig {
    fn default() -> Self {
        VerifyConfig { stride_px: 6, per_tool: 16, min_quality: 0.6, check: CheckConfig { tries: 3, ..Default::default() } }
    }
}

/// A label the checker held: where it was tried, on which object, how often it held.
#[derive(Debug, Clone)]
pub struct VerifiedGrasp {
    pub grasp: WorldGrasp,
    pub target: usize,
    pub quality: f64,
    /// The candidate that was placed and held, as a dataset labels it.
    pub label: Label,
}

/// A verified candidate as a label: the chord's midpoint on the tool's surface and its length
/// plus the oracle's margin, as an oracle label of the same grasp would be. The placed grasp's
/// centre and opening are the pad fit's, which also spans whatever else lay within the
/// candidate's reach (a second blade, a ring): they say more about the placement than about
/// the tool the image shows, and the pad fit finds them again from the label.
#[derive(Debug, Clone, Copy)]
pub struct Label {
    pub centre: [f64; 3],
    /// Metres.
    pub opening: f64,
}

impl Label {
    /// The candidate `placed` came from (`placed.pixel`) where `exact` reads depth under it;
    /// the placed grasp where it reads none.
    fn of(exact: &Frame, placed: &WorldGrasp) -> Label {
        let cand = &placed.pixel;
        match exact.deproject(cand.col, cand.row) {
            Some(p) => {
                let z = exact.depth_at(cand.col, cand.row) as f64;
                Label { centre: [p.x, p.y, p.z], opening: cand.width_px as f64 * z / exact.intrinsics.fx }
            }
            None => Label { centre: placed.position, opening: placed.opening },
        }
    }
}

/// What verifying cost and gave, summed over scenes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct VerifyStats {
    /// Candidates sampled over the tools.
    pub candidates: usize,
    /// Of those, placed in the world (the rest: no room for the pads, or no depth).
    pub placed: usize,
    /// Of those, held often enough to become labels.
    pub kept: usize,
    /// Tries executed by the checker.
    pub tries: usize,
    /// Candidates whose check the simulator reported unstable (taken as not holding).
    pub unstable: usize,
}

impl VerifyStats {
    pub fn add(&mut self, o: &VerifyStats) {
        self.candidates += o.candidates;
        self.placed += o.placed;
        self.kept += o.kept;
        self.tries += o.tries;
        self.unstable += o.unstable;
    }
}

/// Verifies the candidates of a settled `world` (arm at home) seen in its home view: `exact`
/// depth and per-pixel object `labels`. Candidates are checked in parallel on the current
/// rayon pool; the result does not depend on its size.
pub fn verify_scene(world: &World, exact: &Frame, labels: &[i32], cfg: &VerifyConfig, seed: u64) -> Result<(Vec<VerifiedGrasp>, VerifyStats), String> {
    let cands = candidates(world, exact, labels, cfg, Order::ByTool);
    let placed = place_all(exact, &cands)?;
    let hand = Mutex::new(world.with_arm(&Arm::Hand).map_err(|e| e.to_string())?);
    // A try the simulator reports unstable counts as not holding (and is counted).
    let verdicts: Vec<Option<f64>> = placed
        .par_iter()
        .map_init(
            || hand.lock().expect("hand world lock").try_clone(),
            |own, (i, wg, t)| {
                let w = own.as_ref().ok()?;
                check(w, wg, *t, candidate_seed(seed, *i), &cfg.check).ok().map(|v| v.quality())
            },
        )
        .collect();
    let mut out = Vec::new();
    let unstable = verdicts.iter().filter(|q| q.is_none()).count();
    for ((_, wg, t), q) in placed.iter().zip(verdicts) {
        let q = q.unwrap_or(0.0);
        if q >= cfg.min_quality {
            out.push(VerifiedGrasp { grasp: *wg, target: *t, quality: q, label: Label::of(exact, wg) });
        }
    }
    // Best first: most often held, then nearest the centre of mass.
    out.sort_by(|a, b| b.quality.total_cmp(&a.quality).then(b.grasp.quality.total_cmp(&a.grasp.quality)));
    let stats = VerifyStats {
        candidates: cands.len(),
        placed: placed.len(),
        kept: out.len(),
        tries: placed.len() * cfg.check.tries,
        unstable,
    };
    Ok((out, stats))
}

/// How candidates are listed (and so which seed each gets).
enum Order {
    /// Tool by tool, each tool's nearest its centre of mass first.
    ByTool,
    /// Nearest their tool's centre of mass first, across tools.
    Best,
}

/// The chord candidates over every tool, at most `per_tool` of each (those nearest the tool's
/// centre of mass; stable sorts, so ties keep grid order), with their object indices.
fn candidates(world: &World, exact: &Frame, labels: &[i32], cfg: &VerifyConfig, order: Order) -> Vec<(GraspCandidate, usize)> {
    let coms = world.coms();
    let mut cands = chord_candidates(exact, &GroundTruth { exact, labels, com: &coms }, cfg.stride_px);
    match order {
        Order::ByTool => cands.sort_by(|a, b| a.1.cmp(&b.1).then(b.0.quality.total_cmp(&a.0.quality))),
        Order::Best => cands.sort_by(|a, b| b.0.quality.total_cmp(&a.0.quality)),
    }
    let mut per_tool = vec![0usize; world.objects.len()];
    cands.retain(|(_, t)| {
        let n = &mut per_tool[*t];
        *n += 1;
        *n <= cfg.per_tool
    });
    cands
}

/// The candidates that can be placed from `exact` depth: (index in `cands`, world grasp, object).
fn place_all(exact: &Frame, cands: &[(GraspCandidate, usize)]) -> Result<Vec<(usize, WorldGrasp, usize)>, String> {
    let noise = DepthNoise::of(&SensorSpec::resolve("ideal")?);
    let view = DepthView::exact(exact);
    Ok(cands.iter().enumerate().filter_map(|(i, (g, t))| place(&view, g, &noise).map(|wg| (i, wg, *t))).collect())
}

/// The pad fit, else (in piles, where the pads would land on a neighbour) the relaxed fit the
/// selector falls back to: as the trials place grasps.
pub fn place(view: &DepthView, g: &GraspCandidate, noise: &DepthNoise) -> Option<WorldGrasp> {
    to_world(view, g, Placement::PadFit, noise).or_else(|| to_world_relaxed(view, g, noise))
}

fn candidate_seed(scene_seed: u64, i: usize) -> u64 {
    scene_seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ (i as u64).wrapping_mul(0xbf58_476d_1ce4_e5b9)
}

/// Candidates are checked in rounds of this many (in parallel), so the first to hold is the
/// same whatever the pool's size.
const ROUND: usize = 4;

/// How a search for one verified grasp went.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Search {
    pub candidates: usize,
    pub placed: usize,
    /// Candidates the checker tried before one held (or all of them).
    pub checked: usize,
}

/// The best candidate of the scene that holds: candidates of every tool, those nearest their
/// tool's centre of mass first, placed from `exact` and checked in order (in rounds of
/// `ROUND`) until one holds at least `min_quality` of its tries. None when none does.
pub fn first_held(world: &World, exact: &Frame, labels: &[i32], cfg: &VerifyConfig, seed: u64) -> Result<(Option<VerifiedGrasp>, Search), String> {
    let cands = candidates(world, exact, labels, cfg, Order::Best);
    let placed = place_all(exact, &cands)?;
    let mut search = Search { candidates: cands.len(), placed: placed.len(), checked: 0 };
    if placed.is_empty() {
        return Ok((None, search));
    }
    let hand = Mutex::new(world.with_arm(&Arm::Hand).map_err(|e| e.to_string())?);
    for round in placed.chunks(ROUND) {
        let verdicts: Vec<f64> = round
            .par_iter()
            .map_init(
                || hand.lock().expect("hand world lock").try_clone(),
                |own, (i, wg, t)| {
                    let Ok(w) = own.as_ref() else { return 0.0 };
                    check(w, wg, *t, candidate_seed(seed, *i), &cfg.check).map_or(0.0, |v| v.quality())
                },
            )
            .collect();
        for ((_, wg, t), q) in round.iter().zip(verdicts) {
            search.checked += 1;
            if q >= cfg.min_quality {
                let label = Label::of(exact, wg);
                return Ok((Some(VerifiedGrasp { grasp: *wg, target: *t, quality: q, label }), search));
            }
        }
    }
    Ok((None, search))
}
