//! A heading beyond the linear filter's range: a Gaussian sum of the fine filter
//! (docs/alignment.md, "A heading beyond the linear filter's range").
//!
//! When the coarse heading σ exceeds [`super::COARSE_SIGMA_WIDE`] (a tactical MEMS at 70°:
//! ε/(Ω cos L) ≈ 37°), the heading is searched over the whole circle: [`COMPONENTS`] copies of
//! the unchanged fine filter ([`super::fine::run_pass`]), component i started at the coarse
//! attitude turned to the heading ĥ + 2πi/N with a heading prior σ_c = π/N (half the spacing:
//! the sum of the priors is flat round the circle to 1.4 %, 2·exp(−2π²σ_c²/Δ²)), each one inside
//! the range where the iterated linear filter is honest (σ ≤ 20°), its level prior the coarse
//! one turned with it (`component_prior`). The whole circle, not the
//! coarse distribution, is the prior: the coarse window is part of the log every component reads
//! again, so weighting by the coarse density as well would count it twice.
//!
//! The weight of a component is its innovation likelihood: the scalar updates of a Kalman pass
//! are sequential, so p(data | i) = Π N(ν_k; 0, s_k²) over every zero-velocity and encoder
//! update, and w_i ∝ exp(−½ Σ(ν_k²/s_k² + ln s_k²)) with the filter's own model innovations.
//!
//! The answer is the mixture: heading mean taken on the circle (every component's heading
//! unwrapped about the circular mean, then the weighted linear mean, wrapped to [0, 2π)),
//! variance Σ w_i(σ_i² + d_i²) − (Σ w_i d_i)². A mixture narrow enough for the linear filter
//! (σ ≤ [`REFINE_SIGMA`]) is handed to it again from the mixture's mean (backward, then forward:
//! passes 2 and 3 of the iterated filter), whose single-pass covariance is the answer; a wide
//! one is reported as it is. A mixture with two separated modes, or one as flat as the circle
//! (σ above [`WIDE_SIGMA_MAX`]), is refused, naming the modes.

use super::coarse::CoarseResult;
use super::fine::{new_filter, run_pass, PassEnd, PassStart};
use super::{
    collect_estimates, euler_sigma, phi_covariance, run_passes, AlignConfig, AttitudeEstimate, AttitudePrior, Estimate,
    FineConfig, COARSE_PRIOR_SCALE, COARSE_SIGMA_WIDE,
};
use crate::attitude::{dcm_from_heading_pitch_roll, heading_pitch_roll_from_dcm, quat_from_rotvec, rz, wrap_pi};
use crate::error::{CoreError, CoreResult};
use crate::findings::Diagnostics;
use crate::truth::ImuLog;
use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;
use std::f64::consts::PI;

/// Components of the Gaussian sum over the circle (spacing 30°, prior σ 15° each).
pub const COMPONENTS: usize = 12;

/// A mixture this narrow is refined by the linear filter from its mean, rad: its 3σ start error
/// is inside the 20° the linear filter is started from ([`COARSE_SIGMA_WIDE`]).
pub const REFINE_SIGMA: f64 = COARSE_SIGMA_WIDE / COARSE_PRIOR_SCALE;

/// Widest mixture reported, rad (90°): a density flat round the circle has σ = π/√3 = 104°,
/// and a wrapped normal of σ = 90° keeps only exp(−σ²/2) = 29 % of a point mass's resultant
/// length; beyond it the mean says next to nothing and the alignment is refused.
pub const WIDE_SIGMA_MAX: f64 = PI / 2.0;

/// (heading, pitch, roll) and their 1σ, rad.
type Angles = ([f64; 3], [f64; 3]);

/// One component of the sum after its forward pass.
struct Component {
    end: PassEnd,
    log_likelihood: f64,
    /// IMU (heading, pitch, roll) at the end and their 1σ, rad.
    imu: Angles,
    /// Carrier (heading, pitch, roll) and 1σ at the end (with θ), rad.
    carrier: Option<Angles>,
    estimates: Vec<Estimate>,
}

