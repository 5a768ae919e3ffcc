//! docs/theory.md §3 test vectors (TV1–TV6, corrected eq. 5 and eq. 22, §3.2 window residuals,
//! §3.5 ⟨|θ̇|⟩) reproduced by the modulation analysis.
//!
//! The library integrates exactly (Gauss–Legendre per schedule piece, round-off limited), so the
//! closed forms are asserted to 1e-12 relative where the quantity is O(1) and the integrand's
//! magnitude is of the size of the result; docs/theory.md's printed numbers are asserted to half a unit
//! of their last printed digit, except those docs/theory.md obtained from 1 ms trapezoid runs (its
//! Appendix A.1, rated there at ~1e-5), which get a 2e-5 band: S = 6.36881 (closed form
//! 6.368797) and ⟨cos θ⟩ = −0.088366 (closed form −Ts/(T_m + Ts) = −0.0883773).

#[path = "modulation_support.rs"]
mod support;

use nalgebra::{Complex, Matrix2, Matrix3, Vector3};
use rotalign_core::attitude::rz;
use rotalign_core::modulation::{analyze, carrier_moments, misalignment_path_b, window_stats};
use rotalign_core::scheme::{AxisSchedule, Piece, Scheme, SchemeKind, SchemeParams};
use rotalign_core::sensor::{Misalignment, SensorModel};
use rotalign_core::units::{ARCSEC, DEG_PER_HOUR, DEG_PER_S};
use std::f64::consts::PI;
use support::*;

/// The four-move schemes and b4 with the windows of one full period each, started at several
/// points of the cycle (a periodic integrand has the same mean over any whole period), and (a)
/// after its spin-up lead.
fn whole_periods() -> Vec<(Scheme, f64, f64)> {
    let mut out = Vec::new();
    for kind in [SchemeKind::Typical, SchemeKind::Typical4, SchemeKind::Improved] {
        let s = paper(kind);
        let tp = s.period().unwrap();
        for t0 in [0.0, 7.3, 3.0 * tp + 0.1234] {
            out.push((s.clone(), t0, t0 + tp));
        }
    }
    let a = paper(SchemeKind::Continuous);
    let turn = 2.0 * PI / RATE;
    for t0 in [t_acc(), t_acc() + 3.7, 100.0] {
        out.push((a.clone(), t0, t0 + turn));
    }
    out
}

// TV1 (docs/theory.md §3.2): any constant ε^p over a whole period of (a), (b), (c), b4 averages to
// [0, 0, ε_z] in b. Integrand magnitude |ε|, so round-off is ~1e-16·|ε| per panel: 1e-12·|ε|.
#[test]
fn tv1_constant_error_cancels_over_whole_periods() {
    let eps = Vector3::new(0.7, -1.3, 0.4);
    for (s, t0, t1) in whole_periods() {
        let m = carrier_moments(&s, t0, t1, f64::INFINITY, &[], |_, _, _| eps).unwrap();
        assert!(m.mean.x.abs() < 1e-12 * eps.norm(), "{} [{t0}, {t1}]: {}", s.name, m.mean);
        assert!(m.mean.y.abs() < 1e-12 * eps.norm(), "{} [{t0}, {t1}]: {}", s.name, m.mean);
        assert!((m.mean.z - eps.z).abs() < 1e-12 * eps.norm());
        let st = window_stats(&s, t0, t1).unwrap();
        assert!(st.mean_rz().amax() < 1e-12, "{}: {}", s.name, st.mean_rz());
    }
}

// TV2: S = ∫sin θ dt over one 180° move, against the closed form in support::s_move (Simpson on
// the acceleration ends, independent of the library's Gauss–Legendre). ∫cos θ = 0 by the
// symmetry of the move about 90°.
#[test]
fn tv2_single_move_integral() {
    let s = paper(SchemeKind::Typical);
    let st = window_stats(&s, 0.0, t_move()).unwrap();
    let s_num = st.mean_sin * st.duration;
    assert!((s_num - s_move()).abs() < 1e-12 * s_move(), "{s_num} vs {}", s_move());
    assert!((s_num - 6.36881).abs() < 2e-5);
    assert!((st.mean_cos * st.duration).abs() < 1e-12);
    // Ideal 2/ω = 6.36620 s for comparison (docs/theory.md): the ramp adds ≈ ω³/(12α²).
    let approx = 2.0 / RATE + RATE.powi(3) / (12.0 * ALPHA * ALPHA);
    assert!((s_num - approx).abs() < 1e-5);
}

