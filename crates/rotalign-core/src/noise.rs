//! The log's own sensor noise: white rate noise (ARW, VRW) and bounded angle/velocity noise
//! (quantisation, dither, vibration: IEEE-952's quantisation-like term), each with a 1σ.
//!
//! # Model
//! Increments x_k = ∫y dt over samples of length h carry white rate noise of density N
//! (variance N²h per sample) and the first difference of a bounded angle noise a_k (i.i.d.,
//! variance σ_a²; for round-off of the accumulated angle with step q, σ_a² = q²/12). Summed in
//! non-overlapping clusters of m samples, the clusters' second differences have variance
//!
//! V(m) = 6N²hm + 20σ_a²
//!
//! (white: three independent cluster sums with weights 1, −2, 1; angle noise: the cluster sum
//! is a_{jm} − a_{(j−1)m}, so the second difference is a_j − 3a_{j−1} + 3a_{j−2} − a_{j−3}, of
//! variance 20σ_a² whatever m). Cluster sizes 1, 4, 16 … separate the two terms: N² from the
//! slope in m, σ_a² from the intercept (a weighted line; the white term shows only where
//! 6N²hm approaches 20σ_a², so long clusters carry the ARW of a quantised gyro). Slow terms (bias, Earth rate, a steady turn) cancel in second
//! differences.
//!
//! # Robustness and σ
//! Each V(m) is the mean square of the second differences with gross outliers dropped (above
//! 10× the 90th percentile), so disturbance bursts, a minority of the samples and orders of
//! magnitude above the noise, do not enter; and the second differences across a change of the
//! turntable rate, told by the z gyro, are left out (they reach the x/y gyros through their
//! misalignment to the axis, and in long clusters they are most of them). Only the x and y gyros are used (the z gyro's second differences are
//! dominated by the turntable's acceleration); all three accelerometers. The log is cut into
//! [`BLOCKS`] blocks; the value is the mean of the block estimates and its 1σ their scatter
//! over √B (batch means: no model of the estimator's own variance needed).

use crate::truth::ImuLog;

/// Number of blocks of the batch-means σ.
pub const BLOCKS: usize = 8;
/// Fewest clusters a cluster size must have to enter the fit.
pub const MIN_CLUSTERS: usize = 64;
/// A second difference's square below this share of its sums' mean square is rounding residue
/// (1e3·ε², ε the f64 epsilon), not noise.
const RESIDUE: f64 = 5e-29;
/// Squares above this many times their 90th percentile are outliers (corners, bursts).
const OUTLIER_FACTOR: f64 = 10.0;

/// One estimated noise term with its 1σ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Term {
    /// Value.
    pub value: f64,
    /// 1σ of the value.
    pub sigma: f64,
}

/// The log's noise terms (SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoiseEstimate {
    /// Gyro white rate noise (ARW), mean of x and y, rad/√s.
    pub gyro_white: Term,
    /// Gyro bounded angle noise σ_a per sample (quantisation, dither, vibration), rad.
    pub gyro_angle: Term,
    /// Accelerometer white noise (VRW), mean of x, y, z, m/s/√s.
    pub accel_white: Term,
    /// Accelerometer bounded velocity noise per sample, m/s.
    pub accel_velocity: Term,
    /// The gyros' (x/y) scatter at one sample as a density, √(V(1)/(6h)), rad/√s: what the
    /// filter's step sees, white and bounded noise together, and nothing slow.
    pub gyro_scatter: Term,
    /// The accelerometers' scatter at one sample as a density, m/s/√s.
    pub accel_scatter: Term,
    /// The x/y gyros' misfit of the white-plus-round-off line V(m) = 6N²hm + 20σ_a², χ²/dof
    /// (about 1 when the model holds; see `white_and_angle`).
    pub gyro_misfit: Term,
    /// The accelerometers' misfit of the same line (a vehicle's vibration bends it).
    pub accel_misfit: Term,
    /// Mean sample interval h, s.
    pub sample_interval: f64,
}

/// Mean square of a series (0 for none).
fn mean_square(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>() / x.len().max(1) as f64
}

