//! One pass of fine alignment: strapdown at the IMU rate, the Kalman filter at its own rate,
//! zero velocity at the rotation axis and the encoder constancy measurement (each its own
//! function with its own innovation [`Monitor`]), closed-loop feedback of every estimated error.
//!
//! State layout ([`layout`]): φ, δv, ε, ∇, the optional blocks asked for, the blocks the
//! encoder makes observable (with the encoder: the rotation-axis scale factor and asymmetry,
//! which otherwise alias into the axis misalignment through any tilt; with the three-axis
//! encoder measurement also the axis misalignment, whose θ-dependent attitude excursion that
//! measurement sees), then the specification's remaining terms as considered (Schmidt) blocks.

use super::model::{Discretizer, StepInputs};
use super::monitor::{family_gate, Monitor};
use super::{EncoderAid, FineConfig, History};
use crate::attitude::{quat_from_rotvec, rotvec_from_dcm, rz, skew};
use crate::earth::Site;
use crate::error::{CoreError, CoreResult};
use crate::findings::Finding;
use crate::kalman::{Block, Kalman, StateLayout};
use crate::strapdown::Strapdown;
use crate::truth::ImuLog;
use nalgebra::{Matrix3, Vector3};

/// Sensor errors estimated so far and fed back: subtracted from every incoming sample.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Corrections {
    /// Gyro bias ε, rad/s.
    pub gyro_bias: Vector3<f64>,
    /// Accelerometer bias ∇, m/s².
    pub accel_bias: Vector3<f64>,
    /// Gyro symmetric scale-factor errors δK per axis (z: the rotation axis).
    pub gyro_scale: [f64; 3],
    /// Gyro asymmetries δK_a per axis.
    pub gyro_asymmetry: [f64; 3],
    /// Gyro misalignments [xy, xz, yx, yz, zx, zy], rad.
    pub gyro_misalignment: [f64; 6],
    /// Amplitudes of the specified gyro and accelerometer bias profiles.
    pub drift_amplitude: ([f64; 3], [f64; 3]),
    /// Current Gauss–Markov gyro bias, rad/s (decays with τ between updates).
    pub gyro_markov: Vector3<f64>,
    /// Lever arm of the accelerometers from the axis, in p, m.
    pub lever_arm: Vector3<f64>,
    /// Swaying base: the axis point's lever arm from the ship's centre of rotation, in b, m.
    pub sway_lever: Vector3<f64>,
}

impl Corrections {
    /// Corrected gyro increment over h; `drift` is the specified gyro profile p_g(t), rad/s.
    fn gyro(&self, dtheta: &Vector3<f64>, h: f64, drift: &Vector3<f64>) -> Vector3<f64> {
        let (k, ka, m) = (self.gyro_scale, self.gyro_asymmetry, self.gyro_misalignment);
        let d = dtheta;
        let a = self.drift_amplitude.0;
        let sf = Vector3::new(
            k[0] * d.x + ka[0] * d.x.abs() + m[0] * d.y + m[1] * d.z + a[0] * drift.x * h,
            k[1] * d.y + ka[1] * d.y.abs() + m[2] * d.x + m[3] * d.z + a[1] * drift.y * h,
            k[2] * d.z + ka[2] * d.z.abs() + m[4] * d.x + m[5] * d.y + a[2] * drift.z * h,
        );
        dtheta - (self.gyro_bias + self.gyro_markov) * h - sf
    }
    /// Corrected accelerometer increment over h; `drift` is the specified profile p_a(t).
    fn accel(&self, dv: &Vector3<f64>, h: f64, drift: &Vector3<f64>) -> Vector3<f64> {
        let a = Vector3::from(self.drift_amplitude.1);
        dv - (self.accel_bias + a.component_mul(drift)) * h
    }
}

/// Where a pass starts.
#[derive(Clone, Copy, Debug)]
pub struct PassStart {
    /// C_p^n at the pass's first time.
    pub c_pn: Matrix3<f64>,
    /// Velocity in n, m/s.
    pub v_n: Vector3<f64>,
    /// Fed-back sensor errors.
    pub corrections: Corrections,
}

/// What a pass leaves.
pub struct PassEnd {
    /// Final strapdown attitude C_p^n (after the last feedback).
    pub c_pn: Matrix3<f64>,
    /// Final velocity, m/s.
    pub v_n: Vector3<f64>,
    /// Final fed-back sensor errors.
    pub corrections: Corrections,
    /// The filter at the end (x is zero after feedback; P is the answer's covariance).
    pub kf: Kalman,
    /// Encoder angle at the pass's last time, rad, if known.
    pub theta_end: Option<f64>,
    /// History of the pass.
    pub history: History,
    /// Number of filter steps.
    pub steps: usize,
    /// Findings of the innovation monitors.
    pub findings: Vec<Finding>,
    /// Mean NIS per update of the zero-velocity and encoder streams (NaN when unused).
    pub mean_nis: (f64, f64),
}

