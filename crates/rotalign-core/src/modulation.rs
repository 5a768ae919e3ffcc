//! Modulation analysis: what a rotation schedule does to each sensor error, and what is left of
//! it for the alignment.
//!
//! Everything is computed numerically from the schedule, never from per-scheme formulas: every
//! average is a Gauss–Legendre integral over the schedule's polynomial pieces
//! ([`Scheme::integrate`]), split where the integrand has a kink (the end of a ramp, a sign change
//! under |·|), so it is exact to round-off for any scheme, custom ones included.
//!
//! Frames as in the rest of the core: n = ENU, b and p = right-front-up, C_p^b = Rz(θ), whose
//! horizontal block is [[cos θ, −sin θ], [sin θ, cos θ]]: writing a horizontal p-frame vector as
//! e = e_x + i·e_y, the carrier-frame value is e·exp(iθ). Heading error (estimate − truth,
//! clockwise positive) = +φ_U with Ĉ_p^n = (I − [φ×])C_p^n.
//!
//! API:
//! * [`WindowStats`] / [`window_stats`] — schedule statistics over [t0, t1]: ⟨Rz(θ)⟩, first and
//!   second moments, ⟨Rz(2θ)⟩ for ⟨Rz diag(k) Rzᵀ⟩, ⟨θ̇⟩, ⟨|θ̇|⟩, net angle, travel, moves,
//!   ⟨Rz(θ)θ̇⟩.
//! * [`carrier_moments`] / [`CarrierMoments`] — (1/T)∫C_p^b e^p dt and (1/T)∫C_p^b e^p (t − t0) dt
//!   for any p-frame error e^p(t, θ, θ̇).
//! * [`misalignment_path_b`] — the attitude path Δφ^b(θ) from the x/y gyros' sensitivity to the
//!   turntable rate (docs/theory.md §3.6).
//! * [`NoiseBound`] / [`noise_bound`] — σ_ψ ≥ N_eff/(Ω cos L √T) and its end-point variant.
//! * [`analyze`] → [`Analysis`]: one [`TermRow`] per active error term of a
//!   [`SensorModel`], plus the averaged white-noise PSDs ([`NoiseAnalysis`]).
//!
//! Prediction rules (docs/theory.md; n components via C_b^n, arcsec). "Settled mean" is the mean over
//! the whole periods the window contains, [t0, t0 + n·T_p] (the window itself for aperiodic
//! schemes or windows shorter than a period): the incomplete last period leaves only a bounded
//! tilt ripple (≈ ε/ω), which the filter does not read as heading — modulated biases are
//! harmless rather than estimated (§2.2).
//! * gyro drift, settled mean ε̄ in n: heading −ε̄_E/(Ω cos L) (§1.2, the unobservable east-drift
//!   residual; with ARW the only noise, the best drift estimate is the end-to-end tilt change, so
//!   the mean is uniform in time). Exact for drift fixed in n (static carrier, tilted rotation
//!   axis §4); for a slowly varying drift under rotation it is an upper estimate, since the
//!   filter's bias states track part of the per-period leak (docs/theory.md §3.3 table: ≤ 0.3").
//! * gyro rotation-axis drift ε_U: open-loop heading φ_U(t1) = −∫ε_U dt, and the lag rule: the
//!   filter takes the window mean φ̄_U as the heading, leaving φ_U(t1) − φ̄_U =
//!   −(1/T)∫ε_U(t)(t − t0) dt (§2.2: half of −ε_U T for a constant ε_U, 4.8" for 0.02 °/h over
//!   480 s; §4: −96" for 7 ppm asymmetry on (b)/(c); §4: −k_z(θ(t1) − θ̄) for the symmetric k_z).
//! * accelerometer, settled mean ∇̄: level φ_E = −∇̄_N/g, φ_N = +∇̄_E/g and heading
//!   tan L·∇̄_E/g (§1.2).
//! * x/y gyro sensitivity to the turntable rate (M_xz, M_yz; the note's M_zy, M_xy): the
//!   attitude path is a carrier-fixed part, estimated as attitude, plus a part fixed in p, which the
//!   filter cannot tell from an accelerometer bias; it is left at the end:
//!   φ^b = Rz(θ(t1))·[−M_yz, M_xz, 0], level ≈ m (§3.6).

use crate::earth::{Site, OMEGA_IE};
use crate::error::{finite, CoreError, CoreResult};
use crate::scheme::Scheme;
use crate::sensor::{Misalignment, SensorModel, TriadErrors};
use crate::units::ARCSEC;
use nalgebra::{Matrix2, Matrix3, Vector3};

/// Relative tolerance on the period-boundary search, so that t0 = k·T_p computed in floating
/// point still counts as a boundary.
const BOUNDARY_TOL: f64 = 1e-9;
/// Orthonormality tolerance for a user's C_b^n.
const DCM_TOL: f64 = 1e-6;

/// Which sensor triad a row belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Triad {
    /// Gyroscopes (errors in rad/s).
    Gyro,
    /// Accelerometers (errors in m/s²).
    Accel,
}

impl Triad {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Triad::Gyro => "gyro",
            Triad::Accel => "accel",
        }
    }
    /// SI unit of the triad's error.
    pub fn unit(self) -> &'static str {
        match self {
            Triad::Gyro => "rad/s",
            Triad::Accel => "m/s^2",
        }
    }
}

