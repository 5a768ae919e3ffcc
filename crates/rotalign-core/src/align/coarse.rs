//! Coarse alignment: analytic (still IMU) and inertial-frame (works while the IMU turns).
//!
//! **Analytic** (double vector): the mean specific force and angular rate over the window,
//! f̄^p and ω̄^p, against f^n = [0, 0, g] and ω_ie^n, solved by TRIAD. Only valid while the IMU
//! is still (the means of a turning IMU are smeared).
//!
//! **Inertial frame** (docs/theory.md §2.5, PSINS `aligni0`): C_p^n(t) = C_{i0}^n(t)·C_{ib0}^{i0}·
//! C_p^{ib0}(t). C_p^{ib0} is integrated from the gyros (so the turntable motion is handled by
//! the gyros themselves), V^{ib0}(t) = ∫C_p^{ib0} f^p dt from the accelerometers, and the
//! analytic V^{i0}(t) = ∫C_n^{i0}(τ) f^n dτ of gravity seen from the inertial frame frozen at
//! t0. The constant C_{ib0}^{i0} is the Wahba (SVD) solution over epochs every second; at t0
//! it is C_p^n(t0) itself.
//!
//! The accelerometer bias enters V^{ib0} as A(t)·∇ with A(t) = ∫C_p^{ib0} dt, known from the
//! gyros. While the IMU turns, its horizontal part does not grow with t and spoils the tiny
//! cross-gravity component of V that carries the heading (a 50 µg bias costs ≈ 1° after 60 s
//! of scheme (c)). So ∇ is estimated jointly with the attitude: Gauss–Newton on (δ, ∇) from
//! the plain Wahba solution, with the prior N(0, σ_∇²) on ∇. On a still IMU A = t·I and the
//! horizontal ∇ is unobservable (absorbed by the tilt as in any static method), so the joint
//! estimate is used only when the window's modulation residual |⟨Rz(θ)⟩| is below ½.
//!
//! **Error estimate.** The heading information of the i0 solution is the slow turn of gravity
//! in inertial space, i.e. the gyrocompass signal over the window T. Its white-noise floor is
//! the least-squares bound of the tilt-drift fit: σ²_ψ,noise = (N_g²/T + 12 N_a²/(g²T³))/(Ω cos L)²
//! (gyro random walk observed through the tilt; accelerometer white noise on the slope of a
//! fitted line). The two-epoch/Wahba solution is not efficient (docs/theory.md §2.5: 2–3× the CRB),
//! so the estimate doubles this floor. The bias part is the unmodulated share of the bias prior:
//! the horizontal gyro bias times the modulation residual |⟨Rz(θ)⟩| of the window (1 when still)
//! gives −ε/(Ω cos L); the accelerometer bias gives level ∇/g and heading tan L·∇/g.

use crate::attitude::{quat_from_rotvec, skew};
use crate::earth::Site;
use crate::error::{CoreError, CoreResult};
use crate::truth::ImuLog;
use nalgebra::{Matrix3, Matrix3x6, Matrix6, UnitQuaternion, Vector3, Vector6, SVD};

/// Which coarse method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CoarseMethod {
    /// Double-vector TRIAD on means (still IMU only).
    Analytic,
    /// Inertial-frame (i0) Wahba solution; works while turning.
    Inertial,
}

impl CoarseMethod {
    /// Parse "analytic" / "inertial".
    pub fn parse(name: &str) -> CoreResult<Self> {
        match name {
            "analytic" | "static" => Ok(Self::Analytic),
            "inertial" | "i0" => Ok(Self::Inertial),
            _ => Err(CoreError::invalid("coarse method", format!("analytic or inertial, got '{name}'"))),
        }
    }
}

/// Coarse-alignment settings and the priors its error estimate uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoarseConfig {
    /// Method.
    pub method: CoarseMethod,
    /// Window length from the start of the log, s.
    pub duration: f64,
    /// Gyro ARW used for the error estimate, rad/√s.
    pub gyro_white: f64,
    /// Accelerometer VRW used for the error estimate, m/s/√s.
    pub accel_white: f64,
    /// Horizontal gyro bias 1σ, rad/s.
    pub gyro_bias: f64,
    /// Accelerometer bias 1σ, m/s².
    pub accel_bias: f64,
}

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