/// The estimated blocks of a configuration (base, asked for, made observable by the encoder).
fn estimated_blocks(cfg: &FineConfig, with_theta: bool) -> CoreResult<Vec<Block>> {
    let mut blocks = vec![Block::Attitude, Block::Velocity, Block::GyroBias, Block::AccelBias];
    blocks.extend(cfg.optional.iter().copied());
    let add = |b: Block, blocks: &mut Vec<Block>| {
        if !blocks.contains(&b) {
            blocks.push(b);
        }
    };
    match cfg.encoder {
        EncoderAid::Off => {}
        EncoderAid::Heading { .. } | EncoderAid::Attitude { .. } if !with_theta => {
            return Err(CoreError::invalid(
                "encoder aid",
                "a log with the encoder column 'theta' (the log has none; turn encoder aid off)",
            ));
        }
        EncoderAid::Heading { .. } => {
            add(Block::GyroScaleZ, &mut blocks);
            add(Block::GyroAsymmetryZ, &mut blocks);
        }
        EncoderAid::Attitude { .. } => {
            add(Block::GyroScaleZ, &mut blocks);
            add(Block::GyroAsymmetryZ, &mut blocks);
            add(Block::GyroAxisMisalignment, &mut blocks);
        }
    }
    if cfg.sway.is_some() {
        if !with_theta {
            return Err(CoreError::invalid("swaying-base model", "a log with the encoder column 'theta'"));
        }
        // The sway's rates through the gyro cross-misalignments (x/y/z to the other axes) do
        // not average out (measured: −150″ of heading in calm sea with them considered, 0
        // estimated), and the sway makes them observable.
        add(Block::GyroCrossMisalignment, &mut blocks);
        // So do the x/y scale factors' anisotropy (s_x − s_y)/2: it turns the sway rate at
        // twice the table angle, and a sway line beating with 2θ̇ (rough sea's 9 s and 12 s
        // rolls against the 10 s of 2θ at 18 °/s) rectifies into a drift. Considered, it put
        // σ 20 % above the error (rough sea, RMS/σ 0.76: the paper's 5 ppm against the 11 ppm
        // the prior allows); estimated, the error no longer depends on it.
        add(Block::GyroScaleXY, &mut blocks);
        blocks.push(Block::SwayLeverArm);
        blocks.push(Block::SwayMotion);
        match cfg.encoder {
            // The carrier yaws: the heading-constancy row holds about its mean heading.
            EncoderAid::Heading { .. } => blocks.push(Block::SwayYaw),
            EncoderAid::Attitude { .. } => {
                return Err(CoreError::invalid(
                    "encoder aid",
                    "heading or off on a swaying base (the carrier's pitch and roll sway)",
                ));
            }
            // Without the aid the rotation axis's asymmetry k_a·|θ̇| is a heading ramp (7 ppm ×
            // 150 rad = 218″ over 480 s) only the gyrocompass's curvature can see: estimated it
            // is partly seen (calm sea aid off: heading RMS 118 → 109″, σ 116 → 106″, 60 runs).
            EncoderAid::Off => add(Block::GyroAsymmetryZ, &mut blocks),
        }
    }
    if blocks.contains(&Block::GyroMarkov) && cfg.noise.gyro_markov.is_none() {
        return Err(CoreError::invalid("gyro_markov", "a Gauss-Markov sigma and tau in the tuning"));
    }
    match cfg.encoder {
        EncoderAid::Heading { .. } => blocks.push(Block::HeadingClone),
        EncoderAid::Attitude { .. } => blocks.push(Block::AttitudeClone),
        EncoderAid::Off => {}
    }
    Ok(blocks)
}

/// Build the state layout of a configuration: estimated blocks, then the specification's other
/// non-zero terms as considered blocks.
pub fn layout(cfg: &FineConfig, with_theta: bool) -> CoreResult<StateLayout> {
    let estimated = estimated_blocks(cfg, with_theta)?;
    let considered: Vec<Block> = cfg.spec.blocks().into_iter().filter(|b| !estimated.contains(b)).collect();
    StateLayout::with_considered(&estimated, &considered)
}

/// Initial 1σ of every state, in layout order.
fn initial_sigma(layout: &StateLayout, cfg: &FineConfig) -> Vec<f64> {
    let mut s = vec![0.0; layout.len()];
    for &(b, i) in layout.blocks() {
        // A considered block has exactly the specification's σ; an estimated one its prior.
        let spec = cfg.spec.sigma(b);
        let vals: Vec<f64> = match (b, spec) {
            (_, Some(v)) if layout.is_considered(b) => v,
            (Block::Attitude, _) => vec![cfg.sigma_level, cfg.sigma_level, cfg.sigma_heading],
            (Block::Velocity, _) => vec![cfg.sigma_velocity; 3],
            (Block::GyroBias, _) => cfg.sigma_gyro_bias.to_vec(),
            (Block::AccelBias, _) => cfg.sigma_accel_bias.to_vec(),
            (Block::GyroScaleZ, _) => vec![cfg.sigma_gyro_scale_z],
            (Block::GyroAsymmetryZ, _) => vec![cfg.sigma_gyro_asymmetry_z],
            (Block::GyroAxisMisalignment, _) => vec![cfg.sigma_axis_misalignment; 2],
            (Block::GyroMarkov, _) => {
                cfg.noise.gyro_markov.map(|(sig, _)| sig.to_vec()).unwrap_or_else(|| vec![0.0; 3])
            }
            (Block::LeverArm, _) => vec![cfg.sigma_lever_arm; 3],
            // Estimated specification terms asked for by name: the specification's σ, or the
            // defaults of the rotation-axis terms where the specification says nothing.
            (Block::GyroScaleXY | Block::GyroAsymmetryXY, Some(v)) => {
                let floor = if b == Block::GyroScaleXY { cfg.sigma_gyro_scale_z } else { cfg.sigma_gyro_asymmetry_z };
                v.iter().map(|x| x.max(floor)).collect()
            }
            (Block::GyroCrossMisalignment, Some(v)) => v.iter().map(|x| x.max(cfg.sigma_axis_misalignment)).collect(),
            (Block::GyroDrift | Block::AccelDrift, _) => vec![1.0; 3],
            (Block::GyroScaleXY | Block::GyroAsymmetryXY | Block::GyroCrossMisalignment, None) => vec![0.0; b.size()],
            (Block::SwayLeverArm | Block::SwayMotion | Block::SwayYaw, _) => {
                let model = cfg.sway.unwrap_or_default();
                super::sway::initial_sigma(b, &sway_lines(&model), model.lever_sigma)
            }
            // Clones start fully correlated with φ: filled in after P0 is built.
            (Block::HeadingClone, _) => vec![0.0],
            (Block::AttitudeClone, _) => vec![0.0; 3],
        };
        s[i..i + vals.len()].copy_from_slice(&vals);
    }
    s
}

