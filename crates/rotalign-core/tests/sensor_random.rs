//! The random terms: moments of white noise, the exact joint laws of the random-walk and
//! Gauss–Markov steps, reproducibility and independence of the seeded streams.
//!
//! Every band is ±5σ of its statistic under the model (fixed seeds; a false alarm chance of
//! about 6e-7 per check), except the correlation checks the brief fixes at ±4/√n.

mod sensor_common;

use rotalign_core::sensor::{
    apply, GaussMarkov, SensorModel, SensorState, SensorStream, TriadErrors,
};
use rotalign_core::units::{DEG_PER_HOUR, DEG_PER_HOUR_PER_SQRT_HOUR, DEG_PER_SQRT_HOUR, MICRO_G};
use sensor_common::*;

/// Run a stream over n still samples of length h: the outputs (gyro, accel) and the state at
/// the end of every sample.
fn run(
    model: &SensorModel,
    seed: u64,
    n: usize,
    h: f64,
) -> (Vec<[f64; 3]>, Vec<[f64; 3]>, Vec<SensorState>) {
    let mut s = SensorStream::new(model, seed).unwrap();
    let (mut g, mut a, mut st) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for k in 0..n {
        let (mut dth, mut dv) = ([0.0; 3], [0.0; 3]);
        s.corrupt(k as f64 * h, (k + 1) as f64 * h, &mut dth, &mut dv);
        g.push(dth);
        a.push(dv);
        st.push(s.state());
    }
    (g, a, st)
}

fn with(t: Triad, set: impl Fn(&mut TriadErrors)) -> SensorModel {
    let mut m = SensorModel::ideal();
    set(triad_mut(&mut m, t));
    m
}

/// Sample variance (known zero mean) over the true variance is χ²_n/n for n independent
/// normal values: assert it lies in the ±5σ band.
fn assert_variance(values: &[f64], variance: f64, what: &str) {
    let r = mean_square(values) / variance;
    let (lo, hi) = variance_band(values.len() as f64);
    assert!(
        lo <= r && r <= hi,
        "{what}: variance ratio {r} outside [{lo}, {hi}]"
    );
}

/// Fisher's z: atanh of a sample correlation of n independent pairs is normal with
/// sd 1/√(n − 3) about atanh ρ.
fn assert_correlation(a: &[f64], b: &[f64], rho: f64, what: &str) {
    let r = correlation(a, b);
    let band = 5.0 / (a.len() as f64 - 3.0).sqrt();
    assert!(
        (r.atanh() - rho.atanh()).abs() <= band,
        "{what}: correlation {r}, expected {rho} (z band {band})"
    );
}

/// Independent series: sample correlation within ±4/√n (its sd is 1/√n).
fn assert_uncorrelated(a: &[f64], b: &[f64], what: &str) {
    let r = correlation(a, b);
    let band = 4.0 / (a.len() as f64).sqrt();
    assert!(r.abs() <= band, "{what}: correlation {r} beyond ±{band}");
}

#[test]
fn white_increments_have_variance_n_squared_h_at_any_interval() {
    let n_g = [0.001, 0.002, 0.0005].map(|v| v * DEG_PER_SQRT_HOUR);
    let n_a = [10.0, 5.0, 20.0].map(|v| v * MICRO_G * 1.0);
    let model = SensorModel {
        gyro: TriadErrors {
            white: n_g,
            ..TriadErrors::ideal()
        },
        accel: TriadErrors {
            white: n_a,
            ..TriadErrors::ideal()
        },
    };
    for h in [0.01, 1.0 / 2000.0] {
        let (g, a, _) = run(&model, 3, 200_000, h);
        for i in 0..3 {
            assert_variance(
                &axis(&g, i),
                n_g[i] * n_g[i] * h,
                &format!("gyro white[{i}] h = {h}"),
            );
            assert_variance(
                &axis(&a, i),
                n_a[i] * n_a[i] * h,
                &format!("accel white[{i}] h = {h}"),
            );
            // Mean zero: |mean| ≤ 5σ/√n.
            let m = axis(&g, i).iter().sum::<f64>() / g.len() as f64;
            assert!(
                m.abs() <= 5.0 * n_g[i] * h.sqrt() / (g.len() as f64).sqrt(),
                "gyro white[{i}] mean {m:e}"
            );
        }
    }
    // Irregular intervals: each increment scales with its own √h.
    let mut log = zero_log(0, 0.01);
    let mut t = 0.0;
    for k in 0..100_000 {
        t += if k % 3 == 0 { 0.004 } else { 0.013 };
        log.t.push(t);
        log.dtheta.push([0.0; 3]);
        log.dv.push([0.0; 3]);
    }
    apply(&model, 4, &mut log).unwrap();
    let normalised: Vec<f64> = (0..log.len())
        .map(|k| log.dtheta[k][0] / (n_g[0] * log.dt(k).sqrt()))
        .collect();
    assert_variance(&normalised, 1.0, "white over irregular intervals");
}

