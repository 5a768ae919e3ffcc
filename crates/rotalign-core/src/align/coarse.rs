//! Coarse alignment: analytic (still IMU) and inertial-frame (works while the IMU turns).
//!
//! **Analytic** (double vector): the mean specific force and angular rate over the window,
//! f̄^p and ω̄^p, against f^n = [0, 0, g] and ω_ie^n, solved by TRIAD. Only valid while the IMU
//! is still (the means of a turning IMU are smeared).
//!
//! **Inertial frame** (docs/theory.md §2.5, PSINS `aligni0`): C_p^n(t) = C_{i0}^n(t)·C_{ib0}^{i0}·C_p^{ib0}(t).
//! C_p^{ib0} and V^{ib0}(t) = ∫C_p^{ib0} f^p dt come from [`Strapdown`] run in a non-rotating,
//! gravity-free frame ([`Strapdown::inertial`]), so the turntable motion is handled by the gyros
//! themselves with the same coning/sculling as the navigation solution; V^{i0}(t) =
//! ∫C_n^{i0}(τ) f^n dτ is analytic. The constant C_{ib0}^{i0} = C_p^n(t0) is solved over epochs
//! every second (at most 200 epochs) by `solve`: a q-method start refined by Gauss–Newton on
//! (δ, ∇) whose steps are SVD least-squares solves of the stacked Jacobian (never the normal
//! equations, which square the 1/(Ω cos L τ) conditioning and lose the heading on short windows).
//! The accelerometer bias enters V^{ib0} as A(t)·∇ with A(t) = ∫C_p^{ib0} dt and is estimated
//! jointly with the prior N(0, σ_∇²); on a still IMU its horizontal part is inseparable from the
//! tilt and stays at the prior.
//!
//! **Error estimate.** The covariance of this estimator to first order: the solution is linear
//! in the epoch errors at convergence, and those are modelled from the priors (ARW, VRW, gyro and
//! accelerometer bias), see `solve`. Heading σ therefore follows the modulation of the scheme
//! (the gyro bias enters through ∫∫C_p^{ib0}) and the latitude (the heading rows scale as cos L).
//! The analytic method keeps the classical estimate: σ_ψ² = (N_g²/T + 12N_a²/(g²T³))/(Ω cos L)²
//! + (ε/(Ω cos L))² + (tan L·∇/g)², level ∇/g.

mod sea;
mod solve;

use crate::attitude::quat_from_rotvec;
pub use crate::config::{CoarseConfig, CoarseMethod};
use crate::earth::Site;
use crate::error::{CoreError, CoreResult};
use crate::findings::Finding;
use crate::strapdown::{Compensation, Strapdown};
use crate::truth::ImuLog;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
pub use solve::{q_method, Epoch, Priors, Solution};

/// Coarse alignment result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoarseResult {
    /// Method used.
    pub method: CoarseMethod,
    /// C_p^n at the start of the log (t_start).
    pub c_pn_start: Matrix3<f64>,
    /// Window actually used, s.
    pub duration: f64,
    /// Estimated 1σ of the level angles, rad.
    pub sigma_level: f64,
    /// Estimated 1σ of the heading, rad.
    pub sigma_heading: f64,
    /// Modulation residual |⟨Rz(θ)⟩| over the window (1 for a still IMU).
    pub modulation_residual: f64,
    /// Covariance of φ (E, N, U) at t_start, rad² (heading error = φ_U).
    pub phi_covariance: Matrix3<f64>,
    /// Cross-covariance of φ with the true accelerometer bias ∇ (p frame), rad·m/s²: after a
    /// still window the level error *is* ∇ seen through gravity (φ_E = −∇_N/g, φ_N = ∇_E/g), so
    /// the fine filter must start with this correlation or it reads the bias as tilt.
    pub phi_accel_cross: Matrix3<f64>,
    /// The accelerometer-bias 1σ that `phi_accel_cross` assumes, m/s² (each axis).
    pub accel_bias_sigma: f64,
    /// Accelerometer bias estimated with the attitude (p frame), m/s² (zero for analytic).
    pub accel_bias: Vector3<f64>,
    /// Window requested, s (`duration` is less when the log is shorter).
    pub requested: f64,
    /// On a swaying base: the lever arm, start velocity and linear-motion lines seen.
    pub sway: Option<super::sway::CoarseSway>,
}

