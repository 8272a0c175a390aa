//! Parameter-holding layers. Field names (`weight`, `bias`) and weight layouts follow PyTorch so
//! that dougsm/ggcnn state dicts map onto them one to one.

use burn::module::{Module, Param};
use burn::nn::BatchNorm;
use burn::tensor::Tensor;

use super::frozen;
use super::init::Init;
use super::ops;

/// 2-D convolution, weight `[out, in, k, k]`.
#[derive(Module, Debug)]
pub struct Conv {
    pub weight: Param<Tensor<4>>,
    pub bias: Param<Tensor<1>>,
    pub stride: usize,
    pub padding: usize,
    pub dilation: usize,
}

impl Conv {
    pub fn new(init: &mut Init, cin: usize, cout: usize, k: usize, stride: usize, padding: usize) -> Self {
        Self::dilated(init, cin, cout, k, stride, padding, 1)
    }

    pub fn dilated(
        init: &mut Init,
        cin: usize,
        cout: usize,
        k: usize,
        stride: usize,
        padding: usize,
        dilation: usize,
    ) -> Self {
        let fan_in = cin * k * k;
        Self {
            weight: init.uniform([cout, cin, k, k], fan_in),
            bias: init.uniform([cout], fan_in),
            stride,
            padding,
            dilation,
        }
    }

    pub fn forward(&self, x: Tensor<4>, relu: bool) -> Tensor<4> {
        frozen::layer(self.weight.id, || ops::conv2d(x, self.weight.val(), self.bias.val(), self.spec(relu)))
    }

    fn spec(&self, relu: bool) -> ops::ConvSpec {
        ops::ConvSpec { stride: self.stride, padding: self.padding, dilation: self.dilation, relu }
    }

    pub fn out_size(&self, n: usize) -> usize {
        let k = self.weight.lazy_shape()[2];
        (n + 2 * self.padding - self.dilation * (k - 1) - 1) / self.stride + 1
    }

    /// Multiply-accumulates for an `h`×`w` input.
    pub fn macs(&self, h: usize, w: usize) -> u64 {
        let d = self.weight.lazy_shape().dims::<4>();
        (d[0] * d[1] * d[2] * d[3] * self.out_size(h) * self.out_size(w)) as u64
    }
}

/// Fully connected layer, weight `[out, in]` (PyTorch layout).
#[derive(Module, Debug)]
pub struct Fc {
    pub weight: Param<Tensor<2>>,
    pub bias: Param<Tensor<1>>,
}

impl Fc {
    pub fn new(init: &mut Init, cin: usize, cout: usize) -> Self {
        Self { weight: init.uniform([cout, cin], cin), bias: init.uniform([cout], cin) }
    }

    pub fn forward(&self, x: Tensor<2>) -> Tensor<2> {
        let [o] = self.bias.dims();
        ops::linear(x, self.weight.val()) + self.bias.val().reshape([1, o])
    }

    /// Multiply-accumulates per sample.
    pub fn macs(&self) -> u64 {
        self.weight.lazy_shape().num_elements() as u64
    }
}

/// 2-D transposed convolution, weight `[in, out, k, k]` (PyTorch layout).
#[derive(Module, Debug)]
pub struct ConvT {
    pub weight: Param<Tensor<4>>,
    pub bias: Param<Tensor<1>>,
    pub stride: usize,
    pub padding: usize,
    pub output_padding: usize,
}

impl ConvT {
    pub fn new(
        init: &mut Init,
        cin: usize,
        cout: usize,
        k: usize,
        stride: usize,
        padding: usize,
        output_padding: usize,
    ) -> Self {
        // PyTorch computes fan_in of a transposed conv from weight dim 1 (= out channels).
        let fan_in = cout * k * k;
        Self {
            weight: init.uniform([cin, cout, k, k], fan_in),
            bias: init.uniform([cout], fan_in),
            stride,
            padding,
            output_padding,
        }
    }

    pub fn forward(&self, x: Tensor<4>, relu: bool) -> Tensor<4> {
        ops::conv_transpose2d(
            x,
            self.weight.val(),
            self.bias.val(),
            ops::ConvTSpec {
                stride: self.stride,
                padding: self.padding,
                output_padding: self.output_padding,
                relu,
            },
        )
    }

    /// Like `forward`, but the result may extend past its valid top-left `[h, w]` (returned);
    /// feed it to [`fused_heads_valid`].
    pub fn forward_loose(&self, x: Tensor<4>, relu: bool) -> (Tensor<4>, [usize; 2]) {
        ops::conv_transpose2d_loose(
            x,
            self.weight.val(),
            self.bias.val(),
            ops::ConvTSpec {
                stride: self.stride,
                padding: self.padding,
                output_padding: self.output_padding,
                relu,
            },
        )
    }

    pub fn out_size(&self, n: usize) -> usize {
        let k = self.weight.lazy_shape()[2];
        (n - 1) * self.stride + k + self.output_padding - 2 * self.padding
    }

    /// Multiply-accumulates for an `h`×`w` input (each input pixel meets every tap once).
    pub fn macs(&self, h: usize, w: usize) -> u64 {
        let d = self.weight.lazy_shape().dims::<4>();
        (d[0] * d[1] * d[2] * d[3] * h * w) as u64
    }
}

