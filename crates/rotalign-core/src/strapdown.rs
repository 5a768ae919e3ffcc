//! Strapdown attitude and velocity update for a still site (position held), forward or backward.
//!
//! Attitude (quaternion q = C_p^n): C_p^n(k) = exp(−[ζ×])·C_p^n(k−1)·exp([φ_k×]) with the body
//! rotation vector φ_k (coning-corrected) and the navigation-frame rotation ζ = ω_in^n·h
//! (ω_in = ω_ie on a still site; the transport rate is zero).
//! Velocity: v_k = v_{k−1} + (I − ½[ζ×])·C_p^n(k−1)·(Δv + ½Δθ×Δv + ⅙Δθ×(Δθ×Δv) + scull) plus
//! (g^n − 2ω_ie^n×v)·h. The ⅙ term is the second-order rotation compensation: for an IMU
//! turning at 18 °/s on a tilted carrier it is 1.6e-9 m/s per 10 ms step in a fixed direction,
//! 1.5e-4 m/s after 480 s if left out.
//!
//! Coning/sculling ([`Compensation`]): none; one-plus-previous-sample (φ = Δθ_k +
//! Δθ_{k−1}×Δθ_k/12, scull = (Δθ_{k−1}×Δv_k + Δv_{k−1}×Δθ_k)/12); or the classic two-sample
//! algorithm over sample pairs (φ = Δθ₁+Δθ₂ + ⅔Δθ₁×Δθ₂, scull = ⅔(Δθ₁×Δv₂ + Δv₁×Δθ₂)), in which
//! case the state advances every second sample ([`Strapdown::flush`] advances an unpaired last
//! sample on its own); or the turntable algorithm, exact for a steady rotation about z (below).
//!
//! **Turntable algorithm.** When the IMU turns fast about its z axis at a low sample rate, ωh is
//! large and the polynomial coning corrections leave a residual of order (ωh)³ times the small
//! cross-axis rate (the Earth rate seen by the turning x/y gyros), a heading drift that grows
//! with time. For a body rate ω(τ) = θ̇ẑ + ε(τ) with ε small, the attitude over a step factors
//! exactly as A(h) = exp([u×])·Rz(α) with u = ∫Rz(θ(τ))ε dτ (to first order in ε) and
//! α = Δθ_z. For the slow rate w that is constant in the step's start frame (the Earth rate),
//! ε(τ) = Rz(−θ(τ))w, so u = h·w, while the gyros measured Δθ_xy = M(α)·w with
//! M(α) = ∫₀ʰ Rz(−ατ/h) dτ (θ linear inside the step). Hence u = h·M(α)⁻¹Δθ_xy, and likewise the
//! specific force: the start-frame velocity increment is h·M(α)⁻¹Δv_xy (+ Δv_z), rotated by
//! ½u×. M is singular only at α = 2π; the algorithm is used for |α| ≤ 1 rad per sample.
//!
//! Backward processing (multi-pass alignment, docs/theory.md §2.6): feed the samples in reverse order
//! with Δθ, Δv negated and set `direction = −1`; ζ and the gravity/Coriolis term then change
//! sign and the update is the inverse of the forward one to second order.
//!
//! API: [`Compensation`], [`Strapdown::new`], [`Strapdown::inertial`] (no Earth rate, no
//! gravity: the coarse stage's inertial-frame integrals), [`Strapdown::update`],
//! [`Strapdown::c_pn`], [`Strapdown::correct_attitude`].

use crate::attitude::{quat_from_dcm, quat_from_rotvec, skew};
use crate::earth::Site;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Coning/sculling compensation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Compensation {
    /// Single sample, no correction.
    None,
    /// One sample plus the previous one (the default).
    OnePlusPrevious,
    /// Classic two-sample algorithm over pairs; the solution advances every second sample.
    TwoSample,
    /// Exact for a steady rotation about z plus a slow cross rate (see the module notes).
    Turntable,
    /// Chosen from the log by [`Compensation::for_log`]; the strapdown treats it as
    /// one-plus-previous.
    Auto,
}

/// Largest rotation-axis angle per sample (rad) for which [`Compensation::Turntable`] is used.
pub const TURNTABLE_MAX_STEP: f64 = 1.0;
/// Rotation-axis angle per sample (rad) above which `Auto` picks the turntable algorithm: the
/// one-plus-previous residual grows as (ωh)², about 1.5" over 480 s at 0.03 rad per sample
/// (18 °/s at 10 Hz), a thirtieth of the noise bound; below 0.02 rad it is negligible.
pub const TURNTABLE_MIN_STEP: f64 = 0.02;

