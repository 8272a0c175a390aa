//! Weight files: burnpack records carrying the net's name, configuration and a format version.

use std::path::{Path, PathBuf};

use burn::store::burn_pack::Reader;
use burn::store::{ApplyError, ApplyResult, BurnpackStore, ModuleSnapshot};
use burn::tensor::Device;

use super::input::Input;
use super::registry::{self, AnyNet, Net, NetConfig};
use super::NetError;

/// Version of the metadata layout below; bump on incompatible changes.
pub const FORMAT_VERSION: &str = "1";
const KEY_FORMAT: &str = "graspsim_format";
const KEY_NET: &str = "graspsim_net";
const KEY_CONFIG: &str = "graspsim_config";
/// The input modality; files without it (all before it existed) are depth nets.
const KEY_INPUT: &str = "graspsim_input";
/// The sensor(s) the training images came from; absent in files written before the sensor model.
const KEY_TRAINED_ON: &str = "graspsim_trained_on";

fn werr(path: &Path, msg: impl Into<String>) -> NetError {
    NetError::Weights { path: path.to_path_buf(), msg: msg.into() }
}

/// Writes `net` to `path` (overwriting), tagged with its name, configuration and format version.
pub fn save(net: &Net, path: &Path) -> Result<(), NetError> {
    save_tagged(&net.model, &net.name, &net.config, net.input, net.trained_on.as_deref(), path)
}

/// Writes `model` tagged as net `name` with configuration `config` and input `input` (which
/// should describe it). The file is written beside `path` and renamed over it, so a kill
/// mid-write leaves the previous file whole.
pub fn save_tagged(model: &AnyNet, name: &str, config: &NetConfig, input: Input, trained_on: Option<&str>, path: &Path) -> Result<(), NetError> {
    let config = serde_json::to_string(config).expect("NetConfig serialises");
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(path.file_name().unwrap_or_default());
    tmp_name.push(".tmp");
    let tmp = path.with_file_name(tmp_name);
    crate::files::create_parent(path).map_err(|e| werr(path, format!("cannot write: {e}")))?;
    let mut store = BurnpackStore::from_file(&tmp)
        .auto_extension(false)
        .overwrite(true)
        .metadata(KEY_FORMAT, FORMAT_VERSION)
        .metadata(KEY_NET, name)
        .metadata(KEY_CONFIG, config)
        .metadata(KEY_INPUT, input.as_str());
    if let Some(s) = trained_on {
        store = store.metadata(KEY_TRAINED_ON, s);
    }
    let r = match model {
        AnyNet::Ggcnn(m) => m.save_into(&mut store),
        AnyNet::Ggcnn2(m) => m.save_into(&mut store),
        AnyNet::Hggcnn(m) => m.save_into(&mut store),
        AnyNet::GrConvNet(m) => m.save_into(&mut store),
        AnyNet::Regressor(m) => m.save_into(&mut store),
    };
    r.map_err(|e| werr(path, format!("cannot write: {e}")))?;
    std::fs::rename(&tmp, path).map_err(|e| werr(path, format!("cannot write: {e}")))
}

/// What a weight file says about its net.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    pub name: String,
    pub config: NetConfig,
    pub input: Input,
    pub trained_on: Option<String>,
}

/// Name, configuration and input stored in a weight file.
pub fn read_header(path: &Path) -> Result<Header, NetError> {
    if !path.exists() {
        return Err(NetError::Io {
            path: path.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
        });
    }
    let reader = Reader::from_file_exact(path)
        .map_err(|e| werr(path, format!("not a readable burnpack file (truncated or corrupt?): {e}")))?;
    let meta = reader.metadata();
    match meta.get(KEY_FORMAT).map(String::as_str) {
        Some(FORMAT_VERSION) => {}
        Some(v) => return Err(werr(path, format!("format version {v}, this build reads {FORMAT_VERSION}"))),
        None => return Err(werr(path, "no graspsim metadata (not written by graspsim?)")),
    }
    let name = meta.get(KEY_NET).cloned().ok_or_else(|| werr(path, "metadata lacks the net name"))?;
    let cfg = meta.get(KEY_CONFIG).ok_or_else(|| werr(path, "metadata lacks the net configuration"))?;
    let cfg: NetConfig =
        serde_json::from_str(cfg).map_err(|e| werr(path, format!("bad net configuration: {e}")))?;
    let input = match meta.get(KEY_INPUT) {
        None => Input::Depth,
        Some(s) => [Input::Depth, Input::Rgb, Input::Rgbd]
            .into_iter()
            .find(|i| i.as_str() == s)
            .ok_or_else(|| werr(path, format!("unknown input '{s}' (depth, rgb or rgbd)")))?,
    };
    Ok(Header { name, config: cfg, input, trained_on: meta.get(KEY_TRAINED_ON).cloned() })
}

