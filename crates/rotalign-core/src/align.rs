//! Alignment: coarse (analytic or inertial-frame) then fine (error-state Kalman filter), with
//! optional forward–backward passes; IMU and carrier attitude with 1σ.
//!
//! Sub-modules: [`coarse`] (the two coarse methods and their error estimate), [`model`] (F, Q
//! of the stationary error model and their discretisation), [`fine`] (one filter pass).
//!
//! API: [`run_filter`] runs the coarse and fine stages on an [`ImuLog`] with an [`AlignConfig`]
//! (defined in [`crate::config`], re-exported here) and returns an [`AlignResult`] (final
//! attitude of the IMU and, when the log has θ, of the carrier, each with 1σ; estimated sensor
//! errors with 1σ; the history) with the monitors' findings. Users call
//! [`crate::pipeline::align`], which runs the data checks around it.
//!
//! Multi-pass (docs/theory.md §2.6): passes = 1, 3, 5 … run forward, backward, forward … over the
//! stored data; each pass starts from the previous one's attitude and sensor-error estimates
//! with the prior covariance P0 again, so the reported covariance is that of a single pass over
//! the window — honest, never the over-optimistic P of re-used data.

pub mod coarse;
pub mod fine;
pub mod model;
pub mod monitor;
pub mod sway;
pub mod wide;

use crate::attitude::{heading_pitch_roll_from_dcm, quat_from_rotvec, rz};
pub use crate::config::{
    AlignConfig, AttitudePrior, DriftProfile, EncoderAid, Estimate, FineConfig, HeadingPrior, MonitorConfig,
    ProcessNoise, SpecPriors, COARSE_PRIOR_SCALE,
};
use crate::error::{positive, CoreError, CoreResult};
use crate::findings::{Diagnostics, Finding};
use crate::kalman::{Block, Kalman};
use crate::truth::ImuLog;
use coarse::CoarseResult;
use fine::{new_filter, run_pass, Corrections, PassStart};
use nalgebra::{Matrix3, Vector3};

/// Largest coarse heading σ a single linearised fine pass is started from, rad. A 3σ start
/// error ψ makes the neglected second-order terms of the small-angle φ model (1 − cos ψ against
/// sin ψ) ψ/2 of the first-order ones; 5% allows 3σ = 0.1 rad, i.e. σ ≈ 1.9°. Above it the fine
/// pass is iterated (forward, backward, forward: each pass relinearised at the previous answer)
/// and `coarse_sigma_large` is raised.
pub const COARSE_SIGMA_LINEAR: f64 = 0.1 / 3.0;

/// Largest coarse heading σ the linear fine filter starts from, rad (20°); beyond it the
/// Gaussian sum of [`wide`] searches the whole circle. The iterated linear filter is honest on a
/// tactical MEMS at 45° (coarse σ 17.7°, heading RMS/σ 1.18 over 60 runs) and not at 60° (25°:
/// RMS/σ 1.65, 5.7σ off in 30 runs): the neglected sin ψ − ψ and 1 − cos ψ of the Earth-rate
/// coupling grow as ψ²/6 and ψ/2.
pub const COARSE_SIGMA_WIDE: f64 = std::f64::consts::PI / 9.0;

/// An attitude with 1σ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AttitudeEstimate {
    /// C_x^n of the frame (p for the IMU, b for the carrier).
    pub c_n: Matrix3<f64>,
    /// Heading, rad, clockwise from north in [0, 2π).
    pub heading: f64,
    /// Pitch, rad.
    pub pitch: f64,
    /// Roll, rad.
    pub roll: f64,
    /// 1σ of heading, pitch, roll, rad.
    pub sigma: [f64; 3],
}

