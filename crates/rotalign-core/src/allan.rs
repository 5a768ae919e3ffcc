//! Overlapping Allan deviation of a rate series given as increments, and the standard noise
//! signatures to read it with.
//!
//! API: [`allan_deviation`] (overlapping estimate from increments), [`log_spaced_clusters`]
//! (cluster sizes to evaluate), and the model curves [`adev_white`], [`adev_random_walk`],
//! [`adev_quantization`], [`adev_gauss_markov`].
//!
//! # Estimator
//! With increments Δ_k = ∫y dt over samples of length dt (gyro Δθ, accel Δv), the angle
//! θ_j = Σ_{k<j} Δ_k (j = 0 … n) and clusters of m samples (τ = m·dt),
//!
//! σ²(τ) = Σ_{j=0}^{n−2m} (θ_{j+2m} − 2θ_{j+m} + θ_j)² / (2τ²(n − 2m + 1)),
//!
//! i.e. half the mean square difference of consecutive τ-averages of the rate, taken at every
//! start sample (overlapping). One pass of cumulative sums, O(n) per τ. The mean increment is
//! removed before summing: the second difference ignores it, and it would only cost precision.
//!
//! # Signatures (σ(τ) of one noise alone; rate units, e.g. rad/s)
//! * White rate noise of density N (ARW rad/√s, VRW m/s/√s): σ = N/√τ.
//! * Rate random walk K (rad/s/√s): σ = K·√(τ/3).
//! * Quantisation, round-off of the accumulated angle with step q (uniform, independent
//!   angle errors of variance q²/12): σ = √3·Q/τ with the IEEE-952 coefficient Q = q/√12, i.e.
//!   σ = q/(2τ). (A "Q" quoted as the step itself would overstate it by √12.)
//! * First-order Gauss–Markov rate of stationary σ_m and correlation time τ_c, x = τ/τ_c:
//!   σ²(τ) = σ_m²·(2x − 3 + 4e^{−x} − e^{−2x})/x².
//!   Derivation: σ² = Var ȳ − Cov(ȳ_k, ȳ_{k+1}) with R(s) = σ_m²e^{−|s|/τ_c}:
//!   Var ȳ = (2/τ²)∫₀^τ(τ − s)R(s)ds = (2σ_m²τ_c²/τ²)(x − 1 + e^{−x}) and
//!   Cov = σ_m²τ_c²(1 − e^{−x})²/τ². Limits: x → 0 gives K√(τ/3) with K² = 2σ_m²/τ_c,
//!   x → ∞ gives N/√τ with N² = 2σ_m²τ_c; the peak is σ ≈ 0.6174σ_m at τ ≈ 1.893τ_c.

/// Overlapping Allan deviation of the rate whose increments over `dt` s are `increments`, at
/// the cluster sizes `m_list`. Returns (τ = m·dt in s, σ(τ) in increment units per s, number
/// of second differences averaged), in the order of `m_list`. Cluster sizes with no second
/// difference (m = 0 or 2m > n) are left out, and so is everything when `dt` is not a finite
/// positive number.
pub fn allan_deviation(increments: &[f64], dt: f64, m_list: &[usize]) -> Vec<(f64, f64, usize)> {
    let n = increments.len();
    if n == 0 || !(dt.is_finite() && dt > 0.0) {
        return Vec::new();
    }
    let mean = increments.iter().sum::<f64>() / n as f64;
    let mut theta = Vec::with_capacity(n + 1);
    let mut acc = 0.0;
    theta.push(0.0);
    for d in increments {
        acc += d - mean;
        theta.push(acc);
    }
    m_list
        .iter()
        .filter(|&&m| m >= 1 && 2 * m <= n)
        .map(|&m| {
            let terms = n - 2 * m + 1;
            let sum: f64 = (0..terms)
                .map(|j| {
                    let d = theta[j + 2 * m] - 2.0 * theta[j + m] + theta[j];
                    d * d
                })
                .sum();
            let tau = m as f64 * dt;
            (tau, (sum / (2.0 * tau * tau * terms as f64)).sqrt(), terms)
        })
        .collect()
}

/// Cluster sizes 1 … (n − 1)/2 (so at least two second differences each), about
/// `per_decade` per decade (at least one), rounded to integers and without repeats.
pub fn log_spaced_clusters(n: usize, per_decade: usize) -> Vec<usize> {
    let m_max = n.saturating_sub(1) / 2;
    let step = 1.0 / per_decade.max(1) as f64;
    let mut out: Vec<usize> = Vec::new();
    for j in 0.. {
        let m = 10f64.powf(j as f64 * step).round() as usize;
        if m > m_max {
            break;
        }
        if out.last() != Some(&m) {
            out.push(m);
        }
    }
    out
}

/// σ(τ) of white rate noise of density `n` (rad/√s or m/s/√s).
pub fn adev_white(n: f64, tau: f64) -> f64 {
    n / tau.sqrt()
}

/// σ(τ) of a rate random walk of intensity `k` (rad/s/√s or m/s²/√s).
pub fn adev_random_walk(k: f64, tau: f64) -> f64 {
    k * (tau / 3.0).sqrt()
}

/// σ(τ) of round-off of the accumulated increment with step `q` (rad or m/s): q/(2τ).
pub fn adev_quantization(q: f64, tau: f64) -> f64 {
    0.5 * q / tau
}

/// σ(τ) of a first-order Gauss–Markov rate of stationary `sigma` and correlation time `tau_c`.
pub fn adev_gauss_markov(sigma: f64, tau_c: f64, tau: f64) -> f64 {
    let x = tau / tau_c;
    // f(x) = 2x − 3 + 4e^{−x} − e^{−2x} = Σ_{n≥3} (−1)ⁿ(4 − 2ⁿ)xⁿ/n! = 2x³/3 − x⁴/2 + …;
    // the closed form cancels for small x, so sum the series there.
    let f = if x < 1.0 {
        let mut power = x * x * x / 6.0;
        let mut two = 8.0;
        let mut sign = -1.0;
        let mut sum = 0.0;
        for k in 3..40 {
            let term = sign * (4.0 - two) * power;
            sum += term;
            if term.abs() <= 1e-17 * sum.abs() {
                break;
            }
            power *= x / (k + 1) as f64;
            two *= 2.0;
            sign = -sign;
        }
        sum
    } else {
        2.0 * x - 3.0 + 4.0 * (-x).exp() - (-2.0 * x).exp()
    };
    sigma * (f.max(0.0)).sqrt() / x
}
