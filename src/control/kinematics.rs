//! Differential kinematics on MuJoCo's site Jacobian: damped least squares, pose errors and a
//! numerical inverse-kinematics solver built on them.
use nalgebra::{DMatrix, DVector, Matrix6, Point3, Rotation3, UnitQuaternion, Vector3, Vector6};

use crate::mujoco::{Data, MjError};
use crate::robot::{site_position, site_rotation, Robot};

/// 6×n Jacobian of a site with respect to the arm's n joints: rows 0–2 linear, 3–5 angular
/// velocity in the world frame. Needs up-to-date kinematics in `data`.
pub fn arm_jacobian(data: &Data, robot: &Robot, site: usize) -> Result<DMatrix<f64>, MjError> {
    let (jacp, jacr) = data.jac_site(site)?;
    let nv = data.model().nv();
    let mut j = DMatrix::zeros(6, robot.dof());
    for (col, &dof) in robot.dof_adr.iter().enumerate() {
        for row in 0..3 {
            j[(row, col)] = jacp[row * nv + dof];
            j[(row + 3, col)] = jacr[row * nv + dof];
        }
    }
    Ok(j)
}

/// Error from a current to a target pose: translation, then rotation as an axis-angle vector
/// in the world frame.
pub fn pose_error(p: &Point3<f64>, r: &Rotation3<f64>, p_target: &Point3<f64>, r_target: &Rotation3<f64>) -> Vector6<f64> {
    let dp = p_target - p;
    // Through a quaternion: MuJoCo's matrices are orthonormal only to rounding, which can push
    // Rotation3's acos out of its domain near zero error.
    let dr = UnitQuaternion::from_rotation_matrix(&(r_target * r.inverse())).scaled_axis();
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

/// Damped least squares: joint motion that best produces twist `e`, with damping that grows
/// near singularities (where the smallest singular value of J drops below `sigma_min`).
pub fn dls(j: &DMatrix<f64>, e: &Vector6<f64>, lambda_max: f64, sigma_min: f64) -> DVector<f64> {
    let n = j.ncols();
    if !j.iter().chain(e.iter()).all(|x| x.is_finite()) {
        return DVector::zeros(n);
    }
    if n == 6 {
        // A six-joint arm in fixed-size arithmetic, the same operations (to the last bit) as
        // before arms other than the UR5 existed, which keeps its committed trials reproducible.
        let dq = dls6(&Matrix6::from_column_slice(j.as_slice()), e, lambda_max, sigma_min);
        return DVector::from_column_slice(dq.as_slice());
    }
    let jjt = j * j.transpose();
    let smallest = jjt.symmetric_eigenvalues().min().max(0.0).sqrt();
    let lambda = damping(smallest, lambda_max, sigma_min);
    let damped = jjt + DMatrix::identity(6, 6) * (lambda * lambda);
    match damped.cholesky() {
        Some(ch) => j.transpose() * ch.solve(&DVector::from_column_slice(e.as_slice())),
        None => DVector::zeros(n),
    }
}

fn damping(smallest_singular_value: f64, lambda_max: f64, sigma_min: f64) -> f64 {
    if smallest_singular_value >= sigma_min {
        1e-4
    } else {
        lambda_max * (1.0 - (smallest_singular_value / sigma_min).powi(2)).max(1e-4)
    }
}

fn dls6(j: &Matrix6<f64>, e: &Vector6<f64>, lambda_max: f64, sigma_min: f64) -> Vector6<f64> {
    let lambda = damping(j.singular_values().min(), lambda_max, sigma_min);
    let jjt = j * j.transpose() + Matrix6::identity() * (lambda * lambda);
    match jjt.cholesky() {
        Some(ch) => j.transpose() * ch.solve(e),
        None => Vector6::zeros(),
    }
}

/// Joint velocity towards `rest` that moves the site as little as first order allows: the
/// pull `gain (rest - q)` projected into the Jacobian's null space. Zero for arms with six
/// joints or fewer; it keeps a redundant arm's elbow from drifting towards its limits.
pub fn null_space_pull(j: &DMatrix<f64>, q: &[f64], rest: &[f64], gain: f64) -> DVector<f64> {
    let n = j.ncols();
    if n <= 6 {
        return DVector::zeros(n);
    }
    let pull = DVector::from_iterator(n, q.iter().zip(rest).map(|(q, r)| gain * (r - q)));
    let jjt = j * j.transpose();
    let Some(ch) = (jjt + DMatrix::identity(6, 6) * 1e-6).cholesky() else { return DVector::zeros(n) };
    let along = j.transpose() * ch.solve(&(j * &pull));
    pull - along
}

#[derive(Debug, thiserror::Error)]
#[error("inverse kinematics did not converge: {pos_err_mm:.2} mm, {rot_err_deg:.2} deg left")]
pub struct IkError {
    pub pos_err_mm: f64,
    pub rot_err_deg: f64,
}

/// Joint angles placing `site` at the target pose, starting from `seed`. Uses `scratch` (any
/// Data of the same model) for forward kinematics; joint limits are respected.
pub fn solve_ik(
    scratch: &mut Data,
    robot: &Robot,
    site: usize,
    target_p: &Point3<f64>,
    target_r: &Rotation3<f64>,
    seed: &[f64],
) -> Result<Vec<f64>, IkError> {
    let mut q = seed.to_vec();
    let mut err = Vector6::zeros();
    for _ in 0..200 {
        robot.set_arm_q(scratch, &q);
        scratch.kinematics();
        let p = site_position(scratch, site);
        let r = site_rotation(scratch, site);
        err = pose_error(&p, &r, target_p, target_r);
        if err.fixed_rows::<3>(0).norm() < 1e-6 && err.fixed_rows::<3>(3).norm() < 1e-6 {
            return Ok(q);
        }
        if !err.iter().all(|e| e.is_finite()) {
            break;
        }
        let j = arm_jacobian(scratch, robot, site).map_err(|_| IkError { pos_err_mm: f64::NAN, rot_err_deg: f64::NAN })?;
        let dq = dls(&j, &err, 0.05, 0.02);
        let scale = (0.5 / dq.amax()).min(1.0);
        for i in 0..robot.dof() {
            q[i] = (q[i] + scale * dq[i]).clamp(robot.limits[i].0, robot.limits[i].1);
        }
    }
    let pe = Vector3::new(err[0], err[1], err[2]).norm();
    let re = Vector3::new(err[3], err[4], err[5]).norm();
    if pe < 1e-4 && re < 1e-3 {
        return Ok(q);
    }
    Err(IkError { pos_err_mm: pe * 1e3, rot_err_deg: re.to_degrees() })
}
