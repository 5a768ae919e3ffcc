//! Alignment benchmarks (harness = false): prints medians (wall; best wall and mean thread CPU beside), throughput and the ratio to each
//! budget of the issue.
//!
//! * align 480 s at 100 Hz, 12-state filter at 10 Hz, one core — budget 20 ms (> 2.4 M samples/s),
//!   simulation excluded;
//! * the same with the encoder measurement and the rotation-axis states (15 + clone);
//! * the integrity checks alone (`checks::before_alignment`), 480 s — budget 7 ms (every check
//!   on may cost at most half the 15 ms alignment: the 1.5x);
//! * align a 2-hour 100 Hz log (720,000 samples) in the core (the CLI adds reading; see
//!   bench/align_cli.py);
//! * 1,000-run Monte Carlo of the improved scheme (simulate + align, 480 s, 100 Hz) on all
//!   cores — budget 30 s on this 2-core machine.
//!
//! `cargo bench --bench align_bench -- WORD…` runs only the rows whose name contains one of
//! the words (e.g. `28`, `2 h`, `Monte`), for profiling one row (`perf record` on the binary).

// The §7 configuration is the tests' (one definition).
#[path = "../tests/common/mod.rs"]
mod common;

use nalgebra::Vector3;
use rotalign_core::align::{AlignConfig, EncoderAid};
use rotalign_core::attitude::dcm_from_heading_pitch_roll;
use rotalign_core::checks::before_alignment;
use rotalign_core::earth::Site;
use rotalign_core::kalman::Block;
use rotalign_core::montecarlo::{run, Scenario};
use rotalign_core::pipeline::align;
use rotalign_core::scheme::{Scheme, SchemeKind, SchemeParams};
use rotalign_core::sensor::{apply, SensorModel};
use rotalign_core::truth::{generate, Carrier, ImuLog, TruthConfig};
use rotalign_core::units::*;
use std::sync::atomic::AtomicUsize;
use std::time::{Duration, Instant};

/// This thread's CPU time (Linux: the first field of /proc/thread-self/schedstat, ns), None
/// elsewhere: on a shared machine the figure other processes do not inflate. The kernel
/// brings it up to date only at its ticks and context switches, so it is read around all the
/// repetitions together (an error of a tick, ~4 ms, over all of them), not around each.
fn thread_cpu() -> Option<Duration> {
    let stat = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    stat.split_whitespace().next()?.parse().ok().map(Duration::from_nanos)
}

/// Wall-clock median and best of a row, and its mean CPU time per call (the median wall
/// time when no CPU clock).
struct Timing {
    median: Duration,
    best: Duration,
    cpu: Duration,
}

/// Time `reps` calls of `f` (after one warm-up call).
fn timing(reps: usize, mut f: impl FnMut()) -> Timing {
    f();
    let mut walls = Vec::with_capacity(reps);
    let cpu_start = thread_cpu();
    for _ in 0..reps {
        let t = Instant::now();
        f();
        walls.push(t.elapsed());
    }
    let cpu = cpu_start.zip(thread_cpu()).map(|(a, b)| b.saturating_sub(a) / reps as u32);
    walls.sort();
    Timing { median: walls[reps / 2], best: walls[0], cpu: cpu.unwrap_or(walls[reps / 2]) }
}

/// Noise and biases of the §7 tuning (white noise, constant biases).
fn sensor() -> SensorModel {
    let mut m = SensorModel::ideal();
    m.gyro.bias = [0.02 * DEG_PER_HOUR; 3];
    m.gyro.white = [0.001 * DEG_PER_SQRT_HOUR; 3];
    m.accel.bias = [50.0 * MICRO_G; 3];
    m.accel.white = [10.0 * MICRO_G_PER_SQRT_HZ; 3];
    m
}

/// Whether a row runs: no filter words given (cargo passes `--bench` itself), or one of them is
/// in its name.
fn wanted(name: &str) -> bool {
    let words: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    words.is_empty() || words.iter().any(|w| name.contains(w.as_str()))
}

fn report(name: &str, t: &Timing, samples: usize, budget: Duration) {
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    println!(
        "{name:<58} median {:>9.3} ms (best {:>8.3}, CPU {:>8.3})  {:>7.2} M samples/s  ratio to budget {:.2} (budget {:.0} ms)",
        ms(t.median),
        ms(t.best),
        ms(t.cpu),
        samples as f64 / t.median.as_secs_f64() / 1e6,
        t.median.as_secs_f64() / budget.as_secs_f64(),
        ms(budget)
    );
}

