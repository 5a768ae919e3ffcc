"""Encoder corrections at the edge: sense, units, scale and latency of the theta column.

An encoder logged clockwise, in degrees, with a scale error or late by some milliseconds gives a
carrier heading wrong by up to degrees while the filter stays confident; the integrity checks
(``rotalign.integrity``) name the fault and these corrections undo it before alignment:
theta_used(t) = sign x scale x unit x theta_logged(t + latency).

API
---
EncoderCorrection
    ``sign`` (+1/-1), ``units`` (``rad``/``deg``), ``scale``, ``latency_s`` (s, or ``"auto"``).
correct_encoder(log, correction, config)
    Return the corrected log and what was applied (``encoder_latency_applied_s`` and, for
    ``auto``, the estimate's ``encoder_latency_applied_sigma_s``).

``auto`` estimates the latency by the integrity check's fit of the encoder against the z gyro
(``rotalign._core.encoder_fit``: increments of the z-gyro angle against the encoder angle, its
rate change and time) and re-samples theta at t + latency, linearly (extrapolated at the ends).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace
from typing import Any

import numpy as np

from rotalign import _core
from rotalign import units as u
from rotalign._errors import ConfigError
from rotalign.io import ImuLog

__all__ = ["EncoderCorrection", "correct_encoder"]

_UNITS = {"rad": 1.0, "deg": u.DEG}


@dataclass(frozen=True)
class EncoderCorrection:
    """How to read the encoder column.

    Attributes
    ----------
    sign : float
        +1 (counter-clockwise about up, rotalign's sense) or -1 (reversed).
    units : str
        ``rad`` or ``deg``.
    scale : float
        Factor on the angle (after the units), e.g. 0.999 for an encoder reading 0.1 % high.
    latency_s : float or str
        How late the encoder is against the gyros, s (theta is read at t + latency), or
        ``"auto"`` to estimate it from the log.
    """

    sign: float = 1.0
    units: str = "rad"
    scale: float = 1.0
    latency_s: float | str = 0.0

    def __post_init__(self) -> None:
        """Check every field, naming it."""
        if self.sign not in (1, -1):
            raise ConfigError(f"theta sign: expected 1 or -1, got {self.sign!r}")
        if self.units not in _UNITS:
            raise ConfigError(f"theta units: expected rad or deg, got {self.units!r}")
        if not (math.isfinite(self.scale) and self.scale > 0.0):
            raise ConfigError(f"theta scale: expected a finite number > 0, got {self.scale!r}")
        lat = self.latency_s
        if isinstance(lat, str):
            if lat != "auto":
                raise ConfigError(f"encoder latency: expected seconds or auto, got {lat!r}")
        elif not (math.isfinite(lat) and abs(lat) < 1.0):
            raise ConfigError(f"encoder latency: expected seconds within +-1 s, got {lat!r}")

    @property
    def is_identity(self) -> bool:
        """Whether the correction changes nothing."""
        return (self.sign, self.units, self.scale, self.latency_s) == (1.0, "rad", 1.0, 0.0)


def _resample(t: np.ndarray, theta: np.ndarray, shift: float) -> np.ndarray:
    """Theta at t + shift: linear interpolation, linear extrapolation past either end."""
    tq = t + shift
    out = np.interp(tq, t, theta)
    lo, hi = tq < t[0], tq > t[-1]
    if lo.any():
        out[lo] = theta[0] + (tq[lo] - t[0]) * (theta[1] - theta[0]) / (t[1] - t[0])
    if hi.any():
        out[hi] = theta[-1] + (tq[hi] - t[-1]) * (theta[-1] - theta[-2]) / (t[-1] - t[-2])
    return out


def correct_encoder(
    log: ImuLog, correction: EncoderCorrection, config: dict[str, Any]
) -> tuple[ImuLog, dict[str, float]]:
    """Return ``log`` with its encoder column corrected, and what was applied.

    Parameters
    ----------
    log : ImuLog
        The samples (theta as logged).
    correction : EncoderCorrection
        Sense, units, scale and latency.
    config : dict
        The binding's alignment configuration (its priors set the latency estimate's sigma).

    Returns
    -------
    tuple of (ImuLog, dict of str to float)
        The corrected log and ``{"encoder_latency_applied_s": ..., ...}`` (empty when nothing
        was applied).
    """
    if log.theta is None or correction.is_identity:
        if log.theta is None and not correction.is_identity:
            raise ConfigError(
                f"{log.source or 'log'}: theta: the encoder options need the encoder column "
                "theta (the log has none)"
            )
        return log, {}
    factor = correction.sign * correction.scale * _UNITS[correction.units]
    theta = np.asarray(log.theta) * factor
    info: dict[str, float] = {}
    latency = correction.latency_s
    if latency == "auto":
        t_start = float(log.t[0] - (log.t[1] - log.t[0]))
        fit = _core.encoder_fit(log.t, log.dtheta, theta, t_start, config)
        if fit is None or not math.isfinite(fit["latency_sigma"]):
            raise ConfigError(
                f"{log.source or 'log'}: encoder latency auto: the log cannot tell a latency "
                "(the turning rate never changes); give --encoder-latency-s in seconds"
            )
        latency = float(fit["latency"])
        info["encoder_latency_applied_sigma_s"] = float(fit["latency_sigma"])
    shift = float(latency)
    if shift != 0.0:
        theta = _resample(log.t, np.unwrap(theta), shift)
    info["encoder_latency_applied_s"] = shift
    meta = {**log.meta, "encoder_correction": {**asdict(correction), "latency_s": shift}}
    return replace(log, theta=theta, meta=meta), info
