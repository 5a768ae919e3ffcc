//! The coarse stage's σ is honest: Monte Carlo of the coarse error against its own σ_heading
//! and σ_level for a still IMU, a two-position scheme whose move falls inside the window and the
//! improved scheme (c); 20 s and 120 s windows; latitude 0°–89.5°.
//!
//! Truth model = the estimate's model: white ARW 0.001 °/√h, VRW 10 µg/√Hz and run-to-run
//! constant biases of exactly the priors (0.02 °/h, 50 µg per axis), so the estimator's
//! first-order covariance is the true one and RMS/σ must lie in the two-sided 99% χ² band of
//! n runs (Wilson–Hilferty, `common::chi_ratio_band`): n = 100 → [0.80, 1.23] for heading, the
//! pooled pitch and roll (2n = 200 values) → [0.86, 1.15]. A σ 1.8× too large (the old
//! estimate) fails the lower edge. Seeds are fixed per case (reported on failure). Cases with
//! σ_heading above 5° are left out: there the small-angle model the σ is built on no longer
//! holds (the alignment raises `coarse_sigma_large` for them instead).

mod common;
use common::*;
use nalgebra::Vector3;
use rotalign_core::align::coarse::coarse_align;
use rotalign_core::attitude::{dcm_from_heading_pitch_roll, heading_pitch_roll_from_dcm, wrap_pi};
use rotalign_core::earth::Site;
use rotalign_core::montecarlo::{run_seed, TurnOnSpread};
use rotalign_core::scheme::{Scheme, SchemeKind, SchemeParams};
use rotalign_core::sensor::{apply, SensorModel};
use rotalign_core::truth::{true_attitude_pn, Carrier};
use rotalign_core::units::*;

const RUNS: u64 = 100;

fn two_position_early() -> Scheme {
    // Dwell 30 s, 180° move, dwell: the move is inside both windows' reach (120 s).
    let mut p = SchemeParams::paper();
    p.dwell = 30.0;
    Scheme::builtin(SchemeKind::TwoPosition, &p).unwrap()
}

#[test]
fn coarse_sigma_is_consistent_with_monte_carlo() {
    let mut sensor = SensorModel::ideal();
    sensor.gyro.white = [0.001 * DEG_PER_SQRT_HOUR; 3];
    sensor.accel.white = [10.0 * MICRO_G_PER_SQRT_HZ; 3];
    let spread = TurnOnSpread { gyro_bias: [0.02 * DEG_PER_HOUR; 3], accel_bias: [50.0 * MICRO_G; 3] };
    let (lo_h, hi_h) = chi_ratio_band(RUNS as usize, Z99);
    let (lo_l, hi_l) = chi_ratio_band(2 * RUNS as usize, Z99);
    let schemes = [
        ("static", scheme(SchemeKind::Static)),
        ("two-position", two_position_early()),
        ("improved", scheme(SchemeKind::Improved)),
    ];
    let mut case = 0u64;
    let mut checked = 0;
    for (name, s) in &schemes {
        for lat in [0.0, 39.9, 80.0, 89.5] {
            let site = Site::new(lat * DEG, 50.0).unwrap();
            let car = Carrier { site, c_bn: dcm_from_heading_pitch_roll(30.0 * DEG, 1.0 * DEG, -DEG) };
            let truth_log = truth(s, &car, 120.0, 100.0);
            let (ht, pt, rt) = heading_pitch_roll_from_dcm(&true_attitude_pn(s, &car, truth_log.t_start));
            let mut cfg = theory_align(lat);
            for w in [20.0, 120.0] {
                case += 1;
                let base_seed = 1000 + case;
                cfg.coarse.duration = w;
                let (mut eh, mut sh, mut el, mut sl) = (0.0, 0.0, 0.0, 0.0);
                let mut small_angle = true;
                for i in 0..RUNS {
                    let seed = run_seed(base_seed, i);
                    let mut log = truth_log.clone();
                    apply(&spread.draw(&sensor, seed), seed, &mut log).unwrap();
                    let r = coarse_align(&log, &cfg.site, &cfg.coarse, &Vector3::zeros()).unwrap();
                    small_angle &= r.sigma_heading < 5.0 * DEG;
                    let (h, p, rl) = heading_pitch_roll_from_dcm(&r.c_pn_start);
                    eh += wrap_pi(h - ht).powi(2);
                    sh += r.sigma_heading.powi(2);
                    el += (p - pt).powi(2) + wrap_pi(rl - rt).powi(2);
                    sl += 2.0 * r.sigma_level.powi(2);
                }
                if !small_angle {
                    continue;
                }
                checked += 1;
                let (rh, rl) = ((eh / sh).sqrt(), (el / sl).sqrt());
                let what = format!("{name} lat {lat} window {w} s (base seed {base_seed})");
                println!(
                    "{what}: heading RMS/σ {rh:.3} (σ {:.1}\"), level RMS/σ {rl:.3} (σ {:.2}\")",
                    (sh / RUNS as f64).sqrt() / ARCSEC,
                    (sl / (2 * RUNS) as f64).sqrt() / ARCSEC
                );
                assert!(rh > lo_h && rh < hi_h, "{what}: heading RMS/σ {rh:.3} outside [{lo_h:.3}, {hi_h:.3}]");
                assert!(rl > lo_l && rl < hi_l, "{what}: level RMS/σ {rl:.3} outside [{lo_l:.3}, {hi_l:.3}]");
            }
        }
    }
    // Beyond the small-angle limit: 89.5° for the still and two-position IMU (σ ≈ 10° even at
    // 120 s, the gyro bias being unmodulated) and for scheme (c) at 20 s. 19 cases remain.
    assert!(checked >= 19, "only {checked} cases checked");
}

