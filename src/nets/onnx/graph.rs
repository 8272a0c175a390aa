//! A small builder for ONNX graphs (opset 13) on the protobuf types tract-onnx generates: each
//! method appends one node and returns the name of its output, so an exporter reads like the
//! forward pass it writes down.

use tract_onnx::pb::{
    self, attribute_proto::AttributeType, tensor_proto::DataType, tensor_shape_proto, type_proto,
    AttributeProto, NodeProto, TensorProto, ValueInfoProto,
};

/// The ONNX operator set the exported graphs use (every op here has been stable since 13).
pub const OPSET: i64 = 13;
/// ONNX IR version 7 goes with opset 13.
const IR_VERSION: i64 = 7;

#[derive(Default)]
pub struct Graph {
    nodes: Vec<NodeProto>,
    initializers: Vec<TensorProto>,
    inputs: Vec<ValueInfoProto>,
    outputs: Vec<ValueInfoProto>,
    next: usize,
}

/// Convolution geometry (square kernels, equal padding on every side).
#[derive(Clone, Copy, Debug)]
pub struct ConvGeom {
    pub stride: usize,
    pub padding: usize,
    pub dilation: usize,
}

fn ints(name: &str, v: &[i64]) -> AttributeProto {
    AttributeProto { name: name.into(), r#type: AttributeType::Ints as i32, ints: v.to_vec(), ..Default::default() }
}

fn int(name: &str, v: i64) -> AttributeProto {
    AttributeProto { name: name.into(), r#type: AttributeType::Int as i32, i: v, ..Default::default() }
}

fn float(name: &str, v: f32) -> AttributeProto {
    AttributeProto { name: name.into(), r#type: AttributeType::Float as i32, f: v, ..Default::default() }
}

fn value_info(name: &str, shape: &[usize]) -> ValueInfoProto {
    let dim = shape
        .iter()
        .map(|&d| tensor_shape_proto::Dimension {
            value: Some(tensor_shape_proto::dimension::Value::DimValue(d as i64)),
            ..Default::default()
        })
        .collect();
    ValueInfoProto {
        name: name.into(),
        r#type: Some(pb::TypeProto {
            value: Some(type_proto::Value::TensorType(type_proto::Tensor {
                elem_type: DataType::Float as i32,
                shape: Some(pb::TensorShapeProto { dim }),
            })),
            ..Default::default()
        }),
        ..Default::default()
    }
}

impl Graph {
    pub fn input(&mut self, name: &str, shape: &[usize]) -> String {
        self.inputs.push(value_info(name, shape));
        name.to_string()
    }

    /// Marks `value` as a graph output named `name`, of `shape`.
    pub fn output(&mut self, value: &str, name: &str, shape: &[usize]) {
        let value = if value == name { value.to_string() } else { self.node("Identity", &[value], vec![], Some(name)) };
        self.outputs.push(value_info(&value, shape));
    }

    /// A constant f32 tensor (a weight), stored as raw little-endian data.
    pub fn constant(&mut self, name: &str, dims: &[usize], values: &[f32]) -> String {
        assert_eq!(dims.iter().product::<usize>(), values.len(), "constant {name}: shape and data disagree");
        self.initializers.push(TensorProto {
            name: name.into(),
            dims: dims.iter().map(|&d| d as i64).collect(),
            data_type: DataType::Float as i32,
            raw_data: values.iter().flat_map(|v| v.to_le_bytes()).collect(),
            ..Default::default()
        });
        name.to_string()
    }

    fn constant_i64(&mut self, name: &str, values: &[i64]) -> String {
        self.initializers.push(TensorProto {
            name: name.into(),
            dims: vec![values.len() as i64],
            data_type: DataType::Int64 as i32,
            raw_data: values.iter().flat_map(|v| v.to_le_bytes()).collect(),
            ..Default::default()
        });
        name.to_string()
    }

    fn node(&mut self, op: &str, inputs: &[&str], attribute: Vec<AttributeProto>, out: Option<&str>) -> String {
        self.next += 1;
        let output = out.map_or_else(|| format!("{}_{}", op.to_lowercase(), self.next), str::to_string);
        self.nodes.push(NodeProto {
            input: inputs.iter().map(|s| s.to_string()).collect(),
            output: vec![output.clone()],
            name: format!("{op}_{}", self.next),
            op_type: op.into(),
            attribute,
            ..Default::default()
        });
        output
    }

    /// `Conv` with weight `[out, in, k, k]` and bias `[out]` already added as constants.
    pub fn conv(&mut self, x: &str, w: &str, b: &str, k: usize, g: ConvGeom) -> String {
        let p = g.padding as i64;
        let attrs = vec![
            ints("kernel_shape", &[k as i64, k as i64]),
            ints("strides", &[g.stride as i64; 2]),
            ints("pads", &[p, p, p, p]),
            ints("dilations", &[g.dilation as i64; 2]),
        ];
        self.node("Conv", &[x, w, b], attrs, None)
    }

    /// `ConvTranspose` with weight `[in, out, k, k]` (ONNX's layout, as PyTorch's).
    pub fn conv_transpose(&mut self, x: &str, w: &str, b: &str, k: usize, stride: usize, padding: usize, output_padding: usize) -> String {
        let p = padding as i64;
        let attrs = vec![
            ints("kernel_shape", &[k as i64, k as i64]),
            ints("strides", &[stride as i64; 2]),
            ints("pads", &[p, p, p, p]),
            ints("output_padding", &[output_padding as i64; 2]),
        ];
        self.node("ConvTranspose", &[x, w, b], attrs, None)
    }

    pub fn relu(&mut self, x: &str) -> String {
        self.node("Relu", &[x], vec![], None)
    }

    pub fn sigmoid(&mut self, x: &str) -> String {
        self.node("Sigmoid", &[x], vec![], None)
    }

    pub fn max_pool(&mut self, x: &str, k: usize, stride: usize, padding: usize) -> String {
        let p = padding as i64;
        let attrs = vec![ints("kernel_shape", &[k as i64; 2]), ints("strides", &[stride as i64; 2]), ints("pads", &[p, p, p, p])];
        self.node("MaxPool", &[x], attrs, None)
    }

    /// Inference-mode batch norm with the given per-channel constants.
    pub fn batch_norm(&mut self, x: &str, scale: &str, bias: &str, mean: &str, var: &str, epsilon: f32) -> String {
        self.node("BatchNormalization", &[x, scale, bias, mean, var], vec![float("epsilon", epsilon)], None)
    }

    pub fn concat(&mut self, xs: &[&str], axis: i64) -> String {
        self.node("Concat", xs, vec![int("axis", axis)], None)
    }

    pub fn global_average_pool(&mut self, x: &str) -> String {
        self.node("GlobalAveragePool", &[x], vec![], None)
    }

    /// `[n, c, 1, 1]` → `[n, c]`.
    pub fn flatten(&mut self, x: &str) -> String {
        self.node("Flatten", &[x], vec![int("axis", 1)], None)
    }

    pub fn reshape(&mut self, x: &str, shape: &[i64]) -> String {
        self.next += 1;
        let s = self.constant_i64(&format!("shape_{}", self.next), shape);
        self.node("Reshape", &[x, &s], vec![], None)
    }

    /// `x · wᵀ + b` with `w` `[out, in]` (PyTorch's Linear).
    pub fn linear(&mut self, x: &str, w: &str, b: &str) -> String {
        self.node("Gemm", &[x, w, b], vec![int("transB", 1)], None)
    }

    /// Broadcasting matrix product (numpy semantics).
    pub fn matmul(&mut self, a: &str, b: &str) -> String {
        self.node("MatMul", &[a, b], vec![], None)
    }

    /// Element-wise product with broadcasting.
    pub fn mul(&mut self, a: &str, b: &str) -> String {
        self.node("Mul", &[a, b], vec![], None)
    }

    /// Element-wise sum with broadcasting.
    pub fn add(&mut self, a: &str, b: &str) -> String {
        self.node("Add", &[a, b], vec![], None)
    }

    /// The finished model, serialised.
    pub fn into_model(self, name: &str, doc: &str) -> pb::ModelProto {
        pb::ModelProto {
            ir_version: IR_VERSION,
            opset_import: vec![pb::OperatorSetIdProto { domain: String::new(), version: OPSET }],
            producer_name: "graspsim".into(),
            producer_version: env!("CARGO_PKG_VERSION").into(),
            doc_string: doc.into(),
            graph: Some(pb::GraphProto {
                node: self.nodes,
                name: name.into(),
                initializer: self.initializers,
                input: self.inputs,
                output: self.outputs,
                ..Default::default()
            }),
            ..Default::default()
        }
    }
}