#[test]
fn random_walk_steps_follow_the_exact_joint_law_of_bias_and_its_integral() {
    let k = [1e-3, 5e-3, 2e-3].map(|v| v * DEG_PER_HOUR_PER_SQRT_HOUR);
    let h = 0.01;
    let model = with(Triad::Gyro, |e| e.random_walk = k);
    // b = 0 at the start.
    assert_eq!(
        SensorStream::new(&model, 5)
            .unwrap()
            .state()
            .gyro
            .random_walk,
        [0.0; 3]
    );
    let n = 200_000;
    let (g, _, st) = run(&model, 5, n, h);
    for i in 0..3 {
        let b = |j: usize| {
            if j == 0 {
                0.0
            } else {
                st[j - 1].gyro.random_walk[i]
            }
        };
        // Independent increments of W: (Δb, ∫b − b0·h) are i.i.d. over samples with
        // Var Δb = K²h, Var = K²h³/3, correlation (h²/2)/√(h·h³/3) = √3/2.
        let db: Vec<f64> = (0..n).map(|j| b(j + 1) - b(j)).collect();
        let r: Vec<f64> = (0..n).map(|j| g[j][i] - b(j) * h).collect();
        assert_variance(&db, k[i] * k[i] * h, &format!("Δb[{i}]"));
        assert_variance(
            &r,
            k[i] * k[i] * h * h * h / 3.0,
            &format!("∫b − b0 h [{i}]"),
        );
        assert_correlation(&db, &r, 3f64.sqrt() / 2.0, &format!("rw[{i}]"));
    }
}

/// Closed forms of a stationary Gauss–Markov x (σ, τ) over one interval h, u = h/τ, derived
/// from its autocovariance σ²e^{−|s|/τ}:
/// Var ∫₀ʰx = ∫∫σ²e^{−|s−r|/τ} = 2σ²τ²(u − 1 + e^{−u});
/// Cov(x(h), ∫₀ʰx) = ∫₀ʰσ²e^{−(h−s)/τ}ds = σ²τ(1 − e^{−u}).
fn gm_integral_variance(sigma: f64, tau: f64, h: f64) -> f64 {
    let u = h / tau;
    2.0 * sigma * sigma * tau * tau * (u - 1.0 + (-u).exp())
}

#[test]
fn gauss_markov_is_stationary_with_lag_correlation_exp_minus_h_over_tau() {
    let sigma = [0.003, 0.005, 0.01].map(|v| v * DEG_PER_HOUR);
    let h = 0.01;
    // The stationary start: the initial state over many seeds is N(0, σ²).
    let starts: Vec<SensorState> = (0..4000)
        .map(|seed| {
            let m = with(Triad::Accel, |e| {
                e.markov = Some(GaussMarkov { sigma, tau: 0.1 })
            });
            SensorStream::new(&m, seed).unwrap().state()
        })
        .collect();
    for (i, sig) in sigma.iter().enumerate() {
        let x0: Vec<f64> = starts.iter().map(|s| s.accel.markov[i]).collect();
        assert_variance(&x0, sig * sig, &format!("initial GM[{i}]"));
    }
    // u = h/τ = 0.1 (smooth) and 5 (faster than the sampling, where a sampled model fails).
    for tau in [0.1, 0.002] {
        let model = with(Triad::Gyro, |e| e.markov = Some(GaussMarkov { sigma, tau }));
        let n = 1_000_000;
        let (g, _, st) = run(&model, 6, n, h);
        let phi = (-h / tau).exp();
        for i in 0..3 {
            let x: Vec<f64> = st.iter().map(|s| s.gyro.markov[i]).collect();
            // The exact step is AR(1): x_{k+1} = φx_k + e_k with i.i.d. e_k ~ N(0, σ²(1 − φ²)).
            // Least squares of x_{k+1} on x_k has sd √((1 − φ²)/n).
            let (sxy, sxx) = x
                .windows(2)
                .fold((0.0, 0.0), |(a, b), w| (a + w[0] * w[1], b + w[0] * w[0]));
            let phi_hat = sxy / sxx;
            let band = 5.0 * ((1.0 - phi * phi) / n as f64).sqrt();
            assert!(
                (phi_hat - phi).abs() <= band,
                "τ = {tau} GM[{i}]: lag-1 {phi_hat} vs e^(−h/τ) = {phi} ± {band}"
            );
            let innovations: Vec<f64> = x.windows(2).map(|w| w[1] - phi * w[0]).collect();
            assert_variance(
                &innovations,
                sigma[i] * sigma[i] * (1.0 - phi * phi),
                &format!("τ = {tau} innovation[{i}]"),
            );
            // Thinned by 100 samples (correlation φ^100 ≤ e^{−10}, negligible) the values are
            // independent: stationary variance σ², the integral's variance and its correlation
            // with the end state, from the closed forms above.
            let thin: Vec<usize> = (1..n).step_by(100).collect();
            let xs: Vec<f64> = thin.iter().map(|&k| x[k]).collect();
            let is: Vec<f64> = thin.iter().map(|&k| g[k][i]).collect();
            assert_variance(
                &xs,
                sigma[i] * sigma[i],
                &format!("τ = {tau} stationary GM[{i}]"),
            );
            let var_i = gm_integral_variance(sigma[i], tau, h);
            assert_variance(&is, var_i, &format!("τ = {tau} ∫GM[{i}]"));
            let cov = sigma[i] * sigma[i] * tau * (1.0 - phi);
            assert_correlation(
                &xs,
                &is,
                cov / (sigma[i] * var_i.sqrt()),
                &format!("τ = {tau} x vs ∫x [{i}]"),
            );
        }
    }
}

