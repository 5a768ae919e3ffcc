//! Monte Carlo: N seeded simulate + align runs in parallel, with per-run final errors and the
//! error/σ histories.
//!
//! Run i draws its sensor errors from seed [`run_seed`](base, i) — a SplitMix64 mix of the base
//! seed and the run index — so a run's result does not depend on the thread count, on the
//! batch it was computed in, or on the other runs. The truth log is exact and the same for every
//! run; it is generated once.
//!
//! The truth is the configured installation (axis tilt included, `truth::imu_attitude_pn`); on
//! a swaying carrier ([`Scenario::sea`]) the instantaneous attitudes of `sea::kinematics`.
//! Errors are estimate − truth: heading clockwise-positive (= +φ_U for a level IMU), pitch and
//! roll as Euler-angle differences, all in rad, wrapped to (−π, π].
//!
//! API: [`Scenario`], [`TurnOnSpread`], [`RunOutcome`], [`McResult`] (with [`McResult::rms`] and
//! [`McResult::mean_sigma`]), [`run`], [`run_seed`].

use crate::attitude::{heading_pitch_roll_from_dcm, wrap_pi};
use crate::config::AlignConfig;
use crate::error::{CoreError, CoreResult};
use crate::pipeline::align;
use crate::scheme::Scheme;
use crate::sea::{generate_at_sea, kinematics, SeaState};
use crate::sensor::{apply, SensorModel};
use crate::truth::{generate, imu_attitude_pn, Carrier, ImuLog, TruthConfig};
use nalgebra::Matrix3;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rand_xoshiro::Xoshiro256PlusPlus;
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Run-to-run (turn-on) spread of the constant biases: each run adds a fresh N(0, σ²) constant
/// to every axis's bias, drawn from its own stream of the run seed. Zero σ = off.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TurnOnSpread {
    /// Gyro bias 1σ per axis, rad/s.
    pub gyro_bias: [f64; 3],
    /// Accelerometer bias 1σ per axis, m/s².
    pub accel_bias: [f64; 3],
}

/// Stream number of the turn-on draws (the sensor model's streams are numbered below 1024).
const TURN_ON_STREAM: u64 = 4096;

impl TurnOnSpread {
    /// The sensor model of one run: `base` with this run's turn-on biases added.
    pub fn draw(&self, base: &SensorModel, seed: u64) -> SensorModel {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed ^ TURN_ON_STREAM.wrapping_mul(0x9E37_79B9_7F4A_7C15));
        let mut m = *base;
        for i in 0..3 {
            let n: f64 = StandardNormal.sample(&mut rng);
            m.gyro.bias[i] += self.gyro_bias[i] * n;
        }
        for i in 0..3 {
            let n: f64 = StandardNormal.sample(&mut rng);
            m.accel.bias[i] += self.accel_bias[i] * n;
        }
        m
    }
}

/// One Monte Carlo study.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// Rotation scheme.
    pub scheme: Scheme,
    /// The carrier's mean attitude and site.
    pub carrier: Carrier,
    /// The carrier's sway (`SeaState::default()`: a still carrier, the closed-form truth).
    pub sea: SeaState,
    /// Sampling of the truth.
    pub truth: TruthConfig,
    /// Sensor errors of the simulated IMU.
    pub sensor: SensorModel,
    /// Run-to-run spread of the constant biases.
    pub turn_on: TurnOnSpread,
    /// Alignment configuration (its tuning may differ from the simulated sensor).
    pub align: AlignConfig,
    /// Base seed.
    pub seed: u64,
}

