"""A ship motion given by its spectrum (issue #15, Build 1): the shapes and their drawing.

Expected values are the shapes' closed forms: the Pierson-Moskowitz variance below a frequency
is exp(-(5/4)(omega_p/omega)^4) of the whole (its derivative is the density), its peak is at
omega_p, JONSWAP with gamma = 1 is Pierson-Moskowitz and integrates to sigma^2 for any gamma.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotalign.wavespectrum import BAND_HIGH, BAND_LOW, draw_lines, spectral_density


def _pm_share_below(ratio: float) -> float:
    """Closed form: Pierson-Moskowitz variance share below omega = ratio * omega_p."""
    return math.exp(-1.25 / ratio**4)


@pytest.mark.parametrize("shape", ["pierson-moskowitz", "jonswap"])
@pytest.mark.parametrize("gamma", [1.0, 3.3, 7.0])
def test_density_integrates_to_the_variance_and_peaks_at_the_peak(shape: str, gamma: float) -> None:
    sigma, tp = 1.7, 9.0
    wp = 2.0 * math.pi / tp
    # A grid other than the normaliser's (0.05..40 omega_p, 400k points): the tail above
    # 40 omega_p is 1 - exp(-1.25/40^4) = 5e-7 of the variance, the trapezoid's error less.
    w = np.linspace(0.05 * wp, 40.0 * wp, 400_000)
    s = spectral_density(w, shape, sigma, tp, gamma)
    assert float(np.trapezoid(s, w)) == pytest.approx(sigma**2, rel=2e-6)
    # Both factors peak at omega_p: the grid's maximum within one grid step of it.
    assert abs(w[int(np.argmax(s))] - wp) <= w[1] - w[0]


def test_jonswap_with_gamma_one_is_pierson_moskowitz() -> None:
    w = np.linspace(0.1, 5.0, 1000)
    pm = spectral_density(w, "pierson-moskowitz", 2.0, 8.0)
    assert np.allclose(spectral_density(w, "jonswap", 2.0, 8.0, gamma=1.0), pm, rtol=1e-12)


def test_jonswap_narrows_the_line_around_the_peak() -> None:
    # gamma concentrates variance near omega_p: the share within +-10 % of the peak grows
    # with gamma (PM: exp(-1.25/1.1^4) - exp(-1.25/0.9^4) = 0.271 in closed form).
    tp = 10.0
    wp = 2.0 * math.pi / tp
    w = np.linspace(0.9 * wp, 1.1 * wp, 20_001)
    shares = [
        float(np.trapezoid(spectral_density(w, "jonswap", 1.0, tp, g), w)) for g in (1, 3.3, 7)
    ]
    assert shares[0] == pytest.approx(_pm_share_below(1.1) - _pm_share_below(0.9), rel=1e-6)
    assert shares[0] < shares[1] < shares[2]


def test_drawn_lines_carry_the_variance_and_the_shape() -> None:
    significant, tp, n = 3.0, 7.0, 400
    lines = draw_lines("pierson-moskowitz", significant, tp, 1.0, n, seed=5)
    assert len(lines) == n
    amp = np.array([a for a, _, _ in lines])
    period = np.array([t for _, t, _ in lines])
    # The significant amplitude is 2 sigma: sum a^2/2 = (A_s/2)^2 (scaled to it exactly).
    assert float(np.sum(amp**2) / 2.0) == pytest.approx((significant / 2.0) ** 2, rel=1e-12)
    wp = 2.0 * math.pi / tp
    omega = 2.0 * math.pi / period
    assert omega.min() >= BAND_LOW * wp and omega.max() <= BAND_HIGH * wp
    # The share below the peak: the closed form within the drawn band, renormalised to it
    # (F(1) - F(0.5)) / (F(3.5) - F(0.5)) = 0.2889. One line holds at most
    # S(omega_p) d_omega / sigma^2 = 5 e^-1.25 (3/400) = 1.07 % and may fall either side of
    # omega_p; the random-node quadrature error of the rest is far smaller: 1.2 % allowed.
    band = _pm_share_below(BAND_HIGH) - _pm_share_below(BAND_LOW)
    expected = (_pm_share_below(1.0) - _pm_share_below(BAND_LOW)) / band
    below = float(np.sum(amp[omega < wp] ** 2) / np.sum(amp**2))
    assert below == pytest.approx(expected, abs=0.012)


def test_draws_are_seeded_and_never_faster_than_one_second() -> None:
    a = draw_lines("jonswap", 2.0, 2.5, 3.3, 40, seed=1)
    assert a == draw_lines("jonswap", 2.0, 2.5, 3.3, 40, seed=1)
    b = draw_lines("jonswap", 2.0, 2.5, 3.3, 40, seed=2)
    assert [p for _, _, p in a] != [p for _, _, p in b]
    # A 2.5 s peak: 3.5 omega_p would be 0.71 s; the band stops at 1 s, the files' limit.
    assert min(t for _, t, _ in a) >= 1.0
