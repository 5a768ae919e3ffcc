//! The aligner works unchanged across schemes, hemispheres, carrier headings and IMU start
//! angles: with white noise and constant biases of the tuning's size, every final heading error
//! is within 4σ of the filter's own σ (a 4σ miss has probability 6e-5 per case, so with fixed
//! seeds a failure is a bug, not luck), and σ itself depends only on the scheme and |L| — the
//! §1.3 bound has no heading or start-angle dependence and cos L is even in L.

mod common;
use common::*;
use nalgebra::Vector3;
use rotalign_core::align::EncoderAid;
use rotalign_core::attitude::{dcm_from_heading_pitch_roll, wrap_pi};
use rotalign_core::earth::Site;
use rotalign_core::pipeline::align;
use rotalign_core::scheme::{Scheme, SchemeKind, SchemeParams};
use rotalign_core::sensor::{apply, SensorModel};
use rotalign_core::truth::{generate, true_attitude_pn, Carrier, TruthConfig};
use rotalign_core::units::*;

fn noisy_sensor(i: usize) -> SensorModel {
    let mut m = SensorModel::ideal();
    m.gyro.white = [0.001 * DEG_PER_SQRT_HOUR; 3];
    m.accel.white = [10.0 * MICRO_G_PER_SQRT_HZ; 3];
    // A different constant bias pattern per case, within the prior (0.02 °/h, 50 µg).
    let s = |k: usize| if (i >> k) & 1 == 0 { 1.0 } else { -1.0 };
    m.gyro.bias = [0.015 * s(0) * DEG_PER_HOUR, 0.01 * s(1) * DEG_PER_HOUR, 0.02 * s(2) * DEG_PER_HOUR];
    m.accel.bias = [40.0 * s(1) * MICRO_G, -30.0 * s(2) * MICRO_G, 50.0 * s(0) * MICRO_G];
    m
}

/// (heading error, heading σ, pitch error, pitch σ) in arcsec.
fn case(kind: SchemeKind, lat: f64, heading: f64, theta0: f64, i: usize, encoder: bool) -> (f64, f64, f64, f64) {
    let mut p = SchemeParams::paper();
    p.theta_start = theta0 * DEG;
    if kind == SchemeKind::TwoPosition {
        p.dwell = 235.0;
    }
    let s = Scheme::builtin(kind, &p).unwrap();
    let car = Carrier {
        site: Site::new(lat * DEG, 10.0).unwrap(),
        c_bn: dcm_from_heading_pitch_roll(heading * DEG, 0.2 * DEG, -0.3 * DEG),
    };
    let mut log = generate(&s, &car, &TruthConfig::new(100.0, 480.0, Vector3::zeros()).unwrap());
    apply(&noisy_sensor(i), 1000 + i as u64, &mut log).unwrap();
    let mut cfg = theory_align(lat);
    if encoder {
        cfg.fine.encoder = EncoderAid::Heading { sigma: 2.0 * ARCSEC };
    }
    let r = align(&log, &cfg).unwrap();
    let (ht, pt, _) = rotalign_core::attitude::heading_pitch_roll_from_dcm(&true_attitude_pn(&s, &car, 480.0));
    (
        wrap_pi(r.imu.heading - ht) / ARCSEC,
        r.imu.sigma[0] / ARCSEC,
        wrap_pi(r.imu.pitch - pt) / ARCSEC,
        r.imu.sigma[1] / ARCSEC,
    )
}

#[test]
fn headings_all_round_the_compass_and_any_start_angle() {
    let mut i = 0;
    let (_, sigma_ref, _, _) = case(SchemeKind::Improved, 39.9, 0.0, 0.0, 99, false);
    for heading in [0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0, 359.9] {
        for theta0 in [0.0, 73.0, -150.0] {
            i += 1;
            let (e, s, pe, ps) = case(SchemeKind::Improved, 39.9, heading, theta0, i, false);
            assert!(e.abs() < 4.0 * s, "heading {heading} θ0 {theta0}: error {e:.1}\" σ {s:.1}\"");
            assert!(pe.abs() < 4.0 * ps + 0.5, "heading {heading} θ0 {theta0}: pitch error {pe:.2}\" σ {ps:.2}\"");
            assert!((s / sigma_ref - 1.0).abs() < 0.01, "σ {s:.2} depends on heading/θ0 (ref {sigma_ref:.2})");
        }
    }
}

#[test]
fn every_scheme_both_hemispheres() {
    let mut i = 100;
    for kind in SchemeKind::BUILTIN {
        let mut sigmas = Vec::new();
        for lat in [35.0, -35.0] {
            for heading in [20.0, 200.0] {
                i += 1;
                let (e, s, _, _) = case(kind, lat, heading, 0.0, i, false);
                assert!(e.abs() < 4.0 * s, "{} L {lat} heading {heading}: error {e:.1}\" σ {s:.1}\"", kind.name());
                sigmas.push(s);
            }
        }
        let (lo, hi) = sigmas.iter().fold((f64::MAX, 0.0f64), |(a, b), &s| (a.min(s), b.max(s)));
        assert!(hi / lo < 1.01, "{}: σ varies with hemisphere/heading: {sigmas:?}", kind.name());
    }
}

#[test]
fn encoder_aid_works_everywhere_too() {
    let mut i = 200;
    for kind in
        [SchemeKind::Continuous, SchemeKind::Typical, SchemeKind::Improved, SchemeKind::Typical4, SchemeKind::NPosition]
    {
        for (lat, heading, theta0) in [(39.9, 10.0, 0.0), (-35.0, 250.0, 120.0)] {
            i += 1;
            let (e, s, _, _) = case(kind, lat, heading, theta0, i, true);
            assert!(e.abs() < 4.0 * s, "{} encoder: error {e:.1}\" σ {s:.1}\"", kind.name());
        }
    }
}

#[test]
fn encoder_aid_without_theta_is_refused() {
    let s = scheme(SchemeKind::Improved);
    let mut log = truth(&s, &carrier(39.9, 0.0), 120.0, 100.0);
    log.theta = None;
    let mut cfg = theory_align(39.9);
    cfg.fine.encoder = EncoderAid::Heading { sigma: 2.0 * ARCSEC };
    let e = align(&log, &cfg).unwrap_err().to_string();
    assert!(e.starts_with("encoder aid: expected a log with the encoder column 'theta'"), "{e}");
}