/// The Gaussian sum's summary, applied to the reported result by [`WideAnswer::apply`].
#[derive(Clone, Debug, PartialEq)]
pub struct WideAnswer {
    imu: Angles,
    carrier: Option<Angles>,
    estimates: Vec<Estimate>,
}

/// What the wide formulation leaves for [`super::run_filter`].
pub struct WideOutcome {
    /// The pass whose history, findings and filter the result reports (the refined pass, or the
    /// heaviest component re-run with the configured history interval).
    pub end: PassEnd,
    /// The mixture's answer; None when the linear filter refined it (its own answer stands).
    pub answer: Option<WideAnswer>,
    /// `wide_heading_*` statistics for the JSON and the terminal.
    pub diagnostics: Diagnostics,
}

/// Log-likelihood of a pass's data from its recorded model innovations (NaN entries: no update).
/// The coarse heading 1σ as a user reads it: beyond half a turn the linearised σ is no angle
/// (a 2,197° σ says only that the window left the heading open).
pub fn coarse_sigma_text(sigma: f64) -> String {
    if sigma > PI {
        "beyond 180 deg (the coarse window leaves it open)".to_string()
    } else {
        format!("{:.0} deg", sigma.to_degrees())
    }
}

fn log_likelihood(end: &PassEnd) -> f64 {
    let h = &end.history;
    let mut s = 0.0;
    let mut add = |v: f64, sd: f64| {
        if v.is_finite() && sd.is_finite() && sd > 0.0 {
            let z = v / sd;
            s -= 0.5 * (z * z + 2.0 * sd.ln());
        }
    };
    for (v, sd) in h.innovation_velocity.iter().zip(&h.innovation_velocity_sigma) {
        for i in 0..3 {
            add(v[i], sd[i]);
        }
    }
    for (v, sd) in h.innovation_encoder.iter().zip(&h.innovation_encoder_sigma) {
        add(*v, *sd);
    }
    s
}

/// The prior of a component turned by δ: the coarse level block and its (φ, ∇) correlation
/// turned with the attitude, the heading independent with σ (it is the hypothesis, not the
/// coarse stage's estimate). After a still window the level error is the bias seen through
/// gravity, φ_h = A·Ĉ∇ with A a quarter turn about U (φ_E = −∇_N/g, φ_N = ∇_E/g); A commutes
/// with a turn R about U, so the start R·Ĉ has the level error R·φ_h and Cov(R·φ, ∇) = R·Cov(φ, ∇).
/// Not turned, every component but the coarse one would start with a bias–tilt correlation
/// pointing the wrong way, and the zero-velocity innovations' variance would penalise it for
/// that alone (a MEMS at 70°: the log-likelihood 2.2 lower at 30° off, against 0.3 expected).
fn component_prior(coarse: &CoarseResult, delta: f64, sigma: f64) -> AttitudePrior {
    let r = turn(delta);
    let mut phi = r * coarse.phi_covariance * r.transpose();
    let mut phi_accel = r * coarse.phi_accel_cross;
    for j in 0..3 {
        phi[(2, j)] = 0.0;
        phi[(j, 2)] = 0.0;
        phi_accel[(2, j)] = 0.0;
    }
    phi[(2, 2)] = sigma * sigma;
    AttitudePrior { phi, phi_accel, accel_sigma: coarse.accel_bias_sigma }
}

/// The fine configuration of a pass started turned by δ with heading σ (history every step when
/// `dense`).
fn with_heading_prior(fine: &FineConfig, coarse: &CoarseResult, delta: f64, sigma: f64, dense: bool) -> FineConfig {
    let mut f = fine.clone();
    f.sigma_heading = sigma;
    f.attitude_prior = Some(component_prior(coarse, delta, sigma));
    if dense {
        f.history_every = 0.0;
    }
    f
}

