//! The overlapping Allan deviation: the estimator on an exact input, and the noise signatures
//! of the sensor model's random terms (level and slope) within argued statistical bands.
//!
//! Band: an overlapping Allan variance at cluster m over n samples (M = n/m clusters) is
//! treated as χ²_ν/ν with ν = M/2. The published equivalent degrees of freedom of the
//! overlapping estimator are larger for every noise used here: ≈ 1.5M·4m²/(4m² + 5) ≥ 0.67M
//! for white rate noise, ≈ M − 3 for rate random walk (≥ 0.86M at M ≥ 20), ≈ n/2 ≥ M/2 for
//! white angle noise (quantisation); a Gauss–Markov rate lies between the first two. ν = M/2
//! therefore widens the bands, and with ±5σ quantiles a false alarm is below 1e-6 per point.
//! Only clusters with M ≥ 20 are checked, where Wilson–Hilferty's χ² quantile is accurate.

mod sensor_common;

use rotalign_core::allan::{
    adev_gauss_markov, adev_quantization, adev_random_walk, adev_white, allan_deviation, log_spaced_clusters,
};
use rotalign_core::sensor::{GaussMarkov, SensorModel, SensorStream, TriadErrors};
use rotalign_core::units::{DEG_PER_HOUR, DEG_PER_HOUR_PER_SQRT_HOUR, DEG_PER_SQRT_HOUR};
use sensor_common::*;

/// Gyro output of a still IMU over n samples of h s with the given gyro errors.
fn gyro_output(e: TriadErrors, seed: u64, n: usize, h: f64) -> Vec<[f64; 3]> {
    let mut s = SensorStream::new(&SensorModel { gyro: e, accel: TriadErrors::ideal() }, seed).unwrap();
    (0..n)
        .map(|k| {
            let (mut dth, mut dv) = ([0.0; 3], [0.0; 3]);
            s.corrupt(k as f64 * h, (k + 1) as f64 * h, &mut dth, &mut dv);
            dth
        })
        .collect()
}

/// σ(τ) band at M = n/m clusters: (lower, upper) factors on the expected deviation.
fn adev_band(n: usize, m: usize) -> (f64, f64) {
    let (lo, hi) = variance_band(n as f64 / m as f64 / 2.0);
    (lo.sqrt(), hi.sqrt())
}

/// Check every cluster with at least 20 clusters in the log against `expected(τ)`; returns
/// the checked (τ, σ̂, lower, upper) for slope checks.
fn assert_adev(x: &[f64], h: f64, expected: impl Fn(f64) -> f64, what: &str) -> Vec<(f64, f64, f64, f64)> {
    let n = x.len();
    let ms: Vec<usize> = log_spaced_clusters(n, 5).into_iter().filter(|&m| n / m >= 20).collect();
    let mut checked = Vec::new();
    for (tau, adev, _) in allan_deviation(x, h, &ms) {
        let m = (tau / h).round() as usize;
        let (lo, hi) = adev_band(n, m);
        let e = expected(tau);
        assert!(lo * e <= adev && adev <= hi * e, "{what}: τ = {tau} s σ = {adev:e}, expected {e:e} in [{lo}, {hi}]×");
        checked.push((tau, adev / e, lo, hi));
    }
    assert!(checked.len() >= 10, "{what}: only {} clusters checked", checked.len());
    checked
}

#[test]
fn estimator_gives_a_tau_over_root_two_for_a_rate_ramp_at_every_cluster() {
    // y(t) = c + a t: consecutive τ-averages differ by aτ, so σ² = (aτ)²/2 exactly, and the
    // constant c drops out. Increments are the exact integrals c·h + a·h(t_{k−1} + t_k)/2.
    let (c, a, h, n) = (3.0, 0.02, 0.1, 1000);
    let x: Vec<f64> = (0..n).map(|k| c * h + a * h * (2 * k + 1) as f64 * h / 2.0).collect();
    let ms: Vec<usize> = vec![0, 1, 2, 7, 100, 499, 500, 501];
    let out = allan_deviation(&x, h, &ms);
    // m = 0 and 2m > n have no second difference and are left out.
    assert_eq!(out.iter().map(|r| (r.0 / h).round() as usize).collect::<Vec<_>>(), vec![1, 2, 7, 100, 499, 500]);
    let big_t = n as f64 * h;
    for (tau, adev, terms) in out {
        let m = (tau / h).round() as usize;
        assert_eq!(terms, n - 2 * m + 1);
        // Round-off: the cumulative angle (≤ aT²/2) carries ≤ n·ε of it, and the second
        // difference (weights 1, 2, 1) ≤ 4 times that, against a true value aτ².
        let tol = 4.0 * n as f64 * EPS * (big_t * big_t / 2.0) / (tau * tau);
        let expected = a * tau / 2f64.sqrt();
        assert!((adev / expected - 1.0).abs() <= tol, "τ = {tau}: {adev} vs {expected}");
    }
    assert!(allan_deviation(&x, 0.0, &[1]).is_empty());
    assert!(allan_deviation(&x, f64::NAN, &[1]).is_empty());
    assert!(allan_deviation(&[], h, &[1]).is_empty());
}