/// The oscillators' lines of a sway model (defaults where the coarse stage set none).
fn sway_lines(model: &super::sway::SwayModel) -> super::sway::Lines {
    super::sway::Lines {
        motion: model.lines.unwrap_or(super::sway::DEFAULT_LINES),
        yaw: model.yaw.unwrap_or(super::sway::DEFAULT_YAW),
    }
}

/// Make the clone block an exact copy of φ in P (the carrier reference equals the IMU attitude at
/// the start, so its error is the same φ).
fn init_clones(kf: &mut Kalman) {
    let phi = kf.layout.index(Block::Attitude).unwrap_or(0);
    let clone = |kf: &Kalman| -> Option<(usize, Vec<usize>)> {
        if let Some(c) = kf.layout.index(Block::HeadingClone) {
            return Some((c, vec![phi + 2]));
        }
        kf.layout.index(Block::AttitudeClone).map(|c| (c, vec![phi, phi + 1, phi + 2]))
    };
    if let Some((c0, sources)) = clone(kf) {
        let n = kf.layout.len();
        for (ci, &src) in sources.iter().enumerate() {
            for j in 0..n {
                let v = kf.p.get(src, j);
                kf.p.set(c0 + ci, j, v);
                kf.p.set(j, c0 + ci, v);
            }
        }
        for (ci, &si) in sources.iter().enumerate() {
            for (cj, &sj) in sources.iter().enumerate() {
                kf.p.set(c0 + ci, c0 + cj, kf.p.get(si, sj));
            }
        }
    }
}

/// Put the coarse stage's joint covariance of (φ, ∇) into P0. Its bias column j assumes the
/// coarse prior σ_c; with the filter's own σ_j it is scaled by σ_j/σ_c: (φ, ∇/σ_c) is a valid
/// joint covariance, and ∇_j = σ_j·(∇_j/σ_c) maps it to one again (positive semi-definite).
fn apply_attitude_prior(kf: &mut Kalman, prior: &super::AttitudePrior) {
    let phi = kf.layout.index(Block::Attitude).unwrap_or(0);
    for r in 0..3 {
        for c in 0..3 {
            kf.p.set(phi + r, phi + c, prior.phi[(r, c)]);
        }
    }
    let Some(ab) = kf.layout.index(Block::AccelBias) else { return };
    if prior.accel_sigma <= 0.0 {
        return;
    }
    for j in 0..3 {
        let scale = kf.p.get(ab + j, ab + j).max(0.0).sqrt() / prior.accel_sigma;
        for r in 0..3 {
            let v = prior.phi_accel[(r, j)] * scale;
            kf.p.set(phi + r, ab + j, v);
            kf.p.set(ab + j, phi + r, v);
        }
    }
}

/// A fresh filter for a pass.
pub fn new_filter(cfg: &FineConfig, with_theta: bool) -> CoreResult<Kalman> {
    let layout = layout(cfg, with_theta)?;
    let sigma0 = initial_sigma(&layout, cfg);
    let mut kf = Kalman::new(layout, &sigma0)?;
    if let Some(prior) = &cfg.attitude_prior {
        apply_attitude_prior(&mut kf, prior);
    }
    init_clones(&mut kf);
    super::sway::init_yaw_clone(&mut kf);
    Ok(kf)
}

/// Sums over the samples of one filter step.
struct StepAccumulator {
    time: f64,
    dtheta_sum: Vector3<f64>,
    dtheta_abs_sum: Vector3<f64>,
    c_mid: Option<Matrix3<f64>>,
    /// Σ of squared second differences of the x and y gyro increments, and their count.
    d2_sum: [f64; 2],
    d2_count: usize,
    /// Σ Ĉ_p^n Δv over the step (swaying base only: the model's specific force), m/s.
    dv_n_sum: Vector3<f64>,
}

impl StepAccumulator {
    fn new() -> Self {
        Self {
            time: 0.0,
            dtheta_sum: Vector3::zeros(),
            dtheta_abs_sum: Vector3::zeros(),
            c_mid: None,
            d2_sum: [0.0; 2],
            d2_count: 0,
            dv_n_sum: Vector3::zeros(),
        }
    }
}