/// The filter history, one row per record (columns as arrays).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct History {
    /// Time, s.
    pub t: Vec<f64>,
    /// IMU heading, pitch, roll, rad.
    pub attitude: Vec<[f64; 3]>,
    /// 1σ of IMU heading, pitch, roll, rad.
    pub sigma: Vec<[f64; 3]>,
    /// 1σ of φ (E, N, U), rad.
    pub phi_sigma: Vec<[f64; 3]>,
    /// Velocity innovations (E, N, U), m/s.
    pub innovation_velocity: Vec<[f64; 3]>,
    /// Encoder innovation, rad (NaN when not used).
    pub innovation_encoder: Vec<f64>,
    /// 1σ of the velocity innovations (the model's h P hᵀ + r), m/s.
    pub innovation_velocity_sigma: Vec<[f64; 3]>,
    /// 1σ of the encoder innovation, rad (NaN when not used).
    pub innovation_encoder_sigma: Vec<f64>,
}

/// Jacobian of (heading, pitch, roll) of Ĉ = exp(−[φ×])·C with respect to φ, numerically.
fn euler_jacobian(c: &Matrix3<f64>) -> Matrix3<f64> {
    let e = 1e-7;
    let mut j = Matrix3::zeros();
    let angles = |m: &Matrix3<f64>| {
        let (h, p, r) = heading_pitch_roll_from_dcm(m);
        Vector3::new(h, p, r)
    };
    for i in 0..3 {
        let mut d = Vector3::zeros();
        d[i] = e;
        let plus = quat_from_rotvec(&(-d)).to_rotation_matrix().into_inner() * c;
        let minus = quat_from_rotvec(&d).to_rotation_matrix().into_inner() * c;
        let mut diff = angles(&plus) - angles(&minus);
        // Heading wraps at 0/2π.
        diff[0] = crate::attitude::wrap_pi(diff[0]);
        j.set_column(i, &(diff / (2.0 * e)));
    }
    j
}

/// 1σ of heading, pitch, roll from the φ covariance (rad), plus an extra heading variance.
fn euler_sigma(c: &Matrix3<f64>, p_phi: &Matrix3<f64>, extra_heading_var: f64) -> [f64; 3] {
    let j = euler_jacobian(c);
    let pe = j * p_phi * j.transpose();
    [(pe[(0, 0)] + extra_heading_var).max(0.0).sqrt(), pe[(1, 1)].max(0.0).sqrt(), pe[(2, 2)].max(0.0).sqrt()]
}

fn phi_covariance(kf: &Kalman) -> Matrix3<f64> {
    let i = kf.layout.index(Block::Attitude).unwrap_or(0);
    Matrix3::from_fn(|r, c| kf.p.get(i + r, i + c))
}

fn estimate_of(c: &Matrix3<f64>, p_phi: &Matrix3<f64>, extra_heading_var: f64) -> AttitudeEstimate {
    let (heading, pitch, roll) = heading_pitch_roll_from_dcm(c);
    AttitudeEstimate { c_n: *c, heading, pitch, roll, sigma: euler_sigma(c, p_phi, extra_heading_var) }
}

impl History {
    fn push(
        &mut self,
        t: f64,
        c_pn: &Matrix3<f64>,
        kf: &Kalman,
        i_phi: usize,
        innov_v: ([f64; 3], [f64; 3]),
        innov_enc: (f64, f64),
    ) {
        let p_phi = phi_covariance(kf);
        let (h, p, r) = heading_pitch_roll_from_dcm(c_pn);
        self.t.push(t);
        self.attitude.push([h, p, r]);
        self.sigma.push(euler_sigma(c_pn, &p_phi, 0.0));
        self.phi_sigma.push([kf.sigma(i_phi), kf.sigma(i_phi + 1), kf.sigma(i_phi + 2)]);
        self.innovation_velocity.push(innov_v.0);
        self.innovation_encoder.push(innov_enc.0);
        self.innovation_velocity_sigma.push(innov_v.1);
        self.innovation_encoder_sigma.push(innov_enc.1);
    }
}

