//! Deterministic single-factor responses of the fine filter (docs/theory.md §1.2, §3–§4, §6).
//!
//! Each error is injected into exact truth increments by its closed-form integral over every
//! sample interval, written here (independent of the sensor module). The expected values are
//! docs/theory.md's 12-state covariance/error-propagation results; they depend on tuning, so the
//! issue allows ~10%. Where docs/theory.md's value is near zero (|v| < 2"), a 1" absolute band is used
//! instead, since 10% of a fraction of an arcsecond is below the filter's linearisation error.

mod common;
use common::*;
use nalgebra::Vector3;
use rotalign_core::align::{AlignConfig, EncoderAid};
use rotalign_core::attitude::{dcm_from_heading_pitch_roll, phi_from_dcms};
use rotalign_core::earth::OMEGA_IE;
use rotalign_core::pipeline::align;
use rotalign_core::scheme::SchemeKind;
use rotalign_core::truth::{generate, true_attitude_pn, Carrier, ImuLog, TruthConfig};
use rotalign_core::units::*;

/// Final φ (E, N, U) in arcsec after aligning a truth log corrupted by `inject`.
fn response(
    kind: SchemeKind,
    car: &Carrier,
    inject: &dyn Fn(&mut ImuLog),
    tweak: &dyn Fn(&mut AlignConfig),
) -> Vector3<f64> {
    let s = scheme(kind);
    let mut log = generate(&s, car, &TruthConfig::new(100.0, 480.0, Vector3::zeros()).unwrap());
    inject(&mut log);
    let mut cfg = theory_align(car.site.lat / DEG);
    tweak(&mut cfg);
    let r = align(&log, &cfg).unwrap();
    phi_from_dcms(&r.imu.c_n, &true_attitude_pn(&s, car, 480.0)) / ARCSEC
}

fn plain(kind: SchemeKind, inject: &dyn Fn(&mut ImuLog)) -> Vector3<f64> {
    response(kind, &carrier(39.9, 0.0), inject, &|_| {})
}

fn near(got: f64, want: f64, what: &str) {
    let tol = if want.abs() < 2.0 { 1.0 } else { 0.1 * want.abs() };
    assert!((got - want).abs() <= tol, "{what}: got {got:.2}\", theory {want:.2}\"");
}

/// Add rate(t)-integrals to the gyro (g) and accelerometer (a) axes of every sample.
fn add_integrals(log: &mut ImuLog, gyro: [bool; 3], accel: [bool; 3], integral: impl Fn(f64, f64) -> (f64, f64)) {
    for k in 0..log.len() {
        let (t0, t1) = (log.t[k] - log.dt(k), log.t[k]);
        let (g, a) = integral(t0, t1);
        for i in 0..3 {
            if gyro[i] {
                log.dtheta[k][i] += g;
            }
            if accel[i] {
                log.dv[k][i] += a;
            }
        }
    }
}

/// ∫ of a ramp 0 → d over `tr` seconds, then held, over [t0, t1].
fn ramp_integral(t0: f64, t1: f64, d: f64, tr: f64) -> f64 {
    let g = |t: f64| {
        if t <= tr {
            d * t * t / (2.0 * tr)
        } else {
            d * tr / 2.0 + d * (t - tr)
        }
    };
    g(t1) - g(t0)
}

/// Scale the z gyro: Δθ_z += k·Δθ_z + k_a·|Δθ_z|; x/y gyros sensitive to the z rate.
fn rotation_axis_terms(log: &mut ImuLog, k: f64, k_a: f64, m_xz: f64, m_yz: f64) {
    for th in log.dtheta.iter_mut() {
        let z = th[2];
        th[0] += m_xz * z;
        th[1] += m_yz * z;
        th[2] += k * z + k_a * z.abs();
    }
}

#[test]
fn static_bias_limit_s1() {
    // S1: ε^p = 0.02 °/h and ∇^p = 50 µg on all axes, heading 0 (so ε_E = ε_x): φ_N = +10.0",
    // φ_E = −10.2", δψ = −341". The physical limit is −ε_E/(Ω cos L) + tan L·∇_E/g = −349";
    // docs/theory.md's −341" assumes the filter starts with no heading error, we start from the (equally
    // bias-limited) coarse solution, which moves the result towards −349"; both are within 10%.
    let (eps, nab) = (0.02 * DEG_PER_HOUR, 50.0 * MICRO_G);
    let phi = plain(SchemeKind::Static, &|l| {
        add_integrals(l, [true; 3], [true; 3], |t0, t1| (eps * (t1 - t0), nab * (t1 - t0)))
    });
    near(phi.y, 10.0, "S1 φ_N");
    near(phi.x, -10.2, "S1 φ_E");
    near(phi.z, -341.0, "S1 heading");
    let g = carrier(39.9, 0.0).site.gravity();
    let limit = (-eps / (OMEGA_IE * (39.9 * DEG).cos()) + (39.9 * DEG).tan() * nab / g) / ARCSEC;
    assert!((phi.z - limit).abs() < 0.05 * limit.abs(), "{} vs {limit}", phi.z);
}

