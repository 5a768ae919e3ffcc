//! Alignment on a swaying base (a moored ship): the sway model of the coarse and fine stages.
//!
//! The rotation-axis point sits at l (carrier frame b) from the ship's centre of rotation, which
//! itself moves by the bounded surge/sway/heave x(t). Its velocity relative to the Earth is
//!
//! ```text
//! v = ẋ + C_b^n (ω_nb^b × l) = ẋ + [ω_nb^n×] C_b^n l,   ω_nb^n = C_p^n (ω_ip^p − θ̇ ẑ) − ω_ie^n
//! ```
//!
//! with C_b^n = C_p^n Rz(θ)ᵀ: the gyros and the encoder give the carrier's own rate, so the
//! angular sway's velocity is known up to the three constants l (estimated: the sway makes them
//! observable). The linear motion ẋ is modelled per n axis as the velocity of a second-order
//! Markov displacement ([`Line`]): ẍ = −ω₀²x − 2ζω₀ẋ + w, stationary, so the displacement stays
//! bounded (a mooring) and the velocity has no power at zero frequency, where the heading lives
//! (the tilt rate Ω cos L·φ_U accumulates over minutes).
//!
//! **Fine filter.** Blocks [`Block::SwayLeverArm`] (δl = l − l̂, fed back) and
//! [`Block::SwayMotion`] (x, ẋ per E, N, U; kept in the state, never fed back). The zero-velocity
//! row of axis i becomes z_i = (v̂ − û)_i = δv_i + ẋ_i + (H_l δl)_i − ([û×]φ)_i with
//! û = [ω̂_nb^n×] Ĉ_b^n l̂ and H_l = [ω̂_nb^n×] Ĉ_b^n (the computed lever velocity turns with the
//! attitude error: Ĉ = (I − [φ×])C). Backward passes run the oscillator in reversed time: a
//! stationary Gaussian process is time-reversible, so (x, −ẋ) obeys the same equation, which
//! in the physical states keeps the damping's sign (see [`reverse_damping`]).
//!
//! **Coarse stage.** The inertial-frame epochs b_k = V^{ib0}(τ_k) contain the IMU's own
//! velocity: b_k = Cᵀ r_k + A_k ∇ + G_k l + c + ẋ(τ_k) with G_k = [ω_ib^{ib0}×] C_b^{ib0}(τ_k)
//! (known from the gyros and the encoder) and c = −v(0). So l and c join (δ, ∇) as unknowns
//! with wide priors, ẋ goes into the rows' covariance (its velocity autocovariance, `Line::velocity_autocov`) and the problem is solved by generalised least squares (whitened by the
//! Cholesky factor of the row covariance, then the same SVD solve), so the covariance is that
//! of the estimator actually used. The lines are not known beforehand (the detector sees no
//! horizontal linear motion): a first solve with [`DEFAULT_LINES`] gives residuals whose RMS and
//! periodogram peak per axis set the lines of a second solve and of the fine filter.
//!
//! The coarse stage's solve lives in `coarse::sea` (it builds on the still solve); this module
//! has the model and the fine filter's hooks.
//!
//! API: [`Line`], [`Lines`], [`SwayModel`], [`CoarseSway`], and the fine filter's hooks.

use crate::attitude::{rz, skew};
pub use crate::config::{Line, SwayModel};
use crate::kalman::{Block, Mat, StateLayout};
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::TAU;

/// Damping ratio of the linear-motion model: broad enough (half-power band ≈ ±ζω₀) that one
/// line per axis covers surge and sway lines a factor 1.5 apart, as a quay's are.
pub const DAMPING: f64 = 0.2;

/// Damping ratio of the carrier-yaw model: a moored ship's yaw is narrow-band, and the
/// heading-constancy aid's information (the rotation-axis gyro's asymmetry ramp, its bias) lives
/// at the lowest frequencies, where a broad model's power would swamp it.
pub const YAW_DAMPING: f64 = 0.01;

/// Floor of a line's velocity σ, m/s: below it the linear motion is below any log's velocity
/// noise and the model only has to stay well-conditioned.
pub const MIN_SIGMA_V: f64 = 1e-3;

