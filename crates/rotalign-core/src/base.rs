//! Is the base still or swaying? Read from the log itself, after removing the IMU's own turn.
//!
//! On a still base every 1 s block mean of the gyro and accelerometer follows a known form:
//!
//! * x/y gyros (θ from the z gyro itself, so that no encoder fault can pose as sway):
//!   ω_xy = Rz(−θ)·c + θ̇·m + b (the horizontal Earth rate c in the carrier frame
//!   seen through the turn, the x/y share m of the turning rate — axis tilt, misalignment — and
//!   the biases b): regressors [cos θ, sin θ, t·cos θ, t·sin θ, θ̇, 1] per axis (the t terms:
//!   the gyro angle drifts from the table's by the vertical Earth rate);
//! * z gyro (with an encoder): ω_z = Ω sin L + ε_z + (1 + k)·θ̇ + k_a·|θ̇|: regressors [1, θ̇, |θ̇|];
//! * specific-force magnitude |f| = γ + b·ĝ + (lever-arm terms): regressors [1, cos θ, sin θ, θ̇²]
//!   (a horizontal bias or centripetal term projects onto a tilted vertical once per turn).
//!
//! What the fit leaves is sensor noise, whose block-mean level is predicted from the log's own
//! sample-to-sample scatter (second differences remove anything smooth, a trimmed RMS ignores
//! the table's acceleration corners): σ_block = σ_sample·√n / T_b. Quantisation and coloured noise
//! only raise this prediction, so the test errs towards `still`. A channel sways when its
//! residual's robust scale (1.4826·median|r|: sway is persistent, a disturbance burst is not)
//! exceeds [`SWAY_RATIO`] times the prediction *and* an absolute floor (an ideal sensor has no
//! noise). Sway periods are 5–30 s, far below the 1 s block rate and far from the
//! turn's own harmonics that the regressors absorb.
//!
//! A slow yaw (a ship swinging at anchor) hardly shows in 1 s rates, but its angle does: the
//! z gyro less the encoder, integrated, detrended on [1, t, t², θ, ∫|θ̇|, θ̇_end] (bias, its
//! linear drift, scale factor, asymmetry, latency), leaves a random walk whose RMS is σ_sample·√(n/15) on a still base (a detrended
//! Brownian path); the yaw sways when its RMS exceeds [`SWAY_RATIO`] times that and
//! [`FLOOR_YAW_ANGLE`] (bias instability of a FOG wanders a few arcsec in 480 s).
//!
//! Each swaying channel's dominant line (periodogram peak between 2.5 s and the log's length) gives a period and an
//! amplitude: angle = √2·RMS(rate)/ω, displacement = √2·RMS(accel)/ω², corrected for the block
//! mean's attenuation sinc(ωT_b/2). One line per channel is a summary, not a spectrum.
//!
//! API: [`BaseModel`], [`Channel`], [`BaseMotion`], [`detect`].

use crate::attitude::wrap_pi;
use crate::error::{CoreError, CoreResult};
use crate::truth::ImuLog;
use nalgebra::{DMatrix, DVector};
use std::f64::consts::TAU;

/// Residual RMS over predicted noise above which a channel sways (3: on a still base the ratio
/// is 1 ± √(2/N) — 1 ± 0.065 for 480 blocks — so 3 is dozens of sigma away).
pub const SWAY_RATIO: f64 = 3.0;
/// Absolute floor for the angular channels, rad/s (2e-5 ≈ 4 °/h; a 0.1° sway at 10 s is 6e-5
/// rad/s RMS, and a still fit leaves below 1e-6).
pub const FLOOR_RATE: f64 = 2e-5;
/// Absolute floor for the specific-force magnitude, m/s² (2e-4 ≈ 20 µg; 1 cm of heave at 8 s
/// is 4e-3 m/s² RMS).
pub const FLOOR_ACCEL: f64 = 2e-4;
/// Absolute floor for the detrended yaw angle, rad (10″).
pub const FLOOR_YAW_ANGLE: f64 = 10.0 * crate::units::ARCSEC;
/// Block length, s.
const BLOCK_S: f64 = 1.0;
/// Fewest blocks for a decision (a minute: the periodogram needs a few sway periods).
const MIN_BLOCKS: usize = 60;

/// The base's model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaseModel {
    /// Nothing moves beyond the sensor noise.
    Still,
    /// Angular or linear motion above the noise.
    Swaying,
}

