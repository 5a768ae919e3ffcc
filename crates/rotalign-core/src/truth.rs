//! Exact IMU increments for a still carrier while the IMU turns on its azimuth axis.
//!
//! For a carrier fixed on the Earth with attitude C_b^n and the IMU at C_p^b = Rz(θ(t)):
//!
//! * gyro: ω_ip^p = Rz(−θ)·C_n^b·ω_ie^n + [0, 0, θ̇]
//! * accel (triad at r, in p, from the axis point):
//!   f^p = Rz(−θ)·C_n^b·f^n + θ̈ ẑ×r + θ̇² ẑ×(ẑ×r) + 2 ω_ie^p × (θ̇ ẑ×r)
//!
//! Installation tilt (the IMU's z axis not along the rotation axis): C_p^b = Rz(θ)·C_t with a
//! fixed C_t = Rx(α_x)·Ry(α_y) ([`TruthConfig::with_axis_tilt`]). Write p' for the frame that
//! turns with the table (C_p'^b = Rz(θ)); p is p' rotated by the constant C_t, so
//! ω_ip^p = C_tᵀ·ω_ip'^p' and f^p = C_tᵀ·f^p' at every instant, and the increments are the
//! untilted ones rotated by C_tᵀ (the triad at r in p sits at C_t·r in p'). Exact as before;
//! the IMU's up axis cones about the rotation axis as θ turns.
//!
//! and the samples are Δθ = ∫ω dt, Δv = ∫f dt over (t_{k−1}, t_k]. Every integral is a closed
//! form (∫θ̇ cos θ = Δ sin θ, ∫θ̇² for linear θ̇, ∫cos θ at constant rate via sinc) except
//! ∫cos θ, ∫sin θ under acceleration, done by fine Gauss–Legendre — exact to round-off, not to
//! the sample rate. Neglected, and documented: gravity and transport rate at the few-cm offset of
//! a lever arm (< 1e-7 m/s²).
//!
//! API: [`Carrier`], [`TruthConfig`], [`ImuLog`] (the one sample layout of rotalign),
//! [`TruthStream`] (streaming, memory-free), [`generate`] (collects a log),
//! [`true_attitude_pn`], [`true_velocity_n`] (untilted), [`imu_attitude_pn`],
//! [`imu_velocity_n`] (the configured installation, tilt included).

use crate::attitude::{rx, ry, rz};
use crate::earth::Site;
use crate::error::{positive, CoreError, CoreResult};
use crate::scheme::Scheme;
use nalgebra::{Matrix3, Vector3};

/// A still carrier: where it stands and how it sits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Carrier {
    /// Site (latitude, height).
    pub site: Site,
    /// Carrier attitude C_b^n (b = right-front-up, n = ENU).
    pub c_bn: Matrix3<f64>,
}

/// Largest installation tilt accepted, rad (1°): beyond it the IMU is not on a single-axis table.
const MAX_AXIS_TILT: f64 = std::f64::consts::PI / 180.0;

/// How to sample the truth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TruthConfig {
    /// Output rate, Hz.
    pub rate_hz: f64,
    /// Length of the log, s.
    pub duration: f64,
    /// Accelerometer triad position from the rotation axis point, in p, m.
    pub lever_arm: Vector3<f64>,
    /// Installation tilt of the IMU on the table (α_x, α_y), rad: C_p^b = Rz(θ)·Rx(α_x)·Ry(α_y).
    pub axis_tilt: [f64; 2],
}

