"""Sampling distributions for reading the paper's statistics (no SciPy).

The paper quotes one number per scheme from 10 runs without saying which statistic it is.
Two readings are tested here, both for n independent N(μ, σ²) final errors:

* sample standard deviation s (about the runs' mean): (n - 1) s² / σ² ~ χ²(n - 1), whatever μ;
* RMS about zero: n RMS² / σ² ~ noncentral χ²(n, λ = n μ² / σ²).

API
---
chi2_cdf(x, k) -> float
    P(χ²(k) <= x), the regularised lower incomplete gamma P(k/2, x/2).
ncx2_cdf(x, k, lam) -> float
    P(noncentral χ²(k, λ) <= x) as the Poisson mixture of central χ² CDFs.
p_std_below(value, sigma, n), p_rms_below(value, mu, sigma, n) -> float
    P(statistic <= value) under the model.
tail(p) -> float
    min(p, 1 - p): the probability of a statistic at least as far out as the value, on its side.
normal_abs_below(value, sigma) -> float
    P(|e| <= value) for one run e ~ N(0, σ²).
beta_inc(a, b, x) -> float
    The regularised incomplete beta I_x(a, b).
f_cdf(x, d1, d2) -> float
    P(F(d1, d2) <= x): the ratio of two sample variances, for a std tested against a std.
t_cdf(x, dof) -> float
    P(T(dof) <= x), Student's t.
paired_rms(a, b) -> dict
    Two schemes on the same seeds: the paired t-test of their squared errors (two-sided P) and
    a 95 % t interval of the mean squared-error difference.
chi2_quantile(p, k) -> float
    The χ²(k) quantile (bisection on ``chi2_cdf``), for intervals on a σ.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

__all__ = [
    "beta_inc",
    "chi2_cdf",
    "chi2_quantile",
    "f_cdf",
    "ncx2_cdf",
    "normal_abs_below",
    "p_rms_below",
    "p_std_below",
    "paired_rms",
    "t_cdf",
    "tail",
]

_EPS = 1e-15


def _gamma_p(a: float, x: float) -> float:
    """Regularised lower incomplete gamma P(a, x) (series below a + 1, continued fraction above)."""
    if x <= 0.0:
        return 0.0
    log_pre = a * math.log(x) - x - math.lgamma(a)
    if x < a + 1.0:
        term = total = 1.0 / a
        ap = a
        for _ in range(10000):
            ap += 1.0
            term *= x / ap
            total += term
            if abs(term) < abs(total) * _EPS:
                break
        return min(1.0, total * math.exp(log_pre))
    # Lentz's continued fraction for Q(a, x).
    tiny = 1e-300
    b = x + 1.0 - a
    c = 1.0 / tiny
    d = 1.0 / b
    h = d
    for i in range(1, 10000):
        an = -i * (i - a)
        b += 2.0
        d = an * d + b
        d = tiny if abs(d) < tiny else d
        c = b + an / c
        c = tiny if abs(c) < tiny else c
        d = 1.0 / d
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < _EPS:
            break
    return max(0.0, 1.0 - math.exp(log_pre) * h)


def chi2_cdf(x: float, k: float) -> float:
    """Return P(χ²(k) <= x).

    Parameters
    ----------
    x : float
        Value (dimensionless).
    k : float
        Degrees of freedom, > 0.

    Returns
    -------
    float
        The probability.
    """
    if k <= 0:
        raise ValueError(f"k: expected degrees of freedom > 0, got {k!r}")
    return _gamma_p(k / 2.0, x / 2.0)


def ncx2_cdf(x: float, k: float, lam: float) -> float:
    """Return P(χ'²(k, λ) <= x): sum over j of Poisson(j; λ/2) · P(χ²(k + 2j) <= x).

    Parameters
    ----------
    x : float
        Value.
    k : float
        Degrees of freedom.
    lam : float
        Noncentrality λ >= 0.

    Returns
    -------
    float
        The probability.
    """
    if lam < 0:
        raise ValueError(f"lam: expected a noncentrality >= 0, got {lam!r}")
    if lam == 0.0:
        return chi2_cdf(x, k)
    half = lam / 2.0
    total = 0.0
    # Sum outwards from the Poisson mode so large λ neither underflows nor stops early.
    mode = int(half)
    for direction in (1, -1):
        j = mode if direction == 1 else mode - 1
        while j >= 0:
            w = math.exp(-half + j * math.log(half) - math.lgamma(j + 1.0))
            total += w * chi2_cdf(x, k + 2.0 * j)
            if w < 1e-17 and abs(j - mode) > 10:
                break
            j += direction
    return min(1.0, total)


def p_std_below(value: float, sigma: float, n: int) -> float:
    """Return P(s <= value) for the sample std s (n - 1 dof) of n runs of spread σ, arcsec."""
    return chi2_cdf((n - 1) * (value / sigma) ** 2, n - 1)


def p_rms_below(value: float, mu: float, sigma: float, n: int) -> float:
    """Return P(RMS <= value) for the RMS about zero of n runs N(μ, σ²), arcsec."""
    return ncx2_cdf(n * (value / sigma) ** 2, n, n * (mu / sigma) ** 2)


def tail(p: float) -> float:
    """Return min(p, 1 - p): how far out a value lies on its own side of the distribution."""
    return min(p, 1.0 - p)


def normal_abs_below(value: float, sigma: float) -> float:
    """Return P(|e| <= value) for one run e ~ N(0, σ²)."""
    return math.erf(value / (sigma * math.sqrt(2.0)))


def _beta_cf(a: float, b: float, x: float) -> float:
    """Lentz's continued fraction of I_x(a, b) (converges fast for x < (a + 1)/(a + b + 2))."""
    tiny = 1e-300
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (tiny if abs(d) < tiny else d)
    h = d
    for m in range(1, 10000):
        m2 = 2 * m
        for num in (
            m * (b - m) * x / ((qam + m2) * (a + m2)),
            -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2)),
        ):
            d = 1.0 + num * d
            d = 1.0 / (tiny if abs(d) < tiny else d)
            c = 1.0 + num / c
            c = tiny if abs(c) < tiny else c
            h *= d * c
        if abs(d * c - 1.0) < _EPS:
            break
    return h