/// Turns an apply result into an error naming the first problem, if any.
pub(crate) fn check_applied(path: &Path, r: &ApplyResult) -> Result<(), NetError> {
    if let Some(e) = r.errors.first() {
        return Err(match e {
            ApplyError::ShapeMismatch { path: t, expected, found } => NetError::ShapeMismatch {
                path: path.to_path_buf(),
                tensor: t.clone(),
                expected: expected.to_vec(),
                found: found.to_vec(),
            },
            other => werr(path, other.to_string()),
        });
    }
    if let Some((t, _)) = r.missing.first() {
        return Err(werr(path, format!("tensor '{t}' missing ({} missing in all)", r.missing.len())));
    }
    if let Some(t) = r.unused.first() {
        return Err(werr(path, format!("unexpected tensor '{t}' ({} unused in all)", r.unused.len())));
    }
    Ok(())
}

/// Compares every tensor the net expects with the file's, before anything is loaded.
fn check_shapes(model: &AnyNet, path: &Path) -> Result<(), NetError> {
    let expected = match model {
        AnyNet::Ggcnn(m) => m.collect(None, None, false),
        AnyNet::Ggcnn2(m) => m.collect(None, None, false),
        AnyNet::Hggcnn(m) => m.collect(None, None, false),
        AnyNet::GrConvNet(m) => m.collect(None, None, false),
        AnyNet::Regressor(m) => m.collect(None, None, false),
    };
    let reader = Reader::from_file_exact(path)
        .map_err(|e| werr(path, format!("not a readable burnpack file (truncated or corrupt?): {e}")))?;
    let found: std::collections::HashMap<String, Vec<usize>> = reader
        .into_tensors()
        .map_err(|e| werr(path, format!("cannot list tensors (truncated or corrupt?): {e}")))?
        .into_iter()
        .map(|t| (t.name.clone(), t.shape.to_vec()))
        .collect();
    for t in &expected {
        match found.get(&t.name) {
            None => return Err(werr(path, format!("tensor '{}' missing", t.name))),
            Some(f) if *f != t.shape.to_vec() => {
                return Err(NetError::ShapeMismatch {
                    path: path.to_path_buf(),
                    tensor: t.name.clone(),
                    expected: t.shape.to_vec(),
                    found: f.clone(),
                })
            }
            Some(_) => {}
        }
    }
    if found.len() != expected.len() {
        return Err(werr(path, format!("file holds {} tensors, net expects {}", found.len(), expected.len())));
    }
    Ok(())
}

fn apply(model: &mut AnyNet, store: &mut BurnpackStore, path: &Path) -> Result<(), NetError> {
    let r = match model {
        AnyNet::Ggcnn(m) => m.load_from(store),
        AnyNet::Ggcnn2(m) => m.load_from(store),
        AnyNet::Hggcnn(m) => m.load_from(store),
        AnyNet::GrConvNet(m) => m.load_from(store),
        AnyNet::Regressor(m) => m.load_from(store),
    }
    .map_err(|e| werr(path, format!("cannot read tensors (truncated or corrupt?): {e}")))?;
    check_applied(path, &r)
}

/// Loads the weights at `path` into net `name`, checking that the file was made for it; the
/// net takes the input the file records.
pub fn load(name: &str, path: &Path, device: &Device) -> Result<Net, NetError> {
    let expected_cfg = registry::config(name)?;
    let Header { name: found, config: cfg, input, trained_on } = read_header(path)?;
    if found != name {
        return Err(NetError::WrongNet { path: path.to_path_buf(), expected: name.into(), found });
    }
    if cfg != expected_cfg {
        return Err(werr(path, format!("configuration {cfg:?} differs from net '{name}': {expected_cfg:?}")));
    }
    let mut net = registry::build_for(name, input, device, 0)?;
    check_shapes(&net.model, path)?;
    let mut store = BurnpackStore::from_file(path).auto_extension(false).validate(true);
    apply(&mut net.model, &mut store, path)?;
    net.trained_on = trained_on;
    Ok(net)
}

/// The default weight file for a net inside `dir` (e.g. `weights/ggcnn.bpk`).
pub fn default_path(dir: &Path, name: &str) -> PathBuf {
    dir.join(format!("{name}.bpk"))
}

