//! `sim train`: Adam on the sum of the four MSE losses (plus the chosen penalties) over
//! augmented random crops, validated with the rectangle metric after every epoch, checkpointed
//! after every epoch and resumed from the last checkpoint when rerun. The weights written to
//! `--out` are those of the epoch with the best validation accuracy (early stopping).
use std::path::PathBuf;
use std::time::Instant;

use burn::module::Module;
use burn::optim::AdamConfig;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::average::WeightAverage;
use super::batch::{make_batch, sample_seed};
use super::checkpoint::{Checkpoint, EpochLog, State};
use super::eval::evaluate;
use super::objective::{objective, Penalties};
use super::schedule::LrSchedule;
use super::TrainError;
use crate::dataset::augment::AugmentConfig;
use crate::dataset::loader::Dataset;
use crate::dataset::targets::QualityTarget;
use crate::dataset::split::{check_trainable, select, SplitKind};
use crate::nets::train::{Trainer, WidthLoss, WidthPixels};
use crate::nets::{registry, weights, AnyNet, Backend, Input, Net};

#[derive(Clone, Debug)]
pub struct TrainSpec {
    pub net: String,
    /// What the net sees: depth, colour, or both.
    pub input: Input,
    pub data: Vec<PathBuf>,
    pub epochs: usize,
    pub batch: usize,
    pub seed: u64,
    pub lr: f64,
    /// How the learning rate moves over the run's steps, from `lr`.
    pub schedule: LrSchedule,
    /// Side of the random training crops (the nets still run at 300×300).
    pub crop: usize,
    pub split: SplitKind,
    pub backend: Backend,
    pub out: PathBuf,
    pub penalties: Penalties,
    /// Stop each epoch after this many steps (None: one pass over the training images).
    pub steps_per_epoch: Option<usize>,
    /// Validation images per epoch, at most.
    pub max_val: usize,
    /// Ignore an existing checkpoint and start over.
    pub fresh: bool,
    /// Start from these weights (fine-tuning) instead of a seeded initialisation.
    pub init: Option<PathBuf>,
    /// Validate and keep an exponential moving average of the weights with this decay per step
    /// instead of the weights of the last step.
    pub ema: Option<f64>,
    /// The width map's term of the loss (its default: GG-CNN's sum of the four MSEs).
    pub width: WidthLoss,
    /// Train and validate only on the labels whose physics check held in at least this share
    /// of its tries (verified sets only; None: every label).
    pub min_label_quality: Option<f64>,
    /// A labelled pixel's quality target: 1, or its label's share of held tries.
    pub quality_target: QualityTarget,
}

/// The learning rate and crop a net trains at unless told otherwise.
pub struct Defaults {
    pub lr: f64,
    pub crop: usize,
}

impl Defaults {
    pub fn for_net(net: &str) -> Result<Defaults, TrainError> {
        Ok(match registry::config(net)? {
            // Adam at 1e-3 moves each of its first FC layer's 51 M weights by about the step
            // size at once, which throws the outputs far off (the loss grows a hundredfold).
            registry::NetConfig::Regressor => Defaults { lr: 1e-5, crop: crate::dataset::cornell::SIDE },
            _ => Defaults { lr: 1e-3, crop: 192 },
        })
    }
}

/// What a run reports as it goes.
pub trait Progress {
    fn epoch_start(&mut self, _epoch: usize, _epochs: usize, _steps: usize) {}
    fn step(&mut self, _step: usize, _loss: f64) {}
    fn epoch_end(&mut self, _log: &EpochLog) {}
}

/// Reports nothing.
pub struct Quiet;
impl Progress for Quiet {}

pub struct Outcome {
    pub resumed_from: Option<usize>,
    pub state: State,
    pub train_images: usize,
    pub val_images: usize,
}

