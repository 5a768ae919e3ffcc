"""The report's sampling distributions (rotalign.paper.stats) against independent closed forms.

Even degrees of freedom: P(χ²(2m) <= x) = 1 - exp(-x/2) Σ_{j<m} (x/2)^j / j!. Odd: the same
series in half-integer steps on top of erf (k = 1: erf(√(x/2))). Noncentral χ²: a seeded
simulation of the statistic it describes, with a binomial tolerance. None of these shares code
with the implementation (series/continued fraction of the incomplete gamma).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotalign.paper import stats


def chi2_even(x: float, k: int) -> float:
    m = k // 2
    return 1.0 - math.exp(-x / 2.0) * sum((x / 2.0) ** j / math.factorial(j) for j in range(m))


def chi2_odd(x: float, k: int) -> float:
    # P(χ²(k)) = erf(√(x/2)) - e^{-x/2} Σ_{j=1}^{(k-1)/2} (x/2)^{j-1/2} / Γ(j + 1/2).
    h = x / 2.0
    tail = sum(h ** (j - 0.5) / math.gamma(j + 0.5) for j in range(1, (k - 1) // 2 + 1))
    return math.erf(math.sqrt(h)) - math.exp(-h) * tail


@pytest.mark.parametrize("k", [2, 4, 10, 20])
@pytest.mark.parametrize("x", [0.3, 2.0, 9.0, 25.0, 60.0])
def test_chi2_even_dof(k: int, x: float) -> None:
    # Both are exact: only round-off (1e-12) separates them.
    assert stats.chi2_cdf(x, k) == pytest.approx(chi2_even(x, k), abs=1e-12)


@pytest.mark.parametrize("k", [1, 3, 9, 23])
@pytest.mark.parametrize("x", [0.3, 2.32, 6.37, 15.0, 60.0])
def test_chi2_odd_dof(k: int, x: float) -> None:
    assert stats.chi2_cdf(x, k) == pytest.approx(chi2_odd(x, k), abs=1e-12)


def test_the_issues_numbers() -> None:
    # docs/theory.md §7.2: a 10-run std of 45" with sigma 53.5" (P ~ 0.30), of 30" with
    # sigma 59.1" (P ~ 0.015), one run within 10" with sigma 29.6" (P ~ 0.26). Closed forms:
    # P(χ²₉ <= 9 (45/53.5)²) and erf(10 / (29.6 √2)).
    assert stats.p_std_below(45.0, 53.5, 10) == pytest.approx(chi2_odd(9 * (45 / 53.5) ** 2, 9))
    assert stats.p_std_below(45.0, 53.5, 10) == pytest.approx(0.30, abs=0.01)
    assert stats.p_std_below(30.0, 59.1, 10) == pytest.approx(0.015, abs=0.001)
    assert stats.normal_abs_below(10.0, 29.6) == pytest.approx(0.26, abs=0.01)
    assert stats.tail(0.97) == pytest.approx(0.03)


@pytest.mark.parametrize(("value", "mu", "sigma"), [(45.0, -2.3, 53.5), (120.0, -98.0, 53.5)])
def test_rms_reading_against_simulation(value: float, mu: float, sigma: float) -> None:
    # 200 000 seeded sets of 10 runs N(mu, sigma^2): the share with RMS <= value estimates the
    # probability with a binomial standard error sqrt(p (1 - p) / N) <= 0.0011; 5 of them
    # (and 1e-4 for round-off) bound a false failure far below 1e-5.
    n, sets = 10, 200_000
    rng = np.random.default_rng(20261215)
    e = rng.normal(mu, sigma, size=(sets, n))
    share = float(np.mean(np.sqrt(np.mean(e**2, axis=1)) <= value))
    p = stats.p_rms_below(value, mu, sigma, n)
    assert abs(p - share) < 5.0 * math.sqrt(max(share * (1 - share), 1e-6) / sets) + 1e-4
    # With mu = 0 the RMS reading is the central chi-square with n dof.
    assert stats.p_rms_below(value, 0.0, sigma, n) == pytest.approx(
        chi2_even(n * (value / sigma) ** 2, n), abs=1e-12
    )


def test_bad_arguments() -> None:
    with pytest.raises(ValueError, match="degrees of freedom"):
        stats.chi2_cdf(1.0, 0)
    with pytest.raises(ValueError, match="noncentrality"):
        stats.ncx2_cdf(1.0, 3, -1.0)


@pytest.mark.parametrize(("x", "d1", "d2"), [(5.47, 9, 9), (0.3, 9, 9), (2.0, 3, 20), (1.0, 23, 5)])
def test_f_cdf_against_scipy(x: float, d1: int, d2: int) -> None:
    # SciPy's F distribution (Cephes' incomplete beta, not this continued fraction) is the
    # reference; the issue's static case: P(F(9, 9) >= 5.47) = 0.009.
    from scipy import stats as sps

    assert stats.f_cdf(x, d1, d2) == pytest.approx(sps.f.cdf(x, d1, d2), abs=1e-12)
    assert 1.0 - stats.f_cdf(5.47, 9, 9) == pytest.approx(0.009, abs=0.0005)


@pytest.mark.parametrize(("x", "dof"), [(-2.5, 3), (0.7, 9), (2.262, 9), (4.0, 29)])
def test_t_cdf_and_chi2_quantile_against_scipy(x: float, dof: int) -> None:
    from scipy import stats as sps

    assert stats.t_cdf(x, dof) == pytest.approx(sps.t.cdf(x, dof), abs=1e-12)
    for p in (0.025, 0.5, 0.975):
        assert stats.chi2_quantile(p, dof) == pytest.approx(sps.chi2.ppf(p, dof), rel=1e-9)


def test_paired_rms_is_the_paired_t_test_and_its_interval_covers() -> None:
    # The P value is SciPy's paired t-test of the squared errors. The 95 % interval of the RMS
    # ratio covers the true ratio in about 95 % of seeded sets: 2000 sets of 30 pairs sharing
    # their noise (true ratio sqrt(1.5)); the binomial 99.9 % band of 2000 draws at 0.95 is
    # +-0.016, and the delta method's own error at n = 30 is a percent or two: 0.91-0.98.
    from scipy import stats as sps

    rng = np.random.default_rng(20261218)
    common = rng.normal(0.0, 50.0, 30)
    a = math.sqrt(1.5) * common + rng.normal(0.0, 10.0, 30)
    t = stats.paired_rms(a, common)
    assert t["p_two_sided"] == pytest.approx(sps.ttest_rel(a**2, common**2).pvalue, rel=1e-9)
    hits = 0
    true = math.sqrt((1.5 * 50.0**2 + 10.0**2) / 50.0**2)
    for _ in range(2000):
        b = rng.normal(0.0, 50.0, 30)
        x = math.sqrt(1.5) * b + rng.normal(0.0, 10.0, 30)
        lo, hi = stats.paired_rms(x, b)["ratio_ci"]
        hits += lo <= true <= hi
    assert 0.91 <= hits / 2000 <= 0.98, hits