/// First guess of the lines (E or x, N or y, U or z) before the log's own residuals set them:
/// a few cm/s of slow horizontal mooring motion, a heave of decimetres.
pub const DEFAULT_LINES: [Line; 3] = [
    Line { sigma_v: 0.05, period: 20.0, damping: DAMPING },
    Line { sigma_v: 0.05, period: 20.0, damping: DAMPING },
    Line { sigma_v: 0.3, period: 8.0, damping: DAMPING },
];

/// The yaw line before the coarse window sets one: 0.3° at 20 s.
pub const DEFAULT_YAW: Line =
    Line { sigma_v: 0.3 * std::f64::consts::PI / 180.0 * TAU / 20.0, period: 20.0, damping: YAW_DAMPING };

/// The carrier-yaw line of the whole log from the base detector's yaw channel (period and
/// amplitude of its dominant line; σ = amplitude/√2), when it found one.
pub fn yaw_line_of_log(log: &crate::truth::ImuLog) -> Option<Line> {
    let yaw = crate::base::detect(log).ok()?.yaw?;
    let ok = yaw.period.is_finite() && yaw.period > 0.0 && yaw.amplitude.is_finite() && yaw.amplitude > 0.0;
    ok.then(|| {
        let sigma = (yaw.amplitude / std::f64::consts::SQRT_2).max(1e-5);
        Line { sigma_v: sigma * TAU / yaw.period, period: yaw.period, damping: YAW_DAMPING }
    })
}

/// The coarse stage's view of the sway, handed to the fine filter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoarseSway {
    /// Lever arm to the centre of rotation, b frame, m.
    pub lever: Vector3<f64>,
    /// Its 1σ per component, m.
    pub lever_sigma: Vector3<f64>,
    /// The IMU's velocity at t_start in n, m/s.
    pub velocity_start: Vector3<f64>,
    /// The linear-motion lines (E, N, U) the rows' residuals give.
    pub lines: [Line; 3],
    /// The carrier's yaw line the computed headings give.
    pub yaw: Line,
}

/// The lines the alignment used, as diagnostics (SI).
pub fn push_diagnostics(d: &mut crate::findings::Diagnostics, model: &SwayModel) {
    if let Some([h, _, v]) = model.lines {
        d.push(("sway_horizontal_velocity_sigma_mps", h.sigma_v));
        d.push(("sway_horizontal_period_s", h.period));
        d.push(("sway_vertical_velocity_sigma_mps", v.sigma_v));
        d.push(("sway_vertical_period_s", v.period));
    }
    if let Some(y) = model.yaw {
        d.push(("sway_yaw_sigma_rad", y.sigma_x()));
        d.push(("sway_yaw_period_s", y.period));
    }
}

// ---- fine filter hooks ----

/// The lines of the sway's oscillators: linear motion (E, N, U) and, with the encoder aid,
/// the carrier's yaw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lines {
    /// Linear motion per n axis (velocity σ in m/s).
    pub motion: [Line; 3],
    /// Carrier yaw (its `sigma_v` is the yaw rate's σ, rad/s).
    pub yaw: Line,
}

/// (displacement index, velocity index, line) of every oscillator in the layout.
fn oscillators(layout: &StateLayout, lines: &Lines) -> Vec<(usize, usize, Line)> {
    let mut out = Vec::new();
    if let Some(m) = layout.index(Block::SwayMotion) {
        out.extend(lines.motion.iter().enumerate().map(|(i, l)| (m + i, m + 3 + i, *l)));
    }
    if let Some(y) = layout.index(Block::SwayYaw) {
        out.push((y, y + 1, lines.yaw));
    }
    out
}

/// The oscillator entries of F: ẋ = v, v̇ = −ω₀²x − 2ζω₀v.
pub fn system_entries(layout: &StateLayout, lines: &Lines, f: &mut Mat) {
    for (x, v, line) in oscillators(layout, lines) {
        let w0 = line.omega0();
        f.add(x, v, 1.0);
        f.add(v, x, -w0 * w0);
        f.add(v, v, -2.0 * line.damping * w0);
    }
}

