#[path = "../tests/common/mod.rs"]
mod common;
use common::*;
use nalgebra::Vector3;
use rotalign_core::align::align;
use rotalign_core::attitude::{dcm_from_heading_pitch_roll, phi_from_dcms};
use rotalign_core::scheme::SchemeKind;
use rotalign_core::truth::{generate, Carrier, ImuLog, TruthConfig};
use rotalign_core::units::*;
fn res(kind: SchemeKind, car: &Carrier, lever: Vector3<f64>, comp: bool, f: &dyn Fn(&mut ImuLog)) -> Vector3<f64> {
    let s = scheme(kind);
    let mut log = generate(&s, car, &TruthConfig::new(100.0, 480.0, lever).unwrap());
    f(&mut log);
    let mut cfg = theory_align(car.site.lat.to_degrees());
    if comp {
        cfg.fine.lever_arm = lever;
    }
    let r = align(&log, &cfg).unwrap();
    let c_end = rotalign_core::truth::true_attitude_pn(&s, car, 480.0);
    phi_from_dcms(&r.imu.c_n, &c_end) / ARCSEC
}
fn ramp_int(t0: f64, t1: f64, d: f64, tr: f64) -> f64 {
    // ∫ ramp 0..d over tr then hold
    let g = |t: f64| if t <= tr { d * t * t / (2.0 * tr) } else { d * tr / 2.0 + d * (t - tr) };
    g(t1) - g(t0)
}
fn main() {
    let car = carrier(39.9, 0.0);
    let kinds = [
        SchemeKind::Static,
        SchemeKind::TwoPosition,
        SchemeKind::Continuous,
        SchemeKind::Typical,
        SchemeKind::Improved,
    ];
    for kind in kinds {
        let d = 0.005 * DEG_PER_HOUR;
        let rh = res(kind, &car, Vector3::zeros(), false, &|l: &mut ImuLog| {
            for k in 0..l.len() {
                let (t0, t1) = (l.t[k] - l.dt(k), l.t[k]);
                let e = ramp_int(t0, t1, d, 200.0);
                l.dtheta[k][0] += e;
                l.dtheta[k][1] += e;
            }
        });
        let ra = res(kind, &car, Vector3::zeros(), false, &|l: &mut ImuLog| {
            for k in 0..l.len() {
                let (t0, t1) = (l.t[k] - l.dt(k), l.t[k]);
                let e = ramp_int(t0, t1, d, 200.0);
                for i in 0..3 {
                    l.dtheta[k][i] += e;
                }
            }
        });
        let w = 0.01 * DEG_PER_HOUR;
        let tau = 300.0;
        let wu = res(kind, &car, Vector3::zeros(), false, &|l: &mut ImuLog| {
            for k in 0..l.len() {
                let (t0, t1) = (l.t[k] - l.dt(k), l.t[k]);
                let e = w * tau * ((-t0 / tau).exp() - (-t1 / tau).exp());
                l.dtheta[k][0] += e;
                l.dtheta[k][1] += e;
            }
        });
        let lv_u = res(kind, &car, Vector3::new(0.05, 0.0, 0.0), false, &|_l: &mut ImuLog| {});
        let lv_c = res(kind, &car, Vector3::new(0.05, 0.0, 0.0), true, &|_l: &mut ImuLog| {});
        let lv_u5 = res(kind, &car, Vector3::new(0.005, 0.0, 0.0), false, &|_l: &mut ImuLog| {});
        println!(
            "{:12} ramp_h {:7.2} ramp_3 {:7.2} warm {:7.2} lever5cm_uncomp {:8.2} comp {:6.2} lever5mm_uncomp {:7.2}",
            kind.name(),
            rh.z,
            ra.z,
            wu.z,
            lv_u.z,
            lv_c.z,
            lv_u5.z
        );
    }
    // tilted carrier, axis bias 0.364 deg/h, scheme c
    for (h, p, r) in [(0.0, 0.0, 0.0), (0.0, 0.0, 0.67), (0.0, 0.0, -0.67), (90.0, 0.67, 0.0), (0.0, 0.67, 0.0)] {
        let car = Carrier { site: car.site, c_bn: dcm_from_heading_pitch_roll(h * DEG, p * DEG, r * DEG) };
        let e = 0.364 * DEG_PER_HOUR;
        let v = res(SchemeKind::Improved, &car, Vector3::zeros(), false, &|l: &mut ImuLog| {
            for k in 0..l.len() {
                let hh = l.dt(k);
                l.dtheta[k][2] += e * hh;
            }
        });
        println!("tilt h{h} p{p} r{r}: phiU {:.2}", v.z);
    }
}
