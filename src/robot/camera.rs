//! Metric camera frames from the offscreen renderer: linear depth, RGB, intrinsics, pose.
use std::sync::Arc;

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::Serialize;

use crate::mujoco::{Data, GlRenderer, MjError, Model, ObjKind};

/// The wrist camera. Its field of view (45°) is set in models/ur5_2f85.xml; what its depth
/// sensor reports of the exact render (range, noise, holes) is `crate::sensor`'s.
pub const WRIST_CAMERA: &str = "wrist_cam";
pub const DEFAULT_SIZE: usize = 300;

/// Pinhole intrinsics in OpenCV convention: pixel (u, v) has its centre at integer
/// coordinates, u right, v down; a point (x, y, z) in the camera frame projects to
/// u = fx·x/z + cx, v = fy·y/z + cy.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct Intrinsics {
    pub width: usize,
    pub height: usize,
    pub fx: f64,
    pub fy: f64,
    pub cx: f64,
    pub cy: f64,
}

impl Intrinsics {
    /// MuJoCo's perspective: vertical FOV `fovy_deg`, square pixels.
    pub fn from_fovy(width: usize, height: usize, fovy_deg: f64) -> Intrinsics {
        let fy = 0.5 * height as f64 / (0.5 * fovy_deg.to_radians()).tan();
        Intrinsics { width, height, fx: fy, fy, cx: 0.5 * width as f64 - 0.5, cy: 0.5 * height as f64 - 0.5 }
    }

    /// The camera-frame point at pixel (u, v) with depth `z` along the optical axis.
    pub fn deproject(&self, u: f64, v: f64, z: f64) -> Point3<f64> {
        Point3::new((u - self.cx) / self.fx * z, (v - self.cy) / self.fy * z, z)
    }

    /// Pixel coordinates of a camera-frame point (None if behind the camera).
    pub fn project(&self, p: &Point3<f64>) -> Option<(f64, f64)> {
        (p.z > 0.0).then(|| (self.fx * p.x / p.z + self.cx, self.fy * p.y / p.z + self.cy))
    }
}

/// One rendered view. Images are row-major with the top row first.
#[derive(Debug, Clone)]
pub struct Frame {
    pub intrinsics: Intrinsics,
    /// World-from-camera transform; camera axes x right, y down, z along the optical axis.
    pub pose: Isometry3<f64>,
    /// Metric depth along the optical axis in metres; 0 where there is no valid reading.
    pub depth: Vec<f32>,
    pub rgb: Vec<u8>,
}

impl Frame {
    pub fn width(&self) -> usize {
        self.intrinsics.width
    }
    pub fn height(&self) -> usize {
        self.intrinsics.height
    }
    pub fn depth_at(&self, u: usize, v: usize) -> f32 {
        self.depth[v * self.width() + u]
    }

    /// World point seen at pixel (u, v), if its depth is valid.
    pub fn deproject(&self, u: usize, v: usize) -> Option<Point3<f64>> {
        let z = self.depth_at(u, v);
        (z > 0.0).then(|| self.pose * self.intrinsics.deproject(u as f64, v as f64, z as f64))
    }

    /// Pixel where a world point appears.
    pub fn project(&self, world: &Point3<f64>) -> Option<(f64, f64)> {
        self.intrinsics.project(&(self.pose.inverse() * world))
    }
}

/// A camera renderer: one OSMesa context, so one per thread.
pub struct Renderer {
    gl: GlRenderer,
    width: usize,
    height: usize,
    near: f64,
    far: f64,
    raw_rgb: Vec<u8>,
    raw_depth: Vec<f32>,
}

impl Renderer {
    pub fn new(model: &Arc<Model>, width: usize, height: usize) -> Result<Renderer, MjError> {
        let gl = GlRenderer::new(model, width, height)?;
        let (near, far) = model.clip_planes();
        Ok(Renderer { gl, width, height, near, far, raw_rgb: vec![0; 3 * width * height], raw_depth: vec![0.0; width * height] })
    }

