//! The inertial-frame coarse attitude on a swaying base (`align::sway` has the model): the
//! epochs carry the IMU's own velocity, b_k = Cᵀr_k + A_k∇ + G_k l + c + B_k m + ẋ(τ_k), so
//! the lever arm l, c = −v(0) and the gyro cross-couplings m join (δ, ∇) as unknowns, the
//! linear motion ẋ goes into the rows' covariance, and the problem is solved by generalised
//! least squares (docs/alignment.md, "A swaying base").
//!
//! **Cross-couplings.** A gyro that senses the rate about another axis (ω_m = (I + M)ω,
//! M_ij off the diagonal) turns the computed attitude by ψ(t) = ∫₀ᵗ C M ω ds (ib0 frame,
//! C_c = (I + [ψ×])C) and the inertial velocity by B m = ∫₀^τ ψ × f^{ib0} dt, linear in the
//! six M_ij. The sway's rates make this matter: the symmetric part M_xy + M_yx turns the sway
//! rate at twice the table angle, and a sway line beating with 2θ̇ rectifies it into a drift
//! the still model reads as heading (calm sea, the paper's 10″ couplings: coarse heading RMS
//! 689″ from the angular sway alone, against σ 184″ without them).

use super::solve::{q_method, row_covariance, Epoch, Priors, Solution};
use crate::align::sway::{yaw_line, CoarseSway, Line, SwayModel, DAMPING, DEFAULT_LINES, MIN_SIGMA_V};
use crate::attitude::{quat_from_rotvec, rz, skew};
use crate::error::{CoreError, CoreResult};
use nalgebra::{DMatrix, DVector, Matrix3, Matrix3x6, Vector3};

/// The six cross-couplings (gyro i, rate axis j): M_xy, M_xz, M_yx, M_yz, M_zx, M_zy.
pub const COUPLINGS: [(usize, usize); 6] = [(0, 1), (0, 2), (1, 0), (1, 2), (2, 0), (2, 1)];

/// The running integrals ψ_j = ∫ C e_i ω_j dt and B_j = ∫ ψ_j × f^{ib0} dt of each coupling.
#[derive(Clone, Debug, Default)]
pub struct CouplingIntegrals {
    psi: [Vector3<f64>; 6],
    b: [Vector3<f64>; 6],
}

impl CouplingIntegrals {
    /// Add one sample: `c_mid` is C_p^{ib0} at its middle, `dth` and `dv` its increments.
    pub fn step(&mut self, c_mid: &Matrix3<f64>, dth: &Vector3<f64>, dv: &Vector3<f64>) {
        let dv_ib = c_mid * dv;
        for (j, &(i, axis)) in COUPLINGS.iter().enumerate() {
            let before = self.psi[j];
            self.psi[j] += c_mid.column(i) * dth[axis];
            // ψ at the sample's middle (trapezoid) against its velocity increment.
            self.b[j] += (0.5 * (before + self.psi[j])).cross(&dv_ib);
        }
    }

    /// B_k = [B_1 … B_6] at this instant, m/s per rad of coupling.
    pub fn columns(&self) -> Matrix3x6<f64> {
        Matrix3x6::from_columns(&self.b)
    }
}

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

