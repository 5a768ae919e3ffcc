//! The zero-velocity measurement's noise model and the monitor's power (issue #14, Build 4).
//!
//! On a still base the innovation of v = 0 is the strapdown's velocity error over one filter
//! step: the accelerometer white noise integrated over Δt (variance q = VRW²·Δt per axis, which
//! the state carries) and whatever is bounded at every sample (the base's micro-motion, the
//! accelerometers' round-off: the measurement noise). A 1 mm/s σ_v on a 10 µg/√Hz FOG (q^½ = 31
//! µm/s) overbounds it 30-fold; σ_v from the log's own bounded velocity noise does not.

mod common;

use common::*;
use rotalign_core::config::AlignConfig;
use rotalign_core::pipeline::align;
use rotalign_core::scheme::SchemeKind;
use rotalign_core::sensor::{apply, SensorModel};
use rotalign_core::truth::ImuLog;
use rotalign_core::units::*;

const VRW: f64 = 10.0 * MICRO_G_PER_SQRT_HZ;

fn fog() -> SensorModel {
    let mut m = SensorModel::ideal();
    m.gyro.bias = [0.02 * DEG_PER_HOUR; 3];
    m.gyro.white = [0.001 * DEG_PER_SQRT_HOUR; 3];
    m.accel.bias = [50.0 * MICRO_G; 3];
    m.accel.white = [VRW; 3];
    m
}

fn clean(kind: SchemeKind, seed: u64) -> ImuLog {
    let mut log = truth(&scheme(kind), &carrier(39.9, 30.0), 480.0, 100.0);
    apply(&fog(), seed, &mut log).unwrap();
    log
}

/// The §7 tuning (matched to `fog`) with σ_v given, or from the log (None).
fn config(velocity_noise: Option<f64>) -> AlignConfig {
    let mut cfg = theory_align(39.9);
    cfg.fine.velocity_noise = velocity_noise;
    cfg
}

fn diagnostic(res: &rotalign_core::align::AlignResult, name: &str) -> f64 {
    res.diagnostics.iter().find(|(n, _)| *n == name).map_or(f64::NAN, |d| d.1)
}

fn monitor_codes(res: &rotalign_core::align::AlignResult) -> Vec<&'static str> {
    res.findings.iter().map(|f| f.code).filter(|c| ["disturbance", "innovation_velocity"].contains(c)).collect()
}

/// A base translation along the IMU's z axis (the rotation axis: a fixed direction of the
/// carrier on every scheme) with velocity `peak`·sin²(π(t − t0)/0.5 s) over 0.5 s, in the
/// accelerometer increments as u(t_k) − u(t_(k−1)).
fn bump(log: &ImuLog, t0: f64, peak: f64) -> ImuLog {
    let u = |t: f64| {
        let tau = t - t0;
        if (0.0..0.5).contains(&tau) {
            peak * (std::f64::consts::PI * tau / 0.5).sin().powi(2)
        } else {
            0.0
        }
    };
    let mut out = log.clone();
    for k in 0..out.len() {
        let (t1, h) = (out.t[k], out.dt(k));
        out.dv[k][2] += u(t1) - u(t1 - h);
    }
    out
}

