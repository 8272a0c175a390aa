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
    pub fn model_path(&self) -> PathBuf {
        self.dir.join("model.bpk")
    }
    fn optim_path(&self) -> PathBuf {
        self.dir.join("optim.bpk")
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

    pub fn load_optimizer(&self, optim: ModuleOptimizer) -> Result<ModuleOptimizer, TrainError> {
        let p = self.optim_path();
        let rec = OptimizerRecord::load(&p).map_err(|e| TrainError::file(&p, format!("{e:?}")))?;
        Ok(optim.load_record(rec))
    }

    /// Writes state after the model and optimiser, each via a temporary file and a rename, so a
    /// kill at any moment leaves the previous checkpoint or the new one, never a mix.
    pub fn save(&self, model: &crate::nets::Net, optim: &ModuleOptimizer, state: &State) -> Result<(), TrainError> {
        std::fs::create_dir_all(&self.dir).map_err(|e| TrainError::file(&self.dir, e))?;
        let tmp_model = self.dir.join("model.tmp.bpk");
        crate::nets::weights::save(model, &tmp_model)?;
        let tmp_optim = self.dir.join("optim.tmp.bpk");
        optim.to_record().save(&tmp_optim).map_err(|e| TrainError::file(&tmp_optim, format!("{e:?}")))?;
        let tmp_state = self.dir.join("state.tmp.json");
        std::fs::write(&tmp_state, serde_json::to_string_pretty(state).expect("state serialises"))
            .map_err(|e| TrainError::file(&tmp_state, e))?;
        // The state file is renamed last: it names an epoch only once its model and optimiser are in place.
        for (from, to) in [(tmp_model, self.model_path()), (tmp_optim, self.optim_path()), (tmp_state, self.state_path())] {
            std::fs::rename(&from, &to).map_err(|e| TrainError::file(&to, e))?;
        }
        Ok(())
    }
}
