//! The swaying-base model on ideal increments. With angular sway only and no sensor error the
//! model is exact (the IMU's velocity is C_b^n(ω_nb^b × l), and the gyros and the encoder give
//! ω_nb), so the alignment must return the true attitude at the last sample and the true lever
//! arm to the centre of rotation; the still-base filter on the same log is far off. With the
//! linear motion and the carrier's yaw (random-process states: a sinusoid is one realisation)
//! the error must stay within the σ the model reports.

mod common;

use common::{carrier, scheme, theory_align};
use nalgebra::Vector3;
use rotalign_core::align::sway::SwayModel;
use rotalign_core::align::EncoderAid;
use rotalign_core::attitude::{heading_pitch_roll_from_dcm, wrap_pi};
use rotalign_core::pipeline::align;
use rotalign_core::scheme::SchemeKind;
use rotalign_core::sea::{kinematics, Harmonic, SeaState};
use rotalign_core::truth::TruthConfig;
use rotalign_core::units::{ARCSEC, DEG};

fn h(a: f64, p: f64, ph: f64) -> Vec<Harmonic> {
    vec![Harmonic { amplitude: a, period: p, phase: ph }]
}

fn sea() -> SeaState {
    SeaState {
        pitch: h(2.0 * DEG, 7.0, 0.0),
        roll: h(4.0 * DEG, 10.0, 1.0),
        yaw: h(1.0 * DEG, 20.0, 2.0),
        surge: h(0.2, 25.0, 0.5),
        sway: h(0.2, 18.0, 3.5),
        heave: h(0.5, 6.0, 1.6),
        lever_arm: Vector3::new(0.5, 2.0, 3.0),
    }
}

fn end_truth(
    sch: &rotalign_core::scheme::Scheme,
    car: &rotalign_core::truth::Carrier,
    truth: &TruthConfig,
    sea: &SeaState,
    t: f64,
) -> (f64, f64, f64) {
    heading_pitch_roll_from_dcm(&kinematics(sch, car, truth, sea, t).c_pn)
}

// Moderate angular sway, ideal sensor, 240 s, aid off. Errors allowed: the data carry no noise,
// so the estimate must sit far inside the σ the tuning's ARW gives (≈ 200″ heading, 10″ level):
// 5″ and 1″; 1 cm of lever arm is the linearisation (its velocity share 1e-4 m/s against the
// 1 mm/s measurement σ).
#[test]
fn ideal_increments_give_the_true_attitude_and_lever_arm() {
    let (sch, car) = (scheme(SchemeKind::Improved), carrier(39.9, 30.0));
    let truth = TruthConfig::new(100.0, 240.0, Vector3::zeros()).unwrap();
    let sea = SeaState { surge: vec![], sway: vec![], heave: vec![], yaw: h(0.3 * DEG, 25.0, 2.0), ..sea() };
    let log = rotalign_core::sea::generate_at_sea(&sch, &car, &truth, &sea).unwrap();
    let mut cfg = theory_align(39.9);
    cfg.coarse.duration = 120.0;
    cfg.fine.sway = Some(SwayModel::default());
    let r = align(&log, &cfg).unwrap();
    let t_end = *log.t.last().unwrap();
    let (h, p, rl) = end_truth(&sch, &car, &truth, &sea, t_end);
    let err = [wrap_pi(r.imu.heading - h), r.imu.pitch - p, r.imu.roll - rl].map(|e| e / ARCSEC);
    assert!(err[0].abs() < 5.0 && err[1].abs() < 1.0 && err[2].abs() < 1.0, "{err:?}, sigma {:?}", r.imu.sigma);
    let lever = r.estimates.iter().find(|e| e.name == "sway_lever_arm").expect("lever arm estimated");
    let got = Vector3::from_column_slice(&lever.value);
    assert!((got - sea.lever_arm).norm() < 0.01, "{got:?}");
    // The still-base filter on the same log: hundreds of arcsec off (the symptom).
    cfg.fine.sway = None;
    let still = align(&log, &cfg).unwrap();
    assert!(wrap_pi(still.imu.heading - h).abs() > 300.0 * ARCSEC, "{}", wrap_pi(still.imu.heading - h) / ARCSEC);
}

// The whole moderate sea with the encoder aid (the yaw state): error within 3σ at the end (an
// honest σ misses it with 0.3 % per angle), and the coarse stage (120 s) starts the fine filter
// inside its linear range (σ below 1.9°) with its error within 3 of its σ.
#[test]
fn moderate_sea_stays_within_sigma_and_the_coarse_start_is_linear() {
    let (sch, car) = (scheme(SchemeKind::Improved), carrier(39.9, 30.0));
    let truth = TruthConfig::new(100.0, 240.0, Vector3::zeros()).unwrap();
    let sea = sea();
    let log = rotalign_core::sea::generate_at_sea(&sch, &car, &truth, &sea).unwrap();
    let mut cfg = theory_align(39.9);
    cfg.coarse.duration = 120.0;
    cfg.fine.encoder = EncoderAid::Heading { sigma: 2.0 * ARCSEC };
    cfg.fine.sway = Some(SwayModel::default());
    let r = align(&log, &cfg).unwrap();
    let (h, p, rl) = end_truth(&sch, &car, &truth, &sea, *log.t.last().unwrap());
    let err = [wrap_pi(r.imu.heading - h), r.imu.pitch - p, r.imu.roll - rl];
    for (e, s) in err.iter().zip(r.imu.sigma) {
        assert!(e.abs() < 3.0 * s, "{err:?} vs {:?}", r.imu.sigma);
    }
    let (h0, _, _) = end_truth(&sch, &car, &truth, &sea, log.t_start);
    let coarse_err = wrap_pi(heading_pitch_roll_from_dcm(&r.coarse.c_pn_start).0 - h0);
    assert!(r.coarse.sigma_heading < 0.1 / 3.0, "{}", r.coarse.sigma_heading / DEG);
    assert!(coarse_err.abs() < 3.0 * r.coarse.sigma_heading, "{coarse_err} vs {}", r.coarse.sigma_heading);
}
