//! Data-integrity checks of a log against the site and the tuning: findings and diagnostics.
//!
//! One pass over the samples measures what a still carrier with an IMU turning about its z axis
//! must show, whatever the scheme or the carrier's tilt:
//!
//! * **Time base** — the median sample interval as an IMU rate (plausible: 5 Hz to 100 kHz).
//! * **Gravity** — the mean |f| against normal gravity at the site. |f| is blind to the turning
//!   and to a lever arm (its centripetal and tangential terms are horizontal and enter |f| only
//!   to second order), so the band is the vertical accelerometer prior plus a 200 µg floor for
//!   gravity anomalies and scale factors.
//! * **Up axis** — the mean specific force must point along +z (within 30°), and the turning
//!   (principal axis of Σ Δθ Δθᵀ) must be about ±z once some axis turned by more than the Earth
//!   rate turns any axis over the log (a still IMU's principal axis is the Earth's).
//! * **Gyro units** — one-second blocks of the gyros against the Earth rate (still: the whole
//!   rate; turning: the x/y gyros less their turning share): tenfold the bound is a units
//!   mistake, named ahead of the findings it would cause.
//! * **Encoder** — the z-gyro angle ψ(t) = ∫ω_z is θ(t) plus a constant Earth-rate share c·t,
//!   whatever the tilt (the carrier's z axis is fixed in n). Over epochs ~0.5 s apart, the
//!   increments are fitted by least squares as Δψ − c_site·Δt = s·Δθ_enc + s·τ·Δθ̇ + δc·Δt +
//!   a·Σ|Δψ| (θ̇ from the gyro at the epoch instant; a takes the z-gyro asymmetry, which a
//!   back-and-forth scheme rectifies into a false vertical rate), each nuisance column with a
//!   prior so that nearly collinear columns stay well posed, and τ and δc reported only when
//!   the data inform them. The encoder/gyro ratio 1/s gives sense, units and scale (tested only
//!   when its σ is well below its size), τ the latency; each σ is the fit's (residual scatter,
//!   floored at the tuning's noise per increment) plus a model floor: the z-gyro scale prior for
//!   the ratio, and for τ an encoder error of its own σ correlated with the rate (σ_enc/θ̇_rms).
//! * **Latitude** — the horizontal gyros, turned back by ψ − c·t into the carrier, average the
//!   horizontal Earth rate w (the base's own net rotation, seen by the accelerometers as a tilt
//!   change between the log's two ends, removed); the accelerometers give the up direction u.
//!   With ω = (w, c), c from the encoder fit (or ω the mean rate of a still IMU): |ω×u| against
//!   Ω cos L, and L̂ = atan2(ω·u, |ω×u|) against L; σ from ARW/√T, the gyro bias prior (times
//!   the modulation residual for the horizontal axes), the x/y-gyro misalignment to the z rate
//!   (≤ 2·M/T after turning back) and the net rotation's estimate. A turning log without θ has
//!   no vertical share: only |ω×u| is tested (the latitude's magnitude, not its sign). When the
//!   test fails but passes with the x/y of one triad negated, the gyro and accelerometer axes
//!   disagree (`imu_axes_mismatch`).
//! * **Turning** — the IMU never turns although the encoder column moves (`not_turning`). A
//!   still log without an encoder motion is a legitimate static alignment: no finding (its
//!   bias-limited heading σ says what it is worth).
//!
//! After the fine filter, [`after_fine`] flags estimated biases beyond 5σ of their prior.
//! Every band is 5σ (a false alarm in 1.7 million per check on clean data).

use crate::config::{AlignConfig, EncoderAid, Estimate, FineConfig, HeadingPrior, SpecPriors};
use crate::earth::{Site, OMEGA_IE};
use crate::findings::{Diagnostics, Finding};
use crate::kalman::Block;
use crate::truth::ImuLog;
use crate::units::{ARCSEC, DEG, MICRO_G};
use nalgebra::{DMatrix, DVector, Matrix3, SymmetricEigen, Vector3};

/// Width of every band, in σ.
pub const BAND: f64 = 5.0;
/// Floor of the x/y gyros' share of the turning rate reported as an IMU tilt on its axis, rad
/// (5"; the noise and the Earth-rate leak of the estimate are below 1").
pub const AXIS_TILT_FLOOR: f64 = 5.0 * crate::units::ARCSEC;
/// Plausible IMU output rates, Hz.
pub const IMU_RATE_HZ: (f64, f64) = (5.0, 1e5);
/// Turning below this angle range counts as still, rad.
pub const MIN_TURN: f64 = 10.0 * DEG;
/// Largest accepted angle of the mean specific force (and the turning axis) from +z, rad.
pub const MAX_AXIS_TILT: f64 = 30.0 * DEG;
/// Floor of the latitude σ for unmodelled effects (deflection of the vertical, tilt terms), rad.
pub const LAT_FLOOR: f64 = 0.1 * DEG;
/// Floor of the gravity band: anomalies and accelerometer scale factors, m/s².
pub const GRAVITY_FLOOR: f64 = 200.0 * MICRO_G;
/// Relative tolerance for a ratio of 180/π (encoder in degrees).
pub const UNITS_TOL: f64 = 0.02;
/// Encoder σ assumed when the encoder aid is off, rad.
pub const DEFAULT_ENCODER_SIGMA: f64 = 2.0 * ARCSEC;
/// Spacing of the encoder-fit epochs, s.
const EPOCH_S: f64 = 0.5;

/// The encoder against the z gyro: Δψ = s·Δθ_enc + s·τ·Δθ̇ + c·Δt.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EncoderFit {
    /// Encoder angle over gyro angle, 1/s (1 when right; −1 reversed; 180/π in degrees).
    pub ratio: f64,
    /// Its 1σ (fit and the z-gyro scale/asymmetry priors).
    pub ratio_sigma: f64,
    /// Encoder latency τ, s (positive: θ_enc(t) = θ(t − τ)).
    pub latency: f64,
    /// Its 1σ, s (infinite when the rate never changes).
    pub latency_sigma: f64,
    /// Earth-rate share (plus bias) of the z gyro, rad/s.
    pub earth_z: f64,
    /// Its 1σ from the fit, rad/s.
    pub earth_z_sigma: f64,
    /// Range of the z-gyro angle over the log, rad.
    pub gyro_range: f64,
    /// Range of the (unwrapped) encoder angle, rad.
    pub encoder_range: f64,
    /// Samples each encoder reading is held for while the table turns (1: a fresh reading
    /// every sample; 10: an encoder read at a tenth of the IMU rate).
    pub hold_samples: f64,
    /// How stale the last reading may be: |θ̇| at the end times the hold, rad.
    pub stale_end: f64,
    /// Records lost (the gyro missed increments the encoder saw), from the samples whose gyro
    /// turn falls short of the encoder's by whole samples' turns: exact where the rate across
    /// the gap is linear, else the low end of what physics allows.
    pub records_lost: f64,
    /// The high end of the lost records' range (= `records_lost` when exact; infinite when a
    /// gap begins at rest, where lost records carry no turn).
    pub records_lost_max: f64,
    /// Records repeated: samples whose encoder stands still while the gyro turns, one each.
    pub records_repeated: f64,
    /// First instant of such a step, s (NaN when none).
    pub first_step_s: f64,
    /// Samples that step (a run of lost records is one sample).
    pub record_step_rows: f64,
    /// Middle of the log's last still stretch (the table at rest for longer than twice the
    /// hold), s from the log's start; None when it never rests.
    pub last_still_s: Option<f64>,
}

/// Median sample interval, s.
fn median_dt(log: &ImuLog) -> f64 {
    let mut dt: Vec<f64> = (0..log.len()).map(|k| log.dt(k)).collect();
    let mid = dt.len() / 2;
    let (_, m, _) = dt.select_nth_unstable_by(mid, f64::total_cmp);
    *m
}

/// The encoder column made continuous. A column that wraps stays within one period (2π rad, or
/// 360 for an encoder logged in degrees): only then is a step of more than half that period
/// between two samples a wrap, not a motion. A column spanning more than a turn of degrees is
/// not wrapped (an encoder logged in counts, 2²⁰ a turn, steps by thousands per sample): it is
/// left as it is, so its ratio to the gyro angle is the number it is.
pub fn unwrap_theta(theta: &[f64]) -> Vec<f64> {
    let (lo, hi) = theta.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    // 0.1 % beyond the period: a reading of exactly one period (360.0 beside 0.0) still wraps.
    let period = [std::f64::consts::TAU, 360.0].into_iter().find(|p| hi - lo <= p * 1.001);
    let Some(period) = period else { return theta.to_vec() };
    let mut out = Vec::with_capacity(theta.len());
    let mut offset = 0.0;
    for (k, &th) in theta.iter().enumerate() {
        if k > 0 {
            let d = th - theta[k - 1];
            if d.abs() > 0.5 * period {
                offset -= period * (d / period).round();
            }
        }
        out.push(th + offset);
    }
    out
}

/// Columns of an encoder-fit row: Δθ_enc, Δθ̇, Δt, Σ|Δψ|; then the target Δψ − c_site·Δt.
const ROW: usize = 5;
/// A nuisance column is reported as estimated only when the data shrink its prior variance at
/// least this many times (its posterior σ at most half the prior): below that the estimate is
/// the prior's, and the statistic built on it (a latency, the vertical Earth-rate share) is left
/// out rather than reported with a σ that only restates the prior.
const INFORMATION_GAIN: f64 = 4.0;

