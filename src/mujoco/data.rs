use std::sync::Arc;

use super::error::MjError;
use super::model::Model;
use super::sys;
use super::last_error;

/// One active contact between two geoms, with the force it transmits.
#[derive(Debug, Clone, Copy)]
pub struct Contact {
    pub geom1: usize,
    pub geom2: usize,
    /// Distance between the surfaces (negative: penetration), metres.
    pub dist: f64,
    pub pos: [f64; 3],
    /// Contact normal (world frame), pointing from geom1 towards geom2.
    pub normal: [f64; 3],
    /// Force/torque in the contact frame: normal force first, then tangential.
    pub force: [f64; 6],
}

/// The most each fixed-size buffer of an mjData has held since it was made or reset.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct BufferUse {
    /// Contacts, of `nconmax`.
    pub contacts: usize,
    /// Scalar constraint rows, of `njmax`.
    pub constraints: usize,
    /// Stack mjtNums, of `nstack`.
    pub stack: usize,
}

/// Joint positions sampled while stepping, at most one per `period` of simulated time: enough
/// to replay a trial for a video (`trial::video`) without touching its physics.
#[derive(Debug, Clone, Default)]
pub struct Trajectory {
    pub period: f64,
    next: f64,
    /// (simulated time, qpos) in time order.
    pub samples: Vec<(f64, Vec<f64>)>,
}

/// Simulation state for one model. Not shared between threads; each worker makes its own.
pub struct Data {
    model: Arc<Model>,
    // Invariant: non-null, made by mj_makeData for `model`, freed only in Drop.
    ptr: *mut sys::mjData,
    recording: Option<Trajectory>,
}

// SAFETY: an mjData is plain memory owned by this struct; moving it to another thread is
// fine as long as one thread uses it at a time, which &mut self enforces.
unsafe impl Send for Data {}

macro_rules! array_accessors {
    ($($get:ident, $get_mut:ident, $field:ident, $len:expr;)*) => {$(
        pub fn $get(&self) -> &[f64] {
            let n = $len(&*self.model);
            // SAFETY: MuJoCo sizes this array as the length expression above.
            unsafe { std::slice::from_raw_parts(self.raw().$field, n) }
        }
        pub fn $get_mut(&mut self) -> &mut [f64] {
            let n = $len(&*self.model);
            // SAFETY: as above; &mut self gives exclusive access.
            unsafe { std::slice::from_raw_parts_mut(self.raw().$field, n) }
        }
    )*};
}

impl Data {
    pub fn new(model: Arc<Model>) -> Result<Data, MjError> {
        let mut ptr: *mut sys::mjData = std::ptr::null_mut();
        // SAFETY: model.ptr is valid; ptr receives a new mjData or stays null.
        let rc = unsafe { sys::gs_make_data(model.ptr, &mut ptr) };
        if rc != 0 || ptr.is_null() {
            return Err(MjError::Fatal(format!("mj_makeData: {}", last_error())));
        }
        Ok(Data { model, ptr, recording: None })
    }

    pub fn model(&self) -> &Arc<Model> {
        &self.model
    }

    pub(crate) fn raw_ptr(&mut self) -> *mut sys::mjData {
        self.ptr
    }

    fn raw(&self) -> &sys::mjData {
        // SAFETY: ptr valid for self's lifetime (struct invariant).
        unsafe { &*self.ptr }
    }

    pub fn time(&self) -> f64 {
        self.raw().time
    }

    /// Advance one timestep; MuJoCo errors and warnings (instability, full buffers) become `Err`.
    pub fn step(&mut self) -> Result<(), MjError> {
        // On a bad state MuJoCo resets the data (time 0 included): keep the step's start time
        // for the report.
        let start = self.time();
        // SAFETY: model and data pointers are valid and belong together.
        let rc = unsafe { sys::gs_step(self.model.ptr, self.ptr) };
        if rc != 0 {
            return Err(MjError::Fatal(last_error()));
        }
        self.check_warnings(start)?;
        self.sample();
        Ok(())
    }

