//! Backend selection: Burn's CPU backend (flex) always, wgpu behind the `wgpu` cargo feature.

use burn::tensor::Device;

use super::NetError;

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Backend {
    Cpu,
    Wgpu,
}

impl std::str::FromStr for Backend {
    type Err = NetError;
    fn from_str(s: &str) -> Result<Self, NetError> {
        match s {
            "cpu" => Ok(Backend::Cpu),
            "wgpu" => Ok(Backend::Wgpu),
            _ => Err(NetError::UnknownBackend(s.to_string())),
        }
    }
}

impl Backend {
    pub fn name(self) -> &'static str {
        match self {
            Backend::Cpu => "cpu",
            Backend::Wgpu => "wgpu",
        }
    }

    /// The device for this backend, or a clear error when it is not compiled in.
    pub fn device(self) -> Result<Device, NetError> {
        match self {
            // flex beat ndarray 1.5–40× on these nets (shared/notes/burn-0.22.md), so it is the
            // only CPU backend compiled in.
            Backend::Cpu => Ok(Device::flex()),
            Backend::Wgpu => wgpu_device(),
        }
    }
}

#[cfg(feature = "wgpu")]
fn wgpu_device() -> Result<Device, NetError> {
    // Adapter acquisition panics when no Vulkan/GL driver exists; turn that into an error.
    std::panic::catch_unwind(|| {
        let d = Device::wgpu(burn::tensor::DeviceKind::default());
        let _ = burn::tensor::Tensor::<1>::zeros([1], &d).into_data();
        d
    })
    .map_err(|_| {
        NetError::BackendUnavailable(
            "wgpu".into(),
            "no wgpu adapter (install mesa-vulkan-drivers for lavapipe)".into(),
        )
    })
}

#[cfg(not(feature = "wgpu"))]
fn wgpu_device() -> Result<Device, NetError> {
    Err(NetError::BackendUnavailable(
        "wgpu".into(),
        "rebuild with `cargo build --release --features wgpu`".into(),
    ))
}
