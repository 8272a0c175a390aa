//! Settling: stepping with the robot held until every tool rests.
use std::time::Instant;

use crate::mujoco::MjError;

use super::*;

impl World {
    /// Largest linear (m/s) and angular (rad/s) speed of any tool.
    pub fn max_speeds(&self) -> (f64, f64) {
        let v = self.data.qvel();
        let mut lin: f64 = 0.0;
        let mut ang: f64 = 0.0;
        for o in &self.objects {
            let d = &v[o.dof_adr..o.dof_adr + 6];
            lin = lin.max((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt());
            ang = ang.max((d[3] * d[3] + d[4] * d[4] + d[5] * d[5]).sqrt());
        }
        (lin, ang)
    }

    /// Scale down any tool velocity above the settle caps.
    fn cap_speeds(&mut self, c: &SettleCfg) {
        let (vmax, wmax) = (c.max_lin_speed, c.max_ang_speed);
        let adrs: Vec<usize> = self.objects.iter().map(|o| o.dof_adr).collect();
        let v = self.data.qvel_mut();
        for a in adrs {
            for (off, cap) in [(0, vmax), (3, wmax)] {
                let d = &mut v[a + off..a + off + 3];
                let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                if n > cap {
                    let f = cap / n;
                    d.iter_mut().for_each(|x| *x *= f);
                }
            }
        }
    }

    /// Step a generated scene (robot held) until every tool has been slower than the thresholds for `hold_s`,
    /// or `max_s` of simulated time has passed.
    pub fn settle(&mut self) -> Result<SettleReport, ScenesError> {
        let c = self.generated.as_ref().ok_or(ScenesError::NotGenerated)?.settle_cfg.clone();
        let dt = self.model.timestep();
        let hold_steps = (c.hold_s / dt).round() as usize;
        let max_steps = (c.max_s / dt).round() as usize;
        let min_steps = (c.min_s / dt).round() as usize;
        let t0 = Instant::now();
        let mut quiet = 0;
        let mut steps = 0;
        let mut settled = false;
        while steps < max_steps {
            self.step_held()?;
            self.cap_speeds(&c);
            steps += 1;
            let (lin, ang) = self.max_speeds();
            quiet = if lin < c.lin_speed && ang < c.ang_speed { quiet + 1 } else { 0 };
            if quiet >= hold_steps && steps >= min_steps {
                settled = true;
                break;
            }
        }
        self.apply_hold();
        self.forward_fixed()?;
        let wall = t0.elapsed().as_secs_f64();
        let (lin, ang) = self.max_speeds();
        let r = SettleReport {
            settled,
            sim_time_s: steps as f64 * dt,
            steps,
            wall_s: wall,
            steps_per_s: steps as f64 / wall.max(1e-9),
            max_lin_speed: lin,
            max_ang_speed: ang,
            ncon: self.data.ncon(),
        };
        if let Some(g) = &mut self.generated {
            g.settle = Some(r.clone());
        }
        Ok(r)
    }

    /// `mj_forward`, repeated until it no longer changes qpos, at most 8 times. MuJoCo
    /// renormalises the free joints' quaternions in place on every pass, not idempotently in
    /// the last bit, so in practice all 8 run (measured on single seed 10); `restore` therefore
    /// writes the saved qpos back after its own `mj_forward`.
    pub fn forward_fixed(&mut self) -> Result<(), MjError> {
        for _ in 0..8 {
            let before: Vec<u64> = self.data.qpos().iter().map(|x| x.to_bits()).collect();
            self.data.forward()?;
            if self.data.qpos().iter().map(|x| x.to_bits()).eq(before) {
                break;
            }
        }
        Ok(())
    }
}
