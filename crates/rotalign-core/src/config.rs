//! What an alignment is told: the configuration types every stage reads, and the estimate
//! record they hand on. Below both [`crate::align`] (the filter) and [`crate::checks`] (the data
//! and consistency checks), so neither has to import the other; [`crate::pipeline`] runs them in
//! order.
//!
//! - [`AlignConfig`] = site + [`CoarseConfig`] + [`FineConfig`] + start attitude + [`HeadingPrior`];
//! - [`FineConfig`]: priors, [`ProcessNoise`], the specification's further terms ([`SpecPriors`],
//!   [`DriftProfile`]), [`EncoderAid`], [`MonitorConfig`], the coarse stage's [`AttitudePrior`],
//!   a swaying base's [`SwayModel`] with its [`Line`]s;
//! - [`Estimate`]: one estimated sensor-error block with 1σ.
//!
//! All SI (rad, s, m); units are converted at the edges.

use crate::earth::Site;
use crate::error::{CoreError, CoreResult};
use crate::kalman::Block;
use crate::strapdown::Compensation;
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::TAU;

/// Everything alignment needs besides the data.
#[derive(Clone, Debug, PartialEq)]
pub struct AlignConfig {
    /// Where the carrier stands.
    pub site: Site,
    /// Coarse stage.
    pub coarse: CoarseConfig,
    /// Fine stage.
    pub fine: FineConfig,
    /// A known C_p^n at the start of the log; when given, the coarse stage only reports.
    pub initial_c_pn: Option<Matrix3<f64>>,
    /// Where the fine filter's initial heading σ comes from.
    pub heading_prior: HeadingPrior,
}

impl AlignConfig {
    /// The coarse stage's prior 1σ of the six gyro cross-couplings [xy, xz, yx, yz, zx, zy],
    /// rad, on a swaying base (where the sway rates make them matter): each the larger of the
    /// sensor specification's value and the tuning's one axis-misalignment figure, so a tuning
    /// whose other couplings are larger is not underbounded, and none is narrower than before.
    pub fn coupling_sigma(&self) -> [f64; 6] {
        self.fine.spec.gyro_misalignment.map(|m| m.max(self.coarse.gyro_misalignment))
    }
}

/// Source of the fine filter's initial heading 1σ.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HeadingPrior {
    /// `FineConfig::sigma_heading` as given (an explicit prior).
    Given,
    /// From the coarse stage's own σ_heading, times [`COARSE_PRIOR_SCALE`] (the default of the
    /// CLI and Python API); ignored when `initial_c_pn` is given.
    FromCoarse,
}

/// The fine filter's heading prior is this many coarse σ. The coarse window is part of the log
/// the fine filter reads again, so the coarse σ is not independent information: as a prior at
/// 1σ it would count the coarse window twice (−10% on the final σ of a 480 s log with a 60 s
/// window, below the white-noise bound). At 3σ the prior still covers the coarse error, and the
/// twice-counted share is 1/9 of the coarse information (≤ 1.5% on σ).
pub const COARSE_PRIOR_SCALE: f64 = 3.0;

/// Which coarse method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CoarseMethod {
    /// Double-vector TRIAD on means (still IMU only).
    Analytic,
    /// Inertial-frame (i0) Wahba solution; works while turning.
    Inertial,
}

impl CoarseMethod {
    /// Parse "analytic" / "inertial".
    pub fn parse(name: &str) -> CoreResult<Self> {
        match name {
            "analytic" | "static" => Ok(Self::Analytic),
            "inertial" | "i0" => Ok(Self::Inertial),
            _ => Err(CoreError::invalid("coarse method", format!("analytic or inertial, got '{name}'"))),
        }
    }
}

/// Coarse-alignment settings and the priors its error estimate uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoarseConfig {
    /// Method.
    pub method: CoarseMethod,
    /// Window length from the start of the log, s.
    pub duration: f64,
    /// Gyro ARW used for the error estimate, rad/√s.
    pub gyro_white: f64,
    /// Accelerometer VRW used for the error estimate, m/s/√s.
    pub accel_white: f64,
    /// Gyro bias 1σ (each axis; the horizontal ones matter), rad/s.
    pub gyro_bias: f64,
    /// Accelerometer bias 1σ, m/s².
    pub accel_bias: f64,
    /// 1σ of the x/y gyros' sensitivity to the rotation rate (M_xz, M_yz), rad: while the IMU
    /// turns it tilts the attitude by up to 2|M| (see [`crate::align::coarse::turning_level_variance`]).
    pub gyro_misalignment: f64,
}

