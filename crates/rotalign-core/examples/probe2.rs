#[path = "../tests/common/mod.rs"]
mod common;
use common::*;
use nalgebra::Vector3;
use rotalign_core::align::align;
use rotalign_core::attitude::phi_from_dcms;
use rotalign_core::scheme::SchemeKind;
use rotalign_core::truth::{generate, true_attitude_pn, TruthConfig};
use rotalign_core::units::*;
fn main() {
    let car = carrier(39.9, 0.0);
    for kind in [SchemeKind::TwoPosition, SchemeKind::Typical, SchemeKind::Improved] {
        let s = scheme(kind);
        for r in [Vector3::new(0.005, 0., 0.), Vector3::new(0.05, 0., 0.), Vector3::new(0., 0.05, 0.)] {
            let log = generate(&s, &car, &TruthConfig::new(100.0, 480.0, r).unwrap());
            let mut cfg = theory_align(39.9);
            cfg.initial_c_pn = Some(true_attitude_pn(&s, &car, 0.0));
            let res = align(&log, &cfg).unwrap();
            let c0e = phi_from_dcms(&res.coarse.c_pn_start, &true_attitude_pn(&s, &car, 0.0)) / ARCSEC;
            let phi = phi_from_dcms(&res.imu.c_n, &true_attitude_pn(&s, &car, 480.0)) / ARCSEC;
            println!(
                "{:12} r {:?} truth-init phiU {:8.2}  (coarse err would be {:.1}\")",
                kind.name(),
                r.as_slice(),
                phi.z,
                c0e.z
            );
        }
    }
}
