//! Encoder errors of the simulator, each against its closed form on the scheme's analytic θ(t)
//! (scheme.rs: θ is a polynomial per piece, so θ(t − τ) is exact for any τ).
//!
//! * latency τ: θ_log(t_k) = θ(t_k − τ) exactly (same f64 expression), and for τ = one
//!   sample it equals the previous sample's true angle up to the time base's round-off;
//! * sense and scale: θ_log = s·κ·θ(t), checked against the truth column generated independently
//!   by the truth stream (equal to ~1e-15 rad: the stream evaluates the same piece polynomial);
//! * quantisation q: |θ_log − θ| ≤ q/2 and θ_log/q an integer;
//! * offset: θ_log − θ = θ_off;
//! * the perfect encoder leaves the truth column bit for bit.

mod common;
use common::*;
use nalgebra::Vector3;
use rotalign_core::encoder::{apply_encoder, EncoderErrors};
use rotalign_core::scheme::SchemeKind;
use rotalign_core::truth::{generate, Carrier, ImuLog, TruthConfig};
use rotalign_core::units::*;

fn truth(kind: SchemeKind) -> (rotalign_core::scheme::Scheme, ImuLog) {
    let s = scheme(kind);
    let car = Carrier {
        site: rotalign_core::earth::Site::new(39.9 * DEG, 50.0).unwrap(),
        c_bn: nalgebra::Matrix3::identity(),
    };
    let log = generate(&s, &car, &TruthConfig::new(100.0, 60.0, Vector3::zeros()).unwrap());
    (s, log)
}

fn logged(enc: EncoderErrors, kind: SchemeKind) -> (rotalign_core::scheme::Scheme, ImuLog, Vec<f64>) {
    let (s, log) = truth(kind);
    let true_theta = log.theta.clone().unwrap();
    let mut out = log;
    apply_encoder(&enc, &s, &mut out).unwrap();
    (s, out, true_theta)
}

#[test]
fn perfect_encoder_is_the_truth_bit_for_bit() {
    let (_, log, th) = logged(EncoderErrors::ideal(), SchemeKind::Improved);
    assert_eq!(log.theta.unwrap(), th);
}

#[test]
fn latency_reads_the_angle_tau_earlier() {
    for tau in [0.01, 0.0237, -0.004] {
        let enc = EncoderErrors { latency: tau, ..EncoderErrors::ideal() };
        let (s, log, th) = logged(enc, SchemeKind::Improved);
        let lg = log.theta.unwrap();
        for (k, &t) in log.t.iter().enumerate() {
            assert_eq!(lg[k], s.theta((t - tau).max(0.0)), "tau {tau} k {k}");
        }
        if tau == 0.01 {
            // One sample late at 100 Hz: the previous sample's true angle. t_k − τ differs from
            // t_{k−1} by round-off (~1e-14 s), times θ̇ ≤ 0.32 rad/s: < 1e-13 rad.
            for k in 1..lg.len() {
                assert!((lg[k] - th[k - 1]).abs() < 1e-13, "k {k}: {}", lg[k] - th[k - 1]);
            }
            // and differs from the truth by θ̇·τ during moves (0.18°/sample at 18°/s).
            let worst = lg.iter().zip(&th).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            assert!((worst - 18.0 * DEG * 0.01).abs() < 1e-9, "{worst}");
        }
    }
}

#[test]
fn sense_and_scale_multiply_the_true_angle() {
    // The continuous scheme turns through many radians: the relative bound 1e-14 covers the two
    // evaluations of the same piece polynomial (stream vs scheme.theta) and the product.
    for (sign, scale) in [(-1.0, 1.0), (1.0, 1.001), (1.0, 180.0 / std::f64::consts::PI), (-1.0, 0.999)] {
        let enc = EncoderErrors { sign, scale, ..EncoderErrors::ideal() };
        let (_, log, th) = logged(enc, SchemeKind::Continuous);
        for (a, b) in log.theta.unwrap().iter().zip(&th) {
            assert!((a - sign * scale * b).abs() <= 1e-14 * (1.0 + (scale * b).abs()), "{a} vs {b}");
        }
    }
}

#[test]
fn quantisation_rounds_the_reading_to_whole_lsb() {
    let lsb = 20.0 * ARCSEC;
    let enc = EncoderErrors { lsb, ..EncoderErrors::ideal() };
    let (_, log, th) = logged(enc, SchemeKind::Continuous);
    let lg = log.theta.unwrap();
    let mut worst = 0.0f64;
    for (a, b) in lg.iter().zip(&th) {
        // A round-off of 1e-15 rad on either side of a tie is allowed for.
        assert!((a - b).abs() <= 0.5 * lsb + 1e-15, "{a} vs {b}");
        let n = a / lsb;
        assert!((n - n.round()).abs() < 1e-9, "{n} LSB");
        worst = worst.max((a - b).abs());
    }
    // 6000 samples cover the rounding interval densely (continuous rotation: θ/q not periodic in
    // k), so the worst error reaches within 1 % of q/2: the quantiser is not finer than asked.
    assert!(worst > 0.49 * lsb, "{}", worst / lsb);
}

#[test]
fn offset_adds_a_constant() {
    let off = 123.0 * ARCSEC;
    let enc = EncoderErrors { offset: off, ..EncoderErrors::ideal() };
    let (_, log, th) = logged(enc, SchemeKind::Improved);
    for (a, b) in log.theta.unwrap().iter().zip(&th) {
        assert!((a - b - off).abs() < 1e-15, "{}", a - b - off);
    }
}

#[test]
fn invalid_encoder_leaves_the_log_alone() {
    let (s, log) = truth(SchemeKind::Improved);
    let mut out = log.clone();
    let enc = EncoderErrors { sign: 0.0, ..EncoderErrors::ideal() };
    assert!(apply_encoder(&enc, &s, &mut out).unwrap_err().to_string().starts_with("encoder sign"));
    assert_eq!(out, log);
}