/// False-alarm probability per filter step of the gyro-noise excess test.
const EXCESS_ALPHA: f64 = 1e-7;

/// Angle variance (rad², per x/y axis) the gyros added over a step beyond their white noise,
/// when significant. White increments of variance N²h have second differences of variance
/// 6N²h; neighbouring differences overlap, so the χ² test uses half the count as degrees of
/// freedom (conservative). A burst of vibration that the gyros integrate as rotation leaves a
/// lasting attitude error the model has no term for: its size is this excess, so it is added
/// to the attitude covariance (the filter then neither trusts the old attitude nor explains
/// the step as a heading-driven tilt). The rotation-axis gyro is not tested (the turntable's
/// accelerations dominate its second differences); it is given the x/y mean.
///
/// Bounded angle noise (the specification's quantisation Q, or the log's own dither and
/// vibration, [`crate::noise`]) is part of the expected scatter, not an excess: an angle error
/// e_k of variance σ_a² (Q²/12 for round-off of the accumulated angle) makes the increments'
/// second differences e_k − 3e_{k−1} + 3e_{k−2} − e_{k−3}, of variance 20σ_a². It does not
/// accumulate into the attitude, so booking it as rotation would inflate σ (a 2″-pulse RLG:
/// 3,500× its white-noise share at 100 Hz).
fn gyro_excess(acc: &StepAccumulator, gyro_white: &[f64; 3], angle_noise_var: f64, h: f64) -> Option<[f64; 2]> {
    if acc.d2_count < 4 {
        return None;
    }
    let dof = 0.5 * acc.d2_count as f64;
    let bound = crate::findings::chi2_upper(dof, EXCESS_ALPHA) / dof;
    let mut out = [0.0; 2];
    let mut any = false;
    for i in 0..2 {
        let per_sample = 6.0 * gyro_white[i] * gyro_white[i] * h + 20.0 * angle_noise_var;
        let expected = per_sample * acc.d2_count as f64;
        if expected > 0.0 && acc.d2_sum[i] > bound * expected {
            out[i] = (acc.d2_sum[i] - expected) / 6.0;
            any = true;
        }
    }
    any.then_some(out)
}

/// State indices of the blocks a pass uses, looked up once.
struct Indices {
    phi: usize,
    dv: usize,
    lever_arm: Option<usize>,
    heading_clone: Option<usize>,
    attitude_clone: Option<usize>,
    /// Swaying base: (lever arm to the centre of rotation, linear motion).
    sway: Option<(usize, usize)>,
}

impl Indices {
    fn of(kf: &Kalman) -> Self {
        let idx = |b| kf.layout.index(b);
        Self {
            phi: idx(Block::Attitude).unwrap_or(0),
            dv: idx(Block::Velocity).unwrap_or(3),
            lever_arm: idx(Block::LeverArm),
            heading_clone: idx(Block::HeadingClone),
            attitude_clone: idx(Block::AttitudeClone),
            sway: idx(Block::SwayLeverArm).zip(idx(Block::SwayMotion)),
        }
    }
}

/// One measurement stream: its noise variance, its innovation monitor and what it does with an
/// outlier.
struct Stream {
    r: f64,
    monitor: Monitor,
    /// For the zero-velocity stream: an outlier is an unmodelled velocity step (a disturbance
    /// of the base, or a burst of vibration the accelerometers integrate into a lasting
    /// velocity error), so its excess ν² − s is added to the variance of that velocity-error
    /// state before the update, which then goes into δv instead of tilting the attitude. For
    /// the encoder stream (None) an outlier is down-weighted (Huber) instead.
    absorb_in_velocity: bool,
}

impl Stream {
    /// One scalar update z = h·x + noise at time t; `state` is the velocity-error index the
    /// row measures (for the absorbing policy). Returns the innovation and its 1σ (the
    /// model's, before any outlier handling).
    fn update(&mut self, kf: &mut Kalman, h: &[(usize, f64)], z: f64, t: f64, state: usize) -> Option<(f64, f64)> {
        if self.absorb_in_velocity {
            let pre = kf.innovation(h, z, self.r)?;
            let nis = pre.value * pre.value / pre.variance;
            if nis > self.monitor.gate {
                let excess = pre.value * pre.value - pre.variance;
                kf.p.add(state, state, excess);
                kf.update_scalar(h, z, self.r)?;
                self.monitor.record(t, nis, true);
                return Some((pre.value, pre.variance.sqrt()));
            }
        }
        let (inn, down) = kf.update_robust(h, z, self.r, self.monitor.gate)?;
        self.monitor.record(t, inn.value * inn.value / inn.variance, down);
        Some((inn.value, inn.variance.sqrt()))
    }
}

/// Least zero-velocity measurement 1σ taken from a log, m/s: a numerical floor far below any
/// accelerometer's one-step velocity noise (a navigation-grade 10 µg/√Hz gives 31 µm/s over a
/// 0.1 s step), so it leaves the innovation variance to the accelerometer noise.
pub const VELOCITY_NOISE_FLOOR: f64 = 1e-6;
/// Zero-velocity 1σ on a swaying base (m/s): the sway model's linear motion holds the ship's
/// velocity, this what its second-order lines do not (tuned with it, docs/alignment.md).
pub const SWAY_VELOCITY_NOISE: f64 = 1e-3;
/// Zero-velocity 1σ when the log cannot tell (too short for [`crate::noise::estimate`]), m/s:
/// the turntable value the filter was first tuned with, which overbounds every grade.
pub const FALLBACK_VELOCITY_NOISE: f64 = 1e-3;