/// Result of an alignment.
#[derive(Clone, Debug, PartialEq)]
pub struct AlignResult {
    /// IMU attitude at the end of the log.
    pub imu: AttitudeEstimate,
    /// Carrier attitude at the end (needs θ): Ĉ_b^n = Ĉ_p^n·Rz(θ)ᵀ; its heading σ adds the
    /// encoder error.
    pub carrier: Option<AttitudeEstimate>,
    /// Covariance of φ at the end, rad².
    pub phi_covariance: Matrix3<f64>,
    /// Estimated sensor errors (SI) with 1σ.
    pub estimates: Vec<Estimate>,
    /// Coarse stage.
    pub coarse: CoarseResult,
    /// History of the last (forward) pass.
    pub history: History,
    /// Time of the answer, s.
    pub t_end: f64,
    /// Encoder angle at the end, rad.
    pub theta_end: Option<f64>,
    /// Filter steps in the last pass.
    pub steps: usize,
    /// Integrity findings (data checks, innovation monitors); empty on a clean log.
    pub findings: Vec<Finding>,
    /// The statistics behind the checks, reported whether or not they raised a finding.
    pub diagnostics: Diagnostics,
    /// Names of the specification terms carried as considered (Schmidt) states: not estimated,
    /// but in every σ.
    pub considered: Vec<&'static str>,
}

fn validate(cfg: &FineConfig) -> CoreResult<()> {
    positive("kf step", cfg.kf_dt)?;
    if let Some(sigma_v) = cfg.velocity_noise {
        positive("velocity noise", sigma_v)?;
    }
    if cfg.passes == 0 || cfg.passes.is_multiple_of(2) {
        return Err(CoreError::invalid("passes", "an odd number of passes (1, 3, 5, ...)"));
    }
    let all = [
        cfg.sigma_level,
        cfg.sigma_heading,
        cfg.sigma_velocity,
        cfg.sigma_gyro_scale_z,
        cfg.sigma_gyro_asymmetry_z,
        cfg.sigma_axis_misalignment,
        cfg.sigma_lever_arm,
    ];
    if !all
        .iter()
        .chain(cfg.sigma_gyro_bias.iter())
        .chain(cfg.sigma_accel_bias.iter())
        .all(|x| x.is_finite() && *x >= 0.0)
    {
        return Err(CoreError::invalid("initial sigma", "finite values >= 0"));
    }
    let n = &cfg.noise;
    if ![n.gyro_white, n.accel_white, n.gyro_bias_walk, n.accel_bias_walk]
        .iter()
        .flatten()
        .all(|x| x.is_finite() && *x >= 0.0)
    {
        return Err(CoreError::invalid("process noise", "finite values >= 0"));
    }
    Ok(())
}

/// Whether the filter stage searches the whole circle when the coarse heading is beyond the
/// linear filter's range.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Search {
    /// Above [`COARSE_SIGMA_WIDE`] the Gaussian sum of [`wide`] answers.
    Circle,
    /// The linear filter only; above its range the run is refused. For the sub-windows of a
    /// check: a half whose heading is that wide has no power to show a change of the bias.
    LinearOnly,
}

/// What the filter stage hands back to [`crate::pipeline`].
#[derive(Clone, Debug)]
pub struct FilterRun {
    /// The answer. Its findings are the filter stage's own (hand-over, tuning, coning); its
    /// diagnostics the stage's statistics.
    pub result: AlignResult,
    /// The innovation monitors' findings, kept apart: the pipeline withholds them where another
    /// finding (a data check, the tuning, a bias) names their cause.
    pub monitor_findings: Vec<Finding>,
    /// The configuration as run: the encoder floor and the hand-over applied.
    pub config: AlignConfig,
}

/// The step of a quantised encoder column (rad) and the configuration with the aid's σ raised
/// to its floor (crate::lsb): the reading error is bounded but repeats from update to update.
/// None when θ is absent or not quantised. The checks and the filter read the same floor.
pub fn encoder_floor(log: &ImuLog, cfg: &AlignConfig) -> Option<(f64, AlignConfig)> {
    let q = log.theta.as_deref().and_then(crate::lsb::encoder_lsb)?;
    let fine = FineConfig { encoder: with_lsb_floor(cfg.fine.encoder, q), ..cfg.fine.clone() };
    Some((q, AlignConfig { fine, ..cfg.clone() }))
}

