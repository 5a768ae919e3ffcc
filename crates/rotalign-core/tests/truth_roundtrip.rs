//! Truth round trip: a plain strapdown written here (DCMs and Rodrigues' formula, independent of
//! the core's quaternion strapdown) carries the exact truth increments of every built-in scheme
//! to the true attitude and zero velocity over 480 s, at 100 Hz and 1000 Hz, at 39.9°N and 35°S.
//!
//! Bounds (issue): 1e-3" in attitude, 1e-4 m/s in velocity. The integrator uses the
//! one-plus-previous coning/sculling terms and second-order rotation compensation
//! (⅙Δθ×(Δθ×Δv)); its own error is then O(ω³h⁴) per step, ≪ 1e-6" and 1e-6 m/s over 480 s, so
//! a failure means the truth is not exact. Without a lever arm the true velocity is zero; with one it is
//! C_p^n(θ̇ ẑ×r) (the sensor point circles the axis).
//!
//! A tilted IMU (C_p^b = Rz(θ)·C_t) is checked the same way against C_b^n·Rz(θ)·C_t: the
//! strapdown written here knows nothing of the tilt, so it only lands on that attitude if the
//! increments carry the coning of the IMU's up axis exactly.

mod common;
use common::*;
use nalgebra::{Matrix3, Vector3};
use rotalign_core::earth::Site;
use rotalign_core::scheme::SchemeKind;
use rotalign_core::truth::{generate, imu_attitude_pn, imu_velocity_n, Carrier, TruthConfig};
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
    round_trip_tilted(kind, lat, rate_hz, lever, [0.0, 0.0])
}

fn round_trip_tilted(kind: SchemeKind, lat: f64, rate_hz: f64, lever: Vector3<f64>, tilt: [f64; 2]) -> (f64, f64) {
    let s = scheme(kind);
    let site = Site::new(lat * DEG, 120.0).unwrap();
    let car = Carrier {
        site,
        c_bn: rotalign_core::attitude::dcm_from_heading_pitch_roll(217.0 * DEG, 0.4 * DEG, -1.1 * DEG),
    };
    let cfg = TruthConfig::new(rate_hz, 480.0, lever).unwrap().with_axis_tilt(tilt[0], tilt[1]).unwrap();
    let log = generate(&s, &car, &cfg);
    let mut sd = PlainStrapdown {
        c: imu_attitude_pn(&s, &car, &cfg, 0.0),
        v: imu_velocity_n(&s, &car, &cfg, 0.0),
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
            worst_att = worst_att.max(angle_between(&sd.c, &imu_attitude_pn(&s, &car, &cfg, t)));
            worst_vel = worst_vel.max((sd.v - imu_velocity_n(&s, &car, &cfg, t)).norm());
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

#[test]
fn tilted_imu_axis_cones_exactly() {
    // 0.5° and −0.3°: far above any real installation error, so a wrong coning term (e.g. the
    // table rate left on the IMU's z axis instead of C_tᵀẑ) would miss by ~tilt·θ̇·h per sample,
    // i.e. degrees over the log, against the 1e-3" bound.
    let tilt = [0.5 * DEG, -0.3 * DEG];
    for kind in [SchemeKind::Improved, SchemeKind::Continuous, SchemeKind::TwoPosition] {
        for lever in [Vector3::zeros(), Vector3::new(0.05, -0.03, 0.02)] {
            let (att, vel) = round_trip_tilted(kind, 39.9, 100.0, lever, tilt);
            assert!(att < 1e-3, "{}: attitude {att:e}\"", kind.name());
            assert!(vel < 1e-4, "{}: velocity {vel:e} m/s", kind.name());
        }
    }
}

#[test]
fn tilt_moves_the_imu_up_axis_off_the_table_axis() {
    // The IMU's z axis in b is Rz(θ)·C_t·ẑ: at θ = 0, C_t·ẑ = Rx(αx)·Ry(αy)·ẑ =
    // (sin αy, −sin αx cos αy, cos αx cos αy); its angle from the table axis is
    // acos(cos αx cos αy), and it keeps that angle as θ turns (the cone): its horizontal part
    // keeps the length √(sin²αy + sin²αx cos²αy) (compared as lengths: acos near 1 loses digits).
    let s = scheme(SchemeKind::Continuous);
    let car = Carrier { site: Site::new(0.7, 0.0).unwrap(), c_bn: Matrix3::identity() };
    let (ax, ay) = (100.0 * ARCSEC, -60.0 * ARCSEC);
    let cfg = TruthConfig::new(100.0, 30.0, Vector3::zeros()).unwrap().with_axis_tilt(ax, ay).unwrap();
    let z0 = imu_attitude_pn(&s, &car, &cfg, 0.0) * Vector3::z();
    assert!((z0 - Vector3::new(ay.sin(), -ax.sin() * ay.cos(), ax.cos() * ay.cos())).norm() < 1e-15);
    let radius = (ay.sin().powi(2) + (ax.sin() * ay.cos()).powi(2)).sqrt();
    for t in [3.0, 7.5, 12.0, 25.0] {
        let z = imu_attitude_pn(&s, &car, &cfg, t) * Vector3::z();
        assert!((z.xy().norm() - radius).abs() < 1e-15, "t = {t}");
        // and it does turn: the direction follows θ.
        assert!((z.xy() - z0.xy()).norm() > 1e-6 || (s.theta(t) / (2.0 * std::f64::consts::PI)).fract() < 1e-3);
    }
    assert!(TruthConfig::new(100.0, 1.0, Vector3::zeros()).unwrap().with_axis_tilt(0.02, 0.0).is_err());
}