/// Fine-alignment settings, SI.
#[derive(Clone, Debug, PartialEq)]
pub struct FineConfig {
    /// Kalman step, s (decoupled from the IMU rate).
    pub kf_dt: f64,
    /// Coning/sculling compensation of the strapdown.
    pub compensation: Compensation,
    /// Keep the Coriolis block of the δv equation.
    pub coriolis: bool,
    /// Initial 1σ of the level angles, rad.
    pub sigma_level: f64,
    /// Initial 1σ of the heading, rad.
    pub sigma_heading: f64,
    /// Initial 1σ of each velocity component, m/s.
    pub sigma_velocity: f64,
    /// Initial 1σ of the gyro biases (turn-on repeatability), rad/s.
    pub sigma_gyro_bias: [f64; 3],
    /// Initial 1σ of the accelerometer biases, m/s².
    pub sigma_accel_bias: [f64; 3],
    /// Initial 1σ of δK_z (optional block).
    pub sigma_gyro_scale_z: f64,
    /// Initial 1σ of δK_a,z (optional block).
    pub sigma_gyro_asymmetry_z: f64,
    /// Initial 1σ of M_xz, M_yz, rad (optional block).
    pub sigma_axis_misalignment: f64,
    /// Initial 1σ of each lever-arm component, m (optional block).
    pub sigma_lever_arm: f64,
    /// Process noise.
    pub noise: ProcessNoise,
    /// Zero-velocity measurement 1σ per update, m/s; None: the base's own, from the log
    /// ([`crate::align::fine::zero_velocity_sigma`], resolved by [`crate::align::run_filter`]).
    pub velocity_noise: Option<f64>,
    /// Optional state blocks beyond φ, δv, ε, ∇.
    pub optional: Vec<Block>,
    /// Known lever arm of the accelerometers from the axis (compensated), p frame, m.
    pub lever_arm: Vector3<f64>,
    /// Encoder aiding.
    pub encoder: EncoderAid,
    /// Number of passes (odd).
    pub passes: usize,
    /// Interval between history records, s (0 = every filter step).
    pub history_every: f64,
    /// The sensor specification's further terms (scale factors, asymmetries, misalignments,
    /// drift profiles): estimated when in `optional`, otherwise considered so that σ covers them.
    pub spec: SpecPriors,
    /// Innovation monitoring.
    pub monitor: MonitorConfig,
    /// The coarse stage's joint covariance of (φ, ∇), set by the hand-over (None: the
    /// diagonal priors above).
    pub attitude_prior: Option<AttitudePrior>,
    /// The log's own bounded gyro angle noise per sample (dither, vibration, quantisation),
    /// rad, 1σ; set by the filter run ([`crate::align::run_filter`]) from
    /// [`crate::noise::estimate`] (0: none known).
    pub log_angle_noise: f64,
    /// A swaying base's model (None: a still base). Needs the encoder angle; the coarse stage
    /// then solves for the lever arm and sets the linear-motion lines (module [`crate::align::sway`]).
    pub sway: Option<SwayModel>,
}

/// Encoder aiding of the fine filter (docs/theory.md §2.4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EncoderAid {
    /// No encoder measurement.
    Off,
    /// Heading constancy of the carrier: φ_U − φ_U(0), with the encoder error 1σ (rad).
    Heading {
        /// Encoder-measurement 1σ, rad.
        sigma: f64,
    },
    /// Constancy of the whole carrier attitude: φ − φ(0).
    Attitude {
        /// Encoder-measurement 1σ, rad.
        sigma: f64,
    },
}

/// Innovation-monitor settings of the fine filter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MonitorConfig {
    /// Window of the NIS test, s.
    pub window_s: f64,
    /// Per-update NIS above which an update is down-weighted (25: a 5σ innovation).
    pub gate: f64,
}

impl Default for MonitorConfig {
    fn default() -> Self {
        Self { window_s: 10.0, gate: 25.0 }
    }
}

/// A full initial covariance of the attitude error and its correlation with the accelerometer
/// bias (from the coarse stage).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudePrior {
    /// Covariance of φ (E, N, U), rad².
    pub phi: Matrix3<f64>,
    /// Cov(φ, ∇) (∇ in the p frame), rad·m/s², for an accelerometer-bias 1σ of `accel_sigma`.
    pub phi_accel: Matrix3<f64>,
    /// The bias 1σ `phi_accel` assumes, m/s²; the filter's own ∇ prior rescales it.
    pub accel_sigma: f64,
}