/// Require a window inside the schedule's time line (which starts at t = 0).
fn check_window(t0: f64, t1: f64) -> CoreResult<()> {
    if !(t0.is_finite() && t0 >= 0.0) {
        return Err(CoreError::invalid("window.t0", "a finite start time >= 0 s"));
    }
    if !(t1.is_finite() && t1 > t0) {
        return Err(CoreError::invalid("window.t1", format!("a finite end time > window.t0 = {t0} s")));
    }
    Ok(())
}

/// Rz(θ)·v.
fn rz_apply(theta: f64, v: &Vector3<f64>) -> Vector3<f64> {
    let (s, c) = theta.sin_cos();
    Vector3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z)
}

/// Rz(θ)ᵀ·v: a carrier-frame vector seen in the turned IMU frame.
fn rzt_apply(theta: f64, v: &Vector3<f64>) -> Vector3<f64> {
    rz_apply(-theta, v)
}

/// The horizontal block of Rz for a complex number c + i·s: [[c, −s], [s, c]].
fn rz_block(c: f64, s: f64) -> Matrix2<f64> {
    Matrix2::new(c, -s, s, c)
}

/// Statistics of a schedule over a window [t0, t1] (all averages are (1/T)∫…dt, T = t1 − t0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindowStats {
    /// Window start, s.
    pub t0: f64,
    /// Window end, s.
    pub t1: f64,
    /// T = t1 − t0, s.
    pub duration: f64,
    /// ⟨cos θ⟩.
    pub mean_cos: f64,
    /// ⟨sin θ⟩.
    pub mean_sin: f64,
    /// First moment (1/T)∫(cos θ, sin θ)(t − t0) dt, s (ramp leakage, docs/theory.md §3.3).
    pub first_moment: [f64; 2],
    /// Second moment (1/T)∫(cos θ, sin θ)(t − t0)² dt, s² (quadratic drift).
    pub second_moment: [f64; 2],
    /// ⟨cos 2θ⟩ (anisotropic part of ⟨Rz diag(k) Rzᵀ⟩).
    pub mean_cos2: f64,
    /// ⟨sin 2θ⟩.
    pub mean_sin2: f64,
    /// ⟨θ̇⟩, rad/s.
    pub mean_rate: f64,
    /// ⟨|θ̇|⟩, rad/s (drives the rotation-axis asymmetry, docs/theory.md §3.5).
    pub mean_abs_rate: f64,
    /// θ(t0), rad.
    pub theta_start: f64,
    /// θ(t1), rad.
    pub theta_end: f64,
    /// θ(t1) − θ(t0), rad.
    pub net_angle: f64,
    /// Angle travelled ∫|θ̇| dt, rad.
    pub travel: f64,
    /// Number of moves (maximal runs of motion) that overlap the window.
    pub moves: usize,
    /// ⟨(cos θ, sin θ)·θ̇⟩, rad/s: the rate average of a turntable-rate error (docs/theory.md §3.6).
    pub mean_rate_trig: [f64; 2],
}

impl WindowStats {
    /// ⟨Rz(θ)⟩ horizontal block.
    pub fn mean_rz(&self) -> Matrix2<f64> {
        rz_block(self.mean_cos, self.mean_sin)
    }
    /// M1 = (1/T)∫Rz(θ)(t − t0) dt, horizontal block, s.
    pub fn first_moment_rz(&self) -> Matrix2<f64> {
        rz_block(self.first_moment[0], self.first_moment[1])
    }
    /// M2 = (1/T)∫Rz(θ)(t − t0)² dt, horizontal block, s².
    pub fn second_moment_rz(&self) -> Matrix2<f64> {
        rz_block(self.second_moment[0], self.second_moment[1])
    }
    /// ⟨Rz(θ)θ̇⟩ horizontal block, rad/s.
    pub fn mean_rate_rz(&self) -> Matrix2<f64> {
        rz_block(self.mean_rate_trig[0], self.mean_rate_trig[1])
    }
    /// ⟨Rz diag(d) Rzᵀ⟩ for any diagonal d (scale factors, noise PSDs).
    ///
    /// Rz diag(a, b) Rzᵀ = ((a + b)/2)·I + ((a − b)/2)·[[cos 2θ, sin 2θ], [sin 2θ, −cos 2θ]] on the
    /// horizontal block; the z entry passes through. The anisotropic part vanishes over whole
    /// periods of (a) and b4, but not of (b)/(c): dwelling only at 0° and 180° (cos 2θ = 1) they
    /// keep ⟨cos 2θ⟩ ≈ 0.116 at the paper's parameters.
    pub fn mean_rz_diag_rzt(&self, d: [f64; 3]) -> Matrix3<f64> {
        let iso = 0.5 * (d[0] + d[1]);
        let aniso = 0.5 * (d[0] - d[1]);
        let (c2, s2) = (self.mean_cos2, self.mean_sin2);
        Matrix3::new(iso + aniso * c2, aniso * s2, 0.0, aniso * s2, iso - aniso * c2, 0.0, 0.0, 0.0, d[2])
    }
}

