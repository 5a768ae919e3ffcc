//! Integrity checks: each fault made by editing the arrays of a simulated log raises exactly its
//! code, with the estimated ratio / latency / latitude within 5σ of the value the edit implies;
//! clean logs (every scheme, both hemispheres, tilted, with and without the encoder aid) raise
//! nothing. Bands are 5σ: on clean data a false alarm has probability 6e-7 per check, so with
//! fixed seeds a failure is a bug, not luck.

mod common;
use common::*;
use nalgebra::Vector3;
use rotalign_core::align::{AlignConfig, EncoderAid};
use rotalign_core::attitude::dcm_from_heading_pitch_roll;
use rotalign_core::checks::{before_alignment, unwrap_theta};
use rotalign_core::earth::Site;
use rotalign_core::pipeline::align;
use rotalign_core::scheme::{Scheme, SchemeKind, SchemeParams};
use rotalign_core::sensor::{apply, SensorModel};
use rotalign_core::truth::{generate, Carrier, ImuLog, TruthConfig};
use rotalign_core::units::*;

/// White noise and constant biases of the tuning's size (0.02 °/h, 50 µg): a clean log.
fn sensor() -> SensorModel {
    let mut m = SensorModel::ideal();
    m.gyro.white = [0.001 * DEG_PER_SQRT_HOUR; 3];
    m.accel.white = [10.0 * MICRO_G_PER_SQRT_HZ; 3];
    m.gyro.bias = [0.015 * DEG_PER_HOUR, -0.01 * DEG_PER_HOUR, 0.02 * DEG_PER_HOUR];
    m.accel.bias = [40.0 * MICRO_G, -30.0 * MICRO_G, 50.0 * MICRO_G];
    m
}

fn log(kind: SchemeKind, lat: f64, pitch: f64, roll: f64, seed: u64) -> ImuLog {
    let mut p = SchemeParams::paper();
    if kind == SchemeKind::TwoPosition {
        p.dwell = 235.0;
    }
    let s = Scheme::builtin(kind, &p).unwrap();
    let car = Carrier {
        site: Site::new(lat * DEG, 50.0).unwrap(),
        c_bn: dcm_from_heading_pitch_roll(30.0 * DEG, pitch * DEG, roll * DEG),
    };
    let mut l = generate(&s, &car, &TruthConfig::new(100.0, 480.0, Vector3::zeros()).unwrap());
    apply(&sensor(), seed, &mut l).unwrap();
    l
}

fn cfg(lat: f64, encoder: bool) -> AlignConfig {
    let mut c = theory_align(lat);
    if encoder {
        c.fine.encoder = EncoderAid::Heading { sigma: 2.0 * ARCSEC };
    }
    c
}

fn codes(l: &ImuLog, c: &AlignConfig) -> Vec<&'static str> {
    align(l, c).unwrap().findings.iter().map(|f| f.code).collect()
}

fn diag(l: &ImuLog, c: &AlignConfig, name: &str) -> f64 {
    let (_, d) = before_alignment(l, c);
    d.iter().find(|(n, _)| *n == name).map(|(_, v)| *v).unwrap_or(f64::NAN)
}

#[test]
fn clean_logs_raise_nothing() {
    let mut seed = 10;
    for kind in SchemeKind::BUILTIN {
        for lat in [35.0, -35.0] {
            seed += 1;
            let l = log(kind, lat, 0.0, 0.0, seed);
            assert_eq!(codes(&l, &cfg(lat, true)), Vec::<&str>::new(), "{kind:?} at {lat}°");
            let mut no_theta = l.clone();
            no_theta.theta = None;
            assert_eq!(codes(&no_theta, &cfg(lat, false)), Vec::<&str>::new(), "{kind:?} at {lat}° without θ");
        }
    }
    let tilted = log(SchemeKind::Improved, 39.9, 5.0, -8.0, 3);
    assert_eq!(codes(&tilted, &cfg(39.9, true)), Vec::<&str>::new(), "tilted carrier");
}

fn edited(f: impl Fn(&mut ImuLog)) -> ImuLog {
    let mut l = log(SchemeKind::Improved, 39.9, 0.0, 0.0, 7);
    f(&mut l);
    l
}

fn theta_map(l: &mut ImuLog, f: impl Fn(f64) -> f64) {
    if let Some(th) = l.theta.as_mut() {
        th.iter_mut().for_each(|x| *x = f(*x));
    }
}