/// Re-solves with the residuals' own lines at most.
const MAX_LINE_PASSES: usize = 3;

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
#[allow(clippy::too_many_arguments)]
fn gls(
    epochs: &[Epoch],
    g: &[Matrix3<f64>],
    couplings: &[Matrix3x6<f64>],
    pr: &Priors,
    sigma_m: &[f64; 6],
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
    let nx = 18;
    let rows = ne + 15;
    // A zero coupling prior pins that coupling at zero (as a zero bias prior does ∇).
    let sig_m = sigma_m.map(|s| if s > 0.0 { s } else { 1e-12 });
    let mut m = nalgebra::Vector6::<f64>::zeros();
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
            let res = ep.b - u - ep.a * bias - g[k] * lever - offset - couplings[k] * m;
            residuals[k] = res;
            j.view_mut((3 * k, 0), (3, 3)).copy_from(&skew(&u));
            j.view_mut((3 * k, 3), (3, 3)).copy_from(&ep.a);
            j.view_mut((3 * k, 6), (3, 3)).copy_from(&g[k]);
            j.view_mut((3 * k, 9), (3, 3)).copy_from(&Matrix3::identity());
            j.view_mut((3 * k, 12), (3, 6)).copy_from(&couplings[k]);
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
        for i in 0..6 {
            jt[(ne + 9 + i, 12 + i)] = 1.0 / sig_m[i];
            et[ne + 9 + i] = -m[i] / sig_m[i];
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
        m += step.rows(12, 6);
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

/// The inertial-frame coarse attitude on a swaying base: (δ, ∇, l, c, m) by GLS, twice (default
/// lines, then the residuals' own). `g[k]` is epoch k's lever Jacobian in ib0, `couplings[k]`
/// its [`CouplingIntegrals::columns`], `sigma_m` the couplings' prior 1σ in [`COUPLINGS`]' order
/// (rad). Returns the
/// solution (as the still solve's) and the sway seen, with the start velocity still in ib0.
#[allow(clippy::too_many_arguments)]
pub fn solve_at_sea(
    epochs: &[Epoch],
    g: &[Matrix3<f64>],
    couplings: &[Matrix3x6<f64>],
    pr: &Priors,
    sigma_m: &[f64; 6],
    model: &SwayModel,
    window: f64,
    headings: &[f64],
) -> CoreResult<(Solution, CoarseSway)> {
    if epochs.len() < 10 || g.len() != epochs.len() || couplings.len() != epochs.len() {
        return Err(CoreError::invalid("coarse duration", "at least ten epochs on a swaying base"));
    }
    let start = q_method(epochs)?;
    let spacing = if epochs.len() > 2 { epochs[2].tau - epochs[1].tau } else { 1.0 };
    let first_lines = model.lines.unwrap_or(DEFAULT_LINES);
    let mut fit = gls(epochs, g, couplings, pr, sigma_m, model.lever_sigma, &first_lines, &start)?;
    let mut lines = first_lines;
    if model.lines.is_none() {
        // The first solve's residuals still hold what its wide default lines let through (the
        // couplings' share, pulled to zero by their prior against 5 cm/s of assumed motion):
        // re-solve until the lines settle (at anchor, couplings drawn per run: heading σ 286″
        // after one re-solve, 196″ after three, against an RMS of 165″).
        for _ in 0..MAX_LINE_PASSES {
            let next = lines_from_residuals(&fit.residuals, spacing, window);
            let settled = next.iter().zip(&lines).all(|(a, b)| (a.sigma_v / b.sigma_v - 1.0).abs() < 0.02);
            lines = next;
            fit = gls(epochs, g, couplings, pr, sigma_m, model.lever_sigma, &lines, &fit.sol.c)?;
            if settled {
                break;
            }
        }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::attitude::dcm_from_heading_pitch_roll;
    use crate::earth::Site;
    use crate::scheme::{Scheme, SchemeKind, SchemeParams};
    use crate::sea::{generate_at_sea, Harmonic, SeaState};
    use crate::sensor::{apply, Misalignment, SensorModel};
    use crate::strapdown::{Compensation, Strapdown};
    use crate::truth::{Carrier, TruthConfig};
    use crate::units::{ARCSEC, DEG};

    // The couplings' columns are the first-order velocity error they cause: the inertial
    // strapdown of a log with the six couplings minus that of the same ideal log equals B·m,
    // up to the second order of the attitude error (|ψ| ≈ 10″·π ≈ 2e-4 rad: 1e-3 relative
    // leaves room for the one-plus-previous algorithm's own error, 1e-9 m/s here).
    #[test]
    fn coupling_columns_are_the_strapdown_velocity_error() {
        let sch = Scheme::builtin(SchemeKind::Improved, &SchemeParams::paper()).unwrap();
        let site = Site::new(39.9 * DEG, 50.0).unwrap();
        let car = Carrier { site, c_bn: dcm_from_heading_pitch_roll(30.0 * DEG, 0.0, 0.0) };
        let wave = |a: f64, p: f64, ph: f64| vec![Harmonic { amplitude: a, period: p, phase: ph }];
        let sea = SeaState {
            pitch: wave(2.0 * DEG, 7.0, 0.0),
            roll: wave(4.0 * DEG, 10.0, 1.0),
            yaw: wave(1.0 * DEG, 20.0, 2.0),
            ..SeaState::default()
        };
        let ideal =
            generate_at_sea(&sch, &car, &TruthConfig::new(100.0, 120.0, Vector3::zeros()).unwrap(), &sea).unwrap();
        let mis = [10.0, -5.0, 3.0, 8.0, -7.0, 12.0].map(|x| x * ARCSEC);
        let mut sensor = SensorModel::ideal();
        sensor.gyro.misalignment =
            Misalignment { xy: mis[0], xz: mis[1], yx: mis[2], yz: mis[3], zx: mis[4], zy: mis[5] };
        let mut coupled = ideal.clone();
        apply(&sensor, 1, &mut coupled).unwrap();
        let run = |log: &crate::truth::ImuLog| {
            let mut sd =
                Strapdown::new(&Matrix3::identity(), Vector3::zeros(), &site, Compensation::OnePlusPrevious, 1.0)
                    .inertial();
            let mut ints = CouplingIntegrals::default();
            for k in 0..log.len() {
                let (dth, dv) = (Vector3::from(log.dtheta[k]), Vector3::from(log.dv[k]));
                let c_mid = (sd.q_pn() * quat_from_rotvec(&(0.5 * dth))).to_rotation_matrix().into_inner();
                ints.step(&c_mid, &dth, &dv);
                sd.update(&dth, &dv, log.dt(k));
            }
            (sd.v_n, ints.columns())
        };
        let ((v_ideal, _), (v_coupled, b)) = (run(&ideal), run(&coupled));
        let predicted = b * nalgebra::Vector6::from_row_slice(&mis);
        let got = v_coupled - v_ideal;
        assert!(predicted.norm() > 1e-3, "the couplings must matter here: {predicted:?}");
        assert!((got - predicted).norm() < 1e-3 * predicted.norm(), "{got:?} vs {predicted:?}");
    }
}
