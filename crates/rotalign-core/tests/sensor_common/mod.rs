//! Shared fixtures and statistical bands of the sensor tests.
#![allow(dead_code)] // each test binary uses its own subset

use nalgebra::Vector3;
use rotalign_core::attitude::dcm_from_heading_pitch_roll;
use rotalign_core::earth::Site;
use rotalign_core::scheme::{Scheme, SchemeKind, SchemeParams};
use rotalign_core::sensor::{apply, GaussMarkov, Misalignment, Ramp, SensorModel, TriadErrors, Warmup};
use rotalign_core::truth::{generate, Carrier, ImuLog, TruthConfig};
use rotalign_core::units::{
    ARCSEC, DEG_PER_HOUR, DEG_PER_HOUR_PER_SQRT_HOUR, DEG_PER_SQRT_HOUR, MICRO_G, MICRO_G_PER_SQRT_HOUR,
    MICRO_G_PER_SQRT_HZ, PPM,
};

/// Unit roundoff of f64.
pub const EPS: f64 = f64::EPSILON / 2.0;

/// Latitude of the reference runs (docs/theory.md: Beijing).
pub const LAT_DEG: f64 = 39.9;

/// The paper's improved scheme (c) at 18 °/s.
pub fn improved() -> Scheme {
    Scheme::builtin(SchemeKind::Improved, &SchemeParams::paper()).unwrap()
}

/// A level carrier at LAT_DEG with the given heading.
pub fn carrier(heading_deg: f64) -> Carrier {
    Carrier {
        site: Site::new(LAT_DEG.to_radians(), 50.0).unwrap(),
        c_bn: dcm_from_heading_pitch_roll(heading_deg.to_radians(), 0.0, 0.0),
    }
}

/// Exact increments of the improved scheme, level carrier heading 30°, at `rate_hz` for `duration` s.
pub fn truth_log(rate_hz: f64, duration: f64) -> ImuLog {
    generate(&improved(), &carrier(30.0), &TruthConfig::new(rate_hz, duration, Vector3::zeros()).unwrap())
}

/// A still, error-free input of n samples of length h starting at t = 0: the output is the error alone.
pub fn zero_log(n: usize, h: f64) -> ImuLog {
    ImuLog {
        t: (1..=n).map(|k| k as f64 * h).collect(),
        dtheta: vec![[0.0; 3]; n],
        dv: vec![[0.0; 3]; n],
        theta: None,
        t_start: 0.0,
    }
}

/// Corrupted copy of a log.
pub fn corrupted(model: &SensorModel, seed: u64, log: &ImuLog) -> ImuLog {
    let mut out = log.clone();
    apply(model, seed, &mut out).unwrap();
    out
}

/// Which triad a check is about.
#[derive(Clone, Copy, Debug)]
pub enum Triad {
    Gyro,
    Accel,
}

pub const TRIADS: [Triad; 2] = [Triad::Gyro, Triad::Accel];

pub fn triad_mut(model: &mut SensorModel, t: Triad) -> &mut TriadErrors {
    match t {
        Triad::Gyro => &mut model.gyro,
        Triad::Accel => &mut model.accel,
    }
}

pub fn samples(log: &ImuLog, t: Triad) -> &[[f64; 3]] {
    match t {
        Triad::Gyro => &log.dtheta,
        Triad::Accel => &log.dv,
    }
}