// TV3: after the first move and its dwell: ⟨cos⟩ = −Ts/(T_m + Ts), ⟨sin⟩ = S/(T_m + Ts).
#[test]
fn tv3_quarter_period() {
    let q = t_move() + TS;
    for kind in [SchemeKind::Typical, SchemeKind::Improved] {
        let st = window_stats(&paper(kind), 0.0, q).unwrap();
        assert!((st.mean_cos + TS / q).abs() < 1e-12);
        assert!((st.mean_sin - s_move() / q).abs() < 1e-12);
        assert!((st.mean_cos + 0.088366).abs() < 2e-5, "{}", st.mean_cos);
        assert!((st.mean_sin - 0.562857).abs() < 5e-7, "{}", st.mean_sin);
    }
}

// TV4: half period: (b) zero block, (c) ⟨cos⟩ = 0 and ⟨sin⟩ = 2S/(T_p/2).
#[test]
fn tv4_half_period() {
    let half = 0.5 * t_period();
    let b = window_stats(&paper(SchemeKind::Typical), 0.0, half).unwrap();
    assert!(b.mean_cos.abs() < 1e-12 && b.mean_sin.abs() < 1e-12, "{b:?}");
    let c = window_stats(&paper(SchemeKind::Improved), 0.0, half).unwrap();
    assert!(c.mean_cos.abs() < 1e-12);
    assert!((c.mean_sin - 2.0 * s_move() / half).abs() < 1e-12);
    assert!((c.mean_sin - 0.562857).abs() < 5e-7);
}

// TV5: ramp leakage M1 = (1/T_p)∫Rz(θ)(t − t0)dt over one period from t0 = 0.
//
// Derivation in the code frame (Rz = [[C, −S], [S, C]], C = cos θ, S = sin θ, θ increasing on
// the first move). Let u(τ), τ ∈ [0, T_m], be one 0→π move; u(T_m − τ) = π − u(τ), so
// ∫sin u = S, ∫cos u = 0, ∫τ sin u = T_m S/2, and K = ∫τ cos u is whatever it is. With
// T1 = T_m + Ts, the moves of (b) are θ = u, π + u, 2π − u, π − u, starting at 0, T1, 2T1, 3T1:
//   ∫t cos θ: K − K + K − K + dwells; dwells at π, 0, π, 0 give ½[−(T1² − T_m²)
//     + (4T1² − (T1+T_m)²) − (9T1² − (2T1+T_m)²) + (16T1² − (3T1+T_m)²)] = 2T1·Ts;
//   ∫t sin θ: T_mS/2 − (T1 S + T_mS/2) − (2T1 S + T_mS/2) + (3T1 S + T_mS/2) = 0.
// So (b): ⟨C t⟩ = 2T1Ts/(4T1) = Ts/2, ⟨S t⟩ = 0, M1 = (Ts/2)·I₂.
// (c) moves θ = u, π − u, −u, −π + u: the cos part is as in (b) (Ts/2), and
//   ∫t sin θ = T_mS/2 + (T1 S + T_mS/2) − (2T1 S + T_mS/2) − (3T1 S + T_mS/2) = −4T1 S,
// so ⟨S t⟩ = −S and M1 = [[Ts/2, +S], [−S, Ts/2]] = (Ts/2)I₂ + S·[[0, 1], [−1, 0]].
// The paper frame's matrix S·[[0, −1], [1, 0]] is the same ⟨S t⟩ = −S in R_y's layout
// [[C, S], [−S, C]]: only the place of the minus sign differs.
#[test]
fn tv5_ramp_leakage_first_moment() {
    let tp = t_period();
    let b = window_stats(&paper(SchemeKind::Typical), 0.0, tp).unwrap();
    let expect_b = Matrix2::identity() * (TS / 2.0);
    // First-moment integrand up to T_p·1 ≈ 45 s: round-off ~1e-16·45·√panels < 1e-11 s.
    assert!((b.first_moment_rz() - expect_b).amax() < 1e-11, "{}", b.first_moment_rz());
    let c = window_stats(&paper(SchemeKind::Improved), 0.0, tp).unwrap();
    let expect_c = Matrix2::new(TS / 2.0, s_move(), -s_move(), TS / 2.0);
    assert!((c.first_moment_rz() - expect_c).amax() < 1e-11, "{}", c.first_moment_rz());
    assert!((c.first_moment[1] + 6.3688).abs() < 5e-5);
}