/// Wahba problem: the rotation C minimising Σ|r_k − C b_k|², by SVD of Σ r_k b_kᵀ.
fn wahba(pairs: &[(Vector3<f64>, Vector3<f64>)]) -> CoreResult<Matrix3<f64>> {
    let b: Matrix3<f64> = pairs.iter().map(|(r, bb)| r * bb.transpose()).sum();
    let svd = SVD::new(b, true, true);
    let (u, vt) = match (svd.u, svd.v_t) {
        (Some(u), Some(vt)) => (u, vt),
        _ => return Err(CoreError::data("coarse alignment", "the Wahba problem has no solution")),
    };
    let d = (u * vt).determinant().signum();
    Ok(u * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, d)) * vt)
}

/// Run coarse alignment on the first `cfg.duration` seconds of the log.
pub fn coarse_align(
    log: &ImuLog,
    site: &Site,
    cfg: &CoarseConfig,
    lever_arm: &Vector3<f64>,
) -> CoreResult<CoarseResult> {
    let t0 = log.t_start;
    let end = log.t.partition_point(|&t| t <= t0 + cfg.duration + 1e-9).max(2).min(log.len());
    let window = log.t[end - 1] - t0;
    if window < 5.0 {
        return Err(CoreError::invalid("coarse duration", "a window of at least 5 s of data"));
    }
    // Attitude relative to the start (ib0), integrated with the one-plus-previous coning term.
    let mut q = UnitQuaternion::identity();
    let mut prev_th = Vector3::zeros();
    let mut v_ib0 = Vector3::zeros();
    let (mut sum_w, mut sum_f, mut cos_sum, mut sin_sum, mut max_rate) =
        (Vector3::zeros(), Vector3::zeros(), 0.0, 0.0, 0.0f64);
    let omega_ie = site.omega_ie_n();
    let g = site.gravity();
    let f_n = site.specific_force_n();
    let mut pairs = Vec::new();
    let mut a_mats = Vec::new();
    let mut a_int = Matrix3::zeros();
    let mut next_epoch = t0 + 5.0f64.min(0.2 * window);
    let mut prev_rate_z: Option<f64> = None;
    // C_p^{ib0} at the start of the current sample (the end of the previous one).
    let mut c = Matrix3::identity();
    for k in 0..end {
        let h = log.dt(k);
        let dth = Vector3::from(log.dtheta[k]);
        let dv = Vector3::from(log.dv[k]);
        v_ib0 += c * (dv + 0.5 * dth.cross(&dv));
        // A(t) = ∫C_p^{ib0} dt, midpoint rule (C changes by ≤ 0.2° per sample at 18 °/s).
        a_int += quat_mid(&q, &dth) * h;
        q *= quat_from_rotvec(&(dth + prev_th.cross(&dth) / 12.0));
        prev_th = dth;
        sum_w += dth;
        sum_f += dv;
        // z rate at the sample instant (interval mean extrapolated by half a step).
        let mean_rate_z = dth.z / h;
        let rate_z_now = mean_rate_z + prev_rate_z.map_or(0.0, |p| 0.5 * (mean_rate_z - p));
        prev_rate_z = Some(mean_rate_z);
        max_rate = max_rate.max(dth.z.abs() / h);
        c = q.to_rotation_matrix().into_inner();
        // Azimuth of the IMU relative to its start, for the modulation residual.
        let yaw = c[(1, 0)].atan2(c[(0, 0)]);
        cos_sum += yaw.cos() * h;
        sin_sum += yaw.sin() * h;
        let t = log.t[k];
        if t >= next_epoch - 1e-9 || k + 1 == end {
            let tau = t - t0;
            // Axis-point velocity: remove the lever-arm velocity C (ω × r).
            let v_axis = v_ib0 - c * Vector3::new(0.0, 0.0, rate_z_now).cross(lever_arm);
            pairs.push((gravity_integral(&omega_ie, &f_n, tau), v_axis));
            a_mats.push(a_int);
            next_epoch += 1.0;
        }
    }
    let residual = (cos_sum.powi(2) + sin_sum.powi(2)).sqrt() / window;
    let c_start = match cfg.method {
        CoarseMethod::Analytic => {
            if max_rate > 1.0f64.to_radians() {
                return Err(CoreError::invalid(
                    "coarse method",
                    "inertial for a turning IMU (analytic coarse alignment needs a still IMU)",
                ));
            }
            triad(&f_n, &omega_ie, &sum_f, &sum_w)?
        }
        CoarseMethod::Inertial => {
            if pairs.len() < 2 {
                return Err(CoreError::invalid("coarse duration", "at least two epochs (a window of several seconds)"));
            }
            // Only a turning IMU separates ∇ from the tilt; on a still one the joint estimate
            // would only wander along the unobservable tilt/∇ direction.
            if residual < 0.5 {
                solve_with_accel_bias(&pairs, &a_mats, cfg, window)?
            } else {
                wahba(&pairs)?
            }
        }
    };
    let a = omega_ie.y; // Ω cos L
    let t = window;
    let noise = 2.0 * (cfg.gyro_white.powi(2) / t + 12.0 * cfg.accel_white.powi(2) / (g * g * t.powi(3))).sqrt() / a;
    let gyro_part = cfg.gyro_bias * residual / a;
    let accel_level = cfg.accel_bias * residual / g;
    let tan_l = site.lat.tan();
    let sigma_heading = (noise.powi(2) + gyro_part.powi(2) + (tan_l * accel_level).powi(2)).sqrt();
    let level_noise = (cfg.accel_white / g) / t.sqrt() * 3f64.sqrt();
    let sigma_level = (accel_level.powi(2) + level_noise.powi(2)).sqrt();
    Ok(CoarseResult {
        method: cfg.method,
        c_pn_start: c_start,
        duration: window,
        sigma_level,
        sigma_heading,
        modulation_residual: residual,
    })
}