impl BaseModel {
    /// Lower-case name (`still`, `swaying`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Still => "still",
            Self::Swaying => "swaying",
        }
    }
}

/// One channel's residual after the still-base fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Channel {
    /// Residual RMS (rad/s or m/s²).
    pub rms: f64,
    /// The block-mean noise predicted from the log's sample scatter (same unit).
    pub noise: f64,
    /// True when the robust scale is above [`SWAY_RATIO`] × noise and the floor.
    pub swaying: bool,
    /// Period of the dominant line, s.
    pub period: f64,
    /// Its amplitude: rad (angles) or m (heave), from the noise-corrected RMS.
    pub amplitude: f64,
}

/// The detector's answer.
#[derive(Clone, Debug, PartialEq)]
pub struct BaseMotion {
    /// `still` or `swaying`.
    pub model: BaseModel,
    /// Pitch (carrier x) rate channel.
    pub pitch: Channel,
    /// Roll (carrier y) rate channel.
    pub roll: Channel,
    /// Yaw (z gyro less the encoder's turn); None without an encoder (yaw is not separable
    /// from the turn then).
    pub yaw: Option<Channel>,
    /// Specific-force magnitude (heave and the lever arm's vertical acceleration).
    pub heave: Channel,
    /// RMS of the detrended yaw angle (z gyro less encoder), rad; None without an encoder.
    pub yaw_wander: Option<f64>,
    /// Its still-base prediction, rad.
    pub yaw_wander_noise: Option<f64>,
    /// Blocks used.
    pub blocks: usize,
    /// Block length, s.
    pub block_s: f64,
}

struct Blocks {
    w: [Vec<f64>; 3],
    f_norm: Vec<f64>,
    rate: Vec<f64>,
    cos: Vec<f64>,
    sin: Vec<f64>,
    dt: f64,
    per_block: usize,
}

/// The turn per sample from the z gyro (its cumulative sum): the x/y and heave regressors use
/// it, not the encoder, so that an encoder fault (sense, units) cannot pose as sway; the yaw
/// sway it contains (a few degrees) moves the Earth-rate term by < 1e-6 rad/s.
fn gyro_angles(log: &ImuLog) -> Vec<f64> {
    log.dtheta
        .iter()
        .scan(0.0, |acc, d| {
            *acc += d[2];
            Some(*acc)
        })
        .collect()
}

/// The encoder angle unwrapped (it may be logged modulo 2π), when it is consistent with the z
/// gyro: the slope of the encoder's 1 s steps on the gyro's within 5 % (a reversed sense, a log
/// in degrees, a stuck encoder or a wrong axis fail; their own checks name them).
fn encoder_angles(log: &ImuLog, gyro: &[f64], per_block: usize) -> Option<Vec<f64>> {
    let th = log.theta.as_ref()?;
    let mut out = Vec::with_capacity(th.len());
    let mut acc = th[0];
    out.push(acc);
    for k in 1..th.len() {
        acc += wrap_pi(th[k] - th[k - 1]);
        out.push(acc);
    }
    let (mut ee, mut eg, mut gg) = (0.0, 0.0, 0.0);
    for k in (per_block..out.len()).step_by(per_block) {
        let (de, dg) = (out[k] - out[k - per_block], gyro[k] - gyro[k - per_block]);
        ee += de * de;
        eg += de * dg;
        gg += dg * dg;
    }
    // A still encoder must see a still table: the gyro's 1 s steps then hold only yaw sway
    // (0.3°/s → Σ ≈ 0.01 rad²), against ≈ 40 rad² for a table turning at 18°/s (stuck encoder).
    let consistent = if ee > 1e-4 { (eg / ee - 1.0).abs() < 0.05 } else { gg < 1.0 };
    consistent.then_some(out)
}

