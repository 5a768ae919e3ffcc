//! Rotation schemes: the encoder angle θ(t), its rate and acceleration, exact at any instant.
//!
//! The IMU (p frame) turns about the carrier's up axis z: C_p^b = Rz(θ), θ positive
//! counter-clockwise seen from above. A schedule is a sequence of [`Piece`]s on which θ is a
//! polynomial of degree ≤ 2 (dwell, constant rate, constant acceleration); moves have
//! trapezoidal (or, when short, triangular) rate profiles limited by [`MoveLimits`]. A schedule
//! is a one-off lead followed by a cycle repeated for ever (see [`AxisSchedule`]).
//!
//! API: [`SchemeKind`] (the built-in schemes and their one-line descriptions),
//! [`SchemeParams`], [`Scheme::builtin`], [`Scheme::custom`], [`Step`], and on a scheme
//! [`Scheme::theta`], [`Scheme::rate`], [`Scheme::accel`], [`Scheme::period`],
//! [`Scheme::move_duration`], [`Scheme::pieces_in`], [`Scheme::integrate`].
//!
//! Dual-axis schemes will add an outer [`AxisSchedule`] beside `azimuth`; everything outside
//! this module and `truth` reaches the motion through [`Scheme::c_pb`] and
//! [`Scheme::omega_bp_p`], so only those two modules need to learn about the second axis.

use crate::attitude::rz;
use crate::error::{finite, non_negative, positive, CoreError, CoreResult};
use crate::quadrature::{gauss_legendre, MAX_PANEL_PHASE};
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

/// One polynomial piece: θ(τ) = θ0 + ω0 τ + ½ α τ² for τ = t − t0 in [0, duration].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Piece {
    /// Start time, s.
    pub t0: f64,
    /// Length, s (may be +∞ for a final hold).
    pub duration: f64,
    /// Angle at the start, rad.
    pub theta0: f64,
    /// Rate at the start, rad/s.
    pub rate0: f64,
    /// Constant angular acceleration, rad/s².
    pub accel: f64,
}

impl Piece {
    /// End time, s.
    pub fn t_end(&self) -> f64 {
        self.t0 + self.duration
    }
    /// θ at absolute time t, rad.
    pub fn theta(&self, t: f64) -> f64 {
        let tau = t - self.t0;
        self.theta0 + tau * (self.rate0 + 0.5 * self.accel * tau)
    }
    /// θ̇ at absolute time t, rad/s.
    pub fn rate(&self, t: f64) -> f64 {
        self.rate0 + self.accel * (t - self.t0)
    }
    /// θ at the end of the piece, rad.
    pub fn theta_end(&self) -> f64 {
        self.theta(self.t_end())
    }
    /// Largest |θ̇| on [ta, tb], rad/s.
    pub fn max_abs_rate(&self, ta: f64, tb: f64) -> f64 {
        self.rate(ta).abs().max(self.rate(tb).abs())
    }
    /// ∫ cos θ dt and ∫ sin θ dt over [ta, tb] inside the piece, exact to round-off.
    pub fn trig_integrals(&self, ta: f64, tb: f64) -> (f64, f64) {
        self.trig_integrals_cached(ta, tb, &mut (f64::NAN, 1.0))
    }

    /// As [`Piece::trig_integrals`], reusing sinc(Δθ/2) from `cache` = (Δθ/2, sinc) when the
    /// half-angle repeats (every sample of a cruise at a regular rate).
    pub fn trig_integrals_cached(&self, ta: f64, tb: f64, cache: &mut (f64, f64)) -> (f64, f64) {
        let h = tb - ta;
        if h <= 0.0 {
            return (0.0, 0.0);
        }
        if self.accel == 0.0 {
            // Constant rate: ∫cos = h·cos(θm)·sinc(Δ/2), written without cancellation.
            let th_a = self.theta(ta);
            let half = 0.5 * self.rate0 * h;
            if half != cache.0 {
                *cache = (half, sinc(half));
            }
            let k = cache.1;
            let (s, c) = (th_a + half).sin_cos();
            (h * c * k, h * s * k)
        } else {
            let phase = self.max_abs_rate(ta, tb) * h;
            let panels = (phase / MAX_PANEL_PHASE).ceil() as usize;
            let [c, s] = gauss_legendre(ta, tb, panels, |t| {
                let (s, c) = self.theta(t).sin_cos();
                [c, s]
            });
            (c, s)
        }
    }
    /// Number of quadrature panels that resolve the phase over [ta, tb].
    pub fn panels(&self, ta: f64, tb: f64) -> usize {
        ((self.max_abs_rate(ta, tb) * (tb - ta)) / MAX_PANEL_PHASE).ceil().max(1.0) as usize
    }
}

