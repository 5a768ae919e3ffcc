"""Noise identification from a still log: overlapping Allan deviation and a fit of the noise terms.

The overlapping Allan deviation runs in the core (``_core.allan_deviation``, O(n) per tau);
this module adds its confidence (equivalent degrees of freedom), pools still segments, and
fits the standard noise terms to it. Everything here is SI: rates in rad/s or m/s^2, angles
in rad, velocities in m/s (``rotalign.allan_report`` converts to datasheet units).

Model
-----
sigma^2(tau) = c_q tau^-2 + c_w tau^-1 + c_b + c_k tau, each c >= 0:

=============== ======== ======================================= ==========================
term            slope    coefficient -> parameter                noise type (for the edf)
=============== ======== ======================================= ==========================
quantization    tau^-2   step q = 2 sqrt(c_q)      (sigma = q/2tau) white phase (angle)
white           tau^-1   density N = sqrt(c_w)     (ARW, VRW)      white rate
flat            tau^0    bias instability B = sqrt(c_b) / 0.664    flicker rate
random_walk     tau^+1   K = sqrt(3 c_k)           (RRW)           random-walk rate
=============== ======== ======================================= ==========================

The fit is weighted least squares on sigma^2 with Var(sigma^2) = 2 sigma^4 / edf, sigma^2
taken from the model itself and edf from the noise type that dominates the model at that tau
(iterated a few times; the standard edf approximations of the overlapping estimator, Howe,
Allan and Barnes, as tabulated in NIST SP 1065). The non-negative solution is found
exactly by trying every subset of terms (2^4). One-sigma errors of the coefficients come from
the fit's covariance (A^T W A)^-1, each variance raised to at least what the single most
informative point gives (neighbouring overlapping estimates are correlated, which the
covariance ignores), multiplied by chi2/dof when that exceeds 1 (the model misses the curve),
and mapped to the parameters by the delta method.

API
---
AdevCurve, adev(increments, dt_s)
    The overlapping Allan deviation of one axis with its count of second differences and edf.
pooled_adev(segments, dt_s)
    The same over several still segments of one axis (sums of second differences pooled).
NoiseFit, fit_noise(curve)
    The fitted noise terms with 1-sigma and 95 % intervals.
chi2_interval(sigma, edf, confidence)
    The chi-square interval of an Allan deviation estimate.
turn_reason(log, source), still_segments(log)
    Whether a log turns, and the index ranges of its still stretches.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from statistics import NormalDist

import numpy as np
from numpy.typing import NDArray

from rotalign import _core
from rotalign import units as u
from rotalign._errors import LogError
from rotalign.io import ImuLog

__all__ = [
    "BIAS_INSTABILITY_FACTOR",
    "TERMS",
    "AdevCurve",
    "NoiseFit",
    "adev",
    "chi2_interval",
    "fit_noise",
    "pooled_adev",
    "still_segments",
    "turn_reason",
]

# The flicker-rate floor of the Allan deviation is sqrt(2 ln 2 / pi) = 0.664 x B.
BIAS_INSTABILITY_FACTOR = math.sqrt(2.0 * math.log(2.0) / math.pi)

# (name, slope p of sigma^2 ~ tau^p, parameter = scale * sqrt(c)).
TERMS: tuple[tuple[str, int, float], ...] = (
    ("quantization", -2, 2.0),
    ("white", -1, 1.0),
    ("flat", 0, 1.0 / BIAS_INSTABILITY_FACTOR),
    ("random_walk", 1, math.sqrt(3.0)),
)

# Clusters per decade of tau: about three keeps neighbouring estimates only mildly correlated,
# so the fit's covariance (which treats them as independent) stays close to honest.
PER_DECADE = 3
# Longest cluster: a quarter of the samples (tau <= T/4), where the edf is still >= about 2.
MAX_FRACTION = 0.25
# A log turns when a 1 s mean z-rate exceeds this many Earth rates, or the encoder moves.
TURN_RATE_EARTH_RATES = 20.0
TURN_THETA_RAD = 0.1 * u.DEG


def _edf_white_pm(n: NDArray[np.float64], m: NDArray[np.float64]) -> NDArray[np.float64]:
    return (n + 1.0) * (n - 2.0 * m) / (2.0 * (n - m))


def _edf_white_fm(n: NDArray[np.float64], m: NDArray[np.float64]) -> NDArray[np.float64]:
    return (3.0 * (n - 1.0) / (2.0 * m) - 2.0 * (n - 2.0) / n) * 4.0 * m * m / (4.0 * m * m + 5.0)


def _edf_flicker_fm(n: NDArray[np.float64], m: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.where(
        m <= 1.0, 2.0 * (n - 2.0) / (2.3 * n - 4.9), 5.0 * n * n / (4.0 * m * (n + 3.0 * m))
    )


def _edf_rw_fm(n: NDArray[np.float64], m: NDArray[np.float64]) -> NDArray[np.float64]:
    return (n - 2.0) / m * ((n - 1.0) ** 2 - 3.0 * m * (n - 1.0) + 4.0 * m * m) / (n - 3.0) ** 2


# In the order of TERMS: angle white noise is white phase; rate white, flicker, random walk.
_EDF = (_edf_white_pm, _edf_white_fm, _edf_flicker_fm, _edf_rw_fm)


def edf_table(samples: int, m: NDArray[np.float64]) -> NDArray[np.float64]:
    """Equivalent degrees of freedom of the overlapping Allan variance for each noise type.

    Parameters
    ----------
    samples : int
        Number of increments n of the stretch (n + 1 angle points).
    m : numpy.ndarray
        (k,) cluster sizes.

    Returns
    -------
    numpy.ndarray
        (k, 4) edf for the noise types of ``TERMS`` (floored at 1).
    """
    n = float(samples + 1)
    mm = np.asarray(m, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        cols = [np.nan_to_num(f(np.full_like(mm, n), mm), nan=1.0) for f in _EDF]
    return np.maximum(np.stack(cols, axis=1), 1.0)


@dataclass(frozen=True, eq=False)
class AdevCurve:
    """An overlapping Allan deviation with its confidence.

    Attributes
    ----------
    tau_s : numpy.ndarray
        (k,) cluster times, s.
    sigma : numpy.ndarray
        (k,) Allan deviation, rate units (rad/s or m/s^2).
    count : numpy.ndarray
        (k,) number of second differences averaged.
    edf : numpy.ndarray
        (k, 4) equivalent degrees of freedom under each noise type of ``TERMS`` (summed over
        segments when pooled).
    """

    tau_s: NDArray[np.float64]
    sigma: NDArray[np.float64]
    count: NDArray[np.int64]
    edf: NDArray[np.float64]


def _clusters(n: int) -> list[int]:
    top = max(1, int(n * MAX_FRACTION))
    return [m for m in _core.log_spaced_clusters(n, PER_DECADE) if m <= top]


def adev(increments: NDArray[np.float64], dt_s: float) -> AdevCurve:
    """Overlapping Allan deviation of one axis, tau from dt to a quarter of the log.

    Parameters
    ----------
    increments : numpy.ndarray
        (n,) increments over each sample (rad or m/s).
    dt_s : float
        Sample interval, s.

    Returns
    -------
    AdevCurve
        The curve in increment units per second.
    """
    return pooled_adev([increments], dt_s)


def pooled_adev(segments: Sequence[NDArray[np.float64]], dt_s: float) -> AdevCurve:
    """Overlapping Allan deviation pooled over still segments of one axis.

    Each segment gives the sum of its squared second differences at every cluster size it
    can hold (2m <= its length); the sums and counts add, so the pooled value is the
    overlapping estimator over every window of 2 tau that lies wholly inside a segment.
    The edf of independent segments add.

    Parameters
    ----------
    segments : sequence of numpy.ndarray
        Increments of each segment (rad or m/s).
    dt_s : float
        Sample interval, s.

    Returns
    -------
    AdevCurve
        The pooled curve; cluster sizes from the longest segment.
    """
    longest = max(len(s) for s in segments)
    ms = _clusters(longest)
    if not ms:
        raise LogError(f"expected at least 4 samples for an Allan deviation, got {longest}")
    index = {m: i for i, m in enumerate(ms)}
    sq = np.zeros(len(ms))
    count = np.zeros(len(ms), dtype=np.int64)
    edf = np.zeros((len(ms), len(TERMS)))
    for seg in segments:
        x = np.ascontiguousarray(seg, dtype=float)
        tau, sigma, cnt = _core.allan_deviation(x, dt_s, [m for m in ms if 2 * m <= len(x)])
        if len(tau) == 0:
            continue
        m_seg = np.rint(tau / dt_s).astype(int)
        rows = [index[int(m)] for m in m_seg]
        sq[rows] += sigma**2 * cnt
        count[rows] += cnt.astype(np.int64)
        edf[rows] += edf_table(len(x), m_seg.astype(float))
    tau_all = np.asarray(ms, dtype=float) * dt_s
    return AdevCurve(tau_s=tau_all, sigma=np.sqrt(sq / np.maximum(count, 1)), count=count, edf=edf)


def chi2_interval(
    sigma: NDArray[np.float64], edf: NDArray[np.float64], confidence: float = 0.683
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Two-sided chi-square interval of Allan deviation estimates.

    edf sigma_hat^2 / sigma^2 is chi-square with edf degrees of freedom; the quantiles use the
    Wilson-Hilferty cube (within about 1 % of the quantile for edf >= 2, a little wider
    below).

    Parameters
    ----------
    sigma : numpy.ndarray
        Estimates (any unit).
    edf : numpy.ndarray
        Their equivalent degrees of freedom.
    confidence : float
        Two-sided confidence, e.g. 0.683.

    Returns
    -------
    tuple of numpy.ndarray
        (low, high) bounds of sigma, same unit.
    """
    z = NormalDist().inv_cdf(0.5 + confidence / 2.0)
    nu = np.maximum(np.asarray(edf, dtype=float), 1e-9)
    a = 2.0 / (9.0 * nu)

    def q(zz: float) -> NDArray[np.float64]:
        return nu * np.maximum(1.0 - a + zz * np.sqrt(a), 1e-6) ** 3

    return sigma * np.sqrt(nu / q(z)), sigma * np.sqrt(nu / q(-z))


