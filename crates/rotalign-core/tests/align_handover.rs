//! Hand-over from the coarse stage to the fine filter (issue #7): the fine filter's initial
//! heading σ is the coarse stage's own, so the final heading is consistent with its σ from the
//! equator to 89.5°; a coarse σ beyond the linear limit iterates the fine pass and raises
//! `coarse_sigma_large`; one beyond the linear range takes the Gaussian sum of `align::wide`.
//!
//! Monte Carlo truth = the filter's model (white ARW/VRW, turn-on biases of the priors), so the
//! final RMS/σ lies in the two-sided 99% χ² band of the runs (`common::chi_ratio_band`) and no
//! run is beyond 3.5σ (for 60 Gaussian draws P(any > 3.5σ) = 2.8%; seeds fixed). With the old
//! fixed 0.5° prior, 89.5° came out at 4.6σ (the prior was far tighter than the coarse error).

mod common;
use common::*;
use rotalign_core::align::{HeadingPrior, COARSE_SIGMA_LINEAR};
use rotalign_core::attitude::{heading_pitch_roll_from_dcm, wrap_pi};
use rotalign_core::earth::Site;
use rotalign_core::montecarlo::run;
use rotalign_core::pipeline::align;
use rotalign_core::scheme::SchemeKind;
use rotalign_core::truth::true_attitude_pn;
use rotalign_core::units::*;
use std::sync::atomic::AtomicUsize;

const RUNS: usize = 20;

#[test]
fn final_heading_is_consistent_from_the_equator_to_89_5() {
    let mut errs = Vec::new();
    for (k, lat) in [0.0, 39.9, 80.0, 89.5].into_iter().enumerate() {
        let mut sc = matched_study(SchemeKind::Improved, 500 + k as u64);
        sc.carrier.site = Site::new(lat * DEG, 50.0).unwrap();
        sc.align.site = sc.carrier.site;
        sc.align.coarse.duration = 120.0;
        sc.align.heading_prior = HeadingPrior::FromCoarse;
        let res = run(&sc, 0, RUNS, &AtomicUsize::new(0)).unwrap();
        for r in &res.runs {
            let z = r.imu_error[0] / r.imu_sigma[0];
            assert!(z.abs() < 3.5, "lat {lat} run {} (seed {}): heading {:.1}σ", r.index, r.seed, z);
            errs.push(z);
        }
        println!("lat {lat}: RMS heading σ {:.1}\"", res.mean_sigma()[0] / ARCSEC);
    }
    let n = errs.len();
    let ratio = (errs.iter().map(|z| z * z).sum::<f64>() / n as f64).sqrt();
    let (lo, hi) = chi_ratio_band(n, Z99);
    println!("pooled final heading RMS/σ {ratio:.3} over {n} runs, band [{lo:.3}, {hi:.3}]");
    assert!(ratio > lo && ratio < hi, "pooled RMS/σ {ratio:.3} outside [{lo:.3}, {hi:.3}]");
}

/// Ideal 20 s log, default 60 s window fitted to 10 s: the coarse σ (≈ 3.7°) is beyond the
/// linear limit, so the alignment iterates and says so; the exact data give an answer far
/// inside that σ (the old solve returned a heading 30° off with a 0.4° σ).
#[test]
fn short_ideal_log_iterates_and_raises_coarse_sigma_large() {
    let s = scheme(SchemeKind::Improved);
    let car = carrier(39.9, 30.0);
    let log = truth(&s, &car, 20.0, 100.0);
    let mut cfg = theory_align(39.9);
    cfg.coarse.duration = 10.0;
    cfg.heading_prior = HeadingPrior::FromCoarse;
    let res = align(&log, &cfg).unwrap();
    assert!(res.coarse.sigma_heading > COARSE_SIGMA_LINEAR);
    let f = res.findings.iter().find(|f| f.code == "coarse_sigma_large").expect("coarse_sigma_large");
    assert!((f.value("sigma_heading_rad").unwrap() - res.coarse.sigma_heading).abs() < 1e-12);
    let (h, _, _) = heading_pitch_roll_from_dcm(&res.imu.c_n);
    let (ht, _, _) = heading_pitch_roll_from_dcm(&true_attitude_pn(&s, &car, res.t_end));
    let z = wrap_pi(h - ht) / res.imu.sigma[0];
    assert!(z.abs() < 3.0, "heading error {:.1}\" = {z:.2}σ", wrap_pi(h - ht) / ARCSEC);
}