/// Second differences of consecutive cluster sums.
fn second_differences(sums: &[f64]) -> Vec<f64> {
    sums.windows(3).map(|w| w[2] - 2.0 * w[1] + w[0]).collect()
}

/// Robust variance of second differences `d2` (those with `keep` false left out): the mean
/// square after dropping the values above [`OUTLIER_FACTOR`] × their 90th percentile (a
/// Gaussian's square exceeds 27× its 90th percentile, χ²₁ 2.71, with probability 2e-7, so the
/// bulk is kept whole; quantised increments, whose squares are a few discrete values, keep
/// their mean). Squares below [`RESIDUE`] × `scale` (the mean square of the summed values) are
/// the round-off of pulses that cancel exactly, not noise, and count as zero: a pulse counter's
/// cluster sums that hold the same pulses left ~1e-44 rad² against ~1e-10 for one pulse, and
/// that residue as the 90th percentile made every real pulse an outlier; the level's V then
/// read 1e-44, as a weight 1/V² it cancelled the line's determinant, and the whole log's noise
/// estimate was lost (an RLG, still, at 50 Hz and 0°N).
fn robust_variance(d2: &[f64], keep: &[bool], scale: f64) -> Option<f64> {
    let zero = RESIDUE * scale;
    let square = |v: &f64| if v * v <= zero { 0.0 } else { v * v };
    let kept = || d2.iter().zip(keep).filter(|(_, k)| **k).map(|(v, _)| square(v));
    // Selected as their bits: for squares (≥ +0) the integers' order is `total_cmp`'s.
    let mut sq: Vec<u64> = Vec::with_capacity(d2.len());
    sq.extend(kept().map(f64::to_bits));
    if sq.len() < MIN_CLUSTERS {
        return None;
    }
    let k = ((0.9 * sq.len() as f64) as usize).min(sq.len() - 1);
    let p90 = f64::from_bits(*sq.select_nth_unstable(k).1);
    // Nine in ten exactly zero: a pulse counter's increments (an RLG on a still base), whose
    // few non-zero second differences are the signal, not outliers.
    let limit = if p90 > 0.0 { OUTLIER_FACTOR * p90 } else { f64::INFINITY };
    // The mean in the series' own order (the selection reordered `sq`), as it always was summed.
    let (sum, count) = kept().filter(|v| *v <= limit).fold((0.0, 0usize), |(s, c), v| (s + v, c + 1));
    (count > 0).then(|| sum / count as f64)
}

/// Which second differences of each cluster size (1, 4, 16 …) are clear of the turntable's
/// rate changes, told by the rotation-axis gyro: its second difference at most 10× its noise
/// scale, taken from the lower quartile of its squares (a quarter of a Gaussian's squares lie
/// below 0.1015σ²), which stays a noise measure while up to three quarters are rate changes.
/// A rate change also reaches the x/y gyros (their misalignment to the axis: M·Δω) and, in long
/// clusters, would be most of the second differences, beyond any outlier rule.
fn still_rate_masks(z: &[f64]) -> Vec<Vec<bool>> {
    let mut out = Vec::new();
    let mut sums = z.to_vec();
    while sums.len() >= MIN_CLUSTERS + 2 {
        let d2 = second_differences(&sums);
        // Selected as their bits (squares: the integers' order is `total_cmp`'s).
        let mut sq: Vec<u64> = d2.iter().map(|v| (v * v).to_bits()).collect();
        let k = sq.len() / 4;
        let q25 = f64::from_bits(*sq.select_nth_unstable(k).1);
        // A quarter exactly zero: a pulse-counting z gyro on a still base, nothing to mask.
        let limit = if q25 > 0.0 { 100.0 * q25 / 0.1015 } else { f64::INFINITY };
        out.push(d2.iter().map(|v| v * v <= limit).collect());
        sums = sums.chunks_exact(4).map(|c| c.iter().sum()).collect();
    }
    out
}