/// Least squares of the target on the columns of `rows`, each nuisance column with a Gaussian
/// prior of 1σ `prior[j]` about 0 (∞: no prior; 0: the column is left out). The priors make
/// every fit well posed: a scheme that never changes its rate cannot tell a latency from an
/// angle offset, one that turns one way only cannot tell the asymmetry from the scale, and
/// without priors such nearly collinear columns turn into estimates of ±10¹¹ whose sign then
/// means nothing. Returns, per column, the estimate, its posterior σ (residual scatter, never
/// less than `floor` per row, since noise-free data would otherwise turn tiny model errors into
/// confident biases) and its information gain (prior over posterior variance; ∞ without prior),
/// and the rows' residuals. None: not fitted.
type Fitted = Option<(f64, f64, f64)>;
fn least_squares(rows: &[[f64; ROW]], floor: f64, prior: &[f64; ROW - 1]) -> Option<(Vec<Fitted>, Vec<f64>)> {
    let p_all = ROW - 1;
    let gram = |i: usize, j: usize| rows.iter().map(|r| r[i] * r[j]).sum::<f64>();
    // A column of zeros (no rate change, no encoder motion) carries nothing: left out.
    let cols: Vec<usize> = (0..p_all).filter(|&c| gram(c, c) > 0.0 && prior[c] > 0.0).collect();
    let p = cols.len();
    if p == 0 || rows.len() <= p + 2 {
        return None;
    }
    // Columns scaled to unit norm: Δt, angles and rates differ by orders of magnitude.
    let scale: Vec<f64> = cols.iter().map(|&c| gram(c, c).sqrt()).collect();
    let x = DMatrix::from_fn(rows.len(), p, |i, j| rows[i][cols[j]] / scale[j]);
    let y = DVector::from_fn(rows.len(), |i, _| rows[i][p_all]);
    let xtx = x.transpose() * &x;
    let xty = x.transpose() * &y;
    let solve = |s2: f64| -> Option<(DVector<f64>, DMatrix<f64>)> {
        let mut a = xtx.clone();
        for (j, &c) in cols.iter().enumerate() {
            // The prior as a pseudo-observation: s2/σ_prior² in the scaled coordinates.
            a[(j, j)] += s2 / (prior[c] * scale[j]).powi(2);
        }
        let inv = a.cholesky()?.inverse();
        Some((&inv * &xty, inv))
    };
    // Two passes: the residual scatter sets the weight of the priors.
    let (b0, _) = solve(floor * floor)?;
    let dof = (rows.len() - p) as f64;
    let s2 = ((&y - &x * &b0).norm_squared() / dof).max(floor * floor);
    let (b, inv) = solve(s2)?;
    let mut out = vec![None; p_all];
    for (j, &c) in cols.iter().enumerate() {
        let sigma = (inv[(j, j)] * s2).sqrt() / scale[j];
        let gain = (prior[c] / sigma).powi(2);
        out[c] = Some((b[j] / scale[j], sigma, gain));
    }
    let residuals = (&y - &x * &b).iter().copied().collect();
    Some((out, residuals))
}

/// Fit the encoder against the z gyro (module docs). None without θ or with too few epochs.
pub fn encoder_fit(log: &ImuLog, cfg: &AlignConfig) -> Option<EncoderFit> {
    if log.len() < 10 {
        return None;
    }
    fit_encoder(log, cfg, median_dt(log))
}

/// Half-width of the local baseline a record step stands out from, samples: a lost run is one
/// sample's residual, a repeated run as many samples as records, so runs of up to this many
/// repeated records are seen; latency and scale errors change smoothly over it.
const STEP_BASELINE: usize = 8;

/// Lost and repeated records, sample by sample (time stamps made from a counter hide them).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct RecordSteps {
    /// Records lost: exact where the rate across the gap is linear, else the range's low end.
    lost: f64,
    /// The range's high end (= `lost` where exact; infinite where a gap begins at rest).
    lost_max: f64,
    /// Records repeated.
    repeated: f64,
    /// First instant, s from the log's start (NaN when none).
    first: f64,
    /// Samples that step.
    instants: f64,
}

/// The median of each sample's neighbours, the `w` on either side of it (fewer at the ends) and
/// not the sample itself: for an even count 2k the (k+1)-th smallest, as `select_nth(k)` gives.
/// A sorted window slides over the series (one insert and one removal per sample, O(w) each),
/// where a selection per sample cost 56 % of the checks. Exact: each median is one of the values.
/// The window holds `total_key`s, so a rank is a binary search over integers (with `total_cmp`
/// each comparison transformed both values again: most of the checks' time).
fn neighbour_medians(e: &[f64], w: usize) -> Vec<f64> {
    // Keys made on use (a transform of the bits; a stored copy would be another series in memory).
    let key = |j: usize| total_key(e[j]);
    let rank = |win: &[i64], x: i64| win.partition_point(|&v| v < x);
    let mut win: Vec<i64> = Vec::with_capacity(2 * w + 2);
    let (mut lo, mut hi) = (0, 0);
    let mut out = Vec::with_capacity(e.len());
    for i in 0..e.len() {
        let (want_lo, want_hi) = (i.saturating_sub(w), (i + w + 1).min(e.len()));
        while hi < want_hi {
            let at = rank(&win, key(hi));
            win.insert(at, key(hi));
            hi += 1;
        }
        while lo < want_lo {
            let at = rank(&win, key(lo));
            win.remove(at);
            lo += 1;
        }
        // Removing one copy of e[i] (any copy: equal keys are the same bits) shifts the ranks
        // above it down by one.
        let p = rank(&win, key(i));
        let mid = (win.len() - 1) / 2;
        out.push(if win.len() < 2 {
            f64::NAN
        } else if p <= mid {
            from_total_key(win[mid + 1])
        } else {
            from_total_key(win[mid])
        });
    }
    out
}

/// An integer whose order is `f64::total_cmp`'s (the same transform `total_cmp` makes: the
/// magnitude bits of a negative value flipped).
fn total_key(x: f64) -> i64 {
    let b = x.to_bits() as i64;
    b ^ (((b >> 63) as u64) >> 1) as i64
}

/// The value of a [`total_key`] (the transform is its own inverse: it keeps the sign bit).
fn from_total_key(k: i64) -> f64 {
    f64::from_bits((k ^ (((k >> 63) as u64) >> 1) as i64) as u64)
}

/// Lost and repeated records from the z gyro against the encoder, per sample.
///
/// e_k = (Δψ_k − Ω_z h_k) − s·Δθ_k, the gyro's table turn over one record less the encoder's
/// (s their median ratio while turning). A run of m records lost under counter time stamps takes their turn L
/// out of ψ while the encoder's next reading has it: one sample's e steps by −s·L (against the
/// rate); a repeated record has Δθ = 0 and steps by +Δψ (with it), one sample per record. Each
/// e_k, less the encoder latency's τ·(r_k − r_(k−1)) (τ their median ratio where the rate
/// changes), is judged against the median of its [`STEP_BASELINE`] neighbours on either side (a
/// scale error changes smoothly there, a record step does not), beyond [`BAND`] of
/// their robust scatter and the encoder's read noise, and at least half a sample's turn.
///
/// The count: the gap's records ran at rates between the two records around it, r_b and r_a
/// (true time runs on under the gap). For a rate linear in time (a steady turn, or inside the
/// turntable's constant acceleration) the lost samples' mean rate is (r_b + r_a)/2 exactly, so
/// m = L/(h·|r_b + r_a|/2); it is linear when the acceleration before the gap, r_b − r_(b−1),
/// carries r_b to r_a in m + 1 samples, and the acceleration after it is the same. Otherwise
/// (the gap holds the start or the end of a ramp) physics places the records only within
/// [L/(h·max|r|), L/(h·min|r|)]: that range is returned (from rest, no upper end: lost records at
/// rest carry no turn and cannot be counted). `floor` is the read noise of one e_k, `gyro_sigma`
/// the z gyro's noise per increment, rad.
fn sample_steps(log: &ImuLog, theta: &[f64], earth_z: f64, floor: f64, gyro_sigma: f64) -> RecordSteps {
    let n = log.len();
    let mut out = RecordSteps { first: f64::NAN, ..RecordSteps::default() };
    if n < 2 * STEP_BASELINE + 4 || theta.len() != n {
        return out;
    }
    let h = |k: usize| log.dt(k);
    // The table's rate (the z gyro's less the Earth's share): what a lost record's turn is of.
    let rate = |k: usize| log.dtheta[k][2] / h(k) - earth_z;
    // The scale s: the median per-sample ratio where the table turns (the fit's own is pulled
    // by the very steps sought: 50 lost at 18°/s made it 0.17), any encoder unit.
    // Memory: the per-sample series transform in place and are dropped when done, at most three
    // at once (a 4 h log at 100 Hz is 11.5 MB a series; eight at once were most of its peak).
    let mut scratch: Vec<f64> = (1..n)
        .filter(|&k| (theta[k] - theta[k - 1]).abs() > 100.0 * floor)
        .map(|k| (log.dtheta[k][2] - earth_z * h(k)) / (theta[k] - theta[k - 1]))
        .collect();
    if scratch.len() < 2 * STEP_BASELINE {
        return out;
    }
    let mid = scratch.len() / 2;
    let s = *scratch.select_nth_unstable_by(mid, f64::total_cmp).1;
    let mut e: Vec<f64> = (1..n).map(|k| log.dtheta[k][2] - earth_z * h(k) - s * (theta[k] - theta[k - 1])).collect();
    // An encoder late by τ reads Δθ_k short by τ·(r_k − r_(k−1)): a step of e where a ramp starts
    // or ends (a one-sample latency there is as large as a record). τ from the median ratio
    // over the samples whose rate changes well beyond its noise, and taken out.
    let rate_noise = BAND * std::f64::consts::SQRT_2 * gyro_sigma / h(1);
    // Least squares of e on the rate change, over the samples where the rate changes beyond its
    // noise, with the gross outliers (the steps sought) left out; taken only where significant
    // (5σ): a MEMS gyro's noisy τ put an 80" false step where a ramp ends.
    scratch.clear();
    scratch.extend(e.iter().map(|x| x.abs()));
    let mid = scratch.len() / 2;
    let scale_e = (1.4826 * *scratch.select_nth_unstable_by(mid, f64::total_cmp).1).max(floor);
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for k in 2..n {
        let dr = rate(k) - rate(k - 1);
        if dr.abs() > 2.0 * rate_noise && e[k - 1].abs() < 10.0 * scale_e {
            sxy += e[k - 1] * dr;
            sxx += dr * dr;
        }
    }
    let tau = if sxx > 0.0 && (sxy / sxx).abs() > BAND * scale_e / sxx.sqrt() { sxy / sxx } else { 0.0 };
    drop(scratch);
    // The raw residual less the latency's share, in place (each sample reads only its own).
    for (i, x) in e.iter_mut().enumerate().skip(1) {
        *x -= tau * (rate(i + 1) - rate(i));
    }
    // d[i] for sample i + 1: e against its neighbours' median (the medians' buffer becomes d).
    let w = STEP_BASELINE;
    let mut d = neighbour_medians(&e, w);
    for (m, &x) in d.iter_mut().zip(&e) {
        *m = x - *m;
    }
    drop(e);
    let mut abs: Vec<f64> = d.iter().map(|x| x.abs()).collect();
    let mid = abs.len() / 2;
    let mad = *abs.select_nth_unstable_by(mid, f64::total_cmp).1;
    drop(abs);
    let band = BAND * (1.4826 * mad).max(floor);
    // Judged only with a full baseline on both sides (the first and last samples have none: a
    // column starting on a repeated reading looks like a repeated record there).
    for (i, &di) in d.iter().enumerate().take(d.len() - w).skip(w) {
        let k = i + 1;
        let (r_b, r_a) = (rate(k - 1), rate(k));
        let one = h(k) * r_b.abs().max(r_a.abs());
        if !(di.abs() > band && di.abs() >= 0.5 * one && one > 0.0) {
            continue;
        }
        out.instants += 1.0;
        if out.first.is_nan() {
            out.first = log.t[k] - log.t_start;
        }
        if di * r_a > 0.0 {
            // Repeated: this record's increment again, one sample's turn (a run repeats on as
            // many samples).
            out.repeated += 1.0;
            continue;
        }
        let turn = di.abs() / s.abs();
        let hk = h(k);
        let m = turn / (hk * 0.5 * (r_b + r_a).abs());
        // Linear across the gap: the per-sample rate changes before and after it agree and carry
        // r_b to r_a in m + 1 samples (within 5σ of the gyro's rate noise, which grows with the
        // samples spanned, and a tenth of the change).
        let before = if k >= 2 { r_b - rate(k - 2) } else { 0.0 };
        let after = if k + 1 < n { rate(k + 1) - r_a } else { before };
        let across = r_a - r_b;
        let linear = (before - after).abs() <= 2.0 * rate_noise + 0.1 * before.abs()
            && (across - before * (m + 1.0)).abs() <= rate_noise * (m + 2.0) + 0.1 * across.abs();
        if linear && (m - m.round()).abs() < 0.25 {
            out.lost += m.round().max(1.0);
            out.lost_max += m.round().max(1.0);
        } else {
            let (fast, slow) = (r_b.abs().max(r_a.abs()), r_b.abs().min(r_a.abs()));
            out.lost += (turn / (hk * fast) - 0.25).ceil().max(1.0);
            // From rest (a side below a hundredth of the other, or the rate noise): the records
            // lost at rest carry no turn, so there is no upper end.
            out.lost_max += if slow > rate_noise.max(0.01 * fast) {
                (turn / (hk * slow) + 0.25).floor().max(1.0)
            } else {
                f64::INFINITY
            };
        }
    }
    out
}

