//! `sim train`: train a grasp net on one or more grasp datasets.
use std::path::PathBuf;

use clap::Args;

use super::CliResult;
use crate::dataset::split::SplitKind;
use crate::training::checkpoint::EpochLog;
use crate::nets::train::{WidthLoss, WidthPixels};
use crate::training::objective::Penalties;
use crate::training::run::Progress;
use crate::training::schedule::LrSchedule;
use crate::training::{train, TrainSpec};

#[derive(Args, Debug)]
pub struct TrainArgs {
    /// Net to train (see `sim nets`).
    #[arg(long)]
    pub net: String,
    /// What the net sees: depth (GG-CNN), rgb, or rgbd (depth and colour; the datasets need
    /// their colour images, `sim dataset --rgb`).
    #[arg(long, value_enum, default_value_t = crate::nets::Input::Depth)]
    pub input: crate::nets::Input,
    /// Dataset directory (Cornell layout); repeat for several.
    #[arg(long, required = true)]
    pub data: Vec<PathBuf>,
    #[arg(long, default_value_t = 10)]
    pub epochs: usize,
    #[arg(long, default_value_t = 8)]
    pub batch: usize,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Adam's learning rate [default: 1e-3; the regressor 1e-5].
    #[arg(long)]
    pub lr: Option<f64>,
    /// How the learning rate moves over the run: constant, or cosine-annealed from --lr to zero
    /// over all the run's steps (its rates then depend on --epochs, so a resume must keep both).
    #[arg(long, value_enum, default_value_t = LrSchedule::Constant)]
    pub lr_schedule: LrSchedule,
    /// Weight of the width map's MSE in the loss; GG-CNN sums the four maps' MSEs unweighted
    /// (1), although its width target (opening / 150) is about a fifth of the others' scale.
    #[arg(long, default_value_t = 1.0)]
    pub width_weight: f32,
    /// Which pixels the width map's MSE is averaged over: all (GG-CNN), or only the labelled
    /// grasps' (the width is read only at the quality peak).
    #[arg(long, value_enum, default_value_t = WidthPixels::All)]
    pub width_loss: WidthPixels,
    /// Train (and validate) only on the labels whose physics check held in at least this share
    /// of its tries, as if the set had been made with `sim dataset --verify-min`; a verified
    /// set only (`sim dataset --verify`).
    #[arg(long)]
    pub min_label_quality: Option<f64>,
    /// A labelled pixel's quality target: one (GG-CNN), or held, the share of the physics
    /// checker's tries its label held (a verified set only).
    #[arg(long, value_enum, default_value_t = crate::dataset::targets::QualityTarget::One)]
    pub quality_target: crate::dataset::targets::QualityTarget,
    /// Keep an exponential moving average of the weights, with this decay per step (e.g.
    /// 0.999, about the last thousand steps), and validate and write it instead of the last
    /// step's weights; the epoch log shows both.
    #[arg(long)]
    pub ema: Option<f64>,
    /// Side of the random training crops; the nets still run on 300×300 [default: 192; the
    /// regressor trains on whole images, 300].
    #[arg(long)]
    pub crop: Option<usize>,
    /// Which images train and which validate.
    #[arg(long, value_enum, default_value_t = SplitKind::Image)]
    pub split: SplitKind,
    #[arg(long, default_value = "cpu")]
    pub backend: String,
    /// Stop each epoch after this many steps.
    #[arg(long)]
    pub steps_per_epoch: Option<usize>,
    /// Validation images per epoch, at most.
    #[arg(long, default_value_t = 200)]
    pub max_val: usize,
    /// Denoising: Gaussian noise of this standard deviation on the (normalised) input.
    #[arg(long, default_value_t = 0.0)]
    pub denoise: f32,
    /// Contractive penalty weight on the encoder's Jacobian.
    #[arg(long, default_value_t = 0.0)]
    pub contractive: f32,
    /// Sparse (L1) activation penalty weight on the bottleneck.
    #[arg(long, default_value_t = 0.0)]
    pub sparse: f32,
    /// VAE bottleneck with this KL weight (fixed posterior variance).
    #[arg(long, default_value_t = 0.0)]
    pub vae: f32,
    /// Fine-tune: start from these weights (of the same net and input) instead of a seeded
    /// initialisation.
    #[arg(long)]
    pub init: Option<PathBuf>,
    /// Ignore an existing checkpoint (`<out>.ckpt/`) and start over.
    #[arg(long)]
    pub fresh: bool,
    /// Weights to write (Burn record): the epoch that validates best; checkpoints of the latest
    /// epoch go to `<out>.ckpt/`.
    #[arg(long)]
    pub out: PathBuf,
}

