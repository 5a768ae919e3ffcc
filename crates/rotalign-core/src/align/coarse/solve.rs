//! The inertial-frame coarse attitude as a least-squares problem, and its covariance.
//!
//! Epoch k gives r_k = V^{i0}(τ_k) (analytic) and b_k = V^{ib0}(τ_k) (from the data) with
//! b_k = Cᵀ r_k + A_k ∇ + noise, A_k = ∫₀^τk C_p^{ib0} dt. The information on heading is the
//! tiny cross-gravity part of r_k (≈ Ω cos L·τ/2 of |r_k|), so the problem is ill-conditioned
//! by 1/(Ω cos L τ): 10⁴ at 10 s, 10⁶ at 89.5° latitude. Anything that forms normal equations
//! (JᵀJ, or the 3×3 SVD of Σ r bᵀ, which nalgebra computes from the eigenvectors of BᵀB) squares
//! that to 10⁸…10¹² and loses the heading in double precision. So:
//!
//! 1. a start from Davenport's q-method: the largest eigenvector of the symmetric 4×4 K matrix
//!    (Householder tridiagonalisation, backward stable: its error is eps·|K|/gap, ≈ 1e-7 rad at
//!    the shortest windows, well inside the linear region);
//! 2. Gauss–Newton on (δ, ∇) — C ← C·exp([δ×]) — each step a least-squares solve by the SVD of
//!    the stacked, weighted Jacobian itself (never JᵀJ), with the prior ∇ ~ N(0, σ_∇²) as three
//!    extra rows. Converged when the step is below 1e-14 rad.
//!
//! **Covariance.** At convergence the estimate is linear in the errors of the rows:
//! x̂ − x = M·n with M = (WJ)⁺W. The row errors are modelled from the sensor priors, so
//! P = M Σ Mᵀ is the first-order covariance of this estimator (not of an ideal one):
//!
//! - accelerometer white noise N_a: Cov(δb_j, δb_k) = N_a² min(τ_j, τ_k) I (isotropic);
//! - gyro white noise N_g: the attitude error ψ(s) is a random walk and δb = −[a×]∫ψ ds, with a
//!   the (nearly constant) specific force in ib0: N_g²(τ_s²τ_l/2 − τ_s³/6)[a×][a×]ᵀ, τ_s ≤ τ_l;
//! - gyro bias ε (1σ σ_ε each axis): ψ(s) = A(s)ε, so δb_k = −[a×]D_k ε, D_k = ∫₀^τk A dt;
//! - accelerometer bias: the prior rows when ∇ is estimated, else A_j σ_∇² A_kᵀ in the rows.

use crate::attitude::{quat_from_rotvec, skew};
use crate::error::{CoreError, CoreResult};
use nalgebra::{DMatrix, DVector, Matrix3, Matrix4, SymmetricEigen, Vector3};

/// One epoch of the inertial-frame problem.
#[derive(Clone, Copy, Debug)]
pub struct Epoch {
    /// τ = t − t0, s.
    pub tau: f64,
    /// V^{i0}(τ), m/s.
    pub r: Vector3<f64>,
    /// V^{ib0}(τ) at the rotation axis, m/s.
    pub b: Vector3<f64>,
    /// A(τ) = ∫₀^τ C_p^{ib0} dt, s.
    pub a: Matrix3<f64>,
    /// D(τ) = ∫₀^τ A dt, s².
    pub d: Matrix3<f64>,
}

/// The error sources of the rows, 1σ (SI).
#[derive(Clone, Copy, Debug)]
pub struct Priors {
    /// Gyro ARW, rad/√s.
    pub gyro_white: f64,
    /// Accelerometer VRW, m/s/√s.
    pub accel_white: f64,
    /// Gyro bias, rad/s (each axis).
    pub gyro_bias: f64,
    /// Accelerometer bias, m/s² (each axis).
    pub accel_bias: f64,
}

/// Solution: C = C_p^n(t0), the accelerometer bias (zero when not estimated) and the covariance
/// of the attitude error δ (C_true = Ĉ·exp([δ×]), p frame at t0), rad².
#[derive(Clone, Copy, Debug)]
pub struct Solution {
    /// C_{ib0}^{i0} = C_p^n(t0).
    pub c: Matrix3<f64>,
    /// Estimated ∇ (p frame at t0), m/s².
    pub accel_bias: Vector3<f64>,
    /// Covariance of δ, rad².
    pub p_delta: Matrix3<f64>,
    /// Cross-covariance of the error of δ (estimate minus truth) with the true ∇, rad·m/s².
    pub delta_accel_cross: Matrix3<f64>,
}

