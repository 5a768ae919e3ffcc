//! Truth round trip: a plain strapdown written here (DCMs and Rodrigues' formula, independent of
//! the core's quaternion strapdown) carries the exact truth increments of every built-in scheme
//! to the true attitude and zero velocity over 480 s, at 100 Hz and 1000 Hz, at 39.9°N and 35°S.
//!
//! Bounds (issue): 1e-3" in attitude, 1e-4 m/s in velocity. The integrator uses the
//! one-plus-previous coning/sculling terms and second-order rotation compensation
//! (⅙Δθ×(Δθ×Δv)); its own error is then O(ω³h⁴) per step, ≪ 1e-6" and 1e-6 m/s over 480 s, so
//! a failure means the truth is not exact. Without a lever arm the true velocity is zero; with one it is
//! C_p^n(θ̇ ẑ×r) (the sensor point circles the axis).

mod common;
use common::*;
use nalgebra::{Matrix3, Vector3};
use rotalign_core::earth::Site;
use rotalign_core::scheme::SchemeKind;
use rotalign_core::truth::{generate, true_attitude_pn, true_velocity_n, Carrier, TruthConfig};
use rotalign_core::units::*;

fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// exp([v×]) by Rodrigues' formula.
fn rodrigues(v: &Vector3<f64>) -> Matrix3<f64> {
    let a = v.norm();
    let k = skew(v);
    if a < 1e-6 {
        Matrix3::identity() + k * (1.0 - a * a / 6.0) + k * k * (0.5 - a * a / 24.0)
    } else {
        Matrix3::identity() + k * (a.sin() / a) + k * k * ((1.0 - a.cos()) / (a * a))
    }
}

/// Angle (rad) of the small rotation between two DCMs: |vee(R − Rᵀ)|/2 = sin(angle) (the
/// trace/acos form loses half the digits near zero).
fn angle_between(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    let r = a * b.transpose();
    let d = r - r.transpose();
    (0.5 * Vector3::new(d[(2, 1)], d[(0, 2)], d[(1, 0)]).norm()).asin()
}

struct PlainStrapdown {
    c: Matrix3<f64>,
    v: Vector3<f64>,
    w_ie: Vector3<f64>,
    g: Vector3<f64>,
    prev: (Vector3<f64>, Vector3<f64>),
}

impl PlainStrapdown {
    fn step(&mut self, dth: Vector3<f64>, dv: Vector3<f64>, h: f64) {
        let (th0, v0) = self.prev;
        let phi = dth + th0.cross(&dth) / 12.0;
        let scull = (th0.cross(&dv) + v0.cross(&dth)) / 12.0;
        let zeta = self.w_ie * h;
        let dv_n = (Matrix3::identity() - 0.5 * skew(&zeta))
            * self.c
            * (dv + 0.5 * dth.cross(&dv) + dth.cross(&dth.cross(&dv)) / 6.0 + scull);
        let v_mid = self.v + 0.5 * (dv_n + self.g * h);
        self.v += dv_n + (self.g - 2.0 * self.w_ie.cross(&v_mid)) * h;
        self.c = rodrigues(&(-zeta)) * self.c * rodrigues(&phi);
        self.prev = (dth, dv);
    }
}

fn round_trip(kind: SchemeKind, lat: f64, rate_hz: f64, lever: Vector3<f64>) -> (f64, f64) {
    let s = scheme(kind);
    let site = Site::new(lat * DEG, 120.0).unwrap();
    let car = Carrier {
        site,
        c_bn: rotalign_core::attitude::dcm_from_heading_pitch_roll(217.0 * DEG, 0.4 * DEG, -1.1 * DEG),
    };
    let log = generate(&s, &car, &TruthConfig::new(rate_hz, 480.0, lever).unwrap());
    let mut sd = PlainStrapdown {
        c: true_attitude_pn(&s, &car, 0.0),
        v: true_velocity_n(&s, &car, &lever, 0.0),
        w_ie: site.omega_ie_n(),
        g: site.gravity_n(),
        prev: (Vector3::zeros(), Vector3::zeros()),
    };
    let (mut worst_att, mut worst_vel) = (0.0f64, 0.0f64);
    for k in 0..log.len() {
        sd.step(log.dtheta[k].into(), log.dv[k].into(), log.dt(k));
        // Check every simulated second.
        if (k + 1) % rate_hz as usize == 0 {
            let t = log.t[k];
            worst_att = worst_att.max(angle_between(&sd.c, &true_attitude_pn(&s, &car, t)));
            worst_vel = worst_vel.max((sd.v - true_velocity_n(&s, &car, &lever, t)).norm());
        }
    }
    (worst_att / ARCSEC, worst_vel)
}

#[test]
fn every_builtin_scheme_both_rates_both_hemispheres() {
    for kind in SchemeKind::BUILTIN {
        for lat in [39.9, -35.0] {
            for rate in [100.0, 1000.0] {
                let (att, vel) = round_trip(kind, lat, rate, Vector3::zeros());
                assert!(att < 1e-3, "{} {lat} {rate} Hz: attitude {att:e}\"", kind.name());
                assert!(vel < 1e-4, "{} {lat} {rate} Hz: velocity {vel:e} m/s", kind.name());
            }
        }
    }
}

#[test]
fn lever_arm_centripetal_and_tangential() {
    for kind in [SchemeKind::Improved, SchemeKind::Continuous, SchemeKind::TwoPosition] {
        let (att, vel) = round_trip(kind, 39.9, 100.0, Vector3::new(0.05, -0.03, 0.02));
        assert!(att < 1e-3, "{}: {att:e}", kind.name());
        assert!(vel < 1e-4, "{}: {vel:e}", kind.name());
    }
}