/// (1/T)∫_0^T t e^{iθ(t)} dt for (a) with the spin-up, closed form: θ = αt²/2 to t_a, then
/// ω(t − t_a/2). Over [0, T], T = 2π/ω:
///   ∫_0^T t e^{iω(t − t_a/2)} dt = e^{−iθ_a}·T/(iω),
///   ∫_0^{t_a} t e^{iαt²/2} dt = (e^{iθ_a} − 1)/(iα),
///   ∫_0^{t_a} t e^{iω(t − t_a/2)} dt = e^{−iθ_a}[t_a e^{iωt_a}/(iω) + (e^{iωt_a} − 1)/ω²].
fn continuous_m1_from_zero() -> Complex<f64> {
    let (w, a, ta, tha) = (RATE, ALPHA, t_acc(), theta_acc());
    let t = 2.0 * PI / w;
    let line = cis(-tha) * t / (I * w);
    let spin = (cis(tha) - 1.0) / (I * a);
    let line_part = cis(-tha) * (cis(w * ta) * ta / (I * w) + (cis(w * ta) - 1.0) / (w * w));
    (line + spin - line_part) / t
}

// TV5 (a): the quadrature term is 1/ω and the start-up adds ≈ −t_a/2 in phase (docs/theory.md: 3.183 s
// and −0.157 s). Over a turn after the spin-up, (1/T)∫τ e^{i(θ0 + ωτ)}dτ = −i e^{iθ0}/ω.
#[test]
fn tv5_continuous_first_moment() {
    let s = paper(SchemeKind::Continuous);
    let turn = 2.0 * PI / RATE;
    let st = window_stats(&s, 0.0, turn).unwrap();
    let z = continuous_m1_from_zero();
    assert!((st.first_moment[0] - z.re).abs() < 1e-11 && (st.first_moment[1] - z.im).abs() < 1e-11);
    assert!((st.first_moment[0] + 0.157).abs() < 1e-3, "in phase {}", st.first_moment[0]);
    assert!((st.first_moment[1] + 3.183).abs() < 5e-3, "quadrature {}", st.first_moment[1]);
    for t0 in [t_acc(), t_acc() + 11.1] {
        let st = window_stats(&s, t0, t0 + turn).unwrap();
        let z = -I * cis(RATE * (t0 - 0.5 * t_acc())) / RATE;
        assert!((st.first_moment[0] - z.re).abs() < 1e-11 && (st.first_moment[1] - z.im).abs() < 1e-11);
        // Second moment (1/T)∫τ² e^{i(θ0+ωτ)} dτ = e^{iθ0}(−iT/ω + 2/ω²).
        let z2 = cis(RATE * (t0 - 0.5 * t_acc())) * (-I * turn / RATE + 2.0 / (RATE * RATE));
        assert!((st.second_moment[0] - z2.re).abs() < 1e-9 && (st.second_moment[1] - z2.im).abs() < 1e-9);
    }
}

/// Closed form of Δφ^b for M_xz, M_yz between θ0 and θ1: −∫Rz dθ·m with
/// ∫_{θ0}^{θ1}[[cos, −sin], [sin, cos]]dθ = [[Δsin, Δcos], [−Δcos, Δsin]].
fn dphi_closed(m: &Misalignment, th0: f64, th1: f64) -> Vector3<f64> {
    let ds = th1.sin() - th0.sin();
    let dc = th1.cos() - th0.cos();
    -Vector3::new(ds * m.xz + dc * m.yz, -dc * m.xz + ds * m.yz, 0.0)
}