impl CoarseResult {
    /// `short_window` when the log was shorter than the requested window (values in s).
    pub fn findings(&self) -> Vec<Finding> {
        // Half a second of slack: the window ends on a sample.
        if self.requested > self.duration + 0.5 {
            vec![Finding::new("short_window", vec![("requested_s", self.requested), ("used_s", self.duration)])]
        } else {
            Vec::new()
        }
    }
}

/// TRIAD: the C with C·p1 ∥ n1 exactly and C·p2 in the (n1, n2) plane.
fn triad(n1: &Vector3<f64>, n2: &Vector3<f64>, p1: &Vector3<f64>, p2: &Vector3<f64>) -> CoreResult<Matrix3<f64>> {
    let frame = |a: &Vector3<f64>, b: &Vector3<f64>| -> Option<Matrix3<f64>> {
        let u = a.try_normalize(1e-300)?;
        let v = a.cross(b).try_normalize(1e-300)?;
        Some(Matrix3::from_columns(&[u, v, u.cross(&v)]))
    };
    match (frame(n1, n2), frame(p1, p2)) {
        (Some(mn), Some(mp)) => Ok(mn * mp.transpose()),
        _ => Err(CoreError::data("coarse alignment", "specific force and angular rate are parallel or zero")),
    }
}

/// Run coarse alignment on the first `cfg.duration` seconds of the log.
pub fn coarse_align(
    log: &ImuLog,
    site: &Site,
    cfg: &CoarseConfig,
    lever_arm: &Vector3<f64>,
) -> CoreResult<CoarseResult> {
    coarse_align_on_base(log, site, cfg, lever_arm, None)
}

