//! Train/test splits of a dataset, image-wise or object-wise, both deterministic.
//!
//! Image-wise: every fifth image (by sorted id) is held out. Object-wise: images showing a
//! held-out tool are held out, where the held-out tools are every `unseen` tool and every fifth
//! `seen` tool in catalogue order; object-wise splits need the dataset's `index.json`.
use super::error::{file_err, DataError};
use super::loader::Dataset;
use crate::tools::{self, Split};

/// One image in this many is held out image-wise.
pub const TEST_EVERY: usize = 5;

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SplitKind {
    Image,
    Object,
}

/// Names of the tools object-wise training sets may show: the seen tools but every fifth. Every
/// other name (unseen tools, names not in the catalogue) is held out.
fn training_tools() -> std::collections::HashSet<String> {
    let seen = tools::catalog().into_iter().filter(|t| t.split == Split::Seen);
    seen.enumerate().filter(|(i, _)| i % TEST_EVERY != TEST_EVERY - 1).map(|(_, t)| t.name).collect()
}

/// Indices of the test (`test = true`) or training part of `data`.
pub fn select(data: &Dataset, kind: SplitKind, test: bool) -> Result<Vec<usize>, DataError> {
    let training = if kind == SplitKind::Object { training_tools() } else { Default::default() };
    let mut out = Vec::new();
    for i in 0..data.len() {
        let is_test = match kind {
            SplitKind::Image => i % TEST_EVERY == TEST_EVERY - 1,
            SplitKind::Object => {
                let e = data.entry(i).ok_or_else(|| {
                    file_err(&data.root, "an object-wise split needs index.json (which tools each image shows)")
                })?;
                e.tools.iter().any(|t| !training.contains(&t.tool))
            }
        };
        if is_test == test {
            out.push(i);
        }
    }
    Ok(out)
}

/// Refuses training on images that show unseen tools: those are for test sets only.
pub fn check_trainable(data: &Dataset, indices: &[usize]) -> Result<(), DataError> {
    let unseen: std::collections::HashSet<String> =
        tools::catalog().into_iter().filter(|t| t.split == Split::Unseen).map(|t| t.name).collect();
    for &i in indices {
        if let Some(e) = data.entry(i) {
            if e.split == "unseen" || e.tools.iter().any(|t| unseen.contains(&t.tool)) {
                return Err(file_err(
                    &data.root.join(super::index::INDEX_FILE),
                    format!("image '{}' shows unseen tools, which are for test sets only", e.id),
                ));
            }
        }
    }
    Ok(())
}