// TV6 (docs/theory.md §3.6): the misalignment path Δφ^b depends on θ only: zero at θ ≡ 0 (mod 360°),
// magnitude 2|m| at 180°, the same for (a), (b), (c); its rate average is zero over a period.
// Integrand |m|·ω; the path is ~|m|·π, so 1e-12·|m| absolute.
#[test]
fn tv6_misalignment_path_is_path_independent() {
    let m = Misalignment { xz: 10.0 * ARCSEC, yz: -7.0 * ARCSEC, xy: 3.0 * ARCSEC, ..Default::default() };
    let mag = (m.xz * m.xz + m.yz * m.yz).sqrt();
    let tm = t_move();
    let t1 = tm + TS;
    let tp = t_period();
    let a_time = |theta: f64| theta / RATE + 0.5 * t_acc(); // θ(t) = ω(t − t_a/2) after spin-up
                                                            // (scheme, time where θ ≡ 0 mod 2π, time where θ ≡ π mod 2π)
    let cases = [
        (paper(SchemeKind::Typical), vec![0.5 * tp, tp, 3.0 * tp], vec![tm, tm + 0.5, 2.0 * t1 + tm]),
        (paper(SchemeKind::Improved), vec![t1 + tm, tp, 2.0 * tp - 0.3], vec![tm, 2.0 * t1 + tm, 2.0 * t1 + tm + 0.7]),
        (paper(SchemeKind::Continuous), vec![a_time(2.0 * PI), a_time(10.0 * PI)], vec![a_time(PI), a_time(7.0 * PI)]),
    ];
    let at_pi = Vector3::new(2.0 * m.yz, -2.0 * m.xz, 0.0);
    for (s, zeros, pis) in &cases {
        for &t in zeros {
            let d = misalignment_path_b(s, &m, 0.0, t).unwrap();
            assert!(d.norm() < 1e-12 * mag, "{} t = {t}: {d}", s.name);
        }
        for &t in pis {
            let d = misalignment_path_b(s, &m, 0.0, t).unwrap();
            assert!((d - at_pi).norm() < 1e-12 * mag, "{} t = {t}: {d}", s.name);
            assert!((d.norm() - 2.0 * mag).abs() < 1e-12 * mag);
        }
        // Anywhere, mid-move included: the closed form from the end angles alone.
        for t in [0.2, 3.3, 12.9, 30.0, 101.7] {
            let d = misalignment_path_b(s, &m, 0.1, t).unwrap();
            let c = dphi_closed(&m, s.theta(0.1), s.theta(t));
            assert!((d - c).norm() < 1e-12 * mag, "{} t = {t}", s.name);
        }
    }
    for (s, t0, t1) in whole_periods() {
        let st = window_stats(&s, t0, t1).unwrap();
        assert!(st.mean_rate_rz().amax() < 1e-12 * RATE, "{}: {}", s.name, st.mean_rate_rz());
    }
    // Over a part window ⟨(cos θ, sin θ)θ̇⟩ = (Δsin θ, −Δcos θ)/T, since the integrand is a
    // total derivative.
    for (s, t0, t1) in whole_periods() {
        let t1 = t0 + 0.37 * (t1 - t0);
        let st = window_stats(&s, t0, t1).unwrap();
        let (th0, th1) = (s.theta(t0), s.theta(t1));
        let want = [(th1.sin() - th0.sin()) / (t1 - t0), -(th1.cos() - th0.cos()) / (t1 - t0)];
        assert!((st.mean_rate_trig[0] - want[0]).abs() < 1e-12 && (st.mean_rate_trig[1] - want[1]).abs() < 1e-12);
    }
}

/// Eq. 5 in the code frame, derived: e = E_x + iE_y, Rz acts as e·e^{iθ}, θ = θ0 + ω(t − t0)
/// (ω signed). With e(t) = e0' + e1'τ + e2τ², τ = t − t0, e1' = e1 + 2e2 t0, and
/// ∫_0^T e^{iωτ} = 0, ∫_0^T τe^{iωτ} = T/(iω), ∫_0^T τ²e^{iωτ} = −iT²/ω + 2T/ω² (|ω|T = 2π):
///   ⟨·⟩ = e^{iθ0}[−i(e1' + e2T)/ω + 2e2/ω²];
/// at t0 = 0, θ0 = 0: x = (c1 + c2T)/ω + 2a2/ω², y = −(a1 + a2T)/ω + 2c2/ω².
fn eq5(a: [f64; 3], c: [f64; 3], t0: f64, theta0: f64, w: f64) -> Complex<f64> {
    let t = 2.0 * PI / w.abs();
    let e1 = Complex::new(a[1], c[1]);
    let e2 = Complex::new(a[2], c[2]);
    let e1p = e1 + e2 * (2.0 * t0);
    cis(theta0) * (-I * (e1p + e2 * t) / w + e2 * (2.0 / (w * w)))
}