/// The seed of run `index` of a study with base seed `base` (SplitMix64 finaliser).
pub fn run_seed(base: u64, index: u64) -> u64 {
    let mut z = base ^ index.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(0x632B_E59B_D9B4_E019);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// One run's outcome.
#[derive(Clone, Debug, PartialEq)]
pub struct RunOutcome {
    /// Run index.
    pub index: usize,
    /// Seed of its sensor errors.
    pub seed: u64,
    /// Its turn-on gyro bias (the scenario's constant plus the drawn spread), rad/s.
    pub gyro_bias: [f64; 3],
    /// Its turn-on accelerometer bias, m/s².
    pub accel_bias: [f64; 3],
    /// Final IMU (heading, pitch, roll) error, rad.
    pub imu_error: [f64; 3],
    /// Final IMU 1σ, rad.
    pub imu_sigma: [f64; 3],
    /// Final carrier error (needs θ), rad.
    pub carrier_error: Option<[f64; 3]>,
    /// IMU error at each history time, rad.
    pub history_error: Vec<[f64; 3]>,
    /// IMU 1σ at each history time, rad.
    pub history_sigma: Vec<[f64; 3]>,
    /// Coarse-alignment IMU error at the log start (heading, pitch, roll), rad.
    pub coarse_error: [f64; 3],
    /// Coarse-alignment estimated 1σ (level, heading), rad.
    pub coarse_sigma: [f64; 2],
}

/// All runs.
#[derive(Clone, Debug, PartialEq)]
pub struct McResult {
    /// History times, s (common to all runs).
    pub history_t: Vec<f64>,
    /// Runs in index order.
    pub runs: Vec<RunOutcome>,
}

impl McResult {
    /// RMS over runs of the final IMU errors (heading, pitch, roll), rad.
    pub fn rms(&self) -> [f64; 3] {
        self.rms_over_runs(|r| r.imu_error)
    }
    /// Root-mean-square over runs of the final filter σ (heading, pitch, roll), rad.
    pub fn mean_sigma(&self) -> [f64; 3] {
        self.rms_over_runs(|r| r.imu_sigma)
    }
    fn rms_over_runs(&self, field: impl Fn(&RunOutcome) -> [f64; 3]) -> [f64; 3] {
        let n = self.runs.len().max(1) as f64;
        let mut s = [0.0; 3];
        for r in &self.runs {
            for (si, e) in s.iter_mut().zip(field(r)) {
                *si += e * e;
            }
        }
        s.map(|v| (v / n).sqrt())
    }
}

/// Stream number of a run's sea phases (random-phase studies).
const SEA_PHASE_STREAM: u64 = 8192;

impl Scenario {
    /// The scenario of one run with every sinusoid of the sea at a phase drawn uniformly from
    /// the run seed (the sea as a random process; amplitudes and periods kept).
    fn with_random_sea_phases(&self, seed: u64) -> Self {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed ^ SEA_PHASE_STREAM.wrapping_mul(0x9E37_79B9_7F4A_7C15));
        let mut sc = self.clone();
        let s = &mut sc.sea;
        for group in [&mut s.pitch, &mut s.roll, &mut s.yaw, &mut s.surge, &mut s.sway, &mut s.heave] {
            for h in group.iter_mut() {
                // The angle of a standard normal pair is uniform.
                let (a, b): (f64, f64) = (StandardNormal.sample(&mut rng), StandardNormal.sample(&mut rng));
                h.phase = b.atan2(a);
            }
        }
        sc
    }

    /// True IMU attitude C_p^n at t.
    fn imu_truth(&self, t: f64) -> Matrix3<f64> {
        if self.sea.is_still() {
            imu_attitude_pn(&self.scheme, &self.carrier, &self.truth, t)
        } else {
            kinematics(&self.scheme, &self.carrier, &self.truth, &self.sea, t).c_pn
        }
    }
    /// True carrier attitude C_b^n at t.
    fn carrier_truth(&self, t: f64) -> Matrix3<f64> {
        if self.sea.is_still() {
            self.carrier.c_bn
        } else {
            kinematics(&self.scheme, &self.carrier, &self.truth, &self.sea, t).c_bn
        }
    }
}

fn angle_errors(est: &Matrix3<f64>, truth: &Matrix3<f64>) -> [f64; 3] {
    let (he, pe, re) = heading_pitch_roll_from_dcm(est);
    let (ht, pt, rt) = heading_pitch_roll_from_dcm(truth);
    [wrap_pi(he - ht), wrap_pi(pe - pt), wrap_pi(re - rt)]
}