fn blocks(log: &ImuLog, theta: &[f64]) -> CoreResult<Blocks> {
    let n = log.len();
    let span = log.t[n - 1] - log.t_start;
    let dt = span / n as f64;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(CoreError::data("t", "a time base that increases"));
    }
    let per_block = ((BLOCK_S / dt).round() as usize).max(1);
    let nb = (n - 1) / per_block;
    let mut b = Blocks {
        w: [Vec::with_capacity(nb), Vec::with_capacity(nb), Vec::with_capacity(nb)],
        f_norm: Vec::with_capacity(nb),
        rate: Vec::with_capacity(nb),
        cos: Vec::with_capacity(nb),
        sin: Vec::with_capacity(nb),
        dt,
        per_block,
    };
    // Sample 0 is only the first block's start angle.
    for j in 0..nb {
        let (a, e) = (1 + j * per_block, 1 + (j + 1) * per_block);
        let h = log.t[e - 1] - log.t[a - 1];
        let (mut w, mut f, mut c, mut s) = ([0.0; 3], [0.0; 3], 0.0, 0.0);
        for ((dth, dv), th) in log.dtheta[a..e].iter().zip(&log.dv[a..e]).zip(&theta[a..e]) {
            for i in 0..3 {
                w[i] += dth[i];
                f[i] += dv[i];
            }
            c += th.cos();
            s += th.sin();
        }
        for (col, wi) in b.w.iter_mut().zip(w) {
            col.push(wi / h);
        }
        b.f_norm.push((f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt() / h);
        b.rate.push((theta[e - 1] - theta[a - 1]) / h);
        b.cos.push(c / per_block as f64);
        b.sin.push(s / per_block as f64);
    }
    Ok(b)
}

/// Least-squares residual of y on the columns of `x`, refitted twice without the blocks beyond
/// 3 robust scales: a few disturbed blocks (a burst, an encoder's latency at the table's
/// corners) must not pull the fit and leave a residual everywhere. A sinusoid is never trimmed
/// (its peak is 0.95 of one robust scale), nor Gaussian noise beyond its 0.3 % tails, nor
/// anything within `floor` (the channel's decision floor: a noise-free log has a robust scale
/// of round-off, which must not trim it down to a handful of blocks).
fn residual(y: &[f64], cols: &[&[f64]], floor: f64) -> Vec<f64> {
    let n = y.len();
    let x = DMatrix::from_fn(n, cols.len(), |i, j| cols[j][i]);
    let yv = DVector::from_column_slice(y);
    let mut keep = vec![true; n];
    let mut r = yv.clone();
    for _ in 0..3 {
        let rows: Vec<usize> = (0..n).filter(|&i| keep[i]).collect();
        let xs = x.select_rows(&rows);
        let ys = yv.select_rows(&rows);
        // SVD: the columns may be collinear (a static scheme has θ̇ ≡ 0, cos θ constant).
        let coef = xs.svd(true, true).solve(&ys, 1e-12).unwrap_or_else(|_| DVector::zeros(cols.len()));
        r = &yv - &x * coef;
        let limit = (3.0 * robust_scale(r.as_slice())).max(floor);
        keep = r.iter().map(|v| v.abs() <= limit).collect();
        if keep.iter().filter(|&&k| k).count() <= cols.len() {
            break;
        }
    }
    r.iter().copied().collect()
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len().max(1) as f64).sqrt()
}

/// Per-sample white-noise σ of a series from its second differences (var = 6σ²), as an RMS
/// over the 98 % smallest (the table's acceleration corners are rare outliers; a MAD would read
/// zero for a pulse-quantised gyro whose differences are mostly 0). For Gaussian noise the
/// trimmed mean square is 0.873σ²·6, corrected below.
fn sample_sigma(x: impl Iterator<Item = f64>) -> f64 {
    // The squared second differences straight from the stream (no copy of the series: on a
    // 4 h log each copy is 11.5 MB of the command's peak memory).
    let mut w = [0.0; 3];
    let mut d: Vec<f64> = x
        .enumerate()
        .filter_map(|(k, v)| {
            w = [w[1], w[2], v];
            (k >= 2).then(|| (w[2] - 2.0 * w[1] + w[0]).powi(2))
        })
        .collect();
    if d.is_empty() {
        return 0.0;
    }
    let keep = ((d.len() as f64) * 0.98).ceil() as usize;
    let keep = keep.clamp(1, d.len());
    if keep < d.len() {
        d.select_nth_unstable_by(keep - 1, f64::total_cmp);
    }
    let ms = d[..keep].iter().sum::<f64>() / keep as f64;
    (ms / (6.0 * 0.873)).sqrt()
}