impl TrainSpec {
    fn fingerprint(&self) -> serde_json::Value {
        let mut f = serde_json::json!({
            "net": self.net,
            "data": self.data.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
            "batch": self.batch,
            "seed": self.seed,
            "crop": self.crop,
            "split": self.split,
            "penalties": self.penalties,
            "steps_per_epoch": self.steps_per_epoch,
        });
        // Left out at their defaults, so checkpoints made before these options still resume.
        if self.input != Input::Depth {
            f["input"] = serde_json::json!(self.input);
        }
        // A schedule's rates depend on where the run is, so a resume must keep it; the constant
        // rate is left out, as above, and may still be lowered on a resume.
        if self.schedule != LrSchedule::Constant {
            f["schedule"] = serde_json::json!({ "kind": self.schedule, "epochs": self.epochs });
        }
        if self.width.weight != 1.0 {
            f["width_weight"] = serde_json::json!(self.width.weight);
        }
        if self.width.pixels != WidthPixels::All {
            f["width_pixels"] = serde_json::json!(self.width.pixels);
        }
        if self.quality_target != QualityTarget::One {
            f["quality_target"] = serde_json::json!(self.quality_target);
        }
        if let Some(q) = self.min_label_quality {
            f["min_label_quality"] = serde_json::json!(q);
        }
        if let Some(d) = self.ema {
            f["ema"] = serde_json::json!(d);
        }
        if let Some(p) = &self.init {
            f["init"] = serde_json::json!(p.display().to_string());
        }
        f
    }
}