/// Refuse a configuration or a log the filter cannot run on, before anything reads them.
pub fn check_inputs(log: &ImuLog, cfg: &AlignConfig) -> CoreResult<()> {
    validate(&cfg.fine)?;
    if log.len() < 10 {
        return Err(CoreError::data("log", "too short: at least 10 samples are needed"));
    }
    Ok(())
}

/// The filter stage: coarse on the first seconds, then the fine filter over the whole log
/// (no data checks: [`crate::pipeline::align`] runs them around it).
pub fn run_filter(log: &ImuLog, cfg: &AlignConfig, search: Search) -> CoreResult<FilterRun> {
    check_inputs(log, cfg)?;
    let floored = encoder_floor(log, cfg);
    let lsb = floored.as_ref().map(|(q, _)| *q);
    let unfloored_encoder = cfg.fine.encoder;
    let cfg = floored.as_ref().map_or(cfg, |(_, c)| c);
    let mut findings = Vec::new();
    let mut diagnostics = Diagnostics::new();
    if let Some(q) = lsb {
        diagnostics.push(("encoder_lsb_rad", q));
    }
    let couplings = cfg.coupling_sigma();
    let sway = cfg.fine.sway.as_ref().map(|model| (model, &couplings));
    let coarse = coarse::coarse_align_on_base(log, &cfg.site, &cfg.coarse, &cfg.fine.lever_arm, sway)?;
    let (mut fine_cfg, handover_findings, mode) = handover(cfg, &coarse)?;
    // The rotation-axis gyro's pulse: the integrated z angle the encoder row is compared with is
    // rounded to it, a bounded reading error like an encoder's LSB (uniform, repeated while the
    // table rests), so the aid's σ takes the same floor. A 2″ RLG with a 0.2″ encoder σ had a
    // mean encoder NIS of 7.5 (the round-off's 0.58″ RMS) and a false `innovation_encoder`.
    fine_cfg.encoder = with_lsb_floor(fine_cfg.encoder, fine_cfg.spec.gyro_quantization);
    let mut wide_answer = None;
    findings.extend(handover_findings);
    if let (Some(model), Some(sea)) = (fine_cfg.sway.as_mut(), &coarse.sway) {
        // The linear-motion lines the coarse rows' residuals gave, unless given.
        model.lines = model.lines.or(Some(sea.lines));
        // The yaw line from the whole log (the coarse window holds two or three yaw periods, too
        // few to place a narrow line), else from the coarse window.
        if model.yaw.is_none() && matches!(fine_cfg.encoder, EncoderAid::Heading { .. }) {
            model.yaw = sway::yaw_line_of_log(log).or(Some(sea.yaw));
        }
    }
    let noise = crate::noise::estimate(log);
    if let Some(ne) = &noise {
        // The log's steady angle noise (its estimate + 3σ, so the floor is not flagged) is the
        // floor of the gyro-excess test and enters the heading like quantisation: bounded, it
        // is not attitude random walk (docs/alignment.md, "Tuning from the log").
        fine_cfg.log_angle_noise = ne.gyro_angle.value + 3.0 * ne.gyro_angle.sigma;
        push_noise_diagnostics(&mut diagnostics, ne);
        // Not behind the data findings: a tuning for another sensor is a cause of its own
        // (it makes the monitors and the latitude check cry wolf), not a symptom.
        findings.extend(tuning_mismatch(ne, &fine_cfg));
    }
    // None given: the base's own bounded velocity noise (fine::zero_velocity_sigma).
    let sigma_v = fine_cfg.velocity_noise.unwrap_or_else(|| {
        fine::zero_velocity_sigma(noise.as_ref().map(|ne| &ne.accel_velocity), fine_cfg.sway.is_some())
    });
    fine_cfg.velocity_noise = Some(sigma_v);
    diagnostics.push(("zero_velocity_sigma_mps", sigma_v));
    // The attitude algorithm for this log's rotation per sample (`Auto` resolved once).
    let max_step_z = log.dtheta.iter().fold(0.0_f64, |m, d| m.max(d[2].abs()));
    fine_cfg.compensation = fine_cfg.compensation.for_log(max_step_z);
    let cfg = &AlignConfig { fine: fine_cfg, ..cfg.clone() };
    // Initial velocity of the accelerometer point: C (ω × r) with the first sample's rate.
    let omega0 = Vector3::new(0.0, 0.0, log.dtheta[0][2] / log.dt(0));
    let mut corrections = Corrections { lever_arm: cfg.fine.lever_arm, ..Corrections::default() };
    let c0 = cfg.initial_c_pn.unwrap_or(coarse.c_pn_start);
    let mut v0 = c0 * omega0.cross(&cfg.fine.lever_arm);
    if let Some(sea) = &coarse.sway {
        // The coarse lever arm is the fine filter's linearisation point (its prior stays the
        // configured one) and its start velocity the strapdown's.
        corrections.sway_lever = sea.lever;
        v0 = sea.velocity_start;
    }
    if max_step_z > crate::strapdown::TURNTABLE_MAX_STEP {
        findings.push(Finding::new("coning", vec![("max_rotation_per_sample_rad", max_step_z)]));
    }
    let start = PassStart { c_pn: c0, v_n: v0, corrections };
    let end = match mode {
        Handover::Linear => run_passes(log, cfg, &start, 0)?,
        // A sub-window of the stationarity check is not worth a search of the circle: a half
        // whose heading is that wide has no power to show a change of the bias.
        Handover::Wide if search == Search::LinearOnly => {
            return Err(CoreError::data("sub-window", "heading beyond the linear filter's range"));
        }
        Handover::Wide => {
            let w = wide::align_wide(log, cfg, &coarse, &start)?;
            diagnostics.extend(w.diagnostics.iter().copied());
            wide_answer = w.answer;
            w.end
        }
    };
    let p_phi = phi_covariance(&end.kf);
    let quant_var = quantization_heading_variance(cfg, log);
    let mut imu = estimate_of(&end.c_pn, &p_phi, quant_var);
    // The carrier heading takes θ at the last sample: its reading error once, the given reading
    // σ (not the aid's raised floor, which is for the repeated updates) and, for a quantised
    // column, the round-off of that one reading, uniform over a step: q²/12, aid on or off.
    let enc_var = match unfloored_encoder {
        EncoderAid::Heading { sigma } | EncoderAid::Attitude { sigma } => sigma * sigma,
        EncoderAid::Off => 0.0,
    } + lsb.map_or(0.0, |q| q * q / 12.0);
    let mut carrier =
        end.theta_end.map(|th| estimate_of(&(end.c_pn * rz(th).transpose()), &p_phi, enc_var + quant_var));
    let mut estimates = collect_estimates(&end.kf, &end.corrections);
    let mut p_phi = p_phi;
    if let Some(w) = &wide_answer {
        // The Gaussian sum's answer replaces the one component's (docs/alignment.md, "A heading
        // beyond the linear filter's range").
        w.apply(&mut imu, carrier.as_mut(), &mut p_phi, &mut estimates, quant_var, enc_var);
    }
    let considered =
        end.kf.layout.blocks().iter().filter(|(b, _)| end.kf.layout.is_considered(*b)).map(|(b, _)| b.name()).collect();
    diagnostics.push(("zero_velocity_mean_nis", end.mean_nis.0));
    if !end.mean_nis.1.is_nan() {
        diagnostics.push(("encoder_mean_nis", end.mean_nis.1));
    }
    diagnostics.push(("max_rotation_per_sample_rad", max_step_z));
    if let Some(model) = &cfg.fine.sway {
        sway::push_diagnostics(&mut diagnostics, model);
    }
    let result = AlignResult {
        imu,
        carrier,
        phi_covariance: p_phi,
        estimates,
        coarse,
        history: end.history,
        t_end: *log.t.last().unwrap_or(&log.t_start),
        theta_end: end.theta_end,
        steps: end.steps,
        findings,
        diagnostics,
        considered,
    };
    Ok(FilterRun { result, monitor_findings: end.findings, config: cfg.clone() })
}