/// The zero-velocity measurement 1σ (m/s) when none is given.
///
/// On a still base the innovation of v = 0 at the axis is the strapdown's velocity error,
/// which the state carries (the accelerometer white noise integrated over the step, VRW²·Δt,
/// and the tilt and bias terms), plus what does not accumulate: the base's own micro-motion
/// and the accelerometers' round-off, a velocity noise bounded at every sample. That bounded
/// part is the measurement's noise, and the log's accelerometer increments show it as the
/// intercept of their cluster line ([`crate::noise`], `accel_velocity`); its estimate + 3σ is
/// taken, at least [`VELOCITY_NOISE_FLOOR`]. The turntable's 1 mm/s that was used before
/// overbounded a still base 30-fold (a 31 µm/s step noise: mean NIS 0.015 on a FOG, so a
/// disturbance tripped the monitor only at a 60× rise); the real PSINS RLG log, whose vehicle
/// vibrates, gives about 1 mm/s this way.
pub fn zero_velocity_sigma(bounded: Option<&crate::noise::Term>, swaying: bool) -> f64 {
    if swaying {
        return SWAY_VELOCITY_NOISE;
    }
    bounded
        .filter(|b| b.value.is_finite() && b.sigma.is_finite())
        .map_or(FALLBACK_VELOCITY_NOISE, |b| (b.value + 3.0 * b.sigma).max(VELOCITY_NOISE_FLOOR))
}

/// Velocity of the rotation-axis point, v̂ − C_p^n (ω × r̂), and its Jacobian C[ω×] with
/// respect to the lever arm.
fn axis_velocity(
    c_now: &Matrix3<f64>,
    v_n: &Vector3<f64>,
    rate_z_now: f64,
    lever_arm: &Vector3<f64>,
) -> (Vector3<f64>, Matrix3<f64>) {
    let omega_p = Vector3::new(0.0, 0.0, rate_z_now);
    (v_n - c_now * omega_p.cross(lever_arm), c_now * skew(&omega_p))
}

/// The swaying base's share of the axis-point velocity at a filter step: the computed lever
/// velocity û and its Jacobian (module `sway`).
struct SwayVelocity {
    u: Vector3<f64>,
    h_l: Matrix3<f64>,
}

/// Zero velocity at the rotation axis: v_axis = 0 (on a swaying base: v_axis − û = the linear
/// motion, module `sway`), one scalar update per axis. Returns the innovations and their 1σ
/// (NaN where refused).
fn zero_velocity_update(
    kf: &mut Kalman,
    ix: &Indices,
    stream: &mut Stream,
    t: f64,
    v_axis: &Vector3<f64>,
    h_lever: &Matrix3<f64>,
    sway: Option<&SwayVelocity>,
) -> ([f64; 3], [f64; 3]) {
    let mut innov = [f64::NAN; 3];
    let mut sigma = [f64::NAN; 3];
    let v_axis = sway.map_or(*v_axis, |s| v_axis - s.u);
    for i in 0..3 {
        let mut h_row = vec![(ix.dv + i, 1.0)];
        if let Some(r0) = ix.lever_arm {
            h_row.extend((0..3).map(|j| (r0 + j, h_lever[(i, j)])));
        }
        if let (Some((l0, m0)), Some(s)) = (ix.sway, sway) {
            super::sway::row_terms(i, ix.phi, l0, m0, &s.u, &s.h_l, &mut h_row);
        }
        if let Some((v, sd)) = stream.update(kf, &h_row, v_axis[i], t, ix.dv + i) {
            (innov[i], sigma[i]) = (v, sd);
        }
    }
    (innov, sigma)
}

/// Encoder constancy of the carrier against the clone: `delta` = −rotvec(Ĉ_b^n(t)·R0ᵀ) ≈
/// φ − φ0; the U component (heading mode) or all three. Returns the U innovation and its 1σ
/// (NaN if none).
fn encoder_update(kf: &mut Kalman, ix: &Indices, stream: &mut Stream, t: f64, delta: &Vector3<f64>) -> (f64, f64) {
    let rows: Vec<(usize, usize)> = match (ix.heading_clone, ix.attitude_clone) {
        (Some(c), _) => vec![(2, c)],
        (None, Some(c)) => (0..3).map(|i| (i, c + i)).collect(),
        (None, None) => Vec::new(),
    };
    let mut innov_u = (f64::NAN, f64::NAN);
    for (axis, clone) in rows {
        if let Some(v) = stream.update(kf, &[(ix.phi + axis, 1.0), (clone, -1.0)], delta[axis], t, clone) {
            if axis == 2 {
                innov_u = v;
            }
        }
    }
    innov_u
}