/// The turn about the vertical that adds δ to the heading (clockwise-positive = +φ_U, and
/// Ĉ = exp(−[φ×])C).
fn turn(delta: f64) -> Matrix3<f64> {
    quat_from_rotvec(&Vector3::new(0.0, 0.0, -delta)).to_rotation_matrix().into_inner()
}

/// A start turned about the vertical by δ.
fn turned(start: &PassStart, delta: f64) -> PassStart {
    let r = turn(delta);
    PassStart { c_pn: r * start.c_pn, v_n: r * start.v_n, corrections: start.corrections }
}

fn angles(c: &Matrix3<f64>, p_phi: &Matrix3<f64>, extra: f64) -> Angles {
    let (h, p, r) = heading_pitch_roll_from_dcm(c);
    ([h, p, r], euler_sigma(c, p_phi, extra))
}

fn component(log: &ImuLog, cfg: &AlignConfig, fine: &FineConfig, start: &PassStart) -> CoreResult<Component> {
    let kf = new_filter(fine, log.theta.is_some())?;
    let end = run_pass(log, &cfg.site, fine, start, false, kf)?;
    let p_phi = phi_covariance(&end.kf);
    let imu = angles(&end.c_pn, &p_phi, 0.0);
    let carrier = end.theta_end.map(|th| angles(&(end.c_pn * rz(th).transpose()), &p_phi, 0.0));
    let estimates = collect_estimates(&end.kf, &end.corrections);
    Ok(Component { log_likelihood: log_likelihood(&end), end, imu, carrier, estimates })
}

/// Normalised weights exp(ℓ_i − max ℓ) / Σ.
pub fn weights(log_likelihoods: &[f64]) -> Vec<f64> {
    let max = log_likelihoods.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let w: Vec<f64> = log_likelihoods.iter().map(|l| (l - max).exp()).collect();
    let sum: f64 = w.iter().sum();
    w.into_iter().map(|x| x / sum).collect()
}

/// Mean and σ of a mixture of angles on the circle: the circular mean as the unwrapping centre,
/// then the weighted linear mean of the unwrapped angles (wrapped to [0, 2π)) and the mixture
/// variance Σ w(σ² + d²) − (Σ w d)².
pub fn circular_mixture(w: &[f64], mean: &[f64], sigma: &[f64]) -> (f64, f64) {
    let (s, c) = w.iter().zip(mean).fold((0.0, 0.0), |(s, c), (wi, m)| (s + wi * m.sin(), c + wi * m.cos()));
    let centre = s.atan2(c);
    let d: Vec<f64> = mean.iter().map(|m| wrap_pi(m - centre)).collect();
    let (m1, m2) = linear_mixture(w, &d, sigma);
    ((centre + m1).rem_euclid(2.0 * PI), m2)
}

/// Mean and σ of a mixture of scalars.
fn linear_mixture(w: &[f64], mean: &[f64], sigma: &[f64]) -> (f64, f64) {
    let m: f64 = w.iter().zip(mean).map(|(wi, x)| wi * x).sum();
    let var: f64 = w.iter().zip(mean.iter().zip(sigma)).map(|(wi, (x, s))| wi * (s * s + (x - m) * (x - m))).sum();
    (m, var.max(0.0).sqrt())
}

