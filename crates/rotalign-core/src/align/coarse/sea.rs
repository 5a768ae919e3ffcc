//! The inertial-frame coarse attitude on a swaying base (`align::sway` has the model): the
//! epochs carry the IMU's own velocity, b_k = Cᵀr_k + A_k∇ + G_k l + c + ẋ(τ_k), so the lever
//! arm l and c = −v(0) join (δ, ∇) as unknowns, the linear motion ẋ goes into the rows'
//! covariance, and the problem is solved by generalised least squares (docs/alignment.md, "A
//! swaying base").

use super::solve::{q_method, row_covariance, Epoch, Priors, Solution};
use crate::align::sway::{yaw_line, CoarseSway, Line, SwayModel, DAMPING, DEFAULT_LINES, MIN_SIGMA_V};
use crate::attitude::{quat_from_rotvec, rz, skew};
use crate::error::{CoreError, CoreResult};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// G = [ω_ib^x×]·C_b^x for an attitude C_p^x, the gyro rate ω_ip^p, the encoder angle θ and
/// rate θ̇ (x: the frame of C; b = p turned back by θ about the axis).
pub fn lever_jacobian(c_px: &Matrix3<f64>, omega_p: &Vector3<f64>, theta: f64, theta_rate: f64) -> Matrix3<f64> {
    let carrier_rate = c_px * (omega_p - Vector3::new(0.0, 0.0, theta_rate));
    skew(&carrier_rate) * c_px * rz(theta).transpose()
}

/// The sway's velocity covariance between two epochs (ib0 axes: z ≈ up at t0).
fn sway_block(lines: &[Line; 3], dt: f64) -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(
        lines[0].velocity_autocov(dt),
        lines[1].velocity_autocov(dt),
        lines[2].velocity_autocov(dt),
    ))
}

/// Prior 1σ of the constant c = −v(0), m/s (a ship's sway velocity is well under it).
const SIGMA_C: f64 = 2.0;

struct SeaFit {
    sol: Solution,
    lever: Vector3<f64>,
    lever_sigma: Vector3<f64>,
    offset: Vector3<f64>,
    residuals: Vec<Vector3<f64>>,
}

/// One generalised least-squares solve of (δ, ∇, l, c) with the sway lines in the rows.
fn gls(
    epochs: &[Epoch],
    g: &[Matrix3<f64>],
    pr: &Priors,
    lever_sigma: f64,
    lines: &[Line; 3],
    c_start: &Matrix3<f64>,
) -> CoreResult<SeaFit> {
    let n = epochs.len();
    let ne = 3 * n;
    let mut sigma = row_covariance(epochs, pr, false);
    for j in 0..n {
        for k in j..n {
            let blk = sway_block(lines, epochs[j].tau - epochs[k].tau);
            for a in 0..3 {
                sigma[(3 * j + a, 3 * k + a)] += blk[(a, a)];
                if j != k {
                    sigma[(3 * k + a, 3 * j + a)] += blk[(a, a)];
                }
            }
        }
    }
    // A white floor (0.1 mm/s) keeps the factor well-conditioned: a lightly damped oscillator's
    // covariance is nearly of low rank.
    for i in 0..ne {
        sigma[(i, i)] += 1e-8;
    }
    let chol =
        sigma.cholesky().ok_or_else(|| CoreError::data("coarse alignment", "the sway row covariance is singular"))?;
    let l = chol.l();
    let with_bias = pr.accel_bias > 0.0;
    let nx = 12;
    let rows = ne + 9;
    let mut c = *c_start;
    let (mut bias, mut lever, mut offset) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
    let mut pinv = DMatrix::<f64>::zeros(nx, rows);
    let mut residuals = vec![Vector3::zeros(); n];
    let sig_b = if with_bias { pr.accel_bias } else { 1e-9 };
    for iter in 0..10 {
        let mut j = DMatrix::<f64>::zeros(ne, nx);
        let mut e = DVector::<f64>::zeros(ne);
        for (k, ep) in epochs.iter().enumerate() {
            let u = c.transpose() * ep.r;
            let res = ep.b - u - ep.a * bias - g[k] * lever - offset;
            residuals[k] = res;
            j.view_mut((3 * k, 0), (3, 3)).copy_from(&skew(&u));
            j.view_mut((3 * k, 3), (3, 3)).copy_from(&ep.a);
            j.view_mut((3 * k, 6), (3, 3)).copy_from(&g[k]);
            j.view_mut((3 * k, 9), (3, 3)).copy_from(&Matrix3::identity());
            e.rows_mut(3 * k, 3).copy_from(&res);
        }
        let jw = l.solve_lower_triangular(&j).ok_or_else(|| CoreError::data("coarse alignment", "whitening failed"))?;
        let ew = l.solve_lower_triangular(&e).ok_or_else(|| CoreError::data("coarse alignment", "whitening failed"))?;
        let mut jt = DMatrix::<f64>::zeros(rows, nx);
        let mut et = DVector::<f64>::zeros(rows);
        jt.rows_mut(0, ne).copy_from(&jw);
        et.rows_mut(0, ne).copy_from(&ew);
        for i in 0..3 {
            // Priors: ∇ ~ N(0, σ∇²), l ~ N(0, σ_l²), c ~ N(0, σ_c²), each pulling its value to 0.
            jt[(ne + i, 3 + i)] = 1.0 / sig_b;
            et[ne + i] = -bias[i] / sig_b;
            jt[(ne + 3 + i, 6 + i)] = 1.0 / lever_sigma;
            et[ne + 3 + i] = -lever[i] / lever_sigma;
            jt[(ne + 6 + i, 9 + i)] = 1.0 / SIGMA_C;
            et[ne + 6 + i] = -offset[i] / SIGMA_C;
        }
        let svd = jt.svd(true, true);
        pinv = svd
            .pseudo_inverse(0.0)
            .map_err(|_| CoreError::data("coarse alignment", "the swaying-base attitude problem is singular"))?;
        let step = &pinv * et;
        let delta = Vector3::new(step[0], step[1], step[2]);
        c *= quat_from_rotvec(&delta).to_rotation_matrix().into_inner();
        bias += Vector3::new(step[3], step[4], step[5]);
        lever += Vector3::new(step[6], step[7], step[8]);
        offset += Vector3::new(step[9], step[10], step[11]);
        if iter > 0 && delta.norm() < 1e-13 {
            break;
        }
    }
    // Whitened rows and priors have unit covariance: P = pinv·pinvᵀ, and the ∇ prior row's
    // error n = −∇/σ∇ gives Cov(x̂ − x, ∇) = −σ∇·pinv[:, ∇ rows] (as in the still solve).
    let p = &pinv * pinv.transpose();
    let p_delta = Matrix3::from_fn(|i, k| p[(i, k)]);
    let delta_accel_cross =
        if with_bias { Matrix3::from_fn(|i, k| -pr.accel_bias * pinv[(i, ne + k)]) } else { Matrix3::zeros() };
    let lever_sigma_out = Vector3::new(p[(6, 6)].sqrt(), p[(7, 7)].sqrt(), p[(8, 8)].sqrt());
    Ok(SeaFit {
        sol: Solution { c, accel_bias: if with_bias { bias } else { Vector3::zeros() }, p_delta, delta_accel_cross },
        lever,
        lever_sigma: lever_sigma_out,
        offset,
        residuals,
    })
}