// Corrected eq. 5 for continuous rotation over one turn, to 1e-9 relative, through analyze()'s
// polynomial-drift row (x drift a1 t + a2 t², y drift c1 t + c2 t²), both senses of rotation.
#[test]
fn eq5_polynomial_drift_continuous_rotation() {
    let (a, c) = ([0.0, 1.0e-9, 3.0e-12], [0.0, -2.0e-9, 5.0e-12]);
    // t0 = 0 closed form, written out: the formula above with e1' = e1.
    let z0 = eq5(a, c, 0.0, 0.0, RATE);
    let t = 2.0 * PI / RATE;
    let x0 = (c[1] + c[2] * t) / RATE + 2.0 * a[2] / (RATE * RATE);
    let y0 = -(a[1] + a[2] * t) / RATE + 2.0 * c[2] / (RATE * RATE);
    assert!((z0.re - x0).abs() < 1e-15 * x0.abs() && (z0.im - y0).abs() < 1e-15 * y0.abs());

    let mut model = SensorModel::ideal();
    model.gyro.drift_linear = [a[1], c[1], 0.0];
    model.gyro.drift_quadratic = [a[2], c[2], 0.0];
    for sense in [1.0, -1.0] {
        let mut p = SchemeParams::paper();
        p.sense = sense;
        let s = Scheme::builtin(SchemeKind::Continuous, &p).unwrap();
        for t0 in [t_acc() + 2.5, 137.0] {
            let w = sense * RATE;
            let theta0 = w * (t0 - 0.5 * t_acc());
            let an = analyze(&s, &beijing(), &Matrix3::identity(), &model, (t0, t0 + t)).unwrap();
            let row = an.rows.iter().find(|r| r.term == "polynomial drift").unwrap();
            let z = eq5(a, c, t0, theta0, w);
            let got = Complex::new(row.window_mean_b.x, row.window_mean_b.y);
            assert!((got - z).norm() < 1e-9 * z.norm(), "sense {sense}, t0 {t0}: {got} vs {z}");
            assert_eq!(row.window_mean_b.z, 0.0);
        }
    }
}

/// ⟨cos 2θ⟩ over a period of (b) or (c), closed form. Both dwell only at θ ≡ 0 (mod π), where
/// cos 2θ = 1, and every move is a 0↔±π move, over which cos 2θ has the same integral
/// C2 = 2∫_0^{t_a} cos(ατ²)dτ + ∫_{θ_a}^{π−θ_a} cos 2θ dθ/ω = 2∫_0^{t_a} cos(ατ²)dτ − sin(2θ_a)/ω.
/// So ⟨cos 2θ⟩ = (Ts + C2)/(T_m + Ts) ≠ 0.
fn mean_cos2_b_c() -> f64 {
    let ends = simpson(|tau| (ALPHA * tau * tau).cos(), 0.0, t_acc(), 20_000);
    let c2 = 2.0 * ends - (2.0 * theta_acc()).sin() / RATE;
    (TS + c2) / (t_move() + TS)
}

