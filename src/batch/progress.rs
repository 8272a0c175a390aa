//! The progress bar: trials done, ETA and the running success rate per grasp source.
use std::sync::Mutex;

use indicatif::{ProgressBar, ProgressStyle};

use super::jsonl::Record;

pub struct Progress {
    bar: ProgressBar,
    /// Per grasp source: (successful attempts, attempts).
    rates: Mutex<Vec<(String, usize, usize)>>,
}

impl Progress {
    /// A bar over `total` trials, `done` of them already finished. Hidden when stderr is not a
    /// terminal (or `visible` is false).
    pub fn new(total: usize, done: usize, nets: &[String], visible: bool) -> Progress {
        let bar = if visible { ProgressBar::new(total as u64) } else { ProgressBar::hidden() };
        bar.set_style(
            ProgressStyle::with_template("{bar:30} {pos}/{len} trials, {elapsed} elapsed, ETA {eta}  {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        bar.set_position(done as u64);
        bar.reset_eta();
        let p = Progress { bar, rates: Mutex::new(nets.iter().map(|n| (n.clone(), 0, 0)).collect()) };
        p.refresh();
        p
    }

    /// Count a finished trial's attempts (also for trials found in the file on resume).
    pub fn count(&self, r: &Record) {
        let mut rates = self.rates.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(e) = rates.iter_mut().find(|e| e.0 == r.grasp) {
            e.1 += r.attempts.iter().filter(|a| a.success).count();
            e.2 += r.attempts.len();
        }
    }

    pub fn finished_one(&self, r: &Record) {
        self.count(r);
        self.bar.inc(1);
        self.refresh();
    }

    fn refresh(&self) {
        let rates = self.rates.lock().unwrap_or_else(|e| e.into_inner());
        let msg: Vec<String> = rates
            .iter()
            .map(|(n, k, t)| if *t == 0 { format!("{n} -") } else { format!("{n} {k}/{t} {:.0}%", 100.0 * *k as f64 / *t as f64) })
            .collect();
        self.bar.set_message(msg.join(" | "));
    }

    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
