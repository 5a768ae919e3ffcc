//! A moored ship's motion and the exact IMU increments on it (the IMU still turns on its axis).
//!
//! Carrier motion: PSINS Euler angles C_b^n(t) = Rz(y₀ + y(t))·Rx(p₀ + p(t))·Ry(r₀ + r(t)) about
//! the mean attitude, and the motion centre displaced by d^n(t) = Rz(y₀)·\[sway, surge, heave\](t)
//! (sway along the ship's right, surge along its bow, heave up, in the mean heading's frame).
//! Each of the six is a sum of sinusoids a·sin(2πt/T + φ) ([`Harmonic`]); a slow swing at anchor
//! is a yaw harmonic with a long period.
//!
//! The IMU (its rotation-axis point at l from the motion centre, in b) turns on its axis:
//! C_p^n(t) = C_b^n(t)·Rz(θ(t))·C_t, and the accelerometer triad sits at r (in p) from the axis
//! point. Its position is ρ(t) = d(t) + C_b^n(t)·l + C_p^n(t)·r, so with the exact first and
//! second derivatives of every factor (for an elementary rotation R(φ) about axis k:
//! Ṙ = φ̇[k×]R, R̈ = (φ̈[k×] + φ̇²[k×]²)R):
//!
//! * gyro: ω_ip^p = C_n^p·ω_ie^n + ω_np^p with [ω_np^p×] = C_n^p·Ċ_p^n
//! * accel: f^p = C_n^p·(ρ̈ + 2ω_ie^n × ρ̇ + γẑ)
//!
//! and the samples are Δθ = ∫ω dt, Δv = ∫f dt by five-point Gauss–Legendre on each schedule
//! piece, on panels over which θ and every sway phase change by at most 0.05 rad (round-off,
//! [`crate::quadrature`]). With no motion this is the still model of [`crate::truth`] (tested).
//! The n frame is the local level at the mooring's mean position. Neglected, and documented:
//! the transport rate of the ≤ 1 m displacement (below 1e-7 rad/s, oscillating) and the change
//! of gravity with heave (3e-6 s⁻² × 1 m ≈ 0.3 µg) — both below every sensor's noise.
//!
//! API: [`Harmonic`], [`SeaState`], [`SwayStream`], [`generate_at_sea`], [`Kinematics`],
//! [`kinematics`].

use crate::attitude::{euler_from_dcm, rx, ry, rz, skew};
use crate::error::{CoreError, CoreResult};
use crate::quadrature::{gauss_legendre, MAX_PANEL_PHASE};
use crate::scheme::Scheme;
use crate::truth::{collect_log, Carrier, ImuLog, TruthConfig, TruthSample};
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::TAU;

/// One sinusoid a·sin(2πt/T + φ): amplitude (rad or m), period T (s), phase φ (rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Harmonic {
    /// Amplitude, rad (angles) or m (displacements).
    pub amplitude: f64,
    /// Period, s.
    pub period: f64,
    /// Phase at t = 0, rad.
    pub phase: f64,
}

impl Harmonic {
    /// (x, ẋ, ẍ) at t.
    fn eval(&self, t: f64) -> [f64; 3] {
        let w = TAU / self.period;
        let (s, c) = (w * t + self.phase).sin_cos();
        let a = self.amplitude;
        [a * s, a * w * c, -a * w * w * s]
    }
}

/// Sum of harmonics and its two derivatives at t.
fn sum_at(h: &[Harmonic], t: f64) -> [f64; 3] {
    h.iter().fold([0.0; 3], |acc, x| {
        let v = x.eval(t);
        [acc[0] + v[0], acc[1] + v[1], acc[2] + v[2]]
    })
}

/// Largest angular sway accepted per harmonic, rad (30°: a moored ship, not a capsize).
const MAX_ANGLE: f64 = std::f64::consts::PI / 6.0;
/// Largest displacement per harmonic, m.
const MAX_DISPLACEMENT: f64 = 20.0;
/// Shortest period accepted, s (ship motion, not vibration: the quadrature resolves any period,
/// but below 1 s it is a vibration model, not sway).
const MIN_PERIOD: f64 = 1.0;
/// Largest distance of the IMU from the motion centre, m.
const MAX_LEVER: f64 = 200.0;

