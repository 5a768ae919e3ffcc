//! The deterministic terms of the sensor model against their closed forms on an exact truth
//! log (improved scheme (c) at 18 °/s, 100 Hz, 480 s), the superposition of all terms, and the
//! quantiser's pulse-counting bound.

mod sensor_common;

use rotalign_core::earth::OMEGA_IE;
use rotalign_core::sensor::{Misalignment, Ramp, SensorModel, TriadErrors, Warmup};
use rotalign_core::truth::ImuLog;
use rotalign_core::units::{ARCSEC, DEG_PER_HOUR, MICRO_G, PPM};
use sensor_common::*;

/// Per-axis sizes of each term in the two triads' units (gyro rad/s, accel m/s²).
fn size(t: Triad) -> f64 {
    match t {
        Triad::Gyro => 0.02 * DEG_PER_HOUR,
        Triad::Accel => 50.0 * MICRO_G,
    }
}

/// Check Σ_{j≤k}(Δ̃_j − Δ_j) of one axis against the analytic integral F(t_k) at every sample.
///
/// Round-off budget (ε = 2⁻⁵³): the sensor forms Δ̃ = fl(Δ + a) with a a closed form of a few
/// roundings (≤ 8ε|a|, or a telescoping difference of the same exp values the test uses);
/// the test's Δ̃ − Δ loses ≤ ε|Δ̃|, its running sum ≤ ε|S_j| per step, and F itself ≤ 4ε|F|.
fn assert_cumulative(
    truth: &ImuLog,
    out: &ImuLog,
    t: Triad,
    i: usize,
    f: impl Fn(f64) -> f64,
    what: &str,
) {
    let (tr, ou) = (samples(truth, t), samples(out, t));
    let (mut s, mut budget) = (0.0f64, 0.0f64);
    for k in 0..truth.len() {
        let a = ou[k][i] - tr[k][i];
        s += a;
        budget += 2.0 * EPS * ou[k][i].abs() + 8.0 * EPS * a.abs() + EPS * s.abs();
        let expected = f(truth.t[k]);
        let tol = budget + 4.0 * EPS * expected.abs();
        assert!(
            (s - expected).abs() <= tol,
            "{what} {t:?}[{i}] at t = {}: sum {s:e}, closed form {expected:e}, tol {tol:e}",
            truth.t[k]
        );
    }
}

fn only(t: Triad, set: impl Fn(&mut TriadErrors)) -> SensorModel {
    let mut m = SensorModel::ideal();
    set(triad_mut(&mut m, t));
    m
}

