//! Coarse alignment on error-free data is exact: every scheme, tilted carrier, both
//! hemispheres, windows 5–120 s (issue #7; the normal-equation solve lost the heading — 30° —
//! below ~60 s because squaring the 1/(Ω cos L τ) conditioning exceeds double precision).
//!
//! Tolerance. The data are exact, so the only errors are rounding and the strapdown's own
//! algorithmic error, which `strapdown_still.rs` bounds by δV = 1e-6 m/s and 1e-3" over 480 s on
//! the same kind of log. A velocity error δV at the epochs moves the heading by at most about
//! δV over the heading signal of the last epoch, the cross-gravity part g·Ω cos L·T²/2 of
//! V^{i0}(T); the least-squares fit over all epochs weighs the earlier, smaller ones too, so we
//! allow 3× that, plus 1e-3". Level: 3·δV/(gT) + 1e-3". Rounding (eps·cond ≈ 2e-16·1e7 at the
//! worst case) is 1e-9 rad, far below either.

mod common;
use common::*;
use nalgebra::Vector3;
use rotalign_core::align::coarse::coarse_align;
use rotalign_core::attitude::{dcm_from_heading_pitch_roll, heading_pitch_roll_from_dcm, wrap_pi};
use rotalign_core::earth::{Site, OMEGA_IE};
use rotalign_core::scheme::{Scheme, SchemeKind, SchemeParams};
use rotalign_core::truth::{true_attitude_pn, Carrier};
use rotalign_core::units::*;

const DV_STRAPDOWN: f64 = 1e-6;

fn scheme_early(kind: SchemeKind) -> Scheme {
    let mut p = SchemeParams::paper();
    if kind == SchemeKind::TwoPosition {
        p.dwell = 30.0;
    }
    Scheme::builtin(kind, &p).unwrap()
}

#[test]
fn coarse_is_exact_on_ideal_data() {
    // Every built-in scheme; two-position with the move at 30 s so the windows include it.
    let kinds = SchemeKind::BUILTIN;
    for kind in kinds {
        for lat in [39.9, -39.9, 80.0, -80.0] {
            let s = scheme_early(kind);
            let site = Site::new(lat * DEG, 50.0).unwrap();
            let car = Carrier { site, c_bn: dcm_from_heading_pitch_roll(30.0 * DEG, 2.0 * DEG, -3.0 * DEG) };
            let log = truth(&s, &car, 121.0, 100.0);
            let (ht, pt, rt) = heading_pitch_roll_from_dcm(&true_attitude_pn(&s, &car, log.t_start));
            let mut cfg = theory_align(lat);
            for w in [5.0, 10.0, 20.0, 60.0, 120.0] {
                cfg.coarse.duration = w;
                let r = coarse_align(&log, &cfg.site, &cfg.coarse, &Vector3::zeros()).unwrap();
                let (h, p, rl) = heading_pitch_roll_from_dcm(&r.c_pn_start);
                let g = site.gravity();
                let tol_h = 3.0 * DV_STRAPDOWN / (g * OMEGA_IE * site.lat.cos() * w * w / 2.0) + 1e-3 * ARCSEC;
                let tol_l = 3.0 * DV_STRAPDOWN / (g * w) + 1e-3 * ARCSEC;
                let (eh, ep, er) = (wrap_pi(h - ht), p - pt, wrap_pi(rl - rt));
                let what = format!("{} lat {lat} window {w} s", kind.name());
                assert!(eh.abs() < tol_h, "{what}: heading {}\" > {}\"", eh / ARCSEC, tol_h / ARCSEC);
                assert!(ep.abs() < tol_l && er.abs() < tol_l, "{what}: level {}\" {}\"", ep / ARCSEC, er / ARCSEC);
            }
        }
    }
}

/// A window longer than the log is fitted to it and says so.
#[test]
fn short_log_raises_short_window() {
    let s = scheme(SchemeKind::Improved);
    let car = carrier(39.9, 0.0);
    let log = truth(&s, &car, 30.0, 100.0);
    let cfg = theory_align(39.9);
    let r = coarse_align(&log, &cfg.site, &cfg.coarse, &Vector3::zeros()).unwrap();
    let f = r.findings();
    assert_eq!(f.len(), 1);
    assert_eq!(f[0].code, "short_window");
    assert!((f[0].value("used_s").unwrap() - 30.0).abs() < 0.02);
    // The full window raises nothing.
    let log = truth(&s, &car, 61.0, 100.0);
    assert!(coarse_align(&log, &cfg.site, &cfg.coarse, &Vector3::zeros()).unwrap().findings().is_empty());
}