/// sin(x)/x, exact near zero.
pub fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        let x2 = x * x;
        1.0 - x2 / 6.0 * (1.0 - x2 / 20.0)
    } else {
        x.sin() / x
    }
}

/// Rate and acceleration limits of the turntable drive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MoveLimits {
    /// Cruise rate, rad/s (> 0).
    pub rate: f64,
    /// Acceleration limit, rad/s² (> 0): τ/J for a motor of torque τ on inertia J.
    pub accel: f64,
}

impl MoveLimits {
    /// Validated limits.
    pub fn new(rate: f64, accel: f64) -> CoreResult<Self> {
        Ok(Self { rate: positive("rate", rate)?, accel: positive("accel", accel)? })
    }
    /// Acceleration limit from the IMU inertia (kg·m²) and motor torque (N·m): α = τ/J.
    pub fn accel_from_motor(inertia: f64, torque: f64) -> CoreResult<f64> {
        Ok(positive("torque", torque)? / positive("inertia", inertia)?)
    }
    /// Duration of a rest-to-rest move through `angle` rad (trapezoidal or triangular).
    pub fn move_duration(&self, angle: f64) -> f64 {
        let a = angle.abs();
        let theta_ramp = self.rate * self.rate / self.accel;
        if a >= theta_ramp {
            a / self.rate + self.rate / self.accel
        } else {
            2.0 * (a / self.accel).sqrt()
        }
    }
}

/// One step of a user schedule.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Step {
    /// A rest-to-rest move by `angle` rad (signed, + counter-clockwise), at `rate` rad/s if
    /// given, else at the schedule's cruise rate.
    Move {
        /// Signed angle, rad.
        angle: f64,
        /// Cruise rate for this move, rad/s.
        rate: Option<f64>,
    },
    /// Hold still for `duration` s.
    Dwell {
        /// Seconds.
        duration: f64,
    },
}

/// Pieces of one rest-to-rest move starting at (t0, θ0).
fn move_pieces(t0: f64, theta0: f64, angle: f64, limits: MoveLimits, out: &mut Vec<Piece>) -> (f64, f64) {
    let dir = angle.signum();
    let a = angle.abs();
    if a == 0.0 {
        return (t0, theta0);
    }
    let (w, alpha) = (limits.rate, limits.accel);
    let theta_ramp = w * w / alpha; // angle of acceleration plus deceleration
    let (t_acc, w_peak, t_cruise) = if a >= theta_ramp {
        (w / alpha, w, (a - theta_ramp) / w)
    } else {
        let t = (a / alpha).sqrt();
        (t, alpha * t, 0.0)
    };
    let mut t = t0;
    let mut th = theta0;
    let mut push = |p: Piece, t: &mut f64, th: &mut f64| {
        *t = p.t_end();
        *th = p.theta_end();
        out.push(p);
    };
    push(Piece { t0: t, duration: t_acc, theta0: th, rate0: 0.0, accel: dir * alpha }, &mut t, &mut th);
    if t_cruise > 0.0 {
        push(Piece { t0: t, duration: t_cruise, theta0: th, rate0: dir * w_peak, accel: 0.0 }, &mut t, &mut th);
    }
    push(Piece { t0: t, duration: t_acc, theta0: th, rate0: dir * w_peak, accel: -dir * alpha }, &mut t, &mut th);
    // Land exactly on the commanded angle; the polynomial end differs only by round-off.
    (t, theta0 + angle)
}

