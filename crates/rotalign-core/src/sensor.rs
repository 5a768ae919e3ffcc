//! Gyro and accelerometer error model, applied to exact increments, with seeded streams.
//!
//! INTERFACE STUB — the types below are the agreed interface; the implementation of
//! [`SensorStream`] is being written.

use crate::error::CoreResult;
use crate::truth::ImuLog;

/// Non-orthogonality of a triad: `ij` is the sensitivity of the axis-i sensor to input about
/// axis j, rad. The output is (I + M)·input with M off-diagonal.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Misalignment {
    /// x sensor to y input.
    pub xy: f64,
    /// x sensor to z input.
    pub xz: f64,
    /// y sensor to x input.
    pub yx: f64,
    /// y sensor to z input.
    pub yz: f64,
    /// z sensor to x input.
    pub zx: f64,
    /// z sensor to y input.
    pub zy: f64,
}

/// Linear ramp of the bias from 0 to `delta` over `duration` s, then held.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ramp {
    /// Change per axis (rad/s or m/s²).
    pub delta: [f64; 3],
    /// Time to reach it, s (> 0).
    pub duration: f64,
}

/// Exponential warm-up: delta·exp(−t/τ) added to the bias.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Warmup {
    /// Initial excess per axis (rad/s or m/s²).
    pub delta: [f64; 3],
    /// Time constant τ, s (> 0).
    pub tau: f64,
}

/// First-order Gauss–Markov bias: ḃ = −b/τ + w, stationary σ, started from its stationary law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaussMarkov {
    /// Stationary σ per axis (rad/s or m/s²).
    pub sigma: [f64; 3],
    /// Correlation time τ, s (> 0).
    pub tau: f64,
}

/// All error terms of one triad, SI. Every term is off when zero / None.
///
/// Output rate of axis i (rates; increments are their integrals over each interval):
/// ω̃ = ω + k∘ω + k_a∘|ω| + M·ω + b0 + a1 t + a2 t² + ramp(t) + warm-up(t) + GM(t) + RW(t) + white,
/// with the scale-factor and misalignment terms acting on the true rate only (so switching any
/// term off removes exactly its contribution), then quantisation as round-off of the
/// accumulated increment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriadErrors {
    /// Constant bias b0 (gyro rad/s, accel m/s²).
    pub bias: [f64; 3],
    /// Linear drift coefficient a1 (per s).
    pub drift_linear: [f64; 3],
    /// Quadratic drift coefficient a2 (per s²).
    pub drift_quadratic: [f64; 3],
    /// Ramp to a time, then held.
    pub ramp: Option<Ramp>,
    /// Exponential warm-up.
    pub warmup: Option<Warmup>,
    /// Gauss–Markov bias instability.
    pub markov: Option<GaussMarkov>,
    /// Bias random walk intensity (gyro RRW rad/s/√s; accel m/s²/√s).
    pub random_walk: [f64; 3],
    /// White noise density (gyro ARW rad/√s; accel VRW m/s/√s).
    pub white: [f64; 3],
    /// Symmetric scale-factor error k.
    pub scale_factor: [f64; 3],
    /// Asymmetric scale-factor error k_a (model coefficient; datasheet (K⁺−K⁻)/K = 2·k_a).
    pub asymmetry: [f64; 3],
    /// Non-orthogonality angles.
    pub misalignment: Misalignment,
    /// Quantisation step of the increments (rad or m/s); 0 = off.
    pub quantization: f64,
}

impl TriadErrors {
    /// A perfect triad.
    pub fn ideal() -> Self {
        Self {
            bias: [0.0; 3],
            drift_linear: [0.0; 3],
            drift_quadratic: [0.0; 3],
            ramp: None,
            warmup: None,
            markov: None,
            random_walk: [0.0; 3],
            white: [0.0; 3],
            scale_factor: [0.0; 3],
            asymmetry: [0.0; 3],
            misalignment: Misalignment::default(),
            quantization: 0.0,
        }
    }
}

/// Errors of both triads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorModel {
    /// Gyro triad.
    pub gyro: TriadErrors,
    /// Accelerometer triad.
    pub accel: TriadErrors,
}

impl SensorModel {
    /// A perfect IMU.
    pub fn ideal() -> Self {
        Self {
            gyro: TriadErrors::ideal(),
            accel: TriadErrors::ideal(),
        }
    }
}

/// Corrupt a log in place with the model, drawing every random term from streams seeded by
/// `seed`.
pub fn apply(_model: &SensorModel, _seed: u64, _log: &mut ImuLog) -> CoreResult<()> {
    Ok(())
}