#[test]
fn log_spaced_clusters_run_from_one_to_half_the_length_without_repeats() {
    let ms = log_spaced_clusters(1000, 10);
    assert_eq!(ms[0], 1);
    assert!(ms.windows(2).all(|w| w[1] > w[0]));
    // Up to (n − 1)/2 = 499 (two second differences at least), with the decades on the grid.
    assert!(*ms.last().unwrap() <= 499 && *ms.last().unwrap() >= 398);
    for p in [10, 100] {
        assert!(ms.contains(&p));
    }
    // At 10 per decade consecutive sizes come from consecutive grid points 10^{j/10}, each
    // rounded by ≤ 1/2: m' ≤ 10^0.1·(m + 1/2) + 1/2.
    assert!(ms.windows(2).all(|w| (w[1] as f64) <= 10f64.powf(0.1) * (w[0] as f64 + 0.5) + 0.5));
    assert_eq!(log_spaced_clusters(1000, 0), vec![1, 10, 100]);
    assert_eq!(log_spaced_clusters(3, 10), vec![1]);
    assert!(log_spaced_clusters(2, 10).is_empty());
}

#[test]
fn angle_random_walk_gives_n_over_root_tau() {
    let n_arw = [0.001, 0.0005, 0.002].map(|v| v * DEG_PER_SQRT_HOUR);
    let h = 0.01;
    let out = gyro_output(TriadErrors { white: n_arw, ..TriadErrors::ideal() }, 31, 400_000, h);
    for (i, n) in n_arw.iter().enumerate() {
        // Level N at every τ is also the slope −1/2.
        assert_adev(&axis(&out, i), h, |tau| n / tau.sqrt(), &format!("ARW[{i}]"));
    }
}

#[test]
fn rate_random_walk_rises_as_k_root_tau_over_3() {
    let k = [0.01, 0.02, 0.005].map(|v| v * DEG_PER_HOUR_PER_SQRT_HOUR);
    let h = 0.01;
    let n = 400_000;
    let out = gyro_output(TriadErrors { random_walk: k, ..TriadErrors::ideal() }, 32, n, h);
    for (i, ki) in k.iter().enumerate() {
        let checked = assert_adev(&axis(&out, i), h, |tau| ki * (tau / 3.0).sqrt(), &format!("RRW[{i}]"));
        // Slope between the first cluster and the last with ≥ 100 clusters in the log: 1/2
        // plus the log-ratio of the two ratios σ̂/σ, which their bands bound. The bound is
        // narrow enough (< 0.25 wide) to tell +1/2 from white noise (−1/2) or a drift (+1).
        let a = checked[0];
        let b = *checked.iter().rfind(|c| n as f64 * h / c.0 >= 100.0).unwrap();
        let span = (b.0 / a.0).ln();
        let slope = 0.5 + (b.1 / a.1).ln() / span;
        let (lo, hi) = (0.5 + (b.2 / a.3).ln() / span, 0.5 + (b.3 / a.2).ln() / span);
        assert!(lo <= slope && slope <= hi && hi - lo < 0.25, "RRW[{i}] slope {slope} outside [{lo}, {hi}]");
    }
}

/// Allan variance of a rate with autocovariance R(r) = σ²e^{−r/τc}, from the definition:
/// σ²(τ) = (1/τ²)∫₀^{2τ} R(r)·k(r) dr with k = 2τ − 3r on [0, τ] and r − 2τ on [τ, 2τ] (the
/// autocorrelation of the difference-of-averages window), by Simpson's rule. Independent of
/// the closed form in `allan`; 20000 panels leave a relative error < 1e-10 for τ ≤ 100τc
/// (fourth derivative of e^{−r/τc} over panels of ≤ 0.01τc), and the kernel's cancellation
/// at small τ costs a factor τc/τ ≤ 1e4 of that.
fn gm_adev_by_quadrature(sigma: f64, tau_c: f64, tau: f64) -> f64 {
    let simpson = |a: f64, b: f64, f: &dyn Fn(f64) -> f64| {
        let n = 20_000;
        let h = (b - a) / n as f64;
        let mut s = f(a) + f(b);
        for j in 1..n {
            s += f(a + j as f64 * h) * if j % 2 == 1 { 4.0 } else { 2.0 };
        }
        s * h / 3.0
    };
    let r = |x: f64| sigma * sigma * (-x / tau_c).exp();
    let first = simpson(0.0, tau, &|x| (2.0 * tau - 3.0 * x) * r(x));
    let second = simpson(tau, 2.0 * tau, &|x| (x - 2.0 * tau) * r(x));
    ((first + second) / (tau * tau)).sqrt()
}