/// Schedule statistics over [t0, t1].
pub fn window_stats(scheme: &Scheme, t0: f64, t1: f64) -> CoreResult<WindowStats> {
    check_window(t0, t1)?;
    let duration = t1 - t0;
    let v = scheme.integrate(t0, t1, f64::INFINITY, |t, th, w| {
        let (s, c) = th.sin_cos();
        let (s2, c2) = (2.0 * th).sin_cos();
        let tau = t - t0;
        [c, s, c * tau, s * tau, c * tau * tau, s * tau * tau, c2, s2, w, c * w, s * w]
    });
    let m = v.map(|x| x / duration);
    // |θ̇| has a kink where the rate changes sign; inside a piece θ̇ is linear, so split there and
    // sum |Δθ| of the monotone parts.
    let mut travel = 0.0;
    let mut moves = 0;
    let mut moving_before = false;
    scheme.pieces_in(t0, t1, |p, a, b| {
        let mut cut = b;
        if p.accel != 0.0 {
            let t_zero = p.t0 - p.rate0 / p.accel;
            if t_zero > a && t_zero < b {
                cut = t_zero;
            }
        }
        travel += (p.theta(cut) - p.theta(a)).abs() + (p.theta(b) - p.theta(cut)).abs();
        let moving = p.rate0 != 0.0 || p.accel != 0.0;
        if moving && !moving_before {
            moves += 1;
        }
        moving_before = moving;
    });
    let (theta_start, theta_end) = (scheme.theta(t0), scheme.theta(t1));
    Ok(WindowStats {
        t0,
        t1,
        duration,
        mean_cos: m[0],
        mean_sin: m[1],
        first_moment: [m[2], m[3]],
        second_moment: [m[4], m[5]],
        mean_cos2: m[6],
        mean_sin2: m[7],
        mean_rate: m[8],
        mean_abs_rate: travel / duration,
        theta_start,
        theta_end,
        net_angle: theta_end - theta_start,
        travel,
        moves,
        mean_rate_trig: [m[9], m[10]],
    })
}

/// Carrier-frame moments of a p-frame error over a window.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CarrierMoments {
    /// (1/T)∫C_p^b e^p dt (the averaged equivalent error in b), unit of e.
    pub mean: Vector3<f64>,
    /// (1/T)∫C_p^b e^p (t − t0) dt, unit of e times s.
    pub first_moment: Vector3<f64>,
}

/// Times in [t0, t1] where f(t, θ, θ̇) changes sign (kinks of |f|), to round-off.
///
/// f must be continuous in t; on each panel of [`crate::scheme::Piece::panels`] (θ changes by at
/// most 0.05 rad) it is assumed to cross zero at most once, true for the Earth-rate and
/// turntable-rate components that feed the asymmetry terms.
fn sign_changes(scheme: &Scheme, t0: f64, t1: f64, f: &dyn Fn(f64, f64, f64) -> f64) -> Vec<f64> {
    let mut spans = Vec::new();
    scheme.pieces_in(t0, t1, |p, a, b| spans.push((*p, a, b)));
    let mut out = Vec::new();
    for (p, a, b) in spans {
        let g = |t: f64| f(t, p.theta(t), p.rate(t));
        let n = p.panels(a, b);
        let h = (b - a) / n as f64;
        // Last non-zero sample, and the first exact zero since it. A component that stays exactly
        // zero (a level carrier's horizontal specific force) is smooth under |·|: no break.
        let mut last: Option<(f64, f64)> = None;
        let mut zero_at: Option<f64> = None;
        for k in 0..=n {
            let x = if k == n { b } else { a + k as f64 * h };
            let v = g(x);
            if v == 0.0 {
                zero_at = zero_at.or(Some(x));
                continue;
            }
            if let Some((xl, vl)) = last {
                if (v < 0.0) != (vl < 0.0) {
                    out.push(zero_at.unwrap_or_else(|| bisect(&g, xl, x, vl)));
                }
            }
            last = Some((x, v));
            zero_at = None;
        }
    }
    out
}

/// The sign change of g in (lo, hi), g(lo) = g_lo, bisected to the last representable time: no
/// tolerance to tune.
fn bisect(g: &dyn Fn(f64) -> f64, mut lo: f64, mut hi: f64, mut g_lo: f64) -> f64 {
    loop {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            return mid;
        }
        let gm = g(mid);
        if gm == 0.0 {
            return mid;
        }
        if (gm < 0.0) == (g_lo < 0.0) {
            lo = mid;
            g_lo = gm;
        } else {
            hi = mid;
        }
    }
}

/// (1/T)∫Rz(θ)e^p dt and (1/T)∫Rz(θ)e^p (t − t0) dt over [t0, t1] for a p-frame error
/// e^p(t, θ, θ̇).
///
/// `t_scale` is the time scale on which e varies by itself (∞ if it is polynomial in t and a
/// function of θ, θ̇); `breaks` are times where e has a kink (the integral is split there).
pub fn carrier_moments(
    scheme: &Scheme,
    t0: f64,
    t1: f64,
    t_scale: f64,
    breaks: &[f64],
    e_p: impl Fn(f64, f64, f64) -> Vector3<f64>,
) -> CoreResult<CarrierMoments> {
    check_window(t0, t1)?;
    let mut cuts: Vec<f64> = breaks.iter().copied().filter(|&t| t > t0 && t < t1).collect();
    cuts.push(t0);
    cuts.push(t1);
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    let mut sum = [0.0; 6];
    for w in cuts.windows(2) {
        let part = scheme.integrate(w[0], w[1], t_scale, |t, th, rate| {
            let eb = rz_apply(th, &e_p(t, th, rate));
            let tau = t - t0;
            [eb.x, eb.y, eb.z, eb.x * tau, eb.y * tau, eb.z * tau]
        });
        for (s, x) in sum.iter_mut().zip(part) {
            *s += x;
        }
    }
    let d = t1 - t0;
    Ok(CarrierMoments {
        mean: Vector3::new(sum[0], sum[1], sum[2]) / d,
        first_moment: Vector3::new(sum[3], sum[4], sum[5]) / d,
    })
}

