//! Our nets as ONNX graphs: the forward pass written out op by op with the weights as
//! initialisers, so onnxruntime, tract, OpenCV's DNN module or TensorRT can run them.
//!
//! Input `input` `[1, C, 300, 300]` (GG-CNN's pre-processed depth: in-painted, mean subtracted,
//! clipped to ±1; colour nets add their mean-subtracted RGB planes); outputs `pos`, `cos`,
//! `sin`, `width` `[1, 1, 300, 300]` each, in the order and scaling dougsm/ggcnn's nets return
//! them (width in units of 150 px).

use burn::nn::BatchNorm;
use burn::tensor::Tensor;
use prost::Message;

use super::graph::{ConvGeom, Graph};
use crate::nets::ggcnn::GgCnn;
use crate::nets::ggcnn2::{interp_matrix, GgCnn2};
use crate::nets::grconvnet::GrConvNet;
use crate::nets::hggcnn::HggCnn;
use crate::nets::layers::{Conv, ConvT, Fc};
use crate::nets::registry::{AnyNet, Net, INPUT_SIZE};
use crate::nets::regressor::{self, Regressor};

/// The four GG-CNN output maps, in order.
pub const OUTPUTS: [&str; 4] = ["pos", "cos", "sin", "width"];

fn values<const D: usize>(t: Tensor<D>) -> (Vec<usize>, Vec<f32>) {
    let dims = t.dims().to_vec();
    (dims, t.into_data().convert::<f32>().try_to_vec::<f32>().expect("the nets hold f32 weights"))
}

/// Writes the forward pass of one net into a [`Graph`], tracking the spatial size.
struct Writer {
    g: Graph,
    size: [usize; 2],
}

impl Writer {
    fn weight<const D: usize>(&mut self, name: &str, t: Tensor<D>) -> String {
        let (dims, v) = values(t);
        self.g.constant(name, &dims, &v)
    }

    fn conv(&mut self, name: &str, c: &Conv, x: &str, relu: bool) -> String {
        let k = c.weight.dims()[2];
        let w = self.weight(&format!("{name}.weight"), c.weight.val());
        let b = self.weight(&format!("{name}.bias"), c.bias.val());
        let y = self.g.conv(x, &w, &b, k, ConvGeom { stride: c.stride, padding: c.padding, dilation: c.dilation });
        self.size = self.size.map(|n| c.out_size(n));
        if relu {
            self.g.relu(&y)
        } else {
            y
        }
    }

    fn conv_t(&mut self, name: &str, c: &ConvT, x: &str) -> String {
        let y = self.conv_t_linear(name, c, x);
        self.g.relu(&y)
    }

    fn conv_t_linear(&mut self, name: &str, c: &ConvT, x: &str) -> String {
        let k = c.weight.dims()[2];
        let w = self.weight(&format!("{name}.weight"), c.weight.val());
        let b = self.weight(&format!("{name}.bias"), c.bias.val());
        let y = self.g.conv_transpose(x, &w, &b, k, c.stride, c.padding, c.output_padding);
        self.size = self.size.map(|n| c.out_size(n));
        y
    }

    fn max_pool(&mut self, x: &str, k: usize, stride: usize, padding: usize) -> String {
        self.size = self.size.map(|n| (n + 2 * padding - k) / stride + 1);
        self.g.max_pool(x, k, stride, padding)
    }

    fn batch_norm(&mut self, name: &str, n: &BatchNorm, x: &str) -> String {
        let scale = self.weight(&format!("{name}.weight"), n.gamma.val());
        let bias = self.weight(&format!("{name}.bias"), n.beta.val());
        let mean = self.weight(&format!("{name}.running_mean"), n.running_mean.value());
        let var = self.weight(&format!("{name}.running_var"), n.running_var.value());
        self.g.batch_norm(x, &scale, &bias, &mean, &var, n.epsilon as f32)
    }

    fn linear(&mut self, name: &str, fc: &Fc, x: &str) -> String {
        let w = self.weight(&format!("{name}.weight"), fc.weight.val());
        let b = self.weight(&format!("{name}.bias"), fc.bias.val());
        self.g.linear(x, &w, &b)
    }

    /// Bilinear ×2 with aligned corners as two matrix products (exactly what GG-CNN2 computes).
    fn upsample2(&mut self, name: &str, x: &str) -> String {
        let [h, w] = self.size;
        self.resize(name, x, [2 * h, 2 * w])
    }