/// A coarse σ beyond the linear range (89.5° latitude, 10 s window: 325°) is no longer refused:
/// the Gaussian sum searches the circle. On this exact FOG log the 20 s still carry heading
/// information (Ω cos L = 0.13 °/h against a 0.02 °/h bias prior), so the answer is wide and its
/// σ covers the error; an explicit prior takes the responsibility and runs the linear filter.
/// (A log whose data leave the heading flat is refused: `tests/align_wide.rs`.)
#[test]
fn hopeless_coarse_sigma_takes_the_wide_path_unless_the_prior_is_given() {
    let s = scheme(SchemeKind::Improved);
    let car = carrier(89.5, 0.0);
    let log = truth(&s, &car, 20.0, 100.0);
    let mut cfg = theory_align(89.5);
    cfg.coarse.duration = 10.0;
    cfg.heading_prior = HeadingPrior::FromCoarse;
    let res = align(&log, &cfg).unwrap();
    assert!(res.diagnostics.iter().any(|(n, _)| *n == "wide_heading_components"));
    let c = res.carrier.expect("carrier");
    let z = wrap_pi(c.heading) / c.sigma[0];
    assert!(z.abs() < 3.0, "carrier heading {:.1}° = {z:.2}σ", c.heading.to_degrees());
    cfg.heading_prior = HeadingPrior::Given;
    let res = align(&log, &cfg).unwrap();
    assert!(res.diagnostics.iter().all(|(n, _)| !n.starts_with("wide_")));
}

/// The reported σ stays honest when the coarse σ is beyond the linear limit and the fine pass is
/// iterated: short logs (20 s at 39.9° with a 10 s coarse window, coarse σ ≈ 3.7°; 40 s at 80°
/// with 20 s, ≈ 2°), same truth model as above, pooled over both. The last of the three passes
/// starts from the earlier passes' attitude and sensor-error estimates but reports its own
/// single-pass covariance, so it is never over-confident (RMS/σ below the upper 99% edge) and
/// conservative by at most √passes (re-using the data three times cannot cut the error variance
/// by more than 3): RMS/σ above the lower edge / √3. Measured: 0.71.
#[test]
fn iterated_short_logs_stay_consistent() {
    use nalgebra::Vector3;
    use rotalign_core::truth::TruthConfig;
    let mut zs = Vec::new();
    for (k, (lat, dur, window)) in [(39.9, 20.0, 10.0), (80.0, 40.0, 20.0)].into_iter().enumerate() {
        let mut sc = matched_study(SchemeKind::Improved, 700 + k as u64);
        sc.carrier.site = Site::new(lat * DEG, 50.0).unwrap();
        sc.align.site = sc.carrier.site;
        sc.truth = TruthConfig::new(100.0, dur, Vector3::zeros()).unwrap();
        sc.align.coarse.duration = window;
        sc.align.heading_prior = HeadingPrior::FromCoarse;
        let res = run(&sc, 0, 2 * RUNS, &AtomicUsize::new(0)).unwrap();
        assert!(res.runs.iter().all(|r| r.coarse_sigma[1] > COARSE_SIGMA_LINEAR), "lat {lat}: not iterated");
        for r in &res.runs {
            let z = r.imu_error[0] / r.imu_sigma[0];
            assert!(z.abs() < 3.5, "lat {lat} {dur} s run {} (seed {}): heading {z:.1}σ", r.index, r.seed);
            zs.push(z);
        }
    }
    let n = zs.len();
    let ratio = (zs.iter().map(|z| z * z).sum::<f64>() / n as f64).sqrt();
    let (lo, hi) = chi_ratio_band(n, Z99);
    let lo = lo / 3f64.sqrt();
    println!("iterated short logs: RMS/σ {ratio:.3} over {n} runs, band [{lo:.3}, {hi:.3}]");
    assert!(ratio > lo && ratio < hi, "pooled RMS/σ {ratio:.3} outside [{lo:.3}, {hi:.3}]");
}