/// The misalignment matrix M (output = (I + M)·input, zero diagonal).
fn misalignment_matrix(m: &Misalignment) -> Matrix3<f64> {
    Matrix3::new(0.0, m.xy, m.xz, m.yx, 0.0, m.yz, m.zx, m.zy, 0.0)
}

/// Attitude path Δφ^b accumulated over [t0, t1] from the gyros' sensitivity to the turntable rate,
/// rad: Δφ^b = −∫C_p^b·M·[0, 0, θ̇] dt (from φ̇ = −C_p^n δω^p, Earth coupling neglected).
///
/// Only M_xz and M_yz (the x/y gyros' sensitivity to the z rate) enter. The integrand is
/// Rz(θ)dθ, so the result depends on θ(t0) and θ(t1) only, not on the path (docs/theory.md §3.6, TV6).
pub fn misalignment_path_b(scheme: &Scheme, m: &Misalignment, t0: f64, t1: f64) -> CoreResult<Vector3<f64>> {
    let col = misalignment_matrix(m).column(2).into_owned();
    let mo = carrier_moments(scheme, t0, t1, f64::INFINITY, &[], |_, _, rate| col * rate)?;
    Ok(-mo.mean * (t1 - t0))
}

/// The white-noise heading bound of docs/theory.md §1.3 (and Appendix A.5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoiseBound {
    /// N_eff = √((N_x² + N_y²)/2), rad/√s: the arithmetic mean for unequal horizontal ARW, which
    /// docs/theory.md recommends for planning (§1.3, assumption 5).
    pub arw_eff: f64,
    /// σ_ψ ≥ N_eff/(Ω cos L √T), arcsec (biases modulated or known, ε_U known).
    pub heading_arcsec: f64,
    /// 2·N_eff/(Ω cos L √T), arcsec: heading at the end of the window with ε_U free (§1.3, 3).
    pub heading_end_point_arcsec: f64,
}

/// σ_ψ bound for horizontal gyro ARWs `arw_x`, `arw_y` (rad/√s) over `duration` s at `site`.
pub fn noise_bound(arw_x: f64, arw_y: f64, site: &Site, duration: f64) -> CoreResult<NoiseBound> {
    let nx = finite("gyro.white[0]", arw_x)?.abs();
    let ny = finite("gyro.white[1]", arw_y)?.abs();
    if !(duration.is_finite() && duration > 0.0) {
        return Err(CoreError::invalid("duration", "a finite number > 0"));
    }
    let arw_eff = (0.5 * (nx * nx + ny * ny)).sqrt();
    let sigma = arw_eff / (OMEGA_IE * site.lat.cos() * duration.sqrt());
    Ok(NoiseBound { arw_eff, heading_arcsec: sigma / ARCSEC, heading_end_point_arcsec: 2.0 * sigma / ARCSEC })
}

/// One error term's modulation and predicted effect.
#[derive(Clone, Debug, PartialEq)]
pub struct TermRow {
    /// Error term ("bias", "scale factor", ...).
    pub term: &'static str,
    /// Which triad.
    pub triad: Triad,
    /// Which part of the term (axes, input it multiplies).
    pub label: &'static str,
    /// SI unit of the averages (rad/s or m/s²).
    pub unit: &'static str,
    /// Mean equivalent error in b over one whole period (see [`Analysis::period`]); None for
    /// aperiodic schemes.
    pub period_mean_b: Option<Vector3<f64>>,
    /// Mean equivalent error in b over the window.
    pub window_mean_b: Vector3<f64>,
    /// The same in n (C_b^n applied): E, N, U.
    pub window_mean_n: Vector3<f64>,
    /// (1/T)∫C_b^n C_p^b e^p (t − t0) dt in n, unit·s: feeds the rotation-axis lag rule.
    pub window_first_moment_n: Vector3<f64>,
    /// Mean in n over the whole periods in the window ([`Analysis::whole_periods`]): feeds the
    /// east-drift and accelerometer rules.
    pub settled_mean_n: Vector3<f64>,
    /// Predicted heading error after alignment, arcsec (+ = clockwise = +φ_U); None when the
    /// rules predict no first-order heading effect.
    pub heading_arcsec: Option<f64>,
    /// Open-loop heading change −∫ε_U dt over the window, arcsec (gyro drift-like rows).
    pub heading_open_loop_arcsec: Option<f64>,
    /// Predicted level errors [φ_E, φ_N], arcsec; None when the rules predict none.
    pub level_arcsec: Option<[f64; 2]>,
    /// One-line reason.
    pub why: &'static str,
}

