//! The fine filter's σ against docs/theory.md §7 and the §1.3 noise bound.
//!
//! The filter covariance of a linear stationary model depends only on the schedule, the tuning
//! and the data-independent C_p^n(t), so an ideal (error-free) log gives the same σ as a noisy
//! one. docs/theory.md's numbers come from the same linear covariance recipe (Appendix A: Φ to
//! second order with C at mid-step, Q_d = ½(ΦQΦᵀ+Q)dt, Joseph update, σ_v = 1 mm/s per 0.1 s
//! step). Our filter differs only in taking C_p^n from its own (error-free here) strapdown and in
//! the Coriolis term, both far below 1%; we allow 3% against the printed three-figure values.
//! The issue asks for 10%, and σ must never be below the Cramér–Rao bound N/(Ω cos L √T).

mod common;
use common::*;
use rotalign_core::align::{AlignResult, EncoderAid};
use rotalign_core::earth::OMEGA_IE;
use rotalign_core::pipeline::align;
use rotalign_core::scheme::SchemeKind;
use rotalign_core::units::*;

fn run(kind: SchemeKind, lat: f64, tweak: impl Fn(&mut rotalign_core::align::AlignConfig)) -> AlignResult {
    let s = scheme(kind);
    let log = truth(&s, &carrier(lat, 0.0), 480.0, 100.0);
    let mut cfg = theory_align(lat);
    tweak(&mut cfg);
    align(&log, &cfg).unwrap()
}

fn crb(arw_dpsh: f64, lat: f64, t: f64) -> f64 {
    arw_dpsh * DEG_PER_SQRT_HOUR / (OMEGA_IE * (lat * DEG).cos() * t.sqrt()) / ARCSEC
}

fn assert_close(got: f64, want: f64, rel: f64, what: &str) {
    assert!((got - want).abs() <= rel * want, "{what}: got {got:.2}, theory {want:.2} (tolerance {:.0}%)", rel * 100.0);
}

const TOL: f64 = 0.03;

#[test]
fn noise_bound_values_of_theory_section_1_3() {
    // The closed form itself against the printed table: 49.0" (39.9°), 45.3" (34°), 24.5",
    // 22.7", 61.9" at 300 s, 43.8" at 600 s — three figures.
    for (arw, lat, t, want) in [
        (0.001, 39.9, 480.0, 49.0),
        (0.001, 34.0, 480.0, 45.3),
        (0.0005, 39.9, 480.0, 24.5),
        (0.0005, 34.0, 480.0, 22.7),
        (0.001, 39.9, 300.0, 61.9),
        (0.001, 39.9, 600.0, 43.8),
    ] {
        assert!((crb(arw, lat, t) - want).abs() < 0.06, "{arw} {lat} {t}: {}", crb(arw, lat, t));
    }
}

#[test]
fn acceptance_table_section_7() {
    let bound = crb(0.001, 39.9, 480.0);
    let r = run(SchemeKind::Static, 39.9, |_| {});
    assert_close(r.imu.sigma[0] / ARCSEC, 354.0, TOL, "static heading σ");
    assert_close(r.imu.sigma[1] / ARCSEC, 10.2, TOL, "static level σ");
    let r = run(SchemeKind::TwoPosition, 39.9, |_| {});
    assert_close(r.imu.sigma[0] / ARCSEC, 59.1, TOL, "2-position heading σ");
    // Level 0.5" is printed to one figure: ±0.05".
    assert!((r.imu.sigma[1] / ARCSEC - 0.5).abs() < 0.05);
    for kind in [SchemeKind::Continuous, SchemeKind::Typical, SchemeKind::Improved, SchemeKind::Typical4] {
        let r = run(kind, 39.9, |_| {});
        let s = r.imu.sigma[0] / ARCSEC;
        assert_close(s, 53.5, TOL, kind.name());
        assert!(s > bound, "{}: σ {s} below the CRB {bound}", kind.name());
        assert!((r.imu.sigma[1] / ARCSEC - 0.38).abs() < 0.02, "{} level σ", kind.name());
        assert!((r.imu.sigma[2] / ARCSEC - 0.38).abs() < 0.02, "{} level σ", kind.name());
    }
}