/// [`coarse_align`] with a base model: `Some((model, couplings))` for a swaying base (the
/// inertial method then solves for the lever arm, the start velocity and the six gyro
/// cross-couplings too, `couplings` their prior 1σ in `coarse::sea::COUPLINGS`' order, rad, and
/// carries the linear motion in its rows, module `sway`; needs the encoder angle).
pub fn coarse_align_on_base(
    log: &ImuLog,
    site: &Site,
    cfg: &CoarseConfig,
    lever_arm: &Vector3<f64>,
    sway: Option<(&super::sway::SwayModel, &[f64; 6])>,
) -> CoreResult<CoarseResult> {
    let t0 = log.t_start;
    let end = log.t.partition_point(|&t| t <= t0 + cfg.duration + 1e-9).max(2).min(log.len());
    let window = log.t[end - 1] - t0;
    if window < 5.0 {
        return Err(CoreError::invalid("coarse duration", "a window of at least 5 s of data"));
    }
    let omega_ie = site.omega_ie_n();
    let g = site.gravity();
    let f_n = site.specific_force_n();
    // C_p^{ib0} and V^{ib0}: the navigation strapdown without Earth rate and gravity.
    let mut sd =
        Strapdown::new(&Matrix3::identity(), Vector3::zeros(), site, Compensation::OnePlusPrevious, 1.0).inertial();
    let (mut sum_w, mut sum_f, mut cos_sum, mut sin_sum, mut max_rate) =
        (Vector3::zeros(), Vector3::zeros(), 0.0, 0.0, 0.0f64);
    let mut epochs = Vec::new();
    let (mut a_int, mut d_int) = (Matrix3::zeros(), Matrix3::zeros());
    // Epochs every second (every window/200 s on long windows: the covariance is 3N × 3N).
    let spacing = (window / 200.0).max(1.0);
    let mut next_epoch = t0 + 5.0f64.min(0.2 * window);
    let mut prev_rate_z: Option<f64> = None;
    // On a swaying base: each epoch's lever Jacobian G_k (module `sway`), from the rates at the
    // sample instant (interval means extrapolated by half a step, like the z rate below).
    let theta = if sway.is_some() { log.theta.as_deref() } else { None };
    if sway.is_some() && theta.is_none() {
        return Err(CoreError::invalid("swaying-base model", "a log with the encoder column 'theta'"));
    }
    let (mut g_epochs, mut headings, mut m_epochs) = (Vec::new(), Vec::new(), Vec::new());
    let mut couplings = sea::CouplingIntegrals::default();
    // (gyro rate, encoder rate): the previous sample's means and the extrapolated current one.
    type Rates = Option<(Vector3<f64>, f64)>;
    let (mut prev_means, mut rates_now): (Rates, Rates) = (None, None);
    for k in 0..end {
        let h = log.dt(k);
        let dth = Vector3::from(log.dtheta[k]);
        let dv = Vector3::from(log.dv[k]);
        // A(t) = ∫C_p^{ib0} dt (midpoint rule: C changes by ≤ 0.2° per sample at 18 °/s) and
        // D(t) = ∫A dt (trapezoid), the gyro-bias sensitivity of the error estimate.
        let a_prev = a_int;
        let c_mid = quat_mid(&sd.q_pn(), &dth);
        a_int += c_mid * h;
        if theta.is_some() {
            couplings.step(&c_mid, &dth, &dv);
        }
        d_int += (a_prev + a_int) * (0.5 * h);
        sd.update(&dth, &dv, h);
        sum_w += dth;
        sum_f += dv;
        // z rate at the sample instant (interval mean extrapolated by half a step).
        let mean_rate_z = dth.z / h;
        let rate_z_now = mean_rate_z + prev_rate_z.map_or(0.0, |p| 0.5 * (mean_rate_z - p));
        prev_rate_z = Some(mean_rate_z);
        max_rate = max_rate.max(dth.z.abs() / h);
        if let Some(th) = theta {
            let (w_mean, th_mean) =
                (dth / h, if k > 0 { crate::attitude::wrap_pi(th[k] - th[k - 1]) / h } else { rate_z_now });
            let (w_prev, th_prev) = prev_means.unwrap_or((w_mean, th_mean));
            rates_now = Some((w_mean + 0.5 * (w_mean - w_prev), th_mean + 0.5 * (th_mean - th_prev)));
            prev_means = Some((w_mean, th_mean));
        }
        let c = sd.c_pn();
        // Azimuth of the IMU relative to its start, for the modulation residual.
        let yaw = c[(1, 0)].atan2(c[(0, 0)]);
        cos_sum += yaw.cos() * h;
        sin_sum += yaw.sin() * h;
        let t = log.t[k];
        if t >= next_epoch - 1e-9 || k + 1 == end {
            let tau = t - t0;
            // Axis-point velocity: remove the lever-arm velocity C (ω × r).
            let b = sd.v_n - c * Vector3::new(0.0, 0.0, rate_z_now).cross(lever_arm);
            epochs.push(Epoch { tau, r: gravity_integral(&omega_ie, &f_n, tau), b, a: a_int, d: d_int });
            if let (Some(th), Some((w, th_rate))) = (theta, rates_now) {
                g_epochs.push(sea::lever_jacobian(&c, &w, th[k], th_rate));
            } else if theta.is_some() {
                g_epochs.push(Matrix3::zeros());
            }
            if let Some(th) = theta {
                m_epochs.push(couplings.columns());
                headings.push(
                    crate::attitude::heading_pitch_roll_from_dcm(&(c * crate::attitude::rz(th[k]).transpose())).0,
                );
            }
            next_epoch += spacing;
        }
    }
    let residual = (cos_sum.powi(2) + sin_sum.powi(2)).sqrt() / window;
    let base = CoarseResult {
        method: cfg.method,
        c_pn_start: Matrix3::identity(),
        duration: window,
        sigma_level: 0.0,
        sigma_heading: 0.0,
        modulation_residual: residual,
        phi_covariance: Matrix3::zeros(),
        phi_accel_cross: Matrix3::zeros(),
        accel_bias_sigma: cfg.accel_bias,
        accel_bias: Vector3::zeros(),
        requested: cfg.duration,
        sway: None,
    };
    // A turning window also tilts the attitude through the x/y gyros' rotation-rate share.
    // (At sea the couplings are unknowns of the solve, which then carries this too.)
    let turning = if max_rate > 1.0f64.to_radians() && sway.is_none() {
        turning_level_variance(cfg.gyro_misalignment)
    } else {
        0.0
    };
    let level_add = Matrix3::from_diagonal(&Vector3::new(turning, turning, 0.0));
    match cfg.method {
        CoarseMethod::Analytic => {
            if max_rate > 1.0f64.to_radians() {
                return Err(CoreError::invalid(
                    "coarse method",
                    "inertial for a turning IMU (analytic coarse alignment needs a still IMU)",
                ));
            }
            let c = triad(&f_n, &omega_ie, &sum_f, &sum_w)?;
            let a = omega_ie.y; // Ω cos L
            let noise = (cfg.gyro_white.powi(2) / window + 12.0 * cfg.accel_white.powi(2) / (g * g * window.powi(3)))
                .sqrt()
                / a;
            // The bias enters through the mean specific force: φ = J∇ with J the TRIAD's own
            // sensitivity (level ∇/g, heading tan L·∇/g), so P gets σ∇²JJᵀ and Cov(φ, ∇) = σ∇²J.
            let j = triad_bias_jacobian(&f_n, &omega_ie, &sum_f, &sum_w, window, &c)?;
            let s2 = cfg.accel_bias.powi(2);
            let white_level = 3.0 * (cfg.accel_white / g).powi(2) / window;
            let phi_covariance = Matrix3::from_diagonal(&Vector3::new(
                white_level,
                white_level,
                noise.powi(2) + (cfg.gyro_bias / a).powi(2),
            )) + j * j.transpose() * s2
                + level_add;
            let sigma_level = (0.5 * (phi_covariance[(0, 0)] + phi_covariance[(1, 1)])).max(0.0).sqrt();
            let sigma_heading = phi_covariance[(2, 2)].max(0.0).sqrt();
            Ok(CoarseResult {
                c_pn_start: c,
                sigma_level,
                sigma_heading,
                phi_covariance,
                phi_accel_cross: j * s2,
                ..base
            })
        }
        CoarseMethod::Inertial => {
            let priors = Priors {
                gyro_white: cfg.gyro_white,
                accel_white: cfg.accel_white,
                gyro_bias: cfg.gyro_bias,
                accel_bias: cfg.accel_bias,
            };
            let (sol, sea) = match sway {
                Some((model, couplings)) => {
                    let (sol, mut sea) =
                        sea::solve_at_sea(&epochs, &g_epochs, &m_epochs, &priors, couplings, model, window, &headings)?;
                    // ib0 is the p frame at t0: the start velocity in n through the solution.
                    sea.velocity_start = sol.c * sea.velocity_start;
                    (sol, Some(sea))
                }
                None => (solve::solve(&epochs, &priors, true)?, None),
            };
            // C_true = Ĉ exp([δ×]) = exp([Ĉδ×]) Ĉ: φ = −Ĉδ, same covariance shape.
            let p = sol.c * sol.p_delta * sol.c.transpose() + level_add;
            Ok(CoarseResult {
                c_pn_start: sol.c,
                sigma_level: (0.5 * (p[(0, 0)] + p[(1, 1)])).max(0.0).sqrt(),
                sigma_heading: p[(2, 2)].max(0.0).sqrt(),
                phi_covariance: p,
                phi_accel_cross: -sol.c * sol.delta_accel_cross,
                accel_bias: sol.accel_bias,
                sway: sea,
                ..base
            })
        }
    }
}

