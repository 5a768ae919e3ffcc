//! Gyro and accelerometer error model, applied to exact increments, with seeded streams.
//!
//! API: the model types [`SensorModel`] (both triads) → [`TriadErrors`] (one triad) with
//! [`Misalignment`], [`Ramp`], [`Warmup`], [`GaussMarkov`]; [`SensorModel::validate`];
//! [`SensorStream`] (streaming corruption of one sample at a time, memory independent of the
//! log length) with [`SensorStream::new`], [`SensorStream::corrupt`], [`SensorStream::state`]
//! ([`SensorState`], [`TriadState`]: the current random biases, for tests and filter truth);
//! [`apply`] (corrupts an [`ImuLog`] in place).
//!
//! # The model
//! Each axis of a triad turns the exact increment Δ = ∫ω dt over (t_prev, t], h = t − t_prev,
//! into
//!
//! Δ̃ = Δ + k∘Δ + k_a∘|Δ| + M·Δ + ∫(b0 + a1 t + a2 t² + ramp(t) + warm-up(t)) dt
//!     + ∫GM dt + ∫RW dt + N·√h·n,   then quantisation.
//!
//! * Scale factor k, asymmetry k_a and misalignment M act on the TRUE increment only, so
//!   switching any term off removes exactly its contribution. The asymmetry uses |Δ| of the
//!   interval: exact (= ∫k_a|ω|dt) while the rate keeps its sign inside the interval. Where
//!   it changes sign (the sample holding the start or end of a table move against the Earth
//!   rate, whose dwell part turns the other way) it is short by 2k_a∫|ω| over the part of
//!   opposite sign: at most 2k_a·|ω_dwell|·h per such sample.
//! * The deterministic terms are integrated in closed form over the interval (not sampled).
//!   Their time t is the log's time: drift, ramp and warm-up start at t = 0.
//! * Bias random walk b = K·W(t), b = 0 at the start of the first interval: the exact joint
//!   Gaussian of (Δb, ∫b dt) is drawn (derivation at the draw).
//! * First-order Gauss–Markov bias, started from its stationary law N(0, σ²): the exact
//!   discretisation of the Ornstein–Uhlenbeck state and its integral (derivation on `OuStep`).
//! * White noise of density N (ARW rad/√s, VRW m/s/√s): N·√h·n, n ~ N(0, 1).
//! * Quantisation with step q: round-off of the ACCUMULATED increment (pulse counting). The
//!   running sum S of the unquantised output is kept; sample k emits
//!   round(S_k/q)·q − round(S_{k−1}/q)·q, so the emitted sum never differs from S by more
//!   than q/2.
//!
//! # Random streams
//! Every random term of every axis has its own ChaCha8 stream: key =
//! `ChaCha8Rng::seed_from_u64(seed)` (rand_core's fixed PCG32 expansion), stream number
//! `256·triad + 16·term + axis` with triad 0 = gyro, 1 = accel and term 1 = white,
//! 2 = random walk, 3 = Gauss–Markov. Normals are `rand_distr::StandardNormal` (ziggurat).
//! Nothing depends on usize width, hash order or threads, so a seed gives the same draws on
//! every platform, and switching one term (or axis) off leaves every other realisation
//! bit-identical. Derived values go through `exp`/`expm1` of the platform's libm, which may
//! differ from another platform's in the last bit.

use crate::error::{finite, non_negative, positive, CoreError, CoreResult};
use crate::truth::ImuLog;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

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

impl Misalignment {
    /// M as rows of sensor axes, columns of input axes (zero diagonal).
    pub fn matrix(&self) -> [[f64; 3]; 3] {
        [
            [0.0, self.xy, self.xz],
            [self.yx, 0.0, self.yz],
            [self.zx, self.zy, 0.0],
        ]
    }