/// C_p^{ib0} at the middle of a sample, from the attitude at its start.
fn quat_mid(q: &UnitQuaternion<f64>, dth: &Vector3<f64>) -> Matrix3<f64> {
    (q * quat_from_rotvec(&(0.5 * dth))).to_rotation_matrix().into_inner()
}

/// Wahba with the accelerometer bias estimated jointly: Gauss–Newton on the six unknowns
/// (δ, ∇) of b_k ≈ Ĉᵀr_k + [u_k×]δ + A_k∇ with u_k = Ĉᵀr_k and Ĉ ← Ĉ·exp([δ×]), started from
/// the plain Wahba solution (the model is linear in ∇ and nearly linear in δ: three steps).
fn solve_with_accel_bias(
    pairs: &[(Vector3<f64>, Vector3<f64>)],
    a_mats: &[Matrix3<f64>],
    cfg: &CoarseConfig,
    window: f64,
) -> CoreResult<Matrix3<f64>> {
    // Weights: velocity noise of an epoch ~ VRW·√T; prior of each bias component σ_∇.
    let sigma_v2 = (cfg.accel_white * window.sqrt()).powi(2).max(1e-12);
    let prior = if cfg.accel_bias > 0.0 { sigma_v2 / cfg.accel_bias.powi(2) } else { 1e30 };
    let mut c = wahba(pairs)?;
    let mut bias = Vector3::zeros();
    for _ in 0..4 {
        let mut normal = Matrix6::<f64>::zeros();
        let mut rhs = Vector6::<f64>::zeros();
        for ((r, b), a) in pairs.iter().zip(a_mats) {
            let u = c.transpose() * r;
            let e = b - u - a * bias;
            let mut j = Matrix3x6::<f64>::zeros();
            j.fixed_view_mut::<3, 3>(0, 0).copy_from(&skew(&u));
            j.fixed_view_mut::<3, 3>(0, 3).copy_from(a);
            normal += j.transpose() * j;
            rhs += j.transpose() * e;
        }
        for i in 3..6 {
            normal[(i, i)] += prior;
        }
        // The prior pulls ∇ (not its increment) to zero.
        let pull = prior * bias;
        for i in 0..3 {
            rhs[3 + i] -= pull[i];
        }
        let step = normal
            .cholesky()
            .ok_or_else(|| CoreError::data("coarse alignment", "the attitude/bias problem is singular"))?
            .solve(&rhs);
        let delta = Vector3::new(step[0], step[1], step[2]);
        // b ≈ (Ĉ exp([δ×]))ᵀ r = exp(−[δ×])Ĉᵀr = u − δ×u = u + [u×]δ.
        c *= quat_from_rotvec(&delta).to_rotation_matrix().into_inner();
        bias += Vector3::new(step[3], step[4], step[5]);
    }
    Ok(c)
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
