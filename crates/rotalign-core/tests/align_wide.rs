//! A heading beyond the linear filter's range (issue #14, Build 5): the Gaussian sum of the fine
//! filter over the whole circle (`align::wide`) instead of a refusal.
//!
//! Physics checked: on an exact log the components' innovation likelihoods follow the closed
//! form of a still IMU's Earth-rate information; the mixture's mean wraps at ±180°; on a small
//! seeded Monte Carlo of a tactical MEMS at 70° (static: a wide answer; two-position: refined
//! by the linear filter after the sum) heading RMS/σ lies in the 99 % χ² band; a log inside the
//! linear range does not take the wide path.

mod common;
use common::*;
use nalgebra::Vector3;
use rotalign_core::align::{AlignConfig, HeadingPrior, COARSE_SIGMA_WIDE};
use rotalign_core::attitude::wrap_pi;
use rotalign_core::earth::{Site, OMEGA_IE};
use rotalign_core::montecarlo::{run, McResult, Scenario, TurnOnSpread};
use rotalign_core::pipeline::align;
use rotalign_core::scheme::SchemeKind;
use rotalign_core::sensor::SensorModel;
use rotalign_core::truth::TruthConfig;
use rotalign_core::units::*;
use std::f64::consts::PI;
use std::sync::atomic::AtomicUsize;

const GYRO_BIAS: f64 = 3.0 * DEG_PER_HOUR;

/// The `mems` preset's random terms and turn-on biases (3 °/h, 0.15 °/√h, 1 mg, 100 µg/√Hz)
/// with the matched 12-state tuning, the heading prior from the coarse stage.
fn mems_align(lat: f64) -> AlignConfig {
    let mut a = theory_align(lat);
    a.heading_prior = HeadingPrior::FromCoarse;
    a.coarse.gyro_white = 0.15 * DEG_PER_SQRT_HOUR;
    a.coarse.accel_white = 100.0 * MICRO_G_PER_SQRT_HZ;
    a.coarse.gyro_bias = GYRO_BIAS;
    a.coarse.accel_bias = 1000.0 * MICRO_G;
    a.fine.noise.gyro_white = [0.15 * DEG_PER_SQRT_HOUR; 3];
    a.fine.noise.accel_white = [100.0 * MICRO_G_PER_SQRT_HZ; 3];
    a.fine.sigma_gyro_bias = [GYRO_BIAS; 3];
    a.fine.sigma_accel_bias = [1000.0 * MICRO_G; 3];
    a
}

fn mems_study(kind: SchemeKind, lat: f64, heading_deg: f64, rate_hz: f64, seed: u64) -> Scenario {
    let mut sensor = SensorModel::ideal();
    sensor.gyro.white = [0.15 * DEG_PER_SQRT_HOUR; 3];
    sensor.accel.white = [100.0 * MICRO_G_PER_SQRT_HZ; 3];
    let car = carrier(lat, heading_deg);
    Scenario {
        scheme: scheme(kind),
        carrier: car,
        sea: rotalign_core::sea::SeaState::default(),
        truth: TruthConfig::new(rate_hz, 480.0, Vector3::zeros()).unwrap(),
        sensor,
        turn_on: TurnOnSpread { gyro_bias: [GYRO_BIAS; 3], accel_bias: [1000.0 * MICRO_G; 3] },
        align: mems_align(lat),
        seed,
    }
}

