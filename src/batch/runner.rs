//! Running a sweep: validate it, skip the trials the results file already holds, run the rest
//! on J workers and append each result as it finishes.
//!
//! Each worker is a one-thread rayon pool: a trial runs start to finish on that pool's single
//! thread (its MuJoCo data, its OSMesa renderer, and Burn's rayon-parallel CPU kernels, which
//! run on the pool they are called from), so a trial is single-threaded and its result depends
//! only on the sweep and its index, never on `--jobs` or scheduling.
use std::collections::HashSet;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use super::jsonl::{self, Appender, LineOut, Record};
use super::progress::Progress;
use super::summary::{summarize, Summary};
use super::sweep::{Shard, Sweep, TrialId, Weights, SWEEP_VERSION};
use crate::trial::request::{trial, RunArgs, TrialOptions};
use crate::tools::Split;
use crate::trial::TrialResult;

/// Everything `sim batch` takes.
#[derive(Debug, Clone)]
pub struct BatchConfig {
    pub scene: String,
    pub trials: usize,
    pub seed: u64,
    pub grasp: Vec<String>,
    pub split: Split,
    pub objects: Option<usize>,
    pub jobs: usize,
    pub open_loop: bool,
    pub move_object: bool,
    pub placement: crate::grasp::placement::Placement,
    pub hand_eye: crate::trial::hand_eye::HandEye,
    /// The networks' test-time views.
    pub views: crate::nets::views::Views,
    pub sensor: crate::sensor::cli::SensorArgs,
    pub height: crate::grasp::colour_seg::HeightSource,
    pub randomise: bool,
    /// The arm (the UR5 unless asked).
    pub robot: crate::robot::arm::Arm,
    pub weights_dir: PathBuf,
    pub random_weights: bool,
    pub shard: Shard,
    pub out: PathBuf,
    /// Draw the progress bar (it is hidden anyway when stderr is not a terminal).
    pub progress: bool,
    /// Wall-clock guard per attempt (see `AttemptConfig::wall_limit_s`); not part of the sweep.
    pub wall_limit_s: f64,
    /// Write a video of each trial that did not fully succeed into this folder, named
    /// `SCENE-SEED-SOURCE.gif`; not part of the sweep.
    pub video_failures: Option<PathBuf>,
}

impl BatchConfig {
    /// A sweep of `trials` trials per source on `scene` from `seed`, one job, writing `out`.
    pub fn new(scene: &str, trials: usize, seed: u64, grasp: &[&str], out: impl Into<PathBuf>) -> BatchConfig {
        BatchConfig {
            scene: scene.into(),
            trials,
            seed,
            grasp: grasp.iter().map(|s| s.to_string()).collect(),
            split: Split::Seen,
            objects: None,
            jobs: 1,
            open_loop: false,
            move_object: false,
            placement: Default::default(),
            hand_eye: Default::default(),
            views: Default::default(),
            sensor: Default::default(),
            height: Default::default(),
            randomise: false,
            robot: Default::default(),
            weights_dir: crate::assets::shipped_weights(),
            random_weights: false,
            shard: Shard::ALL,
            out: out.into(),
            progress: true,
            wall_limit_s: crate::trial::attempt::DEFAULT_WALL_LIMIT_S,
            video_failures: None,
        }
    }
}