/// The Cholesky factor L of a tridiagonal covariance (diagonal d_k, constant off-diagonal e):
/// L is lower bidiagonal, so whitening (L⁻¹·x) is one pass.
struct Whitening {
    /// (l_kk, l_k,k−1) per row.
    factor: Vec<(f64, f64)>,
}

impl Whitening {
    fn new(diagonal: impl Iterator<Item = f64>, off: f64) -> Self {
        let mut factor: Vec<(f64, f64)> = Vec::new();
        for d in diagonal {
            let sub = factor.last().map_or(0.0, |&(l, _)| off / l);
            // Positive definite (d ≥ 2|e|): the pivot stays above |e|; the floor guards round-off.
            factor.push(((d - sub * sub).max(f64::MIN_POSITIVE).sqrt(), sub));
        }
        Self { factor }
    }

    /// L⁻¹ applied to every column of the rows.
    fn apply(&self, rows: &[[f64; ROW]]) -> Vec<[f64; ROW]> {
        let mut out: Vec<[f64; ROW]> = Vec::with_capacity(rows.len());
        for (r, &(l, sub)) in rows.iter().zip(&self.factor) {
            let prev = out.last().copied().unwrap_or([0.0; ROW]);
            out.push(std::array::from_fn(|j| (r[j] - sub * prev[j]) / l));
        }
        out
    }
}

/// Prior 1σ of the latency column (s·τ), s: a latency beyond a second is a different time base.
const LATENCY_PRIOR_S: f64 = 1.0;

fn fit_encoder(log: &ImuLog, cfg: &AlignConfig, h_med: f64) -> Option<EncoderFit> {
    let theta = unwrap_theta(log.theta.as_deref()?);
    let n = log.len();
    if theta.len() != n {
        return None;
    }
    let step = ((EPOCH_S / h_med).round() as usize).clamp(1, n / 8);
    let rate = |k: usize| log.dtheta[k][2] / log.dt(k);
    // θ̇ at t_k: the mean of the two interval means around it (exact for a linear rate).
    let rate_at = |k: usize| if k + 1 < n { 0.5 * (rate(k) + rate(k + 1)) } else { rate(k) };
    let earth_z_site = OMEGA_IE * cfg.site.lat.sin();
    let (mut psi, mut psi_min, mut psi_max, mut abs_psi) = (0.0, 0.0f64, 0.0f64, 0.0);
    let mut prev = None::<[f64; 5]>;
    let mut rows = Vec::with_capacity(n / step + 1);
    // A held column: the reading repeats while the table turns (above 0.5°/s).
    let (mut turning, mut fresh, mut still_run) = (0usize, 0usize, 0usize);
    // Still stretches as (end time from the log's start, samples).
    let mut stills: Vec<(f64, usize)> = Vec::new();
    // Counted only where the table turns fast (5°/s: 180" a sample at 100 Hz), so a finely
    // quantised column in a slow turn is not taken for a held one.
    let moving = 5.0 * DEG;
    for k in 1..n {
        if rate(k).abs() > moving {
            turning += 1;
            fresh += usize::from(theta[k] != theta[k - 1]);
        }
        if rate(k).abs() > 0.5 * DEG {
            still_run = 0;
        } else {
            still_run += 1;
            let end = log.t[k] - log.t_start;
            match stills.last_mut() {
                Some(last) if still_run > 1 => *last = (end, still_run),
                _ => stills.push((end, still_run)),
            }
        }
    }
    let hold = if turning > 0 && fresh > 0 { turning as f64 / fresh as f64 } else { 1.0 };
    // The last still stretch that outlasts the hold: a reading inside it is fresh.
    // Its middle: at rest on both sides, the reading there is fresh (the end itself may sit on
    // the next move's first samples).
    let last_still_s = stills
        .iter()
        .rev()
        .find(|&&(_, len)| len as f64 > 2.0 * hold)
        .map(|&(end, len)| end - 0.5 * len as f64 * h_med);
    for (k, &th) in theta.iter().enumerate() {
        psi += log.dtheta[k][2];
        abs_psi += log.dtheta[k][2].abs();
        // The table's turn: the z-gyro angle less the Earth's share (10° in an hour at 45°).
        let table = psi - earth_z_site * (log.t[k] - log.t_start);
        psi_min = psi_min.min(table);
        psi_max = psi_max.max(table);
        if k % step == 0 || k + 1 == n {
            let now = [th, rate_at(k), log.t[k], abs_psi, psi];
            if let Some(p) = prev {
                let dt = now[2] - p[2];
                rows.push([now[0] - p[0], now[1] - p[1], dt, now[3] - p[3], now[4] - p[4] - earth_z_site * dt]);
            }
            prev = Some(now);
        }
    }
    let (th_min, th_max) = theta.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    // Each increment carries two encoder readings of σ_enc each and the z gyro's ARW over it.
    let sigma_enc = match cfg.fine.encoder {
        EncoderAid::Heading { sigma } | EncoderAid::Attitude { sigma } => sigma,
        EncoderAid::Off => DEFAULT_ENCODER_SIGMA,
    };
    // A quantised column's reading error, bounded but repeating (crate::lsb), with the aid off too.
    let sigma_enc =
        crate::lsb::encoder_lsb(&theta).map_or(sigma_enc, |q| crate::lsb::quantised_encoder_sigma(sigma_enc, q));
    // Angle noise (the encoder's reading, the z gyro's angle quantisation) is white in the angle,
    // so in the increments it is MA(1): each reading enters two neighbouring rows with opposite
    // signs. The ARW is white per increment.
    let angle_var = sigma_enc.powi(2) + cfg.fine.spec.gyro_quantization.powi(2) / 12.0;
    let arw_var = |dt: f64| cfg.fine.noise.gyro_white[2].powi(2) * dt;
    // Priors of the nuisance columns: a latency within a second; a vertical share within the
    // whole Earth rate plus the z-gyro bias (the site's value is off by at most Ω·(carrier tilt),
    // but a wrong latitude must not be pulled back to the given one); the asymmetry the tuning
    // allows (0: the column is left out).
    let prior = [
        f64::INFINITY,
        LATENCY_PRIOR_S,
        OMEGA_IE + BAND * cfg.fine.sigma_gyro_bias[2],
        cfg.fine.sigma_gyro_asymmetry_z,
    ];
    // Generalised least squares: the rows whitened by that covariance (the fit's unit noise is
    // then 1, its floor), the residuals coloured back for the record steps. Treating the MA(1)
    // share as independent would give the vertical share from the increments' scatter, √N
    // times too wide (0.57° of latitude on a 480 s two-position log).
    let whitening = Whitening::new(rows.iter().map(|r| 2.0 * angle_var + arw_var(r[2])), -angle_var);
    let (fit, _) = least_squares(&whitening.apply(&rows), 1.0, &prior)?;
    let (gyro_range, encoder_range) = (psi_max - psi_min, th_max - th_min);
    let Some((s, s_sigma, _)) = fit[0] else {
        // A constant encoder column under a turning IMU: the ratio is its range over the gyro's
        // (≈ 0), not a fit. A still IMU with a still encoder is simply static: nothing to fit.
        return (gyro_range >= MIN_TURN).then_some(EncoderFit {
            ratio: encoder_range / gyro_range,
            ratio_sigma: cfg.fine.sigma_gyro_scale_z,
            latency: 0.0,
            latency_sigma: f64::INFINITY,
            earth_z: earth_z_site,
            earth_z_sigma: f64::INFINITY,
            gyro_range,
            encoder_range,
            hold_samples: 1.0,
            stale_end: 0.0,
            records_lost: 0.0,
            records_lost_max: 0.0,
            records_repeated: 0.0,
            first_step_s: f64::NAN,
            record_step_rows: 0.0,
            last_still_s,
        });
    };
    let ratio = 1.0 / s;
    // One record's read noise in the per-sample comparison, and the z gyro's per increment.
    let sample_floor = (2.0 * angle_var + arw_var(h_med)).sqrt();
    let gyro_sigma = (arw_var(h_med) + cfg.fine.spec.gyro_quantization.powi(2) / 6.0).sqrt();
    let steps = sample_steps(log, &theta, earth_z_site, sample_floor, gyro_sigma);
    let informed = |c: Fitted| c.filter(|&(_, _, gain)| gain >= INFORMATION_GAIN);
    let (earth_z, earth_z_sigma) = match informed(fit[2]) {
        Some((dc, sig, _)) => (earth_z_site + dc, sig),
        None => (earth_z_site, f64::INFINITY),
    };
    // The z-gyro scale error reads as an encoder scale error of the same size.
    let ratio_sigma = (s_sigma / (s * s)).hypot(cfg.fine.sigma_gyro_scale_z * ratio.abs());
    let rate_rms = rows.iter().map(|r| r[4].powi(2) / r[2].max(f64::MIN_POSITIVE)).sum::<f64>();
    let duration = rows.iter().map(|r| r[2]).sum::<f64>().max(f64::MIN_POSITIVE);
    let rate_rms = (rate_rms / duration).sqrt().max(f64::MIN_POSITIVE);
    let (latency, latency_sigma) = match informed(fit[1]) {
        Some((b, sig, _)) => (b / s, (sig / s.abs()).hypot(sigma_enc * ratio.abs() / rate_rms)),
        None => (0.0, f64::INFINITY),
    };
    // Stale beyond what the encoder aid allows a reading (5σ_enc): else the hold is harmless at
    // the end (the log ends at rest) and only the latency test is withheld.
    let stale_end =
        Some(rate(n - 1).abs() * (hold - 1.0).max(0.0) * h_med).filter(|&x| x > BAND * sigma_enc).unwrap_or(0.0);
    Some(EncoderFit {
        ratio,
        ratio_sigma,
        latency,
        latency_sigma,
        earth_z,
        earth_z_sigma,
        gyro_range,
        encoder_range,
        hold_samples: hold,
        stale_end,
        records_lost: steps.lost,
        records_lost_max: steps.lost_max,
        records_repeated: steps.repeated,
        first_step_s: steps.first,
        record_step_rows: steps.instants,
        last_still_s,
    })
}