// Corrected eq. 22 (docs/theory.md §3.7): ⟨Rz diag(Nx², Ny², Nz²) Rzᵀ⟩ = diag((Nx²+Ny²)/2, same, Nz²) —
// the paper's σ_y in the horizontal entries is a label slip: N_z never mixes into x/y.
// In general the horizontal block is ((Nx²+Ny²)/2)I + ((Nx²−Ny²)/2)[[⟨cos2θ⟩, ⟨sin2θ⟩],
// [⟨sin2θ⟩, −⟨cos2θ⟩]]; ⟨cos 2θ⟩ and ⟨sin 2θ⟩ vanish over whole periods of (a) and b4, but for
// (b) and (c), which dwell only at 0° and 180°, ⟨cos 2θ⟩ = 0.1162 (closed form above): the
// corrected eq. 22 is exact for them only when Nx = Ny, which is the case docs/theory.md's table uses.
// Over a part period, checked against a brute-force trapezoid average of Rz D Rzᵀ sampled from
// scheme.theta at 1 ms (error ≈ (h²/12)·|f''| ≤ 1e-7·ω²·9 ≈ 1e-8; 1e-7·9 allowed).
#[test]
fn eq22_white_noise_average() {
    let d = [4.0, 1.0, 9.0];
    let iso = 0.5 * (d[0] + d[1]);
    let expect = Matrix3::from_diagonal(&Vector3::new(iso, iso, d[2]));
    let equal = [2.0, 2.0, 9.0];
    let expect_equal = Matrix3::from_diagonal(&Vector3::new(2.0, 2.0, 9.0));
    let c2 = mean_cos2_b_c();
    assert!((c2 - 0.1162).abs() < 1e-4);
    let aniso = 0.5 * (d[0] - d[1]);
    let expect_bc = Matrix3::from_diagonal(&Vector3::new(iso + aniso * c2, iso - aniso * c2, d[2]));
    for (s, t0, t1) in whole_periods() {
        let st = window_stats(&s, t0, t1).unwrap();
        let got = st.mean_rz_diag_rzt(d);
        let want = match s.kind {
            SchemeKind::Typical | SchemeKind::Improved => expect_bc,
            _ => expect,
        };
        assert!((got - want).amax() < 1e-12 * 9.0, "{}: {got}", s.name);
        assert!((st.mean_rz_diag_rzt(equal) - expect_equal).amax() < 1e-12 * 9.0);
    }
    // The first move and its dwell: the same ⟨cos 2θ⟩ as a whole period (one move, one dwell).
    let s = paper(SchemeKind::Improved);
    let q = window_stats(&s, 0.0, t_move() + TS).unwrap().mean_rz_diag_rzt(d);
    assert!((q - expect_bc).amax() < 1e-12 * 9.0, "{q}");
    // Mid-move, where ⟨sin 2θ⟩ ≠ 0 too: against the brute-force average.
    let (t0, t1) = (0.0f64, 7.0f64);
    let n = ((t1 - t0) / 1e-3).round() as usize;
    let h = (t1 - t0) / n as f64;
    let dm = Matrix3::from_diagonal(&Vector3::from(d));
    let mut brute = Matrix3::zeros();
    for k in 0..=n {
        let w = if k == 0 || k == n { 0.5 } else { 1.0 };
        let r = rz(s.theta(t0 + k as f64 * h));
        brute += r * dm * r.transpose() * w * h;
    }
    brute /= t1 - t0;
    let got = window_stats(&s, t0, t1).unwrap().mean_rz_diag_rzt(d);
    assert!((got - brute).amax() < 1e-7 * 9.0, "{got} vs {brute}");
    assert!(got[(0, 1)].abs() > 0.1, "mid-move keeps an off-diagonal term: {got}");
    // analyze() exposes the same average for the gyro ARW (b4: exact isotropic).
    let mut model = SensorModel::ideal();
    model.gyro.white = [2.0, 1.0, 3.0];
    let b4 = paper(SchemeKind::Typical4);
    let an = analyze(&b4, &beijing(), &Matrix3::identity(), &model, (0.0, 480.0)).unwrap();
    let p = an.noise.gyro_psd_period_b.unwrap();
    let want = Matrix3::from_diagonal(&Vector3::new(2.5, 2.5, 9.0));
    assert!((p - want).amax() < 1e-11, "{p}");
}

// §3.5: ⟨|θ̇|⟩ = 720°/T_p = 15.91 °/s for (b) and (c); and over a period (b)/(c) travel 4π,
// turn back to where they started and make four moves; (a) travels one turn.
#[test]
fn mean_abs_rate_travel_and_moves() {
    let tp = t_period();
    for kind in [SchemeKind::Typical, SchemeKind::Improved] {
        let st = window_stats(&paper(kind), 0.0, tp).unwrap();
        assert!((st.mean_abs_rate - 4.0 * PI / tp).abs() < 1e-12);
        assert!((st.mean_abs_rate / DEG_PER_S - 15.91).abs() < 5e-3);
        assert!((st.travel - 4.0 * PI).abs() < 1e-12);
        assert!(st.net_angle.abs() < 1e-12 && st.mean_rate.abs() < 1e-12);
        assert_eq!(st.moves, 4);
    }
    let a = window_stats(&paper(SchemeKind::Continuous), 10.0, 10.0 + 2.0 * PI / RATE).unwrap();
    assert!((a.travel - 2.0 * PI).abs() < 1e-12 && (a.net_angle - 2.0 * PI).abs() < 1e-12);
    assert!((a.mean_abs_rate - RATE).abs() < 1e-14);
    assert_eq!(a.moves, 1);
    let two = window_stats(&two_position_centred(480.0), 0.0, 480.0).unwrap();
    assert_eq!(two.moves, 1);
    assert!((two.travel - PI).abs() < 1e-12);
    // A piece whose rate reverses inside it (θ = t − t²/2 on [0, 2] s: out to 0.5 rad and back):
    // travel 1 rad, net 0, one move.
    let piece = Piece { t0: 0.0, duration: 2.0, theta0: 0.0, rate0: 1.0, accel: -1.0 };
    let rev = Scheme {
        name: "reversal".into(),
        kind: SchemeKind::Custom,
        azimuth: AxisSchedule::from_pieces(0.0, vec![piece], vec![]),
        limits: None,
    };
    let st = window_stats(&rev, 0.0, 3.0).unwrap();
    assert!((st.travel - 1.0).abs() < 1e-15 && st.net_angle.abs() < 1e-15, "{st:?}");
    assert!((st.mean_abs_rate - 1.0 / 3.0).abs() < 1e-15);
    assert_eq!(st.moves, 1);
}