/// Validate `cfg` and work out its sweep and each source's weights.
pub fn plan(cfg: &BatchConfig) -> Result<(Sweep, Vec<Weights>), String> {
    if !crate::scenes::cli::is_generated(&cfg.scene) {
        return Err(format!("unknown --scene '{}' for batch (single, clutter, bin or graded)", cfg.scene));
    }
    if cfg.trials == 0 {
        return Err("--trials must be at least 1".into());
    }
    if cfg.jobs == 0 {
        return Err("--jobs must be at least 1".into());
    }
    if !(cfg.wall_limit_s > 0.0) {
        return Err(format!("--wall-limit {} must be a positive number of seconds", cfg.wall_limit_s));
    }
    if cfg.grasp.is_empty() || cfg.grasp.iter().any(|g| g.trim().is_empty()) {
        return Err("--grasp needs one or more sources, comma-separated (oracle or net names)".into());
    }
    for (i, g) in cfg.grasp.iter().enumerate() {
        if cfg.grasp[..i].contains(g) {
            return Err(format!("--grasp lists '{g}' twice"));
        }
    }
    if cfg.objects.is_some() && !crate::scenes::takes_objects(&cfg.scene) {
        return Err("--objects is for --scene clutter or bin".into());
    }
    let weights: Vec<Weights> =
        cfg.grasp.iter().map(|g| Weights::resolve(g, &cfg.weights_dir, cfg.random_weights, "--weights-dir DIR")).collect::<Result<_, _>>()?;
    // Catch bad scene options, arms and weight files now, not once per trial.
    crate::scenes::arm::sections(&cfg.robot).map_err(|e| e.to_string())?;
    let opts = crate::scenes::SceneOptions { objects: cfg.objects, tool: None, split: Some(cfg.split), randomise: cfg.randomise };
    crate::scenes::layout(&cfg.scene, cfg.seed, &opts).map_err(|e| e.to_string())?;
    for (g, w) in cfg.grasp.iter().zip(&weights) {
        crate::trial::request::check_views(g, cfg.views)?;
        if let Weights::File(p) = w {
            crate::trial::request::make_source(g, Some(p), "cpu", cfg.views)?;
        }
    }
    let sweep = Sweep {
        version: SWEEP_VERSION,
        scene: cfg.scene.clone(),
        seed: cfg.seed,
        trials: cfg.trials,
        split: cfg.split,
        objects: cfg.objects,
        grasp: cfg.grasp.clone(),
        weights: weights.iter().map(Weights::identity).collect::<Result<_, _>>()?,
        open_loop: cfg.open_loop,
        move_object: cfg.move_object,
        placement: cfg.placement,
        hand_eye: cfg.hand_eye,
        sensor: cfg.sensor.identity()?,
        height: cfg.height,
        randomise: cfg.randomise,
        robot: cfg.robot.name().to_string(),
        views: cfg.views,
    };
    Ok((sweep, weights))
}

#[derive(Debug)]
pub struct BatchOutcome {
    pub sweep: Sweep,
    /// Trials of this shard found in the file and skipped.
    pub skipped: usize,
    /// Trials run now.
    pub ran: usize,
    /// Line number of a half-written line that was dropped and redone.
    pub half_written: Option<usize>,
    /// Summary of every trial of the sweep in the results file.
    pub summary: Summary,
    pub wall_s: f64,
}

/// Run the trials of `cfg`'s shard that `cfg.out` does not hold yet, appending each result.
pub fn run_batch(cfg: &BatchConfig) -> Result<BatchOutcome, String> {
    let (sweep, weights) = plan(cfg)?;
    // Lock the file before reading it: another process appending to it is refused, not raced.
    let appender = Appender::open(&cfg.out)?;
    let existing = jsonl::read(&cfg.out, Some(&sweep))?;
    if let Some(n) = existing.half_written {
        eprintln!("note: {}:{n}: half-written last line dropped; that trial runs again", cfg.out.display());
    }
    let done: HashSet<usize> = existing.lines.iter().map(|l| l.record.trial).collect();
    let shard_trials = sweep.trials_of(cfg.shard);
    let todo: Vec<TrialId> = shard_trials.iter().filter(|t| !done.contains(&t.index)).cloned().collect();
    let skipped = shard_trials.len() - todo.len();
    appender.cut_to(existing.valid_len)?;

    let progress = Progress::new(shard_trials.len(), skipped, &sweep.grasp, cfg.progress);
    for l in existing.lines.iter().filter(|l| cfg.shard.contains(l.record.trial)) {
        progress.count(&l.record);
    }
    let start = Instant::now();
    let next = AtomicUsize::new(0);
    let abort = AtomicBool::new(false);
    let failure: Mutex<Option<String>> = Mutex::new(None);
    let ran = AtomicUsize::new(0);
    let worker = || -> Result<(), String> {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().map_err(|e| format!("thread pool: {e}"))?;
        pool.install(|| {
            while !abort.load(Ordering::Relaxed) {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(t) = todo.get(i) else { break };
                let line = run_one(&sweep, &weights, t, cfg);
                let record: Record = serde_json::from_str(&line).map_err(|e| format!("internal: {e}"))?;
                appender.append(&line)?;
                ran.fetch_add(1, Ordering::Relaxed);
                progress.finished_one(&record);
            }
            Ok(())
        })
    };
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..cfg.jobs.min(todo.len().max(1)))
            .map(|_| {
                s.spawn(|| {
                    if let Err(e) = worker() {
                        abort.store(true, Ordering::Relaxed);
                        failure.lock().unwrap_or_else(|e| e.into_inner()).get_or_insert(e);
                    }
                })
            })
            .collect();
        for h in handles {
            if h.join().is_err() {
                abort.store(true, Ordering::Relaxed);
                failure.lock().unwrap_or_else(|e| e.into_inner()).get_or_insert("a batch worker panicked".into());
            }
        }
    });
    progress.finish();
    if let Some(e) = failure.into_inner().unwrap_or_else(|e| e.into_inner()) {
        return Err(e);
    }
    let contents = jsonl::read(&cfg.out, Some(&sweep))?;
    let summary = summarize(contents.lines.iter().map(|l| &l.record));
    Ok(BatchOutcome {
        sweep,
        skipped,
        ran: ran.into_inner(),
        half_written: existing.half_written,
        summary,
        wall_s: start.elapsed().as_secs_f64(),
    })
}