    /// Bilinear resampling to `[oh, ow]` with aligned corners (`ggcnn2::resize_align_corners`).
    fn resize(&mut self, name: &str, x: &str, [oh, ow]: [usize; 2]) -> String {
        let [h, w] = self.size;
        let rows = self.g.constant(&format!("{name}.rows"), &[oh, h], &interp_matrix(h, oh));
        let aw = interp_matrix(w, ow);
        let mut awt = vec![0.0f32; aw.len()];
        for o in 0..ow {
            for i in 0..w {
                awt[i * ow + o] = aw[o * w + i];
            }
        }
        let cols = self.g.constant(&format!("{name}.cols"), &[w, ow], &awt);
        let y = self.g.matmul(x, &cols);
        self.size = [oh, ow];
        self.g.matmul(&rows, &y)
    }

    fn heads(&mut self, heads: [&Conv; 4], x: &str) {
        let size = self.size;
        for (name, c) in OUTPUTS.iter().zip(heads) {
            self.size = size;
            let y = self.conv(&format!("{name}_output"), c, x, false);
            self.g.output(&y, name, &[1, 1, self.size[0], self.size[1]]);
        }
    }

    fn ggcnn(&mut self, m: &GgCnn, x: &str) {
        let x = self.conv("conv1", &m.conv1, x, true);
        let x = self.conv("conv2", &m.conv2, &x, true);
        let x = self.conv("conv3", &m.conv3, &x, true);
        let x = self.conv_t("convt1", &m.convt1, &x);
        let x = self.conv_t("convt2", &m.convt2, &x);
        let x = self.conv_t("convt3", &m.convt3, &x);
        self.heads([&m.pos_output, &m.cos_output, &m.sin_output, &m.width_output], &x);
    }

    fn ggcnn2(&mut self, m: &GgCnn2, x: &str) {
        let x = self.conv("features.0", &m.f0, x, true);
        let x = self.conv("features.2", &m.f2, &x, true);
        let x = self.max_pool(&x, 2, 2, 0);
        let x = self.conv("features.5", &m.f5, &x, true);
        let x = self.conv("features.7", &m.f7, &x, true);
        let x = self.max_pool(&x, 2, 2, 0);
        let x = self.conv("features.10", &m.f10, &x, true);
        let x = self.conv("features.12", &m.f12, &x, true);
        let x = self.upsample2("features.14", &x);
        let x = self.conv("features.15", &m.f15, &x, true);
        let x = self.upsample2("features.17", &x);
        let x = self.conv("features.18", &m.f18, &x, true);
        self.heads([&m.pos_output, &m.cos_output, &m.sin_output, &m.width_output], &x);
    }

    /// A convolution (or transposed one, `x` already through it) then its batch norm, then ReLU
    /// on request.
    fn normed(&mut self, name: &str, n: &BatchNorm, y: &str, relu: bool) -> String {
        let y = self.batch_norm(name, n, y);
        if relu {
            self.g.relu(&y)
        } else {
            y
        }
    }

    fn grconvnet(&mut self, m: &GrConvNet, x: &str) {
        let y = self.conv("conv1", &m.conv1, x, false);
        let x = self.normed("bn1", &m.bn1, &y, true);
        let y = self.conv("conv2", &m.conv2, &x, false);
        let x = self.normed("bn2", &m.bn2, &y, true);
        let y = self.conv("conv3", &m.conv3, &x, false);
        let mut x = self.normed("bn3", &m.bn3, &y, true);
        for (i, b) in [&m.res1, &m.res2, &m.res3, &m.res4, &m.res5].into_iter().enumerate() {
            let p = format!("res{}", i + 1);
            let y = self.conv(&format!("{p}.conv1"), &b.conv1, &x, false);
            let y = self.normed(&format!("{p}.bn1"), &b.bn1, &y, true);
            let y = self.conv(&format!("{p}.conv2"), &b.conv2, &y, false);
            let y = self.normed(&format!("{p}.bn2"), &b.bn2, &y, false);
            x = self.g.add(&y, &x);
        }
        let y = self.conv_t_linear("conv4", &m.conv4, &x);
        let x = self.normed("bn4", &m.bn4, &y, true);
        let y = self.conv_t_linear("conv5", &m.conv5, &x);
        let x = self.normed("bn5", &m.bn5, &y, true);
        let x = self.conv_t_linear("conv6", &m.conv6, &x);
        self.heads([&m.pos_output, &m.cos_output, &m.sin_output, &m.width_output], &x);
    }