pub fn train(spec: &TrainSpec, progress: &mut dyn Progress) -> Result<Outcome, TrainError> {
    if spec.batch == 0 || spec.crop < 32 || spec.crop > crate::dataset::cornell::SIDE {
        return Err(TrainError::Invalid(format!("--batch must be ≥ 1 and --crop in 32..=300 (got {} and {})", spec.batch, spec.crop)));
    }
    if let Some(d) = spec.ema.filter(|d| !(*d > 0.0 && *d < 1.0)) {
        return Err(TrainError::Invalid(format!("--ema {d}: the decay per step must lie strictly between 0 and 1 (e.g. 0.999)")));
    }
    if !(spec.width.weight > 0.0 && spec.width.weight.is_finite()) {
        return Err(TrainError::Invalid(format!("--width-weight {}: must be a positive number", spec.width.weight)));
    }
    if registry::config(&spec.net)? == registry::NetConfig::Regressor && spec.width != WidthLoss::default() {
        return Err(TrainError::Invalid(format!("--width-weight and --width-loss weigh a map decoder's width map; {} regresses one rectangle", spec.net)));
    }
    if registry::config(&spec.net)? == registry::NetConfig::Regressor && spec.quality_target != QualityTarget::One {
        return Err(TrainError::Invalid(format!("--quality-target sets a map decoder's quality map; {} regresses one rectangle", spec.net)));
    }
    if registry::config(&spec.net)? == registry::NetConfig::Regressor && spec.penalties.any_code_term() {
        return Err(TrainError::Invalid(format!("--contractive, --sparse and --vae act on a map decoder's bottleneck; {} has none", spec.net)));
    }
    if let Some(q) = spec.min_label_quality.filter(|q| !(*q > 0.0 && *q <= 1.0)) {
        return Err(TrainError::Invalid(format!("--min-label-quality {q}: a share of the checker's tries, in (0, 1]")));
    }
    crate::os::allocator::keep_freed_memory();
    let mut sets: Vec<Dataset> = spec.data.iter().map(|d| Dataset::load(d)).collect::<Result<_, _>>()?;
    for d in &mut sets {
        // Qualities first: the filter keeps them aligned with the labels it keeps.
        if spec.quality_target == QualityTarget::Held {
            d.quality_from_checks()?;
        }
        if let Some(q) = spec.min_label_quality {
            d.keep_labels_held(q)?;
        }
    }
    for d in &sets {
        d.check_colour(spec.input)?;
    }
    let mut train_ids: Vec<(usize, usize)> = Vec::new();
    let mut val_ids: Vec<(usize, usize)> = Vec::new();
    for (k, d) in sets.iter().enumerate() {
        let tr = select(d, spec.split, false)?;
        check_trainable(d, &tr)?;
        train_ids.extend(tr.into_iter().map(|i| (k, i)));
        val_ids.extend(select(d, spec.split, true)?.into_iter().map(|i| (k, i)));
    }
    val_ids.truncate(spec.max_val);
    if train_ids.len() < spec.batch {
        return Err(TrainError::Invalid(format!("{} training images, fewer than one batch of {}", train_ids.len(), spec.batch)));
    }

    let device = spec.backend.device()?;
    check_crop(&spec.net, spec.input, spec.crop, &device)?;
    let ad = device.clone().autodiff();
    ad.seed(spec.seed);
    let mut net = match &spec.init {
        Some(path) => {
            let net = weights::load(&spec.net, path, &ad)?;
            if net.input != spec.input {
                return Err(TrainError::file(path, format!("holds a net for {} input, but --input is {}", net.input, spec.input)));
            }
            net
        }
        None => registry::build_for(&spec.net, spec.input, &ad, spec.seed)?,
    };
    net.trained_on = Some(trained_on(&sets));
    let mut optim = AdamConfig::new().init();
    let ck = Checkpoint::for_output(&spec.out);
    let fingerprint = spec.fingerprint();
    let mut state = State { fingerprint: fingerprint.clone(), epochs_done: 0, steps: 0, history: Vec::new(), best: None };
    let mut average = spec.ema.map(|d| WeightAverage::new(d, &net.model));
    let mut resumed_from = None;
    if ck.exists() && !spec.fresh {
        let saved = ck.load_state()?;
        if saved.fingerprint != fingerprint {
            return Err(TrainError::file(
                &ck.dir,
                format!("checkpoint of a different run ({}); pass --fresh to start over, or another --out", saved.fingerprint),
            ));
        }
        net = weights::load(&spec.net, &ck.model_path(&saved), &ad)?;
        net.trained_on = Some(trained_on(&sets));
        optim = ck.load_optimizer(optim, &saved)?;
        if let Some(d) = spec.ema {
            let p = ck.average_path(&saved);
            average = Some(WeightAverage::resume(d, &weights::load(&spec.net, &p, &device)?.model, saved.steps));
        }
        resumed_from = Some(saved.epochs_done);
        state = saved;
    }

    let mut trainer = Trainer { optim, lr: spec.lr };
    let aug = AugmentConfig::new(spec.crop);
    for epoch in state.epochs_done..spec.epochs {
        let t0 = Instant::now();
        let mut order = train_ids.clone();
        order.shuffle(&mut ChaCha8Rng::seed_from_u64(spec.seed ^ (epoch as u64).wrapping_mul(0x51_7CC1_B727_220A)));
        let mut steps = order.len() / spec.batch;
        if let Some(s) = spec.steps_per_epoch {
            steps = steps.min(s);
        }
        let total_steps = steps * spec.epochs;
        let epoch_lr = spec.schedule.rate(spec.lr, epoch * steps, total_steps);
        progress.epoch_start(epoch, spec.epochs, steps);
        let mut sum = 0.0;
        let mut data_s = 0.0;
        // The next batch is made on its own thread while the current step runs (its draws are
        // seeded by position, so the batches are the same); `data_s` is the time a step waited.
        let model = net.model;
        let average_ref = &mut average;
        net.model = std::thread::scope(|scope| -> Result<AnyNet, TrainError> {
            let mut model = model;
            let (tx, rx) = std::sync::mpsc::sync_channel(1);
            let (order, sets, aug, ad) = (&order, &sets, &aug, &ad);
            scope.spawn(move || {
                for step in 0..steps {
                    let part = &order[step * spec.batch..(step + 1) * spec.batch];
                    let samples: Vec<_> = part.iter().map(|&(k, i)| &sets[k].samples[i]).collect();
                    let seeds: Vec<u64> = (0..part.len()).map(|j| sample_seed(spec.seed, epoch, step * spec.batch + j)).collect();
                    if tx.send(make_batch(&samples, &seeds, spec.input, aug, ad)).is_err() {
                        return; // the loop below stopped early
                    }
                }
            });
            for step in 0..steps {
                trainer.lr = spec.schedule.rate(spec.lr, epoch * steps + step, total_steps);
                let t_data = Instant::now();
                let batch = rx.recv().expect("the batch thread makes one batch per step");
                data_s += t_data.elapsed().as_secs_f64();
                let (stepped, value) = trainer.step_on(model, |m| objective(m, batch, &spec.penalties, spec.width));
                model = stepped;
                if let Some(a) = average_ref.as_mut() {
                    a.update(&model);
                }
                let value = value as f64;
                if !value.is_finite() {
                    return Err(TrainError::Invalid(format!("loss became {value} at epoch {} step {step}; try a lower --lr", epoch + 1)));
                }
                sum += value;
                state.steps += 1;
                progress.step(step + 1, sum / (step + 1) as f64);
            }
            Ok(model)
        })?;
        let train_s = t0.elapsed().as_secs_f64();
        // What validates and is kept: the averaged weights where there are any.
        let averaged = average.as_ref().map(|a| a.apply(&net.model));
        let kept = averaged.clone().unwrap_or_else(|| net.model.valid());
        let val_accuracy = (!val_ids.is_empty()).then(|| validate(&kept, net.input, &device, &sets, &val_ids));
        let val_live = (averaged.is_some() && !val_ids.is_empty()).then(|| validate(&net.model.valid(), net.input, &device, &sets, &val_ids));
        let log = EpochLog {
            epoch: epoch + 1,
            lr: epoch_lr,
            loss: sum / steps.max(1) as f64,
            val_accuracy,
            seconds: t0.elapsed().as_secs_f64(),
            samples_per_s: (steps * spec.batch) as f64 / train_s.max(1e-9),
            data_seconds: data_s,
            val_live,
        };
        progress.epoch_end(&log);
        state.history.push(log);
        state.epochs_done = epoch + 1;
        // `--out` keeps the epoch that validates best (the checkpoint keeps the latest).
        if let Some(v) = val_accuracy {
            if state.best.map_or(true, |(_, b)| v > b) {
                state.best = Some((epoch + 1, v));
                save_as(&net, &kept, &spec.out)?;
            }
        }
        ck.save(&net, averaged.as_ref(), &trainer.optim, &state)?;
    }
    if state.best.is_none() {
        let kept = average.as_ref().map_or_else(|| net.model.valid(), |a| a.apply(&net.model));
        save_as(&net, &kept, &spec.out)?;
    }
    Ok(Outcome { resumed_from, state, train_images: train_ids.len(), val_images: val_ids.len() })
}