/// Time and report one alignment row, when wanted.
fn align_row(name: &str, log: &ImuLog, cfg: &AlignConfig, reps: usize, budget_ms: u64) {
    if wanted(name) {
        let t = timing(reps, || {
            std::hint::black_box(align(log, cfg).expect("align"));
        });
        report(name, &t, log.len(), Duration::from_millis(budget_ms));
    }
}

fn main() {
    let site = Site::new(39.9 * DEG, 50.0).expect("site");
    let carrier = Carrier { site, c_bn: dcm_from_heading_pitch_roll(30.0 * DEG, 0.0, 0.0) };
    let scheme = Scheme::builtin(SchemeKind::Improved, &SchemeParams::paper()).expect("scheme");
    let truth_cfg = TruthConfig::new(100.0, 480.0, Vector3::zeros()).expect("truth");
    let mut log = generate(&scheme, &carrier, &truth_cfg);
    apply(&sensor(), 7, &mut log).expect("sensor");
    let cfg = common::theory_align(39.9);
    println!("rotalign-core alignment benchmarks (single thread unless noted)");
    align_row("align 480 s @100 Hz, 12 states @10 Hz", &log, &cfg, 21, 20);
    let checks_row = "integrity checks alone, 480 s @100 Hz";
    if wanted(checks_row) {
        let t = timing(21, || {
            std::hint::black_box(before_alignment(&log, &cfg));
        });
        report(checks_row, &t, log.len(), Duration::from_millis(7));
    }
    let mut rich = cfg.clone();
    rich.fine.encoder = EncoderAid::Heading { sigma: 2.0 * ARCSEC };
    rich.fine.optional = vec![Block::GyroScaleZ, Block::GyroAsymmetryZ, Block::GyroAxisMisalignment];
    align_row("align 480 s @100 Hz, 16 states + encoder clone @10 Hz", &log, &rich, 21, 20);
    // The paper's sensor file as tuning: its scale factors, asymmetries, misalignments and ramp
    // are considered states (honest σ), the encoder brings the rotation-axis states.
    let mut paper = cfg.clone();
    let mut spec = SensorModel::ideal();
    spec.gyro.scale_factor = [20e-6, 10e-6, 15e-6];
    spec.gyro.asymmetry = [10e-6, 5e-6, 7e-6];
    let m = 10.0 * ARCSEC;
    spec.gyro.misalignment = rotalign_core::sensor::Misalignment { xy: m, xz: m, yx: m, yz: m, zx: m, zy: m };
    spec.gyro.ramp = Some(rotalign_core::sensor::Ramp { delta: [0.005 * DEG_PER_HOUR; 3], duration: 200.0 });
    paper.fine.spec = rotalign_core::align::SpecPriors::from_sensor(&spec.gyro, &spec.accel);
    paper.fine.encoder = EncoderAid::Heading { sigma: 2.0 * ARCSEC };
    align_row("align 480 s @100 Hz, paper spec considered + encoder (28 states)", &log, &paper, 11, 40);
    let mut three = cfg.clone();
    three.fine.passes = 3;
    align_row("align 480 s @100 Hz, 12 states, 3 passes", &log, &three, 11, 60);

    let long_row = "align 2 h @100 Hz (720,000 samples), core only";
    if wanted(long_row) {
        let long_cfg = TruthConfig::new(100.0, 7200.0, Vector3::zeros()).expect("truth");
        let mut long_log = generate(&scheme, &carrier, &long_cfg);
        apply(&sensor(), 8, &mut long_log).expect("sensor");
        align_row(long_row, &long_log, &cfg, 5, 720);
    }
    let mc_row = "Monte Carlo 1000 runs improved, simulate + align 480 s";
    if !wanted(mc_row) {
        return;
    }

    let sc = Scenario {
        scheme,
        carrier,
        sea: rotalign_core::sea::SeaState::default(),
        truth: truth_cfg,
        sensor: sensor(),
        turn_on: Default::default(),
        align: cfg,
        seed: 1,
    };
    let runs = 1000;
    let done = AtomicUsize::new(0);
    let t = Instant::now();
    let res = run(&sc, 0, runs, &done).expect("monte carlo");
    let el = t.elapsed();
    let threads = rayon::current_num_threads();
    println!(
        "{:<58} total {:>9.2} s   {:>7.1} runs/s on {threads} threads  ratio to budget {:.2} (budget 30 s)",
        mc_row,
        el.as_secs_f64(),
        runs as f64 / el.as_secs_f64(),
        el.as_secs_f64() / 30.0
    );
    std::hint::black_box(res);
}
