//! The step of a quantised encoder column: an angle read in whole LSB.
//!
//! API: [`encoder_lsb`] (the LSB of a θ column, or `None`), [`quantised_encoder_sigma`] (the
//! encoder aid's noise floor for it).
//!
//! An encoder read in whole steps q logs θ_k = n_k·q (plus a constant offset), so every
//! difference θ_k − θ_{k−1} is an integer multiple of q. The LSB is their greatest common
//! divisor, found by Euclid's algorithm on the differences with a tolerance far below any real
//! LSB (1e-10 rad = 2e-5″, against 0.15″ for a 23-bit encoder; a step below 0.002″ is not taken) and far above the round-off of
//! the differences (about 1e-14 rad for |θ| of a few hundred rad). A column is called quantised
//! only when its differences take at least two distinct non-zero multiples of the step: an
//! exact turn at a constant rate (one multiple only) is not a quantisation, and an encoder with
//! read noise has no common divisor above the tolerance.
//!
//! Why a floor of 0.75 q: the reading error is bounded, |e| ≤ q/2, but not white: while the
//! table rests, or turns by a whole number of steps per filter step, it repeats exactly from one
//! update to the next, so a window of encoder innovations does not average it out. With the
//! aid's σ at least 0.75 q, one update's normalised innovation from the reading error is at most
//! (0.5/0.75)² = 0.44 whatever the correlation, below the innovation monitor's upper band (≥ 1
//! for any window), with room for the filter's own part. At q/√12 (the error's RMS) a 16-bit
//! encoder (q = 19.8″) trips the encoder monitor on clean logs.

/// Differences below this are read as a repeated reading (rad).
const TOLERANCE: f64 = 1e-10;

/// Smallest LSB taken for one (rad): 0.002″, ten times finer than a 26-bit encoder's 0.019″.
/// Euclid on differences that share no step wanders down to the tolerance, not to this.
const MIN_LSB: f64 = 1e-8;

/// The aid's σ floor as a multiple of the LSB (module notes).
pub const LSB_SIGMA_FACTOR: f64 = 0.75;

/// Remainder of `a` modulo `b` folded to [0, b/2]: a float difference that is a multiple of b
/// up to round-off leaves a remainder near 0 or near b, both read as 0.
fn folded_rem(a: f64, b: f64) -> f64 {
    let r = a % b;
    r.min(b - r)
}

/// Greatest common divisor of two positive steps, to `TOLERANCE`.
fn gcd(mut a: f64, mut b: f64) -> f64 {
    if a < b {
        std::mem::swap(&mut a, &mut b);
    }
    while b > TOLERANCE {
        let r = folded_rem(a, b);
        a = b;
        b = r;
    }
    a
}

/// The LSB of a quantised θ column, rad, or `None` when the column is not quantised (read
/// noise, an exact constant-rate turn, too few moves, or no column).
pub fn encoder_lsb(theta: &[f64]) -> Option<f64> {
    let steps: Vec<f64> = theta.windows(2).map(|w| (w[1] - w[0]).abs()).filter(|d| *d > TOLERANCE).collect();
    if steps.len() < 10 {
        return None;
    }
    let mut q = steps[0];
    for &d in &steps[1..] {
        q = gcd(q, d);
        if q < MIN_LSB {
            return None;
        }
    }
    // At least two distinct multiples, and every step a multiple to well within the tolerance.
    let mut multiples: Vec<f64> = steps.iter().map(|d| (d / q).round()).collect();
    if steps.iter().zip(&multiples).any(|(d, m)| (d - m * q).abs() > 1e-3 * q) {
        return None;
    }
    multiples.sort_by(f64::total_cmp);
    multiples.dedup();
    (multiples.len() >= 2).then_some(q)
}

/// The encoder aid's σ for a column quantised with step `lsb` (rad): the given σ, raised to
/// [`LSB_SIGMA_FACTOR`]·lsb.
pub fn quantised_encoder_sigma(sigma: f64, lsb: f64) -> f64 {
    sigma.max(LSB_SIGMA_FACTOR * lsb)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::ARCSEC;

    /// A table turning 180° back and forth with acceleration limits, read by an encoder of
    /// step q (or exactly when q = 0), 100 Hz, with an offset.
    fn column(q: f64, noise: f64) -> Vec<f64> {
        let mut state = 12345_u64;
        (0..20_000)
            .map(|k| {
                let t = k as f64 * 0.01;
                let theta = 0.3 + std::f64::consts::PI * (0.5 - 0.5 * (0.1 * t).cos());
                // A small deterministic pseudo-noise (LCG), enough to break any common divisor.
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                let u = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                let read = theta + noise * u;
                if q > 0.0 {
                    (read / q).round() * q
                } else {
                    read
                }
            })
            .collect()
    }

    #[test]
    fn the_step_of_a_quantised_column_is_found() {
        for bits in [14, 16, 20, 23] {
            let q = std::f64::consts::TAU / f64::from(1u32 << bits);
            let lsb = encoder_lsb(&column(q, 0.0)).expect("quantised");
            assert!((lsb - q).abs() < 1e-9 * q, "{bits} bits: {lsb} against {q}");
        }
        // 20″ and 300″ steps (not a power-of-two fraction of a turn).
        for a in [20.0, 300.0] {
            let q = a * ARCSEC;
            let lsb = encoder_lsb(&column(q, 0.0)).expect("quantised");
            assert!((lsb - q).abs() < 1e-9 * q);
        }
    }

    #[test]
    fn an_exact_or_noisy_column_is_not_quantised() {
        assert_eq!(encoder_lsb(&column(0.0, 0.0)), None);
        assert_eq!(encoder_lsb(&column(0.0, 1.0 * ARCSEC)), None);
        // An exact constant-rate turn: every difference is the same single multiple.
        let constant: Vec<f64> = (0..5000).map(|k| k as f64 * 3.1e-3).collect();
        assert_eq!(encoder_lsb(&constant), None);
        // A table at rest the whole log, and an empty column.
        assert_eq!(encoder_lsb(&[0.5; 1000]), None);
        assert_eq!(encoder_lsb(&[]), None);
    }

    #[test]
    fn the_floor_bounds_one_update_by_the_reading_error() {
        // |e| ≤ q/2 and σ ≥ 0.75 q: (e/σ)² ≤ 4/9 < 1.
        let q = 20.0 * ARCSEC;
        let s = quantised_encoder_sigma(2.0 * ARCSEC, q);
        assert!(((0.5 * q) / s).powi(2) <= 4.0 / 9.0 + 1e-12);
        assert_eq!(quantised_encoder_sigma(30.0 * ARCSEC, q), 30.0 * ARCSEC);
    }
}