/// Writes `model` (the net's weights or their average) tagged as `net`.
fn save_as(net: &Net, model: &AnyNet, path: &std::path::Path) -> Result<(), TrainError> {
    Ok(weights::save_tagged(model, &net.name, &net.config, net.input, net.trained_on.as_deref(), path)?)
}

/// The sensors the datasets' images came from, as weight files record them: graspsim datasets
/// name theirs in their index; others (Cornell, Jacquard) are `external`.
fn trained_on(sets: &[Dataset]) -> String {
    let mut names: Vec<String> = sets.iter().map(|d| d.index.as_ref().map_or("external".to_string(), |i| i.sensor.clone())).collect();
    names.sort();
    names.dedup();
    names.join(",")
}

/// Rectangle-metric accuracy of `model` (without autodiff) on the validation images.
fn validate(model: &AnyNet, input: Input, device: &burn::tensor::Device, sets: &[Dataset], ids: &[(usize, usize)]) -> f64 {
    let (mut n, mut ok) = (0usize, 0usize);
    for (k, d) in sets.iter().enumerate() {
        let idx: Vec<usize> = ids.iter().filter(|x| x.0 == k).map(|x| x.1).collect();
        let r = evaluate(model, input, device, d, &idx, &|_| {});
        n += r.overall.images;
        ok += r.overall.correct;
    }
    ok as f64 / n.max(1) as f64
}

/// The map-making nets are fully convolutional but their strides fix which sizes map onto
/// themselves; the regressor sees whole images, so it trains on whole images.
fn check_crop(name: &str, input: Input, crop: usize, device: &burn::tensor::Device) -> Result<(), TrainError> {
    let net = registry::build_for(name, input, device, 0)?;
    if let AnyNet::Regressor(_) = net.model {
        let side = crate::dataset::cornell::SIDE;
        if crop != side {
            return Err(TrainError::Invalid(format!("--crop {crop}: {name} regresses one rectangle from the whole {side}x{side} image; use --crop {side}")));
        }
        return Ok(());
    }
    let fits = |c: usize| {
        let y = net.model.forward(burn::tensor::Tensor::zeros([1, input.channels(), c, c], device));
        y.dims()[2] == c && y.dims()[3] == c
    };
    if fits(crop) {
        return Ok(());
    }
    let near = (32..=crate::dataset::cornell::SIDE).filter(|&c| c % 12 == 0 && fits(c)).min_by_key(|&c| c.abs_diff(crop));
    Err(TrainError::Invalid(format!(
        "--crop {crop}: {name} does not map a {crop}x{crop} input onto itself{}",
        near.map_or(String::new(), |c| format!("; try --crop {c}"))
    )))
}