@dataclass(frozen=True, eq=False)
class NoiseFit:
    """Fitted noise terms of one axis (SI).

    Attributes
    ----------
    quantization, white, flat, random_walk : float
        The parameters: step q (rad or m/s), density N (rad/sqrt(s) or m/s/sqrt(s)), bias
        instability B (rad/s or m/s^2), rate random walk K (rad/s/sqrt(s) or m/s^2/sqrt(s)).
    sigma : dict of str to float
        Their 1-sigma (delta method on the fit's covariance, scaled by chi2/dof when above 1;
        for a term fitted at zero, the
        1-sigma of its coefficient mapped at one sigma: an upper scale, not a symmetric error).
    coefficients : tuple of float
        The fitted c_k of sigma^2 = sum c_k tau^p_k, in the order of ``TERMS``.
    covariance : numpy.ndarray
        (4, 4) covariance of the coefficients (zero rows for terms fitted at zero).
    dominant : tuple of str
        The term that dominates the model at each fitted tau.
    tau_fit_s : numpy.ndarray
        The tau of the points fitted, s.
    chi2 : float
        Weighted residual sum of squares; ``dof`` its degrees of freedom (points - terms).
    dof : int
        Degrees of freedom of the residual.
    """

    quantization: float
    white: float
    flat: float
    random_walk: float
    sigma: dict[str, float]
    coefficients: tuple[float, float, float, float]
    covariance: NDArray[np.float64]
    dominant: tuple[str, ...]
    tau_fit_s: NDArray[np.float64]
    chi2: float
    dof: int

    def value(self, name: str) -> float:
        """Return the parameter ``name`` (one of ``TERMS``)."""
        return float(getattr(self, name))

    def interval(self, name: str, confidence: float = 0.95) -> tuple[float, float]:
        """Two-sided interval of a parameter from its coefficient's normal interval.

        The coefficient's interval c +- z s (clipped at 0) is mapped through sqrt, so the
        interval of the parameter is not symmetric.
        """
        k = [t[0] for t in TERMS].index(name)
        z = NormalDist().inv_cdf(0.5 + confidence / 2.0)
        c = self.coefficients[k]
        s = math.sqrt(max(float(self.covariance[k, k]), 0.0))
        scale = TERMS[k][2]
        return scale * math.sqrt(max(c - z * s, 0.0)), scale * math.sqrt(c + z * s)

    def model(self, tau_s: NDArray[np.float64]) -> NDArray[np.float64]:
        """Return the fitted Allan deviation at ``tau_s``."""
        return np.sqrt(self.terms(tau_s).sum(axis=1))

    def terms(self, tau_s: NDArray[np.float64]) -> NDArray[np.float64]:
        """Return each term's Allan variance at ``tau_s``, shape (k, 4)."""
        tau = np.asarray(tau_s, dtype=float)[:, None]
        p = np.array([t[1] for t in TERMS], dtype=float)[None, :]
        return np.asarray(self.coefficients)[None, :] * tau**p