/// Take the estimate of every estimated block into the strapdown, the corrections and the
/// encoder reference, and zero it (closed loop; P unchanged). With `hold_heading` the heading
/// part of φ stays in the state (open loop, see [`run_pass`]).
fn feedback(
    kf: &mut Kalman,
    sd: &mut Strapdown,
    corr: &mut Corrections,
    mut carrier_ref: Option<&mut Matrix3<f64>>,
    hold_heading: bool,
) {
    // Called every filter step: the blocks are read by index and each block's estimate is
    // taken into a fixed array (no allocation in the loop).
    for bi in 0..kf.layout.blocks().len() {
        let (b, i) = kf.layout.blocks()[bi];
        if kf.layout.is_considered(b) {
            continue;
        }
        if matches!(b, Block::SwayMotion | Block::SwayYaw) {
            // The ship's own linear motion, not an error of the strapdown: it stays in the state.
            continue;
        }
        let held = if hold_heading && b == Block::Attitude { kf.x[i + 2] } else { 0.0 };
        let mut x = [0.0; 6];
        debug_assert!(b.size() <= x.len(), "a block of at most 6 states");
        for (xj, s) in x.iter_mut().zip(&mut kf.x[i..i + b.size()]) {
            *xj = std::mem::take(s);
        }
        let v3 = || Vector3::new(x[0], x[1], x[2]);
        match b {
            Block::Attitude => {
                sd.correct_attitude(&Vector3::new(x[0], x[1], x[2] - held));
                kf.x[i + 2] = held;
            }
            Block::Velocity => sd.v_n -= v3(),
            Block::GyroBias => corr.gyro_bias += v3(),
            Block::AccelBias => corr.accel_bias += v3(),
            Block::GyroMarkov => corr.gyro_markov += v3(),
            Block::LeverArm => corr.lever_arm += v3(),
            Block::SwayLeverArm => corr.sway_lever += v3(),
            Block::SwayMotion | Block::SwayYaw => {}
            Block::GyroScaleZ => corr.gyro_scale[2] += x[0],
            Block::GyroAsymmetryZ => corr.gyro_asymmetry[2] += x[0],
            Block::GyroAxisMisalignment => {
                corr.gyro_misalignment[1] += x[0];
                corr.gyro_misalignment[3] += x[1];
            }
            Block::GyroScaleXY => {
                corr.gyro_scale[0] += x[0];
                corr.gyro_scale[1] += x[1];
            }
            Block::GyroAsymmetryXY => {
                corr.gyro_asymmetry[0] += x[0];
                corr.gyro_asymmetry[1] += x[1];
            }
            Block::GyroCrossMisalignment => {
                for (slot, v) in [0, 2, 4, 5].into_iter().zip(&x) {
                    corr.gyro_misalignment[slot] += v;
                }
            }
            Block::GyroDrift => (0..3).for_each(|j| corr.drift_amplitude.0[j] += x[j]),
            Block::AccelDrift => (0..3).for_each(|j| corr.drift_amplitude.1[j] += x[j]),
            Block::HeadingClone | Block::AttitudeClone => {
                // The clone's estimate corrects the carrier reference R0.
                if let Some(r0) = carrier_ref.as_deref_mut() {
                    let e = if b == Block::HeadingClone { Vector3::new(0.0, 0.0, x[0]) } else { v3() };
                    *r0 = quat_from_rotvec(&e).to_rotation_matrix().into_inner() * *r0;
                }
            }
        }
    }
}

/// The specified bias profiles (gyro, accelerometer) at log time t (s from the log's start).
fn drift_at(cfg: &FineConfig, t: f64) -> (Vector3<f64>, Vector3<f64>) {
    let at = |p: &Option<super::model::DriftProfile>| p.map_or_else(Vector3::zeros, |p| p.value(t));
    (at(&cfg.spec.gyro_drift), at(&cfg.spec.accel_drift))
}