/// Expand steps into pieces starting at (t0, θ0); returns the end time and angle.
fn expand_steps(
    t0: f64,
    theta0: f64,
    steps: &[Step],
    limits: MoveLimits,
    out: &mut Vec<Piece>,
) -> CoreResult<(f64, f64)> {
    let (mut t, mut th) = (t0, theta0);
    for (i, step) in steps.iter().enumerate() {
        match *step {
            Step::Move { angle, rate } => {
                finite(&format!("step {}: move angle", i + 1), angle)?;
                let lim = match rate {
                    Some(r) => MoveLimits::new(r, limits.accel)
                        .map_err(|_| CoreError::invalid(format!("step {}: rate", i + 1), "a finite rate > 0"))?,
                    None => limits,
                };
                (t, th) = move_pieces(t, th, angle, lim, out);
            }
            Step::Dwell { duration } => {
                non_negative(&format!("step {}: dwell", i + 1), duration)?;
                if duration > 0.0 {
                    out.push(Piece { t0: t, duration, theta0: th, rate0: 0.0, accel: 0.0 });
                    t += duration;
                }
            }
        }
    }
    Ok((t, th))
}

/// A schedule for one axis: `lead` once from t = 0, then `cycle` repeated for ever (or, if the
/// cycle is empty, a hold at the final angle).
#[derive(Clone, Debug, PartialEq)]
pub struct AxisSchedule {
    lead: Vec<Piece>,
    /// Cycle pieces with times relative to the cycle start and angles relative to its start angle.
    cycle: Vec<Piece>,
    lead_end: f64,
    theta_lead_end: f64,
    period: f64,
    advance: f64,
}

impl AxisSchedule {
    /// Build from pieces already laid end to end (lead from t = 0; cycle from τ = 0, θ = 0).
    pub fn from_pieces(theta_start: f64, lead: Vec<Piece>, cycle: Vec<Piece>) -> Self {
        let (lead_end, theta_lead_end) = lead.last().map(|p| (p.t_end(), p.theta_end())).unwrap_or((0.0, theta_start));
        let (period, advance) = cycle.last().map(|p| (p.t_end(), p.theta_end())).unwrap_or((0.0, 0.0));
        Self { lead, cycle, lead_end, theta_lead_end, period, advance }
    }

    /// Build from steps; `cycle` empty means hold after the lead.
    pub fn from_steps(theta_start: f64, lead: &[Step], cycle: &[Step], limits: MoveLimits) -> CoreResult<Self> {
        finite("start angle", theta_start)?;
        let mut lead_pieces = Vec::new();
        let (t_lead, th_lead) = expand_steps(0.0, theta_start, lead, limits, &mut lead_pieces)?;
        let mut cycle_pieces = Vec::new();
        let (period, advance) = expand_steps(0.0, 0.0, cycle, limits, &mut cycle_pieces)?;
        if !cycle.is_empty() && period <= 0.0 {
            return Err(CoreError::invalid("cycle", "a repeated cycle that lasts longer than 0 s"));
        }
        let mut s = Self::from_pieces(theta_start, lead_pieces, cycle_pieces);
        // Snap the bookkeeping to the commanded values (round-off free).
        s.lead_end = t_lead;
        s.theta_lead_end = th_lead;
        if !cycle.is_empty() {
            s.period = period;
            s.advance = advance;
        }
        Ok(s)
    }

    /// Repetition period of the cycle, s, if there is one.
    pub fn period(&self) -> Option<f64> {
        (!self.cycle.is_empty()).then_some(self.period)
    }

    /// θ gained per cycle, rad (0 for reciprocating schemes, 2π for one-way indexing).
    pub fn advance_per_period(&self) -> f64 {
        self.advance
    }

    /// Duration of the one-off lead, s.
    pub fn lead_duration(&self) -> f64 {
        self.lead_end
    }