impl TruthConfig {
    /// Validated configuration: 1 Hz ≤ rate ≤ 10 kHz, duration > 0 and at least two samples.
    pub fn new(rate_hz: f64, duration: f64, lever_arm: Vector3<f64>) -> CoreResult<Self> {
        let rate_hz = positive("imu rate", rate_hz)?;
        if !(1.0..=10_000.0).contains(&rate_hz) {
            return Err(CoreError::invalid("imu rate", "a rate between 1 and 10000 Hz"));
        }
        let duration = positive("duration", duration)?;
        if duration * rate_hz < 2.0 {
            return Err(CoreError::invalid("duration", "at least two samples (duration x rate >= 2)"));
        }
        if !lever_arm.iter().all(|x| x.is_finite() && x.abs() <= 10.0) {
            return Err(CoreError::invalid("lever arm", "finite components within +-10 m"));
        }
        Ok(Self { rate_hz, duration, lever_arm, axis_tilt: [0.0; 2] })
    }
    /// The same configuration with the IMU tilted on the table by α_x about x, then α_y about y
    /// (rad; |α| ≤ 1° — a mounting error, not a second axis).
    pub fn with_axis_tilt(mut self, alpha_x: f64, alpha_y: f64) -> CoreResult<Self> {
        for (name, a) in [("axis tilt x", alpha_x), ("axis tilt y", alpha_y)] {
            if !(a.is_finite() && a.abs() <= MAX_AXIS_TILT) {
                return Err(CoreError::invalid(name, "a finite angle within +-1 deg (3600 arcsec)"));
            }
        }
        self.axis_tilt = [alpha_x, alpha_y];
        Ok(self)
    }
    /// C_t = Rx(α_x)·Ry(α_y): the IMU frame in the frame that turns with the table.
    pub fn c_tilt(&self) -> Matrix3<f64> {
        rx(self.axis_tilt[0]) * ry(self.axis_tilt[1])
    }
    /// Number of samples: ⌊duration·rate⌉.
    pub fn samples(&self) -> usize {
        (self.duration * self.rate_hz).round() as usize
    }
    /// Sample interval, s.
    pub fn dt(&self) -> f64 {
        1.0 / self.rate_hz
    }
}

/// IMU samples: increments over (t_{k−1}, t_k] in the IMU frame p (right-front-up), SI.
/// `theta` is the encoder angle at t_k (rad), when known.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ImuLog {
    /// Sample end times, s.
    pub t: Vec<f64>,
    /// Angle increments Δθ, rad.
    pub dtheta: Vec<[f64; 3]>,
    /// Velocity increments Δv, m/s.
    pub dv: Vec<[f64; 3]>,
    /// Encoder angle θ at t, rad.
    pub theta: Option<Vec<f64>>,
    /// Start time of the first interval, s (`t[0] − Δt` for regular logs).
    pub t_start: f64,
}

impl ImuLog {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }
    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
    /// Interval of sample k, s.
    pub fn dt(&self, k: usize) -> f64 {
        self.t[k] - if k == 0 { self.t_start } else { self.t[k - 1] }
    }
}

/// One sample of truth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TruthSample {
    /// End time, s.
    pub t: f64,
    /// Δθ, rad.
    pub dtheta: Vector3<f64>,
    /// Δv, m/s.
    pub dv: Vector3<f64>,
    /// θ(t), rad.
    pub theta: f64,
}

/// Streams exact samples one at a time (no storage).
pub struct TruthStream<'a> {
    scheme: &'a Scheme,
    w_b: Vector3<f64>,
    f_b: Vector3<f64>,
    lever: Vector3<f64>,
    /// C_tᵀ when the IMU is tilted on the table (None: untouched increments, bit for bit).
    c_tilt_t: Option<Matrix3<f64>>,
    dt: f64,
    k: usize,
    n: usize,
    t_prev: f64,
    theta_prev: f64,
    rate_prev: f64,
    /// Index of the schedule piece in force at t_prev (sequential cursor).
    piece: usize,
    sinc_cache: (f64, f64),
}

impl<'a> TruthStream<'a> {
    /// Start a stream at t = 0.
    pub fn new(scheme: &'a Scheme, carrier: &Carrier, cfg: &TruthConfig) -> Self {
        let c_nb = carrier.c_bn.transpose();
        let tilted = cfg.axis_tilt != [0.0; 2];
        let c_t = cfg.c_tilt();
        Self {
            scheme,
            w_b: c_nb * carrier.site.omega_ie_n(),
            f_b: c_nb * carrier.site.specific_force_n(),
            // The increments are computed in p' (turning with the table), where the triad is at C_t·r.
            lever: if tilted { c_t * cfg.lever_arm } else { cfg.lever_arm },
            c_tilt_t: tilted.then(|| c_t.transpose()),
            dt: cfg.dt(),
            k: 0,
            n: cfg.samples(),
            t_prev: 0.0,
            theta_prev: scheme.theta(0.0),
            rate_prev: scheme.rate(0.0),
            piece: 0,
            sinc_cache: (f64::NAN, 1.0),
        }
    }