/// Period (s) of the periodogram peak between 2.5 s and the log's length, and the attenuation of a 1 s block mean
/// there.
pub(crate) fn dominant_period(x: &[f64], block: f64) -> (f64, f64) {
    const RESEED: usize = 64;
    let n = x.len() as f64;
    let (f_lo, f_hi) = (1.0 / (n * block), 0.4 / block);
    let steps = 600;
    let mut best = (0.0, f64::NAN);
    for i in 0..=steps {
        let f = f_lo * (f_hi / f_lo).powf(i as f64 / steps as f64);
        let (mut c, mut s) = (0.0, 0.0);
        // e^{i·ω·k·block} by rotation from sample to sample, restarted from an exact sin_cos
        // every RESEED samples (the rotation's rounding stays below 1e-13 rad; a sin_cos per
        // sample and frequency was most of the base detector's time on a long log).
        let (step_s, step_c) = (TAU * f * block).sin_cos();
        let (mut sn, mut cs) = (0.0, 1.0);
        for (k, v) in x.iter().enumerate() {
            if k % RESEED == 0 {
                (sn, cs) = (TAU * f * k as f64 * block).sin_cos();
            }
            c += v * cs;
            s += v * sn;
            (sn, cs) = (sn * step_c + cs * step_s, cs * step_c - sn * step_s);
        }
        let p = c * c + s * s;
        if p > best.0 {
            best = (p, f);
        }
    }
    let f = best.1;
    let half = std::f64::consts::PI * f * block;
    (1.0 / f, if half > 0.0 { half.sin() / half } else { 1.0 })
}

/// 1.4826·median|x|: the RMS of Gaussian noise, 1.05·amplitude for a sinusoid, and blind to a
/// few disturbed blocks (people boarding a vehicle are bursts, not sway).
fn robust_scale(x: &[f64]) -> f64 {
    let mut a: Vec<f64> = x.iter().map(|v| v.abs()).collect();
    if a.is_empty() {
        return 0.0;
    }
    let mid = a.len() / 2;
    let (_, m, _) = a.select_nth_unstable_by(mid, f64::total_cmp);
    1.482_6 * *m
}

fn channel(resid: &[f64], noise: f64, floor: f64, block: f64, power: i32) -> Channel {
    let r = rms(resid);
    let typical = robust_scale(resid);
    let swaying = typical > SWAY_RATIO * noise && typical > floor;
    let (period, atten) = dominant_period(resid, block);
    let signal = (r * r - noise * noise).max(0.0).sqrt() / atten;
    let w = TAU / period;
    Channel { rms: r, noise, swaying, period, amplitude: std::f64::consts::SQRT_2 * signal / w.powi(power) }
}

/// The yaw channel: the z gyro less the encoder, as 1 s rates and as an angle.
fn yaw_channel(log: &ImuLog, enc: &[f64], b: &Blocks) -> (Channel, (f64, f64)) {
    let (n, per) = (b.rate.len(), b.per_block);
    let to_block = (per as f64).sqrt() / (per as f64 * b.dt);
    // The encoder's block rates, and the rate of its last step (for a latency's θ̇·τ).
    let (mut rate, mut rate_end, mut abs_turn, mut t, mut th) = (vec![], vec![], vec![], vec![], vec![]);
    let mut turned = 0.0;
    for j in 0..n {
        let (a, e) = (j * per, (j + 1) * per);
        rate.push((enc[e] - enc[a]) / (log.t[e] - log.t[a]));
        rate_end.push((enc[e] - enc[e - 1]) / (log.t[e] - log.t[e - 1]));
        turned += (a + 1..=e).map(|k| (enc[k] - enc[k - 1]).abs()).sum::<f64>();
        abs_turn.push(turned);
        t.push(log.t[e]);
        th.push(enc[e]);
    }
    let ones = vec![1.0; n];
    let abs_rate: Vec<f64> = rate.iter().map(|r| r.abs()).collect();
    let rz = residual(&b.w[2], &[&ones, &rate, &abs_rate], FLOOR_RATE);
    // The z gyro less the encoder's step per sample: the table's corners cancel.
    let z: Vec<f64> = (1..log.len()).map(|k| log.dtheta[k][2] - (enc[k] - enc[k - 1])).collect();
    let sigma = sample_sigma(z.iter().copied());
    let mut c = channel(&rz, sigma * to_block, FLOOR_RATE, BLOCK_S, 1);
    // The yaw angle at block ends, detrended on bias (t), its drift (t²), scale factor (θ),
    // asymmetry (∫|θ̇|) and an encoder latency (θ̇ at the block end).
    let mut acc = 0.0;
    let mut ang = Vec::with_capacity(n);
    for (k, zk) in z.iter().enumerate() {
        acc += zk;
        if (k + 1) % per == 0 && ang.len() < n {
            ang.push(acc);
        }
    }
    // t²: a z-gyro bias that drifts linearly (a warm-up ramp) curves the angle as a uniform yaw
    // acceleration would; a swing is odd about the log's middle and survives it.
    let t_sq: Vec<f64> = t.iter().map(|x| x * x).collect();
    let r_ang = residual(&ang, &[&ones, &t, &t_sq, &th, &abs_turn, &rate_end], FLOOR_YAW_ANGLE);
    let (r, typical) = (rms(&r_ang), robust_scale(&r_ang));
    let noise = sigma * (z.len() as f64 / 15.0).sqrt();
    if typical > SWAY_RATIO * noise && typical > FLOOR_YAW_ANGLE {
        c.swaying = true;
        // A swing slower than the log: the angle's RMS is the better amplitude.
        if c.period > 0.25 * n as f64 * BLOCK_S {
            c.amplitude = c.amplitude.max(std::f64::consts::SQRT_2 * r);
        }
    }
    (c, (r, noise))
}