/// Sums of one pass over the samples.
struct Sums {
    f_norm: f64,
    f_p: Vector3<f64>,
    /// Horizontal gyro and accelerometer increments turned back into the carrier (x, y).
    w_back: [f64; 2],
    f_back: [f64; 2],
    /// ∫(cos ψ, sin ψ) dt: the modulation residual of the horizontal axes.
    modulation: [f64; 2],
    /// Σ(cos, sin)(angle)·Δψ: the turned-back z increments, for the x/y gyros' share of the
    /// turning (misalignment to the z rate, a tilted table axis).
    z_back: [f64; 2],
    /// Σ e^{iα}·h·(Δψ, h, Δθ_x + iΔθ_y) as (re, im) pairs: the joint fit of the horizontal
    /// Earth rate, the share and the bias ([`turn_share_joint`]).
    eh_z: [f64; 2],
    eh_h: [f64; 2],
    eh_w: [f64; 2],
    /// Σ Δθ_x Δψ, Σ Δθ_y Δψ, Σ Δψ²: that share's regression.
    xz_yz_zz: [f64; 3],
    /// Σ Δθ_x h, Σ Δθ_y h, Σ Δψ h, Σ h²: its bias column (a constant x/y rate is not a share of
    /// the turning; on a turning IMU the bias would read as ε/θ̇).
    xt_yt_zt_tt: [f64; 4],
    omega_p: Vector3<f64>,
    outer: Matrix3<f64>,
    /// The first and the last stretch of the log, for the base's own net rotation.
    ends: [EndWindow; 2],
    /// Per one-second block: the x, y, z angle increments and the block's length (the
    /// gyro-units check).
    blocks: Vec<[f64; 4]>,
    psi_range: f64,
    /// Largest range of the cumulative angle of any one gyro axis, rad.
    axis_range: f64,
    time: f64,
    samples: f64,
}

/// Sums over one end of the log: the mean cumulative gyro angle and the mean specific force, in
/// the IMU axes (a still IMU) and turned back into the carrier (x, y; z as it is).
#[derive(Clone, Copy, Default)]
struct EndWindow {
    n: f64,
    time: f64,
    phi: Vector3<f64>,
    phi_back: Vector3<f64>,
    f: Vector3<f64>,
    f_back: Vector3<f64>,
    /// Σ f², Σ f_back² per axis: the scatter of the window's mean.
    f_sq: Vector3<f64>,
    f_back_sq: Vector3<f64>,
    /// Σ of the cumulative turned-back z increments Σe^{iα}Δψ (re, im): the window's mean, for
    /// the x/y share of the turning between the windows.
    z_back: [f64; 2],
    /// Σ(cos, sin)(angle)·h: the modulation residual of the window (the turned-back
    /// accelerometer bias does not cancel between the two ends of a turning log).
    modulation: [f64; 2],
    duration: f64,
}

impl EndWindow {
    fn add(&mut self, time: f64, phi: Vector3<f64>, phi_back: Vector3<f64>, f: Vector3<f64>, f_back: Vector3<f64>) {
        self.n += 1.0;
        self.time += time;
        self.phi += phi;
        self.phi_back += phi_back;
        self.f += f;
        self.f_back += f_back;
        self.f_sq += f.component_mul(&f);
        self.f_back_sq += f_back.component_mul(&f_back);
    }
}

/// Length of each end window for the net-rotation estimate: a tenth of the log, at most 60 s
/// (long enough to average the accelerometer noise to well under an arcsecond on any grade's
/// 480 s log, short enough to leave the log's middle, where a base rocks, between the two).
const END_FRACTION: f64 = 0.1;
const END_MAX_S: f64 = 60.0;

fn sums(log: &ImuLog, earth_z: f64, h_med: f64) -> Sums {
    let mut s = Sums {
        f_norm: 0.0,
        f_p: Vector3::zeros(),
        w_back: [0.0; 2],
        f_back: [0.0; 2],
        modulation: [0.0; 2],
        z_back: [0.0; 2],
        eh_z: [0.0; 2],
        eh_h: [0.0; 2],
        eh_w: [0.0; 2],
        xz_yz_zz: [0.0; 3],
        xt_yt_zt_tt: [0.0; 4],
        omega_p: Vector3::zeros(),
        outer: Matrix3::zeros(),
        ends: [EndWindow::default(); 2],
        blocks: Vec::new(),
        psi_range: 0.0,
        axis_range: 0.0,
        time: 0.0,
        samples: log.len().max(1) as f64,
    };
    let (mut psi, mut lo, mut hi) = (0.0, 0.0f64, 0.0f64);
    let (mut cum, mut cmin, mut cmax) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
    let n = log.len();
    let duration = n as f64 * h_med;
    let m = ((END_FRACTION * duration).min(END_MAX_S) / h_med).round().clamp(1.0, (n / 4).max(1) as f64) as usize;
    let mut cum_back = Vector3::zeros();
    let per = ((1.0 / h_med).round() as usize).max(1);
    let mut block = (Vector3::zeros(), 0.0);
    for k in 0..n {
        let h = log.dt(k);
        let dth = Vector3::from(log.dtheta[k]);
        let dv = Vector3::from(log.dv[k]);
        // The carrier-fixed angle at mid-interval: the z-gyro angle less its Earth share.
        let angle = psi + 0.5 * dth.z - earth_z * (s.time + 0.5 * h);
        psi += dth.z;
        // The table's turn (the Earth's share of the z gyro is no turning of the table).
        lo = lo.min(psi - earth_z * (s.time + h));
        hi = hi.max(psi - earth_z * (s.time + h));
        let (sn, cs) = angle.sin_cos();
        s.w_back[0] += cs * dth.x - sn * dth.y;
        s.w_back[1] += sn * dth.x + cs * dth.y;
        s.z_back[0] += cs * dth.z;
        s.z_back[1] += sn * dth.z;
        s.eh_z[0] += cs * h * dth.z;
        s.eh_z[1] += sn * h * dth.z;
        s.eh_h[0] += cs * h * h;
        s.eh_h[1] += sn * h * h;
        s.eh_w[0] += h * (cs * dth.x - sn * dth.y);
        s.eh_w[1] += h * (sn * dth.x + cs * dth.y);
        s.xz_yz_zz[0] += dth.x * dth.z;
        s.xz_yz_zz[1] += dth.y * dth.z;
        s.xz_yz_zz[2] += dth.z * dth.z;
        s.xt_yt_zt_tt[0] += dth.x * h;
        s.xt_yt_zt_tt[1] += dth.y * h;
        s.xt_yt_zt_tt[2] += dth.z * h;
        s.xt_yt_zt_tt[3] += h * h;
        s.f_back[0] += cs * dv.x - sn * dv.y;
        s.f_back[1] += sn * dv.x + cs * dv.y;
        s.modulation[0] += cs * h;
        s.modulation[1] += sn * h;
        s.f_norm += dv.norm();
        s.f_p += dv;
        s.omega_p += dth;
        cum += dth;
        cmin = cmin.inf(&cum);
        cmax = cmax.sup(&cum);
        s.outer += dth * dth.transpose();
        s.time += h;
        cum_back += Vector3::new(cs * dth.x - sn * dth.y, sn * dth.x + cs * dth.y, dth.z);
        block.0 += dth;
        block.1 += h;
        if (k + 1) % per == 0 {
            let (b, bh) = block;
            s.blocks.push([b.x, b.y, b.z, bh]);
            block = (Vector3::zeros(), 0.0);
        }
        let end = if k < m {
            Some(0)
        } else if k >= n - m {
            Some(1)
        } else {
            None
        };
        if let Some(e) = end {
            let w = &mut s.ends[e];
            let f = dv / h;
            let f_back = Vector3::new(cs * f.x - sn * f.y, sn * f.x + cs * f.y, f.z);
            w.add(s.time, cum, cum_back, f, f_back);
            w.z_back[0] += s.z_back[0];
            w.z_back[1] += s.z_back[1];
            w.modulation[0] += cs * h;
            w.modulation[1] += sn * h;
            w.duration += h;
        }
    }
    s.psi_range = hi - lo;
    s.axis_range = (cmax - cmin).max();
    s
}

/// The x/y gyros' share of the turning rate, from Δθ_xy = M·Δψ + b·h (b: their bias).
struct TurnShare {
    x: f64,
    y: f64,
    /// The share's σ per unit of per-sample x/y noise angle (rad per rad), i.e. √(G⁻¹)_ψψ of
    /// the 2×2 normal matrix G; multiplied by the per-sample noise (ARW·√h) it is the 1σ.
    sigma: f64,
    /// |Σ e^{iψ}(Δψ − r̄h)|/Σ(Δψ − r̄h)², s/rad: times Ω·h the bound of the Earth rate's leak.
    earth_weight: f64,
}