    /// The six angles with their field names.
    fn named(&self) -> [(&'static str, f64); 6] {
        [
            ("xy", self.xy),
            ("xz", self.xz),
            ("yx", self.yx),
            ("yz", self.yz),
            ("zx", self.zx),
            ("zy", self.zy),
        ]
    }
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

    /// Check every field; `triad` ("gyro" / "accel") prefixes the field names in errors.
    fn validate(&self, triad: &str) -> CoreResult<()> {
        type Check = fn(&str, f64) -> CoreResult<f64>;
        let axes = |field: &str, values: &[f64; 3], check: Check| -> CoreResult<()> {
            for (i, &v) in values.iter().enumerate() {
                check(&format!("{triad}.{field}[{i}]"), v)?;
            }
            Ok(())
        };
        axes("bias", &self.bias, finite)?;
        axes("drift_linear", &self.drift_linear, finite)?;
        axes("drift_quadratic", &self.drift_quadratic, finite)?;
        if let Some(r) = &self.ramp {
            axes("ramp.delta", &r.delta, finite)?;
            positive(&format!("{triad}.ramp.duration"), r.duration)?;
        }
        if let Some(w) = &self.warmup {
            axes("warmup.delta", &w.delta, finite)?;
            positive(&format!("{triad}.warmup.tau"), w.tau)?;
        }
        if let Some(m) = &self.markov {
            axes("markov.sigma", &m.sigma, non_negative)?;
            positive(&format!("{triad}.markov.tau"), m.tau)?;
        }
        axes("random_walk", &self.random_walk, non_negative)?;
        axes("white", &self.white, non_negative)?;
        axes("scale_factor", &self.scale_factor, small_coefficient)?;
        axes("asymmetry", &self.asymmetry, small_coefficient)?;
        for (name, v) in self.misalignment.named() {
            small_angle(&format!("{triad}.misalignment.{name}"), v)?;
        }
        non_negative(&format!("{triad}.quantization"), self.quantization)?;
        Ok(())
    }
}

impl Default for TriadErrors {
    fn default() -> Self {
        Self::ideal()
    }
}

/// Largest accepted |scale factor|, |asymmetry| and |misalignment| (rad): beyond it the
/// small-error model is not a sensor any more but a mistake in units.
const SMALL_LIMIT: f64 = 0.1;

fn small_coefficient(field: &str, v: f64) -> CoreResult<f64> {
    if v.is_finite() && v.abs() < SMALL_LIMIT {
        Ok(v)
    } else {
        Err(CoreError::invalid(
            field,
            "a finite number with |value| < 0.1",
        ))
    }
}

fn small_angle(field: &str, v: f64) -> CoreResult<f64> {
    if v.is_finite() && v.abs() < SMALL_LIMIT {
        Ok(v)
    } else {
        Err(CoreError::invalid(
            field,
            "a finite angle with |value| < 0.1 rad",
        ))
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

    /// Check every field: finite; noise densities, σ and quantisation ≥ 0; τ and ramp
    /// duration > 0 when present; |scale factor|, |asymmetry| < 0.1; |misalignment| < 0.1 rad.
    /// The error names the field, e.g. `gyro.white[1]: expected a finite number >= 0`.
    pub fn validate(&self) -> CoreResult<()> {
        self.gyro.validate("gyro")?;
        self.accel.validate("accel")
    }
}

impl Default for SensorModel {
    fn default() -> Self {
        Self::ideal()
    }
}

/// Stream layout: triads and terms that draw random numbers.
const TRIAD_GYRO: u64 = 0;
const TRIAD_ACCEL: u64 = 1;
const TERM_WHITE: u64 = 1;
const TERM_RANDOM_WALK: u64 = 2;
const TERM_MARKOV: u64 = 3;

/// One independent stream of standard normal deviates.
#[derive(Clone, Debug)]
struct Normals(ChaCha8Rng);

impl Normals {
    fn new(seed: u64, triad: u64, term: u64, axis: usize) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(256 * triad + 16 * term + axis as u64);
        Self(rng)
    }

    #[inline]
    fn next(&mut self) -> f64 {
        StandardNormal.sample(&mut self.0)
    }
}

/// A stream per axis for the axes whose coefficient is non-zero.
fn streams(seed: u64, triad: u64, term: u64, coefficient: &[f64; 3]) -> [Option<Normals>; 3] {
    std::array::from_fn(|i| (coefficient[i] != 0.0).then(|| Normals::new(seed, triad, term, i)))
}

/// Unit-σ coefficients of one exact Gauss–Markov step of length h.
///
/// dx = −x/τ dt + q dW with q² = 2σ²/τ (stationary variance σ²). Over h, with
/// φ = e^{−h/τ}, a = 1 − φ, u = h/τ:
///
/// x(h) = φ·x0 + w1,           w1 = q∫₀ʰ e^{−(h−s)/τ} dW(s),
/// ∫x   = τa·x0 + w2,          w2 = qτ∫₀ʰ (1 − e^{−(h−s)/τ}) dW(s)
///
/// (the second by exchanging the order of integration). By the Itô isometry
/// Var w1 = q²(τ/2)(1 − φ²) = σ²a(2 − a),
/// Cov(w1, w2) = q²τ∫₀ʰ e^{−v/τ}(1 − e^{−v/τ}) dv = σ²τa²,
/// Var w2 = q²τ²∫₀ʰ(1 − e^{−v/τ})² dv = 2σ²τ²·g(u),  g(u) = u − 2a + (1 − φ²)/2 = u − a − a²/2.
/// g cancels catastrophically for small u, so it is summed there as
/// g(u) = Σ_{n≥3} (−1)^{n+1}(2^{n−1} − 2)uⁿ/n! = u³/3 − u⁴/4 + 7u⁵/60 − …
/// The pair is drawn with the Cholesky factor of its covariance: w1 = σ·l11·z1,
/// w2 = σ(l21·z1 + l22·z2), l11 = √(a(2−a)), l21 = τa²/l11,
/// l22 = τ√(2g − a³/(2 − a)) (the conditional variance of w2 given w1).
/// Checks: u → 0 gives Var w2 → q²h³/3 (a random walk of intensity q), u → ∞ gives
/// Var w2 → 2σ²τh (white rate noise of density² 2σ²τ).
#[derive(Clone, Copy, Debug)]
struct OuStep {
    h: f64,
    phi: f64,
    tau_a: f64,
    l11: f64,
    l21: f64,
    l22: f64,
}

impl OuStep {
    fn new(h: f64, tau: f64) -> Self {
        let u = h / tau;
        let a = -(-u).exp_m1();
        let phi = 1.0 - a;
        let g = if u < 1.0 {
            ou_g_series(u)
        } else {
            u - a - 0.5 * a * a
        };
        let v1 = a * (2.0 - a);
        let l11 = v1.sqrt();
        let l21 = if l11 > 0.0 { tau * a * a / l11 } else { 0.0 };
        let l22 = tau * (2.0 * g - a * a * a / (2.0 - a)).max(0.0).sqrt();
        Self {
            h,
            phi,
            tau_a: tau * a,
            l11,
            l21,
            l22,
        }
    }