    /// From now on keep qpos every `period` seconds of simulated time (and now).
    pub fn start_recording(&mut self, period: f64) {
        self.recording = Some(Trajectory { period, next: self.time(), samples: Vec::new() });
        self.sample();
    }

    /// Stop recording and hand over what was kept.
    pub fn take_recording(&mut self) -> Option<Trajectory> {
        self.recording.take()
    }

    fn sample(&mut self) {
        let time = self.time();
        if self.recording.as_ref().is_some_and(|r| time + 1e-9 >= r.next) {
            let q = self.qpos().to_vec();
            let r = self.recording.as_mut().expect("checked above");
            r.samples.push((time, q));
            // On a fixed grid, so a timestep that does not divide the period does not drift.
            r.next += r.period;
            if r.next <= time {
                r.next = time + r.period;
            }
        }
    }

    /// Compute positions, velocities, contacts and forces without advancing time.
    pub fn forward(&mut self) -> Result<(), MjError> {
        // SAFETY: as step().
        let start = self.time();
        let rc = unsafe { sys::gs_forward(self.model.ptr, self.ptr) };
        if rc != 0 {
            return Err(MjError::Fatal(last_error()));
        }
        self.check_warnings(start)
    }

    /// Positions, orientations and the quantities Jacobians need (mj_kinematics + mj_comPos),
    /// without collision detection or dynamics: cheap enough for inverse kinematics.
    pub fn kinematics(&mut self) {
        // SAFETY: pointers valid; these stages raise no MuJoCo errors.
        unsafe {
            sys::mj_kinematics(self.model.ptr, self.ptr);
            sys::mj_comPos(self.model.ptr, self.ptr);
            sys::mj_camlight(self.model.ptr, self.ptr);
        }
    }

    /// Back to the model's reference configuration (qpos0, zero velocity, time 0).
    pub fn reset(&mut self) {
        // SAFETY: pointers valid; mj_resetData raises no errors.
        unsafe { sys::mj_resetData(self.model.ptr, self.ptr) }
    }

    /// Turn MuJoCo's warning counters into an error; `time` is the start of the step that
    /// raised them.
    fn check_warnings(&mut self, time: f64) -> Result<(), MjError> {
        // SAFETY: warning has mjNWARNING entries; we only read and zero counters.
        let w = unsafe { &mut (*self.ptr).warning };
        let fired = |i: u32| w[i as usize].number > 0;
        let result = if fired(sys::mjWARN_BADQACC) {
            Err(MjError::Unstable { time, what: "qacc" })
        } else if fired(sys::mjWARN_BADQVEL) {
            Err(MjError::Unstable { time, what: "qvel" })
        } else if fired(sys::mjWARN_BADQPOS) {
            Err(MjError::Unstable { time, what: "qpos" })
        } else if fired(sys::mjWARN_BADCTRL) {
            Err(MjError::Unstable { time, what: "ctrl" })
        } else if fired(sys::mjWARN_CONTACTFULL) {
            Err(MjError::ContactBufferFull { time, limit: self.model.nconmax() as i32 })
        } else if fired(sys::mjWARN_CNSTRFULL) {
            Err(MjError::ConstraintBufferFull { time })
        } else {
            Ok(())
        };
        if result.is_err() {
            for s in w.iter_mut() {
                s.number = 0;
            }
        }
        result
    }