/// Run one pass over the log, forward (`backward == false`) or backward in time.
pub fn run_pass(
    log: &ImuLog,
    site: &Site,
    cfg: &FineConfig,
    start: &PassStart,
    backward: bool,
    mut kf: Kalman,
) -> CoreResult<PassEnd> {
    let n = log.len();
    let direction = if backward { -1.0 } else { 1.0 };
    let mut sd = Strapdown::new(&start.c_pn, start.v_n, site, cfg.compensation, direction);
    let mut corr = start.corrections;
    let theta = log.theta.as_deref();
    let ix = Indices::of(&kf);
    // The carrier reference R0 = Ĉ_p^n·Rz(θ)ᵀ must pair an attitude and an encoder angle of the
    // same instant. Backward, the pass starts at t_{n−1}, where θ is logged; forward it starts
    // at t_start, where it is not, so R0 is taken at the first instant the strapdown reaches
    // (t_1, or t_2 for the two-sample algorithm, which advances every second sample).
    let mut carrier_ref: Option<Matrix3<f64>> =
        if backward { theta.map(|th| start.c_pn * rz(th[n - 1]).transpose()) } else { None };
    let omega_ie_n = site.omega_ie_n();
    let f_n = site.specific_force_n();
    let gm_tau = cfg.noise.gyro_markov.map(|(_, tau)| tau);
    let sigma_enc = match cfg.encoder {
        EncoderAid::Heading { sigma } | EncoderAid::Attitude { sigma } => sigma,
        EncoderAid::Off => 0.0,
    };
    let mon = &cfg.monitor;
    // Each stream's gate holds the family-wise false-alarm probability over its updates.
    let steps_expected = log.t.last().map_or(0.0, |t| (t - log.t_start) / cfg.kf_dt);
    let encoder_rows = if matches!(cfg.encoder, EncoderAid::Attitude { .. }) { 3.0 } else { 1.0 };
    let mut velocity = Stream {
        // The filter stage resolves None from the log; a pass run on its own has no estimate.
        r: cfg.velocity_noise.unwrap_or_else(|| zero_velocity_sigma(None, cfg.sway.is_some())).powi(2),
        monitor: Monitor::new(
            "innovation_velocity",
            Some("disturbance"),
            mon.window_s,
            family_gate(mon.gate, 3.0 * steps_expected),
        ),
        absorb_in_velocity: true,
    };
    let mut encoder = Stream {
        r: sigma_enc * sigma_enc,
        monitor: Monitor::new(
            "innovation_encoder",
            None,
            mon.window_s,
            family_gate(mon.gate, encoder_rows * steps_expected),
        ),
        absorb_in_velocity: false,
    };
    let mut disc = Discretizer::new(kf.layout.len());
    let mut history = History::default();
    let mut acc = StepAccumulator::new();
    let mut elapsed = 0.0;
    // Records at whole multiples of `history_every` from the pass start (and the last step).
    let mut next_record = cfg.history_every;
    let mut steps = 0usize;
    // Mean z rate of the previous sample, to extrapolate the rate to the sample instant.
    let mut prev_rate_z: Option<f64> = None;
    // The last two corrected gyro increments, for the noise-excess test.
    let mut prev_dth: [Option<Vector3<f64>>; 2] = [None, None];
    // A pass that starts with a heading σ beyond the linear range keeps its heading estimate in
    // the state instead of rotating the strapdown by it: every large rotation of Ĉ turns the
    // p-frame biases against the level in the model (Ĉ∇ with a new Ĉ) while P stays, which
    // the filter reads as a second look at them, a separation of ∇ from the tilt that a still
    // IMU does not give (a MEMS static log: level σ 37″ against a true ∇/g of 230″). Open loop
    // in heading the model is linear about one Ĉ; the heading is applied at the end.
    let hold_heading = kf.sigma(ix.phi + 2) > super::COARSE_SIGMA_LINEAR;
    // Bounded angle noise per sample, rad²: the specified quantisation (q²/12) or the log's own.
    let angle_noise_var = (cfg.spec.gyro_quantization.powi(2) / 12.0).max(cfg.log_angle_noise.powi(2));
    // Swaying base: the lines of the linear motion, and the previous sample's mean gyro rate and
    // encoder rate (to extrapolate the carrier's rate to the step's instant, like the z rate).
    let sway_lines = cfg.sway.as_ref().map(sway_lines);
    let mut prev_rates: Option<(Vector3<f64>, f64)> = None;
    let mut rates_now = (Vector3::zeros(), 0.0);
    let order: Box<dyn Iterator<Item = usize>> = if backward { Box::new((0..n).rev()) } else { Box::new(0..n) };
    for (count, k) in order.enumerate() {
        let h = log.dt(k);
        let (g_drift, a_drift) = drift_at(cfg, log.t[k] - 0.5 * h - log.t_start);
        let dth = corr.gyro(&Vector3::from(log.dtheta[k]), h, &g_drift);
        let dv = corr.accel(&Vector3::from(log.dv[k]), h, &a_drift);
        if let Some(tau) = gm_tau {
            corr.gyro_markov *= (-h / tau).exp();
        }
        let is_last = count + 1 == n;
        let mut advanced = sd.update(&(direction * dth), &(direction * dv), h);
        if is_last && !advanced {
            // An odd sample count: the two-sample algorithm's unpaired last sample.
            advanced = sd.flush();
        }
        if carrier_ref.is_none() && advanced && !backward {
            carrier_ref = theta.map(|th| sd.c_pn() * rz(th[k]).transpose());
        }
        acc.time += h;
        if let (Some(_), Some(th)) = (sway_lines, theta) {
            acc.dv_n_sum += sd.c_pn() * dv;
            let w_mean = dth / h;
            let th_mean = if k > 0 { crate::attitude::wrap_pi(th[k] - th[k - 1]) / h } else { w_mean.z };
            let (w_prev, th_prev) = prev_rates.unwrap_or((w_mean, th_mean));
            rates_now = (w_mean + 0.5 * (w_mean - w_prev), th_mean + 0.5 * (th_mean - th_prev));
            prev_rates = Some((w_mean, th_mean));
        }
        acc.dtheta_sum += dth;
        acc.dtheta_abs_sum += dth.abs();
        if let (Some(p1), Some(p2)) = (prev_dth[0], prev_dth[1]) {
            let d2: Vector3<f64> = dth - 2.0 * p1 + p2;
            acc.d2_sum[0] += d2.x * d2.x;
            acc.d2_sum[1] += d2.y * d2.y;
            acc.d2_count += 1;
        }
        prev_dth = [Some(dth), prev_dth[0]];
        let mean_rate_z = dth.z / h;
        // Rate at the end of the interval (the instant the velocity refers to): the interval mean
        // extrapolated by half a step, so the lever-arm velocity is right during accelerations.
        let rate_z_now = mean_rate_z + prev_rate_z.map_or(0.0, |p| 0.5 * (mean_rate_z - p));
        prev_rate_z = Some(mean_rate_z);
        elapsed += h;
        if acc.c_mid.is_none() && acc.time >= 0.5 * cfg.kf_dt - 0.25 * h {
            acc.c_mid = Some(sd.c_pn());
        }
        if !(advanced && (acc.time >= cfg.kf_dt - 0.5 * h || is_last)) {
            continue;
        }
        // ---- filter step ----
        let c_now = sd.c_pn();
        let t_now = if backward { log.t[k] - h } else { log.t[k] };
        let (g_mid, a_mid) = drift_at(cfg, t_now - direction * 0.5 * acc.time - log.t_start);
        let inputs = StepInputs {
            c_pn_mid: acc.c_mid.unwrap_or(c_now),
            omega_ie_n,
            // On a swaying base the specific force is not gravity alone (heave, the lever arm's
            // accelerations): the model takes the measured one.
            f_n: if sway_lines.is_some() { acc.dv_n_sum / acc.time } else { f_n },
            omega: acc.dtheta_sum / acc.time,
            omega_abs: acc.dtheta_abs_sum / acc.time,
            gyro_drift: g_mid,
            accel_drift: a_mid,
            dt: direction * acc.time,
            coriolis: cfg.coriolis,
            sway: sway_lines,
        };
        let (phi_m, q_m) = disc.step(&kf.layout, &inputs, &cfg.noise);
        kf.predict_sparse(phi_m, q_m);
        if let Some(ex) = gyro_excess(&acc, &cfg.noise.gyro_white, angle_noise_var, h) {
            let ez = 0.5 * (ex[0] + ex[1]);
            let add = c_now * Matrix3::from_diagonal(&Vector3::new(ex[0], ex[1], ez)) * c_now.transpose();
            for r in 0..3 {
                for c in 0..3 {
                    kf.p.add(ix.phi + r, ix.phi + c, add[(r, c)]);
                }
            }
            velocity.monitor.mark(t_now);
        }
        let (v_axis, h_lever) = axis_velocity(&c_now, &sd.v_n, rate_z_now, &corr.lever_arm);
        // θ at the step's end: t_k forward, t_{k−1} backward (none at t_start, where the log
        // has no angle: that one step goes without the encoder update).
        let time_index = if backward { k.checked_sub(1) } else { Some(k) };
        let theta_now = time_index.and_then(|i| theta.map(|th| th[i]));
        let sway_now = match (sway_lines, theta) {
            (Some(_), Some(th)) => {
                // At t_start (backward) the angle is not logged: the first one is 1 sample off.
                let th_at = theta_now.unwrap_or(th[0]);
                let (u, h_l) = super::sway::lever_velocity(
                    &c_now,
                    &rates_now.0,
                    th_at,
                    rates_now.1,
                    &omega_ie_n,
                    &corr.sway_lever,
                );
                Some(SwayVelocity { u, h_l })
            }
            _ => None,
        };
        let innov_v = zero_velocity_update(&mut kf, &ix, &mut velocity, t_now, &v_axis, &h_lever, sway_now.as_ref());
        let innov_enc = match (theta_now, carrier_ref, cfg.encoder) {
            (_, _, EncoderAid::Off) => (f64::NAN, f64::NAN),
            (Some(th), Some(r0), _) => match kf.layout.index(Block::SwayYaw) {
                None => {
                    let delta = -rotvec_from_dcm(&(c_now * rz(th).transpose() * r0.transpose()));
                    encoder_update(&mut kf, &ix, &mut encoder, t_now, &delta)
                }
                Some(y) => {
                    let z = super::sway::encoder_heading_delta(&(c_now * rz(th).transpose()), &r0);
                    let clone = ix.heading_clone.unwrap_or(ix.phi + 2);
                    let row = [(ix.phi + 2, 1.0), (clone, -1.0), (y, -1.0)];
                    encoder.update(&mut kf, &row, z, t_now, clone).unwrap_or((f64::NAN, f64::NAN))
                }
            },
            _ => (f64::NAN, f64::NAN),
        };
        feedback(&mut kf, &mut sd, &mut corr, carrier_ref.as_mut(), hold_heading && !is_last);
        steps += 1;
        if is_last || elapsed >= next_record - 0.5 * h {
            let held = Vector3::new(0.0, 0.0, kf.x[ix.phi + 2]);
            let c_report = quat_from_rotvec(&held).to_rotation_matrix().into_inner() * sd.c_pn();
            history.push(t_now, &c_report, &kf, ix.phi, innov_v, innov_enc);
            while next_record <= elapsed + 0.5 * h {
                next_record += cfg.history_every.max(f64::MIN_POSITIVE);
                if cfg.history_every <= 0.0 {
                    break;
                }
            }
        }
        acc = StepAccumulator::new();
    }
    // A backward pass ends at t_start, where no encoder angle is logged.
    let theta_end = if backward { None } else { theta.map(|th| th[n - 1]) };
    let mean = |m: &Monitor| if m.updates() > 0 { m.mean_nis() } else { f64::NAN };
    let mean_nis = (mean(&velocity.monitor), mean(&encoder.monitor));
    let mut findings = velocity.monitor.findings();
    findings.extend(encoder.monitor.findings());
    Ok(PassEnd { c_pn: sd.c_pn(), v_n: sd.v_n, corrections: corr, kf, theta_end, history, steps, findings, mean_nis })
}
