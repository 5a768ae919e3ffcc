//! Bad input to the modulation analysis: one-line errors that name the field and say what was
//! expected (exact messages: they are part of the interface the Python layer shows).

use nalgebra::Matrix3;
use rotalign_core::earth::Site;
use rotalign_core::modulation::{analyze, carrier_moments, misalignment_path_b, noise_bound, window_stats};
use rotalign_core::scheme::{Scheme, SchemeKind, SchemeParams};
use rotalign_core::sensor::{Misalignment, Ramp, SensorModel, Warmup};

fn scheme() -> Scheme {
    Scheme::builtin(SchemeKind::Improved, &SchemeParams::paper()).unwrap()
}

fn site() -> Site {
    Site::new(39.9f64.to_radians(), 0.0).unwrap()
}

fn analyze_err(c_bn: &Matrix3<f64>, m: &SensorModel, window: (f64, f64)) -> String {
    let e = analyze(&scheme(), &site(), c_bn, m, window).unwrap_err().to_string();
    assert!(!e.contains('\n'), "one line: {e}");
    e
}

#[test]
fn bad_windows_name_the_field() {
    let id = Matrix3::identity();
    let m = SensorModel::ideal();
    let t1_msg = |t0: &str| format!("window.t1: expected a finite end time > window.t0 = {t0} s");
    let t0_msg = "window.t0: expected a finite start time >= 0 s";
    assert_eq!(analyze_err(&id, &m, (10.0, 10.0)), t1_msg("10"));
    assert_eq!(analyze_err(&id, &m, (10.0, 5.0)), t1_msg("10"));
    assert_eq!(analyze_err(&id, &m, (0.0, f64::NAN)), t1_msg("0"));
    assert_eq!(analyze_err(&id, &m, (0.0, f64::INFINITY)), t1_msg("0"));
    assert_eq!(analyze_err(&id, &m, (f64::NAN, 5.0)), t0_msg);
    assert_eq!(analyze_err(&id, &m, (-1.0, 5.0)), t0_msg);
    // The lower-level entry points check the same way.
    let s = scheme();
    assert_eq!(window_stats(&s, 3.0, 2.0).unwrap_err().to_string(), t1_msg("3"));
    let e = carrier_moments(&s, f64::NAN, 1.0, f64::INFINITY, &[], |_, _, _| nalgebra::Vector3::zeros()).unwrap_err();
    assert_eq!(e.to_string(), t0_msg);
    let e = misalignment_path_b(&s, &Misalignment::default(), 0.0, 0.0).unwrap_err();
    assert_eq!(e.to_string(), t1_msg("0"));
}

#[test]
fn bad_carrier_attitude() {
    let m = SensorModel::ideal();
    let msg = "c_bn: expected a finite proper rotation matrix (C_b^n orthonormal, det +1)";
    assert_eq!(analyze_err(&(Matrix3::identity() * 1.01), &m, (0.0, 10.0)), msg);
    let mirror = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 1.0, -1.0));
    assert_eq!(analyze_err(&mirror, &m, (0.0, 10.0)), msg);
    let mut nan = Matrix3::identity();
    nan[(0, 1)] = f64::NAN;
    assert_eq!(analyze_err(&nan, &m, (0.0, 10.0)), msg);
}

#[test]
fn bad_error_terms_name_their_field() {
    let id = Matrix3::identity();
    let w = (0.0, 60.0);
    let mut m = SensorModel::ideal();
    m.gyro.bias[1] = f64::NAN;
    assert_eq!(analyze_err(&id, &m, w), "gyro.bias: expected three finite numbers");
    let mut m = SensorModel::ideal();
    m.accel.drift_quadratic[2] = f64::INFINITY;
    assert_eq!(analyze_err(&id, &m, w), "accel.drift_quadratic: expected three finite numbers");
    let mut m = SensorModel::ideal();
    m.accel.ramp = Some(Ramp { delta: [1e-4, 0.0, 0.0], duration: 0.0 });
    assert_eq!(analyze_err(&id, &m, w), "accel.ramp.duration: expected a finite number > 0");
    let mut m = SensorModel::ideal();
    m.gyro.warmup = Some(Warmup { delta: [1e-8, 0.0, 0.0], tau: -3.0 });
    assert_eq!(analyze_err(&id, &m, w), "gyro.warmup.tau: expected a finite number > 0");
    let mut m = SensorModel::ideal();
    m.gyro.misalignment.zy = f64::NAN;
    assert_eq!(analyze_err(&id, &m, w), "gyro.misalignment: expected six finite angles");
    let mut m = SensorModel::ideal();
    m.accel.asymmetry[0] = f64::NAN;
    assert_eq!(analyze_err(&id, &m, w), "accel.asymmetry: expected three finite numbers");
}

#[test]
fn bad_noise_bound_input() {
    let e = noise_bound(1e-7, 1e-7, &site(), 0.0).unwrap_err().to_string();
    assert_eq!(e, "duration: expected a finite number > 0");
    let e = noise_bound(f64::NAN, 1e-7, &site(), 10.0).unwrap_err().to_string();
    assert_eq!(e, "gyro.white[0]: expected a finite number");
}

// Terms the analysis does not average are listed, not silently dropped.
#[test]
fn random_terms_are_listed_as_not_covered() {
    let mut m = SensorModel::ideal();
    m.gyro.random_walk = [1e-9, 0.0, 0.0];
    m.accel.quantization = 1e-4;
    let an = analyze(&scheme(), &site(), &Matrix3::identity(), &m, (0.0, 60.0)).unwrap();
    assert_eq!(an.not_covered.len(), 2, "{:?}", an.not_covered);
    assert!(an.not_covered[0].starts_with("gyro.random_walk"));
    assert!(an.not_covered[1].starts_with("accel.quantization"));
    assert!(an.rows.is_empty());
}