/// Davenport's q-method for r_k ≈ C b_k: C maximises tr(Cᵀ B), B = Σ r bᵀ. With the attitude
/// matrix A = Cᵀ (b = A r) the optimal quaternion is the eigenvector of the largest eigenvalue of
/// K = [[S − tr(B)I, z], [zᵀ, tr(B)]], S = Bᵀ + B, z = Σ b × r.
pub fn q_method(epochs: &[Epoch]) -> CoreResult<Matrix3<f64>> {
    // Davenport's B for b = A r is Σ b rᵀ = Bᵀ of the above.
    let bd: Matrix3<f64> = epochs.iter().map(|e| e.b * e.r.transpose()).sum();
    let z: Vector3<f64> = epochs.iter().map(|e| e.b.cross(&e.r)).sum();
    let tr = bd.trace();
    let s = bd + bd.transpose() - Matrix3::identity() * tr;
    let mut k = Matrix4::<f64>::zeros();
    k.fixed_view_mut::<3, 3>(0, 0).copy_from(&s);
    k.fixed_view_mut::<3, 1>(0, 3).copy_from(&z);
    k.fixed_view_mut::<1, 3>(3, 0).copy_from(&z.transpose());
    k[(3, 3)] = tr;
    let eig = SymmetricEigen::new(k);
    let imax = eig.eigenvalues.imax();
    let q = eig.eigenvectors.column(imax);
    let (qv, q4) = (Vector3::new(q[0], q[1], q[2]), q[3]);
    let n2 = qv.norm_squared() + q4 * q4;
    if !(n2.is_finite() && n2 > 0.5) {
        return Err(CoreError::data("coarse alignment", "the attitude problem has no solution (non-finite data?)"));
    }
    // Shuster's attitude matrix A(q) = (q4² − |q|²)I + 2qqᵀ − 2q4[q×] maps r to b.
    let a = Matrix3::identity() * (q4 * q4 - qv.norm_squared()) + 2.0 * qv * qv.transpose() - 2.0 * q4 * skew(&qv);
    Ok(a.transpose() / n2)
}

/// Row covariance of the stacked epochs (3N × 3N), from the priors.
pub(super) fn row_covariance(epochs: &[Epoch], pr: &Priors, bias_in_rows: bool) -> DMatrix<f64> {
    let n = epochs.len();
    // Specific force in ib0: the last epoch's mean (it turns only with the Earth, ≤ 1e-2 rad).
    let last = &epochs[n - 1];
    let ax = skew(&(last.b / last.tau));
    let axx = ax * ax.transpose();
    let mut sig = DMatrix::<f64>::zeros(3 * n, 3 * n);
    for (j, ej) in epochs.iter().enumerate() {
        for (k, ek) in epochs.iter().enumerate().skip(j) {
            let (ts, tl) = (ej.tau.min(ek.tau), ej.tau.max(ek.tau));
            let mut blk = Matrix3::identity() * (pr.accel_white.powi(2) * ts)
                + axx * (pr.gyro_white.powi(2) * (ts * ts * tl / 2.0 - ts.powi(3) / 6.0))
                + ax * ej.d * ek.d.transpose() * ax.transpose() * pr.gyro_bias.powi(2);
            if bias_in_rows {
                blk += ej.a * ek.a.transpose() * pr.accel_bias.powi(2);
            }
            sig.fixed_view_mut::<3, 3>(3 * j, 3 * k).copy_from(&blk);
            sig.fixed_view_mut::<3, 3>(3 * k, 3 * j).copy_from(&blk.transpose());
        }
    }
    sig
}

/// Least squares on the stacked, weighted system, solved by SVD of the matrix itself.
fn lstsq(j: &DMatrix<f64>) -> CoreResult<DMatrix<f64>> {
    let svd = j.clone().svd(true, true);
    svd.pseudo_inverse(0.0).map_err(|_| CoreError::data("coarse alignment", "the attitude/bias problem is singular"))
}