/// The carrier's sway: three angles and three displacements, each a sum of harmonics, and the
/// IMU's rotation-axis point from the ship's centre of rotation.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SeaState {
    /// Pitch sway (about the ship's right axis), rad.
    pub pitch: Vec<Harmonic>,
    /// Roll sway (about the bow axis), rad.
    pub roll: Vec<Harmonic>,
    /// Yaw sway (counter-clockwise seen from above, heading = −yaw), rad.
    pub yaw: Vec<Harmonic>,
    /// Surge (along the mean bow direction), m.
    pub surge: Vec<Harmonic>,
    /// Sway (along the mean right direction), m.
    pub sway: Vec<Harmonic>,
    /// Heave (up), m.
    pub heave: Vec<Harmonic>,
    /// The IMU's rotation-axis point from the motion centre, in b (right-front-up), m.
    pub lever_arm: Vector3<f64>,
}

impl SeaState {
    /// Check every harmonic and the lever arm, naming the offender (`roll[1].period`).
    pub fn validate(&self) -> CoreResult<()> {
        let groups: [(&str, &[Harmonic], f64); 6] = [
            ("pitch", &self.pitch, MAX_ANGLE),
            ("roll", &self.roll, MAX_ANGLE),
            ("yaw", &self.yaw, MAX_ANGLE),
            ("surge", &self.surge, MAX_DISPLACEMENT),
            ("sway", &self.sway, MAX_DISPLACEMENT),
            ("heave", &self.heave, MAX_DISPLACEMENT),
        ];
        for (name, hs, max_amp) in groups {
            for (i, h) in hs.iter().enumerate() {
                if !(h.amplitude.is_finite() && (0.0..=max_amp).contains(&h.amplitude)) {
                    let what =
                        if max_amp == MAX_ANGLE { "an amplitude in [0, 30] deg" } else { "an amplitude in [0, 20] m" };
                    return Err(CoreError::invalid(format!("sea {name}[{i}].amplitude"), what));
                }
                if !(h.period.is_finite() && h.period >= MIN_PERIOD) {
                    return Err(CoreError::invalid(format!("sea {name}[{i}].period"), "a period >= 1 s"));
                }
                if !h.phase.is_finite() {
                    return Err(CoreError::invalid(format!("sea {name}[{i}].phase"), "a finite phase"));
                }
            }
        }
        if !self.lever_arm.iter().all(|x| x.is_finite() && x.abs() <= MAX_LEVER) {
            return Err(CoreError::invalid("lever arm to the motion centre", "finite components within +-200 m"));
        }
        Ok(())
    }

    /// True when nothing moves (every amplitude zero).
    pub fn is_still(&self) -> bool {
        self.groups().iter().all(|g| g.iter().all(|h| h.amplitude == 0.0))
    }

    fn groups(&self) -> [&[Harmonic]; 6] {
        [&self.pitch, &self.roll, &self.yaw, &self.surge, &self.sway, &self.heave]
    }

    /// Shortest period with a non-zero amplitude, s (∞ when still): the quadrature's time scale.
    pub fn shortest_period(&self) -> f64 {
        self.groups()
            .iter()
            .flat_map(|g| g.iter())
            .filter(|h| h.amplitude != 0.0)
            .map(|h| h.period)
            .fold(f64::INFINITY, f64::min)
    }
}

/// A DCM with its first and second time derivatives.
#[derive(Clone, Copy, Debug)]
struct Dcm2 {
    m: Matrix3<f64>,
    d: Matrix3<f64>,
    dd: Matrix3<f64>,
}

impl Dcm2 {
    /// Elementary rotation R(φ) about `axis` with φ, φ̇, φ̈.
    fn elementary(r: fn(f64) -> Matrix3<f64>, axis: Vector3<f64>, [x, xd, xdd]: [f64; 3]) -> Self {
        let m = r(x);
        let k = skew(&axis);
        let km = k * m;
        Self { m, d: xd * km, dd: xdd * km + xd * xd * (k * km) }
    }