/// (N, σ_a) of one increment series of sample length h: a weighted least-squares line
/// V(m) = a·m + b through cluster sizes 1, 4, 16 … (the second differences `masks` keeps, at
/// least [`MIN_CLUSTERS`] of them; each size's sums are those of the previous one added in
/// fours), weights (n/m)/V(m)² (a mean square of n/m values has a variance ∝ V²/(n/m));
/// N² = a/(6h), σ_a² = b/20, clipped at 0; and the line's misfit χ²/dof (below).
///
/// The misfit tells whether the log's noise is the model's at all: each V(m) has a relative σ
/// of about 2/√(n/m) (module tests), so χ² = Σ (n/m)(V − a·m − b)²/(4V²) over levels − 2 degrees
/// of freedom is about 1 for white noise plus i.i.d. round-off. A pulse train whose angle moves
/// less than a pulse per sample (an undithered RLG: white-like below the pulse interval, flat
/// above it) or a band-limited vibration (V rising steeply up to its period) bend V(m) away
/// from any line: χ²/dof of hundreds. There the slope is not an ARW (0 dof: 0, nothing to tell).
/// Last, V(1): the one-sample scatter (`NoiseEstimate::gyro_scatter`), so it is not computed twice.
fn white_and_angle(x: &[f64], h: f64, masks: &[Vec<bool>]) -> Option<(f64, f64, f64, f64)> {
    let n = x.len();
    let (mut sw, mut swm, mut swmm, mut swv, mut swmv) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let mut sums = x.to_vec();
    let mut m = 1usize;
    let (mut levels, mut silent) = (0, 0);
    let mut points: Vec<(f64, f64, f64)> = Vec::new();
    let mut v1 = None;
    for keep in masks {
        let Some(v) = robust_variance(&second_differences(&sums), keep, mean_square(&sums)) else { break };
        v1 = v1.or(Some(v));
        silent += usize::from(v == 0.0);
        if v > 0.0 {
            let (mf, w) = (m as f64, (n / m) as f64 / (v * v));
            points.push((mf, v, w));
            sw += w;
            swm += w * mf;
            swmm += w * mf * mf;
            swv += w * v;
            swmv += w * mf * v;
            levels += 1;
        }
        sums = sums.chunks_exact(4).map(|c| c.iter().sum()).collect();
        m *= 4;
    }
    if levels == 0 && silent > 0 {
        // Not one pulse in the block (a pulse counter whose axis sees almost no rate): the
        // noise is below the resolution, read as none.
        return Some((0.0, 0.0, 0.0, v1?));
    }
    let det = sw * swmm - swm * swm;
    if levels < 2 || det <= 0.0 {
        return None;
    }
    let a = (sw * swmv - swm * swv) / det;
    let b = (swmm * swv - swm * swmv) / det;
    let chi2: f64 = points.iter().map(|&(mf, v, w)| w * (v - a * mf - b).powi(2) / 4.0).sum();
    let misfit = if levels > 2 { chi2 / (levels - 2) as f64 } else { 0.0 };
    Some(((a / (6.0 * h)).max(0.0).sqrt(), (b / 20.0).max(0.0).sqrt(), misfit, v1?))
}

fn mean_sigma(v: &[f64]) -> Term {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    Term { value: mean, sigma: (var / n).sqrt() }
}

