//! A whole dataset directory in memory: samples (depth in-painted) and their index entries.
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::cornell::{list, read_sample, Sample, SIDE};
use super::error::{file_err, DataError};
use super::index::{ImageEntry, Index};
use crate::nets::preprocess::inpaint;

#[derive(Debug)]
pub struct Dataset {
    pub root: PathBuf,
    pub index: Option<Index>,
    pub samples: Vec<Sample>,
}

impl Dataset {
    /// Reads every sample under `root`; invalid depth pixels are in-painted once here.
    pub fn load(root: &Path) -> Result<Dataset, DataError> {
        let index = Index::load(root)?;
        let ids = list(root)?;
        if ids.is_empty() {
            return Err(file_err(root, "no samples (expected <prefix>cpos.txt with <prefix>d.tiff or <prefix>.txt)"));
        }
        let samples: Result<Vec<Sample>, DataError> = ids
            .par_iter()
            .map(|id| {
                let mut s = read_sample(root, id)?;
                s.depth = inpaint(&s.depth, SIDE, SIDE);
                Ok(s)
            })
            .collect();
        let samples = samples?;
        if let Some(idx) = &index {
            if let Some(s) = samples.iter().find(|s| idx.entry(&s.id).is_none()) {
                return Err(file_err(&root.join(super::index::INDEX_FILE), format!("has no entry for image '{}'", s.id)));
            }
        }
        Ok(Dataset { root: root.to_path_buf(), index, samples })
    }

    pub fn entry(&self, i: usize) -> Option<&ImageEntry> {
        self.index.as_ref().and_then(|x| x.entry(&self.samples[i].id))
    }

    pub fn len(&self) -> usize {
        self.samples.len()
    }

    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }
}