/// Averaged white-noise PSDs and the heading bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoiseAnalysis {
    /// ⟨Rz diag(N_g²) Rzᵀ⟩ over the window, rad²/s (corrected eq. 22, docs/theory.md §3.7: N_z never
    /// mixes into x/y; the horizontal entries are (N_x² + N_y²)/2 when ⟨cos 2θ⟩ = ⟨sin 2θ⟩ = 0,
    /// see [`WindowStats::mean_rz_diag_rzt`]).
    pub gyro_psd_window_b: Matrix3<f64>,
    /// The same over one period.
    pub gyro_psd_period_b: Option<Matrix3<f64>>,
    /// ⟨Rz diag(N_a²) Rzᵀ⟩ over the window, (m/s)²/s.
    pub accel_psd_window_b: Matrix3<f64>,
    /// The same over one period.
    pub accel_psd_period_b: Option<Matrix3<f64>>,
    /// Heading bound over the window.
    pub bound: NoiseBound,
}

/// Result of [`analyze`].
#[derive(Clone, Debug, PartialEq)]
pub struct Analysis {
    /// Scheme display name.
    pub scheme: String,
    /// The window [t0, t1], s.
    pub window: (f64, f64),
    /// The whole period used for the period means: the first cycle that starts at or after t0
    /// (after any lead such as the spin-up); None for aperiodic schemes.
    pub period: Option<(f64, f64)>,
    /// The whole periods the window contains, [t0, t0 + n·T_p] (the window itself when the
    /// scheme is aperiodic or the window shorter than one period), s.
    pub whole_periods: (f64, f64),
    /// Schedule statistics over the window.
    pub window_stats: WindowStats,
    /// Schedule statistics over the period.
    pub period_stats: Option<WindowStats>,
    /// One row per active deterministic error term (terms that are zero are left out).
    pub rows: Vec<TermRow>,
    /// White noise.
    pub noise: NoiseAnalysis,
    /// Sum of the rows' predicted headings, arcsec (the rules are linear).
    pub heading_arcsec: f64,
    /// Sum of the rows' predicted levels [φ_E, φ_N], arcsec.
    pub level_arcsec: [f64; 2],
    /// Active terms this analysis does not cover, with the reason.
    pub not_covered: Vec<String>,
}

/// The first whole cycle of `scheme` that starts at or after `t0`.
fn period_window(scheme: &Scheme, t0: f64) -> Option<(f64, f64)> {
    let tp = scheme.period()?;
    let lead = scheme.azimuth.lead_duration();
    let k = ((t0 - lead) / tp - BOUNDARY_TOL).ceil().max(0.0);
    let start = lead + k * tp;
    Some((start, start + tp))
}

/// [t0, t0 + n·T_p] for the largest n ≥ 1 that fits in [t0, t1], else [t0, t1].
fn whole_periods(scheme: &Scheme, t0: f64, t1: f64) -> (f64, f64) {
    match scheme.period() {
        Some(tp) => {
            let n = ((t1 - t0) / tp + BOUNDARY_TOL).floor();
            if n >= 1.0 {
                (t0, (t0 + n * tp).min(t1))
            } else {
                (t0, t1)
            }
        }
        None => (t0, t1),
    }
}

/// How a row's average turns into a predicted alignment error.
#[derive(Clone, Copy)]
enum Rule {
    /// Gyro rate error: east-drift heading rule plus the rotation-axis lag rule.
    Drift,
    /// Gyro error that integrates to a θ-dependent attitude (turntable-rate misalignment):
    /// the part fixed in p is left, φ^b = Rz(θ(t1))·[−M_yz, M_xz, 0].
    AttitudeStep { m_xz: f64, m_yz: f64 },
    /// Accelerometer error: level and tan L heading rule.
    AccelBias,
}

/// A p-frame error function e^p(t, θ, θ̇).
type ErrorFn = Box<dyn Fn(f64, f64, f64) -> Vector3<f64>>;
/// A scalar function whose sign changes are kinks of a term.
type KinkFn = Box<dyn Fn(f64, f64, f64) -> f64>;

/// One error term to evaluate.
struct Term {
    term: &'static str,
    label: &'static str,
    why: &'static str,
    t_scale: f64,
    breaks: Vec<f64>,
    kinks: Vec<KinkFn>,
    error_p: ErrorFn,
    rule: Rule,
}

impl Term {
    fn new(term: &'static str, label: &'static str, why: &'static str, rule: Rule, e: ErrorFn) -> Self {
        Self { term, label, why, t_scale: f64::INFINITY, breaks: vec![], kinks: vec![], error_p: e, rule }
    }

    fn moments(&self, scheme: &Scheme, t0: f64, t1: f64) -> CoreResult<CarrierMoments> {
        let mut breaks = self.breaks.clone();
        for k in &self.kinks {
            breaks.extend(sign_changes(scheme, t0, t1, k.as_ref()));
        }
        carrier_moments(scheme, t0, t1, self.t_scale, &breaks, &self.error_p)
    }
}

fn any_nonzero(v: &[f64; 3]) -> bool {
    v.iter().any(|&x| x != 0.0)
}

fn check_vec(field: &str, v: &[f64; 3]) -> CoreResult<()> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(CoreError::invalid(field, "three finite numbers"))
    }
}