def _nnls_subsets(
    a: NDArray[np.float64], b: NDArray[np.float64]
) -> tuple[NDArray[np.float64], tuple[int, ...]]:
    """Least squares ||a x - b|| with x >= 0, exactly, by trying every support (few columns)."""
    k = a.shape[1]
    best: tuple[float, NDArray[np.float64], tuple[int, ...]] = (
        float(b @ b),
        np.zeros(k),
        (),
    )
    for r in range(1, k + 1):
        for cols in itertools.combinations(range(k), r):
            sub = a[:, cols]
            x, *_ = np.linalg.lstsq(sub, b, rcond=None)
            if np.any(x <= 0.0):
                continue
            res = sub @ x - b
            cost = float(res @ res)
            if cost < best[0]:
                full = np.zeros(k)
                full[list(cols)] = x
                best = (cost, full, cols)
    return best[1], best[2]


def fit_noise(
    curve: AdevCurve,
    tau_range_s: tuple[float, float] = (0.0, math.inf),
    iterations: int = 6,
) -> NoiseFit:
    """Fit the four noise terms to an Allan deviation curve (weighted, non-negative).

    Parameters
    ----------
    curve : AdevCurve
        The measured curve (points with no second difference are ignored).
    tau_range_s : tuple of float
        Fit only the points with tau in [low, high], s (e.g. above a vibration hump).
    iterations : int
        Reweighting passes (weights from the previous model and its dominant noise type).

    Returns
    -------
    NoiseFit
        The terms with 1-sigma and covariance.
    """
    ok = (
        (curve.count > 0)
        & (curve.sigma > 0.0)
        # tau = m dt carries the rounding of dt (0.99999999 s for m = 100): a relative slack.
        & (curve.tau_s >= tau_range_s[0] * (1.0 - 1e-9))
        & (curve.tau_s <= tau_range_s[1] * (1.0 + 1e-9))
    )
    tau = curve.tau_s[ok]
    s2 = curve.sigma[ok] ** 2
    edf_all = curve.edf[ok]
    if len(tau) < len(TERMS) + 1:
        raise LogError(
            f"expected at least {len(TERMS) + 1} Allan points to fit, got {len(tau)} "
            "(the log or its still segments are too short, or the fit's tau range too narrow)"
        )
    p = np.array([t[1] for t in TERMS], dtype=float)
    a = tau[:, None] ** p[None, :]
    # Columns scaled to unit norm: tau^-2 and tau^+1 differ by ~10^15 over the range.
    col = np.linalg.norm(a, axis=0)
    a_n = a / col
    var_model = s2.copy()
    edf = edf_all[:, 1]
    coef = np.zeros(len(TERMS))
    support: tuple[int, ...] = ()
    for _ in range(iterations):
        w = edf / (2.0 * var_model**2)
        sw = np.sqrt(w)
        x, support = _nnls_subsets(a_n * sw[:, None], s2 * sw)
        coef = x / col
        contrib = a * coef[None, :]
        var_model = np.maximum(contrib.sum(axis=1), 1e-300)
        dom = np.argmax(contrib, axis=1)
        edf = edf_all[np.arange(len(tau)), dom]
    w = edf / (2.0 * var_model**2)
    contrib = a * coef[None, :]
    dom = np.argmax(contrib, axis=1)
    resid = (s2 - var_model) * np.sqrt(w)
    cov = np.zeros((len(TERMS), len(TERMS)))
    # Active terms: their covariance; terms at zero: each one's variance when added alone,
    # a scale of how large it could be without the data noticing.
    if support:
        idx = list(support)
        aw = a[:, idx] * np.sqrt(w)[:, None]
        cov_s = np.linalg.pinv(aw.T @ aw)
        cov[np.ix_(idx, idx)] = cov_s
    for k in range(len(TERMS)):
        if k in support:
            continue
        idx = [*support, k]
        aw = a[:, idx] * np.sqrt(w)[:, None]
        cov[k, k] = float(np.linalg.pinv(aw.T @ aw)[-1, -1])
    # Overlapping estimates at neighbouring tau share data, so the covariance (independent
    # points) can claim more than the curve holds; a term is never reported more precise
    # than the single most informative point makes it: Var c_k >= min_i 2 m_i^2 / (edf_i
    # tau_i^(2 p_k)), the variance of c_k read off point i alone with the others known.
    single = 2.0 * var_model[:, None] ** 2 / (edf[:, None] * a**2)
    cov[np.diag_indices(len(TERMS))] = np.maximum(np.diag(cov), single.min(axis=0))
    chi2 = float(resid @ resid)
    dof = max(len(tau) - len(support), 0)
    # A model that misses the curve (chi2/dof > 1: vibration, a sinusoid, a hump) leaves
    # residuals the weights do not explain: scale the covariance by that ratio (Birge).
    if dof > 0 and chi2 > dof:
        cov *= chi2 / dof
    sigma: dict[str, float] = {}
    values: dict[str, float] = {}
    for k, (name, _, scale) in enumerate(TERMS):
        c = max(float(coef[k]), 0.0)
        sd = math.sqrt(max(cov[k, k], 0.0))
        values[name] = scale * math.sqrt(c)
        # d(scale sqrt c) = scale sd / (2 sqrt c); at c = 0 the one-sigma upper scale.
        sigma[name] = scale * sd / (2.0 * math.sqrt(c)) if c > 0.0 else scale * math.sqrt(sd)
    names = [t[0] for t in TERMS]
    return NoiseFit(
        quantization=values["quantization"],
        white=values["white"],
        flat=values["flat"],
        random_walk=values["random_walk"],
        sigma=sigma,
        coefficients=(float(coef[0]), float(coef[1]), float(coef[2]), float(coef[3])),
        covariance=cov,
        dominant=tuple(names[int(d)] for d in dom),
        tau_fit_s=tau,
        chi2=chi2,
        dof=dof,
    )