/// Noise intensities of the model (continuous, SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProcessNoise {
    /// Gyro white noise (ARW) per axis, rad/√s.
    pub gyro_white: [f64; 3],
    /// Accelerometer white noise (VRW) per axis, m/s/√s.
    pub accel_white: [f64; 3],
    /// Gyro bias random walk per axis, rad/s/√s.
    pub gyro_bias_walk: [f64; 3],
    /// Accelerometer bias random walk per axis, m/s²/√s.
    pub accel_bias_walk: [f64; 3],
    /// Gauss–Markov gyro bias (σ per axis rad/s, τ s), if modelled.
    pub gyro_markov: Option<([f64; 3], f64)>,
}

/// The sensor-specification terms beyond noise and constant biases, 1σ (SI): each enters the
/// filter as an estimated block when asked for, otherwise as a considered block when non-zero,
/// so that the reported σ covers it (all zero: the filter knows of none).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpecPriors {
    /// Gyro symmetric scale-factor errors δK per axis.
    pub gyro_scale: [f64; 3],
    /// Gyro asymmetries δK_a per axis.
    pub gyro_asymmetry: [f64; 3],
    /// Gyro misalignments [xy, xz, yx, yz, zx, zy], rad (gyro i's sensitivity to rate j).
    pub gyro_misalignment: [f64; 6],
    /// Specified time-varying gyro bias (amplitude states of prior 1).
    pub gyro_drift: Option<DriftProfile>,
    /// Specified time-varying accelerometer bias.
    pub accel_drift: Option<DriftProfile>,
    /// Gyro angle quantisation step Q, rad (enters the heading σ, not the state).
    pub gyro_quantization: f64,
}

impl SpecPriors {
    /// 1σ of a block's states from the specification, if the block is one of its terms.
    pub fn sigma(&self, block: Block) -> Option<Vec<f64>> {
        let g = &self.gyro_scale;
        let a = &self.gyro_asymmetry;
        let m = &self.gyro_misalignment;
        let drift = |d: &Option<DriftProfile>| d.filter(|p| !p.is_zero()).map(|_| vec![1.0; 3]);
        match block {
            Block::GyroScaleXY => Some(vec![g[0], g[1]]),
            Block::GyroScaleZ => Some(vec![g[2]]),
            Block::GyroAsymmetryXY => Some(vec![a[0], a[1]]),
            Block::GyroAsymmetryZ => Some(vec![a[2]]),
            Block::GyroAxisMisalignment => Some(vec![m[1], m[3]]),
            Block::GyroCrossMisalignment => Some(vec![m[0], m[2], m[4], m[5]]),
            Block::GyroDrift => drift(&self.gyro_drift),
            Block::AccelDrift => drift(&self.accel_drift),
            _ => None,
        }
    }

    /// The blocks of the specification that are non-zero, in a fixed order.
    pub fn blocks(&self) -> Vec<Block> {
        const ORDER: [Block; 8] = [
            Block::GyroScaleZ,
            Block::GyroAsymmetryZ,
            Block::GyroAxisMisalignment,
            Block::GyroScaleXY,
            Block::GyroAsymmetryXY,
            Block::GyroCrossMisalignment,
            Block::GyroDrift,
            Block::AccelDrift,
        ];
        ORDER.into_iter().filter(|&b| self.sigma(b).is_some_and(|s| s.iter().any(|x| *x != 0.0))).collect()
    }
}

impl SpecPriors {
    /// The terms of a sensor specification read as 1σ (a specified value is the size of an
    /// error whose sign and exact value are unknown, as the constant biases are).
    pub fn from_sensor(gyro: &crate::sensor::TriadErrors, accel: &crate::sensor::TriadErrors) -> Self {
        let abs3 = |v: [f64; 3]| v.map(f64::abs);
        let m = &gyro.misalignment;
        let profile = |t: &crate::sensor::TriadErrors| {
            let p =
                DriftProfile { linear: t.drift_linear, quadratic: t.drift_quadratic, ramp: t.ramp, warmup: t.warmup };
            (!p.is_zero()).then_some(p)
        };
        Self {
            gyro_scale: abs3(gyro.scale_factor),
            gyro_asymmetry: abs3(gyro.asymmetry),
            gyro_misalignment: [m.xy, m.xz, m.yx, m.yz, m.zx, m.zy].map(f64::abs),
            gyro_drift: profile(gyro),
            accel_drift: profile(accel),
            gyro_quantization: gyro.quantization.abs(),
        }
    }
}