#[test]
fn acceptance_table_arw_latitude_and_priors() {
    let half_arw =
        |c: &mut rotalign_core::align::AlignConfig| c.fine.noise.gyro_white = [0.0005 * DEG_PER_SQRT_HOUR; 3];
    let r = run(SchemeKind::Improved, 39.9, half_arw);
    assert_close(r.imu.sigma[0] / ARCSEC, 29.6, TOL, "ARW 0.0005");
    assert!(r.imu.sigma[0] / ARCSEC > crb(0.0005, 39.9, 480.0));
    let r = run(SchemeKind::Improved, 34.0, |_| {});
    assert_close(r.imu.sigma[0] / ARCSEC, 49.5, TOL, "L = 34°");
    assert!(r.imu.sigma[0] / ARCSEC > crb(0.001, 34.0, 480.0));
    let r = run(SchemeKind::Improved, 34.0, half_arw);
    assert_close(r.imu.sigma[0] / ARCSEC, 27.5, TOL, "L = 34°, ARW 0.0005");
    // VRW → 0 and ε_U known: 50.5" → the CRB 49.0".
    let r = run(SchemeKind::Improved, 39.9, |c| {
        c.fine.noise.accel_white = [1e-9; 3];
        c.fine.sigma_gyro_bias[2] = 0.0;
    });
    assert_close(r.imu.sigma[0] / ARCSEC, 50.5, TOL, "VRW→0, ε_U known");
    assert!(r.imu.sigma[0] / ARCSEC > crb(0.001, 39.9, 480.0));
    // ε_U prior 1 °/h: the end-point penalty (×2 in the limit) gives 112.6".
    let r = run(SchemeKind::Improved, 39.9, |c| c.fine.sigma_gyro_bias[2] = 1.0 * DEG_PER_HOUR);
    assert_close(r.imu.sigma[0] / ARCSEC, 112.6, TOL, "ε_U prior 1 °/h");
    // The encoder measurement (2") removes the penalty whatever the ε_U prior: 53.3".
    for prior in [0.02, 1.0] {
        let r = run(SchemeKind::Improved, 39.9, |c| {
            c.fine.sigma_gyro_bias[2] = prior * DEG_PER_HOUR;
            c.fine.encoder = EncoderAid::Heading { sigma: 2.0 * ARCSEC };
        });
        assert_close(r.imu.sigma[0] / ARCSEC, 53.3, TOL, "encoder-aided");
    }
}

#[test]
fn sigma_history_of_scheme_c() {
    // docs/theory.md §1.3 regression values for (c), ARW 0.001: 360" at 60 s … 53.5" at 480 s.
    let r = run(SchemeKind::Improved, 39.9, |_| {});
    let h = &r.history;
    for (t, want) in
        [(60.0, 360.0), (120.0, 152.0), (180.0, 104.0), (240.0, 84.0), (300.0, 72.0), (360.0, 64.0), (480.0, 53.5)]
    {
        let i = h.t.iter().position(|&x| x >= t - 1e-6).unwrap();
        // The early values are printed to 2–3 figures: 3% again.
        assert_close(h.sigma[i][0] / ARCSEC, want, TOL, &format!("σ at {t} s"));
        // Never below the bound of the window so far.
        assert!(h.sigma[i][0] / ARCSEC > crb(0.001, 39.9, t));
    }
}

#[test]
fn two_position_second_azimuth() {
    // docs/theory.md §2.2: 59.1" at 180°, 63.6" at 135°, 82.0" at 90°.
    for (az, want) in [(180.0, 59.1), (135.0, 63.6), (90.0, 82.0)] {
        let mut p = rotalign_core::scheme::SchemeParams::paper();
        p.dwell = 240.0 - 0.5 * 10.3151;
        p.second_azimuth = az * DEG;
        let s = rotalign_core::scheme::Scheme::builtin(SchemeKind::TwoPosition, &p).unwrap();
        let r = align(&truth(&s, &carrier(39.9, 0.0), 480.0, 100.0), &theory_align(39.9)).unwrap();
        assert_close(r.imu.sigma[0] / ARCSEC, want, TOL, &format!("second azimuth {az}"));
    }
}
