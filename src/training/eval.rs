//! The rectangle (IoU) metric over a dataset: the net's best grasp per image succeeds when it
//! overlaps some ground-truth rectangle with IoU > 0.25 within 30° (GG-CNN's evaluation).
use std::collections::BTreeMap;

use burn::tensor::{Device, Tensor, TensorData};
use serde::Serialize;

use crate::dataset::cornell::SIDE;
use crate::dataset::loader::Dataset;
use crate::dataset::rect::{angle_diff, GraspRect, IOU_THRESHOLD, MAX_ANGLE_DIFF};
use crate::grasp::maps::{find_grasps, PeakParams};
use crate::nets::postprocess::postprocess;
use crate::nets::input::{assemble, rgb_planes, Input};
use crate::nets::registry::AnyNet;
use crate::nets::views::{averaged_maps, Views};

/// GG-CNN's evaluation takes the single best peak (min distance 20 px, threshold 0.2).
pub fn eval_peaks() -> PeakParams {
    PeakParams { min_distance: 20, threshold: 0.2, max_peaks: 1, exclude_border: true }
}

#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct Score {
    pub images: usize,
    pub correct: usize,
    pub accuracy: f64,
}

impl Score {
    fn add(&mut self, ok: bool) {
        self.images += 1;
        self.correct += ok as usize;
        self.accuracy = self.correct as f64 / self.images as f64;
    }
}

#[derive(Clone, Debug, Default, Serialize)]
pub struct EvalReport {
    /// The views of each image whose maps were averaged (`nets::views`).
    pub views: Views,
    /// How many nets' maps were averaged (1: a single net).
    pub nets: usize,
    pub overall: Score,
    /// By the type of the tool the prediction was nearest to.
    pub per_kind: BTreeMap<String, Score>,
    /// Every image the net got wrong, with what was wrong.
    pub misses: Vec<Miss>,
}

/// How a prediction relates to the ground truth.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Verdict {
    pub correct: bool,
    /// The predicted rectangle (None: no quality peak above the threshold).
    pub predicted: Option<GraspRect>,
    /// Index of the ground-truth rectangle whose centre is nearest the prediction's.
    pub nearest: Option<usize>,
    /// That rectangle's centre distance (px) and angle difference (degrees).
    pub nearest_px: f32,
    pub nearest_deg: f32,
    /// Best IoU with any ground-truth rectangle, and best among those within 30°.
    pub best_iou: f32,
    pub best_iou_in_angle: f32,
    /// Wrong only in its opening: with the length (and GG-CNN's breadth, half of it) of a
    /// ground-truth rectangle it would match that rectangle.
    pub width_only: bool,
    /// The highest (blurred) quality anywhere in the image, border included: below the
    /// threshold when there was no grasp for that reason.
    pub best_quality: f32,
}

/// Why a prediction missed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MissCause {
    /// No quality peak above the threshold.
    NoGrasp,
    /// Its place and angle match a ground-truth rectangle, its opening does not.
    WrongWidth,
    /// It overlaps a ground-truth rectangle enough, but at more than 30°.
    WrongAngle,
    /// It overlaps no ground-truth rectangle enough.
    NoOverlap,
}

impl Verdict {
    /// Why it missed (None when it is correct).
    pub fn miss_cause(&self) -> Option<MissCause> {
        match self {
            v if v.correct => None,
            v if v.predicted.is_none() => Some(MissCause::NoGrasp),
            v if v.width_only => Some(MissCause::WrongWidth),
            v if v.best_iou > IOU_THRESHOLD => Some(MissCause::WrongAngle),
            _ => Some(MissCause::NoOverlap),
        }
    }
}

/// An image the net got wrong.
#[derive(Clone, Debug, Serialize)]
pub struct Miss {
    pub image: String,
    pub kind: String,
    #[serde(flatten)]
    pub verdict: Verdict,
}

/// Judges the best grasp of the raw output `[4, side, side]` against `truth`.
pub fn judge(raw: &[f32], truth: &[GraspRect]) -> Verdict {
    let maps = postprocess(raw, SIDE);
    let best_quality = maps.quality.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let Some(g) = find_grasps(&maps, &eval_peaks()).into_iter().next() else {
        return Verdict { correct: false, predicted: None, nearest: None, nearest_px: f32::NAN, nearest_deg: f32::NAN, best_iou: 0.0, best_iou_in_angle: 0.0, width_only: false, best_quality };
    };
    let pred = GraspRect::from_candidate(&g);
    let correct = truth.iter().any(|t| pred.matches(t));
    let width_only = !correct && truth.iter().any(|t| GraspRect { length: t.length, breadth: t.length / 2.0, ..pred }.matches(t));
    let dist = |t: &GraspRect| ((t.row - pred.row).powi(2) + (t.col - pred.col).powi(2)).sqrt();
    let nearest = (0..truth.len()).min_by(|&a, &b| dist(&truth[a]).total_cmp(&dist(&truth[b])));
    let (mut best_iou, mut best_iou_in_angle) = (0.0f32, 0.0f32);
    for t in truth {
        let iou = pred.iou(t);
        best_iou = best_iou.max(iou);
        if angle_diff(pred.angle, t.angle) <= MAX_ANGLE_DIFF {
            best_iou_in_angle = best_iou_in_angle.max(iou);
        }
    }
    let (nearest_px, nearest_deg) =
        nearest.map_or((f32::NAN, f32::NAN), |i| (dist(&truth[i]), angle_diff(pred.angle, truth[i].angle).to_degrees()));
    Verdict { correct, predicted: Some(pred), nearest, nearest_px, nearest_deg, best_iou, best_iou_in_angle, width_only, best_quality }
}