impl Compensation {
    /// Resolve `Auto` from the largest rotation-axis angle per sample of a log (rad).
    pub fn for_log(self, max_step_z: f64) -> Self {
        match self {
            Self::Auto if max_step_z > TURNTABLE_MIN_STEP => Self::Turntable,
            Self::Auto => Self::OnePlusPrevious,
            other => other,
        }
    }
}

/// M(α)⁻¹·h applied to the x/y components: the start-frame value of a quantity whose body-frame
/// x/y part turned by −α linearly over the step, from its integral (see the module notes).
fn unturn_xy(alpha: f64, xy: (f64, f64)) -> (f64, f64) {
    if alpha.abs() < 1e-9 {
        return xy;
    }
    // M/h = (1/α)[[sin α, 1 − cos α], [−(1 − cos α), sin α]] for Rz(−α) = [[c, s], [−s, c]].
    let (s, c1) = (alpha.sin() / alpha, (1.0 - alpha.cos()) / alpha);
    let det = s * s + c1 * c1;
    ((s * xy.0 - c1 * xy.1) / det, (c1 * xy.0 + s * xy.1) / det)
}

impl Compensation {
    /// Parse a name: "none", "one-plus-previous", "two-sample".
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "none" => Some(Self::None),
            "one-plus-previous" | "previous" => Some(Self::OnePlusPrevious),
            "two-sample" => Some(Self::TwoSample),
            "turntable" => Some(Self::Turntable),
            "auto" => Some(Self::Auto),
            _ => None,
        }
    }
}

/// Rotation of the velocity increment into the frame at the start of the interval, to second
/// order: ½Δθ×Δv + ⅙Δθ×(Δθ×Δv).
fn rotation_compensation(dtheta: &Vector3<f64>, dv: &Vector3<f64>) -> Vector3<f64> {
    let c = dtheta.cross(dv);
    0.5 * c + dtheta.cross(&c) / 6.0
}

/// Strapdown solution on a still site.
#[derive(Clone, Debug)]
pub struct Strapdown {
    q_pn: UnitQuaternion<f64>,
    /// Velocity in n, m/s.
    pub v_n: Vector3<f64>,
    omega_ie_n: Vector3<f64>,
    g_n: Vector3<f64>,
    mode: Compensation,
    direction: f64,
    prev: Option<(Vector3<f64>, Vector3<f64>)>,
    pending: Option<(Vector3<f64>, Vector3<f64>, f64)>,
    /// What depends on the interval length alone, for the last h: logs are regular, so the
    /// trigonometry and the frame terms are done once.
    frame_turn: (f64, FrameTerms),
}

/// The terms of one interval length h that do not depend on the solution.
#[derive(Clone, Copy, Debug)]
struct FrameTerms {
    /// exp(−[ζ×]), the navigation frame's rotation over h.
    turn: UnitQuaternion<f64>,
    /// I − ½[ζ×].
    half_turn: Matrix3<f64>,
    /// Gravity over the interval, direction·g·h.
    g_h: Vector3<f64>,
}

impl FrameTerms {
    /// None yet (NaN matches no interval length).
    fn none() -> (f64, Self) {
        (f64::NAN, Self { turn: UnitQuaternion::identity(), half_turn: Matrix3::identity(), g_h: Vector3::zeros() })
    }
}

impl Strapdown {
    /// Start from attitude C_p^n and velocity v^n.
    pub fn new(c_pn: &Matrix3<f64>, v_n: Vector3<f64>, site: &Site, mode: Compensation, direction: f64) -> Self {
        Self {
            q_pn: quat_from_dcm(c_pn),
            v_n,
            omega_ie_n: site.omega_ie_n(),
            g_n: site.gravity_n(),
            mode,
            direction: if direction < 0.0 { -1.0 } else { 1.0 },
            prev: None,
            pending: None,
            frame_turn: FrameTerms::none(),
        }
    }

    /// The same integrator in a non-rotating frame without gravity (Ω = 0, g = 0): the
    /// attitude is then C_p^{i}(t) relative to the inertial frame of the start attitude and
    /// `v_n` is ∫C_p^{i} f^p dt, the integrals the inertial-frame coarse alignment needs.
    pub fn inertial(mut self) -> Self {
        self.omega_ie_n = Vector3::zeros();
        self.g_n = Vector3::zeros();
        self.frame_turn = FrameTerms::none();
        self
    }

    /// Current C_p^n.
    pub fn c_pn(&self) -> Matrix3<f64> {
        self.q_pn.to_rotation_matrix().into_inner()
    }

    /// Current attitude quaternion.
    pub fn q_pn(&self) -> UnitQuaternion<f64> {
        self.q_pn
    }