    /// Piece number `index` of the infinite sequence (lead, then cycle after cycle); pieces are
    /// laid end to end in time, so a sequential reader walks the indices upwards.
    pub fn nth_piece(&self, index: usize) -> Piece {
        if index < self.lead.len() {
            return self.lead[index];
        }
        let k = index - self.lead.len();
        if self.cycle.is_empty() {
            return Piece {
                t0: self.lead_end,
                duration: f64::INFINITY,
                theta0: self.theta_lead_end,
                rate0: 0.0,
                accel: 0.0,
            };
        }
        let n = (k / self.cycle.len()) as f64;
        let p = self.cycle[k % self.cycle.len()];
        Piece {
            t0: self.lead_end + n * self.period + p.t0,
            theta0: self.theta_lead_end + n * self.advance + p.theta0,
            ..p
        }
    }

    /// Index of the piece containing time t (t ≥ 0; the first of two at a shared boundary).
    fn index_at(&self, t: f64) -> usize {
        if t < self.lead_end || self.cycle.is_empty() && t <= self.lead_end {
            let i = self.lead.partition_point(|p| p.t_end() < t);
            return i.min(self.lead.len().saturating_sub(1));
        }
        if self.cycle.is_empty() {
            return self.lead.len();
        }
        let rel = t - self.lead_end;
        let n = (rel / self.period).floor().max(0.0);
        let tau = rel - n * self.period;
        let i = self.cycle.partition_point(|p| p.t_end() < tau).min(self.cycle.len() - 1);
        self.lead.len() + n as usize * self.cycle.len() + i
    }

    /// The piece in force at time t.
    pub fn piece_at(&self, t: f64) -> Piece {
        self.nth_piece(self.index_at(t.max(0.0)))
    }

    /// Visit the pieces overlapping [ta, tb] with the overlap's ends, in time order.
    pub fn for_each_piece(&self, ta: f64, tb: f64, mut f: impl FnMut(&Piece, f64, f64)) {
        let mut i = self.index_at(ta.max(0.0));
        loop {
            let p = self.nth_piece(i);
            let a = ta.max(p.t0);
            let b = tb.min(p.t_end());
            if b > a {
                f(&p, a, b);
            }
            if p.t_end() >= tb {
                break;
            }
            i += 1;
        }
    }
}

/// The built-in schemes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SchemeKind {
    /// IMU held still (single-position alignment).
    Static,
    /// Dwell, one index move to the second azimuth, dwell.
    TwoPosition,
    /// Scheme (a): one-way rotation at constant rate.
    Continuous,
    /// Scheme (b): 0→180→360 one way, back the other; dwells at 0° and 180°.
    Typical,
    /// Scheme (b4): as (b) with dwells at 0°, 90°, 180° and 270°.
    Typical4,
    /// Scheme (c): 0→180→0→−180→0; dwells at 0° and 180°.
    Improved,
    /// n-position indexing, one way: a dwell at each of n equally spaced azimuths.
    NPosition,
    /// A user schedule read from a file.
    Custom,
}

impl SchemeKind {
    /// The built-ins in display order (Custom excluded).
    pub const BUILTIN: [SchemeKind; 7] = [
        SchemeKind::Static,
        SchemeKind::TwoPosition,
        SchemeKind::Continuous,
        SchemeKind::Typical,
        SchemeKind::Typical4,
        SchemeKind::Improved,
        SchemeKind::NPosition,
    ];