    /// Reuse when h is within 1e-9 relative of the step it was made for: regular logs have
    /// h = t_k − t_{k−1} varying in the last bits of t, and a 1e-9 relative change of a
    /// variance is far below anything a sample can show; it saves an expm1 per sample.
    fn covers(&self, h: f64) -> bool {
        (h - self.h).abs() <= 1e-9 * self.h
    }
}

/// g(u) = u − 2(1 − e^{−u}) + (1 − e^{−2u})/2 by its Taylor series, for 0 ≤ u < 1 (terms fall
/// like (2u)ⁿ/n!, below 1e-17 of the sum within 30 terms).
fn ou_g_series(u: f64) -> f64 {
    let mut power = u * u * u / 6.0; // uⁿ/n! at n = 3
    let mut two = 4.0; // 2^{n−1}
    let mut sign = 1.0;
    let mut sum = 0.0;
    for n in 3..40 {
        let term = sign * (two - 2.0) * power;
        sum += term;
        if term.abs() <= 1e-17 * sum.abs() {
            break;
        }
        power *= u / (n + 1) as f64;
        two *= 2.0;
        sign = -sign;
    }
    sum
}

/// Current values of the random biases of one triad (rate units: rad/s or m/s²).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TriadState {
    /// Gauss–Markov bias at the end of the last interval.
    pub markov: [f64; 3],
    /// Random-walk bias at the end of the last interval.
    pub random_walk: [f64; 3],
}

/// Current random biases of both triads (see [`SensorStream::state`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SensorState {
    /// Gyro triad.
    pub gyro: TriadState,
    /// Accelerometer triad.
    pub accel: TriadState,
}

/// The streaming state of one triad.
#[derive(Clone, Debug)]
struct TriadStream {
    e: TriadErrors,
    m: [[f64; 3]; 3],
    on_true: bool,
    on_poly: bool,
    white: [Option<Normals>; 3],
    walk: [Option<Normals>; 3],
    markov: [Option<Normals>; 3],
    markov_tau: f64,
    ou: Option<OuStep>,
    state: TriadState,
    /// (t, exp(−t/τ)) at the end of the last interval, for the warm-up.
    warm_end: Option<(f64, f64)>,
    /// Quantiser: running sum S of the unquantised output and round(S/q).
    sum: [f64; 3],
    count: [f64; 3],
}

