use std::ffi::{CStr, CString};
use std::path::Path;
use std::sync::Mutex;

use super::error::{MjError, ObjKind};
use super::sys;
use super::{ensure_handlers, last_error};

/// The XML parser keeps global state ("last loaded model"), so loads are serialised.
static LOAD_LOCK: Mutex<()> = Mutex::new(());

/// A compiled MuJoCo model. Immutable after loading, so it is shared between threads.
pub struct Model {
    // Invariant: non-null, produced by mj_loadXML/mj_copyModel, freed only in Drop.
    pub(crate) ptr: *mut sys::mjModel,
    source: String,
}

// SAFETY: MuJoCo never mutates an mjModel through the `const mjModel*` it takes in
// mj_step/mj_forward/mjv_updateScene; this wrapper only hands out shared references
// to its fields, and all mutation goes through `&mut self`.
unsafe impl Send for Model {}
unsafe impl Sync for Model {}

impl Model {
    /// Load an MJCF (or URDF) file from disk.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Model, MjError> {
        let path = path.as_ref();
        let name = path.display().to_string();
        if !path.is_file() {
            return Err(MjError::Load { file: name, message: "no such file".into() });
        }
        let c_path = CString::new(name.clone())
            .map_err(|_| MjError::Load { file: name.clone(), message: "path contains NUL".into() })?;
        load(&c_path, None, &name)
    }

    /// Compile a model from an in-memory MJCF string through MuJoCo's virtual file system.
    /// `name` labels errors; `<include>`d files are read from disk (use absolute paths).
    pub fn from_xml_str(xml: &str, name: &str) -> Result<Model, MjError> {
        ensure_handlers();
        let vfs_name = "graspsim_inline.xml";
        let bytes = xml.as_bytes();
        let vfs = Vfs::with_file(vfs_name, bytes).map_err(|m| MjError::Load { file: name.into(), message: m })?;
        let c_name = CString::new(vfs_name).unwrap();
        load(&c_name, Some(&vfs), name)
    }

    pub fn source(&self) -> &str {
        &self.source
    }

    fn raw(&self) -> &sys::mjModel {
        // SAFETY: ptr is valid for the lifetime of self (struct invariant).
        unsafe { &*self.ptr }
    }

    fn raw_mut(&mut self) -> &mut sys::mjModel {
        // SAFETY: as raw(); &mut self guarantees exclusive access.
        unsafe { &mut *self.ptr }
    }

    pub fn nq(&self) -> usize { self.raw().nq as usize }
    pub fn nv(&self) -> usize { self.raw().nv as usize }
    pub fn nu(&self) -> usize { self.raw().nu as usize }
    pub fn nbody(&self) -> usize { self.raw().nbody as usize }
    pub fn njnt(&self) -> usize { self.raw().njnt as usize }
    pub fn ngeom(&self) -> usize { self.raw().ngeom as usize }
    pub fn nsite(&self) -> usize { self.raw().nsite as usize }
    pub fn ncam(&self) -> usize { self.raw().ncam as usize }
    pub fn nconmax(&self) -> usize { self.raw().nconmax as usize }
    /// Rows available for scalar constraints (`<size njmax>`).
    pub fn njmax(&self) -> usize { self.raw().njmax as usize }
    /// mjtNums available on each mjData's stack (`<size nstack>`).
    pub fn nstack(&self) -> usize { self.raw().nstack as usize }
    pub fn timestep(&self) -> f64 { self.raw().opt.timestep }
    pub fn set_timestep(&mut self, dt: f64) { self.raw_mut().opt.timestep = dt; }
    pub fn extent(&self) -> f64 { self.raw().stat.extent }
    /// Near and far clipping planes in metres.
    pub fn clip_planes(&self) -> (f64, f64) {
        let m = self.raw();
        (m.vis.map.znear as f64 * m.stat.extent, m.vis.map.zfar as f64 * m.stat.extent)
    }

    fn count(&self, kind: ObjKind) -> usize {
        match kind {
            ObjKind::Body => self.nbody(),
            ObjKind::Joint => self.njnt(),
            ObjKind::Geom => self.ngeom(),
            ObjKind::Site => self.nsite(),
            ObjKind::Camera => self.ncam(),
            ObjKind::Actuator => self.nu(),
            ObjKind::Texture => self.raw().ntex as usize,
            ObjKind::Numeric => self.raw().nnumeric as usize,
        }
    }

    /// Id of the named object, or an error naming what is missing.
    pub fn id(&self, kind: ObjKind, name: &str) -> Result<usize, MjError> {
        let missing = || MjError::MissingName { kind, name: name.to_string() };
        let c = CString::new(name).map_err(|_| missing())?;
        // SAFETY: ptr valid; c is a NUL-terminated string that outlives the call.
        let id = unsafe { sys::mj_name2id(self.ptr, kind.mjobj(), c.as_ptr()) };
        if id < 0 { Err(missing()) } else { Ok(id as usize) }
    }

    /// Name of object `id` ("" for unnamed objects).
    pub fn name(&self, kind: ObjKind, id: usize) -> &str {
        if id >= self.count(kind) {
            return "";
        }
        let m = self.raw();
        let adr_table = match kind {
            ObjKind::Body => m.name_bodyadr,
            ObjKind::Joint => m.name_jntadr,
            ObjKind::Geom => m.name_geomadr,
            ObjKind::Site => m.name_siteadr,
            ObjKind::Camera => m.name_camadr,
            ObjKind::Actuator => m.name_actuatoradr,
            ObjKind::Texture => m.name_texadr,
            ObjKind::Numeric => m.name_numericadr,
        };
        // SAFETY: the address table has count(kind) entries (id checked above), each an
        // offset of a NUL-terminated string inside m.names (nnames bytes).
        unsafe {
            let adr = *adr_table.add(id) as usize;
            CStr::from_ptr(m.names.add(adr)).to_str().unwrap_or("")
        }
    }

    /// Names of all objects of a kind, in id order.
    pub fn names(&self, kind: ObjKind) -> Vec<String> {
        (0..self.count(kind)).map(|i| self.name(kind, i).to_string()).collect()
    }

    pub fn jnt_qposadr(&self, joint: usize) -> usize { self.slice_i32(self.raw().jnt_qposadr, self.njnt())[joint] as usize }
    pub fn jnt_dofadr(&self, joint: usize) -> usize { self.slice_i32(self.raw().jnt_dofadr, self.njnt())[joint] as usize }
    /// Joint type as MuJoCo's mjtJoint (0 free, 1 ball, 2 slide, 3 hinge).
    pub fn jnt_type(&self, joint: usize) -> i32 { self.slice_i32(self.raw().jnt_type, self.njnt())[joint] }
    pub fn jnt_range(&self, joint: usize) -> Option<(f64, f64)> {
        let limited = self.slice_u8(self.raw().jnt_limited, self.njnt())[joint] != 0;
        let r = self.slice_f64(self.raw().jnt_range, 2 * self.njnt());
        limited.then(|| (r[2 * joint], r[2 * joint + 1]))
    }
    pub fn jnt_body(&self, joint: usize) -> usize { self.slice_i32(self.raw().jnt_bodyid, self.njnt())[joint] as usize }
    /// Viscous damping of a degree of freedom (N m s/rad or N s/m).
    pub fn dof_damping(&self, dof: usize) -> f64 { self.slice_f64(self.raw().dof_damping, self.nv())[dof] }
    /// The data of a named `<custom><numeric>` entry, if the model has one.
    pub fn numeric(&self, name: &str) -> Option<&[f64]> {
        let id = self.id(ObjKind::Numeric, name).ok()?;
        let n = self.count(ObjKind::Numeric);
        let adr = self.slice_i32(self.raw().numeric_adr, n)[id] as usize;
        let size = self.slice_i32(self.raw().numeric_size, n)[id] as usize;
        Some(&self.slice_f64(self.raw().numeric_data, self.raw().nnumericdata as usize)[adr..adr + size])
    }
    pub fn body_mass(&self, body: usize) -> f64 { self.slice_f64(self.raw().body_mass, self.nbody())[body] }
    pub fn body_parent(&self, body: usize) -> usize { self.slice_i32(self.raw().body_parentid, self.nbody())[body] as usize }
    pub fn site_body(&self, site: usize) -> usize { self.slice_i32(self.raw().site_bodyid, self.nsite())[site] as usize }
    pub fn geom_body(&self, geom: usize) -> usize { self.slice_i32(self.raw().geom_bodyid, self.ngeom())[geom] as usize }
    /// Geom type as MuJoCo's mjtGeom (0 plane, 2 sphere, 3 capsule, 4 ellipsoid, 5 cylinder, 6 box, 7 mesh).
    pub fn geom_type(&self, geom: usize) -> i32 { self.slice_i32(self.raw().geom_type, self.ngeom())[geom] }
    pub fn geom_size(&self, geom: usize) -> [f64; 3] {
        let s = self.slice_f64(self.raw().geom_size, 3 * self.ngeom());
        [s[3 * geom], s[3 * geom + 1], s[3 * geom + 2]]
    }
    pub fn actuator_ctrlrange(&self, act: usize) -> Option<(f64, f64)> {
        let limited = self.slice_u8(self.raw().actuator_ctrllimited, self.nu())[act] != 0;
        let r = self.slice_f64(self.raw().actuator_ctrlrange, 2 * self.nu());
        limited.then(|| (r[2 * act], r[2 * act + 1]))
    }
    /// Camera vertical field of view in degrees.
    /// Reflectance of the geom's material (0 without one).
    pub fn geom_reflectance(&self, geom: usize) -> f32 {
        let mat = self.slice_i32(self.raw().geom_matid, self.ngeom())[geom];
        if mat < 0 {
            return 0.0;
        }
        // SAFETY: mat_reflectance has nmat entries and 0 <= mat < nmat for a geom's material.
        unsafe { std::slice::from_raw_parts(self.raw().mat_reflectance, self.raw().nmat as usize)[mat as usize] }
    }
    pub fn cam_fovy(&self, cam: usize) -> f64 { self.slice_f64(self.raw().cam_fovy, self.ncam())[cam] }
    /// The model's offscreen framebuffer size (`<visual><global offwidth offheight>`).
    pub fn offscreen_size(&self) -> (usize, usize) {
        let g = &self.raw().vis.global;
        (g.offwidth as usize, g.offheight as usize)
    }

    pub fn nlight(&self) -> usize { self.raw().nlight as usize }
    pub fn nmat(&self) -> usize { self.raw().nmat as usize }
    pub fn geom_matid(&self, geom: usize) -> i32 { self.slice_i32(self.raw().geom_matid, self.ngeom())[geom] }

    // Mutable views of the model fields domain randomisation changes. `&mut self`: only a
    // model not yet shared with a Data or renderer can be changed.
    /// Light directions, 3 per light.
    pub fn light_dir_mut(&mut self) -> &mut [f64] {
        let n = 3 * self.nlight();
        // SAFETY: light_dir holds 3·nlight doubles; &mut self gives exclusive access.
        unsafe { std::slice::from_raw_parts_mut(self.raw_mut().light_dir, n) }
    }
    /// Light diffuse colours, 3 per light.
    pub fn light_diffuse_mut(&mut self) -> &mut [f32] {
        let n = 3 * self.nlight();
        // SAFETY: light_diffuse holds 3·nlight floats.
        unsafe { std::slice::from_raw_parts_mut(self.raw_mut().light_diffuse, n) }
    }
    /// Material colours, 4 (RGBA) per material.
    pub fn mat_rgba_mut(&mut self) -> &mut [f32] {
        let n = 4 * self.nmat();
        // SAFETY: mat_rgba holds 4·nmat floats.
        unsafe { std::slice::from_raw_parts_mut(self.raw_mut().mat_rgba, n) }
    }
    /// Material reflectances, 1 per material.
    pub fn mat_reflectance_mut(&mut self) -> &mut [f32] {
        let n = self.nmat();
        // SAFETY: mat_reflectance holds nmat floats.
        unsafe { std::slice::from_raw_parts_mut(self.raw_mut().mat_reflectance, n) }
    }
    /// Per material: texture id (-1: none), uniform mapping flag, and 2D repeats (2 each).
    pub fn mat_texture_mut(&mut self) -> (&mut [i32], &mut [u8], &mut [f32]) {
        let n = self.nmat();
        let m = self.raw_mut();
        // SAFETY: mat_texid holds nmat ints, mat_texuniform nmat bytes and mat_texrepeat 2·nmat
        // floats; the three arrays do not overlap.
        unsafe {
            (
                std::slice::from_raw_parts_mut(m.mat_texid, n),
                std::slice::from_raw_parts_mut(m.mat_texuniform, n),
                std::slice::from_raw_parts_mut(m.mat_texrepeat, 2 * n),
            )
        }
    }
    /// One texture's width, height and RGB bytes (3 per texel, rows in order).
    pub fn tex_rgb_mut(&mut self, tex: usize) -> (usize, usize, &mut [u8]) {
        let m = self.raw_mut();
        assert!(tex < m.ntex as usize, "texture {tex} of {}", m.ntex);
        // SAFETY: tex < ntex (checked), so tex_width/height/adr have an entry for it, and the
        // texture's 3·width·height bytes lie inside tex_rgb from tex_adr on.
        unsafe {
            let (w, h) = (*m.tex_width.add(tex) as usize, *m.tex_height.add(tex) as usize);
            let adr = *m.tex_adr.add(tex) as usize;
            (w, h, std::slice::from_raw_parts_mut(m.tex_rgb.add(adr), 3 * w * h))
        }
    }
    /// Geom friction (sliding, torsional, rolling), 3 per geom.
    pub fn geom_friction_mut(&mut self) -> &mut [f64] {
        let n = 3 * self.ngeom();
        // SAFETY: geom_friction holds 3·ngeom doubles.
        unsafe { std::slice::from_raw_parts_mut(self.raw_mut().geom_friction, n) }
    }
    /// Body masses, 1 per body, and principal inertias, 3 per body.
    pub fn body_mass_inertia_mut(&mut self) -> (&mut [f64], &mut [f64]) {
        let n = self.nbody();
        let m = self.raw_mut();
        // SAFETY: body_mass holds nbody doubles and body_inertia 3·nbody; they do not overlap.
        unsafe { (std::slice::from_raw_parts_mut(m.body_mass, n), std::slice::from_raw_parts_mut(m.body_inertia, 3 * n)) }
    }
    /// Camera positions (3 per camera) and orientations (4 per camera, w x y z) in their body.
    pub fn cam_pose_mut(&mut self) -> (&mut [f64], &mut [f64]) {
        let n = self.ncam();
        let m = self.raw_mut();
        // SAFETY: cam_pos holds 3·ncam doubles and cam_quat 4·ncam; they do not overlap.
        unsafe { (std::slice::from_raw_parts_mut(m.cam_pos, 3 * n), std::slice::from_raw_parts_mut(m.cam_quat, 4 * n)) }
    }

    fn slice_i32(&self, p: *const i32, n: usize) -> &[i32] {
        // SAFETY: callers pass a model array together with its documented length.
        unsafe { std::slice::from_raw_parts(p, n) }
    }
    fn slice_f64(&self, p: *const f64, n: usize) -> &[f64] {
        // SAFETY: as slice_i32.
        unsafe { std::slice::from_raw_parts(p, n) }
    }
    fn slice_u8(&self, p: *const u8, n: usize) -> &[u8] {
        // SAFETY: as slice_i32.
        unsafe { std::slice::from_raw_parts(p, n) }
    }

    fn copy(&self) -> Result<Model, MjError> {
        let mut out: *mut sys::mjModel = std::ptr::null_mut();
        // SAFETY: self.ptr valid; out receives a fresh model or stays null on error.
        let rc = unsafe { sys::gs_copy_model(self.ptr, &mut out) };
        if rc != 0 || out.is_null() {
            return Err(MjError::Fatal(last_error()));
        }
        Ok(Model { ptr: out, source: self.source.clone() })
    }

    /// A copy for kinematics queries only (IK: positions, Jacobians; no collisions, no
    /// solver): its mjData has room for no contacts or constraints, so it costs kilobytes where
    /// the simulation's costs megabytes (MuJoCo 2.2 sizes mjData by njmax²). Never step it.
    pub fn kinematics_copy(&self) -> Result<Model, MjError> {
        let mut copy = self.copy()?;
        let m = copy.raw_mut();
        m.nconmax = 1;
        m.njmax = 1;
        // mj_kinematics, mj_comPos and mj_jac* allocate little or nothing on the stack.
        m.nstack = m.nstack.min(100_000);
        Ok(copy)
    }

    /// A copy whose offscreen buffer is `width`×`height` with multisampling off, for a renderer.
    pub(crate) fn render_copy(&self, width: usize, height: usize) -> Result<Model, MjError> {
        let mut copy = self.copy()?;
        let m = copy.raw_mut();
        m.vis.global.offwidth = width as i32;
        m.vis.global.offheight = height as i32;
        m.vis.quality.offsamples = 0;
        Ok(copy)
    }
}