/// Level variance per axis (rad²) of the x/y gyros' rotation-rate share M = (M_xz, M_yz) while
/// the IMU turns about z: the attitude error is ψ = ∫Rz(θ)M θ̇ dt = (R'(θ) − R'(θ₀))M with
/// R' = ∫Rz dθ, a function of the angle alone (bounded, not growing), of magnitude
/// 2|sin((θ−θ₀)/2)|·|M|. Over angles spread round the turn E|ψ|² = 2E|M|² = 4σ_M², so 2σ_M² on
/// each level axis.
pub fn turning_level_variance(sigma_m: f64) -> f64 {
    2.0 * sigma_m * sigma_m
}

/// J = ∂φ/∂∇ of the analytic (TRIAD) solution, numerically: a bias ∇ shifts the mean specific
/// force by ∇·T, and the new solution exp(−[Δ×])Ĉ is off by φ = Δ.
fn triad_bias_jacobian(
    n1: &Vector3<f64>,
    n2: &Vector3<f64>,
    sum_f: &Vector3<f64>,
    sum_w: &Vector3<f64>,
    window: f64,
    c: &Matrix3<f64>,
) -> CoreResult<Matrix3<f64>> {
    // 1e-6 m/s² (0.1 µg): linear to 1e-12, far above rounding of |f|·T·eps.
    let e = 1e-6;
    let mut j = Matrix3::zeros();
    for i in 0..3 {
        let mut d = Vector3::zeros();
        d[i] = e * window;
        let plus = triad(n1, n2, &(sum_f + d), sum_w)?;
        let minus = triad(n1, n2, &(sum_f - d), sum_w)?;
        let dp = -crate::attitude::rotvec_from_dcm(&(plus * c.transpose()));
        let dm = -crate::attitude::rotvec_from_dcm(&(minus * c.transpose()));
        j.set_column(i, &((dp - dm) / (2.0 * e)));
    }
    Ok(j)
}