/// A term's name, how to set it from per-axis sizes, and the shape of its integral from 0.
type Case = (&'static str, fn(&mut TriadErrors, [f64; 3]), fn(f64) -> f64);

#[test]
fn bias_and_polynomial_drift_each_integrate_to_their_closed_form() {
    let truth = truth_log(100.0, 480.0);
    for t in TRIADS {
        let b = size(t);
        // ∫₀ᵗ b0 = b0 t, ∫₀ᵗ a1 s ds = a1 t²/2, ∫₀ᵗ a2 s² ds = a2 t³/3; each term alone.
        let c = [b, -0.7 * b, 1.3 * b];
        let cases: [Case; 3] = [
            ("bias", |e, c| e.bias = c, |t| t),
            (
                "drift_linear",
                |e, c| e.drift_linear = c.map(|v| v / 480.0),
                |t| t * t / 2.0 / 480.0,
            ),
            (
                "drift_quadratic",
                |e, c| e.drift_quadratic = c.map(|v| v / 480.0 / 480.0),
                |t| t * t * t / 3.0 / 480.0 / 480.0,
            ),
        ];
        for (what, set, integral) in cases {
            let out = corrupted(&only(t, |e| set(e, c)), 1, &truth);
            for (i, ci) in c.iter().enumerate() {
                assert_cumulative(&truth, &out, t, i, |x| ci * integral(x), what);
            }
        }
    }
}

#[test]
fn ramp_integrates_exactly_through_its_corner_and_then_holds() {
    let truth = truth_log(100.0, 480.0);
    for t in TRIADS {
        let d = [size(t), -0.5 * size(t), 0.25 * size(t)];
        // The corner at 200.005 s falls inside a sample, where a sampled ramp would be wrong.
        let duration = 200.005;
        let out = corrupted(
            &only(t, |e| e.ramp = Some(Ramp { delta: d, duration })),
            2,
            &truth,
        );
        for (i, di) in d.iter().enumerate() {
            let f = |x: f64| {
                if x <= duration {
                    di * x * x / (2.0 * duration)
                } else {
                    di * (x - duration / 2.0)
                }
            };
            assert_cumulative(&truth, &out, t, i, f, "ramp");
        }
    }
}

#[test]
fn warmup_integrates_to_delta_tau_one_minus_exp() {
    let truth = truth_log(100.0, 480.0);
    for t in TRIADS {
        let d = [size(t), -2.0 * size(t), 0.5 * size(t)];
        let tau = 300.0;
        let out = corrupted(
            &only(t, |e| e.warmup = Some(Warmup { delta: d, tau })),
            3,
            &truth,
        );
        for (i, di) in d.iter().enumerate() {
            // ∫₀ᵗ δ e^{−s/τ} ds = δτ(1 − e^{−t/τ}).
            assert_cumulative(
                &truth,
                &out,
                t,
                i,
                |x| di * tau * (1.0 - (-x / tau).exp()),
                "warm-up",
            );
        }
    }
}

/// Per-sample check of a term that acts on the true increment: Δ̃ − Δ = expected(Δ), each to
/// the round-off of fl(Δ + a) and the subtraction (2ε|Δ̃|) plus 4ε of the products.
fn assert_on_true(
    truth: &ImuLog,
    out: &ImuLog,
    t: Triad,
    expected: impl Fn(&[f64; 3]) -> [f64; 3],
    what: &str,
) {
    for (k, (tr, ou)) in samples(truth, t).iter().zip(samples(out, t)).enumerate() {
        let e = expected(tr);
        for i in 0..3 {
            let tol = 2.0 * EPS * ou[i].abs()
                + 4.0 * EPS * (tr.iter().map(|v| v.abs()).sum::<f64>() * 0.1);
            assert!(
                (ou[i] - tr[i] - e[i]).abs() <= tol,
                "{what} {t:?}[{i}] sample {k}: {} vs {}",
                ou[i] - tr[i],
                e[i]
            );
        }
    }
}

/// ΣΔθ_z and ΣΔv_z of a level carrier in closed form: the table angle θ(T) − θ(0) plus the
/// vertical Earth rate Ω sin L times T (ω_ie^b z-component for any heading), and g·T.
fn vertical_totals(truth: &ImuLog) -> (f64, f64) {
    let t_end = *truth.t.last().unwrap();
    let scheme = improved();
    let site = carrier(30.0).site;
    (
        scheme.theta(t_end) - scheme.theta(0.0) + OMEGA_IE * site.lat.sin() * t_end,
        site.gravity() * t_end,
    )
}

#[test]
fn scale_factor_scales_the_true_increment() {
    let truth = truth_log(100.0, 480.0);
    let k = [10.0 * PPM, 15.0 * PPM, 20.0 * PPM];
    let (theta_z, v_z) = vertical_totals(&truth);
    for t in TRIADS {
        let out = corrupted(&only(t, |e| e.scale_factor = k), 4, &truth);
        assert_on_true(
            &truth,
            &out,
            t,
            |d| [k[0] * d[0], k[1] * d[1], k[2] * d[2]],
            "scale factor",
        );
        // Physics total on the vertical axis: k_z·(θ(T) − θ(0) + Ω sin L·T) and k_z·g·T, to the
        // round-off of a 48000-term sum of values up to |Δ| (≤ n·ε·Σ|Δ̃| is far looser).
        let sum: f64 = samples(&out, t)
            .iter()
            .zip(samples(&truth, t))
            .map(|(o, r)| o[2] - r[2])
            .sum();
        let expected = k[2]
            * match t {
                Triad::Gyro => theta_z,
                Triad::Accel => v_z,
            };
        let abs_sum: f64 = samples(&out, t).iter().map(|o| o[2].abs()).sum();
        assert!(
            (sum - expected).abs() <= 4.0 * EPS * abs_sum + 1e-12 * expected.abs(),
            "{t:?}: {sum:e} vs {expected:e}"
        );
    }
}

#[test]
fn asymmetry_adds_ka_times_the_travelled_angle_on_the_rotation_axis() {
    let truth = truth_log(100.0, 480.0);
    let ka = [5.0 * PPM, 7.0 * PPM, 10.0 * PPM];
    let (_, v_z) = vertical_totals(&truth);
    for t in TRIADS {
        let out = corrupted(&only(t, |e| e.asymmetry = ka), 5, &truth);
        assert_on_true(
            &truth,
            &out,
            t,
            |d| [ka[0] * d[0].abs(), ka[1] * d[1].abs(), ka[2] * d[2].abs()],
            "asymmetry",
        );
    }
    // z gyro over 10 whole periods of (c): four 180° moves per period, so ∫|θ̇| = 40π; the
    // Earth rate w = Ω sin L adds +w on positive moves and dwells and −w on negative moves.
    // (c) spends equal time in both senses, so the net is w × dwell time (4 Ts per period).
    // |Δ| differs from ∫|ω| where ω_z changes sign inside a sample: the samples holding the
    // start and the end of each negative move. There |Δ| = P + N − 2·min(P, N), with P the
    // dwell part w·d (d of the sample at rest) and N the move part: θ̇ = −ατ from the move's
    // start (or end) over the s = h − d s inside the sample, N = αs²/2 − w·s. What this
    // leaves out is the stretch where 0 > θ̇ > −w, w²/(2α) per crossing, 40 crossings.
    let scheme = improved();
    let period = scheme.period().unwrap();
    let t_move = scheme.move_duration(std::f64::consts::PI).unwrap();
    let (w, alpha, dwell) = (OMEGA_IE * LAT_DEG.to_radians().sin(), 1.4 / 1.4043, 1.0);
    let out = corrupted(&only(Triad::Gyro, |e| e.asymmetry = ka), 5, &truth);
    let k_end = truth.t.iter().position(|&x| x > 10.0 * period).unwrap(); // first sample past 10 periods
    let t_cut = truth.t[k_end - 1];
    // The cut lies in the final dwell at θ = 0, which is short by 10·T_p − t_cut.
    let dwell_time = 40.0 * dwell - (10.0 * period - t_cut);
    let sample_of = |s: f64| truth.t.iter().position(|&x| x >= s).unwrap();
    let mut lost = 0.0;
    for j in 0..10 {
        // Cycle: +180°, dwell, −180°, dwell, −180°, dwell, +180°, dwell.
        for m in [1.0, 2.0] {
            let start = j as f64 * period + m * (t_move + dwell);
            let end = start + t_move;
            let (ks, ke) = (sample_of(start), sample_of(end));
            for (d, h) in [
                (start - truth.t[ks - 1], truth.dt(ks)),
                (truth.t[ke] - end, truth.dt(ke)),
            ] {
                let s = h - d;
                lost += (w * d).min((0.5 * alpha * s * s - w * s).max(0.0));
            }
        }
    }
    let expected = 40.0 * std::f64::consts::PI + w * dwell_time - 2.0 * lost;
    let sum: f64 = (0..k_end)
        .map(|k| out.dtheta[k][2] - truth.dtheta[k][2])
        .sum();
    let tol = 40.0 * w * w / (2.0 * alpha) + 1e-12 * expected;
    assert!(
        (sum / ka[2] - expected).abs() <= tol,
        "Σ|Δθz| = {} vs {expected} (tol {tol:e})",
        sum / ka[2]
    );
    // The accelerometer z axis sees +g throughout: k_a,z·g·T.
    let out = corrupted(&only(Triad::Accel, |e| e.asymmetry = ka), 5, &truth);
    let sum: f64 = out.dv.iter().zip(&truth.dv).map(|(o, r)| o[2] - r[2]).sum();
    assert!(
        (sum - ka[2] * v_z).abs() <= 1e-12 * ka[2] * v_z + 4.0 * EPS * 48_000.0 * 0.1,
        "accel: {sum:e}"
    );
}

#[test]
fn misalignment_couples_each_sensor_to_the_named_input_axis() {
    let truth = truth_log(100.0, 480.0);
    let mis = Misalignment {
        xy: 10.0 * ARCSEC,
        xz: -5.0 * ARCSEC,
        yx: 3.0 * ARCSEC,
        yz: 8.0 * ARCSEC,
        zx: -7.0 * ARCSEC,
        zy: 12.0 * ARCSEC,
    };
    let (theta_z, _) = vertical_totals(&truth);
    for t in TRIADS {
        let out = corrupted(&only(t, |e| e.misalignment = mis), 6, &truth);
        // `ij` = sensitivity of sensor i to input j, written out rather than taken from the code.
        assert_on_true(
            &truth,
            &out,
            t,
            |d| {
                [
                    mis.xy * d[1] + mis.xz * d[2],
                    mis.yx * d[0] + mis.yz * d[2],
                    mis.zx * d[0] + mis.zy * d[1],
                ]
            },
            "misalignment",
        );
        if let Triad::Gyro = t {
            // The x and y gyros pick up xz, yz times the table angle plus vertical Earth rate,
            // and x, y inputs that average out over the window; check the z share in total:
            // Σ(Δ̃_x − Δ_x) − xy·ΣΔθ_y = xz·(θ(T) − θ(0) + Ω sin L·T).
            let sum_y: f64 = truth.dtheta.iter().map(|d| d[1]).sum();
            let sum_x: f64 = out
                .dtheta
                .iter()
                .zip(&truth.dtheta)
                .map(|(o, r)| o[0] - r[0])
                .sum();
            let got = sum_x - mis.xy * sum_y;
            let expected = mis.xz * theta_z;
            assert!(
                (got - expected).abs() <= 1e-12 * expected.abs() + 1e-16,
                "{got:e} vs {expected:e}"
            );
        }
    }
}

/// Every term of one triad, switched off one at a time.
type Switch = (&'static str, fn(&mut TriadErrors));
const SWITCHES: [Switch; 11] = [
    ("bias", |e| e.bias = [0.0; 3]),
    ("drift_linear", |e| e.drift_linear = [0.0; 3]),
    ("drift_quadratic", |e| e.drift_quadratic = [0.0; 3]),
    ("ramp", |e| e.ramp = None),
    ("warmup", |e| e.warmup = None),
    ("markov", |e| e.markov = None),
    ("random_walk", |e| e.random_walk = [0.0; 3]),
    ("white", |e| e.white = [0.0; 3]),
    ("scale_factor", |e| e.scale_factor = [0.0; 3]),
    ("asymmetry", |e| e.asymmetry = [0.0; 3]),
    ("misalignment", |e| e.misalignment = Misalignment::default()),
];

#[test]
fn switching_a_term_off_removes_exactly_its_contribution() {
    // 60 s covers dwells, moves and their acceleration phases; quantisation is off because it
    // is the one non-additive step.
    let truth = truth_log(100.0, 60.0);
    let mut all = full_model();
    all.gyro.quantization = 0.0;
    all.accel.quantization = 0.0;
    let seed = 11;
    let out_all = corrupted(&all, seed, &truth);
    for t in TRIADS {
        // X alone: the full triad with every other term off (each term's own realisation).
        let alone: Vec<ImuLog> = SWITCHES
            .iter()
            .enumerate()
            .map(|(x, _)| {
                let mut m = SensorModel::ideal();
                let e = triad_mut(&mut m, t);
                *e = *triad_mut(&mut all.clone(), t);
                for (y, (_, off)) in SWITCHES.iter().enumerate() {
                    if y != x {
                        off(e);
                    }
                }
                corrupted(&m, seed, &truth)
            })
            .collect();
        for (x, (name, off)) in SWITCHES.iter().enumerate() {
            let mut without = all;
            off(triad_mut(&mut without, t));
            let out_without = corrupted(&without, seed, &truth);
            for k in 0..truth.len() {
                let tr = samples(&truth, t)[k];
                for (i, &tri) in tr.iter().enumerate() {
                    let contribution = samples(&alone[x], t)[k][i] - tri;
                    let diff = samples(&out_all, t)[k][i] - samples(&out_without, t)[k][i];
                    // Each output is Δ plus ≤ 12 partial sums, each rounding ≤ ε of a partial
                    // sum ≤ |Δ| + Σ_X|c_X|; three outputs and two differences: < 40 roundings.
                    let scale = tri.abs()
                        + alone
                            .iter()
                            .map(|a| (samples(a, t)[k][i] - tri).abs())
                            .sum::<f64>();
                    assert!(
                        (diff - contribution).abs() <= 40.0 * EPS * scale,
                        "{t:?} {name}[{i}] sample {k}: all − without = {diff:e}, alone = {contribution:e}"
                    );
                }
            }
            // The other triad does not see the switch at all: bit-identical.
            let other = match t {
                Triad::Gyro => Triad::Accel,
                Triad::Accel => Triad::Gyro,
            };
            assert!(
                samples(&out_all, other) == samples(&out_without, other),
                "{t:?} {name} leaked into {other:?}"
            );
        }
    }
}

#[test]
fn quantised_sum_stays_within_half_a_step_of_the_unquantised_sum() {
    let truth = truth_log(100.0, 480.0);
    let model = full_model();
    let mut plain = model;
    plain.gyro.quantization = 0.0;
    plain.accel.quantization = 0.0;
    // Quantisation draws nothing random, so the unquantised run has the same realisations.
    let (quant, unq) = (corrupted(&model, 21, &truth), corrupted(&plain, 21, &truth));
    for (t, q) in [
        (Triad::Gyro, model.gyro.quantization),
        (Triad::Accel, model.accel.quantization),
    ] {
        for i in 0..3 {
            let (mut s, mut sq, mut slack, mut worst) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
            for k in 0..truth.len() {
                let (xq, xu) = (samples(&quant, t)[k][i], samples(&unq, t)[k][i]);
                // Pulse counting: every output is a whole number of steps.
                let pulses = xq / q;
                assert!(
                    (pulses - pulses.round()).abs() <= 1e-9 * pulses.abs().max(1.0),
                    "{t:?}[{i}] sample {k}: {pulses} pulses"
                );
                s += xu;
                sq += xq;
                // The sums here and in the sensor are the same additions in the same order;
                // the test's sum of emitted values rounds ≤ ε|sq| per step plus ε|xq| each.
                slack += EPS * (sq.abs() + xq.abs());
                let err = (sq - s).abs();
                assert!(
                    err <= 0.5 * q + slack,
                    "{t:?}[{i}] sample {k}: |Q − S| = {err:e} > q/2 = {:e}",
                    0.5 * q
                );
                worst = worst.max(err);
            }
            // The round-off is really there: with residuals spread over [−q/2, q/2], all 48000
            // staying below 0.4q has probability 0.8^48000.
            assert!(
                worst > 0.4 * q,
                "{t:?}[{i}]: largest |Q − S| = {worst:e}, q = {q:e}"
            );
        }
    }
}
