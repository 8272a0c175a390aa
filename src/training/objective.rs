//! The training objective: GG-CNN's four MSE losses, plus the encoder–decoder variants of the
//! grasp-detection autoencoder study as options, all acting on the net's bottleneck
//! (`AnyNet::encode`):
//! - denoising: Gaussian noise (in normalised depth units) on the input, clean targets;
//! - contractive: λ · ‖enc(x + ε) − enc(x)‖² / σ², a one-sample stochastic estimate of the
//!   encoder Jacobian's squared Frobenius norm (ε ~ N(0, σ²) per pixel);
//! - sparse: λ · mean |enc(x)| (an L1 activation penalty);
//! - VAE bottleneck: the code is the posterior mean of a Gaussian with fixed standard deviation
//!   `VAE_SIGMA`; training decodes a sample from it and adds β · KL to a unit Gaussian, which for a
//!   fixed variance is β · ½ mean(μ²) up to a constant. Inference decodes the mean. (A learned
//!   variance would need an extra head and a different weight layout; this keeps every net's
//!   weights interchangeable between variants.)
//!
//! The single-grasp regressor has no map decoder: its objective is the paper's rectangle loss
//! (`regressor::loss`) on one rectangle per image; of the options only denoising applies.
use burn::tensor::{Distribution, Tensor};
use serde::{Deserialize, Serialize};

use super::batch::Batch;
use crate::nets::registry::AnyNet;
use crate::nets::regressor;
use crate::nets::train::{weighted_loss, WidthLoss};

/// Noise scale of the contractive estimate, normalised depth units.
pub const CONTRACTIVE_SIGMA: f64 = 0.01;
/// Posterior standard deviation of the VAE bottleneck.
pub const VAE_SIGMA: f64 = 0.1;

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Penalties {
    pub denoise: f32,
    pub contractive: f32,
    pub sparse: f32,
    pub vae: f32,
}

impl Penalties {
    pub fn any_code_term(&self) -> bool {
        self.contractive > 0.0 || self.sparse > 0.0 || self.vae > 0.0
    }
}

/// The loss to minimise for one batch; `width` is the width map's term (its default: GG-CNN's
/// loss; the regressor has its own).
pub fn objective(model: &AnyNet, batch: Batch, p: &Penalties, width: WidthLoss) -> Tensor<1> {
    let Batch { input: x, maps: target, rect } = batch;
    let x = if p.denoise > 0.0 {
        let noise = Tensor::random(x.shape(), Distribution::Normal(0.0, p.denoise as f64), &x.device());
        x + noise
    } else {
        x
    };
    if let AnyNet::Regressor(m) = model {
        return regressor::loss(m.regress(x), rect);
    }
    if !p.any_code_term() {
        return weighted_loss(model.forward(x), target, width);
    }
    let code = model.encode(x.clone());
    let decoded_from = if p.vae > 0.0 {
        code.clone() + Tensor::random(code.shape(), Distribution::Normal(0.0, VAE_SIGMA), &code.device())
    } else {
        code.clone()
    };
    let mut l = weighted_loss(model.decode(decoded_from), target, width);
    if p.sparse > 0.0 {
        l = l + code.clone().abs().mean().mul_scalar(p.sparse);
    }
    if p.vae > 0.0 {
        l = l + (code.clone() * code.clone()).mean().mul_scalar(0.5 * p.vae);
    }
    if p.contractive > 0.0 {
        let eps = Tensor::random(x.shape(), Distribution::Normal(0.0, CONTRACTIVE_SIGMA), &x.device());
        let d = model.encode(x + eps) - code;
        let n = d.dims()[0] as f64;
        let sq = (d.clone() * d).sum().div_scalar(n * CONTRACTIVE_SIGMA * CONTRACTIVE_SIGMA);
        l = l + sq.mul_scalar(p.contractive);
    }
    l
}