/// The mixture's separated modes on the circle, (heading rad, probability mass within ±90°),
/// heaviest first: local maxima of the wrapped density at 0.5° steps that reach a tenth of the
/// highest and are parted from every heavier one by a dip below half their own height.
pub fn modes(w: &[f64], mean: &[f64], sigma: &[f64]) -> Vec<(f64, f64)> {
    const GRID: usize = 720;
    let density = |x: f64| -> f64 {
        let mut f = 0.0;
        for ((wi, m), s) in w.iter().zip(mean).zip(sigma) {
            let s = s.max(1e-6);
            for k in -2..=2 {
                let d = x - m + 2.0 * PI * k as f64;
                f += wi * (-0.5 * (d / s).powi(2)).exp() / s;
            }
        }
        f
    };
    let xs: Vec<f64> = (0..GRID).map(|i| 2.0 * PI * i as f64 / GRID as f64).collect();
    let f: Vec<f64> = xs.iter().map(|&x| density(x)).collect();
    let top = f.iter().copied().fold(0.0, f64::max);
    let mut peaks: Vec<usize> = (0..GRID)
        .filter(|&i| {
            let (a, b) = (f[(i + GRID - 1) % GRID], f[(i + 1) % GRID]);
            f[i] >= a && f[i] > b && f[i] >= 0.1 * top
        })
        .collect();
    peaks.sort_by(|&a, &b| f[b].total_cmp(&f[a]));
    // The lowest density on the shorter arc between two grid points.
    let dip = |a: usize, b: usize| -> f64 {
        let fwd = (b + GRID - a) % GRID;
        let (from, len) = if fwd <= GRID / 2 { (a, fwd) } else { (b, GRID - fwd) };
        (0..=len).map(|j| f[(from + j) % GRID]).fold(f64::INFINITY, f64::min)
    };
    let mut kept: Vec<usize> = Vec::new();
    for p in peaks {
        if kept.iter().all(|&q| dip(p, q) < 0.5 * f[p]) {
            kept.push(p);
        }
    }
    let mass = |centre: f64| -> f64 {
        let mut m = 0.0;
        for ((wi, mu), _) in w.iter().zip(mean).zip(sigma) {
            if wrap_pi(mu - centre).abs() <= 0.5 * PI {
                m += wi;
            }
        }
        m
    };
    kept.into_iter().map(|i| (xs[i], mass(xs[i]))).collect()
}