/// At high latitude the heading information falls as cos L, and σ must follow: for the
/// noise- and bias-limited static case every term of σ_heading scales as 1/cos L except the
/// tan L·∇/g one, so σ(80°)·cos 80° and σ(0°) agree to that term.
#[test]
fn heading_sigma_follows_cos_latitude() {
    let s = scheme(SchemeKind::Improved);
    let mut out = Vec::new();
    for lat in [0.0, 80.0] {
        let car = carrier(lat, 0.0);
        let log = truth(&s, &car, 61.0, 100.0);
        let cfg = theory_align(lat);
        let r = coarse_align(&log, &cfg.site, &cfg.coarse, &Vector3::zeros()).unwrap();
        out.push(r.sigma_heading);
    }
    let scaled = out[1] * (80.0 * DEG).cos();
    // Modulated scheme: the ∇ term is estimated, so it is small; allow 10%.
    assert!((scaled / out[0] - 1.0).abs() < 0.1, "σ(0°) {}\", σ(80°)·cos80° {}\"", out[0] / ARCSEC, scaled / ARCSEC);
}

/// The analytic (still IMU) method's classical estimate against Monte Carlo, same truth and
/// band as above: static IMU, 60 s and 120 s, 0°–80°.
#[test]
fn analytic_sigma_is_consistent_with_monte_carlo() {
    use rotalign_core::align::coarse::CoarseMethod;
    let mut sensor = SensorModel::ideal();
    sensor.gyro.white = [0.001 * DEG_PER_SQRT_HOUR; 3];
    sensor.accel.white = [10.0 * MICRO_G_PER_SQRT_HZ; 3];
    let spread = TurnOnSpread { gyro_bias: [0.02 * DEG_PER_HOUR; 3], accel_bias: [50.0 * MICRO_G; 3] };
    let (lo_h, hi_h) = chi_ratio_band(RUNS as usize, Z99);
    let (lo_l, hi_l) = chi_ratio_band(2 * RUNS as usize, Z99);
    let s = scheme(SchemeKind::Static);
    let mut case = 0;
    for lat in [0.0, 39.9, 80.0] {
        let car = carrier(lat, 30.0);
        let truth_log = truth(&s, &car, 120.0, 100.0);
        let (ht, pt, rt) = heading_pitch_roll_from_dcm(&true_attitude_pn(&s, &car, truth_log.t_start));
        let mut cfg = theory_align(lat);
        cfg.coarse.method = CoarseMethod::Analytic;
        for w in [60.0, 120.0] {
            case += 1;
            cfg.coarse.duration = w;
            let (mut eh, mut sh, mut el, mut sl) = (0.0, 0.0, 0.0, 0.0);
            for i in 0..RUNS {
                let seed = run_seed(2000 + case, i);
                let mut log = truth_log.clone();
                apply(&spread.draw(&sensor, seed), seed, &mut log).unwrap();
                let r = coarse_align(&log, &cfg.site, &cfg.coarse, &Vector3::zeros()).unwrap();
                let (h, p, rl) = heading_pitch_roll_from_dcm(&r.c_pn_start);
                eh += wrap_pi(h - ht).powi(2);
                sh += r.sigma_heading.powi(2);
                el += (p - pt).powi(2) + wrap_pi(rl - rt).powi(2);
                sl += 2.0 * r.sigma_level.powi(2);
            }
            let (rh, rl) = ((eh / sh).sqrt(), (el / sl).sqrt());
            println!("analytic lat {lat} window {w} s: heading RMS/σ {rh:.3}, level RMS/σ {rl:.3}");
            assert!(rh > lo_h && rh < hi_h, "analytic lat {lat} {w} s: heading RMS/σ {rh:.3}");
            assert!(rl > lo_l && rl < hi_l, "analytic lat {lat} {w} s: level RMS/σ {rl:.3}");
        }
    }
}