// §3.5: the rotation-axis asymmetry k_a,z|ω_z| never averages to zero, for ANY scheme with motion
// (one-way, reciprocating, indexing). ω_z = θ̇ + Ω_z with Ω_z = Ω sin L, so by the triangle
// inequality ⟨|ω_z|⟩ ∈ [⟨|θ̇|⟩ − Ω_z, ⟨|θ̇|⟩ + Ω_z]: the mean is pinned to k_a⟨|θ̇|⟩ within k_a Ω_z.
// 7e-6 on (b)/(c) ⇒ 7e-6 · 15.908 °/s = 0.40 °/h of equivalent ε_U.
#[test]
fn rotation_axis_asymmetry_never_cancels() {
    let site = beijing();
    let omega_z = site.omega_ie_n().z;
    let ka = 7e-6;
    let mut model = SensorModel::ideal();
    model.gyro.asymmetry = [0.0, 0.0, ka];
    let mut schemes: Vec<Scheme> = [
        SchemeKind::Continuous,
        SchemeKind::Typical,
        SchemeKind::Typical4,
        SchemeKind::Improved,
        SchemeKind::NPosition,
    ]
    .into_iter()
    .map(paper)
    .collect();
    schemes.push(two_position_centred(480.0));
    for s in &schemes {
        let an = analyze(s, &site, &Matrix3::identity(), &model, (0.0, 480.0)).unwrap();
        let row = an.rows.iter().find(|r| r.term == "asymmetry" && r.label == "rotation axis").unwrap();
        let (mean, st) = match (row.period_mean_b, an.period_stats) {
            (Some(m), Some(st)) => (m.z, st),
            _ => (row.window_mean_b.z, an.window_stats),
        };
        assert!(st.mean_abs_rate > 0.0);
        // 1e-12 relative slack: (a) never reverses, so it sits exactly on the upper bound.
        let lo = ka * (st.mean_abs_rate - omega_z) * (1.0 - 1e-12);
        let hi = ka * (st.mean_abs_rate + omega_z) * (1.0 + 1e-12);
        assert!(mean >= lo && mean <= hi && mean > 0.0, "{}: {mean} not in [{lo}, {hi}]", s.name);
        if matches!(s.kind, SchemeKind::Typical | SchemeKind::Improved) {
            assert!((mean / DEG_PER_HOUR - 0.40).abs() < 5e-3, "{}: {} °/h", s.name, mean / DEG_PER_HOUR);
        }
    }
}

/// ⟨e^{iθ}⟩ over [0, T] for (a) with the spin-up, closed form apart from the Fresnel-type
/// ∫_0^{t_a} e^{iαt²/2}dt (Simpson): the line θ = ω(t − t_a/2) contributes
/// e^{−iθ_a}(e^{iωT} − 1)/(iω), and the spin-up replaces the line on [0, t_a].
fn continuous_mean_from_zero(t_end: f64) -> Complex<f64> {
    let (w, a, ta, tha) = (RATE, ALPHA, t_acc(), theta_acc());
    let line = cis(-tha) * (cis(w * t_end) - 1.0) / (I * w);
    let spin = simpson_c(|t| cis(0.5 * a * t * t), 0.0, ta, 20_000);
    let line_part = cis(-tha) * (cis(w * ta) - 1.0) / (I * w);
    (line + spin - line_part) / t_end
}

