//! Training on the CPU: the convolutions and batch norms as custom autodiff operations on
//! `Autodiff<Flex>`. A convolution's forward is the inference host path (`ops.rs` under
//! `Kernels::Fast`); its backward, and batch norm both ways, are `host_train.rs`. Without them
//! autodiff differentiates the Burn-op formulations op by op (slices, concatenations, shuffles,
//! strided statistics), which cost several times the GEMMs they feed.
//!
//! Runs where [`enabled`] says so: `Kernels::Fast` on the autodiff Flex device. `FastBurnOps`
//! and `Stock` keep Burn's own autodiff, which the gradient tests compare these with.

use std::borrow::Cow;

use burn::backend::autodiff::checkpoint::base::Checkpointer;
use burn::backend::autodiff::checkpoint::strategy::NoCheckpointing;
use burn::backend::autodiff::grads::Gradients;
use burn::backend::autodiff::ops::{Backward, Ops, OpsKind};
use burn::backend::autodiff::NodeId;
use burn::backend::flex::FlexTensor;
use burn::backend::{Autodiff, Flex};
use burn::nn::BatchNorm;
use burn::tensor::{Device, Tensor, TensorData};

use super::host_train as hb;
use super::kernels::Kernels;
use super::ops::{self, ConvTSpec};

type Ad = Autodiff<Flex, NoCheckpointing>;

/// Whether convolutions and batch norms on `device` run as the custom operations of this module.
pub fn enabled(device: &Device) -> bool {
    Kernels::active() == Kernels::Fast && device.is_autodiff() && device.clone().inner() == Device::flex()
}

fn unwrap<const D: usize>(t: Tensor<D>) -> burn::backend::tensor::FloatTensor<Ad> {
    t.try_into_primitive::<Ad>()
        .unwrap_or_else(|e| panic!("an autodiff Flex tensor is Autodiff<Flex, NoCheckpointing>: {e:?}"))
}

fn plain<const D: usize>(p: &FlexTensor) -> Tensor<D> {
    Tensor::from_primitive::<Flex>(p.clone())
}

fn flex<const D: usize>(t: Tensor<D>) -> FlexTensor {
    t.try_into_primitive::<Flex>().expect("the host path returns Flex tensors")
}

fn flex_from(v: Vec<f32>, shape: Vec<usize>) -> FlexTensor {
    FlexTensor::from_data(TensorData::new(v, shape))
}

/// A tensor's values, in place when it is contiguous.
fn view(p: &FlexTensor) -> Cow<'_, [f32]> {
    match p.as_slice::<f32>() {
        Some(v) => Cow::Borrowed(v),
        None => Cow::Owned(p.clone().into_data().try_into_vec::<f32>().expect("the nets compute in f32")),
    }
}

fn dims4(p: &FlexTensor) -> [usize; 4] {
    let s = p.layout().shape();
    [s[0], s[1], s[2], s[3]]
}

/// `∂y` of an op's output, through the ReLU that ended the op when it kept that output.
enum OutputGrad {
    /// The gradient as it came, read in place where it is contiguous.
    Given(FlexTensor),
    Masked(Vec<f32>),
}

impl OutputGrad {
    fn values(&self) -> Cow<'_, [f32]> {
        match self {
            Self::Given(t) => view(t),
            Self::Masked(v) => Cow::Borrowed(v),
        }
    }
}

/// Reads `∂y` without copying it (a copy out of a tensor is serial: two of them cost an HGG-CNN
/// step ~0.2 s of one core).
fn output_grad<S>(ops: &Ops<S, 3>, grads: &mut Gradients, relu_output: Option<&FlexTensor>) -> OutputGrad {
    let gy = grads.consume::<Flex>(&ops.node);
    match relu_output {
        Some(y) => OutputGrad::Masked(hb::relu_masked(&view(&gy), &view(y))),
        None => OutputGrad::Given(gy),
    }
}

