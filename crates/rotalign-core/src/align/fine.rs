//! One pass of fine alignment: strapdown at the IMU rate, the Kalman filter at its own rate,
//! zero-velocity at the rotation axis, the encoder heading-constancy measurement, closed-loop
//! feedback of every estimated error.

use super::model::{Discretizer, StepInputs};
use super::{EncoderAid, FineConfig, History};
use crate::attitude::{quat_from_rotvec, rotvec_from_dcm, rz, skew};
use crate::earth::Site;
use crate::error::{CoreError, CoreResult};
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
    /// Rotation-axis gyro scale-factor error δK_z.
    pub gyro_scale_z: f64,
    /// Rotation-axis gyro asymmetry δK_a,z.
    pub gyro_asymmetry_z: f64,
    /// x/y gyro sensitivity to the z rate [M_xz, M_yz], rad.
    pub gyro_axis_misalignment: [f64; 2],
    /// Current Gauss–Markov gyro bias, rad/s (decays with τ between updates).
    pub gyro_markov: Vector3<f64>,
    /// Lever arm of the accelerometers from the axis, in p, m.
    pub lever_arm: Vector3<f64>,
}

impl Corrections {
    /// Corrected gyro increment over h.
    fn gyro(&self, dtheta: &Vector3<f64>, h: f64) -> Vector3<f64> {
        let z = dtheta.z;
        let m = self.gyro_axis_misalignment;
        let sf = Vector3::new(m[0] * z, m[1] * z, self.gyro_scale_z * z + self.gyro_asymmetry_z * z.abs());
        dtheta - (self.gyro_bias + self.gyro_markov) * h - sf
    }
    /// Corrected accelerometer increment over h.
    fn accel(&self, dv: &Vector3<f64>, h: f64) -> Vector3<f64> {
        dv - self.accel_bias * h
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
}

/// Build the state layout of a configuration.
pub fn layout(cfg: &FineConfig, with_theta: bool) -> CoreResult<StateLayout> {
    let mut blocks = vec![Block::Attitude, Block::Velocity, Block::GyroBias, Block::AccelBias];
    blocks.extend(cfg.optional.iter().copied());
    match cfg.encoder {
        EncoderAid::Off => {}
        EncoderAid::Heading { .. } | EncoderAid::Attitude { .. } if !with_theta => {
            return Err(CoreError::invalid(
                "encoder aid",
                "a log with the encoder column 'theta' (the log has none; turn encoder aid off)",
            ));
        }
        EncoderAid::Heading { .. } => blocks.push(Block::HeadingClone),
        EncoderAid::Attitude { .. } => blocks.push(Block::AttitudeClone),
    }
    if blocks.contains(&Block::GyroMarkov) && cfg.noise.gyro_markov.is_none() {
        return Err(CoreError::invalid("gyro_markov", "a Gauss-Markov sigma and tau in the tuning"));
    }
    StateLayout::new(&blocks)
}

/// Initial 1σ of every state, in layout order.
fn initial_sigma(layout: &StateLayout, cfg: &FineConfig) -> Vec<f64> {
    let mut s = vec![0.0; layout.len()];
    for &(b, i) in layout.blocks() {
        let vals: Vec<f64> = match b {
            Block::Attitude => vec![cfg.sigma_level, cfg.sigma_level, cfg.sigma_heading],
            Block::Velocity => vec![cfg.sigma_velocity; 3],
            Block::GyroBias => cfg.sigma_gyro_bias.to_vec(),
            Block::AccelBias => cfg.sigma_accel_bias.to_vec(),
            Block::GyroScaleZ => vec![cfg.sigma_gyro_scale_z],
            Block::GyroAsymmetryZ => vec![cfg.sigma_gyro_asymmetry_z],
            Block::GyroAxisMisalignment => vec![cfg.sigma_axis_misalignment; 2],
            Block::GyroMarkov => cfg.noise.gyro_markov.map(|(sig, _)| sig.to_vec()).unwrap_or_else(|| vec![0.0; 3]),
            Block::LeverArm => vec![cfg.sigma_lever_arm; 3],
            // Clones start fully correlated with φ: filled in after P0 is built.
            Block::HeadingClone => vec![0.0],
            Block::AttitudeClone => vec![0.0; 3],
        };
        s[i..i + vals.len()].copy_from_slice(&vals);
    }
    s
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

/// A fresh filter for a pass.
pub fn new_filter(cfg: &FineConfig, with_theta: bool) -> CoreResult<Kalman> {
    let layout = layout(cfg, with_theta)?;
    let sigma0 = initial_sigma(&layout, cfg);
    let mut kf = Kalman::new(layout, &sigma0)?;
    init_clones(&mut kf);
    Ok(kf)
}

struct StepAccumulator {
    time: f64,
    omega_z_sum: f64,
    omega_z_abs_sum: f64,
    c_mid: Option<Matrix3<f64>>,
}

impl StepAccumulator {
    fn new() -> Self {
        Self { time: 0.0, omega_z_sum: 0.0, omega_z_abs_sum: 0.0, c_mid: None }
    }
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
    let idx = |b| kf.layout.index(b);
    let (i_phi, i_dv) = (idx(Block::Attitude).unwrap_or(0), idx(Block::Velocity).unwrap_or(3));
    let (i_gb, i_ab) = (idx(Block::GyroBias), idx(Block::AccelBias));
    let (i_k, i_ka, i_m) = (idx(Block::GyroScaleZ), idx(Block::GyroAsymmetryZ), idx(Block::GyroAxisMisalignment));
    let (i_gm, i_r) = (idx(Block::GyroMarkov), idx(Block::LeverArm));
    let (i_hc, i_ac) = (idx(Block::HeadingClone), idx(Block::AttitudeClone));
    // The carrier reference R0 = Ĉ_p^n·Rz(θ)ᵀ must pair an attitude and an encoder angle of the
    // same instant. Backward, the pass starts at t_{n−1}, where θ is logged; forward it starts
    // at t_start, where it is not, so R0 is taken after the first sample, at t_1 (the attitude
    // moves by one sample's rotation in between, and its error by nothing measurable).
    let mut carrier_ref: Option<Matrix3<f64>> =
        if backward { theta.map(|th| start.c_pn * rz(th[n - 1]).transpose()) } else { None };
    let omega_ie_n = site.omega_ie_n();
    let f_n = site.specific_force_n();
    let gm_tau = cfg.noise.gyro_markov.map(|(_, tau)| tau);
    let sigma_enc = match cfg.encoder {
        EncoderAid::Heading { sigma } | EncoderAid::Attitude { sigma } => sigma,
        EncoderAid::Off => 0.0,
    };
    let r_vel = cfg.velocity_noise * cfg.velocity_noise;
    let mut disc = Discretizer::new(kf.layout.len());
    let mut history = History::default();
    let mut acc = StepAccumulator::new();
    let mut elapsed = 0.0;
    // Records at whole multiples of `history_every` from the pass start (and the last step).
    let mut next_record = cfg.history_every;
    let mut steps = 0usize;
    // Mean z rate of the previous sample, to extrapolate the rate to the sample instant.
    let mut prev_rate_z: Option<f64> = None;
    let order: Box<dyn Iterator<Item = usize>> = if backward { Box::new((0..n).rev()) } else { Box::new(0..n) };
    for (count, k) in order.enumerate() {
        let h = log.dt(k);
        let raw_th = Vector3::from(log.dtheta[k]);
        let raw_dv = Vector3::from(log.dv[k]);
        let dth = corr.gyro(&raw_th, h);
        let dv = corr.accel(&raw_dv, h);
        if let Some(tau) = gm_tau {
            corr.gyro_markov *= (-h / tau).exp();
        }
        let advanced = sd.update(&(direction * dth), &(direction * dv), h);
        if carrier_ref.is_none() && count == 0 {
            carrier_ref = theta.map(|th| sd.c_pn() * rz(th[k]).transpose());
        }
        acc.time += h;
        acc.omega_z_sum += dth.z;
        acc.omega_z_abs_sum += dth.z.abs();
        let mean_rate_z = dth.z / h;
        // Rate at the end of the interval (the instant the velocity refers to): the interval mean
        // extrapolated by half a step, so the lever-arm velocity is right during accelerations.
        let rate_z_now = mean_rate_z + prev_rate_z.map_or(0.0, |p| 0.5 * (mean_rate_z - p));
        prev_rate_z = Some(mean_rate_z);
        elapsed += h;
        if acc.c_mid.is_none() && acc.time >= 0.5 * cfg.kf_dt - 0.25 * h {
            acc.c_mid = Some(sd.c_pn());
        }
        let is_last = count + 1 == n;
        if !(advanced && (acc.time >= cfg.kf_dt - 0.5 * h || is_last)) {
            continue;
        }
        // ---- filter step ----
        let c_now = sd.c_pn();
        let inputs = StepInputs {
            c_pn_mid: acc.c_mid.unwrap_or(c_now),
            omega_ie_n,
            f_n,
            omega_z: acc.omega_z_sum / acc.time,
            omega_z_abs: acc.omega_z_abs_sum / acc.time,
            dt: direction * acc.time,
            coriolis: cfg.coriolis,
        };
        let (phi_m, q_m) = disc.step(&kf.layout, &inputs, &cfg.noise);
        kf.predict_sparse(phi_m, q_m);
        // Zero velocity at the rotation axis: v_axis = v̂ − C_p^n (ω × r̂).
        let omega_p = Vector3::new(0.0, 0.0, rate_z_now);
        let lever_v = c_now * omega_p.cross(&corr.lever_arm);
        let v_axis = sd.v_n - lever_v;
        let h_lever = c_now * skew(&omega_p);
        let mut innov_v = [f64::NAN; 3];
        for (i, iv) in innov_v.iter_mut().enumerate() {
            let mut h_row = vec![(i_dv + i, 1.0)];
            if let Some(r) = i_r {
                for j in 0..3 {
                    h_row.push((r + j, h_lever[(i, j)]));
                }
            }
            if let Some(inn) = kf.update_scalar(&h_row, v_axis[i], r_vel) {
                *iv = inn.value;
            }
        }
        // Encoder heading constancy: Ĉ_b^n(t)·R0ᵀ ≈ I − [(φ − φ0)×].
        // θ at the step's end: t_k forward, t_{k−1} backward (none at t_start, where the log
        // has no angle: that one step goes without the encoder update).
        let time_index = if backward { k.checked_sub(1) } else { Some(k) };
        let theta_now = time_index.and_then(|i| theta.map(|th| th[i]));
        let mut innov_enc = f64::NAN;
        if let (Some(th), Some(r0)) = (theta_now, carrier_ref) {
            let delta = -rotvec_from_dcm(&(c_now * rz(th).transpose() * r0.transpose()));
            let r_enc = sigma_enc * sigma_enc;
            if let Some(c) = i_hc {
                if let Some(inn) = kf.update_scalar(&[(i_phi + 2, 1.0), (c, -1.0)], delta.z, r_enc) {
                    innov_enc = inn.value;
                }
            }
            if let Some(c) = i_ac {
                for i in 0..3 {
                    if let Some(inn) = kf.update_scalar(&[(i_phi + i, 1.0), (c + i, -1.0)], delta[i], r_enc) {
                        if i == 2 {
                            innov_enc = inn.value;
                        }
                    }
                }
            }
        }
        // ---- closed-loop feedback ----
        let take3 = |kf: &mut Kalman, i: usize| -> Vector3<f64> {
            let v = Vector3::new(kf.x[i], kf.x[i + 1], kf.x[i + 2]);
            kf.x[i..i + 3].iter_mut().for_each(|x| *x = 0.0);
            v
        };
        let phi_hat = take3(&mut kf, i_phi);
        sd.correct_attitude(&phi_hat);
        sd.v_n -= take3(&mut kf, i_dv);
        if let Some(i) = i_gb {
            corr.gyro_bias += take3(&mut kf, i);
        }
        if let Some(i) = i_ab {
            corr.accel_bias += take3(&mut kf, i);
        }
        if let Some(i) = i_gm {
            corr.gyro_markov += take3(&mut kf, i);
        }
        if let Some(i) = i_r {
            corr.lever_arm += take3(&mut kf, i);
        }
        if let Some(i) = i_k {
            corr.gyro_scale_z += std::mem::take(&mut kf.x[i]);
        }
        if let Some(i) = i_ka {
            corr.gyro_asymmetry_z += std::mem::take(&mut kf.x[i]);
        }
        if let Some(i) = i_m {
            corr.gyro_axis_misalignment[0] += std::mem::take(&mut kf.x[i]);
            corr.gyro_axis_misalignment[1] += std::mem::take(&mut kf.x[i + 1]);
        }
        if let Some(r0) = carrier_ref.as_mut() {
            if let Some(c) = i_hc {
                let e = std::mem::take(&mut kf.x[c]);
                *r0 = quat_from_rotvec(&Vector3::new(0.0, 0.0, e)).to_rotation_matrix().into_inner() * *r0;
            }
            if let Some(c) = i_ac {
                let e = take3(&mut kf, c);
                *r0 = quat_from_rotvec(&e).to_rotation_matrix().into_inner() * *r0;
            }
        }
        steps += 1;
        if is_last || elapsed >= next_record - 0.5 * h {
            let t = if backward { log.t[k] - h } else { log.t[k] };
            history.push(t, &sd.c_pn(), &kf, i_phi, innov_v, innov_enc);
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
    Ok(PassEnd { c_pn: sd.c_pn(), v_n: sd.v_n, corrections: corr, kf, theta_end, history, steps })
}