    /// Samples in the stream.
    pub fn len(&self) -> usize {
        self.n
    }

    /// True for an empty stream.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }
}

impl Iterator for TruthStream<'_> {
    type Item = TruthSample;

    fn next(&mut self) -> Option<TruthSample> {
        if self.k >= self.n {
            return None;
        }
        self.k += 1;
        // k·dt rather than accumulated sums: no drift of the time base over long logs.
        let (ta, tb) = (self.t_prev, self.k as f64 * self.dt);
        let (mut c, mut s, mut rate_sq) = (0.0, 0.0, 0.0);
        // Walk the pieces from the cursor: each sample overlaps one piece, or a few at corners.
        let schedule = &self.scheme.azimuth;
        let last = loop {
            let p = schedule.nth_piece(self.piece);
            if p.t_end() <= ta {
                self.piece += 1;
                continue;
            }
            let (a, b) = (ta.max(p.t0), tb.min(p.t_end()));
            if b > a {
                let (ci, si) = p.trig_integrals_cached(a, b, &mut self.sinc_cache);
                c += ci;
                s += si;
                let (ra, rb) = (p.rate(a), p.rate(b));
                rate_sq += (b - a) * (ra * ra + ra * rb + rb * rb) / 3.0;
            }
            if p.t_end() >= tb {
                break p;
            }
            self.piece += 1;
        };
        let theta_b = last.theta(tb);
        let rate_b = last.rate(tb);
        let h = tb - ta;
        let (w, f) = (self.w_b, self.f_b);
        let d_table = theta_b - self.theta_prev;
        let dtheta = Vector3::new(w.x * c + w.y * s, -w.x * s + w.y * c, w.z * h + d_table);
        let mut dv = Vector3::new(f.x * c + f.y * s, -f.x * s + f.y * c, f.z * h);
        let r = self.lever;
        if r != Vector3::zeros() {
            let z_x_r = Vector3::new(-r.y, r.x, 0.0);
            let z_z_r = Vector3::new(-r.x, -r.y, 0.0);
            let (sa, ca) = self.theta_prev.sin_cos();
            let (sb, cb) = theta_b.sin_cos();
            let (d_sin, d_cos) = (sb - sa, cb - ca);
            // ∫θ̇ ω_ie^p dt with ∫θ̇ cos θ = Δ sin θ, ∫θ̇ sin θ = −Δ cos θ.
            let w_int = Vector3::new(w.x * d_sin - w.y * d_cos, w.x * d_cos + w.y * d_sin, w.z * d_table);
            dv += (rate_b - self.rate_prev) * z_x_r + rate_sq * z_z_r + 2.0 * w_int.cross(&z_x_r);
        }
        self.t_prev = tb;
        self.theta_prev = theta_b;
        self.rate_prev = rate_b;
        let (dtheta, dv) = match &self.c_tilt_t {
            Some(c) => (c * dtheta, c * dv),
            None => (dtheta, dv),
        };
        Some(TruthSample { t: tb, dtheta, dv, theta: theta_b })
    }
}

/// Collect the whole truth log.
pub fn generate(scheme: &Scheme, carrier: &Carrier, cfg: &TruthConfig) -> ImuLog {
    let stream = TruthStream::new(scheme, carrier, cfg);
    let n = stream.len();
    collect_log(n, stream)
}

/// A log of `n` truth samples (the encoder angle kept), as the truth streams yield them.
pub(crate) fn collect_log(n: usize, samples: impl Iterator<Item = TruthSample>) -> ImuLog {
    let mut log = ImuLog {
        t: Vec::with_capacity(n),
        dtheta: Vec::with_capacity(n),
        dv: Vec::with_capacity(n),
        theta: Some(Vec::with_capacity(n)),
        t_start: 0.0,
    };
    let theta = log.theta.as_mut().expect("allocated above");
    for s in samples {
        log.t.push(s.t);
        log.dtheta.push(s.dtheta.into());
        log.dv.push(s.dv.into());
        theta.push(s.theta);
    }
    log
}

/// True IMU attitude C_p^n(t) = C_b^n·Rz(θ(t)) of an IMU mounted without tilt.
pub fn true_attitude_pn(scheme: &Scheme, carrier: &Carrier, t: f64) -> Matrix3<f64> {
    carrier.c_bn * rz(scheme.theta(t))
}