/// Time-only terms shared by both triads: bias, polynomial drift, ramp, warm-up (docs/theory.md §3.2,
/// §3.3, §6). Time t is the sensor's own time from t = 0, as in [`crate::sensor`].
fn time_terms(triad: Triad, e: &TriadErrors, rule: Rule, terms: &mut Vec<Term>) -> CoreResult<()> {
    let name = triad.name();
    check_vec(&format!("{name}.bias"), &e.bias)?;
    check_vec(&format!("{name}.drift_linear"), &e.drift_linear)?;
    check_vec(&format!("{name}.drift_quadratic"), &e.drift_quadratic)?;
    if any_nonzero(&e.bias) {
        let b = Vector3::from(e.bias);
        terms.push(Term::new(
            "bias",
            "constant",
            "fixed in p: the horizontal part cancels over whole periods, the rotation-axis part is not modulated (§3.2)",
            rule,
            Box::new(move |_, _, _| b),
        ));
    }
    if any_nonzero(&e.drift_linear) || any_nonzero(&e.drift_quadratic) {
        let (a1, a2) = (Vector3::from(e.drift_linear), Vector3::from(e.drift_quadratic));
        terms.push(Term::new(
            "polynomial drift",
            "a1 t + a2 t^2",
            "horizontal residual is the drift change over one radian of turn (corrected eq. 5, §3.3)",
            rule,
            Box::new(move |t, _, _| a1 * t + a2 * (t * t)),
        ));
    }
    if let Some(r) = e.ramp {
        check_vec(&format!("{name}.ramp.delta"), &r.delta)?;
        if !(r.duration.is_finite() && r.duration > 0.0) {
            return Err(CoreError::invalid(format!("{name}.ramp.duration"), "a finite number > 0"));
        }
        if any_nonzero(&r.delta) {
            let (d, tr) = (Vector3::from(r.delta), r.duration);
            let mut term = Term::new(
                "ramp",
                "0 to delta, then held",
                "slowly varying: leaks through the first moment M1 (§3.3, TV5)",
                rule,
                Box::new(move |t, _, _| d * (t / tr).min(1.0)),
            );
            term.breaks.push(tr);
            terms.push(term);
        }
    }
    if let Some(w) = e.warmup {
        check_vec(&format!("{name}.warmup.delta"), &w.delta)?;
        if !(w.tau.is_finite() && w.tau > 0.0) {
            return Err(CoreError::invalid(format!("{name}.warmup.tau"), "a finite number > 0"));
        }
        if any_nonzero(&w.delta) {
            let (d, tau) = (Vector3::from(w.delta), w.tau);
            let mut term = Term::new(
                "warm-up",
                "delta exp(-t/tau)",
                "slowly varying: leaks like a ramp, rotation nearly immune (§6)",
                rule,
                Box::new(move |t, _, _| d * (-t / tau).exp()),
            );
            term.t_scale = tau;
            terms.push(term);
        }
    }
    Ok(())
}

/// Validate the input-dependent parameters of a triad.
fn check_input_terms(triad: Triad, e: &TriadErrors) -> CoreResult<()> {
    let name = triad.name();
    check_vec(&format!("{name}.scale_factor"), &e.scale_factor)?;
    check_vec(&format!("{name}.asymmetry"), &e.asymmetry)?;
    check_vec(&format!("{name}.white"), &e.white)?;
    let m = &e.misalignment;
    if ![m.xy, m.xz, m.yx, m.yz, m.zx, m.zy].iter().all(|x| x.is_finite()) {
        return Err(CoreError::invalid(format!("{name}.misalignment"), "six finite angles"));
    }
    Ok(())
}

