//! The optional state blocks do what docs/theory.md §2.3 says they are for.

mod common;
use common::*;
use nalgebra::Vector3;
use rotalign_core::align::EncoderAid;
use rotalign_core::attitude::phi_from_dcms;
use rotalign_core::kalman::Block;
use rotalign_core::pipeline::align;
use rotalign_core::scheme::SchemeKind;
use rotalign_core::sensor::{apply, GaussMarkov, SensorModel};
use rotalign_core::truth::{generate, true_attitude_pn, TruthConfig};
use rotalign_core::units::*;

#[test]
fn lever_arm_states_learn_an_unknown_offset() {
    // The accelerometers sit 4 cm right and 3 cm behind the axis, the filter is told nothing
    // (r̂ = 0, prior 5 cm): under rotation the sensor velocity C(ω×r) is observed directly by
    // the zero-velocity measurement at the axis, so r is estimated (to within 3σ) and the
    // heading is not wrecked as it is without the states (docs/theory.md §6: uncompensated 5 cm
    // costs tens of arcseconds in (b)/(c)).
    let s = scheme(SchemeKind::Improved);
    let car = carrier(39.9, 0.0);
    let r = Vector3::new(0.04, -0.03, 0.0);
    let mut log = generate(&s, &car, &TruthConfig::new(100.0, 480.0, r).unwrap());
    let mut m = SensorModel::ideal();
    m.gyro.white = [0.001 * DEG_PER_SQRT_HOUR; 3];
    m.accel.white = [10.0 * MICRO_G_PER_SQRT_HZ; 3];
    apply(&m, 3, &mut log).unwrap();
    let mut cfg = theory_align(39.9);
    cfg.fine.optional = vec![Block::LeverArm];
    cfg.fine.sigma_lever_arm = 0.05;
    let res = align(&log, &cfg).unwrap();
    let est = res.estimates.iter().find(|e| e.name == "lever_arm").unwrap();
    for i in 0..2 {
        assert!((est.value[i] - r[i]).abs() < 3.0 * est.sigma[i], "r[{i}] = {} ± {}", est.value[i], est.sigma[i]);
        assert!(est.sigma[i] < 0.005, "r[{i}] σ {}", est.sigma[i]);
    }
    let phi = phi_from_dcms(&res.imu.c_n, &true_attitude_pn(&s, &car, 480.0)) / ARCSEC;
    assert!(phi.z.abs() < 3.0 * res.imu.sigma[0] / ARCSEC, "heading {:.1}", phi.z);
}

#[test]
fn rotation_axis_states_with_encoder_estimate_scale_factor_and_asymmetry() {
    // docs/theory.md §2.3: δK_z and δK_a,z enter through the turntable rate and are observable with
    // the encoder measurement. Continuous rotation with 15 ppm and (b) with 7 ppm asymmetry:
    // the estimates land within 3σ and the heading error stays within 3σ of the filter's σ.
    for (kind, k, k_a) in [(SchemeKind::Continuous, 15e-6, 0.0), (SchemeKind::Typical, 0.0, 7e-6)] {
        let s = scheme(kind);
        let car = carrier(39.9, 0.0);
        let mut log = truth(&s, &car, 480.0, 100.0);
        let mut m = SensorModel::ideal();
        m.gyro.white = [0.001 * DEG_PER_SQRT_HOUR; 3];
        m.gyro.scale_factor[2] = k;
        m.gyro.asymmetry[2] = k_a;
        apply(&m, 8, &mut log).unwrap();
        let mut cfg = theory_align(39.9);
        cfg.fine.encoder = EncoderAid::Heading { sigma: 2.0 * ARCSEC };
        cfg.fine.optional = vec![Block::GyroScaleZ, Block::GyroAsymmetryZ];
        let res = align(&log, &cfg).unwrap();
        for (name, truth_value) in [("gyro_scale_z", k), ("gyro_asymmetry_z", k_a)] {
            let e = res.estimates.iter().find(|e| e.name == name).unwrap();
            assert!(
                (e.value[0] - truth_value).abs() < 3.0 * e.sigma[0],
                "{} {name}: {:e} ± {:e}",
                kind.name(),
                e.value[0],
                e.sigma[0]
            );
        }
        let phi = phi_from_dcms(&res.imu.c_n, &true_attitude_pn(&s, &car, 480.0)) / ARCSEC;
        assert!(phi.z.abs() < 3.0 * res.imu.sigma[0] / ARCSEC, "{}: heading {:.1}", kind.name(), phi.z);
    }
}

#[test]
fn gauss_markov_states_keep_two_position_honest() {
    // docs/theory.md §6: a Gauss–Markov gyro bias of 0.01 °/h, τ = 600 s alone costs a two-position
    // alignment 57" of heading σ; the system is linear in the GM σ, so 0.02 °/h costs 114". With
    // the GM states the filter's σ must account for it, √(59.1² + 114²) = 128" (10%), and the
    // RMS over runs stay in the 99% χ² band of σ; without them the filter keeps σ = 59.1" and
    // is over-confident: RMS/σ ≈ 2.2, far above the band.
    use rotalign_core::montecarlo::{run, TurnOnSpread};
    use std::sync::atomic::AtomicUsize;
    let runs = 50;
    let (lo, hi) = chi_ratio_band(runs, Z99);
    let gm = GaussMarkov { sigma: [0.02 * DEG_PER_HOUR; 3], tau: 600.0 };
    let mut sc = matched_study(SchemeKind::TwoPosition, 41);
    sc.sensor.gyro.markov = Some(gm);
    sc.turn_on = TurnOnSpread { gyro_bias: [0.02 * DEG_PER_HOUR; 3], accel_bias: [50.0 * MICRO_G; 3] };
    let plain = run(&sc, 0, runs, &AtomicUsize::new(0)).unwrap();
    let plain_ratio = plain.rms()[0] / plain.mean_sigma()[0];
    assert!(plain_ratio > hi, "without GM states RMS/σ {plain_ratio:.3} should exceed {hi:.3}");
    sc.align.fine.optional = vec![Block::GyroMarkov];
    sc.align.fine.noise.gyro_markov = Some((gm.sigma, gm.tau));
    let with = run(&sc, 0, runs, &AtomicUsize::new(0)).unwrap();
    let ratio = with.rms()[0] / with.mean_sigma()[0];
    assert!(ratio > lo && ratio < hi, "with GM states: RMS/σ {ratio:.3} outside [{lo:.3}, {hi:.3}]");
    let expect = (59.1f64.powi(2) + 114.0f64.powi(2)).sqrt();
    let sigma = with.mean_sigma()[0] / ARCSEC;
    assert!((sigma - expect).abs() < 0.1 * expect, "σ with GM states {sigma:.1}\" against {expect:.1}\"");
}