/// True IMU attitude of the configured installation: C_p^n(t) = C_b^n·Rz(θ(t))·C_t.
pub fn imu_attitude_pn(scheme: &Scheme, carrier: &Carrier, cfg: &TruthConfig, t: f64) -> Matrix3<f64> {
    true_attitude_pn(scheme, carrier, t) * cfg.c_tilt()
}

/// True n-frame velocity of the triad of the configured installation:
/// C_b^n·Rz(θ)·(θ̇ ẑ × C_t·r), m/s (the point circles the rotation axis).
pub fn imu_velocity_n(scheme: &Scheme, carrier: &Carrier, cfg: &TruthConfig, t: f64) -> Vector3<f64> {
    true_velocity_n(scheme, carrier, &(cfg.c_tilt() * cfg.lever_arm), t)
}

/// True n-frame velocity of the accelerometer triad: C_p^n (θ̇ ẑ × r), m/s.
pub fn true_velocity_n(scheme: &Scheme, carrier: &Carrier, lever_arm: &Vector3<f64>, t: f64) -> Vector3<f64> {
    let z_x_r = Vector3::new(-lever_arm.y, lever_arm.x, 0.0);
    true_attitude_pn(scheme, carrier, t) * (scheme.rate(t) * z_x_r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::attitude::dcm_from_heading_pitch_roll;
    use crate::scheme::{SchemeKind, SchemeParams};

    fn carrier(lat_deg: f64) -> Carrier {
        Carrier {
            site: Site::new(lat_deg.to_radians(), 50.0).unwrap(),
            c_bn: dcm_from_heading_pitch_roll(0.7, 0.01, -0.02),
        }
    }

    /// Brute-force reference: midpoint rule with many substeps on the closed-form rates.
    fn brute(scheme: &Scheme, car: &Carrier, r: Vector3<f64>, ta: f64, tb: f64) -> (Vector3<f64>, Vector3<f64>) {
        let n = 20_000;
        let h = (tb - ta) / n as f64;
        let c_nb = car.c_bn.transpose();
        let (w_b, f_b) = (c_nb * car.site.omega_ie_n(), c_nb * car.site.specific_force_n());
        let (mut dth, mut dv) = (Vector3::zeros(), Vector3::zeros());
        for i in 0..n {
            let t = ta + (i as f64 + 0.5) * h;
            let c_bp = rz(scheme.theta(t)).transpose();
            let rate = scheme.rate(t);
            let w_p = c_bp * w_b + Vector3::new(0.0, 0.0, rate);
            let z = Vector3::z();
            let f_p = c_bp * f_b
                + scheme.accel(t) * z.cross(&r)
                + rate * rate * z.cross(&z.cross(&r))
                + 2.0 * (c_bp * w_b).cross(&(rate * z.cross(&r)));
            dth += w_p * h;
            dv += f_p * h;
        }
        (dth, dv)
    }

    #[test]
    fn increments_match_brute_force_inside_accelerations_and_cruise() {
        let scheme = Scheme::builtin(SchemeKind::Improved, &SchemeParams::paper()).unwrap();
        let car = carrier(39.9);
        for r in [Vector3::zeros(), Vector3::new(0.05, -0.02, 0.01)] {
            let cfg = TruthConfig::new(10.0, 12.0, r).unwrap();
            for (k, s) in TruthStream::new(&scheme, &car, &cfg).enumerate() {
                let (dth, dv) = brute(&scheme, &car, r, k as f64 * 0.1, s.t);
                // Without a lever arm the integrands are C¹ and the 20000-step midpoint rule is
                // good to ~1e-13 relative. With one, θ̈ jumps by α at move corners inside a step:
                // a midpoint grid of h = 5 µs then errs by up to |r|·α·h/2 ≈ 1.4e-7 m/s.
                // The reference's own error at a corner is α·h²/8 ≈ 3e-12 rad in Δθ_z.
                let dv_tol = if r == Vector3::zeros() { 1e-12 } else { 3e-7 };
                assert!((dth - s.dtheta).norm() < 1e-11, "k={k}: {}", (dth - s.dtheta).norm());
                assert!((dv - s.dv).norm() < dv_tol, "k={k}: {}", (dv - s.dv).norm());
            }
        }
    }
}