    array_accessors! {
        qpos, qpos_mut, qpos, |m: &Model| m.nq();
        qvel, qvel_mut, qvel, |m: &Model| m.nv();
        ctrl, ctrl_mut, ctrl, |m: &Model| m.nu();
        qfrc_applied, qfrc_applied_mut, qfrc_applied, |m: &Model| m.nv();
        qfrc_bias, qfrc_bias_mut, qfrc_bias, |m: &Model| m.nv();
        xpos, xpos_mut, xpos, |m: &Model| 3 * m.nbody();
        xquat, xquat_mut, xquat, |m: &Model| 4 * m.nbody();
        xipos, xipos_mut, xipos, |m: &Model| 3 * m.nbody();
        xmat, xmat_mut, xmat, |m: &Model| 9 * m.nbody();
        site_xpos, site_xpos_mut, site_xpos, |m: &Model| 3 * m.nsite();
        site_xmat, site_xmat_mut, site_xmat, |m: &Model| 9 * m.nsite();
        geom_xpos, geom_xpos_mut, geom_xpos, |m: &Model| 3 * m.ngeom();
        geom_xmat, geom_xmat_mut, geom_xmat, |m: &Model| 9 * m.ngeom();
        cam_xpos, cam_xpos_mut, cam_xpos, |m: &Model| 3 * m.ncam();
        cam_xmat, cam_xmat_mut, cam_xmat, |m: &Model| 9 * m.ncam();
        cvel, cvel_mut, cvel, |m: &Model| 6 * m.nbody();
        qacc_warmstart, qacc_warmstart_mut, qacc_warmstart, |m: &Model| m.nv();
    }

    pub fn set_time(&mut self, t: f64) {
        // SAFETY: plain field write through our exclusive pointer.
        unsafe { (*self.ptr).time = t }
    }

    /// Translational (`jacp`) and rotational (`jacr`) Jacobians of a site, each 3×nv row-major.
    pub fn jac_site(&self, site: usize) -> Result<(Vec<f64>, Vec<f64>), MjError> {
        if site >= self.model.nsite() {
            return Err(MjError::Invalid(format!("site id {site} out of range")));
        }
        let nv = self.model.nv();
        let mut jacp = vec![0.0; 3 * nv];
        let mut jacr = vec![0.0; 3 * nv];
        // SAFETY: buffers are 3*nv as MuJoCo requires; site id checked.
        unsafe {
            sys::mj_jacSite(self.model.ptr, self.ptr, jacp.as_mut_ptr(), jacr.as_mut_ptr(), site as i32)
        };
        Ok((jacp, jacr))
    }

    /// Peak use of the contact, constraint and stack buffers (see `BufferUse`).
    pub fn buffer_use(&self) -> BufferUse {
        let d = self.raw();
        BufferUse { contacts: d.maxuse_con as usize, constraints: d.maxuse_efc as usize, stack: d.maxuse_stack as usize }
    }

    /// Bytes of this mjData's main buffer and stack.
    pub fn allocated_bytes(&self) -> usize {
        let d = self.raw();
        d.nbuffer as usize + d.nstack as usize * std::mem::size_of::<f64>()
    }

    pub fn ncon(&self) -> usize {
        self.raw().ncon as usize
    }

    /// The active contacts with their forces (valid after step/forward).
    pub fn contacts(&self) -> Vec<Contact> {
        let n = self.ncon();
        let mut out = Vec::with_capacity(n);
        for i in 0..n {
            // SAFETY: contact has at least ncon valid entries.
            let c = unsafe { &*self.raw().contact.add(i) };
            let mut force = [0.0; 6];
            // SAFETY: i < ncon; force has the 6 entries mj_contactForce writes.
            unsafe { sys::mj_contactForce(self.model.ptr, self.ptr, i as i32, force.as_mut_ptr()) };
            out.push(Contact {
                geom1: c.geom1 as usize,
                geom2: c.geom2 as usize,
                dist: c.dist,
                pos: c.pos,
                normal: [c.frame[0], c.frame[1], c.frame[2]],
                force,
            });
        }
        out
    }
}

impl Clone for Data {
    fn clone(&self) -> Data {
        // SAFETY: mj_copyData with a null destination allocates a new mjData copy.
        let ptr = unsafe { sys::mj_copyData(std::ptr::null_mut(), self.model.ptr, self.ptr) };
        assert!(!ptr.is_null(), "mj_copyData out of memory");
        Data { model: self.model.clone(), ptr, recording: None }
    }
}

impl Drop for Data {
    fn drop(&mut self) {
        // SAFETY: ptr came from mj_makeData/mj_copyData and is freed once.
        unsafe { sys::mj_deleteData(self.ptr) }
    }
}