/// A specified time-varying bias profile p(t) per axis (SI: rad/s or m/s²), the sum of the
/// specification's drift, ramp and warm-up terms; t is the log's time from its start.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DriftProfile {
    /// Linear drift a1 per axis (per s).
    pub linear: [f64; 3],
    /// Quadratic drift a2 per axis (per s²).
    pub quadratic: [f64; 3],
    /// Ramp from 0 to `delta` over `duration`, then held.
    pub ramp: Option<crate::sensor::Ramp>,
    /// Warm-up delta·exp(−t/τ).
    pub warmup: Option<crate::sensor::Warmup>,
}

impl DriftProfile {
    /// p(t) per axis.
    pub fn value(&self, t: f64) -> Vector3<f64> {
        let mut p = Vector3::new(
            self.linear[0] * t + self.quadratic[0] * t * t,
            self.linear[1] * t + self.quadratic[1] * t * t,
            self.linear[2] * t + self.quadratic[2] * t * t,
        );
        if let Some(r) = &self.ramp {
            let share = (t / r.duration).clamp(0.0, 1.0);
            p += Vector3::from(r.delta) * share;
        }
        if let Some(w) = &self.warmup {
            p += Vector3::from(w.delta) * (-t.max(0.0) / w.tau).exp();
        }
        p
    }

    /// True when the profile is zero at every time.
    pub fn is_zero(&self) -> bool {
        let zero3 = |v: &[f64; 3]| v.iter().all(|x| *x == 0.0);
        zero3(&self.linear)
            && zero3(&self.quadratic)
            && self.ramp.is_none_or(|r| zero3(&r.delta))
            && self.warmup.is_none_or(|w| zero3(&w.delta))
    }
}

/// What the alignment knows of a swaying base.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwayModel {
    /// Prior 1σ of each lever-arm component to the centre of rotation, m.
    pub lever_sigma: f64,
    /// The linear-motion lines (E, N, U); None: from the coarse stage's residuals.
    pub lines: Option<[Line; 3]>,
    /// The carrier's yaw line (for the encoder aid); None: from the coarse window's headings.
    pub yaw: Option<Line>,
}

impl Default for SwayModel {
    fn default() -> Self {
        Self { lever_sigma: 10.0, lines: None, yaw: None }
    }
}

/// One axis of the linear-motion model: stationary velocity 1σ and the period of its peak.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    /// Velocity 1σ, m/s.
    pub sigma_v: f64,
    /// Period of the oscillator, s.
    pub period: f64,
    /// Damping ratio ζ.
    pub damping: f64,
}

impl Line {
    /// ω₀, rad/s.
    pub fn omega0(&self) -> f64 {
        TAU / self.period
    }
    /// Stationary displacement 1σ, m.
    pub fn sigma_x(&self) -> f64 {
        self.sigma_v / self.omega0()
    }
    /// Driving white-noise intensity q (m²/s³) that makes the process stationary at σ:
    /// σ_x² = q/(4ζω₀³).
    pub fn q(&self) -> f64 {
        4.0 * self.damping * self.omega0() * self.sigma_v * self.sigma_v
    }
    /// Autocovariance of the velocity at lag τ, m²/s²: −R_x''(τ) of the damped oscillator,
    /// σ_v² e^{−ζω₀|τ|}(cos ω_d τ − (ζω₀/ω_d) sin ω_d|τ|); its integral over all lags is zero
    /// (a bounded displacement).
    pub fn velocity_autocov(&self, tau: f64) -> f64 {
        let w0 = self.omega0();
        let a = self.damping * w0;
        let wd = w0 * (1.0 - self.damping * self.damping).sqrt();
        let t = tau.abs();
        self.sigma_v * self.sigma_v * (-a * t).exp() * ((wd * t).cos() - a / wd * (wd * t).sin())
    }
}

/// One estimated sensor-error block with 1σ (SI; names as [`Block::name`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    /// Block name.
    pub name: &'static str,
    /// Values.
    pub value: Vec<f64>,
    /// 1σ.
    pub sigma: Vec<f64>,
}