/// One run: the outcome and the history times.
fn one_run(sc: &Scenario, truth_log: &ImuLog, index: usize) -> CoreResult<(RunOutcome, Vec<f64>)> {
    let seed = run_seed(sc.seed, index as u64);
    let mut log = truth_log.clone();
    let sensor = sc.turn_on.draw(&sc.sensor, seed);
    apply(&sensor, seed, &mut log)?;
    let res = align(&log, &sc.align)?;
    let t_end = res.t_end;
    let truth_end = sc.imu_truth(t_end);
    let imu_error = angle_errors(&res.imu.c_n, &truth_end);
    let carrier_error = res.carrier.map(|c| angle_errors(&c.c_n, &sc.carrier_truth(t_end)));
    let history_error = res
        .history
        .t
        .iter()
        .zip(&res.history.attitude)
        .map(|(&t, a)| {
            let (ht, pt, rt) = heading_pitch_roll_from_dcm(&sc.imu_truth(t));
            [wrap_pi(a[0] - ht), wrap_pi(a[1] - pt), wrap_pi(a[2] - rt)]
        })
        .collect();
    let coarse_error = angle_errors(&res.coarse.c_pn_start, &sc.imu_truth(log.t_start));
    let outcome = RunOutcome {
        index,
        seed,
        gyro_bias: sensor.gyro.bias,
        accel_bias: sensor.accel.bias,
        imu_error,
        imu_sigma: res.imu.sigma,
        carrier_error,
        history_error,
        history_sigma: res.history.sigma,
        coarse_error,
        coarse_sigma: [res.coarse.sigma_level, res.coarse.sigma_heading],
    };
    Ok((outcome, res.history.t))
}

/// [`run`] with each run's sea phases drawn from its seed (`random_sea_phases`), so that the
/// runs sample the sea as a random process instead of repeating one realisation; each run then
/// generates its own truth.
pub fn run_on_sea(
    sc: &Scenario,
    first: usize,
    count: usize,
    done: &AtomicUsize,
    random_sea_phases: bool,
) -> CoreResult<McResult> {
    if !random_sea_phases || sc.sea.is_still() {
        return run(sc, first, count, done);
    }
    if count == 0 {
        return Err(CoreError::invalid("runs", "at least one run"));
    }
    let outcomes: Vec<CoreResult<(RunOutcome, Vec<f64>)>> = (first..first + count)
        .into_par_iter()
        .map(|i| {
            let run_sc = sc.with_random_sea_phases(run_seed(sc.seed, i as u64));
            let r = generate_at_sea(&run_sc.scheme, &run_sc.carrier, &run_sc.truth, &run_sc.sea)
                .and_then(|log| one_run(&run_sc, &log, i));
            done.fetch_add(1, Ordering::Relaxed);
            r
        })
        .collect();
    collect(outcomes, count)
}

fn collect(outcomes: Vec<CoreResult<(RunOutcome, Vec<f64>)>>, count: usize) -> CoreResult<McResult> {
    let mut history_t = Vec::new();
    let mut runs = Vec::with_capacity(count);
    for (k, r) in outcomes.into_iter().enumerate() {
        let (outcome, t) = r?;
        // Every run shares the schedule and the filter rate, so the history times are common.
        if k == 0 {
            history_t = t;
        }
        runs.push(outcome);
    }
    Ok(McResult { history_t, runs })
}

/// Runs `first .. first + count` of a study, in parallel; `done` counts finished runs (for a
/// progress display).
pub fn run(sc: &Scenario, first: usize, count: usize, done: &AtomicUsize) -> CoreResult<McResult> {
    if count == 0 {
        return Err(CoreError::invalid("runs", "at least one run"));
    }
    let truth_log = if sc.sea.is_still() {
        generate(&sc.scheme, &sc.carrier, &sc.truth)
    } else {
        generate_at_sea(&sc.scheme, &sc.carrier, &sc.truth, &sc.sea)?
    };
    let outcomes: Vec<CoreResult<(RunOutcome, Vec<f64>)>> = (first..first + count)
        .into_par_iter()
        .map(|i| {
            let r = one_run(sc, &truth_log, i);
            done.fetch_add(1, Ordering::Relaxed);
            r
        })
        .collect();
    collect(outcomes, count)
}
