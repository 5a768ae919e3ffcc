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
"""

from __future__ import annotations

import math

__all__ = ["chi2_cdf", "ncx2_cdf", "normal_abs_below", "p_rms_below", "p_std_below", "tail"]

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