#[test]
fn rotation_axis_scale_factor() {
    // §4: continuous rotation, δK_z = 15 ppm: −233"; reversal (b) −5.3", (c) +4.5", 2-pos −4.9".
    for (kind, want) in [
        (SchemeKind::Continuous, -233.0),
        (SchemeKind::Typical, -5.3),
        (SchemeKind::Improved, 4.5),
        (SchemeKind::TwoPosition, -4.9),
    ] {
        let phi = plain(kind, &|l| rotation_axis_terms(l, 15e-6, 0.0, 0.0, 0.0));
        near(phi.z, want, kind.name());
    }
}

#[test]
fn rotation_axis_asymmetry_with_and_without_encoder() {
    // §4 table: δK_a = 7e-6 (as δK_a|ω|): plain filter (a) −109", (b)/(c) −96", 2-pos −2.3";
    // with the encoder heading-constancy measurement all rotating schemes |error| < 5".
    for (kind, want) in [
        (SchemeKind::Continuous, -109.0),
        (SchemeKind::Typical, -96.0),
        (SchemeKind::Improved, -96.0),
        (SchemeKind::TwoPosition, -2.3),
    ] {
        let inject = |l: &mut ImuLog| rotation_axis_terms(l, 0.0, 7e-6, 0.0, 0.0);
        let phi = plain(kind, &inject);
        near(phi.z, want, kind.name());
        let aided = response(kind, &carrier(39.9, 0.0), &inject, &|c| {
            c.fine.encoder = EncoderAid::Heading { sigma: 2.0 * ARCSEC }
        });
        assert!(aided.z.abs() < 5.0, "{} with encoder: {:.2}\"", kind.name(), aided.z);
        // docs/theory.md §4 table: −0.1" with the encoder measurement (1" band near zero).
        near(aided.z, -0.1, &format!("{} with encoder", kind.name()));
    }
}

#[test]
fn misalignment_to_the_rotation_axis_becomes_level_error() {
    // §3.6: M_xz = M_yz = 10" (the paper frame's M_zy, M_xy): level (φ_N, φ_E) = (11.1", 8.7") for (b),
    // (11.2", 8.8") for (c), (10.5", −9.5") for (a); 2-position ±10" (half the 2|m| path at 180°).
    let m = 10.0 * ARCSEC;
    for (kind, n, e) in
        [(SchemeKind::Typical, 11.1, 8.7), (SchemeKind::Improved, 11.2, 8.8), (SchemeKind::Continuous, 10.5, -9.5)]
    {
        let phi = plain(kind, &|l| rotation_axis_terms(l, 0.0, 0.0, m, m));
        near(phi.y, n, &format!("{} φ_N", kind.name()));
        near(phi.x, e, &format!("{} φ_E", kind.name()));
    }
}

#[test]
fn unmodelled_ramps_and_warm_up() {
    // §3.3 table. Ramp 0 → 0.005 °/h over 200 s then held; warm-up 0.01·exp(−t/300 s) °/h.
    let d = 0.005 * DEG_PER_HOUR;
    let horizontal = [true, true, false];
    let cases: [(SchemeKind, f64, f64, f64); 5] = [
        (SchemeKind::Static, -71.0, -73.0, -84.0),
        (SchemeKind::TwoPosition, 17.8, 16.6, -33.0),
        (SchemeKind::Continuous, 0.0, -1.2, 0.0),
        (SchemeKind::Typical, 0.2, -1.0, -0.3),
        (SchemeKind::Improved, 0.1, -1.0, 0.0),
    ];
    for (kind, ramp_h, ramp_3, warm) in cases {
        let r =
            plain(kind, &|l| add_integrals(l, horizontal, [false; 3], |t0, t1| (ramp_integral(t0, t1, d, 200.0), 0.0)));
        near(r.z, ramp_h, &format!("{} horizontal ramp", kind.name()));
        let r =
            plain(kind, &|l| add_integrals(l, [true; 3], [false; 3], |t0, t1| (ramp_integral(t0, t1, d, 200.0), 0.0)));
        near(r.z, ramp_3, &format!("{} 3-axis ramp", kind.name()));
        let (w, tau) = (0.01 * DEG_PER_HOUR, 300.0);
        let r = plain(kind, &|l| {
            add_integrals(l, horizontal, [false; 3], |t0, t1| (w * tau * ((-t0 / tau).exp() - (-t1 / tau).exp()), 0.0))
        });
        near(r.z, warm, &format!("{} warm-up", kind.name()));
    }
}