#[test]
fn gauss_markov_much_slower_than_the_sampling_keeps_its_bridge_variance() {
    // u = h/τ = 1e-8, where the integral's variance 2σ²τ²(u − 1 + e^{−u}) cancels to nothing
    // in double precision. Given the end states, x is a bridge: to leading order in u
    // (a Brownian bridge of intensity q² = 2σ²/τ), I − h(x0 + x1)/2 = q∫(W − sW(h)/h) has
    // variance q²h³/12 = σ²h²u/6, independent from sample to sample (Markov property); the
    // O(u) corrections are 1e-8 relative, far inside the band.
    let (sigma, tau, h) = (1e-7, 1e6, 0.01);
    let model = with(Triad::Gyro, |e| {
        e.markov = Some(GaussMarkov {
            sigma: [sigma; 3],
            tau,
        })
    });
    let n = 200_000;
    let (g, _, st) = run(&model, 7, n, h);
    let x0 = SensorStream::new(&model, 7).unwrap().state().gyro.markov;
    for i in 0..3 {
        let x = |k: usize| {
            if k == 0 {
                x0[i]
            } else {
                st[k - 1].gyro.markov[i]
            }
        };
        let r: Vec<f64> = (0..n)
            .map(|k| g[k][i] - 0.5 * h * (x(k) + x(k + 1)))
            .collect();
        assert_variance(
            &r,
            sigma * sigma * h * h * (h / tau) / 6.0,
            &format!("bridge[{i}]"),
        );
    }
}

#[test]
fn same_seed_is_bit_identical_through_apply_and_the_stream() {
    let truth = truth_log(100.0, 60.0);
    let model = full_model();
    let (a, b) = (corrupted(&model, 42, &truth), corrupted(&model, 42, &truth));
    let bits = |l: &rotalign_core::truth::ImuLog| -> Vec<u64> {
        l.dtheta
            .iter()
            .chain(&l.dv)
            .flat_map(|v| v.map(f64::to_bits))
            .collect()
    };
    assert_eq!(bits(&a), bits(&b));
    // The streaming API gives the same as apply.
    let mut s = SensorStream::new(&model, 42).unwrap();
    let mut c = truth.clone();
    let mut prev = c.t_start;
    for k in 0..c.len() {
        s.corrupt(prev, c.t[k], &mut c.dtheta[k], &mut c.dv[k]);
        prev = c.t[k];
    }
    assert_eq!(bits(&a), bits(&c));
    // A different seed changes every unquantised sample: each carries continuous noise.
    let mut plain = model;
    plain.gyro.quantization = 0.0;
    plain.accel.quantization = 0.0;
    let (p, d) = (corrupted(&plain, 42, &truth), corrupted(&plain, 43, &truth));
    assert!(bits(&p).iter().zip(bits(&d)).all(|(x, y)| *x != y));
}

