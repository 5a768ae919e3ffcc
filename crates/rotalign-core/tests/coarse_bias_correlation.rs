//! The coarse stage's cross-covariance of the attitude error with the accelerometer bias.
//!
//! After a still window the level error *is* the horizontal bias seen through gravity: the
//! attitude that makes the mean specific force vertical tilts by φ_E = −∇_N/g, φ_N = ∇_E/g
//! (∇ in n), whatever the method. So Cov(φ_E, ∇_N) = −σ∇²/g, Cov(φ_N, ∇_E) = +σ∇²/g, and the
//! correlation is −1 / +1 up to the white-noise share of the level variance (3N_a²/(g²T) for
//! the analytic method: ≤ 1e-3 of the bias share here). A closed form, no Monte Carlo.
//!
//! The inertial-frame method sees the same for a tilt about north (tilt and bias trace the
//! same cone about the Earth's axis), but a tilt about east changes the cone's half-angle (the
//! latitude, which it knows) and is told from a bias in part by the curvature of the gravity
//! integral over the window; there Cov(φ_E, ∇_N) lies between −σ∇²/g and 0.

mod common;
use common::*;
use rotalign_core::align::coarse::{coarse_align, CoarseMethod};
use rotalign_core::units::*;

#[test]
fn still_window_level_error_is_the_bias_over_g() {
    let s = scheme(rotalign_core::scheme::SchemeKind::Static);
    let car = carrier(39.9, 30.0);
    let log = truth(&s, &car, 60.0, 100.0);
    for method in [CoarseMethod::Inertial, CoarseMethod::Analytic] {
        let mut cfg = theory_align(39.9);
        cfg.coarse.method = method;
        // A bias prior 20× the white-noise level share, so the correlation is ±1 to 0.3%.
        cfg.coarse.accel_bias = 1000.0 * MICRO_G;
        let r = coarse_align(&log, &cfg.site, &cfg.coarse, &nalgebra::Vector3::zeros()).unwrap();
        // Cov(φ, ∇^n) = Cov(φ, ∇^p)·Cᵀ.
        let x = r.phi_accel_cross * r.c_pn_start.transpose();
        let g = cfg.site.gravity();
        let s2 = cfg.coarse.accel_bias.powi(2);
        let expect_e_n = -s2 / g;
        let expect_n_e = s2 / g;
        assert!((x[(1, 0)] - expect_n_e).abs() < 0.01 * expect_n_e.abs(), "{method:?} {x}");
        let p = r.phi_covariance;
        let corr_n = x[(1, 0)] / (p[(1, 1)] * s2).sqrt();
        assert!(corr_n > 0.99, "{method:?} correlation {corr_n}");
        if method == CoarseMethod::Analytic {
            assert!((x[(0, 1)] - expect_e_n).abs() < 0.01 * expect_e_n.abs(), "{x}");
            let corr_e = x[(0, 1)] / (p[(0, 0)] * s2).sqrt();
            assert!(corr_e < -0.99, "correlation {corr_e}");
            // The heading sees the bias through the tilt of the Earth rate: tan L·∇_E/g.
            let expect_u_e = cfg.site.lat.tan() * s2 / g;
            assert!((x[(2, 0)] - expect_u_e).abs() < 0.01 * expect_u_e, "{x}");
        } else {
            assert!(x[(0, 1)] < 0.0 && x[(0, 1)] > 1.01 * expect_e_n, "{x}");
        }
        // The vertical bias does not tilt: no correlation with the z column.
        assert!(x.column(2).norm() < 1e-3 * s2 / g, "{x}");
    }
}
