//! The core strapdown on exact increments (docs/alignment.md): a still carrier stays put —
//! velocity < 1e-6 m/s and attitude drift < 1e-3" over 480 s at 100 Hz while the IMU turns at
//! 18 °/s — with both coning/sculling algorithms, forward and backward in time.

mod common;
use common::*;
use nalgebra::Vector3;
use rotalign_core::attitude::{dcm_from_heading_pitch_roll, phi_from_dcms};
use rotalign_core::scheme::SchemeKind;
use rotalign_core::strapdown::{Compensation, Strapdown};
use rotalign_core::truth::{generate, true_attitude_pn, Carrier, TruthConfig};
use rotalign_core::units::*;

#[test]
fn still_carrier_stays_put_forward_and_backward() {
    let site = carrier(39.9, 0.0).site;
    let car = Carrier { site, c_bn: dcm_from_heading_pitch_roll(33.0 * DEG, 0.7 * DEG, -0.5 * DEG) };
    for kind in SchemeKind::BUILTIN {
        let s = scheme(kind);
        let log = generate(&s, &car, &TruthConfig::new(100.0, 480.0, Vector3::zeros()).unwrap());
        for comp in [Compensation::OnePlusPrevious, Compensation::TwoSample] {
            let mut sd = Strapdown::new(&true_attitude_pn(&s, &car, 0.0), Vector3::zeros(), &site, comp, 1.0);
            for k in 0..log.len() {
                sd.update(&log.dtheta[k].into(), &log.dv[k].into(), log.dt(k));
            }
            let att = phi_from_dcms(&sd.c_pn(), &true_attitude_pn(&s, &car, 480.0)).norm() / ARCSEC;
            assert!(att < 1e-3 && sd.v_n.norm() < 1e-6, "{} {comp:?}: {att:e}\" {:e} m/s", kind.name(), sd.v_n.norm());
            // Backward: negated increments in reverse order return to the start.
            let mut back = Strapdown::new(&true_attitude_pn(&s, &car, 480.0), Vector3::zeros(), &site, comp, -1.0);
            for k in (0..log.len()).rev() {
                back.update(&(-Vector3::from(log.dtheta[k])), &(-Vector3::from(log.dv[k])), log.dt(k));
            }
            let att = phi_from_dcms(&back.c_pn(), &true_attitude_pn(&s, &car, 0.0)).norm() / ARCSEC;
            assert!(
                att < 1e-3 && back.v_n.norm() < 1e-6,
                "backward {} {comp:?}: {att:e}\" {:e} m/s",
                kind.name(),
                back.v_n.norm()
            );
        }
    }
}

#[test]
fn without_coning_correction_the_turning_imu_drifts() {
    // The control case: single-sample integration neglects Δθ_{k−1}×Δθ_k/12, whose Earth-rate ×
    // turntable-rate part is Ω cos L·ω²·h³/12 per step; it must show, or the test above proves
    // nothing about the correction.
    let car = carrier(39.9, 0.0);
    let s = scheme(SchemeKind::Improved);
    let log = truth(&s, &car, 480.0, 100.0);
    let mut sd = Strapdown::new(&true_attitude_pn(&s, &car, 0.0), Vector3::zeros(), &car.site, Compensation::None, 1.0);
    for k in 0..log.len() {
        sd.update(&log.dtheta[k].into(), &log.dv[k].into(), log.dt(k));
    }
    let att = phi_from_dcms(&sd.c_pn(), &true_attitude_pn(&s, &car, 480.0)).norm() / ARCSEC;
    assert!(att > 1e-3, "{att:e}");
}