/// The lines the residuals give: per axis the RMS (floored) and the periodogram peak (clamped
/// to 4 s … a third of the window); x and y share the horizontal line.
fn lines_from_residuals(res: &[Vector3<f64>], spacing: f64, window: f64) -> [Line; 3] {
    let axis = |i: usize| -> Vec<f64> { res.iter().map(|r| r[i]).collect() };
    let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt();
    let (x, y, z) = (axis(0), axis(1), axis(2));
    let clamp = |p: f64| if p.is_finite() { p.clamp(4.0, (window / 3.0).max(4.0)) } else { 20.0 };
    let (rx, ry) = (rms(&x), rms(&y));
    let h_period = clamp(crate::base::dominant_period(if rx >= ry { &x } else { &y }, spacing).0);
    let h = Line { sigma_v: (0.5 * (rx * rx + ry * ry)).sqrt().max(MIN_SIGMA_V), period: h_period, damping: DAMPING };
    let v = Line {
        sigma_v: rms(&z).max(MIN_SIGMA_V),
        period: clamp(crate::base::dominant_period(&z, spacing).0),
        damping: DAMPING,
    };
    [h, h, v]
}

/// The inertial-frame coarse attitude on a swaying base: (δ, ∇, l, c) by GLS, twice (default
/// lines, then the residuals' own). `g[k]` is epoch k's lever Jacobian in ib0. Returns the
/// solution (as the still solve's) and the sway seen, with the start velocity still in ib0.
pub fn solve_at_sea(
    epochs: &[Epoch],
    g: &[Matrix3<f64>],
    pr: &Priors,
    model: &SwayModel,
    window: f64,
    headings: &[f64],
) -> CoreResult<(Solution, CoarseSway)> {
    if epochs.len() < 10 || g.len() != epochs.len() {
        return Err(CoreError::invalid("coarse duration", "at least ten epochs on a swaying base"));
    }
    let start = q_method(epochs)?;
    let spacing = if epochs.len() > 2 { epochs[2].tau - epochs[1].tau } else { 1.0 };
    let first_lines = model.lines.unwrap_or(DEFAULT_LINES);
    let mut fit = gls(epochs, g, pr, model.lever_sigma, &first_lines, &start)?;
    let mut lines = first_lines;
    if model.lines.is_none() {
        lines = lines_from_residuals(&fit.residuals, spacing, window);
        fit = gls(epochs, g, pr, model.lever_sigma, &lines, &fit.sol.c)?;
    }
    let sway = CoarseSway {
        lever: fit.lever,
        lever_sigma: fit.lever_sigma,
        velocity_start: -fit.offset,
        lines,
        yaw: model.yaw.unwrap_or(yaw_line(headings, spacing, window)),
    };
    Ok((fit.sol, sway))
}