/// The oscillators' driving noise in G·Q_c·Gᵀ.
pub fn noise_entries(layout: &StateLayout, lines: &Lines, q: &mut Mat) {
    for (_, v, line) in oscillators(layout, lines) {
        q.add(v, v, line.q());
    }
}

/// For a backward step (F·Δt with Δt < 0): restore the damping's sign, so that the reversed
/// process stays stationary instead of growing.
pub fn reverse_damping(layout: &StateLayout, lines: &Lines, f_dt: &mut Mat) {
    for (_, v, _) in oscillators(layout, lines) {
        f_dt.set(v, v, -f_dt.get(v, v));
    }
}

/// Prior 1σ of the sway blocks (lever: the configured prior — the coarse estimate is only the
/// linearisation point, its σ would count the coarse window twice; motion: stationary σ).
pub fn initial_sigma(block: Block, lines: &Lines, lever_sigma: f64) -> Vec<f64> {
    match block {
        Block::SwayLeverArm => vec![lever_sigma; 3],
        Block::SwayMotion => {
            let mut v: Vec<f64> = lines.motion.iter().map(Line::sigma_x).collect();
            v.extend(lines.motion.iter().map(|l| l.sigma_v));
            v
        }
        Block::SwayYaw => vec![lines.yaw.sigma_x(), lines.yaw.sigma_v],
        _ => Vec::new(),
    }
}

/// The heading clone on a swaying base stands for φ_U(0) − y(0) (the reference is the carrier's
/// mean heading, not its instantaneous one): add y(0)'s variance and its correlation with the
/// yaw state to P0.
pub fn init_yaw_clone(kf: &mut crate::kalman::Kalman) {
    let (Some(c), Some(y)) = (kf.layout.index(Block::HeadingClone), kf.layout.index(Block::SwayYaw)) else {
        return;
    };
    let var = kf.p.get(y, y);
    kf.p.add(c, c, var);
    kf.p.set(c, y, -var);
    kf.p.set(y, c, -var);
}

/// The encoder row on a swaying base: z = H(Ĉ_b(t)) − H(R0) (Euler headings, so that pitch and
/// roll sway leave it alone) = φ_U − clone − y.
pub fn encoder_heading_delta(c_bn: &Matrix3<f64>, r0: &Matrix3<f64>) -> f64 {
    let h = |m: &Matrix3<f64>| crate::attitude::heading_pitch_roll_from_dcm(m).0;
    crate::attitude::wrap_pi(h(c_bn) - h(r0))
}

/// The yaw line the computed carrier heading gives over the coarse window: headings at the
/// epochs, detrended on [1, t] (the Earth's vertical rate in the inertial frame), RMS and
/// periodogram peak (yaw σ floored at 2″).
pub fn yaw_line(headings: &[f64], spacing: f64, window: f64) -> Line {
    let n = headings.len().max(1) as f64;
    let mut unwrapped = Vec::with_capacity(headings.len());
    for (k, h) in headings.iter().enumerate() {
        let prev = if k > 0 { unwrapped[k - 1] } else { *h };
        unwrapped.push(prev + crate::attitude::wrap_pi(h - prev));
    }
    let t: Vec<f64> = (0..headings.len()).map(|k| k as f64).collect();
    let (mt, my) = (t.iter().sum::<f64>() / n, unwrapped.iter().sum::<f64>() / n);
    let sxx: f64 = t.iter().map(|x| (x - mt).powi(2)).sum();
    let sxy: f64 = t.iter().zip(&unwrapped).map(|(x, y)| (x - mt) * (y - my)).sum();
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    let r: Vec<f64> = t.iter().zip(&unwrapped).map(|(x, y)| y - my - slope * (x - mt)).collect();
    let sigma = (r.iter().map(|x| x * x).sum::<f64>() / n).sqrt().max(1e-5);
    let p = crate::base::dominant_period(&r, spacing).0;
    let period = if p.is_finite() { p.clamp(4.0, (window / 3.0).max(4.0)) } else { 20.0 };
    Line { sigma_v: sigma * TAU / period, period, damping: YAW_DAMPING }
}