#[test]
fn encoder_faults_name_themselves_and_their_size() {
    let c = cfg(39.9, true);
    let band = |l: &ImuLog, name: &str, truth: f64| {
        let (v, s) = (diag(l, &c, name), diag(l, &c, &format!("{name}_sigma")));
        assert!((v - truth).abs() < 5.0 * s, "{name} {v} ± {s}, expected {truth}");
    };
    let reversed = edited(|l| theta_map(l, |x| -x));
    assert_eq!(codes(&reversed, &c), ["encoder_sense"]);
    band(&reversed, "encoder_ratio", -1.0);

    let degrees = edited(|l| theta_map(l, |x| x / DEG));
    assert_eq!(codes(&degrees, &c), ["encoder_units"]);
    band(&degrees, "encoder_ratio", 1.0 / DEG);

    let scaled = edited(|l| theta_map(l, |x| 1.001 * x));
    assert_eq!(codes(&scaled, &c), ["encoder_scale"]);
    band(&scaled, "encoder_ratio", 1.001);

    // One sample late: θ_enc[k] = θ[k−1], a latency of one interval (10 ms).
    let late = edited(|l| {
        if let Some(th) = l.theta.as_mut() {
            th.rotate_right(1);
            th[0] = th[1];
        }
    });
    assert_eq!(codes(&late, &c), ["encoder_latency"]);
    let (v, s) = (diag(&late, &c, "encoder_latency_s"), diag(&late, &c, "encoder_latency_sigma_s"));
    assert!((v - 0.01).abs() < 5.0 * s, "latency {v} ± {s}");
}

#[test]
fn latitude_faults_are_caught_and_the_true_latitude_recovered() {
    let l = edited(|_| {});
    for given in [-39.9, 49.9] {
        let c = cfg(given, true);
        assert_eq!(codes(&l, &c), ["latitude_mismatch"], "given {given}°");
        let (v, s) = (diag(&l, &c, "lat_estimate_rad"), diag(&l, &c, "lat_sigma_rad"));
        assert!((v - 39.9 * DEG).abs() < 5.0 * s, "latitude {} ± {} deg", v / DEG, s / DEG);
    }
    // A negated z gyro makes the frame left-handed: the Earth rate is then inconsistent with any
    // latitude, and the encoder runs opposite.
    let flipped = edited(|l| l.dtheta.iter_mut().for_each(|d| d[2] = -d[2]));
    assert_eq!(codes(&flipped, &cfg(39.9, true)), ["encoder_sense", "latitude_mismatch"]);
}

#[test]
fn axes_gravity_and_time_base() {
    let c = cfg(39.9, true);
    // FRD read as RFU: (x, y, z)_frd = (front, right, down).
    let frd = edited(|l| {
        let m = |v: &mut [f64; 3]| *v = [v[1], v[0], -v[2]];
        l.dtheta.iter_mut().for_each(m);
        l.dv.iter_mut().for_each(m);
        theta_map(l, |x| -x);
    });
    assert_eq!(codes(&frd, &c), ["axis_not_up"]);
    assert!((diag(&frd, &c, "up_tilt_rad") - 180.0 * DEG).abs() < 1.0 * DEG);
    // 1 % accelerometer scale error: 98 mg, far beyond 5σ of 50 µg + 200 µg.
    let scaled = edited(|l| l.dv.iter_mut().for_each(|v| v.iter_mut().for_each(|x| *x *= 1.01)));
    assert_eq!(codes(&scaled, &c), ["gravity_magnitude"]);
    // Time in ms: the core names it (Python refuses such a log before aligning).
    let ms = edited(|l| {
        l.t.iter_mut().for_each(|t| *t *= 1000.0);
        l.t_start *= 1000.0;
    });
    let (f, _) = before_alignment(&ms, &c);
    assert!(f.iter().any(|f| f.code == "time_base"));
}

#[test]
fn theta_unwraps_at_full_turns_in_rad_and_deg() {
    let th: Vec<f64> = (0..2000).map(|k| 0.01 * k as f64).collect();
    let wrapped: Vec<f64> = th.iter().map(|x| x.rem_euclid(std::f64::consts::TAU)).collect();
    let back = unwrap_theta(&wrapped);
    assert!(back.iter().zip(&th).all(|(a, b)| (a - b).abs() < 1e-9));
    let deg: Vec<f64> = th.iter().map(|x| (x / DEG).rem_euclid(360.0)).collect();
    let back = unwrap_theta(&deg);
    assert!(back.iter().zip(&th).all(|(a, b)| (a - b / DEG).abs() < 1e-6));
}