def beta_inc(a: float, b: float, x: float) -> float:
    """Return the regularised incomplete beta I_x(a, b) for a, b > 0 and 0 <= x <= 1."""
    if a <= 0 or b <= 0:
        raise ValueError(f"a, b: expected shape parameters > 0, got {a!r}, {b!r}")
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    log_front = (
        math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log1p(-x)
    )
    if x < (a + 1.0) / (a + b + 2.0):
        return math.exp(log_front) * _beta_cf(a, b, x) / a
    return 1.0 - math.exp(log_front) * _beta_cf(b, a, 1.0 - x) / b


def f_cdf(x: float, d1: float, d2: float) -> float:
    """Return P(F(d1, d2) <= x), F the ratio of two independent χ²/dof variables.

    A sample variance s1² (d1 dof) against another s2² (d2 dof) of the same σ:
    s1²/s2² ~ F(d1, d2), which allows for the uncertainty of both.
    """
    if x <= 0.0:
        return 0.0
    return beta_inc(d1 / 2.0, d2 / 2.0, d1 * x / (d1 * x + d2))


def t_cdf(x: float, dof: float) -> float:
    """Return P(T <= x) for Student's t with ``dof`` degrees of freedom."""
    if dof <= 0:
        raise ValueError(f"dof: expected degrees of freedom > 0, got {dof!r}")
    half = 0.5 * beta_inc(dof / 2.0, 0.5, dof / (dof + x * x))
    return 1.0 - half if x > 0 else half


def _t_quantile(p: float, dof: float) -> float:
    lo, hi = -1e3, 1e3
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if t_cdf(mid, dof) < p:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def chi2_quantile(p: float, k: float) -> float:
    """Return x with P(χ²(k) <= x) = p (bisection; 0 < p < 1)."""
    if not 0.0 < p < 1.0:
        raise ValueError(f"p: expected a probability in (0, 1), got {p!r}")
    lo, hi = 0.0, max(10.0, 10.0 * k)
    while chi2_cdf(hi, k) < p:
        hi *= 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if chi2_cdf(mid, k) < p:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def paired_rms(a: Iterable[float], b: Iterable[float], confidence: float = 0.95) -> dict[str, Any]:
    """Compare two RMS values of runs that share their seeds (common random numbers).

    The run-by-run difference of squared errors d_i = a_i² - b_i² carries what differs between
    the two designs, with the noise they share cancelled: its mean is RMS_a² - RMS_b², tested
    against zero with Student's t on n - 1 dof.

    Parameters
    ----------
    a, b : sequence of float
        Final errors of the same runs (same seeds, same order) under two designs, arcsec.
    confidence : float
        Two-sided confidence of the interval on RMS_a / RMS_b.

    Returns
    -------
    dict
        ``runs``, ``rms_a_arcsec``, ``rms_b_arcsec``, ``ratio`` (RMS_a / RMS_b), ``ratio_ci``
        (its interval: the delta method for the log of the ratio of paired mean squares,
        t quantile), ``t`` and
        ``p_two_sided`` (P(|T| >= |t|) of the paired test).
    """
    x, y = [float(v) for v in a], [float(v) for v in b]
    n = len(x)
    if n != len(y) or n < 2:
        raise ValueError(f"a, b: expected two equal-length samples of >= 2 runs, got {n}, {len(y)}")
    d = [p * p - q * q for p, q in zip(x, y, strict=True)]
    mean = sum(d) / n
    sd = math.sqrt(sum((v - mean) ** 2 for v in d) / (n - 1))
    ms_b = sum(q * q for q in y) / n
    se = sd / math.sqrt(n)
    t = mean / se if se > 0 else (0.0 if mean == 0 else math.copysign(math.inf, mean))
    p = 2.0 * (1.0 - t_cdf(abs(t), n - 1)) if math.isfinite(t) else 0.0
    q = _t_quantile(0.5 + confidence / 2.0, n - 1)
    # The ratio of mean squares R = <a²>/<b²> by the delta method on the paired residuals
    # r_i = a_i² - R b_i² (both means uncertain, their correlation kept), for log R.
    ms_a = sum(p_ * p_ for p_ in x) / n
    big_r = ms_a / ms_b
    r = [p_ * p_ - big_r * q_ * q_ for p_, q_ in zip(x, y, strict=True)]
    se_r = math.sqrt(sum(v * v for v in r) / (n - 1) / n) / ms_b
    # On the log scale, so the interval of a ratio stays positive with few runs.
    half = q * se_r / big_r if big_r > 0 else math.inf
    lo, hi = big_r * math.exp(-half), big_r * math.exp(half)
    return {
        "runs": n,
        "rms_a_arcsec": math.sqrt(ms_a),
        "rms_b_arcsec": math.sqrt(ms_b),
        "ratio": math.sqrt(big_r),
        "ratio_ci": [math.sqrt(lo), math.sqrt(hi)],
        "confidence": confidence,
        "t": t,
        "p_two_sided": p,
    }