    /// CLI name.
    pub fn name(self) -> &'static str {
        match self {
            SchemeKind::Static => "static",
            SchemeKind::TwoPosition => "two-position",
            SchemeKind::Continuous => "continuous",
            SchemeKind::Typical => "typical",
            SchemeKind::Typical4 => "typical4",
            SchemeKind::Improved => "improved",
            SchemeKind::NPosition => "npos",
            SchemeKind::Custom => "custom",
        }
    }

    /// Other accepted spellings (the paper's letters).
    pub fn aliases(self) -> &'static [&'static str] {
        match self {
            SchemeKind::Static => &["single-position"],
            SchemeKind::TwoPosition => &["2pos"],
            SchemeKind::Continuous => &["a"],
            SchemeKind::Typical => &["b"],
            SchemeKind::Typical4 => &["b4"],
            SchemeKind::Improved => &["c"],
            SchemeKind::NPosition => &["n-position"],
            SchemeKind::Custom => &[],
        }
    }

    /// One-line description.
    pub fn description(self) -> &'static str {
        match self {
            SchemeKind::Static => "IMU held at its start angle (single-position alignment)",
            SchemeKind::TwoPosition => "dwell (index time), one move to the second azimuth (default 180 deg), dwell",
            SchemeKind::Continuous => "(a) one-way rotation at the cruise rate after a spin-up",
            SchemeKind::Typical => {
                "(b) 0->180->360 one way, 360->180->0 back; a dwell after each move (at 0 and 180 deg)"
            }
            SchemeKind::Typical4 => "(b4) as (b) in 90 deg moves, dwelling at 0, 90, 180 and 270 deg",
            SchemeKind::Improved => "(c) 0->180->0->-180->0; a dwell after each move (at 0 and 180 deg)",
            SchemeKind::NPosition => "n-position indexing one way: dwell at each of n azimuths 360/n apart",
            SchemeKind::Custom => "moves and dwells read from a TOML/JSON schedule file",
        }
    }

    /// Parse a CLI name or alias.
    pub fn parse(name: &str) -> CoreResult<Self> {
        let lower = name.trim().to_ascii_lowercase();
        for k in Self::BUILTIN {
            if k.name() == lower || k.aliases().contains(&lower.as_str()) {
                return Ok(k);
            }
        }
        let names: Vec<&str> = Self::BUILTIN.iter().map(|k| k.name()).collect();
        Err(CoreError::invalid("scheme", format!("one of {} or a schedule file, got '{name}'", names.join(", "))))
    }
}

/// Parameters of the built-in schemes, SI. Each scheme reads the fields it needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SchemeParams {
    /// Cruise rate, rad/s.
    pub rate: f64,
    /// Dwell after each move, s (two-position: the time at the first position, i.e. the index time).
    pub dwell: f64,
    /// Acceleration limit, rad/s².
    pub accel: f64,
    /// θ at t = 0, rad.
    pub theta_start: f64,
    /// +1: the first move turns counter-clockwise (θ increasing), −1: clockwise.
    pub sense: f64,
    /// Two-position: the second azimuth relative to the first, rad.
    pub second_azimuth: f64,
    /// n-position: number of positions.
    pub positions: u32,
}

impl SchemeParams {
    /// The paper's set: 18 °/s, Ts = 1 s, α = 1.4 N·m / 1.4043 kg·m², start at 0, first move +.
    pub fn paper() -> Self {
        Self {
            rate: 18f64.to_radians(),
            dwell: 1.0,
            accel: PAPER_TORQUE_NM / PAPER_INERTIA_KGM2,
            theta_start: 0.0,
            sense: 1.0,
            second_azimuth: PI,
            positions: 4,
        }
    }
}

/// The paper's IMU inertia about the rotation axis, kg·m².
pub const PAPER_INERTIA_KGM2: f64 = 1.4043;
/// The paper's motor torque, N·m.
pub const PAPER_TORQUE_NM: f64 = 1.4;

/// A rotation scheme: a name, how it was made, and the azimuth-axis schedule.
#[derive(Clone, Debug, PartialEq)]
pub struct Scheme {
    /// Display name.
    pub name: String,
    /// Which built-in (or Custom).
    pub kind: SchemeKind,
    /// Schedule of the azimuth (z) axis.
    pub azimuth: AxisSchedule,
    /// Rate and acceleration limits the moves were built with (None for static).
    pub limits: Option<MoveLimits>,
}