def _window_stats(
    x: NDArray[np.float64], w: int
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Per window of w samples: mean (k, 3) and RMS over axes of the sample std (k,)."""
    k = len(x) // w
    blocks = x[: k * w].reshape(k, w, 3)
    return blocks.mean(axis=1), np.sqrt((blocks.std(axis=1) ** 2).mean(axis=1))


def _dt(log: ImuLog) -> float:
    if len(log) < 2:
        raise LogError(f"{log.source or 'log'}: expected at least 2 samples")
    return float(np.median(np.diff(log.t)))


def turn_reason(log: ImuLog) -> str | None:
    """Why a log is not still, or None: the encoder moves, or the z-gyro turns.

    Parameters
    ----------
    log : ImuLog
        The log.

    Returns
    -------
    str or None
        A short reason (with the time it happens) for a log that turns.
    """
    if log.theta is not None:
        span = float(np.ptp(log.theta)) if len(log.theta) else 0.0
        if span > TURN_THETA_RAD:
            return f"its encoder angle theta moves by {span / u.DEG:.3g} deg"
    dt = _dt(log)
    w = max(1, round(1.0 / dt))
    mean, _ = _window_stats(log.dtheta / dt, w)
    if len(mean) == 0:
        return None
    rate = np.abs(mean[:, 2])
    k = int(np.argmax(rate))
    limit = TURN_RATE_EARTH_RATES * u.OMEGA_IE
    if rate[k] > limit:
        return (
            f"its z-gyro turns at {rate[k] / u.DEG_PER_S:.3g} deg/s near t = "
            f"{float(log.t[min(k * w, len(log) - 1)]):.6g} s (still: below "
            f"{limit / u.DEG_PER_S:.2g} deg/s, {TURN_RATE_EARTH_RATES:g} Earth rates)"
        )
    return None


def still_segments(
    log: ImuLog, *, window_s: float = 1.0, min_s: float = 60.0, factor: float = 3.0
) -> list[tuple[int, int]]:
    """Index ranges [start, stop) of the still stretches of a log.

    A window of ``window_s`` is still when its mean z-rate is below the turn limit and the
    sample spread of both the gyro and the accelerometer rates is at most ``factor`` times
    its median over the log (a disturbance or a move raises it). Runs of still windows lose
    one window at each end (a move may start inside it) and are kept when at least ``min_s``
    long.

    Parameters
    ----------
    log : ImuLog
        The log.
    window_s : float
        Detector window, s.
    min_s : float
        Shortest segment kept, s.
    factor : float
        Spread limit relative to the median window.

    Returns
    -------
    list of (int, int)
        Sample index ranges, in time order.
    """
    dt = _dt(log)
    w = max(2, round(window_s / dt))
    gm, gs = _window_stats(log.dtheta / dt, w)
    _, fs = _window_stats(log.dv / dt, w)
    if len(gm) == 0:
        return []
    still = (
        (np.abs(gm[:, 2]) <= TURN_RATE_EARTH_RATES * u.OMEGA_IE)
        & (gs <= factor * np.median(gs))
        & (fs <= factor * np.median(fs))
    )
    out: list[tuple[int, int]] = []
    k = 0
    while k < len(still):
        if not still[k]:
            k += 1
            continue
        j = k
        while j < len(still) and still[j]:
            j += 1
        a, b = k + (1 if k > 0 else 0), j - (1 if j < len(still) else 0)
        if (b - a) * w * dt >= min_s:
            out.append((a * w, b * w))
        k = j
    return out