/// Solve for C (and ∇ when `estimate_bias`) and the covariance of δ.
pub fn solve(epochs: &[Epoch], pr: &Priors, estimate_bias: bool) -> CoreResult<Solution> {
    if epochs.len() < 2 {
        return Err(CoreError::invalid("coarse duration", "at least two epochs (a window of several seconds)"));
    }
    let last = &epochs[epochs.len() - 1];
    // Row scale: the epoch noise at the end of the window (floored so an ideal tuning still
    // weights the prior rows sensibly), with the specific force |V|/τ seen in the data; the
    // prior rows are scaled by 1/σ_∇.
    let f = last.b.norm() / last.tau;
    let s_e =
        (pr.accel_white.powi(2) * last.tau + (f * pr.gyro_white).powi(2) * last.tau.powi(3) / 3.0).sqrt().max(1e-9);
    let with_bias = estimate_bias && pr.accel_bias > 0.0;
    let nx = if with_bias { 6 } else { 3 };
    let rows = 3 * epochs.len() + if with_bias { 3 } else { 0 };
    let mut c = q_method(epochs)?;
    let mut bias = Vector3::zeros();
    let mut pinv = DMatrix::<f64>::zeros(nx, rows);
    for iter in 0..8 {
        let mut j = DMatrix::<f64>::zeros(rows, nx);
        let mut e = DVector::<f64>::zeros(rows);
        for (k, ep) in epochs.iter().enumerate() {
            let u = c.transpose() * ep.r;
            // b ≈ (Ĉ exp([δ×]))ᵀ r + A∇ = u + [u×]δ + A∇.
            let res = ep.b - u - ep.a * bias;
            j.view_mut((3 * k, 0), (3, 3)).copy_from(&(skew(&u) / s_e));
            if with_bias {
                j.view_mut((3 * k, 3), (3, 3)).copy_from(&(ep.a / s_e));
            }
            e.rows_mut(3 * k, 3).copy_from(&(res / s_e));
        }
        if with_bias {
            let r0 = 3 * epochs.len();
            for i in 0..3 {
                // Prior row: 0 = ∇_i + n, n ~ N(0, σ_∇²); the prior pulls ∇ itself to zero.
                j[(r0 + i, 3 + i)] = 1.0 / pr.accel_bias;
                e[r0 + i] = -bias[i] / pr.accel_bias;
            }
        }
        pinv = lstsq(&j)?;
        let step = &pinv * e;
        let delta = Vector3::new(step[0], step[1], step[2]);
        c *= quat_from_rotvec(&delta).to_rotation_matrix().into_inner();
        if with_bias {
            bias += Vector3::new(step[3], step[4], step[5]);
        }
        if iter > 0 && delta.norm() < 1e-14 {
            break;
        }
    }
    // Covariance of x̂ − x = M n with M = pinv·W (W = 1/s_e on epoch rows, 1/σ_∇ on the prior).
    let sig = row_covariance(epochs, pr, !with_bias);
    let ne = 3 * epochs.len();
    let m_e = pinv.columns(0, ne) / s_e;
    let mut p = &m_e * sig * m_e.transpose();
    let mut delta_accel_cross = Matrix3::zeros();
    if with_bias {
        // Prior rows carry n = −∇/σ_∇: unit variance after the weight, and Cov(n, ∇) = −σ_∇ I,
        // so the estimate's error M_p n has Cov(·, ∇) = −σ_∇ M_p.
        let m_p = pinv.columns(ne, 3);
        p += m_p * m_p.transpose();
        delta_accel_cross = Matrix3::from_fn(|i, k| -pr.accel_bias * m_p[(i, k)]);
    }
    let p_delta = Matrix3::from_fn(|i, k| p[(i, k)]);
    Ok(Solution { c, accel_bias: bias, p_delta, delta_accel_cross })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::attitude::dcm_from_heading_pitch_roll;

    // Noise-free vectors: the q-method returns the rotation to rounding.
    #[test]
    fn q_method_recovers_a_rotation() {
        let c = dcm_from_heading_pitch_roll(2.0, 0.1, -0.2);
        let rs = [Vector3::new(0.0, 0.0, 9.8), Vector3::new(0.3, -0.2, 9.7), Vector3::new(1.0, 2.0, 3.0)];
        let epochs: Vec<Epoch> = rs
            .iter()
            .enumerate()
            .map(|(i, r)| Epoch {
                tau: i as f64 + 1.0,
                r: *r,
                b: c.transpose() * r,
                a: Matrix3::zeros(),
                d: Matrix3::zeros(),
            })
            .collect();
        let m = q_method(&epochs).unwrap();
        assert!((m - c).norm() < 1e-12);
    }
}