#[test]
fn gauss_markov_closed_form_matches_the_definition_its_limits_and_its_peak() {
    let (sigma, tau_c) = (2.0, 3.0);
    for x in [1e-3, 0.01, 0.3, 0.999, 1.0, 1.001, 1.893, 7.0, 100.0] {
        let (got, want) = (adev_gauss_markov(sigma, tau_c, x * tau_c), gm_adev_by_quadrature(sigma, tau_c, x * tau_c));
        assert!((got / want - 1.0).abs() < 1e-8, "x = {x}: closed form {got} vs quadrature {want}");
    }
    // Limits: x → 0 is a rate random walk of K² = 2σ²/τc (relative correction −3x/8), x → ∞
    // white rate noise of N² = 2σ²τc (relative correction −3/(4x)).
    let k = (2.0 * sigma * sigma / tau_c).sqrt();
    let n = (2.0 * sigma * sigma * tau_c).sqrt();
    assert!((adev_gauss_markov(sigma, tau_c, 1e-6 * tau_c) / adev_random_walk(k, 1e-6 * tau_c) - 1.0).abs() < 1e-6);
    assert!((adev_gauss_markov(sigma, tau_c, 1e6 * tau_c) / adev_white(n, 1e6 * tau_c) - 1.0).abs() < 1e-6);
    // Peak, searched on the definition (golden section on [0.5, 5]·τc): τ ≈ 1.89τc, σ ≈ 0.618σ.
    let f = |x: f64| gm_adev_by_quadrature(1.0, 1.0, x);
    let (mut a, mut b) = (0.5, 5.0);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    while b - a > 1e-6 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if f(c) > f(d) {
            b = d;
        } else {
            a = c;
        }
    }
    assert!((a - 1.89).abs() < 0.01, "peak at τ = {a} τc");
    assert!((f(a) - 0.618).abs() < 1e-3, "peak σ = {} σ_m", f(a));
    // Quantisation: √3·Q/τ with Q = q/√12 is q/(2τ).
    let q = 0.05;
    assert!((adev_quantization(q, 0.3) - 3f64.sqrt() * (q / 12f64.sqrt()) / 0.3).abs() < 1e-15);
}

#[test]
fn gauss_markov_rate_follows_its_allan_curve_through_the_peak() {
    let sigma = [0.003, 0.005, 0.01].map(|v| v * DEG_PER_HOUR);
    let (tau_c, h) = (1.0, 0.01);
    let e = TriadErrors { markov: Some(GaussMarkov { sigma, tau: tau_c }), ..TriadErrors::ideal() };
    let out = gyro_output(e, 33, 1_000_000, h);
    for (i, s) in sigma.iter().enumerate() {
        let x = axis(&out, i);
        let checked = assert_adev(&x, h, |tau| gm_adev_by_quadrature(*s, tau_c, tau), &format!("GM[{i}]"));
        // The checks span the rise (τ ≪ τc), the peak and the fall (τ ≫ τc).
        assert!(checked[0].0 < 0.1 * tau_c && checked[checked.len() - 1].0 > 100.0 * tau_c);
        // And at the peak itself: 0.6174σ at 1.893τc.
        let (_, adev, _) = allan_deviation(&x, h, &[189])[0];
        let (lo, hi) = adev_band(x.len(), 189);
        let e = gm_adev_by_quadrature(*s, tau_c, 1.89);
        assert!(lo * e <= adev && adev <= hi * e && (e / s - 0.6174).abs() < 1e-3, "GM[{i}] peak {adev:e} vs {e:e}");
    }
}

#[test]
fn quantisation_gives_q_over_two_tau_and_shows_above_white_noise_at_short_tau() {
    // White noise with σ per sample = q spreads the accumulated sum over many steps: the
    // residual S mod q is uniform and independent of the noise to e^{−2π²} ≈ 3e-9 (the
    // normal characteristic function at 2π/q), so the round-off is white angle noise of
    // variance q²/12.
    let (q, h, n) = (1e-6, 0.01f64, 400_000);
    let n_arw = q / h.sqrt();
    let white = TriadErrors { white: [n_arw; 3], ..TriadErrors::ideal() };
    let quant = TriadErrors { quantization: q, ..white };
    let (plain, counted) = (gyro_output(white, 34, n, h), gyro_output(quant, 34, n, h));
    for i in 0..3 {
        // Round-off alone (same noise realisation): q/(2τ) = √3·Q/τ, slope −1.
        let d: Vec<f64> = counted.iter().zip(&plain).map(|(a, b)| a[i] - b[i]).collect();
        assert_adev(&d, h, |tau| q / (2.0 * tau), &format!("quantisation[{i}]"));
        // The quantised output: N²/τ + q²/(4τ²); at τ = h the round-off is 20% of the variance
        // (11% at 2h), far outside the band around white noise alone.
        let x = axis(&counted, i);
        for (tau, adev, _) in allan_deviation(&x, h, &[1, 2, 4]) {
            let m = (tau / h).round() as usize;
            let (lo, hi) = adev_band(n, m);
            let e = (n_arw * n_arw / tau + q * q / (4.0 * tau * tau)).sqrt();
            assert!(lo * e <= adev && adev <= hi * e, "quantised[{i}] τ = {tau}: {adev:e} vs {e:e}");
            if m <= 2 {
                // ≥ 6% above white alone, against an upper band of ≤ 1.2% at these M.
                assert!(adev > hi * n_arw / tau.sqrt(), "quantised[{i}] τ = {tau}: not above white alone");
            }
        }
    }
}
