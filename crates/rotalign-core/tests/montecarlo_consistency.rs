//! Monte Carlo statistical consistency: when the simulated sensor is the filter's model (white
//! ARW/VRW, run-to-run constant biases with the prior's σ), the RMS of the final heading error
//! over N runs must lie inside the two-sided 99% χ² band of the filter's own σ. Fixed seeds.

mod common;
use common::*;
use rotalign_core::montecarlo::{run, McResult};
use rotalign_core::scheme::SchemeKind;
use rotalign_core::units::*;
use std::sync::atomic::AtomicUsize;

const RUNS: usize = 60;

fn study(kind: SchemeKind, seed: u64, tweak: impl Fn(&mut rotalign_core::montecarlo::Scenario)) -> McResult {
    let mut sc = matched_study(kind, seed);
    tweak(&mut sc);
    run(&sc, 0, RUNS, &AtomicUsize::new(0)).unwrap()
}

#[test]
fn chi_square_band_itself() {
    // Tabulated χ² quantiles for 50 degrees of freedom: 27.991 (0.005) and 79.490 (0.995).
    let (lo, hi) = chi_ratio_band(50, Z99);
    assert!((lo * lo * 50.0 - 27.991).abs() < 0.1 && (hi * hi * 50.0 - 79.490).abs() < 0.2, "{lo} {hi}");
}

#[test]
fn heading_rms_inside_the_99_percent_band_of_sigma() {
    let (lo, hi) = chi_ratio_band(RUNS, Z99);
    for (kind, seed) in [(SchemeKind::Static, 11), (SchemeKind::TwoPosition, 12), (SchemeKind::Improved, 13)] {
        let r = study(kind, seed, |_| {});
        let (rms, sigma) = (r.rms()[0], r.mean_sigma()[0]);
        let ratio = rms / sigma;
        assert!(
            ratio > lo && ratio < hi,
            "{}: RMS {:.1}\" σ {:.1}\" ratio {ratio:.3} outside [{lo:.3}, {hi:.3}]",
            kind.name(),
            rms / ARCSEC,
            sigma / ARCSEC
        );
        // Level too (tilt errors are estimated, not bias-limited, under rotation).
        for axis in [1, 2] {
            let ratio = r.rms()[axis] / r.mean_sigma()[axis];
            assert!(ratio > lo && ratio < hi, "{} axis {axis}: ratio {ratio:.3}", kind.name());
        }
    }
}

#[test]
fn multi_pass_is_not_better_than_the_information_allows() {
    // docs/theory.md §2.6: three passes over the same 480 s cannot beat the single-pass σ (53.5"),
    // nor the 49" CRB: their RMS must not fall below the lower 99% band of the single-pass σ.
    let (lo, hi) = chi_ratio_band(RUNS, Z99);
    let single = study(SchemeKind::Improved, 21, |_| {});
    let three = study(SchemeKind::Improved, 21, |sc| sc.align.fine.passes = 3);
    let sigma1 = single.mean_sigma()[0];
    let ratio = three.rms()[0] / sigma1;
    assert!(
        ratio > lo,
        "3-pass RMS {:.1}\" significantly below the single-pass σ {:.1}\"",
        three.rms()[0] / ARCSEC,
        sigma1 / ARCSEC
    );
    assert!(ratio < hi, "3-pass RMS {:.1}\" too large", three.rms()[0] / ARCSEC);
    // The reported σ stays the single-pass one (honest covariance).
    assert!((three.mean_sigma()[0] / sigma1 - 1.0).abs() < 0.01);
}

#[test]
fn coarse_estimate_is_honest() {
    // The coarse i0 stage over 60 s: its error estimate must cover the actual scatter (RMS below
    // the upper 99% band of the estimate) and be of arcminute size.
    let (_, hi) = chi_ratio_band(RUNS, Z99);
    for kind in [SchemeKind::Improved, SchemeKind::Static] {
        let r = study(kind, 31, |_| {});
        let n = r.runs.len() as f64;
        let rms = (r.runs.iter().map(|o| o.coarse_error[0].powi(2)).sum::<f64>() / n).sqrt();
        let est = (r.runs.iter().map(|o| o.coarse_sigma[1].powi(2)).sum::<f64>() / n).sqrt();
        assert!(rms < hi * est, "{}: coarse RMS {:.0}\" > estimate {:.0}\"", kind.name(), rms / ARCSEC, est / ARCSEC);
        assert!(est < 20.0 * ARCMIN, "{}: estimate {:.1}'", kind.name(), est / ARCMIN);
    }
}

#[test]
fn runs_do_not_depend_on_batching_or_threads() {
    let sc = matched_study(SchemeKind::Improved, 5);
    let all = run(&sc, 0, 8, &AtomicUsize::new(0)).unwrap();
    let tail = run(&sc, 5, 3, &AtomicUsize::new(0)).unwrap();
    assert_eq!(&all.runs[5..], &tail.runs[..]);
    // Different runs draw different errors.
    assert_ne!(all.runs[0].imu_error, all.runs[1].imu_error);
}