// Why the NIS was 0.015: the velocity error is a random walk of step variance q observed with
// noise r = σ_v², while the true measurement noise is 0. The filter's steady prior variance is
// P⁻ = (q + √(q² + 4qr))/2, its gain K = P⁻/(P⁻ + r); the true prior error follows
// e ← (1 − K)e + w, of variance q/(1 − (1 − K)²), so the mean NIS is that over P⁻ + r: 0.0155
// for q = (VRW)²·0.1 s and r = (1 mm/s)². The tilt terms add little on a turning IMU (20 %
// tolerance). From the log's own bounded noise (about 0, σ_v at the 1 µm/s floor or the
// estimate's 3σ of a few µm/s), the mean NIS is 1: 14,400 updates of χ²₁ have a mean with σ
// √(2/14,400) = 0.012, so [0.94, 1.06] is a 5σ band.
#[test]
fn the_mean_nis_is_one_with_the_logs_own_velocity_noise() {
    let log = clean(SchemeKind::Improved, 31);
    let q = VRW * VRW * 0.1;
    let r: f64 = 1e-6;
    let p = 0.5 * (q + (q * q + 4.0 * q * r).sqrt());
    let k = p / (p + r);
    let expected_old = q / (1.0 - (1.0 - k).powi(2)) / (p + r);
    let old = align(&log, &config(Some(0.001))).unwrap();
    let nis_old = diagnostic(&old, "zero_velocity_mean_nis");
    assert!((nis_old / expected_old - 1.0).abs() < 0.2, "{nis_old} against {expected_old}");

    let new = align(&log, &config(None)).unwrap();
    let nis = diagnostic(&new, "zero_velocity_mean_nis");
    assert!((0.94..1.06).contains(&nis), "{nis}");
    let sigma_v = diagnostic(&new, "zero_velocity_sigma_mps");
    assert!(sigma_v < 0.05 * q.sqrt(), "σ_v {sigma_v} against the step noise {}", q.sqrt());
    assert!(new.findings.is_empty(), "{:?}", new.findings);
}

// The unhappy path of the noise model: a base that truly moves, its velocity white at every
// sample with 60 µm/s per axis (twice the one-step accelerometer noise): the log's bounded noise
// shows it, σ_v takes it (within 3σ of its estimate and 20 %: 8 blocks' batch means), and the
// monitor stays quiet, while a σ_v at the floor would read the micro-motion as disturbances.
#[test]
fn a_base_with_micro_motion_gets_its_sigma_from_the_log() {
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};
    let base = clean(SchemeKind::Improved, 32);
    let mut log = base.clone();
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(7);
    let sigma_u = 60e-6;
    let mut prev = [0.0; 3];
    for dv in log.dv.iter_mut() {
        for (axis, p) in prev.iter_mut().enumerate() {
            let z: f64 = StandardNormal.sample(&mut rng);
            let u = sigma_u * z;
            dv[axis] += u - *p;
            *p = u;
        }
    }
    let res = align(&log, &config(None)).unwrap();
    let sigma_v = diagnostic(&res, "zero_velocity_sigma_mps");
    assert!(sigma_v > 0.8 * sigma_u && sigma_v < 1.5 * sigma_u, "σ_v {sigma_v}");
    let nis = diagnostic(&res, "zero_velocity_mean_nis");
    assert!((0.85..1.06).contains(&nis), "{nis}");
    assert!(monitor_codes(&res).is_empty(), "{:?}", res.findings);
    let mut floor = config(None);
    floor.fine.velocity_noise = Some(1e-6);
    let at_floor = align(&log, &floor).unwrap();
    assert!(diagnostic(&at_floor, "zero_velocity_mean_nis") > 3.0);
}

// The monitor's power: a 0.5 s bump of 0.5 mm/s peak (a person stepping on the base) changes
// the velocity by up to 0.31 mm/s within one 0.1 s step, 10× the step noise √q = 31 µm/s, far
// beyond the family gate's 5.6σ: caught. Under σ_v = 1 mm/s the same bump is half a σ_v and
// nothing is seen (the filter's own bench, bench/disturbance_power.py, finds 10 mm/s there).
#[test]
fn a_small_bump_is_caught_and_was_not() {
    let log = bump(&clean(SchemeKind::Improved, 33), 200.0, 0.5e-3);
    let res = align(&log, &config(None)).unwrap();
    let burst = res.findings.iter().find(|f| f.code == "disturbance");
    let burst = burst.unwrap_or_else(|| panic!("no disturbance: {:?}", res.findings));
    assert!(burst.intervals.iter().any(|&(a, b)| a <= 200.6 && b >= 199.9), "{:?}", burst.intervals);
    let old = align(&log, &config(Some(0.001))).unwrap();
    assert!(monitor_codes(&old).is_empty(), "{:?}", old.findings);
}