fn diag(d: &[(&'static str, f64)], name: &str) -> Option<f64> {
    d.iter().find(|(n, _)| *n == name).map(|(_, v)| *v)
}

/// Exact log, still MEMS at 70°: the coarse heading is exact, so component 0 holds the truth.
/// A component δ off explains the horizontal Earth rate Ω_h(sin δ, cos δ − 1) it does not expect
/// by the gyro bias (σ_ε) and, east, its own heading prior (σ_c = 15°): its log-likelihood is
/// lower by (Ω_h sin δ)²/2(σ_ε² + Ω_h²σ_c²) + (Ω_h(1 − cos δ))²/2σ_ε² (a 2-D Gaussian of the
/// tilt rate; the still IMU sees nothing else of the heading). The heaviest weight of the sum is
/// that closed form's, within 5 % (the filter also carries the white noise's and the level's
/// small share, 2 % of the log-likelihood at 180° on this log); the mixture's mean is the truth.
#[test]
fn weights_follow_the_earth_rate_likelihood_on_an_exact_log() {
    let lat = 70.0;
    let sc = mems_study(SchemeKind::Static, lat, 30.0, 50.0, 1);
    let log = rotalign_core::truth::generate(&sc.scheme, &sc.carrier, &sc.truth);
    let res = align(&log, &sc.align).unwrap();
    assert!(res.coarse.sigma_heading > COARSE_SIGMA_WIDE);
    let n = diag(&res.diagnostics, "wide_heading_components").expect("the wide formulation") as usize;
    let omega_h = OMEGA_IE * (lat * DEG).cos();
    let (se2, sc2) = (GYRO_BIAS * GYRO_BIAS, (PI / n as f64).powi(2));
    let ll: Vec<f64> = (0..n)
        .map(|i| {
            let d = 2.0 * PI * i as f64 / n as f64;
            -(omega_h * d.sin()).powi(2) / (2.0 * (se2 + omega_h * omega_h * sc2))
                - (omega_h * (1.0 - d.cos())).powi(2) / (2.0 * se2)
        })
        .collect();
    let sum: f64 = ll.iter().map(|l| l.exp()).sum();
    let w0 = 1.0 / sum;
    let got = diag(&res.diagnostics, "wide_heading_max_weight").unwrap();
    println!("heaviest weight {got:.4}, closed form {w0:.4}; heading σ {:.1}°", res.imu.sigma[0] / DEG);
    assert!((got / w0 - 1.0).abs() < 0.05, "weight {got:.4} against {w0:.4}");
    assert!(wrap_pi(res.imu.heading - 30.0 * DEG).abs() < 1.0 * DEG, "heading {:.2}°", res.imu.heading / DEG);
    assert_eq!(diag(&res.diagnostics, "wide_heading_refined"), Some(0.0));
}

/// The same exact log with the IMU at 180°: the components straddle ±180°, and the mixture's
/// mean must be 180° (a linear mean of headings in [0, 360°) would give ~180° only by luck of the
/// weights; of headings in (−180°, 180°], about 0°).
#[test]
fn mixture_mean_wraps_at_180() {
    for h in [180.0, 179.0, -179.0] {
        let sc = mems_study(SchemeKind::Static, 70.0, h, 50.0, 1);
        let log = rotalign_core::truth::generate(&sc.scheme, &sc.carrier, &sc.truth);
        let res = align(&log, &sc.align).unwrap();
        assert!(diag(&res.diagnostics, "wide_heading_components").is_some());
        let err = wrap_pi(res.imu.heading - h * DEG);
        assert!(err.abs() < 1.0 * DEG, "true {h}°: heading {:.2}°", res.imu.heading / DEG);
        assert!((0.0..2.0 * PI).contains(&res.imu.heading));
    }
}

fn runs_of(sc: &Scenario, count: usize) -> (McResult, usize) {
    let mut ok = Vec::new();
    let mut refused = 0;
    for i in 0..count {
        match run(sc, i, 1, &AtomicUsize::new(0)) {
            Ok(r) => ok.extend(r.runs),
            Err(_) => refused += 1,
        }
    }
    (McResult { history_t: Vec::new(), runs: ok }, refused)
}

/// Seeded Monte Carlo, 30 runs each, MEMS at 70° (coarse σ 37°, refused before): heading,
/// pitch and roll RMS/σ in the two-sided 99 % χ² band of the runs. The band assumes Gaussian
/// errors of a common σ; the still case's posterior is a von Mises-like density whose width
/// follows each run's bias (σ 20°–90°), but RMS/RMS-σ of a calibrated posterior still has mean 1
/// (E e² = E σ²) and a spread no wider than the Gaussian's for this bounded error, so the band is
/// the test. A refusal is honest only when the data leave the heading flat (a still IMU whose
/// bias cancels the horizontal Earth rate to a quarter: P ≈ 0.6 % a run), so at most one of 30.
#[test]
fn mems_at_70_deg_is_answered_within_its_sigma() {
    let (lo, hi) = chi_ratio_band(30, Z99);
    for (kind, seed) in [(SchemeKind::Static, 70), (SchemeKind::TwoPosition, 71)] {
        let sc = mems_study(kind, 70.0, 30.0, 50.0, seed);
        let (res, refused) = runs_of(&sc, 30);
        let (rms, sig) = (res.rms(), res.mean_sigma());
        let ratio: Vec<f64> = (0..3).map(|j| rms[j] / sig[j]).collect();
        println!(
            "{kind:?} 70°: {} runs (seed {seed}), {refused} refused; heading RMS {:.2}° σ {:.2}°, RMS/σ h/p/r {:.2}/{:.2}/{:.2}, band [{lo:.2}, {hi:.2}]",
            res.runs.len(), rms[0] / DEG, sig[0] / DEG, ratio[0], ratio[1], ratio[2]
        );
        assert!(refused <= 1, "{kind:?}: {refused} refused");
        for (j, r) in ratio.iter().enumerate() {
            assert!(*r > lo && *r < hi, "{kind:?} axis {j}: RMS/σ {r:.2} outside [{lo:.2}, {hi:.2}]");
        }
    }
}

/// A log inside the linear range (the §7 FOG tuning, MEMS at 45° with coarse σ 18°) never takes
/// the wide path: no `wide_heading_*` diagnostic.
#[test]
fn a_log_inside_the_linear_range_does_not_take_the_wide_path() {
    let sc = mems_study(SchemeKind::Static, 45.0, 30.0, 50.0, 3);
    let log = rotalign_core::truth::generate(&sc.scheme, &sc.carrier, &sc.truth);
    let res = align(&log, &sc.align).unwrap();
    assert!(res.coarse.sigma_heading < COARSE_SIGMA_WIDE);
    assert!(res.diagnostics.iter().all(|(n, _)| !n.starts_with("wide_")));
    let s = scheme(SchemeKind::Improved);
    let mut cfg = theory_align(39.9);
    cfg.heading_prior = HeadingPrior::FromCoarse;
    cfg.site = Site::new(39.9 * DEG, 50.0).unwrap();
    let res = align(&truth(&s, &carrier(39.9, 0.0), 120.0, 50.0), &cfg).unwrap();
    assert!(res.diagnostics.iter().all(|(n, _)| !n.starts_with("wide_")));
}

/// A still MEMS at 89.5° for 20 s: Ω cos L = 0.13 °/h against a 3 °/h bias, so the components'
/// likelihoods differ by κ = (Ω_h/σ_ε)² ≈ 0.002 round the circle: the weights are flat, the
/// mixture's σ is the circle's (~104°), and the alignment is refused, naming the Gaussian sum
/// and the fix, with no result.
#[test]
fn a_flat_heading_is_refused_with_the_fix() {
    let mut sc = mems_study(SchemeKind::Static, 89.5, 0.0, 50.0, 4);
    sc.truth = TruthConfig::new(50.0, 20.0, Vector3::zeros()).unwrap();
    sc.align.coarse.duration = 10.0;
    let log = rotalign_core::truth::generate(&sc.scheme, &sc.carrier, &sc.truth);
    let msg = align(&log, &sc.align).unwrap_err().to_string();
    assert!(msg.contains("Gaussian sum") && msg.contains("not determined") && msg.contains("longer log"), "{msg}");
}