fn turn_share(s: &Sums) -> TurnShare {
    let [xz, yz, zz] = s.xz_yz_zz;
    let [xt, yt, zt, tt] = s.xt_yt_zt_tt;
    // Normal equations of [Δψ, h]: the share is the Δψ coefficient once the bias is fitted.
    let det = zz * tt - zt * zt;
    if det.is_nan() || det <= 1e-12 * zz * tt {
        // A constant turning rate: the share cannot be told from a bias.
        return TurnShare { x: 0.0, y: 0.0, sigma: f64::INFINITY, earth_weight: f64::INFINITY };
    }
    // |Σ e^{iψ}(Δψ − r̄h)| / Σ(Δψ − r̄h)², with Σ e^{iψ}h = modulation (h ≈ constant).
    let r_bar = zt / tt;
    let weight = (s.z_back[0] - r_bar * s.modulation[0]).hypot(s.z_back[1] - r_bar * s.modulation[1]) * tt / det;
    TurnShare {
        x: (xz * tt - xt * zt) / det,
        y: (yz * tt - yt * zt) / det,
        sigma: (tt / det).sqrt(),
        earth_weight: weight,
    }
}

/// The x/y gyros' share of the turning fitted jointly with the horizontal Earth rate that turns
/// through them and their bias: Δθ_x + iΔθ_y = e^{−iα}·W·h + m·Δψ + β·h (α the carrier-fixed
/// angle, W the Earth rate in the carrier frame). Fitted alone, the share takes the Earth rate's
/// leak (up to 2|W|h/ΣΔψ² over a 180° move, the bound the latitude σ carried before); jointly,
/// its σ is the noise's only. Returns the share m as (x, y) and its σ per unit of per-sample
/// noise angle ((G⁻¹)_mm of the complex normal matrix), None when the columns are degenerate
/// (a constant rate, or a still IMU).
fn turn_share_joint(s: &Sums) -> Option<(f64, f64, f64)> {
    use nalgebra::{Complex, Matrix3 as M3, Vector3 as V3};
    let c = |p: [f64; 2]| Complex::new(p[0], p[1]);
    let re = |x: f64| Complex::new(x, 0.0);
    let [xz, yz, zz] = s.xz_yz_zz;
    let [xt, yt, zt, tt] = s.xt_yt_zt_tt;
    // Columns: e^{−iα}h, Δψ, h. G_jl = Σ conj(c_j)·c_l, r_j = Σ conj(c_j)·z.
    let (ez, eh) = (c(s.eh_z), c(s.eh_h));
    let g = M3::new(re(tt), ez, eh, ez.conj(), re(zz), re(zt), eh.conj(), re(zt), re(tt));
    let r = V3::new(c(s.eh_w), Complex::new(xz, yz), Complex::new(xt, yt));
    let inv = g.try_inverse()?;
    let x = inv * r;
    let var = inv[(1, 1)].re;
    // A nearly collinear G (a constant rate, Δψ ∝ h, whose share rests on the spin-up alone)
    // leaves the share to the bound: its variance inflation (G⁻¹)_mm·ΣΔψ² at most 10.
    if !(var.is_finite() && var > 0.0) || var * zz > 10.0 {
        return None;
    }
    Some((x[1].re, x[1].im, var.sqrt()))
}

/// The mean Earth rate with the base's own net rotation removed, and the 1σ of that removal,
/// rad/s. A base that rocks (a vehicle on its suspension) turns the gyros' sum by its net
/// rotation ρ over the log, which reads as a rate ρ/T; the accelerometers see ρ's level part as
/// the tilt change δf = −ρ × f̄, so ρ⊥ = −f̄ × δf/|f̄|². Between the mean instants of the two end
/// windows, w = (Φ̄_end − Φ̄_start − ρ⊥)/(t̄_end − t̄_start), Φ̄ the windows' mean cumulative
/// gyro angle: exact for any motion in between, since both sides are the same windows' means.
/// Still: Φ in the IMU axes (all three components); turning: the turned-back x, y. The σ is
/// the windows' accelerometer scatter (never below the tuning's VRW) and, turning, the
/// accelerometer bias left by each window's modulation residual, over the windows' spacing.
/// The rotation about the vertical is invisible to the accelerometers and stays in w.
fn net_rotation_removed(s: &Sums, fine: &FineConfig, f_mean: Vector3<f64>, still: bool) -> Option<(Vector3<f64>, f64)> {
    let [a, b] = &s.ends;
    let span = b.time / b.n.max(1.0) - a.time / a.n.max(1.0);
    let g2 = f_mean.norm_squared();
    if a.n < 2.0 || b.n < 2.0 || span.is_nan() || span <= 0.0 || g2.is_nan() || g2 <= 0.0 {
        return None;
    }
    let vrw = fine.noise.accel_white.iter().fold(0.0f64, |m, &x| m.max(x));
    let mean = |w: &EndWindow| if still { (w.phi / w.n, w.f / w.n) } else { (w.phi_back / w.n, w.f_back / w.n) };
    // Variance of a window's mean specific force (summed over the axes), m²/s⁴.
    let mean_var = |w: &EndWindow| {
        let (sum, sq) = if still { (w.f, w.f_sq) } else { (w.f_back, w.f_back_sq) };
        let scatter = (sq - sum.component_mul(&sum) / w.n).sum().max(0.0) / (w.n * w.n);
        scatter.max(3.0 * vrw * vrw / w.duration.max(f64::MIN_POSITIVE))
    };
    let ((phi_a, f_a), (phi_b, f_b)) = (mean(a), mean(b));
    let rho = -f_mean.cross(&(f_b - f_a)) / g2;
    let mut w = (phi_b - phi_a - rho) / span;
    if !still {
        w.z = 0.0;
    }
    let bias = if still {
        0.0
    } else {
        let res = |w: &EndWindow| w.modulation[0].hypot(w.modulation[1]) / w.duration.max(f64::MIN_POSITIVE);
        fine.sigma_accel_bias[0].max(fine.sigma_accel_bias[1]) * res(a).hypot(res(b))
    };
    let sigma_f = (mean_var(a) + mean_var(b)).sqrt().hypot(bias);
    Some((w, sigma_f / g2.sqrt() / span))
}

/// The latitude self-check's numbers: estimate and σ (rad), z-score against the site.
struct Latitude {
    estimate: f64,
    sigma: f64,
    z: f64,
    /// With the x/y of one triad negated: the latitude estimate and the largest |z|.
    flipped: Option<(f64, f64)>,
}

fn latitude(cfg: &AlignConfig, s: &Sums, vertical: Option<(f64, f64)>, still: bool) -> Option<Latitude> {
    let t = s.time;
    let site: &Site = &cfg.site;
    let lat = site.lat;
    // Turning: the x/y gyros read M·Δψ besides the Earth rate (M: their misalignment to the z
    // rate, or a table axis tilted in the IMU). M comes from the regression of x/y on z and its
    // turned-back sum is removed from w. The Earth share rotates, so it correlates with Δψ by
    // at most 2|w|h (|Σ e^{iθ} Δθ| ≤ 2 over any path): M is known to 2|w|h/ΣΔψ², and w to that
    // times |Σ e^{i·angle} Δψ|/T.
    let mut correction_sigma = 0.0;
    let mut misalignment_known = false;
    let fine = &cfg.fine;
    let (w, f, rotation_sigma): (Vector3<f64>, Vector3<f64>, f64) = if still {
        let f = s.f_p / t;
        let (w, sig) = net_rotation_removed(s, fine, f, true).unwrap_or((s.omega_p / t, 0.0));
        (w, f, sig)
    } else {
        let zz = s.xz_yz_zz[2].max(f64::MIN_POSITIVE);
        // The share's turned-back sum over what w is measured on: between the end windows'
        // mean instants when w comes from them (scaled to the log's length t, as w's sum).
        let [a, b] = &s.ends;
        let span = b.time / b.n.max(1.0) - a.time / a.n.max(1.0);
        let between = |j: usize| (b.z_back[j] / b.n.max(1.0) - a.z_back[j] / a.n.max(1.0)) * t / span;
        let windows = a.n >= 2.0 && b.n >= 2.0 && span > 0.0;
        let joint = turn_share_joint(s);
        // Without the joint fit (a constant rate: the raw share takes the bias as ε/θ̇) the
        // whole log's sum and the bound 2M/T stay, as they were measured on clean logs.
        let (c, sn) = if windows && joint.is_some() { (between(0), between(1)) } else { (s.z_back[0], s.z_back[1]) };
        let (mx, my) = match joint {
            Some((mx, my, sigma)) => {
                // The share's own noise (ARW and quantisation per sample) through the turned-back
                // Δψ sum; the specified misalignment is then estimated, not bounded.
                let arw = fine.noise.gyro_white[0].max(fine.noise.gyro_white[1]);
                let h = t / s.samples;
                let per_sample = (arw * h.sqrt()).hypot(fine.spec.gyro_quantization / 6f64.sqrt());
                correction_sigma = c.hypot(sn) * sigma * per_sample / t;
                misalignment_known = true;
                (mx, my)
            }
            None => {
                let w_raw = s.w_back[0].hypot(s.w_back[1]) / t;
                correction_sigma = c.hypot(sn) * 2.0 * w_raw * (t / s.samples) / zz / t;
                (s.xz_yz_zz[0] / zz, s.xz_yz_zz[1] / zz)
            }
        };
        let f = Vector3::new(s.f_back[0] / t, s.f_back[1] / t, s.f_p.z / t);
        let whole = Vector3::new(s.w_back[0] / t, s.w_back[1] / t, 0.0);
        let (w_gyro, sig) = net_rotation_removed(s, fine, f, false).unwrap_or((whole, 0.0));
        let wx = w_gyro.x - (c * mx - sn * my) / t;
        let wy = w_gyro.y - (sn * mx + c * my) / t;
        (Vector3::new(wx, wy, 0.0), f, sig)
    };
    let u = f.try_normalize(1e-9)?;
    let arw = fine.noise.gyro_white;
    let bias = fine.sigma_gyro_bias;
    let residual = if still { 1.0 } else { s.modulation[0].hypot(s.modulation[1]) / t };
    let horizontal_bias = bias[0].max(bias[1]) * residual;
    let misalignment = if still || misalignment_known { 0.0 } else { 2.0 * fine.sigma_axis_misalignment / t };
    let sigma_h = (arw[0].max(arw[1]).powi(2) / t
        + horizontal_bias.powi(2)
        + misalignment.powi(2)
        + correction_sigma.powi(2)
        + rotation_sigma.powi(2))
    .sqrt();
    let vertical = if still { Some((w.z, (arw[2].powi(2) / t).sqrt())) } else { vertical };
    let vertical = vertical.filter(|&(_, sig)| sig.is_finite());
    // The magnitude test |ω×u| = Ω cos L. Without a measured vertical share, ω takes the one
    // the site predicts (from ω·u = Ω sin L); on a level carrier |ω×u| does not depend on it.
    let c = match vertical {
        Some((c, _)) => c,
        None if u.z.abs() > 1e-3 => (OMEGA_IE * lat.sin() - (w.x * u.x + w.y * u.y)) / u.z,
        None => 0.0,
    };
    let omega = Vector3::new(w.x, w.y, c);
    let h = omega.cross(&u).norm();
    let magnitude = (h / OMEGA_IE).min(1.0).acos();
    let slope = OMEGA_IE * magnitude.sin().max(lat.sin().abs());
    let sigma_mag = sigma_h / slope.max(f64::MIN_POSITIVE);
    let z_mag = (h - OMEGA_IE * lat.cos()) / sigma_h.hypot(OMEGA_IE * lat.sin().abs() * LAT_FLOOR);
    let Some((_, c_sigma)) = vertical else {
        // The x/y flip of one triad (see below), with the vertical share the site predicts.
        let c_f = if u.z.abs() > 1e-3 { (OMEGA_IE * lat.sin() + (w.x * u.x + w.y * u.y)) / u.z } else { 0.0 };
        let h_f = Vector3::new(-w.x, -w.y, c_f).cross(&u).norm();
        let z_f = (h_f - OMEGA_IE * lat.cos()) / sigma_h.hypot(OMEGA_IE * lat.sin().abs() * LAT_FLOOR);
        let lat_f = (h_f / OMEGA_IE).min(1.0).acos().copysign(lat);
        return Some(Latitude {
            estimate: magnitude.copysign(lat),
            sigma: sigma_mag,
            z: z_mag,
            flipped: Some((lat_f, z_f.abs())),
        });
    };
    // With the vertical share: L̂ = atan2(ω·u, |ω×u|) tests the sign as well.
    let v = omega.dot(&u);
    let sigma_v = c_sigma.hypot(bias[2]);
    let full = v.atan2(h);
    let sigma_full = (h * sigma_v).hypot(v * sigma_h) / (h * h + v * v).max(f64::MIN_POSITIVE);
    let z_full = (full - lat) / sigma_full.hypot(LAT_FLOOR);
    // Report the sharper of the two estimates (the magnitude one carries the sign of ω·u when
    // that sign is clear, else the site's).
    let sign = if v.abs() > 3.0 * sigma_v { v } else { lat };
    let (estimate, sigma) =
        if sigma_mag < sigma_full { (magnitude.copysign(sign), sigma_mag) } else { (full, sigma_full) };
    let z = if z_full.abs() > z_mag.abs() { z_full } else { z_mag };
    // The gyro and accelerometer triads disagreeing on x/y (one of them negated, a rotation by
    // 180° about z): the turned-back horizontal rate changes sign against the accelerometers'
    // up, which on a tilted carrier moves ω·u by 2·w_h·u_h. The same test with w_h negated says
    // whether that hypothesis explains the data (nothing to say on a level carrier, or one
    // tilted east-west of the Earth rate: there the flip changes neither ω·u nor |ω×u|).
    let flipped = Vector3::new(-w.x, -w.y, c);
    let (h_f, v_f) = (flipped.cross(&u).norm(), flipped.dot(&u));
    let full_f = v_f.atan2(h_f);
    let z_flipped = ((full_f - lat) / sigma_full.hypot(LAT_FLOOR))
        .abs()
        .max(((h_f - OMEGA_IE * lat.cos()) / sigma_h.hypot(OMEGA_IE * lat.sin().abs() * LAT_FLOOR)).abs());
    Some(Latitude { estimate, sigma, z, flipped: Some((full_f, z_flipped)) })
}