/// The Gaussian sum (module notes): the reported pass, the answer and the diagnostics, or a
/// refusal naming the modes.
pub fn align_wide(
    log: &ImuLog,
    cfg: &AlignConfig,
    coarse: &CoarseResult,
    start: &PassStart,
) -> CoreResult<WideOutcome> {
    let n = COMPONENTS;
    let sigma_c = PI / n as f64;
    let delta = |i: usize| 2.0 * PI * i as f64 / n as f64;
    let comps: Vec<Component> = (0..n)
        .into_par_iter()
        .map(|i| {
            let fine = with_heading_prior(&cfg.fine, coarse, delta(i), sigma_c, true);
            component(log, cfg, &fine, &turned(start, delta(i)))
        })
        .collect::<CoreResult<_>>()?;
    let w = weights(&comps.iter().map(|c| c.log_likelihood).collect::<Vec<_>>());
    let heaviest = (0..n).max_by(|&a, &b| w[a].total_cmp(&w[b])).unwrap_or(0);
    let mix = |pick: &dyn Fn(&Component) -> Angles| -> Angles {
        let col = |j: usize| -> (Vec<f64>, Vec<f64>) { comps.iter().map(|c| (pick(c).0[j], pick(c).1[j])).unzip() };
        let (mh, sh) = col(0);
        let (h, s) = circular_mixture(&w, &mh, &sh);
        let mut out = ([h, 0.0, 0.0], [s, 0.0, 0.0]);
        for j in 1..3 {
            let (m, s) = col(j);
            (out.0[j], out.1[j]) = linear_mixture(&w, &m, &s);
        }
        out
    };
    let imu = mix(&|c: &Component| c.imu);
    let (heads, sigmas): (Vec<f64>, Vec<f64>) = comps.iter().map(|c| (c.imu.0[0], c.imu.1[0])).unzip();
    let found = modes(&w, &heads, &sigmas);
    let effective = 1.0 / w.iter().map(|x| x * x).sum::<f64>();
    let mut diagnostics: Diagnostics = vec![
        ("wide_heading_components", n as f64),
        ("wide_heading_effective_components", effective),
        ("wide_heading_max_weight", w[heaviest]),
        ("wide_heading_mixture_sigma_rad", imu.1[0]),
        ("wide_heading_modes", found.len() as f64),
    ];
    if found.len() > 1 || imu.1[0] > WIDE_SIGMA_MAX {
        let listed: Vec<String> =
            found.iter().map(|(h, m)| format!("{:.0} deg ({:.0} %)", h.to_degrees(), 100.0 * m)).collect();
        let why = if found.len() > 1 {
            format!("stays multimodal, modes at {}", listed.join(", "))
        } else {
            format!(
                "is {:.0} deg wide (1-sigma), beyond the {:.0} deg it is reported to",
                imu.1[0].to_degrees(),
                WIDE_SIGMA_MAX.to_degrees()
            )
        };
        return Err(CoreError::data(
            "coarse alignment",
            format!(
                "heading 1-sigma {} after a {:.0} s window at latitude {:.2} deg, and the Gaussian sum of {n} fine \
                 filters over the whole circle {why}: the heading is not determined; use a longer log, a scheme that \
                 turns, or a better gyro",
                coarse_sigma_text(coarse.sigma_heading),
                coarse.duration,
                cfg.site.lat.to_degrees(),
            ),
        ));
    }
    if imu.1[0] <= REFINE_SIGMA {
        // Narrow: the linear filter again from the mixture's mean (the heaviest component's end
        // turned to it), with the mixture's σ ×3 as its prior for the same reason as the coarse
        // hand-over (the sum read the same log).
        let k = &comps[heaviest];
        let from = turned(
            &PassStart { c_pn: k.end.c_pn, v_n: k.end.v_n, corrections: k.end.corrections },
            wrap_pi(imu.0[0] - k.imu.0[0]),
        );
        let mut refine = cfg.clone();
        refine.fine = with_heading_prior(
            &cfg.fine,
            coarse,
            delta(heaviest),
            COARSE_PRIOR_SCALE * imu.1[0].max(super::COARSE_SIGMA_LINEAR / COARSE_PRIOR_SCALE),
            false,
        );
        refine.fine.passes = refine.fine.passes.max(3);
        let end = run_passes(log, &refine, &from, 1)?;
        diagnostics.push(("wide_heading_refined", 1.0));
        return Ok(WideOutcome { end, answer: None, diagnostics });
    }
    diagnostics.push(("wide_heading_refined", 0.0));
    let carrier = comps[heaviest].carrier.is_some().then(|| mix(&|c: &Component| c.carrier.unwrap_or(c.imu)));
    let estimates = mixture_estimates(&w, &comps);
    // The heaviest component again with the configured history interval, for the history and
    // the monitors' findings the result reports.
    let report_cfg = with_heading_prior(&cfg.fine, coarse, delta(heaviest), sigma_c, false);
    let end = {
        let kf = new_filter(&report_cfg, log.theta.is_some())?;
        run_pass(log, &cfg.site, &report_cfg, &turned(start, delta(heaviest)), false, kf)?
    };
    Ok(WideOutcome { end, answer: Some(WideAnswer { imu, carrier, estimates }), diagnostics })
}

/// Every estimated sensor error as the mixture's mean and σ (component layouts are equal).
fn mixture_estimates(w: &[f64], comps: &[Component]) -> Vec<Estimate> {
    let first = &comps[0].estimates;
    first
        .iter()
        .enumerate()
        .map(|(b, e)| {
            let (value, sigma) = (0..e.value.len())
                .map(|j| {
                    let v: Vec<f64> = comps.iter().map(|c| c.estimates[b].value[j]).collect();
                    let s: Vec<f64> = comps.iter().map(|c| c.estimates[b].sigma[j]).collect();
                    linear_mixture(w, &v, &s)
                })
                .unzip();
            Estimate { name: e.name, value, sigma }
        })
        .collect()
}