/// Passes `first .. cfg.fine.passes` (even: forward, odd: backward), each from the previous
/// one's end with the prior P0 again; the last pass's end.
fn run_passes(log: &ImuLog, cfg: &AlignConfig, start: &PassStart, first: usize) -> CoreResult<fine::PassEnd> {
    let with_theta = log.theta.is_some();
    let mut start = *start;
    let mut last = None;
    for pass in first..cfg.fine.passes {
        let backward = pass % 2 == 1;
        let kf = new_filter(&cfg.fine, with_theta)?;
        let end = run_pass(log, &cfg.site, &cfg.fine, &start, backward, kf)?;
        start = PassStart { c_pn: end.c_pn, v_n: end.v_n, corrections: end.corrections };
        last = Some(end);
    }
    last.ok_or_else(|| CoreError::invalid("passes", "at least one pass"))
}

/// Which formulation the fine stage uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Handover {
    /// The linear fine filter from the coarse attitude (iterated beyond [`COARSE_SIGMA_LINEAR`]).
    Linear,
    /// Beyond [`COARSE_SIGMA_WIDE`]: the Gaussian sum of [`wide`].
    Wide,
}

/// The encoder aid with its σ raised to the floor of a column read in steps of `lsb` (rad).
fn with_lsb_floor(aid: EncoderAid, lsb: f64) -> EncoderAid {
    match aid {
        EncoderAid::Heading { sigma } => EncoderAid::Heading { sigma: crate::lsb::quantised_encoder_sigma(sigma, lsb) },
        EncoderAid::Attitude { sigma } => {
            EncoderAid::Attitude { sigma: crate::lsb::quantised_encoder_sigma(sigma, lsb) }
        }
        EncoderAid::Off => EncoderAid::Off,
    }
}