/// Classify the base from the log: still or swaying, with each channel's residual and line.
pub fn detect(log: &ImuLog) -> CoreResult<BaseMotion> {
    if log.len() < 3 {
        return Err(CoreError::data("log", "at least three samples for the base-motion check"));
    }
    let theta = gyro_angles(log);
    let b = blocks(log, &theta)?;
    let nb = b.rate.len();
    if nb < MIN_BLOCKS {
        return Err(CoreError::data("log", "at least 60 s for the base-motion check"));
    }
    let ones = vec![1.0; nb];
    let rate_sq: Vec<f64> = b.rate.iter().map(|r| r * r).collect();
    // The gyro angle drifts from the table's by the vertical Earth rate and bias (Ω sin L ·
    // 480 s ≈ 1.3°), which turns the Earth-rate term by δ(t) = δ₀ + δ̇t: t·cos θ, t·sin θ.
    let t_mid: Vec<f64> = (0..nb).map(|j| (j as f64 + 0.5) * BLOCK_S).collect();
    let t_cos: Vec<f64> = t_mid.iter().zip(&b.cos).map(|(t, c)| t * c).collect();
    let t_sin: Vec<f64> = t_mid.iter().zip(&b.sin).map(|(t, s)| t * s).collect();
    let turn = [&b.cos[..], &b.sin[..], &t_cos[..], &t_sin[..], &b.rate[..], &ones[..]];
    let (rx, ry) = (residual(&b.w[0], &turn, FLOOR_RATE), residual(&b.w[1], &turn, FLOOR_RATE));
    // Block-mean noise: σ_sample·√n / (n·dt).
    let to_block = (b.per_block as f64).sqrt() / (b.per_block as f64 * b.dt);
    let gyro_noise = |i: usize| sample_sigma(log.dtheta.iter().map(|d| d[i])) * to_block;
    // Carrier-frame pitch/roll rates: rotate the p-frame residual by the block's mean angle.
    let (mut pitch, mut roll) = (Vec::with_capacity(nb), Vec::with_capacity(nb));
    for j in 0..nb {
        let (c, s) = (b.cos[j], b.sin[j]);
        let norm = (c * c + s * s).sqrt().max(1e-12);
        let (c, s) = (c / norm, s / norm);
        pitch.push(c * rx[j] - s * ry[j]);
        roll.push(s * rx[j] + c * ry[j]);
    }
    let noise_xy = gyro_noise(0).hypot(gyro_noise(1)) / std::f64::consts::SQRT_2;
    let pitch = channel(&pitch, noise_xy, FLOOR_RATE, BLOCK_S, 1);
    let roll = channel(&roll, noise_xy, FLOOR_RATE, BLOCK_S, 1);
    let mut wander = None;
    let enc = encoder_angles(log, &theta, b.per_block);
    drop(theta); // n values: the yaw channel's own series are the peak on a long log
    let yaw = enc.map(|enc| {
        let (c, w) = yaw_channel(log, &enc, &b);
        wander = Some(w);
        c
    });
    let rf = residual(&b.f_norm, &[&ones, &b.cos, &b.sin, &rate_sq], FLOOR_ACCEL);
    let accel_noise = (0..3).map(|i| sample_sigma(log.dv.iter().map(|d| d[i])).powi(2)).sum::<f64>() / 3.0;
    let heave = channel(&rf, accel_noise.sqrt() * to_block, FLOOR_ACCEL, BLOCK_S, 2);
    let any = pitch.swaying || roll.swaying || heave.swaying || yaw.is_some_and(|y| y.swaying);
    Ok(BaseMotion {
        model: if any { BaseModel::Swaying } else { BaseModel::Still },
        pitch,
        roll,
        yaw,
        heave,
        yaw_wander: wander.map(|w| w.0),
        yaw_wander_noise: wander.map(|w| w.1),
        blocks: nb,
        block_s: BLOCK_S,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::attitude::dcm_from_heading_pitch_roll;
    use crate::earth::Site;
    use crate::scheme::{Scheme, SchemeKind, SchemeParams};
    use crate::sea::{generate_at_sea, Harmonic, SeaState};
    use crate::sensor::{apply, SensorModel, TriadErrors};
    use crate::truth::{generate, Carrier, TruthConfig};
    use nalgebra::Vector3;

    fn carrier() -> Carrier {
        Carrier {
            site: Site::new(39.9f64.to_radians(), 50.0).unwrap(),
            c_bn: dcm_from_heading_pitch_roll(0.3, 0.004, -0.006),
        }
    }

    /// A FOG-like white-noise sensor (ARW 0.001 °/√h, VRW 10 µg/√Hz, small biases).
    fn fog() -> SensorModel {
        let mut g = TriadErrors::ideal();
        g.white = Vector3::repeat(0.001 * crate::units::DEG_PER_SQRT_HOUR).into();
        g.bias = Vector3::repeat(0.02 * crate::units::DEG_PER_HOUR).into();
        let mut a = TriadErrors::ideal();
        a.white = Vector3::repeat(10.0 * crate::units::MICRO_G_PER_SQRT_HZ).into();
        a.bias = Vector3::repeat(50.0 * crate::units::MICRO_G).into();
        SensorModel { gyro: g, accel: a }
    }

    #[test]
    fn still_logs_stay_still_and_calm_sway_is_found_with_its_lines() {
        let scheme = Scheme::builtin(SchemeKind::Improved, &SchemeParams::paper()).unwrap();
        let car = carrier();
        let cfg = TruthConfig::new(100.0, 240.0, Vector3::new(0.03, 0.02, 0.0)).unwrap();
        let mut still = generate(&scheme, &car, &cfg);
        apply(&fog(), 7, &mut still).unwrap();
        let d = detect(&still).unwrap();
        assert_eq!(d.model, BaseModel::Still, "{d:?}");
        // White noise only: the residual RMS is the predicted noise within a few √(2/N) (N = 239:
        // ±0.09) — the prediction is the same noise read at the sample level.
        for c in [d.pitch, d.roll, d.heave, d.yaw.unwrap()] {
            assert!((c.rms / c.noise - 1.0).abs() < 0.3, "{c:?}");
        }
        let deg = 1f64.to_radians();
        let sea = SeaState {
            pitch: vec![Harmonic { amplitude: 0.5 * deg, period: 9.0, phase: 0.0 }],
            roll: vec![Harmonic { amplitude: deg, period: 11.0, phase: 1.0 }],
            yaw: vec![Harmonic { amplitude: 0.3 * deg, period: 25.0, phase: 2.0 }],
            heave: vec![Harmonic { amplitude: 0.1, period: 8.0, phase: 0.5 }],
            ..SeaState::default()
        };
        let mut sway = generate_at_sea(&scheme, &car, &cfg, &sea).unwrap();
        apply(&fog(), 7, &mut sway).unwrap();
        let d = detect(&sway).unwrap();
        assert_eq!(d.model, BaseModel::Swaying);
        // Lines: the periodogram's resolution over 239 s is Δf = 1/239 Hz, so the 9–25 s periods
        // are found within T²Δf ≈ 0.3–2.6 s; amplitudes within 15 % (leakage of one line into
        // the other axis at small angles is below 1 %, the block attenuation is corrected).
        let yaw = d.yaw.unwrap();
        for (c, period, amp) in
            [(d.pitch, 9.0, 0.5 * deg), (d.roll, 11.0, deg), (yaw, 25.0, 0.3 * deg), (d.heave, 8.0, 0.1)]
        {
            assert!(c.swaying, "{c:?}");
            assert!((c.period - period).abs() < period * period / 239.0, "{c:?} vs {period}");
            assert!((c.amplitude / amp - 1.0).abs() < 0.15, "{c:?} vs {amp}");
        }
    }
}