/// The gyros' rate against the Earth rate, for gyro units (deg read as rad: 57.3×). On a still
/// table the one-second blocks read the Earth rate plus the bias and the noise; on a turning
/// one the x/y gyros, less their share of the turning, read the horizontal Earth rate (≤ Ω)
/// plus the same. Tenfold that bound (no grade's bias does it) is a units mistake. Returns the
/// measured rate over Ω and whether it is one.
fn gyro_rate_ratio(s: &Sums, cfg: &AlignConfig, still: bool, table_still: bool, h_med: f64) -> Option<(f64, bool)> {
    let fine = &cfg.fine;
    let bias = fine.sigma_gyro_bias.iter().map(|b| b * b).sum::<f64>().sqrt();
    let arw = fine.noise.gyro_white.iter().fold(0.0f64, |m, &x| m.max(x));
    let t = s.time.max(f64::MIN_POSITIVE);
    if still {
        // Below a tenth of the Earth rate (radians declared as degrees): the mean rate over
        // the log, beyond the bias band.
        let r = (s.omega_p / t).norm() / OMEGA_IE;
        if r < 0.1 && (1.0 - r) > (BAND * bias + BAND * arw / t.sqrt()) / OMEGA_IE {
            return Some((r, true));
        }
    }
    if s.blocks.len() < 5 {
        return None;
    }
    let median = |mut v: Vec<f64>| {
        let mid = v.len() / 2;
        *v.select_nth_unstable_by(mid, f64::total_cmp).1
    };
    let rate = if table_still {
        // Most one-second blocks of a still table: the whole Earth rate plus the bias.
        median(s.blocks.iter().map(|b| Vector3::new(b[0], b[1], b[2]).norm() / b[3]).collect())
    } else {
        // The x/y gyros less their share of the turning (the raw regression on Δψ, which takes
        // a misalignment and, for a constant rate, the bias): the rotating horizontal Earth rate
        // is what is left, at most Ω plus the bias.
        let zz = s.xz_yz_zz[2].max(f64::MIN_POSITIVE);
        let (mx, my) = (s.xz_yz_zz[0] / zz, s.xz_yz_zz[1] / zz);
        median(s.blocks.iter().map(|b| (b[0] - mx * b[2]).hypot(b[1] - my * b[2]) / b[3]).collect())
    };
    // A block's noise: the ARW over one second (a MEMS's 0.15 °/√h is 0.6 Ω).
    let expected = OMEGA_IE + BAND * bias + BAND * arw / h_med.max(1.0).sqrt();
    Some((rate / OMEGA_IE, rate > 10.0 * expected))
}

