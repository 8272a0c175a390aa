//! Per-step latency as mergeable histograms, so a report can give percentiles over many trials
//! without keeping every step's time: fixed log-spaced bins (40 per decade, ±3 % in the value a
//! percentile reports), stored sparsely, with the exact count, sum and maximum beside them.
use std::time::Instant;

use serde::{Deserialize, Serialize};

/// Bins per factor of ten.
pub const BINS_PER_DECADE: f64 = 40.0;
/// Lower edge of bin 1; bin 0 holds everything faster.
pub const MIN_MS: f64 = 0.001;

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Histogram {
    pub count: u64,
    pub sum_ms: f64,
    pub max_ms: f64,
    /// `[bin, count]` for the bins that are not empty, in ascending order. Bin b ≥ 1 covers
    /// `MIN_MS · 10^((b−1)/40)` to `MIN_MS · 10^(b/40)` ms.
    pub bins: Vec<(u32, u64)>,
}

fn bin_of(ms: f64) -> u32 {
    if !(ms >= MIN_MS) {
        return 0;
    }
    1 + ((ms / MIN_MS).log10() * BINS_PER_DECADE).floor().min(u32::MAX as f64 - 2.0) as u32
}

/// The geometric middle of bin `b` (its lower edge for bin 0).
fn bin_value(b: u32) -> f64 {
    if b == 0 {
        return MIN_MS;
    }
    MIN_MS * 10f64.powf((b as f64 - 0.5) / BINS_PER_DECADE)
}

impl Histogram {
    pub fn add(&mut self, ms: f64) {
        self.add_n(bin_of(ms), 1);
        self.count += 1;
        self.sum_ms += ms;
        self.max_ms = self.max_ms.max(ms);
    }

    pub fn add_since(&mut self, t: Instant) {
        self.add(t.elapsed().as_secs_f64() * 1e3);
    }

    fn add_n(&mut self, bin: u32, n: u64) {
        match self.bins.binary_search_by_key(&bin, |&(b, _)| b) {
            Ok(i) => self.bins[i].1 += n,
            Err(i) => self.bins.insert(i, (bin, n)),
        }
    }

    pub fn merge(&mut self, other: &Histogram) {
        for &(b, n) in &other.bins {
            self.add_n(b, n);
        }
        self.count += other.count;
        self.sum_ms += other.sum_ms;
        self.max_ms = self.max_ms.max(other.max_ms);
    }

    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    pub fn mean(&self) -> f64 {
        if self.count == 0 {
            0.0
        } else {
            self.sum_ms / self.count as f64
        }
    }

    /// The q-quantile (0 < q ≤ 1): the middle of the bin holding the ⌈q·n⌉-th smallest step,
    /// never above the exact maximum; 0 for an empty histogram.
    pub fn quantile(&self, q: f64) -> f64 {
        if self.count == 0 {
            return 0.0;
        }
        let rank = ((q * self.count as f64).ceil() as u64).clamp(1, self.count);
        let mut seen = 0;
        for &(b, n) in &self.bins {
            seen += n;
            if seen >= rank {
                return bin_value(b).min(self.max_ms);
            }
        }
        self.max_ms
    }
}

/// What an attempt records: every approach step (sense, perceive, act, step the physics), and
/// of those, the time spent in the grasp source and grasp selection on steps that ran it
/// (steps after the target froze run no network and are not in `source`). The stages split a
/// step: `render` (the wrist camera and its sensor model), `net` (the grasp source's maps, on
/// steps that ran it), `placement` (peaks, pad fit and selection, on the same steps),
/// `control` (the approach's target pose) and `physics` (the resolved-rate controller and
/// MuJoCo's step). Lines written before the stages were recorded read them as empty.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Latency {
    pub step: Histogram,
    pub source: Histogram,
    #[serde(default)]
    pub render: Histogram,
    #[serde(default)]
    pub net: Histogram,
    #[serde(default)]
    pub placement: Histogram,
    #[serde(default)]
    pub control: Histogram,
    #[serde(default)]
    pub physics: Histogram,
}

/// The stages of a step, in the order a step runs them, as the report names them.
pub const STAGES: [&str; 5] = ["render", "net", "placement", "control", "physics"];

impl Latency {
    pub fn merge(&mut self, other: &Latency) {
        self.step.merge(&other.step);
        self.source.merge(&other.source);
        for (a, b) in self.stages_mut().into_iter().zip(other.stages()) {
            a.merge(b);
        }
    }

    /// The stage histograms, in [`STAGES`] order.
    pub fn stages(&self) -> [&Histogram; 5] {
        [&self.render, &self.net, &self.placement, &self.control, &self.physics]
    }

    fn stages_mut(&mut self) -> [&mut Histogram; 5] {
        [&mut self.render, &mut self.net, &mut self.placement, &mut self.control, &mut self.physics]
    }
}

/// p50, p95 and maximum of a histogram, in ms.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Percentiles {
    pub count: u64,
    pub p50: f64,
    pub p95: f64,
    pub max: f64,
}

impl Percentiles {
    pub fn of(h: &Histogram) -> Option<Percentiles> {
        (!h.is_empty()).then(|| Percentiles { count: h.count, p50: h.quantile(0.5), p95: h.quantile(0.95), max: h.max_ms })
    }
}