/// Run one trial and return its JSONL line. A trial that cannot run (a scene or MuJoCo error,
/// even a panic) becomes a line with an `error` field.
fn run_one(sweep: &Sweep, weights: &[Weights], t: &TrialId, cfg: &BatchConfig) -> String {
    let net = &sweep.grasp[t.net];
    let w = &weights[t.net];
    let mut args = RunArgs::new(&sweep.scene, t.seed, net);
    args.src.split = Some(sweep.split);
    args.src.objects = sweep.objects;
    args.weights = w.path().map(|p| p.to_path_buf());
    args.options = TrialOptions { open_loop: sweep.open_loop, move_object: sweep.move_object, placement: sweep.placement, hand_eye: sweep.hand_eye, views: sweep.views };
    args.sensing.sensor = sweep.sensor_arg();
    args.height = sweep.height;
    args.src.randomise = sweep.randomise;
    args.src.robot = cfg.robot.clone();
    args.wall_limit = cfg.wall_limit_s;
    if let Some(dir) = &cfg.video_failures {
        args.video = Some(dir.join(format!("{}-{}-{net}.gif", sweep.scene, t.seed)));
        args.video_only_failures = true;
    }
    let start = Instant::now();
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| trial(&args).map_err(|e| e.to_string())));
    let wall_s = start.elapsed().as_secs_f64();
    let (result, error) = match outcome {
        Ok(Ok(r)) => (r, None),
        Ok(Err(e)) => (failed_result(sweep, net, t.seed), Some(e)),
        Err(p) => {
            let msg = p.downcast_ref::<String>().cloned().or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string())).unwrap_or_default();
            (failed_result(sweep, net, t.seed), Some(format!("panic: {msg}")))
        }
    };
    let line = LineOut { sweep, trial: t.index, result: &result, weights: w.label(), wall_s, error };
    serde_json::to_string(&line).expect("a results line serialises")
}

fn failed_result(sweep: &Sweep, net: &str, seed: u64) -> TrialResult {
    TrialResult {
        scene: sweep.scene.clone(),
        seed,
        grasp: net.into(),
        split: Some(sweep.split),
        open_loop: sweep.open_loop,
        move_object: sweep.move_object,
        placement: sweep.placement,
        hand_eye: sweep.hand_eye,
        sensor: sweep.sensor.clone(),
        height: sweep.height,
        randomisation: None,
        objects: 0,
        cleared: 0,
        attempts: Vec::new(),
        stopped: None,
        buffers: Default::default(),
        robot: (!sweep.is_ur5()).then(|| sweep.robot.clone()),
        views: sweep.views,
    }
}
