//! Import of PyTorch state dicts in the published layouts: GG-CNN / GG-CNN2 (dougsm/ggcnn) and
//! GR-ConvNet (skumra/robotic-grasping's `grconvnet3`), so published weights run in the
//! simulator.
//!
//! GG-CNN's and GR-ConvNet's keys (`conv1.weight`, `res3.bn2.running_var`, `pos_output.weight`,
//! …) match the Burn field names directly (Burn's PyTorch adapter renames a batch norm's
//! `weight`/`bias` to `gamma`/`beta`); GG-CNN2's `features.N.{weight,bias}` map to fields `fN`.
//! Convolutions keep their PyTorch layouts. A batch norm's `num_batches_tracked` counter has no
//! use at inference and is skipped.

use std::path::Path;

use burn::store::{ModuleSnapshot, PytorchStore};
use burn::tensor::Device;

use super::registry::{self, AnyNet, Net};
use super::weights::check_applied;
use super::NetError;

/// Builds net `name` (`ggcnn`, `ggcnn2` or `grconvnet`) with the weights of the PyTorch file at `path`
/// (a `torch.save`d state dict, or a whole pickled model's state under `state_dict`).
pub fn import_pytorch(name: &str, path: &Path, device: &Device) -> Result<Net, NetError> {
    let werr = |msg: String| NetError::Weights { path: path.to_path_buf(), msg };
    if !path.exists() {
        return Err(NetError::Io {
            path: path.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
        });
    }
    let mut net = registry::build(name, device, 0)?;
    let mut store = PytorchStore::from_file(path)
        .map_indices_contiguous(false)
        .allow_partial(true)
        .with_key_remapping(r"^module\.", "")
        .with_key_remapping(r"^features\.(\d+)\.", "f$1.");
    let mut r = match &mut net.model {
        AnyNet::Ggcnn(m) => m.load_from(&mut store),
        AnyNet::Ggcnn2(m) => m.load_from(&mut store),
        AnyNet::GrConvNet(m) => m.load_from(&mut store),
        AnyNet::Hggcnn(_) | AnyNet::Regressor(_) => {
            return Err(werr(format!("PyTorch import covers ggcnn, ggcnn2 and grconvnet, not '{name}'")));
        }
    }
    .map_err(|e| werr(format!("cannot read PyTorch state dict: {e}")))?;
    r.unused.retain(|k| !k.ends_with("num_batches_tracked"));
    check_applied(path, &r)?;
    Ok(net)
}
