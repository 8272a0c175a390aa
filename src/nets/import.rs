//! Import of the original GG-CNN / GG-CNN2 PyTorch state dicts (dougsm/ggcnn layout), so the
//! published pretrained weights run in the simulator.
//!
//! GG-CNN's keys (`conv1.weight`, `convt3.bias`, `pos_output.weight`, …) match the Burn field
//! names directly; GG-CNN2's `features.N.{weight,bias}` map to fields `fN`. Both nets have only
//! convolutions, whose PyTorch layouts the Burn modules use as they are.

use std::path::Path;

use burn::store::{ModuleSnapshot, PytorchStore};
use burn::tensor::Device;

use super::registry::{self, AnyNet, Net};
use super::weights::check_applied;
use super::NetError;

/// Builds net `name` (`ggcnn` or `ggcnn2`) with the weights of the PyTorch file at `path`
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
    let r = match &mut net.model {
        AnyNet::Ggcnn(m) => m.load_from(&mut store),
        AnyNet::Ggcnn2(m) => m.load_from(&mut store),
        AnyNet::Hggcnn(_) => {
            return Err(werr(format!("PyTorch import covers ggcnn and ggcnn2, not '{name}'")));
        }
    }
    .map_err(|e| werr(format!("cannot read PyTorch state dict: {e}")))?;
    check_applied(path, &r)?;
    Ok(net)
}