/// C_p^{ib0} at the middle of a sample, from the attitude at its start.
fn quat_mid(q: &UnitQuaternion<f64>, dth: &Vector3<f64>) -> Matrix3<f64> {
    (q * quat_from_rotvec(&(0.5 * dth))).to_rotation_matrix().into_inner()
}

/// V^{i0}(τ) = ∫₀^τ C_n^{i0}(s) f^n ds for a still site: the n frame turns at ω_ie about its own
/// axis u, so C_n^{i0}(s) = exp(s[ω_ie×]) and, by Rodrigues,
/// V = f∥ τ + (sin Ωτ/Ω) f⊥ + ((1 − cos Ωτ)/Ω) u×f.
fn gravity_integral(omega_ie: &Vector3<f64>, f_n: &Vector3<f64>, tau: f64) -> Vector3<f64> {
    let w = omega_ie.norm();
    let u = omega_ie / w;
    let f_par = u * u.dot(f_n);
    let f_perp = f_n - f_par;
    f_par * tau + f_perp * ((w * tau).sin() / w) + u.cross(f_n) * ((1.0 - (w * tau).cos()) / w)
}

#[cfg(test)]
mod tests {
    use super::*;

    // The closed form must equal the numerical integral of exp(s[ω×]) f.
    #[test]
    fn gravity_integral_matches_quadrature() {
        let site = Site::new(0.7, 0.0).unwrap();
        let (w, f) = (site.omega_ie_n(), site.specific_force_n());
        let tau = 90.0;
        let n = 9000;
        let mut sum = Vector3::zeros();
        for i in 0..n {
            let s = (i as f64 + 0.5) * tau / n as f64;
            sum += quat_from_rotvec(&(w * s)).to_rotation_matrix() * f * (tau / n as f64);
        }
        // Midpoint error ~ τ·(Ω h)²/24·g ≈ 1e-12 relative.
        assert!((sum - gravity_integral(&w, &f, tau)).norm() < 1e-9 * sum.norm());
    }

    #[test]
    fn triad_recovers_a_rotation() {
        let c = crate::attitude::dcm_from_heading_pitch_roll(2.0, 0.1, -0.2);
        let (n1, n2) = (Vector3::new(0.0, 0.0, 9.8), Vector3::new(0.0, 5e-5, 4e-5));
        let m = triad(&n1, &n2, &(c.transpose() * n1), &(c.transpose() * n2)).unwrap();
        assert!((m - c).norm() < 1e-12);
    }
}