    /// The regressor's five raw outputs (`regressor.rs`); the maps it draws from them are not
    /// part of the graph.
    fn regressor(&mut self, m: &Regressor, x: &str) {
        let mut x = if self.size == [regressor::SIDE; 2] { x.to_string() } else { self.resize("resize", x, [regressor::SIDE; 2]) };
        for (i, (conv, norm)) in m.convs.iter().zip(&m.norms).enumerate() {
            let y = self.conv(&format!("convs.{i}"), conv, &x, false);
            x = self.normed(&format!("norms.{i}"), norm, &y, true);
            if i + 1 < m.convs.len() {
                x = self.max_pool(&x, 2, 2, 0);
            }
        }
        let x = self.g.flatten(&x);
        let x = self.linear("fc1", &m.fc1, &x);
        let x = self.g.relu(&x);
        let x = self.linear("fc2", &m.fc2, &x);
        let x = self.g.relu(&x);
        let y = self.linear("fc3", &m.fc3, &x);
        self.g.output(&y, "rect", &[1, regressor::OUTPUTS]);
    }

    fn hggcnn(&mut self, m: &HggCnn, x: &str) {
        let mut x = self.batch_norm("norm0", &m.norm0, x);
        if let Some(inc) = &m.inception {
            let size = self.size;
            let p = self.max_pool(&x, 3, 3, 1);
            let bp = self.conv("inception.bp", &inc.bp, &p, true);
            let mut branches = Vec::new();
            for (name, c) in [("inception.b1", &inc.b1), ("inception.b3", &inc.b3), ("inception.b5", &inc.b5)] {
                self.size = size;
                branches.push(self.conv(name, c, &x, true));
            }
            branches.push(bp);
            x = self.g.concat(&branches.iter().map(String::as_str).collect::<Vec<_>>(), 1);
        } else if let Some(stem) = &m.stem {
            x = self.conv("stem", stem, &x, true);
        }
        x = self.batch_norm("norm1", &m.norm1, &x);
        x = self.max_pool(&x, 4, 4, 0);
        for (i, layer) in m.dense.iter().enumerate() {
            let size = self.size;
            let a = self.batch_norm(&format!("dense.{i}.norm"), &layer.norm, &x);
            let a = self.g.relu(&a);
            let y = self.conv(&format!("dense.{i}.conv"), &layer.conv, &a, false);
            self.size = size;
            x = self.g.concat(&[&x, &y], 1);
        }
        x = self.batch_norm("norm2", &m.norm2, &x);
        if let (Some(se), Some(norm3)) = (&m.se, &m.norm3) {
            let s = self.g.global_average_pool(&x);
            let s = self.g.flatten(&s);
            let s = self.linear("se.fc1", &se.fc1, &s);
            let s = self.g.relu(&s);
            let s = self.linear("se.fc2", &se.fc2, &s);
            let s = self.g.sigmoid(&s);
            let s = self.g.reshape(&s, &[0, -1, 1, 1]);
            x = self.g.mul(&x, &s);
            x = self.batch_norm("norm3", norm3, &x);
        }
        let x = self.conv_t("convt1", &m.convt1, &x);
        let x = self.conv_t("convt2", &m.convt2, &x);
        let x = self.conv_t("convt3", &m.convt3, &x);
        let x = self.conv_t("convt4", &m.convt4, &x);
        self.heads([&m.pos_output, &m.cos_output, &m.sin_output, &m.width_output], &x);
    }
}

/// `net` as an ONNX model (serialised protobuf) for a 300×300 input.
pub fn to_onnx(net: &Net) -> Vec<u8> {
    let mut w = Writer { g: Graph::default(), size: [INPUT_SIZE; 2] };
    let x = w.g.input("input", &[1, net.input.channels(), INPUT_SIZE, INPUT_SIZE]);
    match &net.model {
        AnyNet::Ggcnn(m) => w.ggcnn(m, &x),
        AnyNet::Ggcnn2(m) => w.ggcnn2(m, &x),
        AnyNet::Hggcnn(m) => w.hggcnn(m, &x),
        AnyNet::GrConvNet(m) => w.grconvnet(m, &x),
        AnyNet::Regressor(m) => w.regressor(m, &x),
    }
    let outputs = match &net.model {
        AnyNet::Regressor(_) => "outputs rect (row and column offsets from the centre, angle, opening, breadth; fractions of the side)",
        _ => "outputs pos, cos (cos 2φ), sin (sin 2φ), width (/150 px)",
    };
    let doc = format!(
        "graspsim {} ({} input{}): {outputs}",
        net.name,
        net.input,
        net.trained_on.as_deref().map_or(String::new(), |s| format!(", trained on {s} images")),
    );
    w.g.into_model(&net.name, &doc).encode_to_vec()
}
