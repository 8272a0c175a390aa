//! `NetGraspSource`: a loaded net on a device, turning depth images into grasp maps.

use std::path::Path;

use burn::tensor::{Device, Tensor, TensorData};

use super::postprocess::{find_grasps, postprocess, GraspCandidate, GraspMaps, PeakParams};
use super::input::{assemble, rgb_planes};
use super::registry::{self, Net, INPUT_SIZE};
use super::views::{averaged_maps, Views};
use super::{weights, Backend, NetError};
use crate::grasp::source::GraspSource;
use crate::robot::camera::Frame;

pub struct NetGraspSource {
    pub net: Net,
    pub device: Device,
    pub peaks: PeakParams,
    /// Test-time views each frame's maps are averaged over (`nets::views`).
    pub views: Views,
}

impl NetGraspSource {
    /// Net `name` on `backend`, with weights from `weights` (or seeded random weights when
    /// `None`, for tests and benchmarks).
    pub fn new(name: &str, weights_path: Option<&Path>, backend: Backend) -> Result<Self, NetError> {
        let device = backend.device()?;
        let net = match weights_path {
            Some(p) => weights::load(name, p, &device)?,
            None => registry::build(name, &device, 0)?,
        };
        // A grasp source never trains its net.
        let net = net.freeze();
        Ok(Self { net, device, peaks: PeakParams::default(), views: Views::One })
    }

    /// Raw network output `[4, 300, 300]` (row-major) for a 300×300 depth image in metres.
    pub fn raw(&mut self, depth: &[f32]) -> Result<Vec<f32>, NetError> {
        self.raw_image(depth, None)
    }

    /// Raw network output for a 300×300 depth image in metres and, for nets that take colour,
    /// its interleaved 8-bit RGB image.
    pub fn raw_image(&mut self, depth: &[f32], rgb: Option<&[u8]>) -> Result<Vec<f32>, NetError> {
        let s = INPUT_SIZE;
        if depth.len() != s * s {
            return Err(NetError::InputSize { found: depth.len(), expected: s * s, side: s });
        }
        let input = self.net.input;
        let colour = match rgb {
            _ if !input.uses_rgb() => Vec::new(),
            Some(c) if c.len() == 3 * s * s => rgb_planes(c, s),
            Some(c) => return Err(NetError::InputSize { found: c.len() / 3, expected: s * s, side: s }),
            None => return Err(NetError::NoColour { net: self.net.name.clone(), input }),
        };
        let x = assemble(input, depth, &colour, s);
        let mut readback = Ok(());
        let y = averaged_maps(x, 1, input.channels(), s, self.views, 1, |_, batch, k| {
            let x = Tensor::<4>::from_data(TensorData::new(batch, [k, input.channels(), s, s]), &self.device);
            self.net.forward(x).into_data().try_into_vec::<f32>().unwrap_or_else(|e| {
                readback = Err(NetError::Readback(format!("{e:?}")));
                vec![0.0; k * 4 * s * s]
            })
        });
        readback.map(|()| y)
    }

    pub fn predict(&mut self, depth: &[f32]) -> Result<GraspMaps, NetError> {
        self.predict_image(depth, None)
    }

    pub fn predict_image(&mut self, depth: &[f32], rgb: Option<&[u8]>) -> Result<GraspMaps, NetError> {
        let raw = self.raw_image(depth, rgb)?;
        Ok(postprocess(&raw, INPUT_SIZE))
    }

    /// Ranked grasp candidates for a depth image.
    pub fn grasps(&mut self, depth: &[f32]) -> Result<Vec<GraspCandidate>, NetError> {
        let maps = self.predict(depth)?;
        Ok(find_grasps(&maps, &self.peaks))
    }
}

/// A grasp network (GG-CNN family) as a grasp source: depth in, GG-CNN post-processed maps out.
impl GraspSource for NetGraspSource {
    fn name(&self) -> &str {
        &self.net.name
    }
    fn wants_rgb(&self) -> bool {
        self.net.input.uses_rgb()
    }
    fn maps(&mut self, frame: &Frame) -> Result<GraspMaps, String> {
        if frame.width() != INPUT_SIZE || frame.height() != INPUT_SIZE {
            return Err(format!("the networks take {0}x{0} depth images", INPUT_SIZE));
        }
        let rgb = (!frame.rgb.is_empty()).then_some(frame.rgb.as_slice());
        self.predict_image(&frame.depth, rgb).map_err(|e| e.to_string())
    }
}
