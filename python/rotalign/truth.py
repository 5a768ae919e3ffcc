"""The error of an alignment against the truth a simulated log carries in its metadata.

``rotalign simulate`` records the carrier attitude (``meta["carrier"]``) and the site. The
carrier stands still, so its attitude is the truth at every time; the IMU's is
C_p^n = C_b^n Rz(theta) at the encoder angle of the last sample (the simulated encoder is
exact). The error is estimate minus truth per Euler angle (heading wrapped to +-180 deg), in
arcsec, beside the filter's 1-sigma and their ratio.

API
---
simulation_truth(meta)
    The carrier's true heading, pitch, roll (deg) from a log's metadata, or None.
imu_attitude_deg(carrier_deg, theta_rad)
    The IMU's heading, pitch, roll for a carrier attitude and an encoder angle.
truth_errors(result, meta, theta_end_rad)
    The ``truth`` object of the result JSON, or None when the log carries no truth.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from rotalign.align import AlignResult, AttitudeResult

__all__ = ["imu_attitude_deg", "simulation_truth", "truth_errors"]

_ARCSEC_PER_DEG = 3600.0


def simulation_truth(meta: dict[str, Any] | None) -> tuple[float, float, float] | None:
    """Return the carrier's true (heading, pitch, roll) in deg from simulation metadata.

    Parameters
    ----------
    meta : dict or None
        A log's metadata.

    Returns
    -------
    tuple of float or None
        The truth, or None when the log does not come from ``rotalign simulate``.
    """
    if not meta or not isinstance(meta.get("carrier"), dict) or "scheme" not in meta:
        return None
    c = meta["carrier"]
    try:
        att = (float(c["heading_deg"]), float(c["pitch_deg"]), float(c["roll_deg"]))
    except (KeyError, TypeError, ValueError):
        return None
    return att if all(math.isfinite(x) for x in att) else None


def _rz(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rx(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _ry(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def imu_attitude_deg(
    carrier_deg: tuple[float, float, float], theta_rad: float
) -> tuple[float, float, float]:
    """Return the IMU's (heading, pitch, roll), deg, on a carrier at an encoder angle.

    C_b^n = Rz(yaw) Rx(pitch) Ry(roll) with yaw = -heading (PSINS Euler), C_p^b = Rz(theta),
    C_p^n = C_b^n C_p^b; Euler angles back as PSINS m2att.

    Parameters
    ----------
    carrier_deg : tuple of float
        Carrier heading (clockwise from north), pitch, roll, deg.
    theta_rad : float
        Encoder angle, rad, counter-clockwise about up.

    Returns
    -------
    tuple of float
        IMU heading in [0, 360), pitch, roll, deg.
    """
    h, p, r = (math.radians(x) for x in carrier_deg)
    c = _rz(-h) @ _rx(p) @ _ry(r) @ _rz(theta_rad)
    pitch = math.asin(max(-1.0, min(1.0, c[2, 1])))
    roll = math.atan2(-c[2, 0], c[2, 2])
    yaw = math.atan2(-c[0, 1], c[1, 1])
    # + 0.0 turns a -0.0 from atan2 into 0.0 (a sign that only tells how it was rounded).
    return (math.degrees(-yaw) % 360.0, math.degrees(pitch) + 0.0, math.degrees(roll) + 0.0)


def _errors(est: AttitudeResult, truth: tuple[float, float, float]) -> dict[str, Any]:
    dh = (est.heading_deg - truth[0] + 180.0) % 360.0 - 180.0
    err = (dh, est.pitch_deg - truth[1], est.roll_deg - truth[2])
    sig = (est.heading_sigma_arcsec, est.pitch_sigma_arcsec, est.roll_sigma_arcsec)
    out: dict[str, Any] = {}
    for i, name in enumerate(("heading", "pitch", "roll")):
        e = err[i] * _ARCSEC_PER_DEG
        out[name] = {
            "true_deg": truth[i],
            "error_arcsec": e,
            "sigma_arcsec": sig[i],
            "error_over_sigma": e / sig[i] if sig[i] > 0 else None,
        }
    return out


def truth_errors(
    result: AlignResult, meta: dict[str, Any] | None, theta_end_rad: float | None
) -> dict[str, Any] | None:
    """Return the alignment's errors against the simulation truth in ``meta``.

    Parameters
    ----------
    result : AlignResult
        The alignment.
    meta : dict or None
        The log's metadata (as read, before any conversion).
    theta_end_rad : float or None
        The log's encoder angle at the answer's time, rad (None without ``theta``).

    Returns
    -------
    dict or None
        ``{"source", "imu": {...}, "carrier": {...}}`` with, per angle, ``true_deg``,
        ``error_arcsec`` (estimate minus truth), ``sigma_arcsec``, ``error_over_sigma``;
        ``imu`` needs the encoder angle and ``carrier`` the carrier estimate. None when the
        log carries no truth.
    """
    carrier_truth = simulation_truth(meta)
    if carrier_truth is None:
        return None
    out: dict[str, Any] = {"source": "simulation metadata (carrier attitude, encoder angle)"}
    imu_end = ((meta or {}).get("truth") or {}).get("imu_end")
    # The recorded truth is at the log's last sample: a window that ends earlier (--end-s) is
    # judged on what holds at any time (a still carrier's attitude), never on that last sample.
    t_end = float(result.t_end_s)
    at_last = isinstance(imu_end, dict) and abs(float(imu_end.get("t_s", t_end)) - t_end) <= 1e-6
    swaying = bool((meta or {}).get("sea"))
    if not at_last and isinstance(imu_end, dict):
        if swaying:
            return None  # the sway's attitude at the window's end is not recorded
        imu_end = None
    if isinstance(imu_end, dict):
        # The simulator's own IMU attitude at the last sample: the installation tilt and the
        # true table angle included (the logged angle may carry encoder errors).
        out["source"] = "simulation metadata (carrier and IMU attitude at the last sample)"
        true_imu = tuple(float(imu_end[k]) for k in ("heading_deg", "pitch_deg", "roll_deg"))
        out["imu"] = _errors(result.imu, true_imu)  # type: ignore[arg-type]
    elif theta_end_rad is not None:
        out["imu"] = _errors(result.imu, imu_attitude_deg(carrier_truth, theta_end_rad))
    if result.carrier is not None:
        # On a swaying carrier the truth is the instantaneous attitude at the last sample.
        end = ((meta or {}).get("truth") or {}).get("carrier_end")
        if isinstance(end, dict) and swaying:
            carrier_truth = tuple(float(end[k]) for k in ("heading_deg", "pitch_deg", "roll_deg"))  # type: ignore[assignment]
        out["carrier"] = _errors(result.carrier, carrier_truth)
    return out