impl TriadStream {
    fn new(e: &TriadErrors, seed: u64, triad: u64) -> Self {
        let on_true = e.scale_factor.iter().chain(&e.asymmetry).any(|&v| v != 0.0)
            || e.misalignment != Misalignment::default();
        let on_poly = e
            .bias
            .iter()
            .chain(&e.drift_linear)
            .chain(&e.drift_quadratic)
            .any(|&v| v != 0.0);
        let sigma = e.markov.map_or([0.0; 3], |m| m.sigma);
        let mut markov = streams(seed, triad, TERM_MARKOV, &sigma);
        let mut state = TriadState::default();
        // Stationary start: the first draw of each Gauss–Markov stream is its initial state.
        for ((x, s), sig) in state.markov.iter_mut().zip(markov.iter_mut()).zip(sigma) {
            if let Some(s) = s {
                *x = sig * s.next();
            }
        }
        Self {
            e: *e,
            m: e.misalignment.matrix(),
            on_true,
            on_poly,
            white: streams(seed, triad, TERM_WHITE, &e.white),
            walk: streams(seed, triad, TERM_RANDOM_WALK, &e.random_walk),
            markov,
            markov_tau: e.markov.map_or(1.0, |m| m.tau),
            ou: None,
            state,
            warm_end: None,
            sum: [0.0; 3],
            count: [0.0; 3],
        }
    }

    /// Corrupt one triad's increment over (ta, tb]; `sqrt_h` = √h for h > 0, else 0.
    fn corrupt(&mut self, ta: f64, tb: f64, sqrt_h: f64, x: &mut [f64; 3]) {
        let h = tb - ta;
        let truth = *x;
        let mut add = [0.0f64; 3];
        let e = &self.e;
        if self.on_true {
            for (i, a) in add.iter_mut().enumerate() {
                let cross: f64 = (0..3).map(|j| self.m[i][j] * truth[j]).sum();
                *a += e.scale_factor[i] * truth[i] + e.asymmetry[i] * truth[i].abs() + cross;
            }
        }
        if self.on_poly {
            // ∫1, ∫t, ∫t² over the interval, written without the cancellation of tb² − ta².
            let p1 = 0.5 * h * (ta + tb);
            let p2 = h * (ta * ta + ta * tb + tb * tb) / 3.0;
            for (i, a) in add.iter_mut().enumerate() {
                *a += e.bias[i] * h + e.drift_linear[i] * p1 + e.drift_quadratic[i] * p2;
            }
        }
        if let Some(r) = &e.ramp {
            // Rising part on [0, D] (∫ t/D dt) plus the held part beyond D.
            let d = r.duration;
            let (ua, ub) = (ta.clamp(0.0, d), tb.clamp(0.0, d));
            let rising = (ub - ua) * (ua + ub) / (2.0 * d);
            let held = tb.max(d) - ta.max(d);
            for (a, delta) in add.iter_mut().zip(r.delta) {
                *a += delta * (rising + held);
            }
        }
        if let Some(w) = &e.warmup {
            // δτ(e^{−ta/τ} − e^{−tb/τ}): the end value of one interval is the start of the
            // next, so the sum over a log telescopes to δτ(e^{−t0/τ} − e^{−tN/τ}) exactly.
            let ea = match self.warm_end {
                Some((t, v)) if t == ta => v,
                _ => (-ta / w.tau).exp(),
            };
            let eb = (-tb / w.tau).exp();
            self.warm_end = Some((tb, eb));
            for (a, delta) in add.iter_mut().zip(w.delta) {
                *a += delta * w.tau * (ea - eb);
            }
        }
        if sqrt_h > 0.0 {
            if e.markov.is_some() {
                let step = match self.ou {
                    Some(s) if s.covers(h) => s,
                    _ => {
                        let s = OuStep::new(h, self.markov_tau);
                        self.ou = Some(s);
                        s
                    }
                };
                let sigma = e.markov.map_or([0.0; 3], |m| m.sigma);
                for (i, s) in self.markov.iter_mut().enumerate() {
                    if let Some(s) = s {
                        let (z1, z2) = (s.next(), s.next());
                        let x0 = self.state.markov[i];
                        add[i] += step.tau_a * x0 + sigma[i] * (step.l21 * z1 + step.l22 * z2);
                        self.state.markov[i] = step.phi * x0 + sigma[i] * step.l11 * z1;
                    }
                }
            }
            // Exact random-walk step.
            // b(t) = K·W(t). Over an interval of length h starting at b0, with W a standard Wiener
            // process started at 0: Δb = K·W(h) and ∫b = b0·h + K∫₀ʰW(s)ds. Var W(h) = h,
            // Var ∫W = ∫∫min(s,u) = h³/3, Cov(W(h), ∫W) = ∫₀ʰ s ds = h²/2. Cholesky of
            // [[h, h²/2], [h²/2, h³/3]]: l11 = √h, l21 = h^{3/2}/2, l22 = √(h³/3 − h³/4) = h^{3/2}/√12.
            // So Δb = K√h·z1 and ∫b = b0·h + K·h^{3/2}(z1/2 + z2/√12), z1, z2 ~ N(0, 1) independent.
            let h32 = h * sqrt_h;
            for (i, s) in self.walk.iter_mut().enumerate() {
                if let Some(s) = s {
                    let (z1, z2) = (s.next(), s.next());
                    let k = e.random_walk[i];
                    let b0 = self.state.random_walk[i];
                    add[i] += b0 * h + k * h32 * (0.5 * z1 + z2 * (1.0 / 12f64.sqrt()));
                    self.state.random_walk[i] = b0 + k * sqrt_h * z1;
                }
            }
            for (i, s) in self.white.iter_mut().enumerate() {
                if let Some(s) = s {
                    add[i] += e.white[i] * sqrt_h * s.next();
                }
            }
        }
        for ((xi, ti), ai) in x.iter_mut().zip(truth).zip(add) {
            *xi = ti + ai;
        }
        let q = e.quantization;
        if q > 0.0 {
            for ((xi, sum), count) in x.iter_mut().zip(&mut self.sum).zip(&mut self.count) {
                *sum += *xi;
                let n = (*sum / q).round();
                *xi = (n - *count) * q;
                *count = n;
            }
        }
    }
}