impl WideAnswer {
    /// Put the mixture's answer into the result: attitudes rebuilt from the mixture's angles,
    /// their σ the mixture's (the quantisation and encoder variances added to the heading as in
    /// the linear path), φ's covariance with the mixture's heading variance, and the estimates.
    pub fn apply(
        &self,
        imu: &mut AttitudeEstimate,
        carrier: Option<&mut AttitudeEstimate>,
        p_phi: &mut Matrix3<f64>,
        estimates: &mut Vec<Estimate>,
        quant_var: f64,
        enc_var: f64,
    ) {
        let set = |est: &mut AttitudeEstimate, a: &Angles, extra: f64| {
            let (h, p, r) = (a.0[0], a.0[1], a.0[2]);
            est.c_n = dcm_from_heading_pitch_roll(h, p, r);
            (est.heading, est.pitch, est.roll) = heading_pitch_roll_from_dcm(&est.c_n);
            est.sigma = [(a.1[0] * a.1[0] + extra).sqrt(), a.1[1], a.1[2]];
        };
        set(imu, &self.imu, quant_var);
        if let (Some(c), Some(a)) = (carrier, &self.carrier) {
            set(c, a, quant_var + enc_var);
        }
        for j in 0..2 {
            p_phi[(2, j)] = 0.0;
            p_phi[(j, 2)] = 0.0;
        }
        p_phi[(2, 2)] = self.imu.1[0] * self.imu.1[0];
        estimates.clone_from(&self.estimates);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Weights from log-likelihoods: a difference of ln 3 is a 3:1 ratio, whatever the offset
    /// (−1e6, where exp alone underflows; ln 3 is stored there to an ulp of 1e6, 1.2e-10, so the
    /// ratio to ~4e-10).
    #[test]
    fn weights_are_likelihood_ratios() {
        let w = weights(&[-1e6, -1e6 + 3f64.ln(), -1e6 - 800.0]);
        assert!((w[1] / w[0] - 3.0).abs() < 1e-9, "{w:?}");
        assert!(w[2] < 1e-300 && (w.iter().sum::<f64>() - 1.0).abs() < 1e-15);
    }

    /// Two equal components at ±179° mean 180°, not 0°; their spread is ±1° about it.
    #[test]
    fn mixture_mean_wraps_at_180() {
        let (m, s) = circular_mixture(&[0.5, 0.5], &[179f64.to_radians(), -179f64.to_radians()], &[0.0, 0.0]);
        assert!((m - PI).abs() < 1e-12, "{}", m.to_degrees());
        assert!((s - 1f64.to_radians()).abs() < 1e-12);
        // And about 0: 359° and 1° mean 0° (wrapped into [0, 2π)).
        let (m, _) = circular_mixture(&[0.5, 0.5], &[359f64.to_radians(), 1f64.to_radians()], &[0.1, 0.1]);
        assert!(wrap_pi(m).abs() < 1e-12, "{}", m.to_degrees());
    }

    /// The mixture variance of two point masses of weight ½ at ±a is a²; with σ, a² + σ².
    #[test]
    fn mixture_variance_adds_spread_and_width() {
        let a = 0.3;
        let (_, s) = circular_mixture(&[0.5, 0.5], &[1.0 - a, 1.0 + a], &[0.2, 0.2]);
        assert!((s * s - (a * a + 0.04)).abs() < 1e-12);
    }

    /// Two separated narrow components are two modes; two overlapping ones (spacing σ) one.
    #[test]
    fn modes_tell_separated_from_overlapping() {
        let two = modes(&[0.6, 0.4], &[0.5, 0.5 + PI], &[0.1, 0.1]);
        assert_eq!(two.len(), 2, "{two:?}");
        assert!((two[0].0 - 0.5).abs() < 0.01 && (two[0].1 - 0.6).abs() < 1e-12);
        let one = modes(&[0.5, 0.5], &[0.5, 0.6], &[0.1, 0.1]);
        assert_eq!(one.len(), 1, "{one:?}");
    }
}