/// A model with every term of both triads on, at navigation-grade sizes (docs/theory.md §5):
/// gyro 0.02 °/h bias, 0.001 °/√h ARW, 0.003 °/h GM over 300 s …; accel 50 µg, 10 µg/√Hz ….
pub fn full_model() -> SensorModel {
    let gyro = TriadErrors {
        bias: [0.02, -0.015, 0.01].map(|v| v * DEG_PER_HOUR),
        drift_linear: [1e-5, -2e-5, 3e-5].map(|v| v * DEG_PER_HOUR),
        drift_quadratic: [1e-8, 2e-8, -1e-8].map(|v| v * DEG_PER_HOUR),
        ramp: Some(Ramp { delta: [0.005, 0.004, -0.003].map(|v| v * DEG_PER_HOUR), duration: 200.0 }),
        warmup: Some(Warmup { delta: [0.01, -0.02, 0.015].map(|v| v * DEG_PER_HOUR), tau: 300.0 }),
        markov: Some(GaussMarkov { sigma: [0.003, 0.004, 0.005].map(|v| v * DEG_PER_HOUR), tau: 300.0 }),
        random_walk: [1e-3, 2e-3, 1.5e-3].map(|v| v * DEG_PER_HOUR_PER_SQRT_HOUR),
        white: [0.001, 0.0012, 0.0008].map(|v| v * DEG_PER_SQRT_HOUR),
        scale_factor: [10.0, 15.0, 20.0].map(|v| v * PPM),
        asymmetry: [5.0, 7.0, 10.0].map(|v| v * PPM),
        misalignment: Misalignment {
            xy: 10.0 * ARCSEC,
            xz: -5.0 * ARCSEC,
            yx: 3.0 * ARCSEC,
            yz: 8.0 * ARCSEC,
            zx: -7.0 * ARCSEC,
            zy: 10.0 * ARCSEC,
        },
        quantization: 0.05 * ARCSEC,
    };
    let accel = TriadErrors {
        bias: [50.0, -40.0, 30.0].map(|v| v * MICRO_G),
        drift_linear: [0.01, -0.02, 0.015].map(|v| v * MICRO_G),
        drift_quadratic: [1e-5, -2e-5, 1e-5].map(|v| v * MICRO_G),
        ramp: Some(Ramp { delta: [5.0, -4.0, 3.0].map(|v| v * MICRO_G), duration: 150.0 }),
        warmup: Some(Warmup { delta: [20.0, 10.0, -15.0].map(|v| v * MICRO_G), tau: 200.0 }),
        markov: Some(GaussMarkov { sigma: [5.0, 6.0, 7.0].map(|v| v * MICRO_G), tau: 100.0 }),
        random_walk: [1.0, 2.0, 1.5].map(|v| v * MICRO_G_PER_SQRT_HOUR),
        white: [10.0, 12.0, 8.0].map(|v| v * MICRO_G_PER_SQRT_HZ),
        scale_factor: [30.0, 40.0, 50.0].map(|v| v * PPM),
        asymmetry: [3.0, 4.0, 5.0].map(|v| v * PPM),
        misalignment: Misalignment {
            xy: 20.0 * ARCSEC,
            xz: -15.0 * ARCSEC,
            yx: 12.0 * ARCSEC,
            yz: 9.0 * ARCSEC,
            zx: -11.0 * ARCSEC,
            zy: 14.0 * ARCSEC,
        },
        quantization: 1e-6,
    };
    SensorModel { gyro, accel }
}

/// Wilson–Hilferty quantile of χ²_ν at standard-normal deviate z (accurate to a few 1e-3
/// relative for ν ≥ 10 out to |z| = 5).
pub fn chi2_quantile(nu: f64, z: f64) -> f64 {
    let c = 2.0 / (9.0 * nu);
    nu * (1.0 - c + z * c.sqrt()).powi(3)
}

/// Band for (sample variance)/(true variance) from ν degrees of freedom at ±5σ: a false alarm
/// chance of ~6e-7 per check with the fixed seeds, so a failure means a wrong model.
pub fn variance_band(nu: f64) -> (f64, f64) {
    (chi2_quantile(nu, -5.0) / nu, chi2_quantile(nu, 5.0) / nu)
}

/// Sample correlation of two series.
pub fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    sab / (saa * sbb).sqrt()
}

/// Mean of squares (the variance estimate when the mean is known to be zero).
pub fn mean_square(a: &[f64]) -> f64 {
    a.iter().map(|x| x * x).sum::<f64>() / a.len() as f64
}

/// Column i of a triad's samples.
pub fn axis(s: &[[f64; 3]], i: usize) -> Vec<f64> {
    s.iter().map(|v| v[i]).collect()
}