/// The fine configuration actually run: its heading prior from the coarse σ (unless given) and,
/// when that σ is beyond the linear limit, at least three passes; plus the coarse findings, and
/// the formulation (beyond [`COARSE_SIGMA_WIDE`] the Gaussian sum of [`wide`]).
fn handover(cfg: &AlignConfig, coarse: &CoarseResult) -> CoreResult<(FineConfig, Vec<Finding>, Handover)> {
    let mut mode = Handover::Linear;
    let mut fine = cfg.fine.clone();
    let mut findings = coarse.findings();
    if cfg.heading_prior == HeadingPrior::Given && cfg.initial_c_pn.is_none() && coarse.sigma_heading.is_finite() {
        // The filter starts from the coarse heading, so its prior describes the coarse error:
        // a prior below the coarse stage's own σ claims a knowledge the start does not have
        // (`--heading-prior-deg 0.001` after a 60 s window: 249″ off with σ 4″). It is replaced
        // by the default (3 × the coarse σ) and said.
        if fine.sigma_heading < coarse.sigma_heading {
            findings.push(Finding::new(
                "heading_prior_tight",
                vec![
                    ("prior_rad", fine.sigma_heading),
                    ("coarse_sigma_heading_rad", coarse.sigma_heading),
                    ("used_rad", COARSE_PRIOR_SCALE * coarse.sigma_heading),
                ],
            ));
            fine.sigma_heading = COARSE_PRIOR_SCALE * coarse.sigma_heading;
        }
    }
    if cfg.heading_prior == HeadingPrior::FromCoarse && cfg.initial_c_pn.is_none() {
        if coarse.sigma_heading > COARSE_SIGMA_WIDE {
            mode = Handover::Wide;
        } else if coarse.sigma_heading.is_nan() {
            return Err(CoreError::data(
                "coarse alignment",
                format!(
                    "no heading 1-sigma after a {:.0} s window at latitude {:.2} deg (non-finite data?); use a \
                     longer log or coarse window",
                    coarse.duration,
                    cfg.site.lat.to_degrees(),
                ),
            ));
        }
        fine.sigma_heading = COARSE_PRIOR_SCALE * coarse.sigma_heading;
        // The full coarse covariance, the (φ, ∇) correlation included, with the heading row
        // widened by the same factor (a scaling of one variable keeps the joint covariance
        // positive semi-definite).
        let d = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, COARSE_PRIOR_SCALE));
        fine.attitude_prior = Some(AttitudePrior {
            phi: d * coarse.phi_covariance * d,
            phi_accel: d * coarse.phi_accel_cross,
            accel_sigma: coarse.accel_bias_sigma,
        });
        if coarse.sigma_heading > COARSE_SIGMA_LINEAR {
            fine.passes = fine.passes.max(3);
            findings.push(Finding::new(
                "coarse_sigma_large",
                vec![
                    ("sigma_heading_rad", coarse.sigma_heading),
                    ("limit_rad", COARSE_SIGMA_LINEAR),
                    ("coarse_window_s", coarse.duration),
                    ("passes", fine.passes as f64),
                    // 1: the Gaussian sum searches the whole circle, and the coarse window's
                    // length no longer matters (the advice differs).
                    ("whole_circle", f64::from(u8::from(mode == Handover::Wide))),
                ],
            ));
        }
    }
    Ok((fine, findings, mode))
}

