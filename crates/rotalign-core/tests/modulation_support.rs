//! Closed forms shared by the modulation tests, written from docs/theory.md §3.1 and independent of
//! the library's integrator. Included by the other `modulation_*` tests with `#[path]`; as a
//! test crate of its own it only checks its own quadrature.
#![allow(dead_code)]

use nalgebra::Complex;
use rotalign_core::earth::Site;
use rotalign_core::scheme::{Scheme, SchemeKind, SchemeParams};
use std::f64::consts::PI;

/// Cruise rate of the paper's schemes, 18 °/s in rad/s.
pub const RATE: f64 = 18.0 * PI / 180.0;
/// α = τ/J = 1.4 N·m / 1.4043 kg·m² (docs/theory.md §3.1).
pub const ALPHA: f64 = 1.4 / 1.4043;
/// Dwell after each move, s.
pub const TS: f64 = 1.0;

/// A built-in scheme with the paper's parameters.
pub fn paper(kind: SchemeKind) -> Scheme {
    Scheme::builtin(kind, &SchemeParams::paper()).unwrap()
}

/// Two-position with the 180° move in the middle of a window of `t_end` s: equal dwells.
pub fn two_position_centred(t_end: f64) -> Scheme {
    let mut p = SchemeParams::paper();
    p.dwell = 0.5 * (t_end - t_move());
    Scheme::builtin(SchemeKind::TwoPosition, &p).unwrap()
}

/// t_a = ω/α, s.
pub fn t_acc() -> f64 {
    RATE / ALPHA
}

/// θ_a = ω²/(2α), rad: the angle swept while accelerating.
pub fn theta_acc() -> f64 {
    RATE * RATE / (2.0 * ALPHA)
}

/// T_m = π/ω + ω/α, s: one 180° trapezoidal move.
pub fn t_move() -> f64 {
    PI / RATE + RATE / ALPHA
}

/// T_p = 4(T_m + Ts), s: the period of (b) and (c).
pub fn t_period() -> f64 {
    4.0 * (t_move() + TS)
}

/// Composite Simpson rule with `n` (even) intervals.
pub fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for k in 1..n {
        let w = if k % 2 == 1 { 4.0 } else { 2.0 };
        s += w * f(a + k as f64 * h);
    }
    s * h / 3.0
}

/// Complex Simpson rule.
pub fn simpson_c(f: impl Fn(f64) -> Complex<f64>, a: f64, b: f64, n: usize) -> Complex<f64> {
    let re = simpson(|t| f(t).re, a, b, n);
    let im = simpson(|t| f(t).im, a, b, n);
    Complex::new(re, im)
}

/// TV2: S = ∫ sin θ dt over one 180° move = (2/ω)cos θ_a + 2∫_0^{t_a} sin(ατ²/2)dτ.
/// (Cruise: ∫sin from θ_a to π − θ_a at rate ω gives 2cos θ_a/ω; the accelerating and
/// decelerating ends each give ∫ sin(ατ²/2)dτ by the symmetry θ → π − θ.)
/// Simpson with 20 000 intervals over 0.32 s: error ~ h⁴ f⁗ t_a/180 < 1e-20.
pub fn s_move() -> f64 {
    let ends = simpson(|tau| (0.5 * ALPHA * tau * tau).sin(), 0.0, t_acc(), 20_000);
    2.0 / RATE * theta_acc().cos() + 2.0 * ends
}

/// Beijing, as in docs/theory.md: L = 39.9°, sea level.
pub fn beijing() -> Site {
    Site::new(39.9f64.to_radians(), 0.0).unwrap()
}

/// The imaginary unit.
pub const I: Complex<f64> = Complex::new(0.0, 1.0);

/// exp(iθ).
pub fn cis(theta: f64) -> Complex<f64> {
    Complex::new(theta.cos(), theta.sin())
}

#[test]
fn simpson_is_exact_enough() {
    // ∫0^1 sin(πt/2) dt = 2/π; Simpson error (h⁴/180)(π/2)⁴ ≈ 3e-18 at h = 1e-4.
    let v = simpson(|t| (0.5 * PI * t).sin(), 0.0, 1.0, 10_000);
    assert!((v - 2.0 / PI).abs() < 1e-14);
    // TV2 printed value 6.36881 s (docs/theory.md §3.2). Its own closed form gives 6.368797 (so does
    // the series 2/ω + ω³/(12α²) = 6.3687975); the printed digits come from the 1 ms trapezoid
    // runs of docs/theory.md Appendix A.1, which theory itself rates at ~1e-5: band 2e-5.
    assert!((s_move() - 6.36881).abs() < 2e-5, "S = {}", s_move());
    let series = 2.0 / RATE + RATE.powi(3) / (12.0 * ALPHA * ALPHA);
    assert!((s_move() - series).abs() < 1e-6);
}