    /// Process one sample over an interval h; returns true when the solution advanced (always,
    /// except on the first sample of a two-sample pair).
    pub fn update(&mut self, dtheta: &Vector3<f64>, dv: &Vector3<f64>, h: f64) -> bool {
        let (phi, dv_body, h_total) = match self.mode {
            Compensation::None => (*dtheta, dv + rotation_compensation(dtheta, dv), h),
            Compensation::OnePlusPrevious | Compensation::Auto => {
                let (cone, scull) = match self.prev {
                    Some((th0, v0)) => (th0.cross(dtheta) / 12.0, (th0.cross(dv) + v0.cross(dtheta)) / 12.0),
                    None => (Vector3::zeros(), Vector3::zeros()),
                };
                self.prev = Some((*dtheta, *dv));
                (dtheta + cone, dv + rotation_compensation(dtheta, dv) + scull, h)
            }
            Compensation::TwoSample => match self.pending.take() {
                None => {
                    self.pending = Some((*dtheta, *dv, h));
                    return false;
                }
                Some((th1, v1, h1)) => {
                    let th = th1 + dtheta;
                    let v = v1 + dv;
                    let phi = th + th1.cross(dtheta) * (2.0 / 3.0);
                    let scull = (th1.cross(dv) + v1.cross(dtheta)) * (2.0 / 3.0);
                    (phi, v + rotation_compensation(&th, &v) + scull, h1 + h)
                }
            },
            Compensation::Turntable => {
                let alpha = dtheta.z;
                let (ux, uy) = unturn_xy(alpha, (dtheta.x, dtheta.y));
                let (fx, fy) = unturn_xy(alpha, (dv.x, dv.y));
                let u = Vector3::new(ux, uy, 0.0);
                let turn = quat_from_rotvec(&u) * quat_from_rotvec(&Vector3::new(0.0, 0.0, alpha));
                let dv_start = Vector3::new(fx, fy, dv.z);
                let dv_body = dv_start + 0.5 * u.cross(&dv_start);
                self.advance_by(turn, &dv_body, h);
                return true;
            }
        };
        self.advance(&phi, &dv_body, h_total);
        true
    }

    /// Advance an unpaired last sample of the two-sample algorithm on its own (single-sample
    /// update), so that the solution reaches the log's last time; true if it advanced.
    pub fn flush(&mut self) -> bool {
        match self.pending.take() {
            Some((th, v, h)) => {
                self.advance(&th, &(v + rotation_compensation(&th, &v)), h);
                true
            }
            None => false,
        }
    }

    fn advance(&mut self, phi: &Vector3<f64>, dv_body: &Vector3<f64>, h: f64) {
        self.advance_by(quat_from_rotvec(phi), dv_body, h);
    }

    fn advance_by(&mut self, body_turn: UnitQuaternion<f64>, dv_body: &Vector3<f64>, h: f64) {
        if self.frame_turn.0 != h {
            let zeta = self.direction * self.omega_ie_n * h;
            let terms = FrameTerms {
                turn: quat_from_rotvec(&(-zeta)),
                half_turn: Matrix3::identity() - 0.5 * skew(&zeta),
                g_h: self.direction * self.g_n * h,
            };
            self.frame_turn = (h, terms);
        }
        let terms = &self.frame_turn.1;
        let c_prev = self.c_pn();
        let dv_sf = terms.half_turn * (c_prev * dv_body);
        // Mid-step velocity for the Coriolis term: half of the whole change (specific force plus
        // gravity), not of the specific-force part alone, which holds half a step of g.
        let v_mid = self.v_n + 0.5 * (dv_sf + terms.g_h);
        let dv_g = self.direction * (self.g_n - 2.0 * self.omega_ie_n.cross(&v_mid)) * h;
        self.v_n += dv_sf + dv_g;
        self.q_pn = terms.turn * self.q_pn * body_turn;
        // Keep the quaternion unit-norm: renormalising each step costs little and removes drift.
        self.q_pn = UnitQuaternion::new_normalize(self.q_pn.into_inner());
    }

    /// Closed-loop attitude correction by an estimated φ: Ĉ ← exp([φ×])·Ĉ (undoes Ĉ = (I−[φ×])C).
    pub fn correct_attitude(&mut self, phi: &Vector3<f64>) {
        self.q_pn = quat_from_rotvec(phi) * self.q_pn;
    }

    /// Set the attitude.
    pub fn set_attitude(&mut self, c_pn: &Matrix3<f64>) {
        self.q_pn = quat_from_dcm(c_pn);
    }

    /// Forget the coning/sculling history (after a time reversal or a gap).
    pub fn reset_history(&mut self) {
        self.prev = None;
        self.pending = None;
    }
}