    pub fn size(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    /// Render the named camera: exact metric depth and RGB, top row first.
    pub fn render(&mut self, data: &mut Data, camera: &str) -> Result<Frame, MjError> {
        let cam = data.model().id(ObjKind::Camera, camera)?;
        self.gl.render_raw(data, cam, false, &mut self.raw_rgb, &mut self.raw_depth)?;
        let mut frame = self.depth_frame(data, cam);
        let w = self.width;
        frame.rgb = vec![0u8; 3 * w * self.height];
        for (row, dst) in frame.rgb.chunks_exact_mut(3 * w).enumerate() {
            let src = self.height - 1 - row;
            dst.copy_from_slice(&self.raw_rgb[3 * src * w..3 * (src + 1) * w]);
        }
        Ok(frame)
    }

    /// Per-pixel geom id seen by the named camera (-1 for background), top row first.
    pub fn render_geom_ids(&mut self, data: &mut Data, camera: &str) -> Result<Vec<i32>, MjError> {
        let cam = data.model().id(ObjKind::Camera, camera)?;
        self.gl.render_raw(data, cam, true, &mut self.raw_rgb, &mut self.raw_depth)?;
        Ok(self.geom_ids())
    }

    /// One segmentation pass: exact metric depth (a frame without colour: its `rgb` is empty)
    /// and the geom ids of [`Renderer::render_geom_ids`]. The depth is the colour pass's, the
    /// same geometry rasterised the same way (`tests/depth.rs` compares them), so a step that
    /// needs no colour renders once.
    pub fn render_depth_and_geom_ids(&mut self, data: &mut Data, camera: &str) -> Result<(Frame, Vec<i32>), MjError> {
        let cam = data.model().id(ObjKind::Camera, camera)?;
        self.gl.render_raw(data, cam, true, &mut self.raw_rgb, &mut self.raw_depth)?;
        Ok((self.depth_frame(data, cam), self.geom_ids()))
    }

    /// The last (segmentation) pass's colours decoded as geom ids, top row first.
    fn geom_ids(&self) -> Vec<i32> {
        let (w, h) = (self.width, self.height);
        let mut ids = vec![-1i32; w * h];
        for row in 0..h {
            for col in 0..w {
                let p = 3 * ((h - 1 - row) * w + col);
                let code = self.raw_rgb[p] as usize | (self.raw_rgb[p + 1] as usize) << 8 | (self.raw_rgb[p + 2] as usize) << 16;
                if code > 0 {
                    // mjGEOM objtype 5 = geom
                    if let Some((5, objid)) = self.gl.scene_geom_object(code - 1) {
                        ids[row * w + col] = objid;
                    }
                }
            }
        }
        ids
    }

    /// The last pass's depth buffer as metric depth, top row first, in a frame without colour.
    fn depth_frame(&self, data: &Data, cam: usize) -> Frame {
        let (w, h) = (self.width, self.height);
        let mut depth = vec![0.0f32; w * h];
        let (n, f) = (self.near, self.far);
        for (row, dst) in depth.chunks_exact_mut(w).enumerate() {
            let src = &self.raw_depth[(h - 1 - row) * w..][..w];
            for (z, &d) in dst.iter_mut().zip(src) {
                let d = d as f64;
                // d = 1 is the far plane: nothing there.
                *z = if d >= 1.0 { 0.0 } else { (n * f / (f - d * (f - n))) as f32 };
            }
        }
        Frame { intrinsics: self.intrinsics(data.model(), cam), pose: camera_pose(data, cam), depth, rgb: Vec::new() }
    }

    fn intrinsics(&self, model: &Model, cam: usize) -> Intrinsics {
        Intrinsics::from_fovy(self.width, self.height, model.cam_fovy(cam))
    }
}

/// World-from-camera pose in OpenCV axes (MuJoCo's camera looks down its -z with y up).
pub fn camera_pose(data: &Data, cam: usize) -> Isometry3<f64> {
    let p = &data.cam_xpos()[3 * cam..3 * cam + 3];
    let m = &data.cam_xmat()[9 * cam..9 * cam + 9];
    let r_mj = Matrix3::new(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8]);
    let flip = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0));
    let rot = Rotation3::from_matrix_unchecked(r_mj * flip);
    Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), UnitQuaternion::from_rotation_matrix(&rot))
}