fn push_noise_diagnostics(d: &mut Diagnostics, ne: &crate::noise::NoiseEstimate) {
    d.push(("log_gyro_white_rad_per_sqrt_s", ne.gyro_white.value));
    d.push(("log_gyro_white_sigma_rad_per_sqrt_s", ne.gyro_white.sigma));
    d.push(("log_gyro_angle_noise_rad", ne.gyro_angle.value));
    d.push(("log_gyro_angle_noise_sigma_rad", ne.gyro_angle.sigma));
    d.push(("log_accel_white_m_per_s_per_sqrt_s", ne.accel_white.value));
    d.push(("log_accel_white_sigma_m_per_s_per_sqrt_s", ne.accel_white.sigma));
    // The accelerometers' bounded velocity noise (round-off, vibration): the zero-velocity
    // measurement's σ_v is its estimate + 3σ.
    d.push(("log_accel_velocity_noise_m_per_s", ne.accel_velocity.value));
    d.push(("log_accel_velocity_noise_sigma_m_per_s", ne.accel_velocity.sigma));
    // 0: the cluster line does not fit (a pulse train, a vibration), its slope is no ARW/VRW.
    d.push(("log_gyro_white_fits", f64::from(u8::from(ne.gyro_white_fits()))));
    d.push(("log_accel_white_fits", f64::from(u8::from(ne.accel_white_fits()))));
}

/// `tuning_mismatch` when the tuning's gyro (x/y) or accelerometer white noise disagrees with
/// the log's own beyond its σ and the factor [`crate::noise::MISMATCH_FACTOR`].
fn tuning_mismatch(ne: &crate::noise::NoiseEstimate, fine: &FineConfig) -> Option<Finding> {
    let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
    let gyro = rms(&fine.noise.gyro_white[..2]);
    let accel = rms(&fine.noise.accel_white);
    // The tuning's one-sample scatter as a density: white, plus the specified quantisation's
    // 20·q²/12 per sample over 6h (the second-difference variance, `noise` module notes).
    let q2 = fine.spec.gyro_quantization.powi(2) / 12.0;
    let gyro_scatter = (gyro * gyro + 20.0 * q2 / (6.0 * ne.sample_interval)).sqrt();
    let g = crate::noise::mismatch(&ne.gyro_scatter, gyro_scatter);
    let a = crate::noise::mismatch(&ne.accel_scatter, accel);
    (g || a).then(|| {
        Finding::new(
            "tuning_mismatch",
            vec![
                ("gyro_mismatch", f64::from(u8::from(g))),
                ("log_gyro_scatter_rad_per_sqrt_s", ne.gyro_scatter.value),
                ("tuning_gyro_scatter_rad_per_sqrt_s", gyro_scatter),
                ("log_gyro_white_rad_per_sqrt_s", ne.gyro_white.value),
                ("log_gyro_white_sigma_rad_per_sqrt_s", ne.gyro_white.sigma),
                ("tuning_gyro_white_rad_per_sqrt_s", gyro),
                ("accel_mismatch", f64::from(u8::from(a))),
                ("log_accel_scatter_m_per_s_per_sqrt_s", ne.accel_scatter.value),
                ("log_accel_white_m_per_s_per_sqrt_s", ne.accel_white.value),
                ("log_accel_white_sigma_m_per_s_per_sqrt_s", ne.accel_white.sigma),
                ("tuning_accel_white_m_per_s_per_sqrt_s", accel),
                // 0: the log's gyro noise is not white plus round-off (a pulse train, a
                // vibration), so its white estimate is no ARW to tune by.
                ("log_gyro_white_fits", f64::from(u8::from(ne.gyro_white_fits()))),
                ("log_gyro_misfit", ne.gyro_misfit.value),
                ("log_accel_white_fits", f64::from(u8::from(ne.accel_white_fits()))),
                ("log_accel_misfit", ne.accel_misfit.value),
            ],
        )
    })
}