    fn constant(m: Matrix3<f64>) -> Self {
        Self { m, d: Matrix3::zeros(), dd: Matrix3::zeros() }
    }

    /// Product rule: (AB)˙ = ȦB + AḂ, (AB)¨ = ÄB + 2ȦḂ + AB̈.
    fn mul(&self, o: &Self) -> Self {
        Self { m: self.m * o.m, d: self.d * o.m + self.m * o.d, dd: self.dd * o.m + 2.0 * self.d * o.d + self.m * o.dd }
    }
}

/// The instantaneous state of the carrier and the IMU.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinematics {
    /// Carrier attitude C_b^n.
    pub c_bn: Matrix3<f64>,
    /// IMU attitude C_p^n (tilt included).
    pub c_pn: Matrix3<f64>,
    /// Velocity of the accelerometer triad in n, m/s.
    pub v_n: Vector3<f64>,
    /// Acceleration of the triad relative to the Earth, in n, m/s².
    pub a_n: Vector3<f64>,
    /// Angular rate of p relative to n, in p, rad/s.
    pub w_np_p: Vector3<f64>,
    /// Position of the triad in n relative to the axis point of the still ship,
    /// d + (C_b^n − C̄_b^n)·l + C_p^n·r, m.
    pub r_n: Vector3<f64>,
}

/// Mean attitude, displacement frame and geometry of one log, fixed over its samples.
#[derive(Clone, Copy, Debug)]
struct Frame {
    euler0: (f64, f64, f64),
    c_mean_heading: Matrix3<f64>,
    c_t: Matrix3<f64>,
    triad: Vector3<f64>,
}

impl Frame {
    fn new(carrier: &Carrier, cfg: &TruthConfig) -> Self {
        let euler0 = euler_from_dcm(&carrier.c_bn);
        Self { euler0, c_mean_heading: rz(euler0.2), c_t: cfg.c_tilt(), triad: cfg.lever_arm }
    }
}

fn kinematics_at(sea: &SeaState, f: &Frame, t: f64, th: [f64; 3]) -> Kinematics {
    let (p0, r0, y0) = f.euler0;
    let add = |x0: f64, v: [f64; 3]| [x0 + v[0], v[1], v[2]];
    let c_bn = Dcm2::elementary(rz, Vector3::z(), add(y0, sum_at(&sea.yaw, t)))
        .mul(&Dcm2::elementary(rx, Vector3::x(), add(p0, sum_at(&sea.pitch, t))))
        .mul(&Dcm2::elementary(ry, Vector3::y(), add(r0, sum_at(&sea.roll, t))));
    let c_pn = c_bn.mul(&Dcm2::elementary(rz, Vector3::z(), th)).mul(&Dcm2::constant(f.c_t));
    let (sw, su, he) = (sum_at(&sea.sway, t), sum_at(&sea.surge, t), sum_at(&sea.heave, t));
    let lin = |i: usize| f.c_mean_heading * Vector3::new(sw[i], su[i], he[i]);
    let (l, r) = (sea.lever_arm, f.triad);
    let w = c_pn.m.transpose() * c_pn.d;
    Kinematics {
        c_bn: c_bn.m,
        c_pn: c_pn.m,
        v_n: lin(1) + c_bn.d * l + c_pn.d * r,
        a_n: lin(2) + c_bn.dd * l + c_pn.dd * r,
        // vee of the skew-symmetric C_n^p·Ċ_p^n (averaged halves: exact skew to round-off).
        w_np_p: 0.5 * Vector3::new(w[(2, 1)] - w[(1, 2)], w[(0, 2)] - w[(2, 0)], w[(1, 0)] - w[(0, 1)]),
        r_n: lin(0) + (c_bn.m - carrier_mean(f)) * l + c_pn.m * r,
    }
}

