//! Offscreen rendering: an OSMesa context plus MuJoCo's mjrContext/mjvScene.
//!
//! Invariants: OSMesa contexts are current per thread, so a `GlRenderer` holds raw pointers
//! and is therefore neither Send nor Sync — create one per worker thread. Each render call
//! makes its own context current first, so several renderers may live on one thread.
//! libEGL must never be loaded in this process: MuJoCo's GL loader would pick it before OSMesa.
use std::sync::Arc;

use super::data::Data;
use super::error::MjError;
use super::model::Model;
use super::sys;
use super::{ensure_handlers, last_error};

const GL_UNSIGNED_BYTE: u32 = 0x1401;
const OSMESA_RGBA: u32 = 0x1908;

pub struct GlRenderer {
    source: Arc<Model>,
    model: Model,
    ctx: sys::OSMesaContext,
    _buffer: Vec<u8>,
    con: Box<sys::mjrContext>,
    scn: Box<sys::mjvScene>,
    opt: Box<sys::mjvOption>,
    cam: Box<sys::mjvCamera>,
    width: usize,
    height: usize,
}

impl GlRenderer {
    /// A renderer for `model` producing `width`×`height` images.
    pub fn new(model: &Arc<Model>, width: usize, height: usize) -> Result<GlRenderer, MjError> {
        ensure_handlers();
        if width == 0 || height == 0 || width > 4096 || height > 4096 {
            return Err(MjError::Invalid(format!("image size {width}x{height} (allowed 1..4096)")));
        }
        let copy = model.render_copy(width, height)?;
        let buffer = vec![0u8; width * height * 4];
        // SAFETY: plain OSMesa calls; the context is destroyed in Drop, and `buffer` is
        // owned by the renderer so it outlives the context that draws into it.
        let ctx = unsafe { sys::OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, std::ptr::null_mut()) };
        if ctx.is_null() {
            return Err(MjError::Render("OSMesaCreateContextExt failed".into()));
        }
        let mut r = GlRenderer {
            source: model.clone(),
            model: copy,
            ctx,
            _buffer: buffer,
            con: Box::default(),
            scn: Box::default(),
            opt: Box::default(),
            cam: Box::default(),
            width,
            height,
        };
        r.make_current()?;
        // SAFETY: the structs are default-initialised by MuJoCo before use; the model copy
        // lives as long as the renderer; failures inside make* are trapped by the shim.
        unsafe {
            sys::mjv_defaultOption(&mut *r.opt);
            sys::mjv_defaultCamera(&mut *r.cam);
            sys::mjv_defaultScene(&mut *r.scn);
            sys::mjr_defaultContext(&mut *r.con);
            if sys::gs_make_scene(r.model.ptr, &mut *r.scn, 2000) != 0 {
                return Err(MjError::Render(format!("mjv_makeScene: {}", last_error())));
            }
            if sys::gs_make_context(r.model.ptr, &mut *r.con, sys::mjFONTSCALE_100 as i32) != 0 {
                return Err(MjError::Render(format!("mjr_makeContext: {}", last_error())));
            }
        }
        if (r.con.offWidth as usize) < width || (r.con.offHeight as usize) < height {
            return Err(MjError::Render(format!(
                "offscreen buffer is {}x{}, need {width}x{height}",
                r.con.offWidth, r.con.offHeight
            )));
        }
        for flag in [sys::mjRND_SHADOW, sys::mjRND_REFLECTION, sys::mjRND_SKYBOX] {
            r.scn.flags[flag as usize] = 0;
        }
        Ok(r)
    }

    pub fn size(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    fn make_current(&mut self) -> Result<(), MjError> {
        // SAFETY: ctx is a live OSMesa context; the buffer is w*h*4 bytes as declared.
        let ok = unsafe {
            sys::OSMesaMakeCurrent(
                self.ctx,
                self._buffer.as_mut_ptr() as *mut std::ffi::c_void,
                GL_UNSIGNED_BYTE,
                self.width as i32,
                self.height as i32,
            )
        };
        if ok == 0 {
            return Err(MjError::Render("OSMesaMakeCurrent failed".into()));
        }
        Ok(())
    }

    /// Render fixed camera `camera` into `rgb` (w*h*3) and raw depth-buffer values `depth`
    /// (w*h, in [0,1]); rows come out bottom-first, as OpenGL stores them.
    /// With `segmentation`, `rgb` instead encodes (scene-geom index + 1) per pixel.
    pub fn render_raw(
        &mut self,
        data: &mut Data,
        camera: usize,
        segmentation: bool,
        rgb: &mut [u8],
        depth: &mut [f32],
    ) -> Result<(), MjError> {
        if !Arc::ptr_eq(data.model(), &self.source) {
            return Err(MjError::Render("data belongs to a different model than this renderer".into()));
        }
        if camera >= self.model.ncam() {
            return Err(MjError::Render(format!("camera id {camera} out of range")));
        }
        let n = self.width * self.height;
        if rgb.len() != 3 * n || depth.len() != n {
            return Err(MjError::Invalid("render buffers have the wrong size".into()));
        }
        self.make_current()?;
        self.cam.type_ = sys::mjCAMERA_FIXED as i32;
        self.cam.fixedcamid = camera as i32;
        self.scn.flags[sys::mjRND_SEGMENT as usize] = segmentation as u8;
        self.scn.flags[sys::mjRND_IDCOLOR as usize] = segmentation as u8;
        // SAFETY: data and self.model share structure (checked via source above); buffers
        // have the sizes mjr_readPixels writes for this viewport.
        let rc = unsafe {
            sys::gs_render_offscreen(
                self.model.ptr,
                data.raw_ptr(),
                &*self.opt,
                &mut *self.cam,
                &mut *self.scn,
                &mut *self.con,
                self.width as i32,
                self.height as i32,
                rgb.as_mut_ptr(),
                depth.as_mut_ptr(),
            )
        };
        if rc != 0 {
            return Err(MjError::Render(last_error()));
        }
        Ok(())
    }

    /// (object type, object id) of scene geom `segid` from the last render (see mjvGeom).
    pub fn scene_geom_object(&self, segid: usize) -> Option<(i32, i32)> {
        if segid >= self.scn.ngeom as usize {
            return None;
        }
        // SAFETY: scn.geoms holds ngeom valid entries after mjv_updateScene.
        let g = unsafe { &*self.scn.geoms.add(segid) };
        Some((g.objtype, g.objid))
    }
}

impl Drop for GlRenderer {
    fn drop(&mut self) {
        // SAFETY: freeing the resources created in new(), each once; the context is made
        // current so mjr_freeContext releases GL objects in the right context.
        unsafe {
            let _ = self.make_current();
            sys::mjr_freeContext(&mut *self.con);
            sys::mjv_freeScene(&mut *self.scn);
            sys::OSMesaDestroyContext(self.ctx);
        }
    }
}