#[test]
fn different_seeds_give_uncorrelated_noise() {
    let model = SensorModel {
        gyro: TriadErrors {
            white: [1e-6; 3],
            ..TriadErrors::ideal()
        },
        accel: TriadErrors {
            white: [1e-4; 3],
            ..TriadErrors::ideal()
        },
    };
    let n = 100_000;
    let (g1, a1, _) = run(&model, 1, n, 0.01);
    for seed in [2, 1 << 32, u64::MAX] {
        let (g2, a2, _) = run(&model, seed, n, 0.01);
        for i in 0..3 {
            assert_uncorrelated(
                &axis(&g1, i),
                &axis(&g2, i),
                &format!("gyro[{i}] seeds 1, {seed}"),
            );
            assert_uncorrelated(
                &axis(&a1, i),
                &axis(&a2, i),
                &format!("accel[{i}] seeds 1, {seed}"),
            );
        }
    }
}

#[test]
fn terms_axes_and_triads_draw_uncorrelated_streams() {
    let (n, h, seed) = (100_000, 0.01f64, 9);
    let tau: f64 = 0.05;
    let phi = (-h / tau).exp();
    let random = |t: Triad| {
        with(t, |e| {
            e.white = [1e-6; 3];
            e.random_walk = [1e-7; 3];
            e.markov = Some(GaussMarkov {
                sigma: [1e-6; 3],
                tau,
            });
        })
    };
    // One series per (triad, term, axis): white increments from a white-only run, and the
    // i.i.d. innovations Δb and x_k − φx_{k−1} of the random walk and Gauss–Markov states.
    let mut series: Vec<(String, Vec<f64>)> = Vec::new();
    for t in TRIADS {
        let only_white = with(t, |e| e.white = [1e-6; 3]);
        let (g, a, _) = run(&only_white, seed, n, h);
        let (_, _, st) = run(&random(t), seed, n, h);
        let tri = |s: &SensorState| match t {
            Triad::Gyro => s.gyro,
            Triad::Accel => s.accel,
        };
        for i in 0..3 {
            series.push((
                format!("{t:?} white[{i}]"),
                axis(if let Triad::Gyro = t { &g } else { &a }, i),
            ));
            let rw: Vec<f64> = st
                .windows(2)
                .map(|w| tri(&w[1]).random_walk[i] - tri(&w[0]).random_walk[i])
                .collect();
            let gm: Vec<f64> = st
                .windows(2)
                .map(|w| tri(&w[1]).markov[i] - phi * tri(&w[0]).markov[i])
                .collect();
            series.push((format!("{t:?} random_walk[{i}]"), rw));
            series.push((format!("{t:?} markov[{i}]"), gm));
        }
    }
    // 18 series, 153 pairs; each sample correlation of independent series has sd 1/√n.
    for (x, (na, a)) in series.iter().enumerate() {
        for (nb, b) in &series[x + 1..] {
            let m = a.len().min(b.len());
            assert_uncorrelated(&a[1..m], &b[1..m], &format!("{na} vs {nb}"));
        }
    }
}

#[test]
fn switching_one_term_off_leaves_every_other_realisation_bit_identical() {
    let random = |e: &mut TriadErrors| {
        e.white = [1e-6; 3];
        e.random_walk = [1e-7; 3];
        e.markov = Some(GaussMarkov {
            sigma: [1e-6, 2e-6, 3e-6],
            tau: 1.0,
        });
    };
    let mut all = SensorModel::ideal();
    random(&mut all.gyro);
    random(&mut all.accel);
    let (n, h, seed) = (5_000, 0.01, 13);
    let (_, _, st_all) = run(&all, seed, n, h);
    // White off in the gyro: every state identical.
    let mut m = all;
    m.gyro.white = [0.0; 3];
    assert_eq!(run(&m, seed, n, h).2, st_all);
    // Gyro Gauss–Markov off: the accel states and the gyro random walk unchanged.
    let mut m = all;
    m.gyro.markov = None;
    let (_, _, st) = run(&m, seed, n, h);
    for (a, b) in st.iter().zip(&st_all) {
        assert_eq!(a.accel, b.accel);
        assert_eq!(a.gyro.random_walk, b.gyro.random_walk);
    }
    // One axis of a term off: the other axes' outputs unchanged.
    let only_white = with(Triad::Gyro, |e| e.white = [1e-6, 2e-6, 3e-6]);
    let mut one_off = only_white;
    one_off.gyro.white[1] = 0.0;
    let (g_all, _, _) = run(&only_white, seed, n, h);
    let (g_off, _, _) = run(&one_off, seed, n, h);
    for (a, b) in g_all.iter().zip(&g_off) {
        assert_eq!(
            (a[0].to_bits(), a[2].to_bits()),
            (b[0].to_bits(), b[2].to_bits())
        );
        assert_eq!(b[1], 0.0);
    }
}
