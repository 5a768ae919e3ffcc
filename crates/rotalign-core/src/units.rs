//! Unit conversions: the one place where datasheet units meet SI.
//!
//! Everything inside rotalign is SI (rad, s, m, m/s, m/s², rad/s). Multiply a value in the unit
//! named by the constant to get SI, divide to go back: `0.02 * DEG_PER_HOUR` is 0.02 °/h in rad/s.
//!
//! | constant | unit | SI value of one unit |
//! |---|---|---|
//! | `DEG` | ° | rad |
//! | `ARCSEC`, `ARCMIN` | ″, ′ | rad |
//! | `DEG_PER_S` | °/s | rad/s |
//! | `DEG_PER_S2` | °/s² | rad/s² |
//! | `DEG_PER_HOUR` | °/h (gyro bias) | rad/s |
//! | `DEG_PER_SQRT_HOUR` | °/√h (ARW) | rad/√s |
//! | `DEG_PER_HOUR_PER_SQRT_HOUR` | °/h/√h (RRW) | rad/s/√s |
//! | `MICRO_G` | µg (micro-g, never microgram) | m/s² |
//! | `MICRO_G_PER_SQRT_HZ` | µg/√Hz (VRW) | m/s/√s |
//! | `MICRO_G_PER_SQRT_HOUR` | µg/√h (acceleration random walk) | m/s²/√s |
//! | `PPM` | ppm | 1 |
//!
//! `STANDARD_GRAVITY` (9.80665 m/s², the conventional g₀) defines the µg; local gravity comes
//! from [`crate::earth`].

use std::f64::consts::PI;

/// One degree in radians.
pub const DEG: f64 = PI / 180.0;
/// One arcminute in radians.
pub const ARCMIN: f64 = DEG / 60.0;
/// One arcsecond in radians.
pub const ARCSEC: f64 = DEG / 3600.0;
/// One second of time in hours' terms: 3600 s per hour.
pub const SECONDS_PER_HOUR: f64 = 3600.0;
/// 1 °/s in rad/s.
pub const DEG_PER_S: f64 = DEG;
/// 1 °/s² in rad/s².
pub const DEG_PER_S2: f64 = DEG;
/// 1 °/h in rad/s.
pub const DEG_PER_HOUR: f64 = DEG / SECONDS_PER_HOUR;
/// 1 °/√h in rad/√s (angle random walk): (π/180)/60.
pub const DEG_PER_SQRT_HOUR: f64 = DEG / 60.0;
/// 1 °/h/√h in rad/s/√s (rate random walk).
pub const DEG_PER_HOUR_PER_SQRT_HOUR: f64 = DEG_PER_HOUR / 60.0;
/// Conventional standard gravity g₀ in m/s², the base of µg.
pub const STANDARD_GRAVITY: f64 = 9.806_65;
/// 1 µg (micro-g) in m/s².
pub const MICRO_G: f64 = 1e-6 * STANDARD_GRAVITY;
/// 1 µg/√Hz in m/s/√s (velocity random walk).
pub const MICRO_G_PER_SQRT_HZ: f64 = MICRO_G;
/// 1 µg/√h in m/s²/√s (acceleration random walk).
pub const MICRO_G_PER_SQRT_HOUR: f64 = MICRO_G / 60.0;
/// One part per million.
pub const PPM: f64 = 1e-6;

#[cfg(test)]
mod tests {
    use super::*;

    // Independent values quoted in docs/theory.md §0.
    #[test]
    fn arw_and_vrw_conversions_match_theory_section_0() {
        // 0.001 °/√h = 2.909e-7 rad/√s (four significant figures in docs/theory.md).
        assert!((0.001 * DEG_PER_SQRT_HOUR - 2.909e-7).abs() < 5e-11);
        // The same ARW is 0.06 °/h/√Hz: rad/√s → °/h/√Hz multiplies by 3600/DEG.
        assert!((0.001 * DEG_PER_SQRT_HOUR / DEG_PER_HOUR - 0.06).abs() < 1e-12);
        // 10 µg/√Hz = 9.8e-5 (m/s)/√s to two figures.
        assert!((10.0 * MICRO_G_PER_SQRT_HZ - 9.8e-5).abs() < 1e-6);
        // 1" = 4.848e-6 rad.
        assert!((ARCSEC - 4.848e-6).abs() < 1e-9);
    }
}