/// Scale factor, asymmetry and misalignment of the gyros: input ω^p = Rzᵀω_b + [0, 0, θ̇]
/// (Earth rate ω_b = C_n^b ω_ie^n plus the turntable rate).
fn gyro_input_terms(e: &TriadErrors, w_b: Vector3<f64>, terms: &mut Vec<Term>) {
    let k = Vector3::from(e.scale_factor);
    let ka = Vector3::from(e.asymmetry);
    let m = misalignment_matrix(&e.misalignment);
    let earth = move |th: f64| rzt_apply(th, &w_b);
    if k.x != 0.0 || k.y != 0.0 || k.z != 0.0 {
        terms.push(Term::new(
            "scale factor",
            "x Earth rate",
            "horizontal: ((kx+ky)/2) Omega cos L stays on north; the 2θ part averages out except <cos 2θ> of dwells (§3.4)",
            Rule::Drift,
            Box::new(move |_, th, _| k.component_mul(&earth(th))),
        ));
    }
    if k.z != 0.0 {
        let kz = k.z;
        terms.push(Term::new(
            "scale factor",
            "rotation axis x turntable rate",
            "kz θ' integrates to heading -kz(θ - θ0): bounded when reciprocating, unbounded one way (§3.4, §4)",
            Rule::Drift,
            Box::new(move |_, _, rate| Vector3::new(0.0, 0.0, kz * rate)),
        ));
    }
    if ka.x != 0.0 || ka.y != 0.0 {
        let mut term = Term::new(
            "asymmetry",
            "horizontal axes x Earth rate",
            "ka|ω| of the turning Earth rate has only odd/mixed harmonics: averages out (§3.5)",
            Rule::Drift,
            Box::new(move |_, th, _| {
                let u = earth(th);
                Vector3::new(ka.x * u.x.abs(), ka.y * u.y.abs(), 0.0)
            }),
        );
        term.kinks.push(Box::new(move |_, th, _| earth(th).x));
        term.kinks.push(Box::new(move |_, th, _| earth(th).y));
        terms.push(term);
    }
    if ka.z != 0.0 {
        let (kaz, wz) = (ka.z, w_b.z);
        let mut term = Term::new(
            "asymmetry",
            "rotation axis",
            "ka,z|θ'| never cancels, whatever the direction pattern: an equivalent vertical drift (§3.5, §4)",
            Rule::Drift,
            Box::new(move |_, _, rate| Vector3::new(0.0, 0.0, kaz * (wz + rate).abs())),
        );
        term.kinks.push(Box::new(move |_, _, rate| wz + rate));
        terms.push(term);
    }
    if m != Matrix3::zeros() {
        terms.push(Term::new(
            "misalignment",
            "x Earth rate",
            "the six angles times the Earth rate: of the size of the scale-factor terms (§3.6)",
            Rule::Drift,
            Box::new(move |_, th, _| m * earth(th)),
        ));
    }
    let (m_xz, m_yz) = (e.misalignment.xz, e.misalignment.yz);
    if m_xz != 0.0 || m_yz != 0.0 {
        let col = Vector3::new(m_xz, m_yz, 0.0);
        terms.push(Term::new(
            "misalignment",
            "x/y gyros x turntable rate (Mxz, Myz)",
            "integrates to the path-independent Δφ(θ); its p-fixed part looks like an accel bias: level ≈ m (§3.6)",
            Rule::AttitudeStep { m_xz, m_yz },
            Box::new(move |_, _, rate| col * rate),
        ));
    }
}

/// Scale factor, asymmetry and misalignment of the accelerometers: input f^p = Rzᵀf_b (the triad
/// at the axis point; lever arms are the simulator's business).
fn accel_input_terms(e: &TriadErrors, f_b: Vector3<f64>, terms: &mut Vec<Term>) {
    let k = Vector3::from(e.scale_factor);
    let ka = Vector3::from(e.asymmetry);
    let m = misalignment_matrix(&e.misalignment);
    let input = move |th: f64| rzt_apply(th, &f_b);
    let why = "times gravity: fixed in p for a level carrier, so modulated like a bias (§3.6)";
    if k != Vector3::zeros() {
        terms.push(Term::new(
            "scale factor",
            "x gravity",
            why,
            Rule::AccelBias,
            Box::new(move |_, th, _| k.component_mul(&input(th))),
        ));
    }
    if ka != Vector3::zeros() {
        let mut term = Term::new(
            "asymmetry",
            "x gravity",
            why,
            Rule::AccelBias,
            Box::new(move |_, th, _| ka.component_mul(&input(th).abs())),
        );
        for i in 0..3 {
            term.kinks.push(Box::new(move |_, th, _| input(th)[i]));
        }
        terms.push(term);
    }
    if m != Matrix3::zeros() {
        terms.push(Term::new(
            "misalignment",
            "x gravity",
            why,
            Rule::AccelBias,
            Box::new(move |_, th, _| m * input(th)),
        ));
    }
}

/// Everything the prediction rules need about the setting.
struct Setting<'s> {
    scheme: &'s Scheme,
    c_bn: Matrix3<f64>,
    omega_cos_lat: f64,
    tan_lat: f64,
    gravity: f64,
    window: (f64, f64),
    period: Option<(f64, f64)>,
    settled: (f64, f64),
}

impl Setting<'_> {
    fn row(&self, triad: Triad, term: &Term) -> CoreResult<TermRow> {
        let (t0, t1) = self.window;
        let duration = t1 - t0;
        // Window = whole periods + remainder, each integrated once.
        let settled = term.moments(self.scheme, t0, self.settled.1)?;
        let win = if self.settled.1 < t1 {
            let rest = term.moments(self.scheme, self.settled.1, t1)?;
            let (ts, tr) = (self.settled.1 - t0, t1 - self.settled.1);
            CarrierMoments {
                mean: (settled.mean * ts + rest.mean * tr) / duration,
                first_moment: (settled.first_moment * ts + (rest.first_moment + rest.mean * ts) * tr) / duration,
            }
        } else {
            settled
        };
        let period_mean_b = match self.period {
            Some((a, b)) => Some(term.moments(self.scheme, a, b)?.mean),
            None => None,
        };
        let mean_n = self.c_bn * win.mean;
        let first_n = self.c_bn * win.first_moment;
        let settled_n = self.c_bn * settled.mean;
        let (heading, open_loop, level) = match term.rule {
            Rule::Drift => {
                let east = -settled_n.x / self.omega_cos_lat;
                let lag = -first_n.z;
                (Some(east + lag), Some(-mean_n.z * duration), None)
            }
            Rule::AttitudeStep { m_xz, m_yz } => {
                let left_b = rz_apply(self.scheme.theta(t1), &Vector3::new(-m_yz, m_xz, 0.0));
                let left_n = self.c_bn * left_b;
                (Some(left_n.z), None, Some([left_n.x, left_n.y]))
            }
            Rule::AccelBias => {
                let level = [-settled_n.y / self.gravity, settled_n.x / self.gravity];
                (Some(self.tan_lat * settled_n.x / self.gravity), None, Some(level))
            }
        };
        Ok(TermRow {
            term: term.term,
            triad,
            label: term.label,
            unit: triad.unit(),
            period_mean_b,
            window_mean_b: win.mean,
            window_mean_n: mean_n,
            window_first_moment_n: first_n,
            settled_mean_n: settled_n,
            heading_arcsec: heading.map(|h| h / ARCSEC),
            heading_open_loop_arcsec: open_loop.map(|h| h / ARCSEC),
            level_arcsec: level.map(|[e, n]| [e / ARCSEC, n / ARCSEC]),
            why: term.why,
        })
    }
}

