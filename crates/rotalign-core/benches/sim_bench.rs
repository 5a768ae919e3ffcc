//! Simulation throughput: exact truth increments, the full sensor error model, and both
//! streamed together, for 480 s at 100 Hz and at 2 kHz, on one core.
//!
//! Budget (design): truth + every error term on both triads, 48,000 samples, < 10 ms; other
//! rates are scaled by their sample count. Run with
//! `cargo bench -p rotalign-core --bench sim_bench`.

use nalgebra::Vector3;
use rotalign_core::attitude::dcm_from_heading_pitch_roll;
use rotalign_core::earth::Site;
use rotalign_core::scheme::{Scheme, SchemeKind, SchemeParams};
use rotalign_core::sensor::{apply, GaussMarkov, Misalignment, Ramp, SensorModel, SensorStream, TriadErrors, Warmup};
use rotalign_core::truth::{generate, Carrier, ImuLog, TruthConfig, TruthStream};
use rotalign_core::units::{
    ARCSEC, DEG_PER_HOUR, DEG_PER_HOUR_PER_SQRT_HOUR, DEG_PER_SQRT_HOUR, MICRO_G, MICRO_G_PER_SQRT_HOUR,
    MICRO_G_PER_SQRT_HZ, PPM,
};
use std::hint::black_box;
use std::time::Instant;

const DURATION: f64 = 480.0;
const BUDGET_S_PER_SAMPLE: f64 = 0.010 / 48_000.0;

/// Every term non-zero on both triads (navigation-grade sizes).
fn full_model() -> SensorModel {
    let mis = |a: f64| Misalignment { xy: a, xz: -a, yx: 0.5 * a, yz: a, zx: -0.7 * a, zy: a };
    let triad = |b: f64, white: f64, walk: f64, q: f64, m: f64| TriadErrors {
        bias: [b, -b, 0.5 * b],
        drift_linear: [1e-3 * b; 3],
        drift_quadratic: [1e-6 * b; 3],
        ramp: Some(Ramp { delta: [0.25 * b; 3], duration: 200.0 }),
        warmup: Some(Warmup { delta: [0.5 * b; 3], tau: 300.0 }),
        markov: Some(GaussMarkov { sigma: [0.2 * b; 3], tau: 300.0 }),
        random_walk: [walk; 3],
        white: [white; 3],
        scale_factor: [15.0 * PPM; 3],
        asymmetry: [7.0 * PPM; 3],
        misalignment: mis(m),
        quantization: q,
    };
    SensorModel {
        gyro: triad(
            0.02 * DEG_PER_HOUR,
            0.001 * DEG_PER_SQRT_HOUR,
            1e-3 * DEG_PER_HOUR_PER_SQRT_HOUR,
            0.05 * ARCSEC,
            10.0 * ARCSEC,
        ),
        accel: triad(50.0 * MICRO_G, 10.0 * MICRO_G_PER_SQRT_HZ, 1.0 * MICRO_G_PER_SQRT_HOUR, 1e-6, 20.0 * ARCSEC),
    }
}

/// Median and minimum wall time of `reps` runs after three warm-up runs.
fn time(reps: usize, mut run: impl FnMut() -> f64) -> (f64, f64) {
    for _ in 0..3 {
        black_box(run());
    }
    let mut t: Vec<f64> = (0..reps).map(|_| run()).collect();
    t.sort_by(f64::total_cmp);
    (t[reps / 2], t[0])
}

/// Which terms of a triad a breakdown row keeps.
type Keep = fn(&TriadErrors) -> TriadErrors;

/// Wall time of one `apply` on a fresh copy of the log (the copy is not timed).
fn apply_once(model: &SensorModel, stored: &ImuLog) -> f64 {
    let mut log = stored.clone();
    let start = Instant::now();
    apply(model, 7, &mut log).expect("valid model");
    let t = start.elapsed().as_secs_f64();
    black_box(&log);
    t
}

fn report(name: &str, n: usize, (median, min): (f64, f64)) {
    let budget = n as f64 * BUDGET_S_PER_SAMPLE;
    println!(
        "{name:<34} median {:>8.3} ms  min {:>8.3} ms  {:>6.2} M samples/s  {:>5.2} × budget ({:.1} ms)",
        median * 1e3,
        min * 1e3,
        n as f64 / median / 1e6,
        median / budget,
        budget * 1e3
    );
}

fn main() {
    let scheme = Scheme::builtin(SchemeKind::Improved, &SchemeParams::paper()).expect("paper scheme");
    let carrier = Carrier {
        site: Site::new(39.9f64.to_radians(), 50.0).expect("site"),
        c_bn: dcm_from_heading_pitch_roll(30f64.to_radians(), 0.0, 0.0),
    };
    let model = full_model();
    for (rate, reps) in [(100.0, 30), (2000.0, 20)] {
        let cfg = TruthConfig::new(rate, DURATION, Vector3::zeros()).expect("config");
        let n = cfg.samples();
        println!("--- improved scheme (c), {DURATION} s at {rate} Hz: {n} samples, {reps} repetitions");

        let truth_only = time(reps, || {
            let start = Instant::now();
            let mut acc = 0.0;
            for s in TruthStream::new(&scheme, &carrier, &cfg) {
                acc += s.dtheta.x + s.dv.z;
            }
            black_box(acc);
            start.elapsed().as_secs_f64()
        });
        report("truth only (TruthStream)", n, truth_only);

        let stored = generate(&scheme, &carrier, &cfg);
        let errors_only = time(reps, || apply_once(&model, &stored));
        report("errors only (apply on stored log)", n, errors_only);

        if rate == 100.0 {
            // Where the error time goes: each random term alone, the closed-form terms alone.
            let groups: [(&str, Keep); 4] = [
                ("  of which white noise", |e| TriadErrors { white: e.white, ..TriadErrors::ideal() }),
                ("  of which random walk", |e| TriadErrors { random_walk: e.random_walk, ..TriadErrors::ideal() }),
                ("  of which Gauss-Markov", |e| TriadErrors { markov: e.markov, ..TriadErrors::ideal() }),
                ("  of which closed-form terms", |e| TriadErrors {
                    white: [0.0; 3],
                    random_walk: [0.0; 3],
                    markov: None,
                    quantization: 0.0,
                    ..*e
                }),
            ];
            for (name, keep) in groups {
                let part = SensorModel { gyro: keep(&model.gyro), accel: keep(&model.accel) };
                report(name, n, time(reps, || apply_once(&part, &stored)));
            }
        }

        let both = time(reps, || {
            let start = Instant::now();
            let mut errors = SensorStream::new(&model, 7).expect("valid model");
            let (mut prev, mut acc) = (0.0, 0.0);
            for s in TruthStream::new(&scheme, &carrier, &cfg) {
                let (mut dth, mut dv): ([f64; 3], [f64; 3]) = (s.dtheta.into(), s.dv.into());
                errors.corrupt(prev, s.t, &mut dth, &mut dv);
                prev = s.t;
                acc += dth[0] + dv[2];
            }
            black_box(acc);
            start.elapsed().as_secs_f64()
        });
        report("truth + errors (streamed)", n, both);
    }
}
