//! Lost and repeated records under counter time stamps (issue #14, Build 6), counted sample by
//! sample against the encoder: exact where the rate across the gap is linear (a steady turn,
//! inside the turntable's constant acceleration), a range where it is not (the gap holds the
//! start or the end of a ramp), none at rest (records lost there carry no turn).

mod common;
use common::*;
use nalgebra::Vector3;
use rotalign_core::align::EncoderAid;
use rotalign_core::checks::encoder_fit;
use rotalign_core::scheme::{Scheme, SchemeKind, SchemeParams};
use rotalign_core::sensor::{apply, SensorModel};
use rotalign_core::truth::{generate, ImuLog, TruthConfig};
use rotalign_core::units::*;

fn sensor() -> SensorModel {
    let mut m = SensorModel::ideal();
    m.gyro.white = [0.001 * DEG_PER_SQRT_HOUR; 3];
    m.accel.white = [10.0 * MICRO_G_PER_SQRT_HZ; 3];
    m.gyro.bias = [0.02 * DEG_PER_HOUR; 3];
    m
}

fn clean(kind: SchemeKind) -> ImuLog {
    let s = Scheme::builtin(kind, &SchemeParams::paper()).unwrap();
    let mut l = generate(&s, &carrier(39.9, 30.0), &TruthConfig::new(100.0, 480.0, Vector3::zeros()).unwrap());
    apply(&sensor(), 5, &mut l).unwrap();
    l
}

/// `run` records from sample `at` dropped under counter time stamps: the later records keep
/// their increments and readings, the time column stays the counter's.
fn lost(log: &ImuLog, at: usize, run: usize) -> ImuLog {
    let keep: Vec<usize> = (0..log.len()).filter(|&k| !(at..at + run).contains(&k)).collect();
    ImuLog {
        t: log.t[..keep.len()].to_vec(),
        dtheta: keep.iter().map(|&k| log.dtheta[k]).collect(),
        dv: keep.iter().map(|&k| log.dv[k]).collect(),
        theta: log.theta.as_ref().map(|th| keep.iter().map(|&k| th[k]).collect()),
        t_start: log.t_start,
    }
}

fn rate_deg(log: &ImuLog, k: usize) -> f64 {
    log.dtheta[k][2] / log.dt(k) / DEG
}

/// The first sample after 1 s whose rate is inside a move's ramp (`lo`..`hi` of the peak).
fn inside_ramp(log: &ImuLog, lo: f64, hi: f64) -> usize {
    let peak = (0..log.len()).map(|k| rate_deg(log, k).abs()).fold(0.0, f64::max);
    (100..log.len()).find(|&k| (lo * peak..hi * peak).contains(&rate_deg(log, k).abs())).unwrap()
}

/// Whether the true rate is linear in time over samples a..b (a steady turn or one ramp): its
/// per-sample changes agree within 0.01 °/s (the gyro noise puts 4e-4 °/s on their differences,
/// a ramp's start or end about 0.2 °/s).
fn linear_over(log: &ImuLog, a: usize, b: usize) -> bool {
    let step = |k: usize| rate_deg(log, k) - rate_deg(log, k - 1);
    (a + 1..b).all(|k| (step(k + 1) - step(k)).abs() < 0.01)
}

fn counts(log: &ImuLog) -> (f64, f64, f64, f64) {
    let mut cfg = theory_align(39.9);
    cfg.fine.encoder = EncoderAid::Heading { sigma: 2.0 * ARCSEC };
    // No fit (a still table): no record can be counted.
    encoder_fit(log, &cfg)
        .map_or((0.0, 0.0, 0.0, f64::NAN), |f| (f.records_lost, f.records_lost_max, f.records_repeated, f.first_step_s))
}

// A steady turn (continuous: 18°/s) and the inside of a ramp (two-position and improved: the
// rate linear in time, so the lost samples' mean rate is the mean of the two records around
// the gap): 1, 5 and 50 lost are counted exactly, at the sample (10 ms) where they were. The
// two-position case was read as 41 lost and 90 repeated by the row fit.
#[test]
fn runs_lost_on_a_steady_turn_or_inside_a_ramp_are_counted_exactly() {
    for kind in [SchemeKind::Continuous, SchemeKind::TwoPosition, SchemeKind::Improved] {
        let base = clean(kind);
        assert_eq!(counts(&base).0 + counts(&base).2, 0.0, "{kind:?} clean");
        let at = if kind == SchemeKind::Continuous { 24_000 } else { inside_ramp(&base, 0.2, 0.3) };
        for run in [1, 5, 50] {
            // Inside the ramp: a run that outlasts it is the next test's case.
            if !linear_over(&base, at - 2, at + run + 2) {
                // The ramps last 0.5 s from a fifth of the peak: 50 records outlast them (the
                // next test's case, a range).
                assert_eq!(run, 50, "{kind:?}");
                continue;
            }
            let (l, hi, rep, first) = counts(&lost(&base, at, run));
            assert_eq!((l, hi, rep), (run as f64, run as f64, 0.0), "{kind:?} {run} lost at {at}");
            assert!((first - (base.t[at] - base.t_start)).abs() <= 0.011, "{kind:?} first {first}");
        }
    }
}

// A gap over the end of a ramp (the rate rises, then holds, inside it): its mean rate is not the
// two records' mean, so no exact count exists; the range the rates around it allow holds the
// truth. A gap from rest into the ramp: records lost at rest carry no turn, so only a lower
// bound (the high end is infinite). A repeated record is one.
#[test]
fn gaps_over_a_ramp_change_give_a_range_that_holds_the_truth() {
    let base = clean(SchemeKind::TwoPosition);
    let end_of_ramp = inside_ramp(&base, 0.95, 1.01);
    let run = 50;
    let (l, hi, rep, _) = counts(&lost(&base, end_of_ramp - 25, run));
    assert!(l <= run as f64 && hi >= run as f64 && hi > l, "range [{l}, {hi}] for {run}");
    assert_eq!(rep, 0.0);
    let start = inside_ramp(&base, 0.01, 0.05);
    let (l, hi, _, _) = counts(&lost(&base, start - 10, run));
    assert!(l <= run as f64 && l >= 1.0 && hi.is_infinite(), "from rest [{l}, {hi}]");

    // A repeated record on a steady turn (continuous, 18°/s): its encoder reading repeats while
    // its gyro increment comes again, one sample's turn with the rate.
    let steady = clean(SchemeKind::Continuous);
    let k = 24_000;
    assert!(rate_deg(&steady, k).abs() > 10.0);
    let mut repeated = steady.clone();
    repeated.dtheta.insert(k, steady.dtheta[k]);
    repeated.dv.insert(k, steady.dv[k]);
    if let (Some(th), Some(orig)) = (repeated.theta.as_mut(), steady.theta.as_ref()) {
        th.insert(k, orig[k]);
    }
    repeated.t.push(steady.t[steady.len() - 1] + 0.01);
    let (l, _, rep, _) = counts(&repeated);
    assert_eq!((l, rep), (0.0, 1.0));
}

// A still IMU (the static scheme) turns only with the Earth: a lost record takes no table turn
// and, under counter time stamps, its Earth rotation goes with its time, so nothing is lost
// that the alignment needs and nothing can be counted: 1, 5 and 50 lost raise nothing.
#[test]
fn records_lost_at_rest_are_invisible_and_harmless() {
    let base = clean(SchemeKind::Static);
    for run in [1, 5, 50] {
        let (l, _, rep, _) = counts(&lost(&base, 24_000, run));
        assert_eq!((l, rep), (0.0, 0.0), "{run}");
    }
}