/// Streams the sensor errors one sample at a time; memory independent of the log length.
#[derive(Clone, Debug)]
pub struct SensorStream {
    gyro: TriadStream,
    accel: TriadStream,
}

impl SensorStream {
    /// Validate the model and seed every random stream (see the module notes).
    pub fn new(model: &SensorModel, seed: u64) -> CoreResult<Self> {
        model.validate()?;
        Ok(Self {
            gyro: TriadStream::new(&model.gyro, seed, TRIAD_GYRO),
            accel: TriadStream::new(&model.accel, seed, TRIAD_ACCEL),
        })
    }

    /// Turn one exact sample over (t_prev, t] into the sensor output, in place. Call it on
    /// consecutive intervals in order: the random biases and the quantiser carry over. An
    /// empty or reversed interval draws nothing random (the closed-form terms stay signed).
    pub fn corrupt(&mut self, t_prev: f64, t: f64, dtheta: &mut [f64; 3], dv: &mut [f64; 3]) {
        let h = t - t_prev;
        let sqrt_h = if h > 0.0 { h.sqrt() } else { 0.0 };
        self.gyro.corrupt(t_prev, t, sqrt_h, dtheta);
        self.accel.corrupt(t_prev, t, sqrt_h, dv);
    }

    /// The random biases (Gauss–Markov and random walk) at the end of the last interval:
    /// the truth of what a filter estimates. Before the first sample the random walk is 0 and
    /// the Gauss–Markov bias is its stationary initial draw.
    pub fn state(&self) -> SensorState {
        SensorState {
            gyro: self.gyro.state,
            accel: self.accel.state,
        }
    }
}

/// Corrupt a log in place with the model, drawing every random term from streams seeded by
/// `seed`. The first interval starts at `log.t_start`. The log is left untouched when the
/// model is invalid, the columns differ in length, or the times are not finite and strictly
/// increasing (sample numbers in errors count from 1).
pub fn apply(model: &SensorModel, seed: u64, log: &mut ImuLog) -> CoreResult<()> {
    let mut stream = SensorStream::new(model, seed)?;
    let n = log.t.len();
    if log.dtheta.len() != n || log.dv.len() != n {
        return Err(CoreError::data(
            "log",
            format!(
                "expected as many samples of dtheta ({}) and dv ({}) as times ({n})",
                log.dtheta.len(),
                log.dv.len()
            ),
        ));
    }
    if !log.t_start.is_finite() {
        return Err(CoreError::invalid("t_start", "a finite number"));
    }
    let mut prev = log.t_start;
    for (k, &t) in log.t.iter().enumerate() {
        if !(t.is_finite() && t > prev) {
            return Err(CoreError::data(
                format!("sample {} (t = {t} s)", k + 1),
                format!("expected a finite time after {prev} s"),
            ));
        }
        prev = t;
    }
    let mut prev = log.t_start;
    for ((&t, dth), dv) in log
        .t
        .iter()
        .zip(log.dtheta.iter_mut())
        .zip(log.dv.iter_mut())
    {
        stream.corrupt(prev, t, dth, dv);
        prev = t;
    }
    Ok(())
}
