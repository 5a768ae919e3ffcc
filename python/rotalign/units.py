"""Datasheet units and SI: the constants come from the core (one definition for both sides).

Multiply a value in the named unit by the constant to get SI, divide to go back:
``0.02 * DEG_PER_HOUR`` is 0.02 deg/h in rad/s.

========================== ============================== ===================
constant                   unit                           SI value of one unit
========================== ============================== ===================
DEG, ARCMIN, ARCSEC        deg, arcmin, arcsec            rad
DEG_PER_S, DEG_PER_S2      deg/s, deg/s^2                 rad/s, rad/s^2
DEG_PER_HOUR               deg/h (gyro bias)              rad/s
DEG_PER_SQRT_HOUR          deg/sqrt(h) (ARW)              rad/sqrt(s)
DEG_PER_HOUR_PER_SQRT_HOUR deg/h/sqrt(h) (RRW)            rad/s/sqrt(s)
MICRO_G                    micro-g (never microgram)      m/s^2
MICRO_G_PER_SQRT_HZ        micro-g/sqrt(Hz) (VRW)         m/s/sqrt(s)
MICRO_G_PER_SQRT_HOUR      micro-g/sqrt(h)                m/s^2/sqrt(s)
PPM                        parts per million              1
========================== ============================== ===================

``GYRO_UNITS`` and ``ACCEL_UNITS`` name the units a log's samples may come in (``--gyro-units``,
``--accel-units``): each maps to (is a rate, SI value of one unit).

Also ``STANDARD_GRAVITY`` (m/s^2, the base of the micro-g), ``OMEGA_IE`` (WGS-84 Earth rate,
rad/s) and the paper's turntable ``PAPER_INERTIA_KGM2`` and ``PAPER_TORQUE_NM``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from rotalign import _core

DEG: float = _core.DEG
ARCMIN: float = _core.ARCMIN
ARCSEC: float = _core.ARCSEC
SECONDS_PER_HOUR: float = _core.SECONDS_PER_HOUR
DEG_PER_S: float = _core.DEG_PER_S
DEG_PER_S2: float = _core.DEG_PER_S2
DEG_PER_HOUR: float = _core.DEG_PER_HOUR
DEG_PER_SQRT_HOUR: float = _core.DEG_PER_SQRT_HOUR
DEG_PER_HOUR_PER_SQRT_HOUR: float = _core.DEG_PER_HOUR_PER_SQRT_HOUR
STANDARD_GRAVITY: float = _core.STANDARD_GRAVITY
MICRO_G: float = _core.MICRO_G
MICRO_G_PER_SQRT_HZ: float = _core.MICRO_G_PER_SQRT_HZ
MICRO_G_PER_SQRT_HOUR: float = _core.MICRO_G_PER_SQRT_HOUR
PPM: float = _core.PPM
OMEGA_IE: float = _core.OMEGA_IE
PAPER_INERTIA_KGM2: float = _core.PAPER_INERTIA_KGM2
PAPER_TORQUE_NM: float = _core.PAPER_TORQUE_NM


def dph_to_radps(x: ArrayLike) -> np.ndarray:
    """Convert deg/h to rad/s.

    Parameters
    ----------
    x : array_like
        Rate in deg/h.

    Returns
    -------
    numpy.ndarray
        Rate in rad/s.
    """
    return np.asarray(x, dtype=float) * DEG_PER_HOUR


def radps_to_dph(x: ArrayLike) -> np.ndarray:
    """Convert rad/s to deg/h.

    Parameters
    ----------
    x : array_like
        Rate in rad/s.

    Returns
    -------
    numpy.ndarray
        Rate in deg/h.
    """
    return np.asarray(x, dtype=float) / DEG_PER_HOUR


def ug_to_mps2(x: ArrayLike) -> np.ndarray:
    """Convert micro-g to m/s^2.

    Parameters
    ----------
    x : array_like
        Acceleration in micro-g.

    Returns
    -------
    numpy.ndarray
        Acceleration in m/s^2.
    """
    return np.asarray(x, dtype=float) * MICRO_G


def mps2_to_ug(x: ArrayLike) -> np.ndarray:
    """Convert m/s^2 to micro-g.

    Parameters
    ----------
    x : array_like
        Acceleration in m/s^2.

    Returns
    -------
    numpy.ndarray
        Acceleration in micro-g.
    """
    return np.asarray(x, dtype=float) / MICRO_G


def rad_to_arcsec(x: ArrayLike) -> np.ndarray:
    """Convert rad to arcsec.

    Parameters
    ----------
    x : array_like
        Angle in rad.

    Returns
    -------
    numpy.ndarray
        Angle in arcsec.
    """
    return np.asarray(x, dtype=float) / ARCSEC


def arcsec_to_rad(x: ArrayLike) -> np.ndarray:
    """Convert arcsec to rad.

    Parameters
    ----------
    x : array_like
        Angle in arcsec.

    Returns
    -------
    numpy.ndarray
        Angle in rad.
    """
    return np.asarray(x, dtype=float) * ARCSEC


#: Gyro sample units: (is a rate, SI value of one unit).
GYRO_UNITS: dict[str, tuple[bool, float]] = {
    "rad": (False, 1.0),
    "deg": (False, DEG),
    "rad/s": (True, 1.0),
    "deg/s": (True, DEG_PER_S),
    "deg/h": (True, DEG_PER_HOUR),
}
#: Accelerometer sample units: (is a rate, SI value of one unit).
ACCEL_UNITS: dict[str, tuple[bool, float]] = {
    "m/s": (False, 1.0),
    "g*s": (False, STANDARD_GRAVITY),
    "m/s2": (True, 1.0),
    "g": (True, STANDARD_GRAVITY),
}