/// The checks before alignment: findings (empty on a clean log) and their statistics.
pub fn before_alignment(log: &ImuLog, cfg: &AlignConfig) -> (Vec<Finding>, Diagnostics) {
    let mut findings = Vec::new();
    let mut diag = Diagnostics::new();
    let n = log.len();
    if n < 10 || log.dtheta.len() != n || log.dv.len() != n {
        return (findings, diag);
    }
    let h_med = median_dt(log);
    let rate_hz = 1.0 / h_med;
    diag.push(("imu_rate_hz", rate_hz));
    if !(IMU_RATE_HZ.0..=IMU_RATE_HZ.1).contains(&rate_hz) {
        findings.push(Finding::new("time_base", vec![("imu_rate_hz", rate_hz)]));
    }
    let fit = fit_encoder(log, cfg, h_med);
    // Turning the horizontal axes back needs the vertical share; the site's value serves
    // before the encoder's is known (its error turns w by less than a degree over the log).
    let earth_z_site = OMEGA_IE * cfg.site.lat.sin();
    let s =
        sums(log, fit.map_or(earth_z_site, |f| if f.gyro_range >= MIN_TURN { f.earth_z } else { earth_z_site }), h_med);
    let t = s.time;
    let still = s.psi_range < MIN_TURN;
    diag.push(("turned_rad", s.psi_range));
    // Gyro units: when the gyros read tens of Earth rates, the findings that would follow (an
    // encoder ratio of 1/57.3, a latitude of nonsense, the Earth rate's turn read as a turning
    // axis off z or as an x/y share of it) are consequences, not causes.
    // For units the IMU is still also when its encoder stands still or its z rate stays below
    // a turntable's slowest (0.5°/s): a still IMU's Earth share read 57 times too large turns ψ
    // by 80° in 8 min, which the turning test would take for a table's motion.
    let median_z = {
        let mut z: Vec<f64> = s.blocks.iter().map(|b| b[2].abs() / b[3]).collect();
        let mid = z.len() / 2;
        if z.is_empty() {
            0.0
        } else {
            *z.select_nth_unstable_by(mid, f64::total_cmp).1
        }
    };
    let table_still = still || median_z < 0.5 * DEG;
    // Only for an IMU whose axes are right: gravity along +z and, turning, the turning about z
    // (a table turning about x reads its whole rate on the x/y gyros).
    let up_ok = {
        let f = s.f_p / t;
        (f.z / f.norm().max(f64::MIN_POSITIVE)).clamp(-1.0, 1.0).acos() <= MAX_AXIS_TILT
    };
    let eig = SymmetricEigen::new(s.outer);
    let axis = eig.eigenvectors.column(eig.eigenvalues.imax()).into_owned();
    let turn_ok = table_still || axis[2].abs().clamp(0.0, 1.0).acos() <= MAX_AXIS_TILT;
    let gyro_units = match gyro_rate_ratio(&s, cfg, still, table_still, h_med) {
        Some((r, true)) if up_ok && turn_ok => {
            findings
                .push(Finding::new("gyro_units", vec![("earth_rate_ratio", r), ("still", f64::from(u8::from(still)))]));
            true
        }
        Some((r, _)) => {
            diag.push(("gyro_earth_rate_ratio", r));
            false
        }
        None => false,
    };

    if !still && !gyro_units {
        // The x/y gyros' share of the turning rate: a misalignment of the gyros to z, or the
        // IMU tilted on its table (its z axis off the rotation axis). A tilt leaves the IMU
        // attitude right but the carrier attitude through Rz(θ) off by up to the tilt, which
        // neither the heading-constancy measurement (second order in the tilt) nor the
        // accelerometers (the tilt is real) can see. Beyond three times the specification's
        // misalignment plus a floor (noise and the Earth rate's leak into the regression, well
        // under 1" for a turning log), the share is reported as a tilt.
        let share = turn_share(&s);
        diag.push(("xy_gyro_turn_share_x_rad", share.x));
        diag.push(("xy_gyro_turn_share_y_rad", share.y));
        let m = &cfg.fine.spec.gyro_misalignment;
        let expected = m[1].hypot(m[3]);
        let size = share.x.hypot(share.y);
        // The horizontal Earth rate the x/y gyros see turns with the table, so it leaks into
        // the regression as Ω_h·h·Σ e^{i(ψ+ψ0)}(Δψ − r̄h)/Σ(Δψ − r̄h)² (r̄ = ΣΔψh/Σh², the part the
        // bias column takes); with the unknown heading ψ0 its size is at most that modulus with
        // Ω (24" for one 180° move, near 0 for whole periods; large for a constant rate, whose
        // share rests on the spin-up alone).
        let leak = OMEGA_IE * h_med * share.earth_weight;
        diag.push(("xy_gyro_turn_share_leak_rad", leak));
        // The share's own noise: the x/y gyros' ARW (and their bias instability over the log)
        // over the turning that the bias column leaves (a constant rate tells nothing).
        // Per sample: the ARW over h and the angle quantisation (Q/√6 for the difference of two
        // roundings; at 1 kHz an RLG's 2" pulse is a hundred times its ARW).
        let arw = cfg.fine.noise.gyro_white[0].max(cfg.fine.noise.gyro_white[1]);
        let per_sample = (arw * h_med.sqrt()).hypot(cfg.fine.spec.gyro_quantization / 6f64.sqrt());
        let noise = per_sample * share.sigma;
        diag.push(("xy_gyro_turn_share_sigma_rad", noise));
        if size > 3.0 * expected + leak + AXIS_TILT_FLOOR + BAND * noise {
            findings.push(Finding::new(
                "axis_tilt",
                vec![("tilt_rad", size), ("spec_misalignment_rad", expected), ("earth_leak_rad", leak)],
            ));
        }
    }

    // Gravity: mean |f| against normal gravity.
    let g_mean = s.f_norm / t;
    let g_site = cfg.site.gravity();
    let g_sigma = cfg.fine.sigma_accel_bias[2].hypot(GRAVITY_FLOOR);
    diag.push(("gravity_mps2", g_mean));
    diag.push(("gravity_expected_mps2", g_site));
    if (g_mean - g_site).abs() > BAND * g_sigma {
        findings.push(Finding::new(
            "gravity_magnitude",
            vec![("gravity_mps2", g_mean), ("expected_mps2", g_site), ("sigma_mps2", g_sigma)],
        ));
    }

    // Up axis: mean f along +z; the turning about ±z.
    let f_mean = s.f_p / t;
    let up_tilt = (f_mean.z / f_mean.norm().max(f64::MIN_POSITIVE)).clamp(-1.0, 1.0).acos();
    diag.push(("up_tilt_rad", up_tilt));
    // The principal axis means something only when some axis turned by more than the Earth
    // rate alone turns any axis over the log (Ω·T: 10° in 40 min, where a still IMU's principal
    // axis is the Earth's, 90° − L from up). The up axis itself is gravity's (up_tilt).
    let earth_turn = OMEGA_IE * t;
    let turned = s.axis_range >= MIN_TURN + earth_turn && !gyro_units;
    let turn_tilt = if turned { axis[2].abs().clamp(0.0, 1.0).acos() } else { 0.0 };
    diag.push(("turn_axis_tilt_rad", turn_tilt));
    let axis_bad = up_tilt > MAX_AXIS_TILT || turn_tilt > MAX_AXIS_TILT;
    if axis_bad {
        findings.push(Finding::new("axis_not_up", vec![("up_tilt_rad", up_tilt), ("turn_axis_tilt_rad", turn_tilt)]));
    }

    // Encoder: sense, units, scale, latency.
    let mut vertical = None;
    if let Some(e) = fit {
        diag.push(("encoder_range_rad", e.encoder_range));
        if e.gyro_range < MIN_TURN && e.encoder_range >= MIN_TURN && !axis_bad {
            findings.push(Finding::new(
                "not_turning",
                vec![("gyro_range_rad", e.gyro_range), ("encoder_range_rad", e.encoder_range)],
            ));
        } else if e.gyro_range >= MIN_TURN && !axis_bad && !gyro_units {
            encoder_findings(&e, &mut findings, &mut diag);
            vertical = Some((e.earth_z, e.earth_z_sigma));
        }
    }

    // Latitude (meaningless when the axes or the gyro units are wrong: that finding names it;
    // after lost records the fit's vertical share carries the missing turn, so a latitude
    // finding would be their symptom: the statistics are still reported).
    let records = findings.iter().any(|f| f.code == "records_lost");
    if !axis_bad && !gyro_units {
        if let Some(l) = latitude(cfg, &s, vertical, still) {
            diag.push(("lat_estimate_rad", l.estimate));
            diag.push(("lat_sigma_rad", l.sigma));
            if let Some((lat_f, z_f)) = l.flipped {
                diag.push(("lat_xy_flipped_rad", lat_f));
                diag.push(("lat_xy_flipped_z", z_f));
            }
            let values =
                vec![("lat_estimate_rad", l.estimate), ("lat_sigma_rad", l.sigma), ("lat_given_rad", cfg.site.lat)];
            match l.flipped {
                // The flip explains what the given latitude does not (within 3σ): the triads
                // disagree on their x/y axes, the cause a heading 180° off would have.
                _ if records => {}
                Some((lat_f, z_f)) if l.z.abs() > BAND && z_f < 3.0 => {
                    let mut v = values;
                    v.push(("lat_flipped_rad", lat_f));
                    findings.push(Finding::new("imu_axes_mismatch", v));
                }
                _ if l.z.abs() > BAND => findings.push(Finding::new("latitude_mismatch", values)),
                _ => {}
            }
        }
    }
    // JSON has no infinities: a statistic that could not be formed (a latency the scheme cannot
    // show) is left out rather than reported as ∞.
    diag.retain(|(_, v)| v.is_finite());
    for f in &mut findings {
        f.values.retain(|(_, v)| v.is_finite());
    }
    (findings, diag)
}

fn encoder_findings(e: &EncoderFit, findings: &mut Vec<Finding>, diag: &mut Diagnostics) {
    diag.push(("encoder_ratio", e.ratio));
    diag.push(("encoder_ratio_sigma", e.ratio_sigma));
    diag.push(("encoder_latency_s", e.latency));
    diag.push(("encoder_latency_sigma_s", e.latency_sigma));
    diag.push(("encoder_earth_z_radps", e.earth_z));
    diag.push(("encoder_earth_z_sigma_radps", e.earth_z_sigma));
    let ratio = ("ratio", e.ratio);
    let ratio_sigma = ("ratio_sigma", e.ratio_sigma);
    let mag = e.ratio.abs();
    // The fit says something about the ratio only when its σ is well below its size and
    // below 1: a degenerate fit (−1.5e6 ± 8.7e11) has no sense, units or scale to report.
    if e.ratio_sigma.is_nan() || e.ratio_sigma * BAND >= mag.max(1.0) {
        return;
    }
    let units = [1.0 / DEG, DEG].iter().any(|u| (mag / u - 1.0).abs() < UNITS_TOL);
    if e.ratio < 0.0 {
        findings.push(Finding::new("encoder_sense", vec![ratio, ratio_sigma]));
    }
    // Lost or repeated records: the encoder scale and latency findings would be their symptom
    // (each record steps ψ − θ by a sample's turn, which the fit's ratio partly takes).
    // A held column steps by whole samples' turns at every new reading: its own finding below.
    let records = e.records_lost + e.records_repeated > 0.0 && e.hold_samples < 2.0;
    if units {
        findings.push(Finding::new("encoder_units", vec![ratio, ratio_sigma]));
    } else if (mag - 1.0).abs() > BAND * e.ratio_sigma && !records {
        findings.push(Finding::new("encoder_scale", vec![ratio, ratio_sigma]));
    }
    if records {
        let mut v = vec![
            ("lost", e.records_lost),
            ("repeated", e.records_repeated),
            ("first_s", e.first_step_s),
            ("instants", e.record_step_rows),
        ];
        // Not exact (a gap over a ramp's start or end): the range physics allows; from rest,
        // only its low end.
        if e.records_lost_max.is_infinite() {
            v.push(("lost_unbounded", 1.0));
        } else if e.records_lost_max > e.records_lost {
            v.push(("lost_max", e.records_lost_max));
        }
        findings.push(Finding::new("records_lost", v));
        return;
    }
    // A column held for several samples lags by half its hold on average: no latency a shift
    // can undo (shifting a staircase leaves a staircase), and the carrier heading takes the
    // last reading, stale by up to θ̇·hold. Named as what it is, with the end of the last
    // still stretch, where the reading is fresh.
    if e.hold_samples >= 2.0 {
        if e.stale_end <= 0.0 {
            return;
        }
        let mut v = vec![("hold_samples", e.hold_samples), ("stale_end_rad", e.stale_end)];
        if let Some(t) = e.last_still_s {
            v.push(("last_still_s", t));
        }
        findings.push(Finding::new("encoder_held", v));
        return;
    }
    if e.latency_sigma.is_finite() && e.latency.abs() > BAND * e.latency_sigma {
        findings.push(Finding::new(
            "encoder_latency",
            vec![("latency_s", e.latency), ("latency_sigma_s", e.latency_sigma)],
        ));
    }
}

/// After the fine filter: gyro and accelerometer biases beyond 5σ of their prior. Without its
/// own state, the z-gyro scale error reads as a vertical bias δK_z·⟨ω_z⟩ and the asymmetry as
/// δK_a·⟨|ω_z|⟩; their priors widen the vertical gyro's band accordingly.
pub fn after_fine(log: &ImuLog, estimates: &[Estimate], cfg: &AlignConfig) -> Vec<Finding> {
    use crate::kalman::Block;
    if log.is_empty() {
        return Vec::new();
    }
    let duration = (log.t.last().copied().unwrap_or(log.t_start) - log.t_start).max(f64::MIN_POSITIVE);
    let (net, abs) = log.dtheta.iter().fold((0.0, 0.0), |(a, b), d| (a + d[2], b + d[2].abs()));
    let has = |b: Block| cfg.fine.optional.contains(&b);
    let scale = if has(Block::GyroScaleZ) { 0.0 } else { cfg.fine.sigma_gyro_scale_z * net.abs() / duration };
    let asym = if has(Block::GyroAsymmetryZ) { 0.0 } else { cfg.fine.sigma_gyro_asymmetry_z * abs / duration };
    let mut gyro = cfg.fine.sigma_gyro_bias;
    gyro[2] = gyro[2].hypot(scale).hypot(asym);
    let mut out = Vec::new();
    for e in estimates {
        let (prior, value, sigma) = match e.name {
            "gyro_bias" => (gyro, "gyro_bias_radps", "prior_sigma_radps"),
            "accel_bias" => (cfg.fine.sigma_accel_bias, "accel_bias_mps2", "prior_sigma_mps2"),
            _ => continue,
        };
        for (axis, (&v, &p)) in e.value.iter().zip(prior.iter()).enumerate() {
            if p > 0.0 && v.abs() > BAND * p {
                out.push(Finding::new("bias_outside_prior", vec![("axis", axis as f64), (value, v), (sigma, p)]));
            }
        }
    }
    out
}