/// The still carrier's C_b^n (the displacement reference of the lever arm).
fn carrier_mean(f: &Frame) -> Matrix3<f64> {
    let (p0, r0, y0) = f.euler0;
    rz(y0) * rx(p0) * ry(r0)
}

/// The state of the carrier and the IMU at t (the truth a navigator starts from).
pub fn kinematics(scheme: &Scheme, carrier: &Carrier, cfg: &TruthConfig, sea: &SeaState, t: f64) -> Kinematics {
    let p = scheme.azimuth.piece_at(t);
    kinematics_at(sea, &Frame::new(carrier, cfg), t, [p.theta(t), p.rate(t), p.accel])
}

/// Streams exact samples on a swaying carrier one at a time (no storage).
pub struct SwayStream<'a> {
    scheme: &'a Scheme,
    sea: &'a SeaState,
    frame: Frame,
    w_ie: Vector3<f64>,
    gamma: f64,
    dt: f64,
    /// Time per quadrature panel that resolves the fastest sway (∞ when still).
    panel_time: f64,
    k: usize,
    n: usize,
}

impl<'a> SwayStream<'a> {
    /// Start a stream at t = 0 (the sea state is validated first).
    pub fn new(scheme: &'a Scheme, carrier: &Carrier, cfg: &TruthConfig, sea: &'a SeaState) -> CoreResult<Self> {
        sea.validate()?;
        Ok(Self {
            scheme,
            sea,
            frame: Frame::new(carrier, cfg),
            w_ie: carrier.site.omega_ie_n(),
            gamma: carrier.site.gravity(),
            dt: cfg.dt(),
            panel_time: MAX_PANEL_PHASE * sea.shortest_period() / TAU,
            k: 0,
            n: cfg.samples(),
        })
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

impl Iterator for SwayStream<'_> {
    type Item = TruthSample;

    fn next(&mut self) -> Option<TruthSample> {
        if self.k >= self.n {
            return None;
        }
        let ta = self.k as f64 * self.dt;
        self.k += 1;
        let tb = self.k as f64 * self.dt;
        let mut sum = [0.0; 6];
        let up = Vector3::new(0.0, 0.0, self.gamma);
        self.scheme.pieces_in(ta, tb, |p, a, b| {
            let by_time = ((b - a) / self.panel_time).ceil();
            let panels = if by_time.is_finite() { p.panels(a, b).max(by_time as usize) } else { p.panels(a, b) };
            let v = gauss_legendre(a, b, panels, |t| {
                let k = kinematics_at(self.sea, &self.frame, t, [p.theta(t), p.rate(t), p.accel]);
                let c_np = k.c_pn.transpose();
                let w = c_np * self.w_ie + k.w_np_p;
                let f = c_np * (k.a_n + 2.0 * self.w_ie.cross(&k.v_n) + up);
                [w.x, w.y, w.z, f.x, f.y, f.z]
            });
            for (s, x) in sum.iter_mut().zip(v) {
                *s += x;
            }
        });
        Some(TruthSample {
            t: tb,
            dtheta: Vector3::new(sum[0], sum[1], sum[2]),
            dv: Vector3::new(sum[3], sum[4], sum[5]),
            theta: self.scheme.theta(tb),
        })
    }
}

/// Collect the whole truth log on a swaying carrier.
pub fn generate_at_sea(scheme: &Scheme, carrier: &Carrier, cfg: &TruthConfig, sea: &SeaState) -> CoreResult<ImuLog> {
    let stream = SwayStream::new(scheme, carrier, cfg, sea)?;
    let n = stream.len();
    Ok(collect_log(n, stream))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::attitude::{dcm_from_heading_pitch_roll, phi_from_dcms};
    use crate::earth::Site;
    use crate::scheme::{SchemeKind, SchemeParams};
    use crate::strapdown::{Compensation, Strapdown};
    use crate::truth::generate;

    fn carrier() -> Carrier {
        Carrier {
            site: Site::new(39.9f64.to_radians(), 50.0).unwrap(),
            c_bn: dcm_from_heading_pitch_roll(0.7, 0.01, -0.02),
        }
    }

    fn h(amp: f64, period: f64, phase: f64) -> Harmonic {
        Harmonic { amplitude: amp, period, phase }
    }

    /// The moderate sea with surge and sway added, the IMU 0.5/2/3 m from the centre.
    fn moderate() -> SeaState {
        let d = 1f64.to_radians();
        SeaState {
            pitch: vec![h(2.0 * d, 7.0, 0.3)],
            roll: vec![h(4.0 * d, 10.0, 1.1), h(0.5 * d, 13.0, 2.0)],
            yaw: vec![h(1.0 * d, 20.0, -0.4)],
            surge: vec![h(0.2, 25.0, 0.7)],
            sway: vec![h(0.2, 18.0, 2.5)],
            heave: vec![h(0.5, 6.0, 0.0)],
            lever_arm: Vector3::new(0.5, 2.0, 3.0),
        }
    }

    #[test]
    fn still_sea_reproduces_the_closed_form_still_truth() {
        let scheme = Scheme::builtin(SchemeKind::Improved, &SchemeParams::paper()).unwrap();
        let car = carrier();
        let cfg =
            TruthConfig::new(10.0, 30.0, Vector3::new(0.05, -0.02, 0.01)).unwrap().with_axis_tilt(2e-4, -3e-4).unwrap();
        let still = SeaState::default();
        let a = generate(&scheme, &car, &cfg);
        let b = generate_at_sea(&scheme, &car, &cfg, &still).unwrap();
        // Two exact evaluations of the same integrals (closed forms against quadrature): they
        // agree to round-off of increments of order g·dt ≈ 1 m/s and Ω·dt + θ̇·dt ≈ 0.03 rad.
        for k in 0..a.len() {
            for i in 0..3 {
                assert!((a.dtheta[k][i] - b.dtheta[k][i]).abs() < 1e-14, "k={k}");
                assert!((a.dv[k][i] - b.dv[k][i]).abs() < 1e-12, "k={k}");
            }
        }
    }

    /// Independent reference for one sample: the midpoint rule on rates from central finite
    /// differences of the attitude and position (no analytic derivative is shared).
    fn finite_difference(
        scheme: &Scheme,
        car: &Carrier,
        cfg: &TruthConfig,
        sea: &SeaState,
        ta: f64,
        tb: f64,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let n = 2000;
        let step = (tb - ta) / n as f64;
        // Rotation over ±1e-5 s (round-off 1e-16/4e-5 rad/s); position over ±1e-3 s, where the
        // second difference's round-off is 1e-16·|ρ|/e² ≈ 3e-10 m/s² and its truncation
        // e²/12·(4th derivative) ≈ 1e-8 m/s² (sway at 6 s periods, 3 m arm).
        let (e, e_pos) = (1e-5, 1e-3);
        let att = |t: f64| kinematics(scheme, car, cfg, sea, t).c_pn;
        let pos = |t: f64| kinematics(scheme, car, cfg, sea, t).r_n;
        let (w_ie, g) = (car.site.omega_ie_n(), car.site.gravity());
        let (mut dth, mut dv) = (Vector3::zeros(), Vector3::zeros());
        for i in 0..n {
            let t = ta + (i as f64 + 0.5) * step;
            // ω_np^p: vee of the skew part of C(t−e)ᵀC(t+e) over 4e (sin φ ≈ φ to 1e-10).
            let rel = att(t - e).transpose() * att(t + e);
            let vee = Vector3::new(rel[(2, 1)] - rel[(1, 2)], rel[(0, 2)] - rel[(2, 0)], rel[(1, 0)] - rel[(0, 1)]);
            let w_np = vee / (4.0 * e);
            let (rm, r0, rp) = (pos(t - e_pos), pos(t), pos(t + e_pos));
            let v = (rp - rm) / (2.0 * e_pos);
            let a = (rp - 2.0 * r0 + rm) / (e_pos * e_pos);
            let c_np = att(t).transpose();
            dth += (c_np * w_ie + w_np) * step;
            dv += c_np * (a + 2.0 * w_ie.cross(&v) + Vector3::new(0.0, 0.0, g)) * step;
        }
        (dth, dv)
    }

    #[test]
    fn increments_match_finite_differences_of_the_motion() {
        let scheme = Scheme::builtin(SchemeKind::Improved, &SchemeParams::paper()).unwrap();
        let car = carrier();
        // The triad at the axis point: its own lever arm jumps with θ̈ at move corners, which
        // finite differences cannot follow (it is tested against closed forms in truth.rs and
        // through the still-sea identity above); the 0.5/2/3 m arm to the motion centre is here.
        let cfg = TruthConfig::new(10.0, 30.0, Vector3::zeros()).unwrap().with_axis_tilt(2e-4, 0.0).unwrap();
        let sea = moderate();
        let samples: Vec<_> = SwayStream::new(&scheme, &car, &cfg, &sea).unwrap().collect();
        // A move's corners (0.315 s, inside sample 3), cruise, a dwell and later corners.
        for k in [3usize, 10, 57, 103, 140, 299] {
            let s = samples[k];
            let (dth, dv) = finite_difference(&scheme, &car, &cfg, &sea, k as f64 * 0.1, s.t);
            // Reference errors over one 0.1 s sample: the midpoint rule on a step containing a
            // corner (θ̈ jumps by α ≈ 1 rad/s²) errs by α·step²/8 ≈ 3e-10 rad, the rotation
            // difference across it by ~α·e² ≈ 1e-10 rad; Δv: 1e-8 m/s² · 0.1 s plus the tilted
            // gravity's share of the corner error (0.7 m/s² · 3e-10). Bounds: 1e-9 rad, 1e-8 m/s.
            assert!((dth - s.dtheta).norm() < 1e-9, "k={k}: dtheta {}", (dth - s.dtheta).norm());
            assert!((dv - s.dv).norm() < 1e-8, "k={k}: dv {}", (dv - s.dv).norm());
        }
    }

    #[test]
    fn strapdown_navigation_of_ideal_increments_follows_the_truth_for_480_s() {
        let scheme = Scheme::builtin(SchemeKind::Improved, &SchemeParams::paper()).unwrap();
        let car = carrier();
        let cfg = TruthConfig::new(100.0, 480.0, Vector3::zeros()).unwrap();
        let sea = moderate();
        let log = generate_at_sea(&scheme, &car, &cfg, &sea).unwrap();
        let k0 = kinematics(&scheme, &car, &cfg, &sea, 0.0);
        // One-plus-previous coning/sculling (what `Auto` picks at 100 Hz). The turntable
        // algorithm assumes a slow cross-axis rate and is not for sway: it errs by 1.9 mm/s and
        // 0.1″ over this log (measured), so it is not the reference here.
        let mut nav = Strapdown::new(&k0.c_pn, k0.v_n, &car.site, Compensation::OnePlusPrevious, 1.0);
        for k in 0..log.len() {
            nav.update(&log.dtheta[k].into(), &log.dv[k].into(), log.dt(k));
        }
        nav.flush();
        let kt = kinematics(&scheme, &car, &cfg, &sea, 480.0);
        let dv = (nav.v_n - kt.v_n).norm();
        let phi = phi_from_dcms(&nav.c_pn(), &kt.c_pn).norm() / 4.848_136_811e-6;
        // The brief's bound: an integration error below 1e-4 m/s after 480 s with ideal
        // increments; attitude to a small fraction of an arcsec (0.05″).
        assert!(dv < 1e-4, "velocity error {dv} m/s");
        assert!(phi < 0.05, "attitude error {phi} arcsec");
    }

    #[test]
    fn bad_sea_states_are_refused_naming_the_field() {
        let mut sea = moderate();
        sea.roll[1].period = 0.5;
        let e = sea.validate().unwrap_err().to_string();
        assert!(e.contains("roll[1].period"), "{e}");
        let mut sea = moderate();
        sea.heave[0].amplitude = f64::NAN;
        assert!(sea.validate().unwrap_err().to_string().contains("heave[0].amplitude"));
    }
}
