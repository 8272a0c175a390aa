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
