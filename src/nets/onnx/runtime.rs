//! Any ONNX model with GG-CNN's interface as a grasp source, run by tract (pure Rust, CPU).
//!
//! The interface: one input `[1, C, 300, 300]` with C = 1 (depth, pre-processed as GG-CNN
//! does it), 3 (RGB) or 4 (depth then RGB), the planes `Input` describes; and either four
//! outputs `[1, 1, 300, 300]` (quality, cos 2φ, sin 2φ, width/150 px, the order GG-CNN returns
//! them) or one `[1, 4, 300, 300]` with the four maps stacked; or, for a single-grasp
//! regressor, one `[1, 5]` rectangle in `regressor`'s units, drawn into maps as that net does.

use std::path::{Path, PathBuf};

use tract_onnx::prelude::*;
use tract_onnx::tract_hir::infer::Factoid;

use crate::grasp::source::GraspSource;
use crate::nets::input::{assemble, rgb_planes};
use crate::nets::postprocess::{postprocess, GraspMaps};
use crate::nets::{regressor, Input, INPUT_SIZE};
use crate::robot::camera::Frame;

/// A loaded ONNX grasp net.
pub struct OnnxNet {
    path: PathBuf,
    name: String,
    input: Input,
    /// Whether it outputs one rectangle (`[1, 5]`) rather than maps.
    regresses: bool,
    plan: std::sync::Arc<TypedRunnableModel>,
}

/// A one-line description of a tract error: its causes joined, no backtrace.
fn one_line(e: &TractError) -> String {
    format!("{e:#}").replace('\n', " ")
}

fn fixed_shape(fact: &TypedFact) -> Option<Vec<usize>> {
    fact.shape.as_concrete().map(|s| s.to_vec())
}

impl OnnxNet {
    /// Loads and checks `path`; every error names the file.
    pub fn load(path: &Path) -> Result<OnnxNet, String> {
        let at = |msg: String| format!("{}: {msg}", path.display());
        let bytes = std::fs::read(path).map_err(|e| at(e.to_string()))?;
        Self::from_bytes(&bytes, path).map_err(at)
    }

    /// As [`load`](Self::load), from the file's bytes (`path` names it in results).
    pub fn from_bytes(bytes: &[u8], path: &Path) -> Result<OnnxNet, String> {
        let mut model = tract_onnx::onnx()
            .model_for_read(&mut &bytes[..])
            .map_err(|e| format!("not a readable ONNX model: {}", one_line(&e)))?;
        let inputs = model.input_outlets().map_err(|e| one_line(&e))?.len();
        if inputs != 1 {
            return Err(format!("a grasp net takes one input image, this model has {inputs} inputs"));
        }
        let channels = Self::channels(&model)?;
        let s = INPUT_SIZE;
        model
            .set_input_fact(0, f32::fact([1, channels, s, s]).into())
            .map_err(|e| format!("input: {}", one_line(&e)))?;
        let typed = model
            .into_optimized()
            .map_err(|e| format!("cannot run it on a [1, {channels}, {s}, {s}] input: {}", one_line(&e)))?;
        let shapes: Vec<Option<Vec<usize>>> = (0..typed.output_outlets().map_err(|e| one_line(&e))?.len())
            .map(|i| typed.output_fact(i).ok().and_then(fixed_shape))
            .collect();
        let four = shapes.len() == 4 && shapes.iter().all(|d| d.as_deref() == Some(&[1, 1, s, s][..]));
        let stacked = shapes.len() == 1 && shapes[0].as_deref() == Some(&[1, 4, s, s][..]);
        let regresses = shapes.len() == 1 && shapes[0].as_deref() == Some(&[1, regressor::OUTPUTS][..]);
        if !four && !stacked && !regresses {
            let found: Vec<String> =
                shapes.iter().map(|d| d.as_ref().map_or("[dynamic]".into(), |d| format!("{d:?}"))).collect();
            return Err(format!(
                "outputs {} are not GG-CNN's (four [1, 1, {s}, {s}] maps: quality, cos 2φ, sin 2φ, width; or one [1, 4, {s}, {s}]) nor one rectangle ([1, 5])",
                found.join(", ")
            ));
        }
        let input = match channels {
            1 => Input::Depth,
            3 => Input::Rgb,
            _ => Input::Rgbd,
        };
        let plan = typed.into_runnable().map_err(|e| one_line(&e))?;
        Ok(OnnxNet { path: path.to_path_buf(), name: format!("onnx:{}", path.display()), input, regresses, plan })
    }

    /// The input's channel count: 1, 3 or 4, or 1 where the model leaves it open.
    fn channels(model: &InferenceModel) -> Result<usize, String> {
        let fact = model.input_fact(0).map_err(|e| one_line(&e))?;
        if fact.shape.is_open() {
            return Ok(1);
        }
        let dims: Vec<_> = fact.shape.dims().cloned().collect();
        if dims.len() != 4 {
            return Err(format!("its input has {} dimensions; a grasp net takes [1, C, 300, 300]", dims.len()));
        }
        match dims[1].concretize().and_then(|d| d.to_i64().ok()) {
            Some(c @ (1 | 3 | 4)) => Ok(c as usize),
            Some(c) => Err(format!("its input has {c} channels; a grasp net takes 1 (depth), 3 (RGB) or 4 (depth + RGB)")),
            None => Ok(1),
        }
    }

    /// The four raw maps `[4, 300, 300]` for input planes `x` (`Input::channels` × 300²).
    pub fn forward(&self, x: Vec<f32>) -> Result<Vec<f32>, String> {
        let raw = self.outputs(x)?;
        Ok(if self.regresses { regressor::maps_of(&raw, [INPUT_SIZE; 2]) } else { raw })
    }

    /// The model's outputs, concatenated, for input planes `x`.
    pub fn outputs(&self, x: Vec<f32>) -> Result<Vec<f32>, String> {
        let s = INPUT_SIZE;
        let fail = |e: TractError| format!("{}: {}", self.path.display(), one_line(&e));
        let t = Tensor::from_shape(&[1, self.input.channels(), s, s], &x).map_err(fail)?;
        let outputs = self.plan.run(tvec!(t.into())).map_err(fail)?;
        let mut raw = Vec::with_capacity(4 * s * s);
        for o in &outputs {
            raw.extend(o.to_plain_array_view::<f32>().map_err(fail)?.iter().copied());
        }
        Ok(raw)
    }

    /// Raw maps for a 300×300 depth image in metres and, for colour nets, its RGB image.
    pub fn raw_image(&self, depth: &[f32], rgb: Option<&[u8]>) -> Result<Vec<f32>, String> {
        let s = INPUT_SIZE;
        if depth.len() != s * s {
            return Err(format!("the ONNX grasp nets take {s}x{s} depth images, got {} pixels", depth.len()));
        }
        let colour = match rgb {
            _ if !self.input.uses_rgb() => Vec::new(),
            Some(c) if c.len() == 3 * s * s => rgb_planes(c, s),
            _ => return Err(format!("{}: this net takes {} input, and the frame has no colour image", self.name, self.input)),
        };
        self.forward(assemble(self.input, depth, &colour, s))
    }
}

impl GraspSource for OnnxNet {
    fn name(&self) -> &str {
        &self.name
    }

    fn wants_rgb(&self) -> bool {
        self.input.uses_rgb()
    }

    fn maps(&mut self, frame: &Frame) -> Result<GraspMaps, String> {
        let rgb = (!frame.rgb.is_empty()).then_some(frame.rgb.as_slice());
        Ok(postprocess(&self.raw_image(&frame.depth, rgb)?, INPUT_SIZE))
    }
}