#[test]
fn vertical_gyro_bias_lags_by_half() {
    // §2.2: ε_U = 0.02 °/h leaves a heading lag of about ε_U·T/2 = 4.8" (checked −4.5 to −5.0" in
    // every rotating scheme).
    let eps = 0.02 * DEG_PER_HOUR;
    for kind in [
        SchemeKind::Continuous,
        SchemeKind::Typical,
        SchemeKind::Improved,
        SchemeKind::Typical4,
        SchemeKind::TwoPosition,
    ] {
        let phi = plain(kind, &|l| add_integrals(l, [false, false, true], [false; 3], |t0, t1| (eps * (t1 - t0), 0.0)));
        assert!((-5.0..=-4.5).contains(&phi.z), "{}: {:.2}", kind.name(), phi.z);
    }
}

#[test]
fn tilted_axis_leaks_rotation_axis_drift_into_heading() {
    // §4: constant axis bias 0.364 °/h, scheme (c): level carrier −87.1"; axis tilted by β = 0.67°
    // towards east shifts the heading by −ε sin β/(Ω cos L) = −76.1" (derived in the code frames:
    // a positive roll tips the carrier z axis to [sin β, 0, cos β], an east drift ε sin β, and
    // heading error −ε_E/(Ω cos L)); towards west +76.1"; a north tilt shifts nothing.
    let eps = 0.364 * DEG_PER_HOUR;
    let inject = |l: &mut ImuLog| add_integrals(l, [false, false, true], [false; 3], |t0, t1| (eps * (t1 - t0), 0.0));
    let site = carrier(39.9, 0.0).site;
    let tilted =
        |h: f64, p: f64, r: f64| Carrier { site, c_bn: dcm_from_heading_pitch_roll(h * DEG, p * DEG, r * DEG) };
    let level = response(SchemeKind::Improved, &tilted(0.0, 0.0, 0.0), &inject, &|_| {}).z;
    near(level, -87.1, "level carrier");
    let shift = eps * (0.67 * DEG).sin() / (OMEGA_IE * site.lat.cos()) / ARCSEC;
    assert!((shift - 76.1).abs() < 0.1);
    let east = response(SchemeKind::Improved, &tilted(0.0, 0.0, 0.67), &inject, &|_| {}).z;
    let west = response(SchemeKind::Improved, &tilted(0.0, 0.0, -0.67), &inject, &|_| {}).z;
    let north = response(SchemeKind::Improved, &tilted(0.0, 0.67, 0.0), &inject, &|_| {}).z;
    // Facing east, a pitch-up tips the axis west: the same physics through another Euler angle.
    let facing_east = response(SchemeKind::Improved, &tilted(90.0, 0.67, 0.0), &inject, &|_| {}).z;
    assert!((east - level + shift).abs() < 0.05 * shift, "east tilt {east:.1}");
    assert!((west - level - shift).abs() < 0.05 * shift, "west tilt {west:.1}");
    assert!((north - level).abs() < 2.0, "north tilt {north:.1}");
    assert!((facing_east - level - shift).abs() < 0.05 * shift, "facing east {facing_east:.1}");
}

#[test]
fn lever_arm_compensation() {
    // §6: the accelerometers 5 cm from the axis. Compensated (known r, measurement at the axis
    // point) the alignment is exact to the filter's round-off; uncompensated along the front axis
    // the 2-position move's velocity transient (ω·r = 16 mm/s against σ_v = 1 mm/s) wrecks the
    // heading (docs/theory.md: −723"), and (b)/(c) lose tens of arcseconds (docs/theory.md: −53").
    let car = carrier(39.9, 0.0);
    for kind in [SchemeKind::TwoPosition, SchemeKind::Typical, SchemeKind::Improved, SchemeKind::Continuous] {
        for r in [Vector3::new(0.05, 0.0, 0.0), Vector3::new(0.0, 0.05, 0.0), Vector3::new(0.03, -0.04, 0.01)] {
            let s = scheme(kind);
            let log = generate(&s, &car, &TruthConfig::new(100.0, 480.0, r).unwrap());
            let mut cfg = theory_align(39.9);
            cfg.fine.lever_arm = r;
            let res = align(&log, &cfg).unwrap();
            let phi = phi_from_dcms(&res.imu.c_n, &true_attitude_pn(&s, &car, 480.0)) / ARCSEC;
            assert!(phi.norm() < 1.0, "{} r={r:?}: {phi:?}", kind.name());
        }
    }
    let s = scheme(SchemeKind::TwoPosition);
    let log = generate(&s, &car, &TruthConfig::new(100.0, 480.0, Vector3::new(0.0, 0.05, 0.0)).unwrap());
    let res = align(&log, &theory_align(39.9)).unwrap();
    let phi = phi_from_dcms(&res.imu.c_n, &true_attitude_pn(&s, &car, 480.0)) / ARCSEC;
    assert!(phi.z < -500.0, "uncompensated 2-position: {:.1}", phi.z);
}