impl Scheme {
    /// A built-in scheme.
    pub fn builtin(kind: SchemeKind, p: &SchemeParams) -> CoreResult<Self> {
        finite("start angle", p.theta_start)?;
        if kind == SchemeKind::Static {
            let azimuth = AxisSchedule::from_steps(p.theta_start, &[], &[], MoveLimits { rate: 1.0, accel: 1.0 })?;
            return Ok(Self { name: kind.name().into(), kind, azimuth, limits: None });
        }
        let limits = MoveLimits::new(p.rate, p.accel)?;
        if !(p.sense == 1.0 || p.sense == -1.0) {
            return Err(CoreError::invalid("sense", "+1 (counter-clockwise first) or -1"));
        }
        let s = p.sense;
        let dwell = non_negative("dwell", p.dwell)?;
        let mv = |deg: f64| Step::Move { angle: s * deg.to_radians(), rate: None };
        let dw = Step::Dwell { duration: dwell };
        let (lead, cycle): (Vec<Step>, Vec<Step>) = match kind {
            SchemeKind::Static | SchemeKind::Custom => {
                unreachable!("handled above / by Scheme::custom")
            }
            SchemeKind::TwoPosition => {
                let az = finite("second azimuth", p.second_azimuth)?;
                (vec![dw, Step::Move { angle: s * az, rate: None }], vec![])
            }
            SchemeKind::Continuous => {
                return Self::continuous(p.theta_start, s, limits);
            }
            SchemeKind::Typical => (vec![], vec![mv(180.0), dw, mv(180.0), dw, mv(-180.0), dw, mv(-180.0), dw]),
            SchemeKind::Typical4 => {
                let mut c = Vec::new();
                for sign in [1.0, -1.0] {
                    for _ in 0..4 {
                        c.push(mv(sign * 90.0));
                        c.push(dw);
                    }
                }
                (vec![], c)
            }
            SchemeKind::Improved => (vec![], vec![mv(180.0), dw, mv(-180.0), dw, mv(-180.0), dw, mv(180.0), dw]),
            SchemeKind::NPosition => {
                if p.positions < 2 {
                    return Err(CoreError::invalid("positions", "an integer >= 2"));
                }
                let step = 360.0 / p.positions as f64;
                (vec![], (0..p.positions).flat_map(|_| [mv(step), dw]).collect())
            }
        };
        let azimuth = AxisSchedule::from_steps(p.theta_start, &lead, &cycle, limits)?;
        Ok(Self { name: kind.name().into(), kind, azimuth, limits: Some(limits) })
    }

    /// Continuous one-way rotation: spin up at the acceleration limit, then constant rate.
    fn continuous(theta_start: f64, sense: f64, limits: MoveLimits) -> CoreResult<Self> {
        let t_acc = limits.rate / limits.accel;
        let spin_up = Piece { t0: 0.0, duration: t_acc, theta0: theta_start, rate0: 0.0, accel: sense * limits.accel };
        let turn = 2.0 * PI / limits.rate;
        let cruise = Piece { t0: 0.0, duration: turn, theta0: 0.0, rate0: sense * limits.rate, accel: 0.0 };
        let mut azimuth = AxisSchedule::from_pieces(theta_start, vec![spin_up], vec![cruise]);
        azimuth.advance = sense * 2.0 * PI;
        azimuth.period = turn;
        Ok(Self {
            name: SchemeKind::Continuous.name().into(),
            kind: SchemeKind::Continuous,
            azimuth,
            limits: Some(limits),
        })
    }

    /// A user schedule. With `repeat`, the steps form the cycle and must close: their net angle
    /// must be a whole number of turns.
    pub fn custom(name: &str, theta_start: f64, steps: &[Step], repeat: bool, limits: MoveLimits) -> CoreResult<Self> {
        if steps.is_empty() {
            return Err(CoreError::invalid("steps", "at least one move or dwell"));
        }
        let net: f64 = steps
            .iter()
            .map(|s| match s {
                Step::Move { angle, .. } => *angle,
                Step::Dwell { .. } => 0.0,
            })
            .sum();
        if repeat {
            let turns = net / (2.0 * PI);
            if (turns - turns.round()).abs() * 2.0 * PI > 1e-9 {
                return Err(CoreError::invalid(
                    "steps",
                    format!(
                        "a repeated schedule that closes (net angle a multiple of 360 deg), got net {:.6} deg",
                        net.to_degrees()
                    ),
                ));
            }
        }
        let (lead, cycle): (&[Step], &[Step]) = if repeat { (&[], steps) } else { (steps, &[]) };
        let azimuth = AxisSchedule::from_steps(theta_start, lead, cycle, limits)?;
        Ok(Self { name: name.to_string(), kind: SchemeKind::Custom, azimuth, limits: Some(limits) })
    }