/// Heading variance of the gyros' angle quantisation, rad² (docs/theory.md §6): round-off of the
/// accumulated angle, uniform with step Q, enters the heading like an angle noise fitted over
/// the log, (Q/√6)/(Ω cos L·T). Not a state: it is bounded and does not accumulate. The log's
/// own bounded angle noise σ_a counts as the step √12·σ_a when larger than the specified Q.
fn quantization_heading_variance(cfg: &AlignConfig, log: &ImuLog) -> f64 {
    let q = cfg.fine.spec.gyro_quantization.max(12f64.sqrt() * cfg.fine.log_angle_noise);
    let duration = log.t.last().map_or(0.0, |t| t - log.t_start);
    let omega_h = crate::earth::OMEGA_IE * cfg.site.lat.cos();
    if q <= 0.0 || duration <= 0.0 || omega_h <= 0.0 {
        return 0.0;
    }
    let s = q / 6f64.sqrt() / (omega_h * duration);
    s * s
}

fn collect_estimates(kf: &Kalman, c: &Corrections) -> Vec<Estimate> {
    let mut out = Vec::new();
    for &(b, i) in kf.layout.blocks() {
        // Considered blocks are not estimated: their σ is in every other σ, not a result.
        if kf.layout.is_considered(b) {
            continue;
        }
        let m = &c.gyro_misalignment;
        let value: Vec<f64> = match b {
            Block::GyroBias => c.gyro_bias.iter().copied().collect(),
            Block::AccelBias => c.accel_bias.iter().copied().collect(),
            Block::GyroScaleZ => vec![c.gyro_scale[2]],
            Block::GyroAsymmetryZ => vec![c.gyro_asymmetry[2]],
            Block::GyroAxisMisalignment => vec![m[1], m[3]],
            Block::GyroScaleXY => c.gyro_scale[..2].to_vec(),
            Block::GyroAsymmetryXY => c.gyro_asymmetry[..2].to_vec(),
            Block::GyroCrossMisalignment => vec![m[0], m[2], m[4], m[5]],
            Block::GyroDrift => c.drift_amplitude.0.to_vec(),
            Block::AccelDrift => c.drift_amplitude.1.to_vec(),
            Block::GyroMarkov => c.gyro_markov.iter().copied().collect(),
            Block::LeverArm => c.lever_arm.iter().copied().collect(),
            Block::SwayLeverArm => c.sway_lever.iter().copied().collect(),
            Block::Attitude
            | Block::Velocity
            | Block::HeadingClone
            | Block::AttitudeClone
            | Block::SwayMotion
            | Block::SwayYaw => continue,
        };
        let sigma = (0..b.size()).map(|j| kf.sigma(i + j)).collect();
        out.push(Estimate { name: b.name(), value, sigma });
    }
    out
}
