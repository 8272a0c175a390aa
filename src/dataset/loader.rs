//! A whole dataset directory in memory: samples (depth in-painted) and their index entries.
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::cornell::{self, Sample, SIDE};
use super::jacquard;
use super::error::{file_err, DataError};
use super::index::{ImageEntry, Index};
use crate::nets::preprocess::inpaint;

/// Which on-disk layout a dataset directory uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// `<id>d.tiff` (or `<id>.txt`), `<id>r.png`, `<id>cpos.txt`: ours and the real Cornell set.
    Cornell,
    /// `<id>_perfect_depth.tiff`, `<id>_RGB.png`, `<id>_grasps.txt`.
    Jacquard,
}

impl Layout {
    fn read_sample(self, root: &Path, id: &str) -> Result<Sample, DataError> {
        match self {
            Layout::Cornell => cornell::read_sample(root, id),
            Layout::Jacquard => jacquard::read_sample(root, id),
        }
    }

    /// Every file a written sample may have.
    pub fn paths(self, root: &Path, id: &str) -> Vec<PathBuf> {
        match self {
            Layout::Cornell => vec![cornell::depth_path(root, id), cornell::rgb_path(root, id), cornell::cpos_path(root, id)],
            Layout::Jacquard => jacquard::paths(root, id),
        }
    }

    fn rgb_path(self, root: &Path, id: &str) -> PathBuf {
        match self {
            Layout::Cornell => cornell::rgb_path(root, id),
            Layout::Jacquard => jacquard::rgb_path(root, id),
        }
    }
}

#[derive(Debug)]
pub struct Dataset {
    pub root: PathBuf,
    pub layout: Layout,
    pub index: Option<Index>,
    pub samples: Vec<Sample>,
    /// Per sample, its position in `index.images`.
    entry_of: Vec<Option<usize>>,
}

impl Dataset {
    /// Reads every sample under `root` (Cornell layout, or Jacquard's where it has
    /// `_grasps.txt` files); invalid depth pixels are in-painted once here.
    pub fn load(root: &Path) -> Result<Dataset, DataError> {
        let index = Index::load(root)?;
        let files = cornell::files(root)?;
        let mut layout = Layout::Cornell;
        let mut ids = cornell::list(&files);
        if ids.is_empty() {
            ids = jacquard::list(&files);
            layout = Layout::Jacquard;
        }
        if ids.is_empty() {
            return Err(file_err(
                root,
                "no samples (expected <prefix>cpos.txt with <prefix>d.tiff or <prefix>.txt, or Jacquard's <prefix>_grasps.txt)",
            ));
        }
        let samples: Result<Vec<Sample>, DataError> = ids
            .par_iter()
            .map(|id| {
                let mut s = layout.read_sample(root, id)?;
                s.depth = inpaint(&s.depth, SIDE, SIDE);
                Ok(s)
            })
            .collect();
        let samples = samples?;
        let mut entry_of = vec![None; samples.len()];
        if let Some(idx) = &index {
            let pos: std::collections::HashMap<&str, usize> = idx.images.iter().enumerate().map(|(i, e)| (e.id.as_str(), i)).collect();
            for (slot, s) in entry_of.iter_mut().zip(&samples) {
                *slot = Some(*pos.get(s.id.as_str()).ok_or_else(|| {
                    file_err(&root.join(super::index::INDEX_FILE), format!("has no entry for image '{}'", s.id))
                })?);
            }
        }
        Ok(Dataset { root: root.to_path_buf(), layout, index, samples, entry_of })
    }

    /// An error naming the first image without the colour image (`<id>r.png`) `input` needs.
    pub fn check_colour(&self, input: crate::nets::Input) -> Result<(), DataError> {
        if !input.uses_rgb() {
            return Ok(());
        }
        match self.samples.iter().find(|s| s.rgb.is_none()) {
            Some(s) => Err(file_err(
                &self.layout.rgb_path(&self.root, &s.id),
                format!("missing: {input} input needs the colour image of every sample (generate with sim dataset --rgb)"),
            )),
            None => Ok(()),
        }
    }

    /// Drops every label whose physics check held in fewer than `min` of its tries, as if the
    /// set had been made with `sim dataset --verify-min min`; returns (kept, dropped). Only a
    /// verified set records its labels' shares.
    pub fn keep_labels_held(&mut self, min: f64) -> Result<(usize, usize), DataError> {
        let shares = self.checked_shares("--min-label-quality")?;
        let (mut kept, mut dropped) = (0, 0);
        for (s, q) in self.samples.iter_mut().zip(shares) {
            let keep: Vec<bool> = q.iter().map(|&q| q >= min).collect();
            retain_marked(&mut s.rects, &keep);
            retain_marked(&mut s.rect_quality, &keep); // empty unless qualities were set
            kept += s.rects.len();
            dropped += keep.len() - s.rects.len();
        }
        Ok((kept, dropped))
    }

