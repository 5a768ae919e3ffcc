//! Shared scenario builders for the integration tests: docs/theory.md §7 tuning and truth logs.
#![allow(dead_code)]

use nalgebra::Vector3;
use rotalign_core::align::coarse::{CoarseConfig, CoarseMethod};
use rotalign_core::align::{AlignConfig, EncoderAid, FineConfig, MonitorConfig, ProcessNoise, SpecPriors};
use rotalign_core::attitude::dcm_from_heading_pitch_roll;
use rotalign_core::earth::Site;
use rotalign_core::scheme::{Scheme, SchemeKind, SchemeParams};
use rotalign_core::strapdown::Compensation;
use rotalign_core::truth::{generate, Carrier, ImuLog, TruthConfig};
use rotalign_core::units::*;

/// docs/theory.md §7: 12-state KF, heading prior 0.5°, level 60", ε 0.02 °/h, ∇ 50 µg, ARW 0.001,
/// VRW 10 µg/√Hz, σ_v = 1 mm/s, KF step 0.1 s.
pub fn theory_fine() -> FineConfig {
    FineConfig {
        kf_dt: 0.1,
        compensation: Compensation::OnePlusPrevious,
        coriolis: true,
        sigma_level: 60.0 * ARCSEC,
        sigma_heading: 0.5 * DEG,
        sigma_velocity: 0.1,
        sigma_gyro_bias: [0.02 * DEG_PER_HOUR; 3],
        sigma_accel_bias: [50.0 * MICRO_G; 3],
        sigma_gyro_scale_z: 20.0 * PPM,
        sigma_gyro_asymmetry_z: 10.0 * PPM,
        sigma_axis_misalignment: 20.0 * ARCSEC,
        sigma_lever_arm: 0.01,
        noise: ProcessNoise {
            gyro_white: [0.001 * DEG_PER_SQRT_HOUR; 3],
            accel_white: [10.0 * MICRO_G_PER_SQRT_HZ; 3],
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
    }
}

pub fn theory_align(lat_deg: f64) -> AlignConfig {
    AlignConfig {
        site: Site::new(lat_deg * DEG, 50.0).unwrap(),
        coarse: CoarseConfig {
            method: CoarseMethod::Inertial,
            duration: 60.0,
            gyro_white: 0.001 * DEG_PER_SQRT_HOUR,
            accel_white: 10.0 * MICRO_G_PER_SQRT_HZ,
            gyro_bias: 0.02 * DEG_PER_HOUR,
            accel_bias: 50.0 * MICRO_G,
            gyro_misalignment: 0.0,
        },
        fine: theory_fine(),
        initial_c_pn: None,
        // The docs/theory.md test vectors are stated for the fixed 0.5° prior.
        heading_prior: rotalign_core::align::HeadingPrior::Given,
    }
}

pub fn scheme(kind: SchemeKind) -> Scheme {
    let mut p = SchemeParams::paper();
    if kind == SchemeKind::TwoPosition {
        // "move in the middle" of 480 s (docs/theory.md §7).
        p.dwell = 240.0 - 0.5 * 10.3151;
    }
    Scheme::builtin(kind, &p).unwrap()
}

pub fn carrier(lat_deg: f64, heading_deg: f64) -> Carrier {
    Carrier {
        site: Site::new(lat_deg * DEG, 50.0).unwrap(),
        c_bn: dcm_from_heading_pitch_roll(heading_deg * DEG, 0.0, 0.0),
    }
}

pub fn truth(s: &Scheme, car: &Carrier, duration: f64, rate_hz: f64) -> ImuLog {
    generate(s, car, &TruthConfig::new(rate_hz, duration, Vector3::zeros()).unwrap())
}

/// The §7 tuning's truth model: white ARW/VRW and run-to-run constant biases of the filter's
/// prior (0.02 °/h, 50 µg), so the filter model is exactly the simulated one.
pub fn matched_study(kind: SchemeKind, seed: u64) -> rotalign_core::montecarlo::Scenario {
    use rotalign_core::montecarlo::{Scenario, TurnOnSpread};
    use rotalign_core::sensor::SensorModel;
    let mut sensor = SensorModel::ideal();
    sensor.gyro.white = [0.001 * DEG_PER_SQRT_HOUR; 3];
    sensor.accel.white = [10.0 * MICRO_G_PER_SQRT_HZ; 3];
    Scenario {
        scheme: scheme(kind),
        carrier: carrier(39.9, 0.0),
        sea: rotalign_core::sea::SeaState::default(),
        truth: TruthConfig::new(100.0, 480.0, Vector3::zeros()).unwrap(),
        sensor,
        turn_on: TurnOnSpread { gyro_bias: [0.02 * DEG_PER_HOUR; 3], accel_bias: [50.0 * MICRO_G; 3] },
        align: theory_align(39.9),
        seed,
    }
}

/// Two-sided χ² band of the ratio RMS/σ for n independent N(0, σ²) errors at confidence `conf`,
/// from the Wilson–Hilferty approximation χ²_p ≈ n(1 − 2/(9n) + z_p√(2/(9n)))³ (accurate to
/// < 0.5% of the quantile for n ≥ 10).
pub fn chi_ratio_band(n: usize, z: f64) -> (f64, f64) {
    let n = n as f64;
    let a = 2.0 / (9.0 * n);
    let q = |z: f64| n * (1.0 - a + z * a.sqrt()).powi(3);
    ((q(-z) / n).sqrt(), (q(z) / n).sqrt())
}

/// z of the two-sided 99% band.
pub const Z99: f64 = 2.575_829;