/// Scores `net` (in inference mode, taking `input`) on the images `indices` of `data` that have
/// rectangles; the images must carry colour when `input` uses it (`Dataset::check_colour`).
pub fn evaluate(net: &AnyNet, input: Input, device: &Device, data: &Dataset, indices: &[usize], progress: &dyn Fn(usize)) -> EvalReport {
    evaluate_averaged(1, &|_, x| net.forward(x), Views::One, input, device, data, indices, progress)
}

/// As [`evaluate`], each image's maps averaged over `views` of it and over `nets` nets (of the
/// same input; `forward(k, x)` runs the k-th), as `nets::views::averaged_maps` does.
#[allow(clippy::too_many_arguments)]
pub fn evaluate_averaged(
    nets: usize,
    forward: &dyn Fn(usize, Tensor<4>) -> Tensor<4>,
    views: Views,
    input: Input,
    device: &Device,
    data: &Dataset,
    indices: &[usize],
    progress: &dyn Fn(usize),
) -> EvalReport {
    let mut report = EvalReport { views, nets, ..Default::default() };
    let usable: Vec<usize> = indices.iter().copied().filter(|&i| !data.samples[i].rects.is_empty()).collect();
    // Four images per forward pass, or one image's views.
    let images = (4 / views.count()).max(1);
    let n = SIDE * SIDE;
    for (done, chunk) in usable.chunks(images).enumerate() {
        let mut x = Vec::with_capacity(chunk.len() * input.channels() * n);
        for &i in chunk {
            let s = &data.samples[i];
            let colour = if input.uses_rgb() { rgb_planes(s.rgb.as_deref().expect("colour checked at load"), SIDE) } else { Vec::new() };
            x.extend(assemble(input, &s.depth, &colour, SIDE));
        }
        let y = averaged_maps(x, chunk.len(), input.channels(), SIDE, views, nets, |net, batch, k| {
            let x = Tensor::<4>::from_data(TensorData::new(batch, [k, input.channels(), SIDE, SIDE]), device);
            forward(net, x).into_data().try_into_vec::<f32>().expect("f32 output")
        });
        for (k, &i) in chunk.iter().enumerate() {
            let s = &data.samples[i];
            let verdict = judge(&y[k * 4 * n..(k + 1) * 4 * n], &s.rects);
            let ok = verdict.correct;
            report.overall.add(ok);
            let kind = data
                .entry(i)
                .and_then(|e| verdict.nearest.and_then(|r| e.rect_tools.get(r)).and_then(|&t| e.tools.get(t)))
                .or_else(|| data.entry(i).filter(|e| e.tools.len() == 1).map(|e| &e.tools[0]))
                .map(|t| t.kind.clone())
                .unwrap_or_else(|| if data.index.is_some() { "(no grasp)".into() } else { "all".into() });
            report.per_kind.entry(kind.clone()).or_default().add(ok);
            if !ok {
                report.misses.push(Miss { image: s.id.clone(), kind, verdict });
            }
        }
        progress((done * images + chunk.len()).min(usable.len()));
    }
    report
}

#[cfg(test)]
mod tests {
    use super::{judge, MissCause};
    use crate::dataset::cornell::SIDE;
    use crate::dataset::rect::GraspRect;

    /// Raw net output `[4, SIDE, SIDE]` with one quality blob at (row, col), angle 0 and this
    /// opening in pixels.
    fn one_grasp(row: usize, col: usize, width_px: f32) -> Vec<f32> {
        let n = SIDE * SIDE;
        let mut y = vec![0.0f32; 4 * n];
        for r in row - 3..=row + 3 {
            for c in col - 3..=col + 3 {
                y[r * SIDE + c] = 0.9;
            }
        }
        y[n..2 * n].fill(1.0); // cos 2φ: angle 0
        y[3 * n..].fill(width_px / crate::grasp::maps::WIDTH_SCALE);
        y
    }

    #[test]
    fn a_grasp_right_but_for_its_opening_is_a_width_miss() {
        let truth = [GraspRect { row: 150.0, col: 150.0, angle: 0.0, length: 24.0, breadth: 12.0 }];
        let right = judge(&one_grasp(150, 150, 24.0), &truth);
        assert!(right.correct && !right.width_only && right.miss_cause().is_none(), "{right:?}");
        let wide = judge(&one_grasp(150, 150, 50.0), &truth);
        assert!(!wide.correct && wide.width_only, "{wide:?}");
        assert_eq!(wide.miss_cause(), Some(MissCause::WrongWidth));
        let elsewhere = judge(&one_grasp(150, 200, 24.0), &truth);
        assert_eq!(elsewhere.miss_cause(), Some(MissCause::NoOverlap), "{elsewhere:?}");
    }
}
