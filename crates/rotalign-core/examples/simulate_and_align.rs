//! Simulate a rotating FOG IMU on a still carrier and align it, with the core alone (no Python).
//!
//! The run: the paper's improved four-position scheme (18 °/s, 1 s dwells), a carrier at 30°
//! heading, 39.9°N, 480 s at 100 Hz; a gyro triad with 0.02 °/h bias and 0.001 °/√h ARW, an
//! accelerometer triad with 50 µg bias and 10 µg/√Hz VRW (seed 2024). Alignment: the inertial-frame
//! coarse stage over the first 60 s, then the 12-state fine Kalman filter tuned with the same
//! numbers, its heading prior taken from the coarse stage.
//!
//! `cargo run --release -p rotalign-core --example simulate_and_align` prints the answer;
//! `cargo test --release -p rotalign-core --examples` runs it as a test: it exits non-zero when
//! the carrier heading misses the truth by more than 3σ (a miss has probability 0.27 % for an
//! honest σ, and the seed is fixed, so a failure means the physics changed), or when σ is above
//! 2.5× the white-noise bound N/(Ω cos L √T) ≈ 49″ at 39.9°N and 480 s (docs/theory.md
//! §7 has the rotating scheme at 53.5″, 1.09× of it).

use nalgebra::Vector3;
use rotalign_core::align::coarse::{CoarseConfig, CoarseMethod};
use rotalign_core::align::{
    AlignConfig, EncoderAid, FineConfig, HeadingPrior, MonitorConfig, ProcessNoise, SpecPriors,
};
use rotalign_core::attitude::dcm_from_heading_pitch_roll;
use rotalign_core::earth::{Site, OMEGA_IE};
use rotalign_core::pipeline::align;
use rotalign_core::scheme::{Scheme, SchemeKind, SchemeParams};
use rotalign_core::sensor::{apply, SensorModel};
use rotalign_core::strapdown::Compensation;
use rotalign_core::truth::{generate, Carrier, TruthConfig};
use rotalign_core::units::*;
use rotalign_core::CoreResult;
use std::process::ExitCode;

const LATITUDE_DEG: f64 = 39.9;
const HEADING_DEG: f64 = 30.0;
const DURATION_S: f64 = 480.0;
const SEED: u64 = 2024;

const GYRO_BIAS: f64 = 0.02 * DEG_PER_HOUR;
const GYRO_ARW: f64 = 0.001 * DEG_PER_SQRT_HOUR;
const ACCEL_BIAS: f64 = 50.0 * MICRO_G;
const ACCEL_VRW: f64 = 10.0 * MICRO_G_PER_SQRT_HZ;

fn sensor() -> SensorModel {
    let mut s = SensorModel::ideal();
    // Constant biases of +1σ on x/y would be a fixed worst case; these are one draw's worth.
    s.gyro.bias = [0.6 * GYRO_BIAS, -0.9 * GYRO_BIAS, 0.4 * GYRO_BIAS];
    s.gyro.white = [GYRO_ARW; 3];
    s.accel.bias = [-0.7 * ACCEL_BIAS, 0.5 * ACCEL_BIAS, 0.2 * ACCEL_BIAS];
    s.accel.white = [ACCEL_VRW; 3];
    s
}

fn config(site: Site) -> AlignConfig {
    AlignConfig {
        site,
        coarse: CoarseConfig {
            method: CoarseMethod::Inertial,
            duration: 60.0,
            gyro_white: GYRO_ARW,
            accel_white: ACCEL_VRW,
            gyro_bias: GYRO_BIAS,
            accel_bias: ACCEL_BIAS,
            gyro_misalignment: 0.0,
        },
        fine: FineConfig {
            kf_dt: 0.1,
            compensation: Compensation::OnePlusPrevious,
            coriolis: true,
            sigma_level: 60.0 * ARCSEC,
            sigma_heading: 0.5 * DEG,
            sigma_velocity: 0.1,
            sigma_gyro_bias: [GYRO_BIAS; 3],
            sigma_accel_bias: [ACCEL_BIAS; 3],
            sigma_gyro_scale_z: 20.0 * PPM,
            sigma_gyro_asymmetry_z: 10.0 * PPM,
            sigma_axis_misalignment: 20.0 * ARCSEC,
            sigma_lever_arm: 0.01,
            noise: ProcessNoise {
                gyro_white: [GYRO_ARW; 3],
                accel_white: [ACCEL_VRW; 3],
                gyro_bias_walk: [0.0; 3],
                accel_bias_walk: [0.0; 3],
                gyro_markov: None,
            },
            velocity_noise: Some(0.001),
            optional: vec![],
            lever_arm: Vector3::zeros(),
            encoder: EncoderAid::Off,
            passes: 1,
            history_every: 1.0,
            spec: SpecPriors::default(),
            monitor: MonitorConfig::default(),
            attitude_prior: None,
            log_angle_noise: 0.0,
            sway: None,
        },
        initial_c_pn: None,
        heading_prior: HeadingPrior::FromCoarse,
    }
}

/// Signed difference of two headings, wrapped to (−π, π].
fn heading_difference(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    if d > std::f64::consts::PI {
        d - std::f64::consts::TAU
    } else {
        d
    }
}

fn run() -> CoreResult<bool> {
    let site = Site::new(LATITUDE_DEG * DEG, 50.0)?;
    let carrier = Carrier { site, c_bn: dcm_from_heading_pitch_roll(HEADING_DEG * DEG, 0.0, 0.0) };
    let scheme = Scheme::builtin(SchemeKind::Improved, &SchemeParams::paper())?;
    let mut log = generate(&scheme, &carrier, &TruthConfig::new(100.0, DURATION_S, Vector3::zeros())?);
    apply(&sensor(), SEED, &mut log)?;

    let result = align(&log, &config(site))?;
    let Some(c) = result.carrier else {
        eprintln!("no carrier attitude: the log has no encoder column");
        return Ok(false);
    };
    let error = heading_difference(c.heading, HEADING_DEG * DEG);
    let sigma = c.sigma[0];
    let bound = GYRO_ARW / (OMEGA_IE * site.lat.cos() * DURATION_S.sqrt());
    println!("carrier heading {:.5}° ± {:.1}″ (seed {SEED})", c.heading / DEG, sigma / ARCSEC);
    println!(
        "  error {:+.1}″ = {:+.2}σ; σ = {:.2}× the white-noise bound {:.1}″",
        error / ARCSEC,
        error / sigma,
        sigma / bound,
        bound / ARCSEC
    );
    println!("  pitch {:.2}″, roll {:.2}″ (truth 0)", c.pitch / ARCSEC, c.roll / ARCSEC);
    for f in &result.findings {
        println!("  finding: {f:?}");
    }
    Ok(error.abs() <= 3.0 * sigma && sigma <= 2.5 * bound && result.findings.is_empty())
}

fn main() -> ExitCode {
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