/// Require a finite, orthonormal C_b^n.
fn check_dcm(c: &Matrix3<f64>) -> CoreResult<()> {
    let ok = c.iter().all(|x| x.is_finite())
        && (c.transpose() * c - Matrix3::identity()).amax() < DCM_TOL
        && c.determinant() > 0.0;
    if ok {
        Ok(())
    } else {
        Err(CoreError::invalid("c_bn", "a finite proper rotation matrix (C_b^n orthonormal, det +1)"))
    }
}

/// Modulation analysis of every active term of `model` for `scheme` at `site` with carrier
/// attitude `c_bn` (C_b^n), over `window` = (t0, t1) s and over one whole period.
///
/// Pure computation; the rows are in a fixed order (gyro then accel; time terms, then
/// input-dependent ones). Random terms other than white noise (Gauss–Markov, random walk) and
/// quantisation are listed in [`Analysis::not_covered`].
pub fn analyze(
    scheme: &Scheme,
    site: &Site,
    c_bn: &Matrix3<f64>,
    model: &SensorModel,
    window: (f64, f64),
) -> CoreResult<Analysis> {
    let (t0, t1) = window;
    check_window(t0, t1)?;
    check_dcm(c_bn)?;
    check_input_terms(Triad::Gyro, &model.gyro)?;
    check_input_terms(Triad::Accel, &model.accel)?;
    let c_nb = c_bn.transpose();
    let w_b = c_nb * site.omega_ie_n();
    let f_b = c_nb * site.specific_force_n();

    let mut gyro_terms = Vec::new();
    time_terms(Triad::Gyro, &model.gyro, Rule::Drift, &mut gyro_terms)?;
    gyro_input_terms(&model.gyro, w_b, &mut gyro_terms);
    let mut accel_terms = Vec::new();
    time_terms(Triad::Accel, &model.accel, Rule::AccelBias, &mut accel_terms)?;
    accel_input_terms(&model.accel, f_b, &mut accel_terms);

    let period = period_window(scheme, t0);
    let settled = whole_periods(scheme, t0, t1);
    let setting = Setting {
        scheme,
        c_bn: *c_bn,
        omega_cos_lat: OMEGA_IE * site.lat.cos(),
        tan_lat: site.lat.tan(),
        gravity: site.gravity(),
        window,
        period,
        settled,
    };
    let mut rows = Vec::with_capacity(gyro_terms.len() + accel_terms.len());
    for t in &gyro_terms {
        rows.push(setting.row(Triad::Gyro, t)?);
    }
    for t in &accel_terms {
        rows.push(setting.row(Triad::Accel, t)?);
    }

    let stats = window_stats(scheme, t0, t1)?;
    let period_stats = match period {
        Some((a, b)) => Some(window_stats(scheme, a, b)?),
        None => None,
    };
    let psd = |e: &TriadErrors, s: &WindowStats| s.mean_rz_diag_rzt(e.white.map(|n| n * n));
    let noise = NoiseAnalysis {
        gyro_psd_window_b: psd(&model.gyro, &stats),
        gyro_psd_period_b: period_stats.as_ref().map(|s| psd(&model.gyro, s)),
        accel_psd_window_b: psd(&model.accel, &stats),
        accel_psd_period_b: period_stats.as_ref().map(|s| psd(&model.accel, s)),
        bound: noise_bound(model.gyro.white[0], model.gyro.white[1], site, t1 - t0)?,
    };

    let heading_arcsec = rows.iter().filter_map(|r| r.heading_arcsec).sum();
    let level_arcsec =
        rows.iter().filter_map(|r| r.level_arcsec).fold([0.0; 2], |acc, l| [acc[0] + l[0], acc[1] + l[1]]);
    let mut not_covered = Vec::new();
    for (triad, e) in [(Triad::Gyro, &model.gyro), (Triad::Accel, &model.accel)] {
        let n = triad.name();
        if e.markov.is_some() {
            not_covered.push(format!(
                "{n}.markov: random, see docs/theory.md §6 (modulation moves its PSD to the rotation frequency)"
            ));
        }
        if any_nonzero(&e.random_walk) {
            not_covered.push(format!("{n}.random_walk: random, not a period average"));
        }
        if e.quantization != 0.0 {
            not_covered.push(format!("{n}.quantization: round-off of increments, see docs/theory.md §6"));
        }
    }
    Ok(Analysis {
        scheme: scheme.name.clone(),
        window,
        period,
        whole_periods: settled,
        window_stats: stats,
        period_stats,
        rows,
        noise,
        heading_arcsec,
        level_arcsec,
        not_covered,
    })
}
