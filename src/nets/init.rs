//! Seeded, backend-independent parameter initialisation.
//!
//! Parameters are drawn on the host from a ChaCha stream and uploaded, so the same seed gives
//! bit-identical weights on every backend (what the CPU/wgpu equivalence tests rely on).

use burn::module::Param;
use burn::tensor::{Device, Tensor, TensorData};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A seeded source of initial parameter values.
pub struct Init {
    rng: ChaCha8Rng,
    device: Device,
}

impl Init {
    pub fn new(seed: u64, device: &Device) -> Self {
        Self {
            rng: ChaCha8Rng::seed_from_u64(seed),
            device: device.clone(),
        }
    }

    pub fn device(&self) -> &Device {
        &self.device
    }

    /// PyTorch's default for conv layers: U(-1/sqrt(fan_in), 1/sqrt(fan_in)).
    pub fn uniform<const D: usize>(&mut self, shape: [usize; D], fan_in: usize) -> Param<Tensor<D>> {
        let bound = 1.0 / (fan_in.max(1) as f32).sqrt();
        let n: usize = shape.iter().product();
        let v: Vec<f32> = (0..n).map(|_| self.rng.gen_range(-bound..bound)).collect();
        Param::from_tensor(Tensor::from_data(TensorData::new(v, shape), &self.device))
    }

    pub fn constant<const D: usize>(&mut self, shape: [usize; D], value: f32) -> Param<Tensor<D>> {
        let n: usize = shape.iter().product();
        Param::from_tensor(Tensor::from_data(TensorData::new(vec![value; n], shape), &self.device))
    }
}
