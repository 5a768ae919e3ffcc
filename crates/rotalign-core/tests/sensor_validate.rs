//! Bad parameters and bad logs: one check per kind of field, with the exact message, and the
//! log left untouched when apply refuses it.

mod sensor_common;

use rotalign_core::sensor::{apply, GaussMarkov, Ramp, SensorModel, SensorStream, TriadErrors, Warmup};
use rotalign_core::CoreError;
use sensor_common::*;

/// The message of validating a model changed by `set`, also through SensorStream::new and
/// apply (which must leave the log as it was).
fn message(set: impl Fn(&mut SensorModel)) -> String {
    let mut m = SensorModel::ideal();
    set(&mut m);
    let err = m.validate().unwrap_err();
    assert_eq!(SensorStream::new(&m, 1).unwrap_err(), err);
    let log = zero_log(10, 0.01);
    let mut copy = log.clone();
    assert_eq!(apply(&m, 1, &mut copy).unwrap_err(), err);
    assert_eq!(copy, log);
    assert!(matches!(err, CoreError::Invalid { .. }));
    err.to_string()
}

#[test]
fn non_finite_deterministic_coefficients_are_named() {
    assert_eq!(message(|m| m.gyro.bias[0] = f64::NAN), "gyro.bias[0]: expected a finite number");
    assert_eq!(message(|m| m.accel.drift_linear[2] = f64::INFINITY), "accel.drift_linear[2]: expected a finite number");
    assert_eq!(
        message(|m| m.gyro.drift_quadratic[1] = f64::NEG_INFINITY),
        "gyro.drift_quadratic[1]: expected a finite number"
    );
}

#[test]
fn negative_noise_densities_are_named() {
    assert_eq!(message(|m| m.gyro.white[1] = -1e-9), "gyro.white[1]: expected a finite number >= 0");
    assert_eq!(message(|m| m.accel.random_walk[0] = f64::NAN), "accel.random_walk[0]: expected a finite number >= 0");
}

#[test]
fn ramp_and_warmup_need_finite_steps_and_positive_times() {
    let ramp = |delta: [f64; 3], duration: f64| Some(Ramp { delta, duration });
    assert_eq!(
        message(|m| m.gyro.ramp = ramp([0.0, f64::NAN, 0.0], 10.0)),
        "gyro.ramp.delta[1]: expected a finite number"
    );
    assert_eq!(message(|m| m.gyro.ramp = ramp([0.0; 3], 0.0)), "gyro.ramp.duration: expected a finite number > 0");
    let warm = |delta: [f64; 3], tau: f64| Some(Warmup { delta, tau });
    assert_eq!(
        message(|m| m.accel.warmup = warm([f64::INFINITY, 0.0, 0.0], 1.0)),
        "accel.warmup.delta[0]: expected a finite number"
    );
    assert_eq!(message(|m| m.accel.warmup = warm([0.0; 3], -300.0)), "accel.warmup.tau: expected a finite number > 0");
}

#[test]
fn gauss_markov_needs_non_negative_sigma_and_positive_tau() {
    let gm = |sigma: [f64; 3], tau: f64| Some(GaussMarkov { sigma, tau });
    assert_eq!(
        message(|m| m.accel.markov = gm([0.0, 0.0, -1.0], 100.0)),
        "accel.markov.sigma[2]: expected a finite number >= 0"
    );
    assert_eq!(message(|m| m.accel.markov = gm([1e-6; 3], 0.0)), "accel.markov.tau: expected a finite number > 0");
    assert_eq!(
        message(|m| m.gyro.markov = gm([1e-6; 3], f64::INFINITY)),
        "gyro.markov.tau: expected a finite number > 0"
    );
}

#[test]
fn scale_factors_and_misalignments_must_be_small() {
    assert_eq!(
        message(|m| m.gyro.scale_factor[2] = 0.1),
        "gyro.scale_factor[2]: expected a finite number with |value| < 0.1"
    );
    assert_eq!(
        message(|m| m.accel.asymmetry[0] = -0.5),
        "accel.asymmetry[0]: expected a finite number with |value| < 0.1"
    );
    assert_eq!(
        message(|m| m.accel.misalignment.zy = 0.1),
        "accel.misalignment.zy: expected a finite angle with |value| < 0.1 rad"
    );
    assert_eq!(
        message(|m| m.gyro.misalignment.xz = f64::NAN),
        "gyro.misalignment.xz: expected a finite angle with |value| < 0.1 rad"
    );
    // Just inside the limits is accepted.
    let mut m = SensorModel::ideal();
    m.gyro.scale_factor = [0.0999; 3];
    m.gyro.misalignment.yx = -0.0999;
    assert!(m.validate().is_ok());
}

#[test]
fn quantisation_step_must_be_non_negative() {
    assert_eq!(message(|m| m.gyro.quantization = -1e-7), "gyro.quantization: expected a finite number >= 0");
}

#[test]
fn apply_refuses_logs_whose_times_do_not_increase() {
    let model = SensorModel { gyro: TriadErrors { white: [1e-6; 3], ..TriadErrors::ideal() }, ..SensorModel::ideal() };
    let check = |edit: &dyn Fn(&mut rotalign_core::truth::ImuLog), expected: &str| {
        let mut log = zero_log(5, 0.01);
        edit(&mut log);
        let before = log.clone();
        let err = apply(&model, 1, &mut log).unwrap_err();
        assert!(matches!(err, CoreError::Data { .. }));
        assert_eq!(err.to_string(), expected);
        // Debug text, because a NaN time never equals itself.
        assert_eq!(format!("{log:?}"), format!("{before:?}"), "the log must be left untouched");
    };
    check(&|l| l.t[2] = l.t[1], "sample 3 (t = 0.02 s): expected a finite time after 0.02 s");
    check(&|l| l.t[0] = f64::NAN, "sample 1 (t = NaN s): expected a finite time after 0 s");
    check(&|l| l.t_start = 0.01, "sample 1 (t = 0.01 s): expected a finite time after 0.01 s");
    check(
        &|l| {
            l.dv.pop();
        },
        "log: expected as many samples of dtheta (5) and dv (4) as times (5)",
    );
    let mut log = zero_log(5, 0.01);
    log.t_start = f64::NAN;
    assert_eq!(apply(&model, 1, &mut log).unwrap_err().to_string(), "t_start: expected a finite number");
}

#[test]
fn a_perfect_imu_passes_the_truth_through() {
    let truth = truth_log(100.0, 20.0);
    assert_eq!(corrupted(&SensorModel::ideal(), 5, &truth), truth);
    assert_eq!(SensorModel::default(), SensorModel::ideal());
    assert_eq!(TriadErrors::default(), TriadErrors::ideal());
}