/// Registers the gradients `(values, shape)` of an op's three inputs, for those that need one
/// (`id` reads a parent's node id).
fn register<P>(grads: &mut Gradients, parents: [Option<P>; 3], id: impl Fn(&P) -> NodeId, values: [Option<(Vec<f32>, Vec<usize>)>; 3]) {
    for (parent, value) in parents.into_iter().zip(values) {
        if let (Some(p), Some((v, shape))) = (parent, value) {
            grads.register::<Flex>(id(&p), flex_from(v, shape));
        }
    }
}

/// The inference host path on plain Flex tensors.
fn host<R>(f: impl FnOnce() -> R) -> R {
    Kernels::Fast.run(f)
}

#[derive(Clone, Debug)]
struct ConvState {
    x: FlexTensor,
    w: FlexTensor,
    /// The output, kept when a ReLU follows (its mask).
    y: Option<FlexTensor>,
    stride: usize,
    pad: [(usize, usize); 2],
    dil: usize,
}

#[derive(Debug)]
struct ConvOp;

impl Backward<Flex, 3> for ConvOp {
    type State = ConvState;

    fn backward(self, ops: Ops<ConvState, 3>, grads: &mut Gradients, _: &mut Checkpointer) {
        let gy = output_grad(&ops, grads, ops.state.y.as_ref());
        let gy = gy.values();
        let s = &ops.state;
        let (dims, wd) = (dims4(&s.x), dims4(&s.w));
        let g = hb::conv2d_backward(&view(&s.x), dims, &view(&s.w), [wd[2], wd[3]], s.stride, s.pad, s.dil, &gy, wd[0], ops.parents[0].is_some());
        let values = [g.x.map(|v| (v, dims.to_vec())), Some((g.w, wd.to_vec())), Some((g.b, vec![wd[0]]))];
        register(grads, ops.parents, |p| p.id, values);
    }
}

/// `conv(x, w) + b`, then ReLU on request, differentiable in all three.
pub fn conv2d(
    x: Tensor<4>,
    w: Tensor<4>,
    b: Tensor<1>,
    stride: usize,
    pad: [(usize, usize); 2],
    dil: usize,
    relu: bool,
) -> Tensor<4> {
    let (x, w, b) = (unwrap(x), unwrap(w), unwrap(b));
    let (xp, wp, bp) = (x.primitive().clone(), w.primitive().clone(), b.primitive().clone());
    let y = flex(host(|| {
        let y = ops::conv2d_padded(plain(&xp), plain(&wp), plain(&bp), stride, pad, dil);
        if relu {
            super::host::relu(y)
        } else {
            y
        }
    }));
    let out = match ConvOp.prepare::<NoCheckpointing>([x.node(), w.node(), b.node()]).compute_bound().stateful() {
        OpsKind::Tracked(prep) => {
            let state = ConvState { x: xp, w: wp, y: relu.then(|| y.clone()), stride, pad, dil };
            prep.finish(state, y)
        }
        OpsKind::UnTracked(prep) => prep.finish(y),
    };
    Tensor::from_primitive::<Ad>(out)
}

#[derive(Clone, Debug)]
struct ConvTState {
    x: FlexTensor,
    w: FlexTensor,
    y: Option<FlexTensor>,
    spec: ConvTSpec,
    /// The output's size.
    out: [usize; 2],
}

#[derive(Debug)]
struct ConvTOp;

impl Backward<Flex, 3> for ConvTOp {
    type State = ConvTState;

    fn backward(self, ops: Ops<ConvTState, 3>, grads: &mut Gradients, _: &mut Checkpointer) {
        let gy = output_grad(&ops, grads, ops.state.y.as_ref());
        let gy = gy.values();
        let s = &ops.state;
        let (dims, wd) = (dims4(&s.x), dims4(&s.w));
        let spec = [s.spec.stride, s.spec.padding, s.spec.output_padding];
        let g = hb::conv_transpose2d_backward(&view(&s.x), dims, &view(&s.w), wd[1], wd[2], spec, &gy, s.out, ops.parents[0].is_some());
        let values = [g.x.map(|v| (v, dims.to_vec())), Some((g.w, wd.to_vec())), Some((g.b, vec![wd[1]]))];
        register(grads, ops.parents, |p| p.id, values);
    }
}