/// `bn(conv(x))`, then ReLU on request. At inference on the fast paths the batch norm is folded
/// into the convolution's weights and bias, so it costs no pass of its own and the ReLU fuses
/// (ONNX Runtime does the same); in training and on the stock path it runs as written.
pub fn conv_bn(conv: &Conv, bn: &BatchNorm, x: Tensor<4>, relu: bool) -> Tensor<4> {
    if folds(&x) {
        return frozen::layer(conv.weight.id, || {
            let (w, b) = frozen::derive("batch-norm-folded", conv.weight.lazy_shape().dims(), || {
                let (scale, shift) = inference_fold(bn);
                let [co] = scale.dims();
                (conv.weight.val() * scale.clone().reshape([co, 1, 1, 1]), conv.bias.val() * scale + shift)
            });
            ops::conv2d(x, w, b, conv.spec(relu))
        });
    }
    ops::batch_norm(bn, conv.forward(x, false), relu)
}

/// [`conv_bn`] for a transposed convolution (weight `[in, out, k, k]`: scaled along `out`).
pub fn convt_bn(convt: &ConvT, bn: &BatchNorm, x: Tensor<4>, relu: bool) -> Tensor<4> {
    if folds(&x) {
        let (scale, shift) = inference_fold(bn);
        let [co] = scale.dims();
        let w = convt.weight.val() * scale.clone().reshape([1, co, 1, 1]);
        let b = convt.bias.val() * scale + shift;
        let spec = ops::ConvTSpec { stride: convt.stride, padding: convt.padding, output_padding: convt.output_padding, relu };
        return ops::conv_transpose2d(x, w, b, spec);
    }
    ops::batch_norm(bn, convt.forward(x, false), relu)
}

/// Whether a batch norm after a convolution of `x` is folded into it: at inference on the fast paths.
fn folds(x: &Tensor<4>) -> bool {
    ops::fast() && !x.device().is_autodiff()
}

/// A batch norm at inference as `y = scale · x + shift` per channel.
fn inference_fold(bn: &BatchNorm) -> (Tensor<1>, Tensor<1>) {
    let scale = bn.gamma.val() / bn.running_var.value().add_scalar(bn.epsilon).sqrt();
    let shift = bn.beta.val() - bn.running_mean.value() * scale.clone();
    (scale, shift)
}

/// What a MAC count needs of a layer: its cost on an input and its output size.
pub trait Sized2d {
    fn macs(&self, h: usize, w: usize) -> u64;
    fn out_size(&self, n: usize) -> usize;
}

impl Sized2d for Conv {
    fn macs(&self, h: usize, w: usize) -> u64 {
        Conv::macs(self, h, w)
    }
    fn out_size(&self, n: usize) -> usize {
        Conv::out_size(self, n)
    }
}

impl Sized2d for ConvT {
    fn macs(&self, h: usize, w: usize) -> u64 {
        ConvT::macs(self, h, w)
    }
    fn out_size(&self, n: usize) -> usize {
        ConvT::out_size(self, n)
    }
}

/// Multiply-accumulates of `layers` run one after another on a `size` input; `size` becomes
/// the last one's output size.
pub fn chain_macs<L: Sized2d>(layers: &[&L], size: &mut [usize; 2]) -> u64 {
    layers.iter().fold(0, |m, l| {
        let macs = l.macs(size[0], size[1]);
        *size = size.map(|n| l.out_size(n));
        m + macs
    })
}

/// Runs several 1-channel heads that share an input as one convolution: their weights are
/// concatenated along the output dimension (cheap, and differentiable, so training sees
/// the same fused op). Four separate heads cost ~4x one fused head.
pub fn fused_heads(heads: &[&Conv], x: Tensor<4>) -> Tensor<4> {
    let [_, _, h, w] = x.dims();
    fused_heads_valid(heads, x, [h, w])
}

/// `heads(relu(convt(x)))` with the heads fused into the transposed conv's phase space when
/// the fast path allows it (see `ops::conv_transpose2d_then_shift`).
pub fn convt_then_heads(convt: &ConvT, heads: &[&Conv], x: Tensor<4>) -> Tensor<4> {
    let h0 = heads[0];
    if h0.stride == 1 && h0.padding == 0 && h0.dilation == 1 {
        let w = Tensor::cat(heads.iter().map(|h| h.weight.val()).collect(), 0);
        let b = Tensor::cat(heads.iter().map(|h| h.bias.val()).collect(), 0);
        let spec = ops::ConvTSpec {
            stride: convt.stride,
            padding: convt.padding,
            output_padding: convt.output_padding,
            relu: true,
        };
        if let Some(y) = ops::conv_transpose2d_then_shift(x.clone(), convt.weight.val(), convt.bias.val(), spec, w, b) {
            return y;
        }
    }
    let (x, valid) = convt.forward_loose(x, true);
    fused_heads_valid(heads, x, valid)
}

/// [`fused_heads`] on the valid top-left `valid` part of `x` (see `ConvT::forward_loose`).
pub fn fused_heads_valid(heads: &[&Conv], x: Tensor<4>, valid: [usize; 2]) -> Tensor<4> {
    let w = Tensor::cat(heads.iter().map(|h| h.weight.val()).collect(), 0);
    let b = Tensor::cat(heads.iter().map(|h| h.bias.val()).collect(), 0);
    let h0 = heads[0];
    let [co, ci, k, _] = w.dims();
    let unpadded = h0.stride == 1 && h0.padding == 0 && h0.dilation == 1;
    let custom_grad = super::trainable::enabled(&x.device());
    if ops::fast() && unpadded && !custom_grad && ops::choose_path(ci, co, k, 1, 1, 0) == ops::ConvPath::Shift {
        return ops::conv2d_shift_valid(x, w, b, [(0, 0), (0, 0)], valid);
    }
    let [n, c, h, wd] = x.dims();
    let x = if [h, wd] == valid { x } else { x.slice([0..n, 0..c, 0..valid[0], 0..valid[1]]) };
    ops::conv2d(
        x,
        w,
        b,
        ops::ConvSpec { stride: h0.stride, padding: h0.padding, dilation: h0.dilation, relu: false },
    )
}
