//! Checkpoints: after every epoch, the model, the optimiser's state and the run's progress in
//! `<out>.ckpt/`; a rerun with the same settings resumes from there.
use std::path::{Path, PathBuf};

use burn::optim::{ModuleOptimizer, OptimizerRecord};
use serde::{Deserialize, Serialize};

use super::TrainError;

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct EpochLog {
    pub epoch: usize,
    /// Learning rate of this epoch (a resumed run may lower it).
    #[serde(default)]
    pub lr: f64,
    pub loss: f64,
    pub val_accuracy: Option<f64>,
    pub seconds: f64,
    pub samples_per_s: f64,
    /// Of `seconds`, the time the steps waited for their batches (made on their own thread while
    /// the previous step runs: loading, augmenting, pre-processing).
    #[serde(default)]
    pub data_seconds: f64,
    /// With `--ema`, where `val_accuracy` is the averaged weights': the last step's weights'.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub val_live: Option<f64>,
}

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct State {
    /// What must match for a resume (net, data, seed, batch, crop, penalties, …; not the
    /// learning rate, so a finished run can go on at a lower one).
    pub fingerprint: serde_json::Value,
    pub epochs_done: usize,
    pub steps: usize,
    pub history: Vec<EpochLog>,
    /// The epoch with the best validation accuracy so far, and that accuracy.
    #[serde(default)]
    pub best: Option<(usize, f64)>,
}

pub struct Checkpoint {
    pub dir: PathBuf,
}

impl Checkpoint {
    pub fn for_output(out: &Path) -> Checkpoint {
        let mut d = out.as_os_str().to_owned();
        d.push(".ckpt");
        Checkpoint { dir: PathBuf::from(d) }
    }
    /// The model of the epoch `state` names (older checkpoints: `model.bpk`).
    pub fn model_path(&self, state: &State) -> PathBuf {
        self.epoch_file("model", state.epochs_done)
    }
    /// The averaged weights of the epoch `state` names (`--ema`).
    pub fn average_path(&self, state: &State) -> PathBuf {
        self.epoch_file("ema", state.epochs_done)
    }
    fn optim_path(&self, state: &State) -> PathBuf {
        self.epoch_file("optim", state.epochs_done)
    }
    fn epoch_file(&self, what: &str, epoch: usize) -> PathBuf {
        let p = self.dir.join(format!("{what}.e{epoch}.bpk"));
        let legacy = self.dir.join(format!("{what}.bpk"));
        if !p.exists() && legacy.exists() { legacy } else { p }
    }
    fn state_path(&self) -> PathBuf {
        self.dir.join("state.json")
    }

    pub fn exists(&self) -> bool {
        self.state_path().exists()
    }

    pub fn load_state(&self) -> Result<State, TrainError> {
        let p = self.state_path();
        let text = std::fs::read_to_string(&p).map_err(|e| TrainError::file(&p, e))?;
        serde_json::from_str(&text).map_err(|e| TrainError::file(&p, e))
    }

    pub fn load_optimizer(&self, optim: ModuleOptimizer, state: &State) -> Result<ModuleOptimizer, TrainError> {
        let p = self.optim_path(state);
        let rec = OptimizerRecord::load(&p).map_err(|e| TrainError::file(&p, format!("{e:?}")))?;
        Ok(optim.load_record(rec))
    }

    /// Writes this epoch's model and optimiser under names of their own, then the state that
    /// names them (via a temporary file and a rename), then deletes the previous epoch's files.
    /// A kill at any moment leaves `state.json` naming a complete checkpoint, old or new.
    /// `average` is the weights' moving average, where the run keeps one.
    pub fn save(&self, model: &crate::nets::Net, average: Option<&crate::nets::AnyNet>, optim: &ModuleOptimizer, state: &State) -> Result<(), TrainError> {
        std::fs::create_dir_all(&self.dir).map_err(|e| TrainError::file(&self.dir, e))?;
        let previous = self.load_state().ok();
        let model_path = self.dir.join(format!("model.e{}.bpk", state.epochs_done));
        crate::nets::weights::save(model, &model_path)?;
        if let Some(avg) = average {
            let p = self.dir.join(format!("ema.e{}.bpk", state.epochs_done));
            crate::nets::weights::save_tagged(avg, &model.name, &model.config, model.input, model.trained_on.as_deref(), &p)?;
        }
        crate::faults::crash_point("checkpoint-model-written");
        let optim_path = self.dir.join(format!("optim.e{}.bpk", state.epochs_done));
        optim.to_record().save(&optim_path).map_err(|e| TrainError::file(&optim_path, format!("{e:?}")))?;
        let tmp_state = self.dir.join("state.tmp.json");
        std::fs::write(&tmp_state, serde_json::to_string_pretty(state).expect("state serialises"))
            .map_err(|e| TrainError::file(&tmp_state, e))?;
        std::fs::rename(&tmp_state, self.state_path()).map_err(|e| TrainError::file(&self.state_path(), e))?;
        if let Some(prev) = previous.filter(|p| p.epochs_done != state.epochs_done) {
            for old in [self.model_path(&prev), self.optim_path(&prev), self.average_path(&prev)] {
                let _ = std::fs::remove_file(old);
            }
        }
        Ok(())
    }
}