/// `conv_transpose(x, w) + b` (ReLU per `spec`), differentiable in all three.
pub fn conv_transpose2d(x: Tensor<4>, w: Tensor<4>, b: Tensor<1>, spec: ConvTSpec) -> Tensor<4> {
    let (x, w, b) = (unwrap(x), unwrap(w), unwrap(b));
    let (xp, wp, bp) = (x.primitive().clone(), w.primitive().clone(), b.primitive().clone());
    let y = flex(host(|| ops::conv_transpose2d(plain(&xp), plain(&wp), plain(&bp), spec)));
    let out = match ConvTOp.prepare::<NoCheckpointing>([x.node(), w.node(), b.node()]).compute_bound().stateful() {
        OpsKind::Tracked(prep) => {
            let d = dims4(&y);
            let state = ConvTState { x: xp, w: wp, y: spec.relu.then(|| y.clone()), spec, out: [d[2], d[3]] };
            prep.finish(state, y)
        }
        OpsKind::UnTracked(prep) => prep.finish(y),
    };
    Tensor::from_primitive::<Ad>(out)
}

#[derive(Clone, Debug)]
struct BatchNormState {
    x: FlexTensor,
    gamma: FlexTensor,
    stats: hb::BatchStats,
    y: Option<FlexTensor>,
}

#[derive(Debug)]
struct BatchNormOp;

impl Backward<Flex, 3> for BatchNormOp {
    type State = BatchNormState;

    fn backward(self, ops: Ops<BatchNormState, 3>, grads: &mut Gradients, _: &mut Checkpointer) {
        let gy = output_grad(&ops, grads, ops.state.y.as_ref());
        let gy = gy.values();
        let s = &ops.state;
        let dims = dims4(&s.x);
        let (dx, dgamma, dbeta) = hb::batch_norm_train_backward(&view(&s.x), dims, &view(&s.gamma), &s.stats, &gy);
        let c = vec![dims[1]];
        register(grads, ops.parents, |p| p.id, [Some((dx, dims.to_vec())), Some((dgamma, c.clone())), Some((dbeta, c))]);
    }
}

/// A batch norm layer in training (batch statistics, running statistics updated as Burn's
/// `BatchNorm` updates them), then ReLU on request; differentiable in `x`, `γ` and `β`.
pub fn batch_norm(norm: &BatchNorm, x: Tensor<4>, relu: bool) -> Tensor<4> {
    let device = x.device();
    let dims = x.dims();
    let (x, gamma, beta) = (unwrap(x), unwrap(norm.gamma.val()), unwrap(norm.beta.val()));
    let (xp, gp) = (x.primitive().clone(), gamma.primitive().clone());
    let (y, stats) = hb::batch_norm_train(&view(&xp), dims, &view(&gp), &view(beta.primitive()), norm.epsilon, relu);
    let y = flex_from(y, dims.to_vec());

    let m = norm.momentum;
    let blend = |running: Tensor<1>, batch: &[f32]| {
        let batch = Tensor::<1>::from_data(TensorData::new(batch.to_vec(), [dims[1]]), &device);
        running.to_device(&device).mul_scalar(1.0 - m).add(batch.mul_scalar(m)).detach()
    };
    norm.running_mean.update(blend(norm.running_mean.value_sync(), &stats.mean));
    norm.running_var.update(blend(norm.running_var.value_sync(), &stats.var));

    let out = match BatchNormOp.prepare::<NoCheckpointing>([x.node(), gamma.node(), beta.node()]).compute_bound().stateful() {
        OpsKind::Tracked(prep) => {
            let state = BatchNormState { x: xp, gamma: gp, stats, y: relu.then(|| y.clone()) };
            prep.finish(state, y)
        }
        OpsKind::UnTracked(prep) => prep.finish(y),
    };
    Tensor::from_primitive::<Ad>(out)
}