/// Estimate the log's noise terms; None when the log is too short (fewer than
/// 4·[`MIN_CLUSTERS`]·[`BLOCKS`] samples) or its sample interval is not positive.
pub fn estimate(log: &ImuLog) -> Option<NoiseEstimate> {
    let n = log.len();
    let span = log.t.last()? - log.t_start;
    let h = span / n as f64;
    if !(h.is_finite() && h > 0.0) {
        return None;
    }
    let block = n / BLOCKS;
    if block < 4 * MIN_CLUSTERS {
        return None;
    }
    let (mut gw, mut ga, mut aw, mut av) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut gs, mut asc, mut gm, mut am) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for b in 0..BLOCKS {
        let r = b * block..(b + 1) * block;
        let axis = |data: &[[f64; 3]], i: usize| -> Vec<f64> { data[r.clone()].iter().map(|d| d[i]).collect() };
        let masks = still_rate_masks(&axis(&log.dtheta, 2));
        let gyro3: Vec<(f64, f64, f64, f64)> =
            (0..2).filter_map(|i| white_and_angle(&axis(&log.dtheta, i), h, &masks)).collect();
        let accel3: Vec<(f64, f64, f64, f64)> =
            (0..3).filter_map(|i| white_and_angle(&axis(&log.dv, i), h, &masks)).collect();
        gm.push(gyro3.iter().map(|p| p.2).sum::<f64>() / gyro3.len().max(1) as f64);
        am.push(accel3.iter().map(|p| p.2).sum::<f64>() / accel3.len().max(1) as f64);
        let gyro: Vec<(f64, f64)> = gyro3.iter().map(|p| (p.0, p.1)).collect();
        let accel: Vec<(f64, f64)> = accel3.iter().map(|p| (p.0, p.1)).collect();
        if gyro.len() < 2 || accel.len() < 3 {
            return None;
        }
        // Noise densities add as variances across axes: the RMS over the axes.
        let rms = |v: &[(f64, f64)], f: fn(&(f64, f64)) -> f64| {
            (v.iter().map(|p| f(p).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
        };
        // The one-sample scatter: V(1) of every axis (all fitted, checked above).
        let scatter = |fits: &[(f64, f64, f64, f64)]| {
            let sum = fits.iter().fold(0.0, |s, p| s + p.3);
            (sum / fits.len() as f64 / (6.0 * h)).sqrt()
        };
        gs.push(scatter(&gyro3));
        asc.push(scatter(&accel3));
        gw.push(rms(&gyro, |p| p.0));
        ga.push(rms(&gyro, |p| p.1));
        aw.push(rms(&accel, |p| p.0));
        av.push(rms(&accel, |p| p.1));
    }
    Some(NoiseEstimate {
        gyro_white: mean_sigma(&gw),
        gyro_angle: mean_sigma(&ga),
        accel_white: mean_sigma(&aw),
        accel_velocity: mean_sigma(&av),
        gyro_scatter: mean_sigma(&gs),
        gyro_misfit: mean_sigma(&gm),
        accel_misfit: mean_sigma(&am),
        accel_scatter: mean_sigma(&asc),
        sample_interval: h,
    })
}

/// Largest gyro misfit χ²/dof for which the log's gyro noise counts as white plus round-off
/// (white logs give about 1; a pulse train or a vibration hundreds): beyond it the white
/// estimate is not an ARW, and `--tune auto`, which takes it as one, is not offered.
pub const MISFIT_GATE: f64 = 10.0;

impl NoiseEstimate {
    /// True when the gyro noise is the model's (white plus round-off): [`MISFIT_GATE`].
    pub fn gyro_white_fits(&self) -> bool {
        self.gyro_misfit.value <= MISFIT_GATE
    }

    /// The same for the accelerometers.
    pub fn accel_white_fits(&self) -> bool {
        self.accel_misfit.value <= MISFIT_GATE
    }
}

/// Factor by which the log's noise density must exceed the tuning's for the tuning to be said
/// to mismatch: a noise-limited heading σ scales with it.
pub const MISMATCH_FACTOR: f64 = 1.5;

/// True when the log's density exceeds the tuned `tuned` by the factor [`MISMATCH_FACTOR`] and
/// by more than 3σ of the estimate. Only this side: a tuning noisier than the log widens σ
/// (honest, and the monitors quiet); one quieter than the log makes σ too small and the
/// monitors cry wolf (a FOG tuning on an RLG or MEMS log). Judged on the one-sample scatter
/// ([`NoiseEstimate::gyro_scatter`]) against the tuning's own (white and quantisation): the
/// scale the filter's noise tests work at, where nothing slow (a tilted IMU turning, the
/// Earth rate) enters and a pulse counter's round-off is within its specified share.
pub fn mismatch(log: &Term, tuned: f64) -> bool {
    log.value.is_finite() && log.value > MISMATCH_FACTOR * tuned && log.value - tuned > 3.0 * log.sigma
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};
    use rand_xoshiro::Xoshiro256PlusPlus;

    fn series(n: usize, h: f64, white: f64, q: f64, seed: u64) -> Vec<f64> {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let g = StandardNormal;
        let (mut angle, mut prev_out) = (0.0, 0.0);
        (0..n)
            .map(|_| {
                let z: f64 = g.sample(&mut rng);
                angle += 1e-4 * h + white * h.sqrt() * z;
                // Round-off of the accumulated angle to the step q (q = 0: none).
                let out = if q > 0.0 { (angle / q).round() * q } else { angle };
                let inc = out - prev_out;
                prev_out = out;
                inc
            })
            .collect()
    }

    // White noise alone: N recovered. The mean square of n second differences (correlated at
    // lags 1, 2: about n/2 independent values) has a relative σ of 2/√n: 0.7% at one sample,
    // 25% at the largest size (64 clusters); the weighted slope, a few % on N. 10% is > 3σ.
    #[test]
    fn white_noise_is_recovered() {
        let h = 0.01;
        let x = series(80_000, h, 1e-6, 0.0, 1);
        let (n, a, misfit, _) = white_and_angle(&x, h, &still_rate_masks(&x)).unwrap();
        assert!((n / 1e-6 - 1.0).abs() < 0.1, "{n}");
        // The model holds: χ²/dof about 1 (below the gate with room).
        assert!(misfit < 0.5 * MISFIT_GATE, "{misfit}");
        // The angle term is a small fraction of the white share 6N²h at one sample.
        assert!(20.0 * a * a < 0.2 * 6.0 * 1e-12 * h, "{a}");
    }

    // Quantisation q = 0.1″ with a per-sample noise N√h ≈ q (so the round-off errors are
    // independent and uniform, the model's case; an undithered pulse counter whose angle moves
    // less than q per sample makes a sawtooth instead): σ_a = q/√12 from the intercept, 26% of
    // the one-sample white share, and N from the slope.
    #[test]
    fn quantisation_is_told_from_white_noise() {
        let h = 0.01;
        let q = 0.1 * crate::units::ARCSEC;
        let x = series(80_000, h, 5e-6, q, 2);
        let (n, a, misfit, _) = white_and_angle(&x, h, &still_rate_masks(&x)).unwrap();
        assert!((a / (q / 12f64.sqrt()) - 1.0).abs() < 0.15, "{a}");
        assert!(misfit < 0.5 * MISFIT_GATE, "{misfit}");
        assert!((n / 5e-6 - 1.0).abs() < 0.1, "{n}");
    }

    // A pulse counter's cluster sums: most second differences cancel but for the round-off of
    // the sums (1e-21 rad against sums of 2e-5 rad), one in twelve is a pulse (q = 9.7e-6
    // rad). The residue is no noise: the variance is the pulses' share, q²/12, not the
    // residue's (which as the 90th percentile made the pulses outliers: V = 1e-42).
    #[test]
    fn round_off_residue_is_no_noise() {
        let q = 2.0 * crate::units::ARCSEC;
        let d2: Vec<f64> = (0..1200).map(|k| if k % 12 == 0 { q } else { 1e-21 * (k % 5) as f64 }).collect();
        let keep = vec![true; d2.len()];
        let v = robust_variance(&d2, &keep, (2.0 * q) * (2.0 * q)).unwrap();
        assert!((v / (q * q / 12.0) - 1.0).abs() < 1e-9, "{v}");
    }

    // Not the model: an undithered pulse counter (2" pulses, the angle moving 0.2" a sample, so
    // a pulse every ten samples and the round-off a sawtooth, not i.i.d.) and a band-limited
    // vibration (a 2 Hz, 5" rocking on white noise): V(m) bends away from any line.
    #[test]
    fn a_pulse_train_and_a_vibration_are_not_white() {
        let h = 0.01;
        let pulses = series(80_000, h, 1e-9, 2.0 * crate::units::ARCSEC, 3);
        let (_, _, misfit, _) = white_and_angle(&pulses, h, &still_rate_masks(&pulses)).unwrap();
        assert!(misfit > MISFIT_GATE, "{misfit}");
        let white = series(80_001, h, 1e-6, 0.0, 4);
        let amp = 5.0 * crate::units::ARCSEC;
        let angle = |k: usize| amp * (std::f64::consts::TAU * 2.0 * k as f64 * h).sin();
        let rocking: Vec<f64> = (0..80_000).map(|k| white[k] + angle(k + 1) - angle(k)).collect();
        let (_, _, misfit, _) = white_and_angle(&rocking, h, &still_rate_masks(&rocking)).unwrap();
        assert!(misfit > MISFIT_GATE, "{misfit}");
    }
}