/// Gate of the bias-stationarity test, in σ of the halves' heading difference: 3.5σ is a false
/// alarm in 2,100 on clean data with an honest σ, and still one in 280 if the noise-only σ were
/// 20 % low (the static Monte Carlo's heading RMS/σ reaches 1.2).
pub const STATIONARITY_GATE: f64 = 3.5;

/// The log from sample `a` to `b` (exclusive), its first interval kept.
fn sub_log(log: &ImuLog, a: usize, b: usize) -> ImuLog {
    ImuLog {
        t: log.t[a..b].to_vec(),
        dtheta: log.dtheta[a..b].to_vec(),
        dv: log.dv[a..b].to_vec(),
        theta: log.theta.as_ref().map(|th| th[a..b].to_vec()),
        t_start: if a == 0 { log.t_start } else { log.t[a - 1] },
    }
}

/// Bias stationarity of a static log, first half: the two halves to align apart, each with the
/// biases known at the whole log's start, and the configuration to align each with.
///
/// On a still IMU the heading is bias-limited: a constant east gyro bias b_E turns it by
/// b_E/(Ω cos L), an accelerometer bias by tan L·∇_E/g, in both halves alike. Each half is
/// aligned by the filter stage alone
/// ([`crate::align::run_filter`], run by [`crate::pipeline`]) with the bias priors set to what may change
/// since the log's start (the tuning's bias random walk over that time; 0 for the first half),
/// so each half's heading carries the common bias and a σ of its own noise only. The halves'
/// data are disjoint, so under a constant bias d = h₁ − h₂ has σ_d² = σ₁² + σ₂²: the bias
/// cancels and the test has the noise's power, not the bias prior's. A warm-up or drift the
/// tuning does not model changes the mean east bias between the halves by Δb = −d·Ω cos L
/// (first half less second, reported: a still IMU's heading error is −b_E/(Ω cos L)). The halves
/// run the 12-state model with only the terms that change with time: a still IMU's constant
/// rates make the scale factors, asymmetries and misalignments act on both halves alike, so they
/// cancel in d. A specified warm-up or drift that is considered (not estimated) acts on both
/// halves through one amplitude, so it is left out of the halves and its share of d, the
/// difference of the profile's means over the halves, is added to σ_d by
/// [`stationarity_verdict`] (as σ₁ and σ₂ it counted twice what cancels: the default tuning's
/// 0.005 °/h ramp made σ_d of a still 1,800 s FOG log 138″ against 57″).
///
/// Runs only on a still IMU (a turning one estimates its x/y biases, and its heading is not
/// bias-limited) with halves at least twice the coarse window: None when the log is too short.
/// [`stationarity_verdict`] judges the halves' headings.
pub fn stationarity_halves(log: &ImuLog, cfg: &AlignConfig) -> Option<[Half; 2]> {
    let n = log.len();
    let t0 = log.t_start;
    let duration = log.t.last()? - t0;
    if n < 40 || duration < 4.0 * cfg.coarse.duration {
        return None;
    }
    let mid = log.t.partition_point(|&t| t - t0 < 0.5 * duration);
    let half = |a: usize, b: usize| {
        let since = if a == 0 { 0.0 } else { log.t[a - 1] - t0 };
        let mut sub = cfg.clone();
        let walk = |q: [f64; 3]| q.map(|x| x * since.sqrt());
        sub.fine.sigma_gyro_bias = walk(cfg.fine.noise.gyro_bias_walk);
        sub.fine.sigma_accel_bias = walk(cfg.fine.noise.accel_bias_walk);
        // One pass and no history: only the end attitude and its σ are used.
        sub.fine.passes = 1;
        sub.fine.history_every = f64::INFINITY;
        // The 12-state model and what differs between the halves: a still IMU sees constant
        // rates, so the scale factors, asymmetries and misalignments act on both halves alike
        // and cancel in d (as considered blocks they only widened σ₁ and σ₂, and cost two
        // thirds of the time: 28 states against 12). What changes with time stays: the
        // specified drift profiles and a Gauss–Markov bias, and the quantisation (heading σ).
        // A considered drift profile is one amplitude for both halves: its share of d is the
        // verdict's (`drift_difference_variance`), not each half's σ. An estimated one stays.
        let estimated = |b: Block| cfg.fine.optional.contains(&b);
        sub.fine.spec = SpecPriors {
            gyro_drift: cfg.fine.spec.gyro_drift.filter(|_| estimated(Block::GyroDrift)),
            accel_drift: cfg.fine.spec.accel_drift.filter(|_| estimated(Block::AccelDrift)),
            gyro_quantization: cfg.fine.spec.gyro_quantization,
            ..SpecPriors::default()
        };
        sub.fine.optional.retain(|b| matches!(b, Block::GyroMarkov | Block::GyroDrift | Block::AccelDrift));
        if sub.initial_c_pn.is_some() {
            // A known start attitude holds for the first half only.
            sub.initial_c_pn = None;
            sub.heading_prior = HeadingPrior::FromCoarse;
        }
        Half { range: a..b, config: sub }
    };
    Some([half(0, mid), half(mid, n)])
}

/// One half of [`stationarity_halves`]: its samples and the configuration to align it with. The
/// half's log is made on demand ([`Half::log`]), one at a time: both halves at once would hold
/// a second copy of the whole log (92 MB for 4 h at 100 Hz).
#[derive(Clone, Debug)]
pub struct Half {
    /// The half's sample indices in the whole log.
    pub range: std::ops::Range<usize>,
    /// Its configuration.
    pub config: AlignConfig,
}

impl Half {
    /// The half's samples as a log of their own (the first sample's interval start kept).
    pub fn log(&self, log: &ImuLog) -> ImuLog {
        sub_log(log, self.range.start, self.range.end)
    }
}

/// Variance (rad²) that the considered drift profiles (not estimated, so left out of the
/// halves) add to the halves' heading difference on a still IMU of attitude `c_pn` over a log of
/// `duration` s: each axis's amplitude (prior 1) moves a half's heading by the profile's mean
/// east share over that half, p̄_E/(Ω cos L) for the gyros, tan L·p̄_E/g for the accelerometers
/// (docs/theory.md: the static heading), so d moves by the difference of the two means. The
/// means are the average of 64 points per half (midpoint rule; the profiles are smooth).
fn drift_difference_variance(cfg: &AlignConfig, c_pn: &Matrix3<f64>, duration: f64) -> f64 {
    const POINTS: usize = 64;
    let mean = |p: &crate::config::DriftProfile, a: f64, b: f64| -> Vector3<f64> {
        let h = (b - a) / POINTS as f64;
        (0..POINTS).map(|k| p.value(a + (k as f64 + 0.5) * h)).sum::<Vector3<f64>>() / POINTS as f64
    };
    let half = 0.5 * duration;
    let east = c_pn.row(0).transpose();
    let lat = cfg.site.lat;
    let share = |p: &Option<crate::config::DriftProfile>, scale: f64, estimated: Block| -> f64 {
        match p {
            Some(p) if !cfg.fine.optional.contains(&estimated) => {
                let diff = mean(p, 0.0, half) - mean(p, half, duration);
                diff.component_mul(&east).map(|x| (x * scale).powi(2)).sum()
            }
            _ => 0.0,
        }
    };
    let gravity = cfg.site.gravity();
    share(&cfg.fine.spec.gyro_drift, 1.0 / (OMEGA_IE * lat.cos()), Block::GyroDrift)
        + share(&cfg.fine.spec.accel_drift, lat.tan() / gravity, Block::AccelDrift)
}

/// Bias stationarity of a static log, second half: the halves' headings and σ (rad), from
/// [`stationarity_halves`], and the first half's attitude C_p^n, compared. Returns the finding
/// (|d| above [`STATIONARITY_GATE`]·σ_d) and the statistics.
pub fn stationarity_verdict(
    log: &ImuLog,
    cfg: &AlignConfig,
    heads: [(f64, f64); 2],
    c_pn: &Matrix3<f64>,
) -> (Option<Finding>, Diagnostics) {
    let duration = log.t.last().map_or(0.0, |t| t - log.t_start);
    let d = crate::attitude::wrap_pi(heads[0].0 - heads[1].0);
    let sigma = (heads[0].1.powi(2) + heads[1].1.powi(2) + drift_difference_variance(cfg, c_pn, duration)).sqrt();
    let omega_h = OMEGA_IE * cfg.site.lat.cos();
    let z = d / sigma;
    let diag: Diagnostics = vec![
        ("stationarity_heading_difference_rad", d),
        ("stationarity_heading_difference_sigma_rad", sigma),
        ("stationarity_east_gyro_bias_change_radps", -d * omega_h),
        ("stationarity_z", z),
    ];
    let finding = (z.abs() > STATIONARITY_GATE && sigma.is_finite()).then(|| {
        Finding::new(
            "bias_not_stationary",
            vec![
                ("heading_difference_rad", d),
                ("sigma_rad", sigma),
                ("z", z),
                ("east_gyro_bias_change_radps", -d * omega_h),
                ("half_s", 0.5 * duration),
                ("gate", STATIONARITY_GATE),
            ],
        )
    });
    (finding, diag)
}

#[cfg(test)]
mod tests {
    #[test]
    fn neighbour_medians_are_the_selections_they_replace() {
        // Against the selection per sample it replaces, on data with many ties (values on a
        // grid of 7, −0 and a tiny negative) and at both ends, where the windows are short.
        let mut state = 12345u64;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            // Signed zeros too: total_cmp orders −0 below +0.
            match (state >> 33) % 9 {
                7 => -0.0,
                8 => -1.5e-300,
                r => r as f64 - 3.0,
            }
        };
        let e: Vec<f64> = (0..200).map(|_| next()).collect();
        for w in [1, 2, 8] {
            let fast = super::neighbour_medians(&e, w);
            for (i, &f) in fast.iter().enumerate() {
                let mut near: Vec<f64> =
                    (i.saturating_sub(w)..(i + w + 1).min(e.len())).filter(|&j| j != i).map(|j| e[j]).collect();
                let mid = near.len() / 2;
                let m = *near.select_nth_unstable_by(mid, f64::total_cmp).1;
                assert_eq!(f.to_bits(), m.to_bits(), "w {w}, sample {i}");
            }
        }
    }
}