    /// Encoder angle θ(t), rad.
    pub fn theta(&self, t: f64) -> f64 {
        self.azimuth.piece_at(t).theta(t)
    }
    /// θ̇(t), rad/s.
    pub fn rate(&self, t: f64) -> f64 {
        self.azimuth.piece_at(t).rate(t)
    }
    /// θ̈(t), rad/s² (the value of the piece in force; at a boundary, the earlier piece).
    pub fn accel(&self, t: f64) -> f64 {
        self.azimuth.piece_at(t).accel
    }
    /// C_p^b(t) = Rz(θ(t)).
    pub fn c_pb(&self, t: f64) -> Matrix3<f64> {
        rz(self.theta(t))
    }
    /// Turntable rate of p relative to b, in p: [0, 0, θ̇], rad/s.
    pub fn omega_bp_p(&self, t: f64) -> Vector3<f64> {
        Vector3::new(0.0, 0.0, self.rate(t))
    }
    /// Repetition period, s (None for static and two-position).
    pub fn period(&self) -> Option<f64> {
        self.azimuth.period()
    }
    /// Duration of one rest-to-rest move of `angle` rad with this scheme's limits, s.
    pub fn move_duration(&self, angle: f64) -> Option<f64> {
        self.limits.map(|l| l.move_duration(angle))
    }
    /// Visit the pieces overlapping [ta, tb].
    pub fn pieces_in(&self, ta: f64, tb: f64, f: impl FnMut(&Piece, f64, f64)) {
        self.azimuth.for_each_piece(ta, tb, f)
    }