impl Drop for Model {
    fn drop(&mut self) {
        // SAFETY: ptr came from MuJoCo and is freed exactly once here.
        unsafe { sys::mj_deleteModel(self.ptr) }
    }
}

fn load(c_name: &CStr, vfs: Option<&Vfs>, label: &str) -> Result<Model, MjError> {
    ensure_handlers();
    let _guard = LOAD_LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let mut err = vec![0u8; 1024];
    let mut out: *mut sys::mjModel = std::ptr::null_mut();
    let vfs_ptr = vfs.map_or(std::ptr::null(), |v| v.ptr as *const sys::mjVFS);
    // SAFETY: c_name is NUL-terminated; vfs_ptr is null or a live VFS; err has the size we pass.
    let rc = unsafe {
        sys::gs_load_xml(c_name.as_ptr(), vfs_ptr, err.as_mut_ptr() as *mut i8, err.len() as i32, &mut out)
    };
    if rc != 0 {
        return Err(MjError::Load { file: label.into(), message: last_error() });
    }
    if out.is_null() {
        let end = err.iter().position(|&b| b == 0).unwrap_or(err.len());
        let message = String::from_utf8_lossy(&err[..end]).trim().replace('\n', " ");
        return Err(MjError::Load { file: label.into(), message });
    }
    Ok(Model { ptr: out, source: label.into() })
}

