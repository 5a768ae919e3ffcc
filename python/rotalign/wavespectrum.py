"""A ship motion given by its spectrum, drawn as a sum of sinusoids the simulator takes.

A moored ship's pitch, roll, yaw, surge, sway or heave is a narrow-band random process: the
sea's wave spectrum filtered by the ship's response. A sea-state file may give a motion as its
own spectrum (the response, not the waves) by shape, significant amplitude and peak period;
this module turns that into sinusoids a sin(360 t / T + phase).

Shapes (ω in rad/s, ω_p = 2π/T_p the peak, σ² the motion's variance):

* Pierson–Moskowitz: S(ω) = 5 σ² ω_p⁴ ω⁻⁵ exp(−(5/4)(ω_p/ω)⁴). Its cumulative share of the
  variance below ω is exactly exp(−(5/4)(ω_p/ω)⁴) (the derivative of that is S/σ²), so the
  share below the peak is e^(−5/4) = 0.287 whatever σ and ω_p.
* JONSWAP: the Pierson–Moskowitz shape times γ^r, r = exp(−(ω − ω_p)²/(2 s² ω_p²)),
  s = 0.07 below the peak and 0.09 above, renormalised to σ²; γ = 1 is Pierson–Moskowitz,
  γ = 3.3 the mean North Sea peak, larger γ a narrower line (a roll near its natural period).

The *significant amplitude* is the marine single amplitude 2σ (the mean of the highest third of
the amplitudes of a narrow-band Gaussian process), so σ = A_s/2.

Drawing: ``components`` equal bins of ω over [ω_p/2, min(3.5 ω_p, 2π rad/s)] (below ω_p/2 the
shape holds e^(−20) of the variance, above 3.5 ω_p 0.8 %; no line is faster than 1 s, the sea
file's limit), one line per bin at a frequency drawn uniformly inside the bin (equal spacing
would repeat the record after 2π/Δω), amplitude √(2 S(ω_i) Δω), phase uniform; the amplitudes
are then scaled so that Σ a_i²/2 = σ² exactly (the band's cut share is not lost). Every draw
comes from ``seed``.

API
---
spectral_density(omega, shape, sigma, peak_period_s, gamma)
    S(ω) of a shape, variance σ² (units² s/rad).
draw_lines(shape, significant_amplitude, peak_period_s, gamma, components, seed)
    The sinusoids (amplitude, period s, phase deg).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["SHAPES", "draw_lines", "spectral_density"]

SHAPES: tuple[str, ...] = ("pierson-moskowitz", "jonswap")

# JONSWAP's peak widths below and above the peak (Hasselmann et al. 1973).
_WIDTH_BELOW = 0.07
_WIDTH_ABOVE = 0.09
# The drawn band, in units of the peak frequency; the upper end also stops at 1 s periods.
BAND_LOW = 0.5
BAND_HIGH = 3.5
FASTEST_RAD_S = 2.0 * math.pi
# Points of the quadrature that normalises the JONSWAP shape (the peak is 0.07 omega_p wide:
# 20,000 points over 7 omega_p put ~200 in it; the trapezoid's error is far below 1e-6).
_NORM_POINTS = 20_000


def _pierson_moskowitz(omega: NDArray[np.float64], sigma: float, wp: float) -> NDArray[np.float64]:
    w = np.maximum(omega, 1e-12 * wp)
    return 5.0 * sigma**2 * wp**4 * w**-5.0 * np.exp(-1.25 * (wp / w) ** 4)


def _peak_factor(omega: NDArray[np.float64], wp: float, gamma: float) -> NDArray[np.float64]:
    width = np.where(omega <= wp, _WIDTH_BELOW, _WIDTH_ABOVE)
    return gamma ** np.exp(-((omega - wp) ** 2) / (2.0 * width**2 * wp**2))


def spectral_density(
    omega: ArrayLike, shape: str, sigma: float, peak_period_s: float, gamma: float = 3.3
) -> NDArray[np.float64]:
    """Return a motion's one-sided spectral density S(ω).

    Parameters
    ----------
    omega : array_like
        Angular frequencies, rad/s (> 0).
    shape : str
        ``"pierson-moskowitz"`` or ``"jonswap"``.
    sigma : float
        The motion's RMS (its unit: deg or m).
    peak_period_s : float
        The peak period T_p, s.
    gamma : float
        JONSWAP's peak enhancement (>= 1; unused by Pierson–Moskowitz).

    Returns
    -------
    numpy.ndarray
        S(ω), unit² s/rad; its integral over (0, ∞) is σ².
    """
    if shape not in SHAPES:
        raise ValueError(f"unknown spectrum shape {shape!r} (expected one of {SHAPES})")
    w = np.asarray(omega, dtype=float)
    wp = 2.0 * math.pi / peak_period_s
    pm = _pierson_moskowitz(w, sigma, wp)
    if shape == "pierson-moskowitz" or gamma == 1.0:
        return pm
    grid = np.linspace(0.2 * wp, 7.0 * wp, _NORM_POINTS)
    # Below 0.2 omega_p PM holds e^-781 of the variance, above 7 omega_p 0.05 % where the peak
    # factor is 1: that tail is added in closed form, 1 - exp(-1.25/7^4).
    shaped = _pierson_moskowitz(grid, 1.0, wp) * _peak_factor(grid, wp, gamma)
    total = float(np.trapezoid(shaped, grid)) + (1.0 - math.exp(-1.25 / 7.0**4))
    return pm * _peak_factor(w, wp, gamma) / total


def draw_lines(
    shape: str,
    significant_amplitude: float,
    peak_period_s: float,
    gamma: float,
    components: int,
    seed: int,
) -> list[tuple[float, float, float]]:
    """Return sinusoids whose sum is a draw of the spectrum.

    Parameters
    ----------
    shape : str
        ``"pierson-moskowitz"`` or ``"jonswap"``.
    significant_amplitude : float
        The significant single amplitude A_s = 2σ (deg or m).
    peak_period_s : float
        The peak period T_p, s (> 1 s: some of the band must lie below 2π rad/s).
    gamma : float
        JONSWAP's peak enhancement (>= 1).
    components : int
        Number of sinusoids (>= 1).
    seed : int
        Seed of the frequencies within their bins and of the phases.

    Returns
    -------
    list of tuple
        ``(amplitude, period s, phase deg)`` per sinusoid, slowest first; Σ amplitude²/2 is
        (A_s/2)².
    """
    sigma = 0.5 * significant_amplitude
    wp = 2.0 * math.pi / peak_period_s
    low = BAND_LOW * wp
    high = min(BAND_HIGH * wp, FASTEST_RAD_S)
    if components < 1 or not high > low:
        raise ValueError("the band is empty: the peak period must exceed 1 s and components >= 1")
    rng = np.random.default_rng(seed)
    edges = np.linspace(low, high, components + 1)
    step = edges[1] - edges[0]
    omega = edges[:-1] + step * rng.uniform(size=components)
    phase_deg = rng.uniform(0.0, 360.0, size=components)
    if sigma == 0.0:
        return [(0.0, 2.0 * math.pi / w, float(p)) for w, p in zip(omega, phase_deg, strict=True)]
    amplitude = np.sqrt(2.0 * spectral_density(omega, shape, sigma, peak_period_s, gamma) * step)
    amplitude *= sigma / math.sqrt(0.5 * float(np.sum(amplitude**2)))
    return [
        (float(a), 2.0 * math.pi / float(w), float(p))
        for a, w, p in zip(amplitude, omega, phase_deg, strict=True)
    ]