    /// ∫_ta^tb g(t, θ, θ̇) dt to round-off, for g smooth in t (Gauss–Legendre per piece, with
    /// panels that resolve both the phase and the time scale `t_scale` of g).
    pub fn integrate<const N: usize>(
        &self,
        ta: f64,
        tb: f64,
        t_scale: f64,
        mut g: impl FnMut(f64, f64, f64) -> [f64; N],
    ) -> [f64; N] {
        let mut total = [0.0; N];
        self.pieces_in(ta, tb, |p, a, b| {
            let by_time =
                if t_scale.is_finite() && t_scale > 0.0 { ((b - a) / (0.2 * t_scale)).ceil() as usize } else { 1 };
            let panels = p.panels(a, b).max(by_time).max(1);
            let v = gauss_legendre(a, b, panels, |t| g(t, p.theta(t), p.rate(t)));
            for (s, x) in total.iter_mut().zip(v) {
                *s += x;
            }
        });
        total
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper(kind: SchemeKind) -> Scheme {
        Scheme::builtin(kind, &SchemeParams::paper()).unwrap()
    }

    // docs/theory.md §3.1: T_m = π/ω + ω/α = 10.3151 s and T_p = 4(T_m + Ts) = 45.2605 s.
    #[test]
    fn paper_move_and_period() {
        for k in [SchemeKind::Typical, SchemeKind::Improved] {
            let s = paper(k);
            assert!((s.move_duration(PI).unwrap() - 10.3151).abs() < 5e-5);
            assert!((s.period().unwrap() - 45.2605).abs() < 5e-5);
        }
        // b4: 8 × (π/2/ω + ω/α + Ts) = 50.521 s.
        assert!((paper(SchemeKind::Typical4).period().unwrap() - 50.521).abs() < 5e-4);
    }

    #[test]
    fn angles_rates_and_closure() {
        let s = paper(SchemeKind::Improved);
        let tp = s.period().unwrap();
        let tm = s.move_duration(PI).unwrap();
        // End of first move: θ = π, rate 0; dwell holds.
        assert!((s.theta(tm) - PI).abs() < 1e-12);
        assert!(s.rate(tm + 0.5).abs() < 1e-15);
        // Middle of the first move at cruise rate.
        assert!((s.rate(tm / 2.0) - 18f64.to_radians()).abs() < 1e-12);
        // Half period of (c) is back at 0; third move goes negative.
        assert!(s.theta(tp / 2.0).abs() < 1e-12);
        assert!((s.theta(tp / 2.0 + tm) + PI).abs() < 1e-12);
        // Periodic: the same state 10 periods later.
        for t in [0.3, 7.0, 22.0, 40.0] {
            assert!((s.theta(t) - s.theta(t + 10.0 * tp)).abs() < 1e-9);
        }
        // Typical (b) reaches 2π at the half period.
        let b = paper(SchemeKind::Typical);
        assert!((b.theta(tp / 2.0) - 2.0 * PI).abs() < 1e-12);
        // Acceleration at the start of a move equals the limit α = 0.99693 rad/s².
        assert!((s.accel(0.1) - 0.996_93).abs() < 1e-5);
        // Continuous: rate after spin-up, one turn per 20 s.
        let a = paper(SchemeKind::Continuous);
        assert!((a.period().unwrap() - 20.0).abs() < 1e-12);
        assert!((a.rate(100.0) - 18f64.to_radians()).abs() < 1e-15);
        let t_acc = 18f64.to_radians() / 0.996_93;
        assert!((a.theta(t_acc + 20.0) - a.theta(t_acc) - 2.0 * PI).abs() < 1e-9);
    }

    #[test]
    fn two_position_and_static() {
        let mut p = SchemeParams::paper();
        p.dwell = 100.0;
        let s = Scheme::builtin(SchemeKind::TwoPosition, &p).unwrap();
        assert_eq!(s.theta(99.0), 0.0);
        assert!((s.theta(1000.0) - PI).abs() < 1e-12);
        assert!(s.period().is_none());
        let st = paper(SchemeKind::Static);
        assert_eq!(st.theta(300.0), 0.0);
        assert_eq!(st.rate(300.0), 0.0);
    }

    #[test]
    fn custom_schedules_must_close_when_repeated() {
        let lim = MoveLimits::new(0.3, 1.0).unwrap();
        let steps = [Step::Move { angle: PI, rate: None }, Step::Dwell { duration: 1.0 }];
        let err = Scheme::custom("x", 0.0, &steps, true, lim).unwrap_err();
        assert!(err.to_string().contains("closes"), "{err}");
        let ok = [
            Step::Move { angle: PI, rate: None },
            Step::Dwell { duration: 1.0 },
            Step::Move { angle: -PI, rate: None },
        ];
        assert!(Scheme::custom("x", 0.0, &ok, true, lim).is_ok());
        assert!(Scheme::custom("x", 0.0, &steps, false, lim).is_ok());
        let bad = [Step::Dwell { duration: -1.0 }];
        assert!(Scheme::custom("x", 0.0, &bad, false, lim).unwrap_err().to_string().contains("step 1: dwell"));
    }

    #[test]
    fn short_moves_are_triangular() {
        let lim = MoveLimits::new(1.0, 1.0).unwrap();
        // θ_ramp = ω²/α = 1 rad; a 0.25 rad move peaks at √(0.25) = 0.5 rad/s after 0.5 s.
        assert!((lim.move_duration(0.25) - 1.0).abs() < 1e-15);
        let s = Scheme::custom("tri", 0.0, &[Step::Move { angle: 0.25, rate: None }], false, lim).unwrap();
        assert!((s.rate(0.5) - 0.5).abs() < 1e-15);
        assert!((s.theta(1.0) - 0.25).abs() < 1e-15);
    }

    #[test]
    fn names_and_aliases() {
        assert_eq!(SchemeKind::parse("c").unwrap(), SchemeKind::Improved);
        assert_eq!(SchemeKind::parse("Typical").unwrap(), SchemeKind::Typical);
        let e = SchemeKind::parse("spinny").unwrap_err().to_string();
        assert!(e.starts_with("scheme: expected one of static, two-position"), "{e}");
    }

    #[test]
    fn bad_parameters_name_their_field() {
        let mut p = SchemeParams::paper();
        p.rate = 0.0;
        assert_eq!(
            Scheme::builtin(SchemeKind::Improved, &p).unwrap_err().to_string(),
            "rate: expected a finite number > 0"
        );
        p.rate = -1.0;
        assert!(Scheme::builtin(SchemeKind::Continuous, &p).is_err());
        let mut p = SchemeParams::paper();
        p.dwell = f64::NAN;
        assert_eq!(
            Scheme::builtin(SchemeKind::Typical, &p).unwrap_err().to_string(),
            "dwell: expected a finite number >= 0"
        );
    }
}