/// A heap-allocated mjVFS (the struct is ~2 MB, too big for the stack).
struct Vfs {
    ptr: *mut sys::mjVFS,
}

impl Vfs {
    fn with_file(name: &str, bytes: &[u8]) -> Result<Vfs, String> {
        let layout = std::alloc::Layout::new::<sys::mjVFS>();
        // SAFETY: layout is non-zero sized; mj_defaultVFS initialises every field.
        let ptr = unsafe { std::alloc::alloc_zeroed(layout) as *mut sys::mjVFS };
        if ptr.is_null() {
            return Err("out of memory for the VFS".into());
        }
        let vfs = Vfs { ptr };
        let c_name = CString::new(name).map_err(|_| "bad VFS file name".to_string())?;
        // SAFETY: vfs.ptr is a valid, initialised mjVFS; after a successful
        // mj_makeEmptyFileVFS the new file is the last entry and owns `len` bytes.
        unsafe {
            sys::mj_defaultVFS(vfs.ptr);
            let rc = sys::mj_makeEmptyFileVFS(vfs.ptr, c_name.as_ptr(), bytes.len() as i32);
            if rc != 0 {
                return Err(format!("could not add '{name}' to the VFS (code {rc})"));
            }
            let idx = ((*vfs.ptr).nfile - 1) as usize;
            let dst = (*vfs.ptr).filedata[idx] as *mut u8;
            std::ptr::copy_nonoverlapping(bytes.as_ptr(), dst, bytes.len());
        }
        Ok(vfs)
    }
}

impl Drop for Vfs {
    fn drop(&mut self) {
        // SAFETY: ptr was allocated above with this layout and initialised by mj_defaultVFS.
        unsafe {
            sys::mj_deleteVFS(self.ptr);
            std::alloc::dealloc(self.ptr as *mut u8, std::alloc::Layout::new::<sys::mjVFS>());
        }
    }
}