// §3.2 window residuals over [0, 480 s]. the paper's frame has the R_y block
// [[⟨c⟩, ⟨s⟩], [−⟨s⟩, ⟨c⟩]]: (b) [[0.0069, −0.0058], …] means ⟨sin θ⟩ = −0.0058, (c) ⟨sin θ⟩ =
// +0.0207, 2-position +0.0133 (θ is the same physical angle in both frames, and docs/theory.md's
// schemes turn θ positive first, as SchemeParams::paper() does). The code's Rz block
// [[⟨c⟩, −⟨s⟩], [⟨s⟩, ⟨c⟩]] therefore has the opposite sign in the upper-right entry:
// (b) [[0.0069, +0.0058], [−0.0058, 0.0069]], (c) [[0.0069, −0.0207], [0.0207, 0.0069]],
// 2-position [[0, −0.0133], [0.0133, 0]]. Asserted to half a unit of the fourth decimal.
#[test]
fn window_residuals_over_480_s() {
    let close = |got: Matrix2<f64>, want: [[f64; 2]; 2]| {
        for i in 0..2 {
            for j in 0..2 {
                assert!((got[(i, j)] - want[i][j]).abs() < 5e-5, "{got} vs {want:?}");
            }
        }
    };
    let b = window_stats(&paper(SchemeKind::Typical), 0.0, 480.0).unwrap();
    close(b.mean_rz(), [[0.0069, 0.0058], [-0.0058, 0.0069]]);
    let c = window_stats(&paper(SchemeKind::Improved), 0.0, 480.0).unwrap();
    close(c.mean_rz(), [[0.0069, -0.0207], [0.0207, 0.0069]]);
    let two = window_stats(&two_position_centred(480.0), 0.0, 480.0).unwrap();
    close(two.mean_rz(), [[0.0, -0.0133], [0.0133, 0.0]]);
    // Equal dwells: exactly ⟨cos⟩ = 0 and ⟨sin⟩ = S/480.
    assert!(two.mean_cos.abs() < 1e-12 && (two.mean_sin - s_move() / 480.0).abs() < 1e-12);
    // (a): 480 s is 24 turns of the line θ = ω(t − t_a/2) exactly (ω·480 = 48π), so only the
    // spin-up is left: ~1e-5.
    let a = window_stats(&paper(SchemeKind::Continuous), 0.0, 480.0).unwrap();
    let z = continuous_mean_from_zero(480.0);
    assert!((a.mean_cos - z.re).abs() < 1e-13 && (a.mean_sin - z.im).abs() < 1e-13, "{a:?} vs {z}");
    let mag = a.mean_cos.hypot(a.mean_sin);
    assert!(mag > 1e-6 && mag < 1e-4, "(a) residual {mag}");
}

// The asymmetry terms have kinks where an input component changes sign; over a part window (no
// symmetry to cancel quadrature errors) the analysis must still match a brute-force trapezoid
// average of Rz(θ)·k_a∘|ω^p| with ω^p = Rz(θ)ᵀC_n^b ω_ie^n + [0, 0, θ̇] sampled from
// scheme.theta/rate at 0.2 ms. Trapezoid error: smooth parts (h²/12)|f''| ~ 3e-9·ω²|f|, each kink
// ~h²|Δf'| — below 1e-7 of the term's size over a window of tens of seconds.
#[test]
fn asymmetry_kinks_over_a_part_window() {
    use rotalign_core::attitude::dcm_from_heading_pitch_roll;
    let site = beijing();
    let c_bn = dcm_from_heading_pitch_roll(0.7, 0.01, -0.02);
    let w_b = c_bn.transpose() * site.omega_ie_n();
    let ka = Vector3::new(5e-6, 7e-6, 10e-6);
    let mut model = SensorModel::ideal();
    model.gyro.asymmetry = [ka.x, ka.y, ka.z];
    for kind in [SchemeKind::Improved, SchemeKind::Continuous] {
        let s = paper(kind);
        let (t0, t1) = (3.3f64, 38.9f64);
        let n = ((t1 - t0) / 2e-4).round() as usize;
        let h = (t1 - t0) / n as f64;
        let mut brute = Vector3::zeros();
        for k in 0..=n {
            let t = t0 + k as f64 * h;
            let wgt = if k == 0 || k == n { 0.5 } else { 1.0 };
            let r = rz(s.theta(t));
            let u = r.transpose() * w_b + Vector3::new(0.0, 0.0, s.rate(t));
            brute += r * ka.component_mul(&u.abs()) * (wgt * h);
        }
        brute /= t1 - t0;
        let an = analyze(&s, &site, &c_bn, &model, (t0, t1)).unwrap();
        let sum: Vector3<f64> = an.rows.iter().filter(|r| r.term == "asymmetry").map(|r| r.window_mean_b).sum();
        let scale = ka.x * w_b.norm();
        assert!((sum.xy() - brute.xy()).norm() < 1e-7 * scale, "{kind:?}: {sum} vs {brute}");
        assert!((sum.z - brute.z).abs() < 1e-9 * brute.z, "{kind:?}: {sum} vs {brute}");
    }
}
