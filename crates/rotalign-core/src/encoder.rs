//! Encoder errors of a simulated log: what the logged angle θ_log is, given the true table
//! angle θ(t) of the scheme.
//!
//! θ_log(t_k) = Q( s·κ·θ(max(t_k − τ, 0)) + θ_off ),   Q(x) = q·round(x/q) (ties to even)
//!
//! * sense s = ±1: −1 is an encoder counting the other way (or wired reversed);
//! * scale κ > 0: 1 is exact; 180/π is an encoder logged in degrees;
//! * latency τ, s: the logged angle is the true angle τ earlier (τ < 0: it leads). Before the
//!   log the table is at rest at θ(0), hence the max(·, 0): the schedule's first piece is not
//!   extrapolated backwards;
//! * offset θ_off, rad: a zero-angle error (a constant; the carrier heading absorbs it);
//! * quantisation q (LSB), rad: 0 = off. The reading itself is rounded (an absolute encoder),
//!   so |θ_log − (s·κ·θ(t − τ) + θ_off)| ≤ q/2 at every sample.
//!
//! θ(t − τ) comes from the scheme's closed form, not from interpolating the logged samples, so
//! latency is exact for any τ (not only whole samples).
//!
//! API: [`EncoderErrors`] (`ideal()` = `Default`), [`EncoderErrors::validate`],
//! [`EncoderErrors::reading`], [`apply_encoder`].

use crate::error::{finite, non_negative, CoreError, CoreResult};
use crate::scheme::Scheme;
use crate::truth::ImuLog;

/// Largest |latency| accepted, s: beyond it the column is not the same encoder's time base.
const MAX_LATENCY_S: f64 = 10.0;

/// The encoder's error set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EncoderErrors {
    /// Sense, +1 or −1.
    pub sign: f64,
    /// Scale factor κ (1 = exact), > 0.
    pub scale: f64,
    /// Latency τ, s: θ_log(t) reads θ(t − τ).
    pub latency: f64,
    /// Quantisation step (LSB), rad; 0 = off.
    pub lsb: f64,
    /// Zero offset, rad.
    pub offset: f64,
}

impl EncoderErrors {
    /// A perfect encoder.
    pub fn ideal() -> Self {
        Self { sign: 1.0, scale: 1.0, latency: 0.0, lsb: 0.0, offset: 0.0 }
    }

    /// True when the encoder is perfect (the logged angle is the true one, untouched).
    pub fn is_ideal(&self) -> bool {
        *self == Self::ideal()
    }

    /// Check every field, naming it: sign ±1, scale finite > 0, |latency| ≤ 10 s, LSB ≥ 0,
    /// offset finite.
    pub fn validate(&self) -> CoreResult<()> {
        if !(self.sign == 1.0 || self.sign == -1.0) {
            return Err(CoreError::invalid("encoder sign", "+1 or -1"));
        }
        if !(self.scale.is_finite() && self.scale > 0.0) {
            return Err(CoreError::invalid("encoder scale", "a finite factor > 0 (1 = exact)"));
        }
        if !(self.latency.is_finite() && self.latency.abs() <= MAX_LATENCY_S) {
            return Err(CoreError::invalid("encoder latency", "a finite time within +-10 s"));
        }
        non_negative("encoder lsb", self.lsb)?;
        finite("encoder offset", self.offset)?;
        Ok(())
    }

    /// The logged angle at time t (s) for the true table angle of `scheme`, rad.
    pub fn reading(&self, scheme: &Scheme, t: f64) -> f64 {
        let x = self.sign * self.scale * scheme.theta((t - self.latency).max(0.0)) + self.offset;
        if self.lsb > 0.0 {
            (x / self.lsb).round_ties_even() * self.lsb
        } else {
            x
        }
    }
}

impl Default for EncoderErrors {
    fn default() -> Self {
        Self::ideal()
    }
}

/// Replace the log's encoder column by what the encoder `enc` logs for `scheme`. A perfect
/// encoder leaves the column untouched; a log without the column gets one.
pub fn apply_encoder(enc: &EncoderErrors, scheme: &Scheme, log: &mut ImuLog) -> CoreResult<()> {
    enc.validate()?;
    if enc.is_ideal() && log.theta.is_some() {
        return Ok(());
    }
    log.theta = Some(log.t.iter().map(|&t| enc.reading(scheme, t)).collect());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scheme::{SchemeKind, SchemeParams};

    #[test]
    fn bad_fields_are_named() {
        let bad = [
            (EncoderErrors { sign: 0.5, ..EncoderErrors::ideal() }, "encoder sign"),
            (EncoderErrors { scale: 0.0, ..EncoderErrors::ideal() }, "encoder scale"),
            (EncoderErrors { latency: f64::NAN, ..EncoderErrors::ideal() }, "encoder latency"),
            (EncoderErrors { lsb: -1e-6, ..EncoderErrors::ideal() }, "encoder lsb"),
            (EncoderErrors { offset: f64::INFINITY, ..EncoderErrors::ideal() }, "encoder offset"),
        ];
        for (e, field) in bad {
            let msg = e.validate().unwrap_err().to_string();
            assert!(msg.starts_with(field), "{msg}");
        }
    }

    #[test]
    fn before_the_log_the_table_is_at_rest() {
        // θ(t − τ) for t < τ is θ(0): the improved scheme starts a move at t = 0 with θ = 0.
        let s = Scheme::builtin(SchemeKind::Improved, &SchemeParams::paper()).unwrap();
        let e = EncoderErrors { latency: 0.5, ..EncoderErrors::ideal() };
        assert_eq!(e.reading(&s, 0.2), 0.0);
    }
}