/// The computed lever velocity û = [ω̂_nb^n×]Ĉ_b^n l̂ and its Jacobian H_l = [ω̂_nb^n×]Ĉ_b^n.
pub fn lever_velocity(
    c_pn: &Matrix3<f64>,
    omega_p: &Vector3<f64>,
    theta: f64,
    theta_rate: f64,
    omega_ie_n: &Vector3<f64>,
    lever: &Vector3<f64>,
) -> (Vector3<f64>, Matrix3<f64>) {
    let w_nb = c_pn * (omega_p - Vector3::new(0.0, 0.0, theta_rate)) - omega_ie_n;
    let h = skew(&w_nb) * c_pn * rz(theta).transpose();
    (h * lever, h)
}

/// The sway terms of velocity row i: ẋ_i, H_l δl, −[û×]φ.
pub fn row_terms(
    i: usize,
    phi: usize,
    lever_ix: usize,
    motion_ix: usize,
    u: &Vector3<f64>,
    h_l: &Matrix3<f64>,
    row: &mut Vec<(usize, f64)>,
) {
    row.push((motion_ix + 3 + i, 1.0));
    row.extend((0..3).map(|j| (lever_ix + j, h_l[(i, j)])));
    let ux = skew(u);
    row.extend((0..3).map(|j| (phi + j, -ux[(i, j)])));
}

#[cfg(test)]
mod tests {
    use super::*;

    // The velocity autocovariance is σ_v² at lag 0 and integrates to zero over all lags (the
    // displacement is stationary): ∫₀^∞ R_v = 0 for the damped oscillator.
    #[test]
    fn velocity_autocov_is_that_of_a_bounded_displacement() {
        let line = Line { sigma_v: 0.2, period: 12.0, damping: DAMPING };
        assert!((line.velocity_autocov(0.0) - 0.04).abs() < 1e-15);
        let h = 1e-3;
        let integral: f64 = (0..200_000).map(|k| line.velocity_autocov((k as f64 + 0.5) * h) * h).sum();
        // Midpoint rule error ~ h²·|R''| ≪ 1e-6 of σ_v²·period.
        assert!(integral.abs() < 1e-6 * 0.04 * 12.0, "{integral}");
    }

    // q makes the oscillator stationary at σ: the continuous Lyapunov equation F P + P Fᵀ + Q = 0
    // of [[0, 1], [−ω², −2ζω]] has P = diag(q/(4ζω³), q/(4ζω)).
    #[test]
    fn noise_intensity_gives_the_stationary_sigma() {
        let line = Line { sigma_v: 0.07, period: 9.0, damping: DAMPING };
        let (w, q) = (line.omega0(), line.q());
        assert!((q / (4.0 * line.damping * w) - 0.07f64.powi(2)).abs() < 1e-15);
        assert!((q / (4.0 * line.damping * w.powi(3)) - line.sigma_x().powi(2)).abs() < 1e-15);
    }

    // The lever velocity of a carrier rolling at rate r about its bow axis with l = 3 m up is
    // r × l: 3r along the carrier's right axis (ENU: heading 0, right = E), sign by ω × l.
    #[test]
    fn lever_velocity_is_omega_cross_l() {
        let c_pn = Matrix3::identity();
        let r = 0.05;
        let (u, _) = lever_velocity(
            &c_pn,
            &Vector3::new(0.0, r, 0.0),
            0.0,
            0.0,
            &Vector3::zeros(),
            &Vector3::new(0.0, 0.0, 3.0),
        );
        assert!((u - Vector3::new(3.0 * r, 0.0, 0.0)).norm() < 1e-15);
        // With the table turned by θ and turning at θ̇, the carrier's rate (and u) is unchanged.
        let th: f64 = 0.7;
        let c = rz(th);
        let w_p = c.transpose() * Vector3::new(0.0, r, 0.0) + Vector3::new(0.0, 0.0, 0.3);
        let (u2, _) = lever_velocity(&c, &w_p, th, 0.3, &Vector3::zeros(), &Vector3::new(0.0, 0.0, 3.0));
        assert!((u2 - u).norm() < 1e-15);
    }
}