struct Bars {
    pb: Option<indicatif::ProgressBar>,
    last_val: Option<f64>,
    epoch: usize,
    epochs: usize,
}

impl Progress for Bars {
    fn epoch_start(&mut self, epoch: usize, epochs: usize, steps: usize) {
        self.epoch = epoch + 1;
        self.epochs = epochs;
        self.pb = Some(super::progress::bar(steps, &format!("epoch {}/{epochs}", epoch + 1)));
    }
    fn step(&mut self, step: usize, loss: f64) {
        if let Some(pb) = &self.pb {
            pb.set_position(step as u64);
            let val = self.last_val.map_or(String::new(), |v| format!(", val IoU acc {:.1}%", 100.0 * v));
            pb.set_message(format!("loss {loss:.4}{val}"));
        }
    }
    fn epoch_end(&mut self, log: &EpochLog) {
        if let Some(pb) = self.pb.take() {
            pb.finish_and_clear();
        }
        self.last_val = log.val_accuracy;
        eprintln!(
            "epoch {}/{}: loss {:.4}, val IoU accuracy {}{}, {:.0} s ({:.1} s waiting for batches), {:.1} samples/s",
            log.epoch,
            self.epochs,
            log.loss,
            log.val_accuracy.map_or("-".into(), |v| format!("{:.1}%", 100.0 * v)),
            log.val_live.map_or(String::new(), |v| format!(" (averaged; last step's weights {:.1}%)", 100.0 * v)),
            log.seconds,
            log.data_seconds,
            log.samples_per_s
        );
    }
}

pub fn run(a: &TrainArgs) -> CliResult {
    let defaults = crate::training::run::Defaults::for_net(&a.net)?;
    let spec = TrainSpec {
        net: a.net.clone(),
        input: a.input,
        data: a.data.clone(),
        epochs: a.epochs,
        batch: a.batch,
        seed: a.seed,
        lr: a.lr.unwrap_or(defaults.lr),
        schedule: a.lr_schedule,
        crop: a.crop.unwrap_or(defaults.crop),
        split: a.split,
        backend: a.backend.parse().map_err(|e: crate::nets::NetError| e.to_string())?,
        out: a.out.clone(),
        penalties: Penalties { denoise: a.denoise, contractive: a.contractive, sparse: a.sparse, vae: a.vae },
        steps_per_epoch: a.steps_per_epoch,
        max_val: a.max_val,
        fresh: a.fresh,
        init: a.init.clone(),
        ema: a.ema,
        width: WidthLoss { weight: a.width_weight, pixels: a.width_loss },
        min_label_quality: a.min_label_quality,
        quality_target: a.quality_target,
    };
    let t = std::time::Instant::now();
    let mut bars = Bars { pb: None, last_val: None, epoch: 0, epochs: a.epochs };
    let out = train(&spec, &mut bars)?;
    if let Some(e) = out.resumed_from {
        eprintln!("(resumed after epoch {e})");
    }
    let best = out.state.best.map_or(String::new(), |(e, v)| format!(" (epoch {e}, best validation accuracy {:.1}%)", 100.0 * v));
    println!(
        "trained {} on {} images ({} validating) for {} epochs, {} steps; wrote {}{best} in {:.0} s",
        a.net,
        out.train_images,
        out.val_images,
        out.state.epochs_done,
        out.state.steps,
        a.out.display(),
        t.elapsed().as_secs_f64()
    );
    Ok(())
}