    /// Sets each label's quality target to the share of the physics checker's tries it held
    /// (verified sets only), instead of 1.
    pub fn quality_from_checks(&mut self) -> Result<(), DataError> {
        let shares = self.checked_shares("--quality-target held")?;
        for (s, q) in self.samples.iter_mut().zip(shares) {
            s.rect_quality = q.iter().map(|&q| q as f32).collect();
        }
        Ok(())
    }

    /// Per sample, its labels' shares of held tries, as the index records them.
    fn checked_shares(&self, option: &str) -> Result<Vec<Vec<f64>>, DataError> {
        let index_path = self.root.join(super::index::INDEX_FILE);
        let Some(index) = self.index.as_ref().filter(|i| i.verify.is_some()) else {
            return Err(file_err(&index_path, format!("records no label qualities: {option} needs a physics-verified set (sim dataset --verify)")));
        };
        self.samples
            .iter()
            .zip(&self.entry_of)
            .map(|(s, slot)| {
                let e = &index.images[slot.expect("a verified set's index has every sample")];
                if e.rect_quality.len() != s.rects.len() {
                    return Err(file_err(
                        &index_path,
                        format!("image '{}': {} label qualities for {} rectangles in its cpos.txt", s.id, e.rect_quality.len(), s.rects.len()),
                    ));
                }
                Ok(e.rect_quality.clone())
            })
            .collect()
    }

    pub fn entry(&self, i: usize) -> Option<&ImageEntry> {
        Some(&self.index.as_ref()?.images[self.entry_of[i]?])
    }

    pub fn len(&self) -> usize {
        self.samples.len()
    }

    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }
}

/// Keeps the items whose mark is set (an empty `items` stays empty).
fn retain_marked<T>(items: &mut Vec<T>, keep: &[bool]) {
    let mut k = keep.iter();
    items.retain(|_| *k.next().expect("one mark per item"));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::rect::GraspRect;

    fn set(verified: bool, qualities: Vec<f64>, rects: usize) -> Dataset {
        let rect = GraspRect { row: 10.0, col: 10.0, angle: 0.0, length: 20.0, breadth: 10.0 };
        let entry = serde_json::json!({
            "id": "s0v0", "scene_seed": 0, "view": 0, "camera_height": 0.4, "split": "seen", "tools": [],
            "rect_tools": vec![0; rects], "rect_quality": qualities, "checked": false, "rejected": 0,
        });
        let mut index = serde_json::json!({
            "format": 1, "scene": "single", "seed": 0, "split": "seen", "views_per_scene": 1,
            "check": { "every": 0, "checked": 0, "rejected": 0 }, "images": [entry],
        });
        if verified {
            index["verify"] = serde_json::json!({ "candidates": 3, "placed": 3, "kept": 3, "tries": 9, "unstable": 0 });
        }
        Dataset {
            root: PathBuf::from("set"),
            layout: Layout::Cornell,
            index: Some(serde_json::from_value(index).unwrap()),
            samples: vec![Sample { id: "s0v0".into(), depth: Vec::new(), rgb: None, rects: (0..rects).map(|k| GraspRect { row: k as f32, ..rect }).collect(), rect_quality: Vec::new() }],
            entry_of: vec![Some(0)],
        }
    }

    #[test]
    fn labels_held_less_often_than_asked_are_dropped_in_order() {
        let mut d = set(true, vec![1.0, 2.0 / 3.0, 1.0], 3);
        assert_eq!(d.keep_labels_held(1.0).unwrap(), (2, 1));
        assert_eq!(d.samples[0].rects.iter().map(|r| r.row).collect::<Vec<_>>(), vec![0.0, 2.0]);
        let mut d = set(true, vec![1.0, 2.0 / 3.0, 1.0], 3);
        assert_eq!(d.keep_labels_held(0.6).unwrap(), (3, 0));
    }

    #[test]
    fn quality_targets_are_the_shares_held_and_follow_a_filter() {
        let mut d = set(true, vec![0.6, 0.8, 1.0], 3);
        d.quality_from_checks().unwrap();
        assert_eq!(d.samples[0].rect_quality, vec![0.6, 0.8, 1.0]);
        assert_eq!(d.keep_labels_held(0.7).unwrap(), (2, 1));
        let s = &d.samples[0];
        assert_eq!((s.rects[0].row, s.quality_of(0), s.rects[1].row, s.quality_of(1)), (1.0, 0.8, 2.0, 1.0));
        let e = set(false, Vec::new(), 1).quality_from_checks().unwrap_err().to_string();
        assert!(e.contains("--quality-target held"), "{e}");
    }

    #[test]
    fn a_set_without_label_qualities_is_refused_by_name() {
        let e = set(false, Vec::new(), 2).keep_labels_held(1.0).unwrap_err().to_string();
        assert!(e.contains("index.json") && e.contains("--verify"), "{e}");
        let e = set(true, vec![1.0], 2).keep_labels_held(1.0).unwrap_err().to_string();
        assert!(e.contains("s0v0") && e.contains("1 label qualities for 2"), "{e}");
    }
}
