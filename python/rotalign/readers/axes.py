"""Sensor axes to the IMU frame: any right-handed mapping of a sensor triad to right-front-up.

A mapping names, for each sensor axis, the IMU-frame direction it points to: ``R``/``L``
(right/left), ``F``/``B`` (front/back), ``U``/``D`` (up/down); the IMU frame's up is the
turntable axis. ``x=F,y=U,z=R`` is the source paper's front-up-right IMU turning about its y
axis. Shorthands: ``rfu`` (x=R,y=F,z=U: rotalign, PSINS), ``frd`` (x=F,y=R,z=D: KF-GINS,
pyins), ``flu`` (x=F,y=L,z=U). A left-handed mapping (determinant -1) is refused: it would
mirror the Earth rate.

The encoder angle is taken as positive by the right-hand rule about the sensor axis that
maps to up or down, so its sign flips when that axis points down.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotalign._errors import ConfigError

__all__ = ["SHORTHANDS", "AxisMap", "parse_axes"]

_DIRS: dict[str, tuple[int, float]] = {
    "R": (0, 1.0),
    "L": (0, -1.0),
    "F": (1, 1.0),
    "B": (1, -1.0),
    "U": (2, 1.0),
    "D": (2, -1.0),
}
SHORTHANDS: dict[str, str] = {"rfu": "x=R,y=F,z=U", "frd": "x=F,y=R,z=D", "flu": "x=F,y=L,z=U"}


@dataclass(frozen=True)
class AxisMap:
    """A proper rotation from sensor axes to the IMU frame.

    Attributes
    ----------
    spec : str
        The mapping as ``x=?,y=?,z=?``.
    to_imu : numpy.ndarray
        (3, 3) matrix M with v_imu = M v_sensor (column i: where sensor axis i points).
    theta_sign : float
        +1 when the sensor axis along the turntable axis points up, -1 when down.
    """

    spec: str
    to_imu: np.ndarray
    theta_sign: float

    @property
    def is_identity(self) -> bool:
        """Whether the sensor axes already are right-front-up."""
        return bool(np.array_equal(self.to_imu, np.eye(3)))

    def to_sensor(self, v_imu: np.ndarray) -> np.ndarray:
        """Return IMU-frame vectors (..., 3) in sensor axes."""
        return np.asarray(v_imu) @ self.to_imu


def parse_axes(text: str, what: str = "--imu-axes") -> AxisMap:
    """Parse ``x=F,y=U,z=R`` (or a shorthand) into an ``AxisMap``.

    Parameters
    ----------
    text : str
        The mapping.
    what : str
        Option name for messages.

    Returns
    -------
    AxisMap
        The mapping; refused (``ConfigError``) unless every axis is given once, each direction
        once, and the triad is right-handed.
    """
    spec = SHORTHANDS.get(text.strip().lower(), text)
    m = np.zeros((3, 3))
    seen: set[str] = set()
    given: dict[str, str] = {}
    for part in spec.split(","):
        key, eq, val = part.partition("=")
        key, val = key.strip().lower(), val.strip().upper()
        if not eq or key not in ("x", "y", "z") or val not in _DIRS or key in seen:
            raise ConfigError(
                f"{what}: expected x=?,y=?,z=? with each of R/L, F/B, U/D once, or one of "
                f"{', '.join(SHORTHANDS)}; got '{text}'"
            )
        seen.add(key)
        given[key] = val
        row, sign = _DIRS[val]
        m[row, "xyz".index(key)] = sign
    if len(seen) != 3 or sorted(np.flatnonzero(m.any(axis=1))) != [0, 1, 2]:
        raise ConfigError(
            f"{what}: expected each sensor axis once and each of R/L, F/B, U/D once; got '{text}'"
        )
    det = float(np.linalg.det(m))
    if det < 0:
        raise ConfigError(
            f"{what}: '{text}' is a left-handed mapping (a mirror image); expected a "
            f"right-handed one (swap the sign of one axis)"
        )
    up_axis = int(np.flatnonzero(m[2])[0])
    canon = ",".join(f"{k}={given[k]}" for k in "xyz")
    return AxisMap(spec=canon, to_imu=m, theta_sign=float(m[2, up_axis]))
