//! Saved scene states, restored bit for bit.
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::*;

pub const STATE_FORMAT: &str = "graspsim-scene-state-1";

/// A settled tool pose, for people reading a state file (restoring uses the exact arrays).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SettledPose {
    pub instance: String,
    pub tool: String,
    pub pos: [f64; 3],
    pub quat: [f64; 4],
}

/// A saved scene state. Floats of the simulation state are stored as the 16 hex digits of
/// their IEEE-754 bits so that restoring is bit-exact.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SavedState {
    pub format: String,
    pub spec: SceneSpec,
    pub settled: Vec<SettledPose>,
    pub time: String,
    pub qpos: Vec<String>,
    pub qvel: Vec<String>,
    pub ctrl: Vec<String>,
    pub qacc_warmstart: Vec<String>,
}

fn hex(v: &[f64]) -> Vec<String> {
    v.iter().map(|x| format!("{:016x}", x.to_bits())).collect()
}

fn unhex(v: &[String]) -> Result<Vec<f64>, String> {
    v.iter()
        .map(|s| {
            if s.len() != 16 {
                return Err(format!("'{s}' is not 16 hex digits"));
            }
            u64::from_str_radix(s, 16).map(f64::from_bits).map_err(|_| format!("'{s}' is not 16 hex digits"))
        })
        .collect()
}

impl World {
    /// A generated scene's full simulation state, bit-exact.
    pub fn state(&self) -> Result<SavedState, ScenesError> {
        let g = self.generated.as_ref().ok_or(ScenesError::NotGenerated)?;
        let mut objects = Vec::new();
        for (i, o) in self.objects.iter().enumerate() {
            let q = &self.data.qpos()[o.qpos_adr..o.qpos_adr + 7];
            objects.push(SettledPose {
                instance: o.name.clone(),
                tool: o.kind.clone(),
                pos: self.object_pos(i),
                quat: [q[3], q[4], q[5], q[6]],
            });
        }
        Ok(SavedState {
            format: STATE_FORMAT.into(),
            spec: g.spec.clone(),
            settled: objects,
            time: hex(&[self.data.time()]).remove(0),
            qpos: hex(self.data.qpos()),
            qvel: hex(self.data.qvel()),
            ctrl: hex(self.data.ctrl()),
            qacc_warmstart: hex(self.data.qacc_warmstart()),
        })
    }

    /// Write the state as JSON.
    pub fn save(&self, path: &Path) -> Result<(), ScenesError> {
        let mut text = serde_json::to_string_pretty(&self.state()?).map_err(|e| file_err(path, e))?;
        text.push('\n');
        crate::files::write(path, text).map_err(|e| file_err(path, e))
    }

    /// Rebuild the scene a state file describes and restore its exact state.
    pub fn load(path: &Path) -> Result<World, ScenesError> {
        let text = std::fs::read_to_string(path).map_err(|e| file_err(path, e))?;
        let st: SavedState = serde_json::from_str(&text).map_err(|e| file_err(path, e))?;
        World::restore(&st).map_err(|e| match e {
            ScenesError::File { .. } => e,
            other => file_err(path, other),
        })
    }

    /// Rebuild from a state (see `load`).
    pub fn restore(st: &SavedState) -> Result<World, ScenesError> {
        let bad = |why: String| ScenesError::File { path: "state".into(), why };
        if st.format != STATE_FORMAT {
            return Err(bad(format!("format '{}' is not '{STATE_FORMAT}'", st.format)));
        }
        let mut s = World::build(st.spec.clone())?;
        let time = unhex(std::slice::from_ref(&st.time)).map_err(bad)?[0];
        let fill = |name: &str, dst: &mut [f64], src: &[String]| -> Result<(), ScenesError> {
            let v = unhex(src).map_err(|e| bad(format!("{name}: {e}")))?;
            if v.len() != dst.len() {
                return Err(bad(format!("{name} has {} values, the scene needs {}", v.len(), dst.len())));
            }
            dst.copy_from_slice(&v);
            Ok(())
        };
        fill("qpos", s.data.qpos_mut(), &st.qpos)?;
        fill("qvel", s.data.qvel_mut(), &st.qvel)?;
        fill("ctrl", s.data.ctrl_mut(), &st.ctrl)?;
        s.data.set_time(time);
        s.data.forward()?;
        // mj_forward renormalises quaternions in qpos and overwrites the solver's warm start
        // with the acceleration it found; put the saved values back so that stepping on
        // repeats the original run bit for bit.
        fill("qpos", s.data.qpos_mut(), &st.qpos)?;
        fill("qacc_warmstart", s.data.qacc_warmstart_mut(), &st.qacc_warmstart)?;
        Ok(s)
    }
}
